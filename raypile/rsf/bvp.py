"""The RSF ODE of an IFE pile solved as a boundary-value problem (issue 9, item 4).

The IFE free surface is itself a characteristic (``det A = 0`` there), so the radial
stress field cannot be integrated in from the surface; shooting from the axis for the one
trajectory that reaches it (:func:`raypile.rsf.profile.shoot_from_centre`) takes some 40
bisected integrations (2-3 s) and loses accuracy above 50 degrees. Here the axis and the
surface conditions are imposed at once, in about 10 ms.

**Variables.** Every IFE state is at incipient failure, so it is written by its mean
stress and principal angle, ``(s_zz, s_zr, s_rr) = t P (1 + s cos 2psi, s sin 2psi,
1 - s cos 2psi)`` with ``s = sin phi`` and ``t = 1 - S = x^2`` (see :class:`Model` for
the two equations). The closure then has no edge (``|U| <= tan phi`` in ``(s_zz, s_zr)``)
that Newton's iterates could cross, and the surface ``x = 0`` is a regular point of the
equations in ``x``: they reduce there to the incipient-failure surface state of
:func:`raypile.rsf.system.surface_slopes`, and no boundary condition is approximated.

**Discretisation.** Hermite-Simpson collocation in ``x`` (fourth order; unknowns
``(P, psi)`` and their ``x``-derivatives at every node; the equations hold at every node
and at every interval's midpoint, where the unknowns are the cubic Hermite interpolant of
its ends). On the surface node one equation has the surface state as a double root (the
surface line touches the yield locus), so it is replaced by ``psi = psi_s`` and by the
``x``-derivative of the other equation there. On the axis, the regular series of
:meth:`raypile.rsf.system.RSF.centre` at ``S = 1e-6`` (``S = 0`` for the plane pile), with
``b0 = s_zz(0)`` an unknown. Newton's method on the block-banded system
(``scipy.linalg.solve_banded``, analytic Jacobian), damped, from :func:`guess`.

**What fixes the solution, and why the start matters.** Near the surface the solutions
regular there form a one-parameter family that differs in the slope ``dU/dt`` of
``U = s_zr/s_zz`` on the surface; the axis condition picks one, but weakly (a unit change
of that slope moves ``s_zz(0)`` by about 1e-7), so the discrete equations have other
solutions along that family, which cross a characteristic (``det A < 0``) in a layer at
the surface. They are refused, and the start keeps Newton's method away from them:
``det A/t`` on the surface is ``1 - slope/slope_c`` with ``slope_c = -c^2/(C''(U_s)
(c - U_s))``; the solutions have 2/3 (plane pile) and 0.774 (cone) of ``slope_c`` at
every angle from 6 to 80 degrees (so the slope is presumably fixed locally, by a
higher-order condition not derived here), and the start three quarters.

**Where it applies.** The plane pile and the cone with D1 (``s_cc = s_rr``), as above.
With D2 and D3 the O(t) solvability condition on the surface (where the first row of ``A``
vanishes), ``(3/2) sigma^2 b1 C''(U_s) = kappa b1 (C - D)`` for ``U = U_s - sigma
t^(1/2)``, has ``sigma^2 > 0`` (for D3 while ``mu_tilde < (C(U_s) - C(0))/U_s``: 1.04 at 20
degrees, 0.70 at 33, 0.49 at 45, 0.29 at 60, 0.09 at 80): ``U`` leaves its surface value
like a square root, the solution regular at the surface is unique, and ``det A < 0`` next
to the surface. It
changes sign at a characteristic through the apex, ``S*`` (0.710 for D2 and 0.679 for D3
at 33 degrees), as in the OSL cone; :func:`two_region` integrates the outer solution in
to ``S*`` and collocates the inner one, matched there (about 20 ms; below 20 degrees the
inner solution is continued from 20 degrees, :func:`_continue_two`). The direct march
converges to it at second order, and the field is smooth across ``S*`` (no kink, unlike
the OSL cone's). With ``sigma^2 <= 0`` (D3 with ``mu_tilde`` above that bound, so that
``s_cc >= s_rr`` at the surface) there is no such layer and the pair is refused.

The result is refused (``None``: the caller then falls back to the shooter) unless Newton
converged, the solution stays on the closure's branch (``psi < 45 + phi/2`` degrees),
crosses no characteristic (``det A > 0`` at every node: this is what rejects the spurious
solutions, which differ from the true one by about 1e-11 in ``s_zz(0)``) and carries the
weight to 1e-9 (a check of accuracy: every discrete solution carries it, spurious or not).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy.interpolate import CubicHermiteSpline
from scipy.linalg import solve_banded

from .system import RSF, surface_slopes

__all__: list[str] = []

_DEBUG = False
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(5)


def applies(closure, kappa, secondary) -> bool:
    """Whether :func:`ife_solution` handles this closure pair."""
    from ..constitutive.closure import IFE
    from ..constitutive.secondary import D1

    if type(closure) is not IFE:
        return False
    return kappa == 0.0 or (kappa == 1.0 and (type(secondary) is D1 or two_region_pair(secondary)))


def why_not_two_region(closure, secondary) -> str:
    """Why :func:`two_region` found nothing, for the error message."""

    _, b1, d1 = surface_slopes(closure.material)
    u_s = d1 / b1
    gap = float(closure.C(u_s)) - float(secondary.D(u_s, closure))
    if not gap > 0.0:
        return (
            f"s_cc >= s_rr at the surface (s_cc/s_zz - s_rr/s_zz = {-gap:.3g} there), so there "
            "is no square-root layer and no solution regular at the surface (for D3 keep "
            f"mu_tilde below {(float(closure.C(u_s)) - float(closure.C(0.0))) / u_s:.3g})"
        )
    return (
        "the inner collocation, from the axis to the characteristic through the apex, did "
        "not converge"
    )


def two_region_pair(secondary) -> bool:
    """IFE + D2 or D3: a characteristic through the apex (:func:`two_region`)."""
    from ..constitutive.secondary import D2, D3

    return type(secondary) in (D2, D3)


class Model:
    """Pointwise residual of the scaled ODE in the IFE variables and its derivatives.

    Unknowns ``(P, psi)``: ``s_zz = t P (1 + s cos 2psi)``, ``s_zr = t P s sin 2psi``,
    ``s_rr = t P (1 - s cos 2psi)`` (``s = sin phi``; every such state is at incipient
    failure, and ``psi`` is the major principal axis' angle to the vertical). With
    ``(Z, W, R) = (s_zz, s_zr, s_rr)/t`` the two equations of :class:`raypile.rsf.system.RSF`
    read, using ``S + t = 1``::

        E1 = W - R/c + x/2 (S W_x - R_x/c) + kappa t (R - s_cc/t)/(c S)
        E2 = Z - W/c + kappa t W/(c S) + x/2 (S Z_x - W_x/c) - 1

    (the hoop source of E1 vanishes with D1).
    """

    def __init__(self, closure, kappa, secondary=None):
        from ..constitutive.secondary import D2, D3

        m = closure.material
        self.s, self.c = m.sin_phi, m.c
        self.kappa = float(kappa)
        self.psi_star = 0.25 * math.pi + 0.5 * m.phi_rad  # the largest U: the branch's edge
        self.kind = "D1"  # s_cc = s_rr: no hoop source (also the plane pile)
        if self.kappa and type(secondary) is D2:
            self.kind = "D2"  # s_cc = the minor principal stress, t P (1 - s)
        elif self.kappa and type(secondary) is D3:
            self.kind = "D3"  # s_cc = eta3 s_zz + mu3 s_zr
            self.eta3 = float(closure.C(0.0))
            self.mu3 = float(secondary.mu_tilde)

    def hoop(self, ks, P, fields):
        """The hoop source ``H = kappa t (R - s_cc/t)/(c S)`` of E1 and its derivatives by
        ``P`` and ``psi`` (``ks = kappa t/(c S)``; ``fields`` from :meth:`fields`)."""
        (Z, W, R), dP, dpsi, (c2, s2) = fields
        if self.kind == "D1":
            zero = 0.0 * P
            return zero, zero, zero
        s = self.s
        if self.kind == "D2":  # R - P (1 - s)
            return ks * P * s * (1.0 - c2), ks * s * (1.0 - c2), ks * P * s * 2.0 * s2
        e3, m3 = self.eta3, self.mu3
        return (
            ks * (R - e3 * Z - m3 * W),
            ks * (dP[2] - e3 * dP[0] - m3 * dP[1]),
            ks * (dpsi[2] - e3 * dpsi[0] - m3 * dpsi[1]),
        )

    def fields(self, P, psi):
        """``(Z, W, R)`` and their derivatives by ``P`` and ``psi``."""
        s = self.s
        c2, s2 = np.cos(2.0 * psi), np.sin(2.0 * psi)
        sc, ss = s * c2, s * s2
        Z, W, R = P * (1.0 + sc), P * ss, P * (1.0 - sc)
        dP = (1.0 + sc, ss, 1.0 - sc)
        dpsi = (-2.0 * P * ss, 2.0 * P * sc, 2.0 * P * ss)
        return (Z, W, R), dP, dpsi, (c2, s2)

    def __call__(self, x, P, psi, Px, psix):
        """``(E, dE/d(P, psi), dE/d(P_x, psi_x))``: ``(2, n)``, ``(2, 2, n)``, ``(2, 2, n)``."""
        s, c, k = self.s, self.c, self.kappa
        ic = 1.0 / c
        S = 1.0 - x * x
        fields = self.fields(P, psi)
        (Z, W, R), dP, dpsi, (c2, s2) = fields
        # x-derivatives and their derivatives by P and psi
        Zx, Wx, Rx = (dP[i] * Px + dpsi[i] * psix for i in range(3))
        ss_psix, sc_psix = s * s2 * psix, s * c2 * psix
        Zx_P, Zx_psi = -2 * ss_psix, -2 * s * s2 * Px - 4 * P * sc_psix
        Wx_P, Wx_psi = 2 * sc_psix, 2 * s * c2 * Px - 4 * P * ss_psix
        Rx_P, Rx_psi = 2 * ss_psix, 2 * s * s2 * Px + 4 * P * sc_psix
        h = 0.5 * x
        ks = k * x * x * ic / S if k else 0.0 * x
        H, H_P, H_psi = self.hoop(ks, P, fields)
        hS = h * S
        E1 = W - R * ic + hS * Wx - h * ic * Rx + H
        E2 = Z - W * ic + ks * W + hS * Zx - h * ic * Wx - 1.0
        J = np.array(
            [
                [
                    dP[1] - dP[2] * ic + hS * Wx_P - h * ic * Rx_P + H_P,
                    dpsi[1] - dpsi[2] * ic + hS * Wx_psi - h * ic * Rx_psi + H_psi,
                ],
                [
                    dP[0] - dP[1] * ic + ks * dP[1] + hS * Zx_P - h * ic * Wx_P,
                    dpsi[0] - dpsi[1] * ic + ks * dpsi[1] + hS * Zx_psi - h * ic * Wx_psi,
                ],
            ]
        )
        Jd = np.array(
            [
                [hS * dP[1] - h * ic * dP[2], hS * dpsi[1] - h * ic * dpsi[2]],
                [hS * dP[0] - h * ic * dP[1], hS * dpsi[0] - h * ic * dpsi[1]],
            ]
        )
        return np.array([E1, E2]), J, Jd

    def stresses(self, P, psi):
        """``(s_zz, s_zr, s_rr)/t``."""
        return self.fields(P, psi)[0]

    def det(self, x, P, psi):
        """``det A`` of the ODE in ``(s_zz, s_zr)`` at these states (physical branch)."""
        Z, W, R = self.stresses(P, psi)
        S = 1.0 - x * x
        U = W / Z
        s, c = self.s, self.c
        w = np.sqrt(np.maximum(1.0 - (c * U) ** 2, 0.0))
        C = R / Z
        Cp = 2.0 * U / (s * np.where(w > 0, w, np.nan))
        return (C - U * Cp) / c**2 + S * (Cp / c - S)


def _mesh(n, s_a, x_start=0.0, S_mid=0.05):
    """Nodes in ``x = (1 - S)^(1/2)`` from ``x_start`` (the surface, or the inner end of a
    characteristic) to the axis: even in ``x`` down to ``S_mid``, then geometric in ``S``
    towards the axis (cone: the ODE's ``1/S`` terms)."""
    if s_a == 0.0:
        return np.linspace(x_start, 1.0, n)
    n_ax = n // 6
    xs = np.linspace(x_start, math.sqrt(1.0 - S_mid), n - n_ax)
    x_ax = np.sqrt(1.0 - np.geomspace(S_mid, s_a, n_ax + 1)[1:])
    return np.concatenate([xs, x_ax])


def ife_solution(closure, kappa, secondary=None, *, n=320):
    """``(pieces, S0, b0)`` of the IFE radial stress field (``S0`` the characteristic
    through the apex, ``None`` for the plane pile and D1), or ``None`` if the solvers here
    do not give a solution they can vouch for.

    IFE + D2 and D3 go to :func:`two_region`. Otherwise Newton's method starts from
    :func:`guess`; below 20 degrees, where that start is not close enough, from the
    solution at 20 degrees continued down to the angle (steps of 2.5 degrees, halved where
    Newton's method fails, each start mapped by :func:`_rescale`). If the direct start
    fails at 20 degrees or above, the same continuation runs from 30 degrees."""
    if not applies(closure, kappa, secondary):
        return None
    if kappa == 1.0 and two_region_pair(secondary):
        out = two_region(closure, secondary, n)
        if out is None and closure.material.phi_deg < 20.0:
            out = _continue_two(closure, secondary, n)
        return out
    phi = closure.material.phi_deg
    k = float(kappa)
    out = solve(closure, k, secondary, n) if phi >= 20.0 else None
    if out is None:
        out = _continue(closure, k, secondary, n, 20.0 if phi < 20.0 else 30.0)
    if out is None:
        return None
    return checked_pieces(*out[2])


def two_region(closure, secondary, n, inner=None, keep=None):
    """IFE + D2 or D3 cone: ``(pieces, S*, b0)`` or ``None``.

    Expanding the equations at the surface gives ``psi = psi_s + psi1 x + ...`` with
    ``psi1 = -sigma dpsi/dU`` and ``(3/2) sigma^2 b1 C''(U_s) = b1 (C - D)`` (the module
    docstring): every further coefficient follows from the previous ones (the double root
    of E1 makes ``psi_n`` enter at order ``n + 1`` through ``psi1 psi_n``), so the solution
    regular at the surface is unique, like the OSL cone's outer solution. It is integrated
    in from ``x = 1e-4`` (its series) as an initial-value problem in ``x`` (LSODA, rtol
    1e-10) until ``det A = 0``: a characteristic through the apex at ``S*``, which it
    reaches with a finite derivative (``S*`` by a secant on ``det A``). The inner
    solution, from the axis out to ``S*``, is the collocation of :func:`_system` with
    ``(P, psi)`` continuous at ``S*`` (``s_zz`` and ``s_zr``), and ``b0`` its unknown;
    ``inner`` (``(x, Y, b0)`` of a nearby angle) replaces its start, and ``keep`` (a list)
    receives this one's. (The other sign of ``psi1`` is no solution: at 33 degrees it meets
    ``det A = 0`` from the other side near ``S = 0.38`` and cannot be continued; at 60
    degrees with D3(-0.5) it blows up at the axis.)
    """
    from scipy.integrate import odeint

    m = closure.material
    c, s = m.c, m.sin_phi
    model = Model(closure, 1.0, secondary)
    a1, b1, d1 = surface_slopes(m)
    u_s = d1 / b1
    P_s, psi_s = 0.5 * (a1 + b1), 0.5 * math.atan2(2.0 * d1, b1 - a1)
    h = 1e-6
    cpp = (float(closure.dC(u_s + h)) - float(closure.dC(u_s - h))) / (2.0 * h)
    sigma2 = 2.0 * (float(closure.C(u_s)) - float(secondary.D(u_s, closure))) / (3.0 * cpp)
    if not sigma2 > 0.0:
        return None
    dpsi_du = (_psi_of_u(u_s + h, s) - _psi_of_u(u_s - h, s)) / (2.0 * h)
    psi1 = -math.sqrt(sigma2) * dpsi_du
    c2, s2 = math.cos(2.0 * psi_s), math.sin(2.0 * psi_s)
    P1 = psi1 * 2.0 * s * P_s * (s2 + c2 / c) / ((1.0 + s * c2) - s * s2 / c)  # Z_x = W_x/c
    kind, eta3, mu3 = model.kind, getattr(model, "eta3", 0.0), getattr(model, "mu3", 0.0)

    ic, d2 = 1.0 / c, kind == "D2"

    def rhs(x, y, cos=math.cos, sin=math.sin):
        # E(x, Y, Y_x) = E0 + Jd Y_x of Model, solved for Y_x (the hx = x/2 factored out)
        P, psi = y
        S, hx = 1.0 - x * x, 0.5 * x
        sc, ss = s * cos(2.0 * psi), s * sin(2.0 * psi)
        ks = x * x * ic / S
        H = ks * P * (s - sc) if d2 else ks * P * (1.0 - sc - eta3 * (1.0 + sc) - mu3 * ss)
        e1_ = P * (ss - (1.0 - sc) * ic) + H
        e2_ = P * (1.0 + sc - ss * ic + ks * ss) - 1.0
        j11, j12 = S * ss - (1.0 - sc) * ic, 2.0 * P * (S * sc - ss * ic)
        j21, j22 = S * (1.0 + sc) - ss * ic, -2.0 * P * (S * ss + sc * ic)
        d = hx * (j11 * j22 - j12 * j21)
        return [-(e1_ * j22 - j12 * e2_) / d, -(j11 * e2_ - j21 * e1_) / d]

    def det_a(x, P, psi):
        return model.det(np.asarray(x, dtype=float), np.asarray(P), np.asarray(psi))

    def rhs_t(y, x):
        return rhs(x, y)

    # LSODA on a grid (geometric from the surface series, then even) until det A changes
    # sign; then once more from the last node before it to the root of det A there
    x0 = 1e-4
    grid = np.unique(np.concatenate([np.geomspace(x0, 0.05, 40), np.linspace(0.05, 0.999, 250)]))
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        try:
            # in chunks, stopping at the first that crosses det A = 0 (past the
            # characteristic LSODA would labour through a singular stretch for nothing)
            Yo = np.array([[P_s + P1 * x0, psi_s + psi1 * x0]])
            for lo in range(0, grid.size - 1, 20):
                part = grid[lo : lo + 21]
                Yp = odeint(rhs_t, Yo[-1], part, rtol=1e-10, atol=1e-12)
                Yo = np.vstack([Yo, Yp[1:]])
                d = det_a(grid[: Yo.shape[0]], Yo[:, 0], Yo[:, 1])
                cross = np.nonzero(~(d < 0))[0]
                if cross.size:
                    break
            if not cross.size or cross[0] < 2:
                return None
            j = cross[0] - 1  # the last node with det A < 0
            xa, xb = grid[j], grid[j + 1]
            ya = Yo[j]

            def state(xe):
                return odeint(rhs_t, ya, [xa, xe], rtol=1e-10, atol=1e-12)[-1]

            # the root of det A along the trajectory: a Newton step from the last node
            # (where det A < 0; its slope along the trajectory), then secant steps, kept
            # between that node and the next
            def det_slope(xe, y):
                g = 1e-7
                dy = np.asarray(rhs(xe, y))
                return (float(det_a(xe + g, *(y + g * dy))) - float(det_a(xe, *y))) / g

            da = float(det_a(xa, *ya))
            x_star = min(xa - da / det_slope(xa, ya), xb)
            y_star = state(x_star)
            x_prev, d_prev = xa, da
            for _ in range(30):
                d_cur = float(det_a(x_star, *y_star))
                if d_cur == 0.0 or d_cur == d_prev:
                    break
                x_new = x_star - d_cur * (x_star - x_prev) / (d_cur - d_prev)
                x_prev, d_prev = x_star, d_cur
                x_star = min(max(x_new, xa), xb)
                y_star = state(x_star)
                if abs(x_star - x_prev) < 1e-11:  # det A is at its rounding floor here
                    break
            else:
                return None
        except (ValueError, ZeroDivisionError, OverflowError):
            return None
    # nodes up to x*, clustered towards it; there the slope is a 0/0 (a characteristic),
    # so it is extrapolated from the nodes just before
    sub = x_star - (x_star - xa) * np.geomspace(1.0, 1e-4, 12)[1:]
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        ysub = odeint(rhs_t, ya, np.concatenate([[xa], sub]), rtol=1e-10, atol=1e-12)[1:]
    xo = np.concatenate([grid[: j + 1], sub, [x_star]])
    yo = np.vstack([Yo[: j + 1], ysub, y_star])
    if not np.all(np.isfinite(yo)):
        return None
    dyo = np.array(rhs(xo[:-1], yo[:-1].T, np.cos, np.sin)).T  # the same, at every node
    lin = dyo[-1] + (dyo[-1] - dyo[-2]) * (x_star - xo[-2]) / (xo[-2] - xo[-3])
    dyo = np.vstack([dyo, lin])
    outer = CubicHermiteSpline(xo, yo, dyo, axis=0)
    P_star, psi_star = float(y_star[0]), float(y_star[1])
    S_star = 1.0 - x_star * x_star
    # the inner region: collocation from x* to the axis
    sys_ = RSF(closure, 1.0, secondary)
    s_a = sys_.s_start
    x = _mesh(n, s_a, x_star, min(0.05, 0.5 * S_star))
    t_a = 1.0 - s_a
    e0 = np.asarray(sys_.centre(0.0), dtype=float) / t_a
    e1 = np.asarray(sys_.centre(1.0), dtype=float) / t_a - e0
    if inner is None:
        b0, Y = guess(closure, 1.0, x)
    else:  # the inner solution of a nearby angle, on the same fraction of its region
        xp, Yp, b0 = inner
        xi_p = (xp - xp[0]) / (xp[-1] - xp[0])
        f = CubicHermiteSpline(xi_p, Yp[:, :2], Yp[:, 2:] * (xp[-1] - xp[0]), axis=0)
        xi = (x - x[0]) / (x[-1] - x[0])
        Y = np.empty((x.size, 4))
        Y[:, :2] = f(xi)
    # make the guess continuous with the outer solution at x*, fading towards the axis
    fade = (x[-1] - x) / (x[-1] - x_star)
    Y[:, 0] += (P_star - Y[0, 0]) * fade
    Y[:, 1] += (psi_star - Y[0, 1]) * fade
    Y[:, 2], Y[:, 3] = np.gradient(Y[:, 0], x), np.gradient(Y[:, 1], x)
    res = _newton(model, x, Y, b0, e0, e1, psi_s, interface=(P_star, psi_star))
    if res is None:
        return None
    Y, b0 = res
    if keep is not None:
        keep.append((x, Y, b0))
    return _two_pieces(model, outer, xo, x, Y, b0, S_star, s_a, sys_)


def _two_pieces(model, outer, xo, x, Y, b0, S_star, s_a, sys_):
    """Validate the two-region solution; ``(pieces, S*, b0)`` or ``None``."""
    f = CubicHermiteSpline(x, Y[:, :2], Y[:, 2:], axis=0)
    x_star = x[0]

    def inner_y(xs):
        Pp = f(xs)
        Z, W, _ = model.stresses(Pp[..., 0], Pp[..., 1])
        return Z * xs**2, W * xs**2

    def outer_y(xs):
        xs = np.asarray(xs, dtype=float)
        # beyond the first node (x < 1e-4) the series: (P, psi) linear in x
        Pp = outer(np.clip(xs, 0.0, x_star), extrapolate=True)
        Z, W, _ = model.stresses(Pp[..., 0], Pp[..., 1])
        return Z * xs**2, W * xs**2

    # the weight: int_0^1 S s_zz dS = int (1 - x^2) s_zz 2x dx = 1/6
    def gauss(fun, nodes):
        lo, hi = nodes[:-1], nodes[1:]
        xg = (0.5 * (hi - lo))[:, None] * _GAUSS_X + (0.5 * (hi + lo))[:, None]
        wg = (0.5 * (hi - lo))[:, None] * _GAUSS_W
        return float(np.sum(wg * (1.0 - xg**2) * fun(xg.ravel())[0].reshape(xg.shape) * 2.0 * xg))

    steps = np.concatenate([[0.0], xo])
    w = gauss(inner_y, x) + gauss(outer_y, steps) + b0 * s_a**2 / 2.0
    Po = outer(xo[:-1])
    det_in = model.det(x[1:], Y[1:, 0], Y[1:, 1])
    det_out = model.det(xo[:-1], Po[:, 0], Po[:, 1])
    if _DEBUG:
        print("two-region weight error", w - 1.0 / 6.0, det_in.min(), det_out.max())
    ok = (
        np.all(np.isfinite(Y))
        and abs(w - 1.0 / 6.0) < 1e-9
        and np.all(Y[:, 1] < model.psi_star * (1 - 1e-9))
        and np.all(Po[:, 1] < model.psi_star * (1 - 1e-9))
        and np.all(det_in > 0)
        and np.all(det_out < 0)
    )
    if not ok:
        return None
    x_a = x[-1]
    y_a = np.asarray(sys_.centre(b0), dtype=float)

    def f_in(S):
        S = np.asarray(S, dtype=float)
        xs = np.sqrt(np.clip(1.0 - S, 0.0, 1.0))
        y = np.array(inner_y(np.clip(xs, x_star, x_a)))
        near = S < s_a
        if np.any(near):
            lin = np.array([b0, 0.0])[:, None] + (y_a - [b0, 0.0])[:, None] * (S / s_a)
            y = np.where(near, lin, y)
        return y

    def f_out(S):
        S = np.asarray(S, dtype=float)
        return np.array(outer_y(np.sqrt(np.clip(1.0 - S, 0.0, 1.0))))

    return [(0.0, S_star, f_in), (S_star, 1.0, f_out)], S_star, float(b0)


def _continue_two(closure, secondary, n):
    """:func:`two_region` below 20 degrees from the inner solution at 20 degrees,
    continued down (steps of 2.5 degrees, halved where Newton's method fails); the outer
    solution is unique and is solved afresh at every angle."""
    from ..constitutive.closure import IFE
    from ..constitutive.material import Material
    from ..constitutive.secondary import D3, as_secondary

    phi = closure.material.phi_deg

    def pair(angle):
        if angle == phi:
            return closure, secondary
        ife = IFE(Material(angle))
        spec = D3(secondary.mu_tilde) if type(secondary) is D3 else type(secondary).__name__
        return ife, as_secondary(spec, ife)

    keep = []
    at, step = 20.0, 2.5
    if two_region(*pair(at), n, keep=keep) is None:
        return None
    out = None
    while at != phi:
        nxt = max(phi, at - step)
        trial = []
        out = two_region(*pair(nxt), n, inner=keep[-1], keep=trial)
        if out is None:
            step *= 0.5
            if step < 0.3:
                return None
            continue
        at, keep = nxt, trial
    return out


def _continue(closure, k, secondary, n, anchor):
    """Natural continuation in the angle of repose from ``anchor`` to ``closure``'s."""
    from ..constitutive.closure import IFE
    from ..constitutive.material import Material
    from ..constitutive.secondary import as_secondary

    phi = closure.material.phi_deg

    def pair(angle):
        if angle == phi:
            return closure, secondary
        ife = IFE(Material(angle))
        return ife, (as_secondary("D1", ife) if k else None)

    cl, sec = pair(anchor)
    out = solve(cl, k, sec, n)
    if out is None:
        return None
    at, prev, step = anchor, (cl, out[0], out[1]), 2.5
    while at != phi:
        nxt = max(phi, at - step) if phi < at else min(phi, at + step)
        cl, sec = pair(nxt)
        trial = solve(cl, k, sec, n, start=_rescale(prev, cl, k, n))
        if trial is None:
            step *= 0.5
            if step < 0.3:
                return None
            continue
        out, at, prev = trial, nxt, (cl, trial[0], trial[1])
    return out


def solve(closure, k, secondary, n, start=None):
    """``(Y, b0, pieces_args)`` on the mesh of ``n`` nodes, or ``None``."""

    m = closure.material
    model = Model(closure, k, secondary)
    a1, b1, d1 = surface_slopes(m)
    sys_ = RSF(closure, k, secondary)
    s_a = sys_.s_start
    x = _mesh(n, s_a)
    # the axis series is linear in b0: (s_zz, s_zr)/t = e0 + b0 e1 at S = s_a
    t_a = 1.0 - s_a
    e0 = np.asarray(sys_.centre(0.0), dtype=float) / t_a
    e1 = np.asarray(sys_.centre(1.0), dtype=float) / t_a - e0
    psi_s = 0.5 * math.atan2(2.0 * d1, b1 - a1)  # the surface state (incipient failure)
    b0, Y = guess(closure, k, x) if start is None else start
    out = _newton(model, x, Y, b0, e0, e1, psi_s)
    if out is None:
        return None
    Y, b0 = out
    return Y, b0, (model, x, Y, b0, k, s_a, sys_)


def _rescale(prev, closure, k, n):
    """A start for ``closure`` from the solution ``(closure_old, Y, b0)`` of a nearby angle:
    ``U`` scaled to the new surface value, its surface slope kept at the same fraction of
    the critical slope (see :func:`guess`), ``s_zz/t`` shifted to the new surface value."""

    old, Y, b0 = prev
    mo, m = old.material, closure.material
    x = _mesh(n, 1e-6 if k else 0.0)
    so, s = mo.sin_phi, m.sin_phi
    Zo = Y[:, 0] * (1.0 + so * np.cos(2.0 * Y[:, 1]))
    Uo = Y[:, 0] * so * np.sin(2.0 * Y[:, 1]) / Zo

    def surface(mat, cl):
        _, b1, d1 = surface_slopes(mat)
        u_s = d1 / b1
        h = 1e-6
        cpp = (float(cl.dC(u_s + h)) - float(cl.dC(u_s - h))) / (2.0 * h)
        return b1, u_s, -(mat.c**2) / (cpp * (mat.c - u_s))

    b1o, uo, crit_o = surface(mo, old)
    b1n, un, crit_n = surface(m, closure)
    S = 1.0 - x * x
    t = x * x
    slope_o = (Uo[1] - uo) / t[1]
    rho = un / uo
    U = rho * Uo + (slope_o * crit_n / crit_o - rho * slope_o) * t * S * S
    Z = Zo + (b1n - b1o) * S
    psi = _psi_of_u(U, s)
    P = Z / (1.0 + s * np.cos(2.0 * psi))
    return b0, np.stack([P, psi, np.gradient(P, x), np.gradient(psi, x)], axis=1)


def guess(closure, k, x, fraction=0.75):
    """``(b0, Y)``: a start for Newton's method.

    ``U = s_zr/s_zz`` quadratic in ``S``: 0 on the axis, ``U_s`` on the surface, with the
    surface slope ``dU/dt`` three quarters of ``-c^2/(C''(U_s) (c - U_s))``, the slope at
    which ``det A`` would change sign just inside the surface (from a start that crosses a
    characteristic there Newton's method finds no solution; the solutions have 2/3 of it
    for the plane pile and 0.774 for the cone). ``s_zz/t`` is
    linear in ``S`` from ``b0`` to ``b1``, and ``b0`` gives the axis series the guessed
    slope of ``U``."""

    m = closure.material
    c, s = m.c, m.sin_phi
    _, b1, d1 = surface_slopes(m)
    u_s = d1 / b1
    h = 1e-6
    cpp = (float(closure.dC(u_s + h)) - float(closure.dC(u_s - h))) / (2.0 * h)
    slope = -fraction * c * c / (cpp * (c - u_s))  # dU/dt on the surface
    B = -(u_s + slope)
    A = u_s - B  # U = A S + B S^2
    b0 = c / (c + (1.0 + k) * A)
    S = 1.0 - x * x
    U = A * S + B * S * S
    Z = b0 + (b1 - b0) * S
    psi = _psi_of_u(U, s)
    P = Z / (1.0 + s * np.cos(2.0 * psi))
    Y = np.stack([P, psi, np.gradient(P, x), np.gradient(psi, x)], axis=1)
    return b0, Y


def _psi_of_u(U, s):
    """The principal angle of an incipient-failure state with ``s_zr/s_zz = U`` (the
    branch of the IFE closure: ``psi < 45 + phi/2`` degrees)."""
    return 0.5 * (np.arctan(U) + np.arcsin(np.clip(U / (s * np.sqrt(1.0 + U * U)), -1.0, 1.0)))


def _system(model, x, e0, e1, psi_s, interface=None):
    """``(residual, admissible)`` of the collocation equations on the nodes ``x``.

    Rows: 0 the surface's O(x) condition (the x-derivative of ``E2`` there,
    ``Z_x = W_x/c``); node ``i``: ``1 + 4i``, ``2 + 4i``; interval ``i``: ``3 + 4i``,
    ``4 + 4i``; the axis series: ``4N - 1``, ``4N``. On the surface node ``E1`` has the
    surface state as a double root (the surface line touches the yield locus), so its
    Jacobian vanishes there: it is replaced by ``psi = psi_s``.
    Columns: ``(P, psi, P_x, psi_x)`` of node ``i`` at ``4i``...; ``b0`` last.

    With ``interface = (P*, psi*)`` the first node is instead the inner end of a
    characteristic through the apex (``det A = 0``; :func:`two_region`): rows 0 and 1
    fix ``(P, psi)`` there, and only ``E2`` of the node's (singular) equations is kept.
    """
    N = x.size
    h = np.diff(x)
    nunk = 4 * N + 1
    xm = 0.5 * (x[:-1] + x[1:])
    node = 4 * np.arange(N)
    c = model.c

    def midpoints(Y):
        ym = 0.5 * (Y[:-1, :2] + Y[1:, :2]) + (h / 8.0)[:, None] * (Y[:-1, 2:] - Y[1:, 2:])
        dym = (1.5 / h)[:, None] * (Y[1:, :2] - Y[:-1, :2]) - 0.25 * (Y[:-1, 2:] + Y[1:, 2:])
        return ym, dym

    def residual(Y, b0, jac):
        ym, dym = midpoints(Y)
        Rn, Jyn, Jdn = model(x, Y[:, 0], Y[:, 1], Y[:, 2], Y[:, 3])
        Rm, Jym, Jdm = model(xm, ym[:, 0], ym[:, 1], dym[:, 0], dym[:, 1])
        # the midpoint rows are scaled by h (their Jacobian has 1/h terms): the residual's
        # rounding floor stays near 1e-15 on any mesh, so it can serve as a merit function
        Rm, Jym, Jdm = Rm * h, Jym * h, Jdm * h
        (Z0, W0, _), dP0, dpsi0, _ = model.fields(Y[0, 0], Y[0, 1])
        (Za, Wa, _), dPa, dpsia, _ = model.fields(Y[-1, 0], Y[-1, 1])
        F = np.empty(nunk)
        F[1 : 4 * N : 4], F[2 : 4 * N : 4] = Rn
        F[3 : 4 * N - 2 : 4], F[4 : 4 * N - 2 : 4] = Rm
        # the surface: Z_x - W_x/c = 0 and psi = psi_s
        Px, psix = Y[0, 2], Y[0, 3]
        if interface is None:
            F[0] = (dP0[0] - dP0[1] / c) * Px + (dpsi0[0] - dpsi0[1] / c) * psix
            F[1] = Y[0, 1] - psi_s
        else:
            F[0], F[1] = Y[0, 0] - interface[0], Y[0, 1] - interface[1]
        F[4 * N - 1] = Za - e0[0] - b0 * e1[0]
        F[4 * N] = Wa - e0[1] - b0 * e1[1]
        if not jac:
            return F, None
        ab = np.zeros((9, nunk))  # l = u = 4: ab[4 + i - j, j] = J[i, j]

        def put(rows, cols, vals):
            ab[4 + rows - cols, cols] = vals

        iv = node[:-1]
        for i in range(2):
            for j in range(2):
                put(node + 1 + i, node + j, Jyn[i, j])
                put(node + 1 + i, node + 2 + j, Jdn[i, j])
                put(iv + 3 + i, iv + j, 0.5 * Jym[i, j] - (1.5 / h) * Jdm[i, j])
                put(iv + 3 + i, iv + 4 + j, 0.5 * Jym[i, j] + (1.5 / h) * Jdm[i, j])
                put(iv + 3 + i, iv + 2 + j, (h / 8.0) * Jym[i, j] - 0.25 * Jdm[i, j])
                put(iv + 3 + i, iv + 6 + j, -(h / 8.0) * Jym[i, j] - 0.25 * Jdm[i, j])
        P0, psi0, s = Y[0, 0], Y[0, 1], model.s
        c2, s2 = math.cos(2.0 * psi0), math.sin(2.0 * psi0)
        # d/dP and d/dpsi of (dZ/dP - dW/dP / c) Px + (dZ/dpsi - dW/dpsi / c) psix
        g_P = (-2 * s * s2 - 2 * s * c2 / c) * psix
        g_psi = (-2 * s * s2 - 2 * s * c2 / c) * Px + (
            -4 * s * P0 * c2 + 4 * s * P0 * s2 / c
        ) * psix
        row0 = [g_P, g_psi, dP0[0] - dP0[1] / c, dpsi0[0] - dpsi0[1] / c]
        if interface is not None:
            row0 = [1.0, 0.0, 0.0, 0.0]
        put(np.zeros(4, int), np.arange(4), row0)
        put(np.ones(4, int), np.arange(4), [0.0, 1.0, 0.0, 0.0])
        ra, ca = np.array([4 * N - 1, 4 * N]), node[-1]
        put(ra, np.array([ca, ca]), [dPa[0], dPa[1]])
        put(ra, np.array([ca + 1, ca + 1]), [dpsia[0], dpsia[1]])
        put(ra, np.array([nunk - 1, nunk - 1]), -e1)
        return F, ab

    def admissible(Y):
        ym, _ = midpoints(Y)
        return bool(np.all(Y[:, 0] > 0) and np.all(ym[:, 0] > 0))

    return residual, admissible


def _newton(model, x, Y, b0, e0, e1, psi_s, iters=30, interface=None):
    """Newton's method on the collocation equations; ``(Y, b0)`` or ``None``."""
    residual, admissible = _system(model, x, e0, e1, psi_s, interface)
    N = x.size
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        F, ab = residual(Y, b0, True)
        f0 = np.linalg.norm(F)
        for _ in range(iters):
            if np.max(np.abs(F)) < 1e-12:
                return Y, b0
            try:
                dx = solve_banded((4, 4), ab, -F)
            except (ValueError, np.linalg.LinAlgError):
                return None
            lam = 1.0
            for _ in range(30):  # damped: keep P > 0 and reduce the residual
                Yn = Y + lam * dx[:-1].reshape(N, 4)
                if admissible(Yn):
                    # the full step's Jacobian is the next iteration's if it is taken
                    Fn, abn = residual(Yn, b0 + lam * dx[-1], lam == 1.0)
                    fn = np.linalg.norm(Fn)
                    if np.isfinite(fn) and fn <= (1.0 - lam / 4.0) * f0:
                        break
                lam *= 0.5
            else:
                return None
            Y, b0 = Yn, b0 + lam * dx[-1]
            step = lam * float(np.max(np.abs(dx)))
            if _DEBUG:
                print("  newton", f0, lam, step, b0)
            F, ab = (Fn, abn) if abn is not None else residual(Y, b0, True)
            f0 = fn
            if step < 1e-9 and np.max(np.abs(F)) < 1e-9:  # at the rounding floor
                return Y, b0
    return None


def checked_pieces(model, x, Y, b0, k, s_a, sys_):
    """Validate the collocation solution; wrap it as a piecewise dense solution of S."""
    f = CubicHermiteSpline(x, Y[:, :2], Y[:, 2:], axis=0)

    def szz_szr(xs):
        Pp = f(xs)
        Z, W, _ = model.stresses(Pp[..., 0], Pp[..., 1])
        return Z * xs**2, W * xs**2

    # the weight int_0^1 S^k s_zz dS = int_0^1 (1 - x^2)^k s_zz 2x dx: 1/2 or 1/6
    lo, hi = x[:-1], x[1:]
    xg = (0.5 * (hi - lo))[:, None] * _GAUSS_X + (0.5 * (hi + lo))[:, None]
    wg = (0.5 * (hi - lo))[:, None] * _GAUSS_W
    w = float(np.sum(wg * (1.0 - xg**2) ** k * szz_szr(xg)[0] * 2.0 * xg))
    w += b0 * s_a ** (k + 1) / (k + 1)  # the sliver S < s_a
    werr = w - (1.0 / 6.0 if k else 0.5)
    det = model.det(x[1:], Y[1:, 0], Y[1:, 1])
    if _DEBUG:
        print(
            "weight error",
            werr,
            "min det/t",
            np.min(det / x[1:] ** 2),
            "max psi/psi*",
            np.max(Y[:, 1]) / model.psi_star,
        )
    ok = (
        np.all(np.isfinite(Y))
        and abs(werr) < 1e-9
        and np.all(Y[:, 1] < model.psi_star * (1 - 1e-9))
        and np.all(det > 0)
    )
    if not ok:
        return None
    x_a = x[-1]
    y_a = np.asarray(sys_.centre(b0), dtype=float)

    def sol(S, _f=szz_szr):
        S = np.asarray(S, dtype=float)
        xs = np.sqrt(np.clip(1.0 - S, 0.0, 1.0))
        y = np.array(_f(np.minimum(xs, x_a)))
        near = S < s_a  # between the axis and the first node: the series
        if np.any(near):
            lin = np.array([b0, 0.0])[:, None] + (y_a - [b0, 0.0])[:, None] * (S / s_a)
            y = np.where(near, lin, y)
        return y

    return [(0.0, 1.0, sol)], None, float(b0)
