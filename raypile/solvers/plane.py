"""The solvers of plane piles: the exact ray engine and the finite-volume march.

Both serve a :class:`~raypile.Pile` through its public attributes (``engine``,
``rho_g``, ``polygon``, ``nonlinear``, ``march_solution``); they check each other on every
linear pile (``tests/march``, ``tests/bodies``).
"""

from __future__ import annotations

import numpy as np
import shapely

from ..core.errors import HistoryError
from ..core.results import Force
from ..core.stress import Stress
from .base import Solver, register

__all__ = ["RaySolver", "PlaneMarchSolver"]


@register
class RaySolver(Solver):
    """The exact ray engine (:mod:`raypile.rays`): the Green-function sum of every element
    of weight along its characteristics, integrated exactly (ERRATA item 2). Linear media
    only; any carved pile and fabric map, supports, loads, Green functions, tractions.

    Examples
    --------
    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> solver = pile.solver("rays")
    >>> f = solver.base_force()
    >>> round(f.fz / solver.weight, 12), abs(f.fx) < 1e-12
    (1.0, True)
    """

    name = "rays"
    geometry = "plane"
    exact = True
    capabilities = frozenset({"sources", "loads", "green", "tractions", "carved"})
    priority = 0

    @classmethod
    def refusal(cls, body, *, auto=False):
        if body.nonlinear:
            return HistoryError(
                f"method='rays' needs a linear closure; {body.history.closure!r} is "
                "non-linear, so stress does not travel along straight rays. Use "
                "method='march' (or 'auto')."
            )
        return None

    def _scaled(self, szz, sxz, sxx):
        g = self.body.rho_g
        if g != 1.0:
            szz, sxz, sxx = g * szz, g * sxz, g * sxx
        return Stress(szz, sxz, sxx)

    def stress(self, x, y):
        return self._scaled(*self.body.engine.evaluate(x, y))

    def base_stress(self, x):
        return self._scaled(*self.body.engine.evaluate_base(x))

    def base_force(self) -> Force:
        fz, fx = self.body.engine.force()  # direct evaluation, not the table
        return Force(self.body.rho_g * fx, self.body.rho_g * fz)


@register
class PlaneMarchSolver(Solver):
    """The finite-volume march of the plane stress equations (:func:`raypile.march`): any
    closure, linear or not, on any pile; cell averages on ``body.march_nx`` cells, with the
    error estimated from half as many (twice the difference: an upper bound wherever the
    march converges at least like ``dx^0.6``, as it does even at jumps of the stress).

    Examples
    --------
    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.IFE(rp.Material(30)))
    >>> type(pile.solver("auto")).__name__
    'PlaneMarchSolver'
    """

    name = "march"
    geometry = "plane"
    exact = False
    capabilities = frozenset({"nonlinear", "carved"})
    priority = 10

    def _pair(self):
        body = self.body
        return body.march_solution(), body.march_solution(body.march_nx // 2)

    @staticmethod
    def _with_error(a, b):
        return Stress(a.szz, a.sxz, a.sxx, method="march", error=2.0 * np.abs(a.szz - b.szz))

    def stress(self, x, y):
        fine, coarse = self._pair()
        return self._with_error(fine.stress(x, y), coarse.stress(x, y))

    def base_stress(self, x):
        fine, coarse = self._pair()
        a, b = fine.base_stress(x), coarse.base_stress(x)
        # cell averages reach half a cell past the foot: zero off the footprint
        on = shapely.intersects_xy(self.body.polygon, x, np.zeros_like(x))
        a, b = (Stress(*(np.where(on, c, 0.0) for c in (t.szz, t.sxz, t.sxx))) for t in (a, b))
        return self._with_error(a, b)

    def base_force(self) -> Force:
        f = self.body.march_solution().force()
        return Force(f.fx, f.fz)
