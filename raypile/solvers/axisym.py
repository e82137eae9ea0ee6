"""The solvers of solids of revolution: the RSF ODE of the normal cone and the
axisymmetric finite-volume march.

Both serve a :class:`~raypile.Cone` through its public attributes (``closure``,
``secondary``, ``polygon``, ``is_normal``, ``march_nr``, ``base_march``...). The RSF
answers only the normal cone (radial scaling), and only where it carries the weight to
``RSF_WEIGHT_RTOL``; the march answers any shape, with an error estimate from half as many
cells, and checks the RSF where its hoop source could make it unstable.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy.integrate import quad

from ..core.errors import (
    AxisFocusingError,
    AxisWarning,
    ConvergenceError,
    InadmissibleShapeError,
    InvalidInputError,
    WeightBalanceError,
)
from ..core.results import Force
from ..core.stress import ConeStress
from ..march.axisym import hoop_gain, march_axisym
from ..march.plane import ClosureLaw
from ..rsf.cone import cone_profile, rsf_expected
from ..rsf.profile import evaluate_pieces, ode_solution
from .base import Solver, register

__all__ = ["ConeRSFSolver", "ConeMarchSolver", "RSF_WEIGHT_RTOL", "AXIS_CONVERGENCE"]

#: the RSF solution must carry the weight to this (else ``method="auto"`` marches)
RSF_WEIGHT_RTOL = 1e-6
#: where the axis stress of the marches on ``march_nr`` and half as many cells differs by
#: more than this fraction of the largest stress, an :class:`AxisWarning` says so
AXIS_CONVERGENCE = 0.02


@register
class ConeRSFSolver(Solver):
    """The radial stress field of the normal cone (:func:`raypile.cone_profile`, to about
    1e-9), checked when first used: no tension, the weight carried to ``RSF_WEIGHT_RTOL``,
    and, where the hoop source amplifies the outward shear at the axis, a march that
    reaches the same state.

    Examples
    --------
    >>> import raypile as rp
    >>> cone = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D1")
    >>> solver = cone.solver("auto")
    >>> solver.name, round(solver.base_force().fz / cone.weight, 9)
    ('rsf', 1.0)
    """

    name = "rsf"
    geometry = "axisym"
    exact = True
    capabilities = frozenset()
    priority = 0

    def __init__(self, body):
        super().__init__(body)
        self._profile = None
        self.ok = None  # whether the RSF carries the weight to RSF_WEIGHT_RTOL
        self._checked = False
        self._weight_refusal = None

    @classmethod
    def refusal(cls, body, *, auto=False):
        if not body.is_normal:
            return InvalidInputError(
                "method='rsf' needs the normal cone (the RSF ODE assumes radial scaling, "
                "which carving breaks); use method='march' or 'auto'."
            )
        solver = body.cached_solver(cls)
        if auto:
            if not rsf_expected(body.closure, body.secondary):
                return ConvergenceError("no radial stress field is expected for this pair")
            try:
                solver.profile()
            except ConvergenceError as exc:
                return exc
            if solver.ok:
                solver.check_stable()
            return None if solver.ok else solver.weight_refusal()
        solver.profile()
        return None if solver.ok else solver.weight_refusal()

    def weight_refusal(self):
        if self._weight_refusal is None:
            self._weight_refusal = self._weight_error()
        return self._weight_refusal

    def _weight_error(self):
        body = self.body
        err = self.rsf_force() / body.weight - 1.0
        return WeightBalanceError(
            f"the RSF solution of {body.closure.name} + {body.secondary!r} carries the "
            f"weight only to {err:.2g} (raypile promises {RSF_WEIGHT_RTOL:g}): its "
            "shooting loses accuracy at the singular surface of IFE at large phi. Use "
            "method='march' (or 'auto', which does)."
        )

    def check_stable(self):
        """Where the hoop source amplifies the normal cone's outward shear at the axis
        (``K(U) > 0`` for ``U > 0``: D3 with mu~ > mu, for one), the RSF may be a solution
        the stress equations do not reach: the direct march checks it, and a march that
        finds the axis unstable is not overruled silently."""
        if self._checked:
            return
        body = self.body
        law = ClosureLaw(body.closure, np.ones(1), 0.0)
        K, U = hoop_gain(law, body.closure, body.secondary, 1.0)
        if K > 0:
            try:
                body.cached_solver(ConeMarchSolver).pair()
            except AxisFocusingError as exc:
                raise AxisFocusingError(
                    f"{body.closure.name} + {body.secondary!r}: the RSF ODE has a solution for "
                    "the normal cone, but the direct march of the stress equations does not "
                    f"reach it: the hoop source amplifies the outward shear at the axis at up "
                    f"to K / r, K = {K:.3g} (at U = {U:.3g}), and the march's axis blows up "
                    f"({exc.nr} cells). The RSF state is unstable there, so raypile returns "
                    "neither. Keep mu_tilde nearer mu (or use D1).",
                    where=exc.where,
                    K=K,
                    amplification=exc.amplification,
                    nr=exc.nr,
                ) from None
        self._checked = True

    def profile(self):
        """The RSF profile of the normal cone, checked: no tension, and the weight carried
        to ``RSF_WEIGHT_RTOL`` (else ``ok`` is False and ``'auto'`` marches)."""
        body = self.body
        if self._profile is None:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                prof = cone_profile(
                    body.closure, body.secondary, np.linspace(0, 1, 801), method="rsf"
                )
            top = float(np.max(prof.szz))
            for name, a in (("s_zz", prof.szz), ("s_cc (the hoop stress)", prof.scc)):
                k = int(np.argmin(a[:-1]))
                if a[k] < -1e-9 * top:
                    raise InadmissibleShapeError(
                        f"{body.closure.name} + {body.secondary!r} puts the normal cone in "
                        f"tension: {name}/(rho g z) = {a[k]:.3g} at r/(c z) = {prof.S[k]:.3g} "
                        "(RSF); cohesionless grains cannot carry it, so this closure pair "
                        "cannot describe the cone (for D3, keep mu_tilde nearer mu).",
                        where=(float(prof.S[k] * body.material.c * body.parent_height), 0.0),
                    )
            self._profile = prof
            self.ok = abs(self.rsf_force() / body.weight - 1.0) <= RSF_WEIGHT_RTOL
        return self._profile

    def _at(self, r, y):
        body = self.body
        H, c = body.parent_height, body.material.c
        z = H - y
        with np.errstate(divide="ignore", invalid="ignore"):
            S = np.where(z > 0, r / (c * np.where(z > 0, z, 1.0)), np.inf)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            prof = cone_profile(
                body.closure, body.secondary, np.clip(S, 0, 2).ravel(), warn=False, method="rsf"
            )
        g = body.rho_g * np.clip(z, 0, None).ravel()
        out = [g * a for a in (prof.szz, prof.srz, prof.srr, prof.scc)]
        return ConeStress(*(a.reshape(r.shape) for a in out), method="rsf", error=None)

    def stress(self, x, y):
        return self._at(x, y)

    def base_stress(self, x):
        return self._at(x, np.zeros_like(x))

    def rsf_force(self) -> float:
        """``2 pi int r s_zz dr`` of the RSF over the base (adaptive quadrature, 1e-12)."""
        body = self.body
        c, H = body.material.c, body.parent_height
        pieces, S0, _ = ode_solution(body.closure, 1.0, body.secondary)

        def f(s):
            return 2.0 * s * evaluate_pieces(pieces, np.atleast_1d(float(s)))[0][0]

        val = quad(f, 0.0, 1.0, points=[S0] if S0 else None, limit=400, epsabs=0, epsrel=1e-12)[0]
        return float(body.rho_g * math.pi * (c * H) ** 2 * H * val)

    def base_force(self) -> Force:
        return Force(0.0, self.rsf_force())


@register
class ConeMarchSolver(Solver):
    """The axisymmetric finite-volume march (:func:`raypile.march_axisym`) on
    ``body.march_nr`` cells, with the error estimated from half as many; any carved cone.

    Examples
    --------
    >>> import raypile as rp
    >>> part = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D1").truncate(0.5)
    >>> part.march_nr = 64
    >>> solver = part.solver("auto")
    >>> solver.name, round(solver.base_force().fz / part.weight, 9)
    ('march', 1.0)
    """

    name = "march"
    geometry = "axisym"
    exact = False
    capabilities = frozenset({"carved", "nonlinear"})
    priority = 10

    def __init__(self, body):
        super().__init__(body)
        self._marches = {}
        self._pair_nr = None  # march_nr at which the pair's axis was checked

    def solution(self, nr=None):
        """The march on ``nr`` cells (default ``body.march_nr``), cached."""
        nr = self.body.march_nr if nr is None else nr
        if nr not in self._marches:
            self._marches[nr] = march_axisym(self.body, nr=nr)
        return self._marches[nr]

    def pair(self):
        """The marches on ``march_nr`` and half as many cells. Where they differ on the
        axis by more than 2% of the largest stress an :class:`AxisWarning` says so (a
        crater's tip converges slowly; a hoop source that amplifies shear at the axis may
        focus stress there); ``.error`` reports the difference in any case."""
        body = self.body
        nr = body.march_nr
        fine = self.solution()
        coarse = self.solution(max(16, nr // 2))
        if self._pair_nr != nr:
            y = coarse.levels
            a = fine.at(np.zeros_like(y), y)[0]
            b = coarse.at(np.zeros_like(y), y)[0]
            scale = max(float(np.max(fine.field_szz)), 1e-300)
            gap = np.abs(a - b)
            k = int(np.argmax(gap))
            if gap[k] > AXIS_CONVERGENCE * scale:
                law = ClosureLaw(body.closure, np.ones(1), 0.0)
                u = fine.at(fine.r[:4], np.full(4, y[k]))[1]
                sign = -1.0 if np.sum(u) < 0 else 1.0
                K, U = hoop_gain(law, body.closure, body.secondary, sign)
                hint = (
                    f" Shear pointing {'inwards' if sign < 0 else 'outwards'} reaches the "
                    f"axis, where the hoop source amplifies it at up to K / r, K = {K:.3g}: "
                    "the stress may focus towards the axis (for D3, keep mu_tilde nearer mu)."
                    if K > 0
                    else " The corner at the crater's tip converges slowly."
                )
                warnings.warn(
                    f"{body.closure.name} + {body.secondary!r}: the march resolves the axis of "
                    f"this cone poorly: at y = {y[k]:.4g} it gives s_zz = {a[k]:.4g} on "
                    f"{nr} cells and {b[k]:.4g} on half as many "
                    f"({100 * gap[k] / scale:.2g}% "
                    f"of the largest stress; .error reports it).{hint} Raise march_nr to check.",
                    AxisWarning,
                    stacklevel=3,
                )
            self._pair_nr = nr
        return fine, coarse

    def _at(self, r, y):
        res = []
        for m in self.pair():
            if y is None:
                zz, rz = self.body.base_march(m, r)
            else:
                zz, rz = m.at(r, y)
            srr, scc = m.closures(zz, rz)
            res.append((zz, rz, srr, scc))
        return ConeStress(*res[0], method="march", error=2.0 * np.abs(res[0][0] - res[1][0]))

    def stress(self, x, y):
        return self._at(x, y)

    def base_stress(self, x):
        return self._at(x, None)

    def base_force(self) -> Force:
        return Force(0.0, self.pair()[0].force().fz)
