"""The Solver interface: method= takes a name or a Solver class and means the same
everywhere; a subclass is what answers."""

import copy

import numpy as np
import pytest

import raypile as rp
from raypile.solvers import ConeRSFSolver, PlaneMarchSolver, RaySolver

FPA = rp.FPA(rp.Material(30))


class Doubled(RaySolver):
    name = "doubled"

    def stress(self, x, y):
        s = super().stress(x, y)
        return rp.Stress(2 * s.szz, 2 * s.sxz, 2 * s.sxx)

    def base_stress(self, x):
        s = super().base_stress(x)
        return rp.Stress(2 * s.szz, 2 * s.sxz, 2 * s.sxx)

    def base_force(self):
        f = super().base_force()
        return rp.Force(2 * f.fx, 2 * f.fz)


def test_a_solver_class_passed_as_method_answers_every_call():
    pile = rp.Pile.normal(FPA)
    x = np.array([0.3, -0.5])
    assert pile.solver(Doubled).name == "doubled"
    np.testing.assert_array_equal(
        pile.base_stress(x, method=Doubled).szz, 2 * pile.base_stress(x).szz
    )
    np.testing.assert_array_equal(
        pile.stress(x, 0.2, method=Doubled).szz, 2 * pile.stress(x, 0.2).szz
    )
    assert pile.base_force(method=Doubled).fz == 2 * pile.base_force().fz
    assert pile.solver(RaySolver) is pile.solver("rays") is pile.solver("auto")
    assert isinstance(pile.solver("march"), PlaneMarchSolver)


def test_method_errors_are_the_same_everywhere():
    pile, cone = rp.Pile.normal(FPA), rp.Cone.normal(FPA)
    for body in (pile, cone):
        for bad in ("engine-x", None, 5):
            with pytest.raises(rp.InvalidInputError, match="method must be one of"):
                body.stress([0.1], [0.1], method=bad)
        with pytest.raises(rp.InputTypeError, match="Solver class"):
            body.stress([0.1], [0.1], method=body.solver())
    with pytest.raises(rp.InvalidInputError, match="solves axisym"):
        pile.solver(ConeRSFSolver)
    with pytest.raises(rp.InvalidInputError, match="normal cone"):
        cone.truncate(0.5).solver("rsf")
    with pytest.raises(rp.HistoryError, match="linear closure"):
        rp.Pile.normal(rp.IFE(rp.Material(30))).solver("rays")


def test_a_copy_of_a_body_solves_with_its_own_settings():
    part = rp.Cone.normal(FPA).truncate(0.5)
    part.march_nr = 32
    coarse = part.base_stress([0.3]).error
    twin = copy.copy(part)
    twin.march_nr = 64
    assert twin.solver("march").body is twin
    assert twin.base_stress([0.3]).error[0] != coarse[0]
    assert part.base_stress([0.3]).error[0] == coarse[0]
