"""The radial-stress-field system: the RSF ODEs of a normal pile or cone (eq. (eqRK)).

With ``sigma_ij = rho g z s_ij(S)``, ``S = r/(c z)``, the stress equations of a normal 2D
pile (``kappa = 0``) or cone (``kappa = 1``, ERRATA item 3) become the ODEs::

    s_rr'/c + s_zr - S s_zr' + kappa (s_rr - s_cc)/(c S) = 0
    s_zr'/c + s_zz - S s_zz' + kappa s_zr/(c S)          = 1

closed by ``s_rr = s_zz C(U)`` and ``s_cc = s_zz D(U)``, ``U = s_zr/s_zz``. :class:`RSF`
holds them (right-hand side, determinant, axis series); the solvers that integrate them are
in :mod:`raypile.rsf.profile` (shooting, the OSL cone) and :mod:`raypile.rsf.bvp`
(collocation).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy.integrate import solve_ivp

from ..constitutive.closure import is_plain_osl
from ..core.errors import ConvergenceError

__all__ = ["RSF", "surface_slopes", "RTOL", "ATOL"]

IFE_HINT = " The IFE shooter is checked for angles of repose between 10 and 80 degrees."
#: tolerances of the RSF integrations (DOP853)
RTOL, ATOL = 1e-13, 1e-15


def surface_slopes(m):
    """IFS surface slopes ``(a1, b1, d1)`` of ``(s_rr, s_zz, s_zr)`` against ``1 - S``."""
    t2 = m.tan_phi**2
    return 1.0 / (1.0 + t2), (1.0 + 2.0 * t2) / (1.0 + t2), m.tan_phi / (1.0 + t2)


class _Stalled(Exception):
    pass


def _scalar_closures(closure, secondary):
    """Plain-float versions of C, dC/dU and D for the ODE's inner loop (numpy calls on
    scalars would dominate the cost); generic closures fall back to their own methods."""
    from ..constitutive.closure import IFE
    from ..constitutive.secondary import D1, D2, D3

    # only the built-in classes (and FPA's linear form) get the fast scalar forms: a
    # user's subclass that overrides C or D is called as it is
    if is_plain_osl(closure):
        eta, mu = closure.eta, closure.mu

        def C(U):
            return eta + mu * U

        def dC(U):
            return mu
    elif type(closure) is IFE:
        m = closure.material
        s, c2, cot = m.sin_phi, math.cos(m.phi_rad) ** 2, m.c

        def C(U):
            return (1.0 + s * s - 2.0 * s * math.sqrt(max(1.0 - (cot * U) ** 2, 0.0))) / c2

        def dC(U):
            return 2.0 * U / (s * math.sqrt(max(1.0 - (cot * U) ** 2, 0.0)))
    else:

        def C(U):
            return float(closure.C(U))

        def dC(U):
            return float(closure.dC(U))

    kind = type(secondary)
    if kind is D1:

        def D(U, Cu):
            return Cu
    elif kind is D2:

        def D(U, Cu):
            return (1.0 + Cu) / 2.0 - math.sqrt((1.0 - Cu) ** 2 / 4.0 + U * U)
    elif kind is D3:
        eta3, mu3 = C(0.0), secondary.mu_tilde

        def D(U, Cu):
            return eta3 + mu3 * U
    elif secondary is not None:

        def D(U, Cu):
            return float(secondary.D(U, closure))
    else:
        D = None
    return C, dC, D


class RSF:
    """The RSF ODE system ``A(S, U) y' = r(S, y)`` for ``y = (s_zz, s_zr)``.

    ``kappa`` multiplies the geometric source terms of the axisymmetric equations
    (ERRATA item 3): 0 for the plane pile, 1 for the cone, where ``secondary`` gives
    ``s_cc = s_zz D(U)``.
    """

    def __init__(self, closure, kappa=0.0, secondary=None):
        self.cl = closure
        self.c = closure.material.c
        self.U_max = getattr(closure, "U_max", math.inf)
        self.kappa = float(kappa)
        self.sec = secondary
        self._C, self._dC, self._D = _scalar_closures(closure, secondary)
        # the centre is a regular singular point of the cone equations: start just off it
        self.s_start = 0.0 if self.kappa == 0 else 1e-6

    def centre(self, b0):
        """State at ``s_start`` on the regular solution with ``s_zz(0) = b0``."""
        if self.kappa == 0:
            return [b0, 0.0]
        k, c, d = self.kappa, self.c, self.s_start
        d0 = c * (1.0 - b0) / (1.0 + k)
        c0, cp = float(self.cl.C(0.0)), float(self.cl.dC(0.0))
        dp = float(self.sec.dD(0.0, self.cl))
        b1 = -d0 * (cp + k * (cp - dp)) / c0
        return [b0 + b1 * d, d0 * d]

    def parts(self, S, y):
        p, q = y
        U = q / p
        C = self._C(U)
        Cp = self._dC(U)
        c = self.c
        a11, a12, a21, a22 = (C - U * Cp) / c, Cp / c - S, -S, 1.0 / c
        r1, r2 = -q, 1.0 - p
        if self.kappa:
            D = self._D(U, C)
            r1 -= self.kappa * p * (C - D) / (c * S)
            r2 -= self.kappa * q / (c * S)
        return a11, a12, a21, a22, r1, r2

    def det(self, S, y):
        a11, a12, a21, a22, _, _ = self.parts(S, y)
        return a11 * a22 - a12 * a21

    def rhs(self, S, y):
        a11, a12, a21, a22, r1, r2 = self.parts(S, y)
        d = a11 * a22 - a12 * a21
        return [(r1 * a22 - a12 * r2) / d, (a11 * r2 - a21 * r1) / d]

    #: right-hand-side evaluations allowed per integration; a trajectory that crawls
    #: towards a singular point is abandoned rather than left to hang
    max_evals = 60_000

    def solve(self, span, y0, events=(), rtol=RTOL):
        count = [0]

        def rhs(S, y):
            count[0] += 1
            if count[0] > self.max_evals:
                raise _Stalled
            return self.rhs(S, y)

        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            try:
                return self._solve(rhs, span, y0, events, rtol)
            except ValueError as exc:  # scipy's event root finder on a ragged trajectory
                raise ConvergenceError(
                    f"the RSF integration of {self.cl.name} (phi = "
                    f"{self.cl.material.phi_deg:g} deg) broke down between S = {span[0]:.4g} "
                    f"and {span[1]:.4g} ({exc}); no regular radial stress field was found."
                    + IFE_HINT
                    * (self.cl.name == "IFE")
                ) from None
            except _Stalled:
                hint = (
                    "; rp.march_cone solves the cone's stress equations directly"
                    if self.kappa
                    else ""
                )
                raise ConvergenceError(
                    f"the RSF integration of {self.cl.name} stalled between S = {span[0]:.4g} "
                    f"and {span[1]:.4g} (a singular point it cannot pass): no regular radial "
                    f"stress field was found{hint}."
                ) from None

    def _solve(self, rhs, span, y0, events, rtol):
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            return solve_ivp(
                rhs,
                span,
                y0,
                method="DOP853",
                rtol=rtol,
                atol=rtol * 1e-2,
                dense_output=True,
                events=list(events),
            )
