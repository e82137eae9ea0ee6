"""Radial stress fields of the normal 2D pile (paper Secs. 2.3-2.8).

With RSF scaling ``sigma_ij = rho g z s_ij(S)``, ``S = r/(c z)``, the stress equations become
the ODEs (eq. (eqDE))::

    s_rr'/c + s_zr - S s_zr' = 0
    s_zr'/c + s_zz - S s_zz' = 1

closed by ``s_rr = s_zz C(U)``, ``U = s_zr/s_zz``, and solved here numerically for any
closure (eq. (eqRK)). Two singular points matter:

* the characteristic through the apex (``det = 0`` of eq. (eqRK); ``S0 = c1/c`` for OSL),
  where the solution has a kink. The outer solution is integrated in from the IFS surface
  up to that point; the inner one is shot from the centreline (``s_zr(0) = 0``) and matched
  to it there, never stepping across.
* the free surface itself for IFE (a slip line, so a characteristic). Then the axis and the
  surface conditions are imposed together: :mod:`raypile.rsf.bvp` solves the ODEs as a
  boundary-value problem by collocation (about 10 ms). If it cannot vouch for its result
  the solution is shot from the centre instead, bisecting ``s_zz(0)`` between trajectories
  that reach the edge of the closure's domain and trajectories that hit ``det = 0``, until
  it reaches the surface (2-3 s, and less accurate above 50 degrees).

:func:`closed_form` gives the exact piecewise-linear OSL solution (ERRATA item 1).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..constitutive.closure import FPA, OSL, Closure, is_plain_osl
from ..core.deprecation import renamed
from ..core.errors import (
    WEIGHT_TOL,
    AccuracyWarning,
    ConvergenceError,
    InputTypeError,
    InvalidInputError,
)
from ..core.stress import psi as _psi
from ..core.stress import upsilon as _upsilon
from ..core.validation import method_name, real_array
from . import bvp
from .system import RSF, RTOL, surface_slopes

__all__ = ["Profile", "normal_profile", "closed_form"]


@dataclass(frozen=True)
class Profile:
    """Scaled stresses of a normal pile along ``S = r/(c z)`` (``0 <= S <= 1``).

    Attributes
    ----------
    S, szz, sxz, srr : ndarray
        ``s_ij = sigma_ij / (rho g z)``, with ``r = x`` on the right of the centreline and
        ``srr`` the horizontal stress ``sxx``. ``sxz >= 0`` in the right half (the shear
        of :class:`~raypile.Stress`; ``szr`` is its deprecated spelling).
    upsilon : ndarray
        Coulomb yield function ``R/(P sin phi)``.
    psi : ndarray
        Angle of the major principal axis to the vertical, degrees.
    S0 : float or None
        The characteristic through the apex, if the solution has one (a kink for OSL,
        BCC and FPA; IFE + D2 and D3 cones cross it smoothly).
    b0 : float
        ``s_zz(0)``.
    error : float
        Weight error of the solution: ``int_0^1 s_zz dS - 1/2`` (the half pile's weight),
        integrated to 1e-13. 0 for the closed form; below ``1e-9`` for every solver but the
        IFE centre shooter, which answers only where the collocation cannot vouch for its
        result, and then says so with an :class:`~raypile.AccuracyWarning`.

    Examples
    --------
    The FPA pile at ``phi = 30`` degrees: a dip ``s_zz(0) = 0.5`` under the apex, the
    kink at ``S0 = tan(psi)/cot(phi) = 1/3``, principal axes fixed at ``psi = 30`` degrees
    off the centreline and incipient failure outside the kink:

    >>> import raypile as rp
    >>> prof = rp.normal_profile(rp.FPA(rp.Material(30)), [0.0, 1 / 6, 1 / 3, 2 / 3])
    >>> round(prof.b0, 6), round(prof.S0, 6)
    (0.5, 0.333333)
    >>> [round(float(v), 6) for v in prof.szz]
    [0.5, 0.666667, 0.833333, 0.416667]
    >>> [round(float(a), 6) for a in prof.psi[1:]]
    [30.0, 30.0, 30.0]
    >>> [round(float(u), 6) for u in prof.upsilon[2:]]
    [1.0, 1.0]
    """

    S: np.ndarray
    szz: np.ndarray
    sxz: np.ndarray
    srr: np.ndarray
    upsilon: np.ndarray
    psi: np.ndarray
    S0: float | None
    b0: float
    error: float = 0.0

    szr = renamed(
        "sxz", "one shear name per geometry: sxz for plane piles, srz for solids of revolution"
    )


def check_args(closure, S):
    if not isinstance(closure, Closure):
        raise InputTypeError(
            f"closure must be a raypile closure (IFE, BCC, FPA, OSL), got {type(closure).__name__}."
        )
    S = real_array(S, "S")
    if np.any(S < 0):
        raise InvalidInputError(
            "S = r/(c z) is a distance from the centreline: it cannot be negative."
        )
    return S


def derived_fields(closure, S, szz, szr, surface_from=None):
    """``(U, szz, szr, srr, upsilon, psi)`` from ``s_zz`` and ``s_zr`` along ``S``.

    Stresses are zero and ratios NaN outside the pile (``S > 1``). On the surface the
    stresses vanish, so ``upsilon`` and ``psi`` take their IFS limits there (Sec. 2.4): at
    ``S = 1``, and also for ``S > surface_from`` when given (noisy marched stresses).
    """
    m = closure.material
    a1, b1, d1 = surface_slopes(m)
    out = S > 1.0
    with np.errstate(invalid="ignore", divide="ignore"):
        U = np.where(szz != 0, szr / np.where(szz != 0, szz, 1.0), d1 / b1)
    srr = szz * closure.C(U)
    szz, szr, srr = (np.where(out, 0.0, a) for a in (szz, szr, srr))
    edge = np.isclose(S, 1.0, rtol=0, atol=1e-15)
    if surface_from is not None:
        edge = edge | (S > surface_from)
    ups = np.where(edge, _upsilon(b1, d1, a1, m.phi_deg), _upsilon(szz, szr, srr, m.phi_deg))
    ang = np.where(edge, _psi(b1, d1, a1), _psi(szz, szr, srr))
    return U, szz, szr, srr, np.where(out, np.nan, ups), np.where(out, np.nan, ang)


def _finish(closure, S, szz, szr, S0, b0, error=0.0):
    _, szz, szr, srr, ups, ang = derived_fields(closure, S, szz, szr)
    return Profile(S, szz, szr, srr, ups, ang, S0, b0, error)


def closed_form(closure: OSL, S) -> Profile:
    """Exact OSL (and BCC, FPA) solution, eqs. (eqoutside) and corrected (eqinside).

    Outer region ``S0 <= S <= 1``: ``szz = s* (c - mu)(1 - S)``, ``szr = s* eta (1 - S)``.
    Inner region: ``szz = s* (c - c1)(c1 - mu S)/c1``, ``szr = s* eta (c - c1) S/c1``, with
    ``s* = c/(c^2 - mu c - eta)`` and ``S0 = c1/c``.

    Parameters
    ----------
    closure : OSL
        OSL, BCC or FPA.
    S : array_like
        Points ``S >= 0``; for ``S > 1`` (outside the pile) stresses are 0.

    Returns
    -------
    Profile

    Examples
    --------
    BCC at ``phi = 30`` degrees: ``s_zz`` is flat inside the kink ``S0 = 1/sqrt(5)`` and
    linear outside, so the trapezoid rule on ``[0, S0, 1]`` is exact and gives the weight
    of the half pile, 1/2. The RSF ODE agrees:

    >>> import numpy as np
    >>> import raypile as rp
    >>> bcc = rp.BCC(rp.Material(30))
    >>> prof = rp.closed_form(bcc, [0.0, bcc.S0, 1.0])
    >>> [round(float(v), 6) for v in prof.szz], round(prof.S0, 6)
    ([0.690983, 0.690983, 0.0], 0.447214)
    >>> round(float(np.trapezoid(prof.szz, prof.S)), 9)
    0.5
    >>> ode = rp.normal_profile(bcc, prof.S)
    >>> bool(np.allclose(ode.szz, prof.szz, atol=1e-8))
    True
    """
    S = check_args(closure, S)
    if not isinstance(closure, OSL):
        raise InputTypeError(
            f"closed_form needs an OSL closure (OSL, BCC, FPA), not {closure.name}."
        )
    c, eta, mu, c1 = closure.material.c, closure.eta, closure.mu, closure.c1
    s = c / (c * c - mu * c - eta)
    S0 = c1 / c
    inner = S < S0
    szz = np.where(inner, s * (c - c1) * (c1 - mu * S) / c1, s * (c - mu) * (1.0 - S))
    szr = np.where(inner, s * eta * (c - c1) * S / c1, s * eta * (1.0 - S))
    return _finish(closure, S, szz, szr, S0, s * (c - c1))


def _event(fun):
    fun.terminal = True
    return fun


_CACHE: dict = {}


def _cache_key(closure, kappa, secondary):
    """Exact parameters, not the rounded repr: a sweep over eta in steps of 1e-7 must not
    share solutions."""

    from ..constitutive.closure import BCC, IFE
    from ..constitutive.secondary import D1, D2, D3

    def params(obj):
        if obj is None:
            return None
        if type(obj) not in (OSL, BCC, FPA, IFE, D1, D2, D3):
            return (type(obj), obj)  # a user's class: its own object (its parameters unknown)
        vals = tuple(getattr(obj, a) for a in ("eta", "mu", "mu_tilde", "form") if hasattr(obj, a))
        mat = getattr(obj, "material", None)
        return (type(obj), vals, getattr(mat, "phi_deg", None))

    return (params(closure), float(kappa), params(secondary))


@dataclass(frozen=True)
class RSFSolution:
    """A radial stress field: dense pieces, kink, axis value, and how well it carries the
    weight. Unpacks as ``pieces, S0, b0``.

    Attributes
    ----------
    pieces : list of (S_lo, S_hi, callable)
        ``callable(S)`` gives ``(s_zz, s_zr)`` on ``S_lo <= S <= S_hi``.
    S0 : float or None
        The characteristic through the apex, if the solution has one.
    b0 : float
        ``s_zz(0)``.
    method : str
        ``'osl-cone'`` (the OSL cone in two regions), ``'collocation'`` (IFE, plane or
        cone, :mod:`raypile.rsf.bvp`) or ``'shooting'`` (integration from the surface, or the
        centre shooter for IFE where the collocation cannot vouch for its result).
    error : float
        :func:`weight_error` of the solution.
    weight : float
        The exact weight it should carry, ``1/(2 + kappa)``.
    """

    pieces: list
    S0: float | None
    b0: float
    method: str
    error: float

    def __iter__(self):
        return iter((self.pieces, self.S0, self.b0))

    def __getitem__(self, i):
        return (self.pieces, self.S0, self.b0)[i]

    weight: float = 0.5

    def warn_if_inaccurate(self, what, stacklevel=3):
        """An :class:`~raypile.AccuracyWarning` if the relative weight error exceeds
        ``WEIGHT_TOL``."""
        rel = abs(self.error) / self.weight
        if rel > WEIGHT_TOL:
            warnings.warn(
                f"{what} was solved by {self.method}, which carries the weight to a relative "
                f"{rel:.2g} only (error {self.error:.3g} in the scaled integral); the "
                "result's error field holds it.",
                AccuracyWarning,
                stacklevel=stacklevel + 1,
            )


def weight_error(pieces, S0, kappa):
    """``(1 + kappa) int_0^1 S^kappa s_zz dS - 1/(2 + kappa)``: how far a radial stress field
    misses the weight (the half pile's for ``kappa = 0``, the cone's ``1/3`` for 1).

    Integrated in ``x = (1 - S)^(1/2)``, in which IFE solutions are smooth at the surface,
    by 12-point Gauss-Legendre on 64 panels between the pieces' ends and the kink (to about
    1e-13).
    """
    ends = [0.0, 1.0] + ([S0] if S0 else [])
    ends += [e for lo, hi, _ in pieces for e in (lo, hi)]
    xs = np.unique(np.sqrt(np.clip(1.0 - np.asarray(ends, dtype=float), 0.0, 1.0)))
    panels = np.concatenate([np.linspace(a, b, 65)[:-1] for a, b in zip(xs[:-1], xs[1:])])
    panels = np.append(panels, xs[-1])
    lo, hi = panels[:-1, None], panels[1:, None]
    g, w = _GAUSS12
    x = (0.5 * (lo + hi) + 0.5 * (hi - lo) * g).ravel()
    S = 1.0 - x * x
    szz = evaluate_pieces(pieces, S)[0]
    f = (1.0 + kappa) * S**kappa * szz * 2.0 * x
    return float(np.sum((0.5 * (hi - lo) * w).ravel() * f) - 1.0 / (2.0 + kappa))


_GAUSS12 = np.polynomial.legendre.leggauss(12)


def clear_cache():
    """Forget the radial stress fields solved so far (each closure pair is solved once)."""
    _CACHE.clear()


def ode_solution(closure, kappa=0.0, secondary=None) -> RSFSolution:
    """The radial stress field of ``closure`` (and ``secondary`` for a cone, ``kappa = 1``),
    cached, with the method that found it and its weight error."""
    key = _cache_key(closure, kappa, secondary)
    if key not in _CACHE:
        if len(_CACHE) > 64:
            _CACHE.clear()
        method = "osl-cone"
        sol = osl_cone(closure, secondary) if kappa == 1.0 else None
        if sol is None:  # IFE: collocation (plane, D1) or two regions (D2, D3), 10-20 ms
            method = "collocation"
            sol = bvp.ife_solution(closure, kappa, secondary)
        if sol is None and bvp.applies(closure, kappa, secondary) and kappa == 1.0:
            if bvp.two_region_pair(secondary):  # the shooter cannot pass S* either
                raise ConvergenceError(
                    f"the two-region RSF solution of IFE + {secondary!r} (phi = "
                    f"{closure.material.phi_deg:g} deg) was not found: "
                    f"{bvp.why_not_two_region(closure, secondary)}; rp.march_cone solves the "
                    "cone's stress equations directly."
                )
        if sol is None:
            method = "shooting"
            sol = general_solution(RSF(closure, kappa, secondary))
        pieces, S0, b0 = sol
        _CACHE[key] = RSFSolution(
            pieces, S0, b0, method, weight_error(pieces, S0, kappa), 1.0 / (2.0 + kappa)
        )
    return _CACHE[key]


def _nodes(*grids):
    """Sorted union of ``grids`` without near-duplicates (LSODA refuses output times a
    rounding apart)."""
    g = np.unique(np.concatenate(grids))
    keep = np.concatenate([[True], np.diff(g) > 1e-12])
    return g[keep]


def osl_cone(closure, secondary, n=400):
    """The cone of an OSL primary with D1, D2 or D3, fast (about 10 ms): ``None`` if it
    does not apply (then the general solver runs).

    For OSL ``C - U C' = eta`` and ``C' = mu``, so ``det A = eta/c^2 + S (mu/c - S)``
    vanishes at ``S0 = v_plus / c``: the characteristic through the apex is known in closed
    form and no event location is needed. The outer region is integrated from the IFS
    surface in to ``S0`` and the inner one from the axis (its regular series) out to it,
    both by LSODA (rtol 1e-10) on grids clustered geometrically at ``S0`` (where the outer
    solution's derivative is singular) and at the axis; ``s_zz`` is matched at ``S0``. With D1 or D3
    the ODE is linear, so two inner shots give the match exactly; with D2 a secant
    iteration converges in a few more. Each region is then a cubic Hermite interpolant of
    the nodes, with the ODE's own derivatives (agreeing with the adaptive DOP853 solution
    to 2e-10).
    """
    from scipy.integrate import odeint
    from scipy.interpolate import CubicHermiteSpline

    from ..constitutive.secondary import D1, D2, D3

    if not is_plain_osl(closure):
        return None
    kinds = {D1: "D1", D2: "D2", D3: "D3"}
    if type(secondary) not in kinds:
        return None
    name = kinds[type(secondary)]
    m = closure.material
    c = m.c
    eta, mu = float(closure.eta), float(closure.mu)
    S0 = float(closure.right_medium.v_plus) / c
    if not 0.0 < S0 < 1.0 - 1e-6:
        return None
    a11, a22 = eta / c, 1.0 / c
    if name == "D2":

        def gap(p, q):  # p (C - D)
            U = q / p if p != 0.0 else 0.0
            C = eta + mu * U
            return p * (C - (1.0 + C) / 2.0 + math.sqrt((1.0 - C) ** 2 / 4.0 + U * U))
    else:
        g = mu - (mu if name == "D1" else float(secondary.mu_tilde))

        def gap(p, q):
            return g * q

    def rhs(y, S):
        p, q = y
        a12 = mu / c - S
        r1 = -q - gap(p, q) / (c * S)
        r2 = 1.0 - p - q / (c * S)
        d = a11 * a22 + a12 * S
        return [(r1 * a22 - a12 * r2) / d, (a11 * r2 + S * r1) / d]

    def run(y0, grid):
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            y, info = odeint(rhs, y0, grid, rtol=1e-10, atol=1e-13, full_output=True)
        if info["message"] != "Integration successful." or not np.all(np.isfinite(y)):
            raise ConvergenceError("the fast OSL cone integration failed")
        return y

    def derivs(Y, grid):
        # the right-hand side at every node at once (as rhs, in numpy)
        p, q, S = Y[:, 0], Y[:, 1], grid
        if name == "D2":
            with np.errstate(all="ignore"):
                U = np.where(p != 0.0, q / np.where(p != 0.0, p, 1.0), 0.0)
            C = eta + mu * U
            gp = p * (C - (1.0 + C) / 2.0 + np.sqrt((1.0 - C) ** 2 / 4.0 + U * U))
        else:
            gp = g * q
        a12 = mu / c - S
        r1 = -q - gp / (c * S)
        r2 = 1.0 - p - q / (c * S)
        d = a11 * a22 + a12 * S
        return np.stack([(r1 * a22 - a12 * r2) / d, (a11 * r2 + S * r1) / d], axis=1)

    try:
        _, b1, d1 = surface_slopes(m)
        eps = delta = 1e-7
        span = 1.0 - eps - S0
        geo = S0 + delta * (span / delta) ** np.linspace(0.0, 1.0, n // 2)
        So = _nodes(np.linspace(S0 + delta, 1.0 - eps, n), geo)[::-1]
        Yo = run([b1 * eps, d1 * eps], So)
        dYo = derivs(Yo, So)
        p0 = Yo[-1, 0] - delta * dYo[-1, 0]
        sys_ = RSF(closure, 1.0, secondary)
        d = sys_.s_start
        Si = _nodes(
            np.linspace(d, S0 - delta, n),
            S0 - delta * ((S0 - delta - d) / delta) ** np.linspace(0.0, 1.0, n // 2),
            d * ((S0 - delta) / d) ** np.linspace(0.0, 1.0, n // 4),
        )
        Si = Si[(Si >= d) & (Si <= S0 - delta)]

        def shoot(b0):
            Y = run(sys_.centre(b0), Si)
            return Y[-1, 0] + delta * rhs(Y[-1], Si[-1])[0] - p0, Y

        b0, Yi = _secant_match(shoot, p0, 1e-11, 40)
        dYi = derivs(Yi, Si)
        yc = sys_.centre(b0)
        nodes = np.concatenate([[0.0], Si])
        vals = np.vstack([[b0, 0.0], Yi])
        slopes = np.vstack([[(yc[0] - b0) / d, yc[1] / d], dYi])
        inner = CubicHermiteSpline(nodes, vals, slopes, axis=0)
        outer = CubicHermiteSpline(So[::-1], Yo[::-1], dYo[::-1], axis=0)
        # the cone's weight, int_0^1 S s_zz dS = 1/6, from the nodes (Hermite-exact for
        # S s_zz): a trajectory through a singular point that LSODA stepped over does not
        # carry it, and then the general solver decides
        w = 0.0
        for x, y, dy, a, b in (
            (nodes, vals, slopes, 0.0, S0),
            (So[::-1], Yo[::-1], dYo[::-1], S0, 1.0),
        ):
            f = CubicHermiteSpline(x, x * y[:, 0], y[:, 0] + x * dy[:, 0])
            w += float(f.integrate(a, b))  # over the piece (its ends extrapolated)
        if not (np.all(np.isfinite(vals)) and abs(w - 1.0 / 6.0) < 1e-8):
            return None
    except (ConvergenceError, ValueError, ZeroDivisionError, OverflowError):
        return None

    def f_in(S, _f=inner):
        return _f(np.asarray(S, dtype=float)).T

    def f_out(S, _f=outer):
        return _f(np.asarray(S, dtype=float)).T

    return [(0.0, S0, f_in), (S0, 1.0, f_out)], S0, b0


def general_solution(sys_):
    """Piecewise dense solution: list of ``(S_lo, S_hi, callable)`` and ``(S0, b0)``."""
    closure = sys_.cl
    m = closure.material
    a1, b1, d1 = surface_slopes(m)
    eps = 1e-7
    y_surf = [b1 * eps, d1 * eps]
    surface_singular = abs(sys_.det(1.0 - eps, y_surf)) < 1e-4

    def det_event(S, y):
        return sys_.det(S, y)

    if not surface_singular:
        outer = sys_.solve((1.0 - eps, 0.0), y_surf, [_event(det_event)])
        if outer.status == 1 and outer.t_events[0].size:
            S0 = float(outer.t_events[0][0])
            p0 = float(outer.sol(S0)[0])
            inner, b0 = _match_inner(sys_, S0, p0)
            pieces = [(0.0, S0, inner), (S0, 1.0, outer.sol)]
            return pieces, S0, b0
        if outer.status != 0:
            raise ConvergenceError(f"the RSF integration from the surface failed: {outer.message}")
        q0 = float(outer.y[1, -1])
        if abs(q0) > 1e-6 or sys_.kappa:
            raise ConvergenceError(
                f"integrating {closure.name} in from the surface reaches S = 0 with "
                f"s_zr = {q0:.3g} "
                "instead of 0 and meets no characteristic on the way; no RSF solution."
            )
        return [(0.0, 1.0, outer.sol)], None, float(outer.y[0, -1])
    return shoot_from_centre(sys_, b1)


def _secant_match(end, p0, rtol, iters):
    """``(b0, payload)`` with ``end(b0) = (miss, payload)`` and ``miss`` within ``rtol`` of
    ``max(1, |p0|)``: a secant iteration on the axis value ``b0`` that matches ``s_zz = p0``
    at the kink (exact in two steps for linear closures)."""
    b_a, b_b = 0.9 * p0, 1.1 * p0
    f_a, _ = end(b_a)
    for _ in range(iters):
        f_b, payload = end(b_b)
        if abs(f_b) < rtol * max(1.0, abs(p0)):
            return float(b_b), payload
        if f_b == f_a:
            raise ConvergenceError("matching the inner RSF solution at the kink stalled.")
        b_a, b_b, f_a = b_b, b_b - f_b * (b_b - b_a) / (f_b - f_a), f_b
    raise ConvergenceError("matching the inner RSF solution at the kink did not converge.")


def _match_inner(sys_, S0, p0, delta=1e-7):
    """Shoot from the centreline to the kink at ``S0`` and match ``s_zz`` there."""

    def end(b0):
        sol = sys_.solve((sys_.s_start, S0 - delta), sys_.centre(b0))
        if sol.status != 0:
            raise ConvergenceError(f"inner RSF integration failed at b0 = {b0:g}: {sol.message}")
        y = sol.y[:, -1]
        dy = sys_.rhs(S0 - delta, y)
        return y[0] + delta * dy[0] - p0, sol

    b_b, sol = _secant_match(end, p0, 1e-14, 60)

    S_end = S0 - delta

    def inner(S, _sol=sol):
        S = np.asarray(S, dtype=float)
        y = _sol.sol(np.minimum(S, S_end))
        ye = _sol.sol(S_end)
        slope = (ye - _sol.sol(S_end - 1e-4)) / 1e-4
        return (
            np.where(S > S_end, ye[:, None] + slope[:, None] * (S - S_end), y) if y.ndim > 1 else y
        )

    return inner, float(b_b)


def shoot_from_centre(sys_, b1):
    """Bisection on ``s_zz(0)`` for closures whose free surface is a characteristic (IFE)."""
    U_max = sys_.U_max

    def run(b0, rtol=1e-10):
        def det(S, y):
            d = sys_.det(S, y) if y[0] > 0 else math.nan
            return d if math.isfinite(d) else 1.0  # NaN only past the domain edge

        def room(S, y):
            u = abs(y[1] / y[0]) if y[0] > 0 else math.inf
            return U_max * (1 - 1e-9) - u if math.isfinite(u) else -1.0

        def positive(S, y):
            return y[0] if math.isfinite(y[0]) else -1.0

        evs = [_event(positive), _event(det)]
        if math.isfinite(U_max):
            evs.append(_event(room))
        return sys_.solve((sys_.s_start, 1.0), sys_.centre(b0), evs, rtol=rtol)

    def too_small(sol):
        # ran out of the closure's domain or of s_zz before meeting a characteristic
        return not (sol.t_events[1].size > 0)

    # b0 = 1 is the lithostatic state (s_zr = 0), which meets det = 0 at sqrt(C(0))/c;
    # walk down until a trajectory runs out of room before meeting a characteristic
    hi, lo = 1.0, 0.9
    s_lo = run(lo)
    while not too_small(s_lo):
        hi, lo = lo, lo * 0.9
        if lo < 1e-4:
            raise ConvergenceError(
                "could not bracket the centre value s_zz(0) of the RSF solution."
            )
        s_lo = run(lo)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if hi - lo < 1e-12 * hi:
            break
        try:
            s_mid = run(mid)
        except ConvergenceError:
            # scipy's event root finder trips on a ragged step of this one trajectory
            # (seen at phi = 12, 43 and 53 deg): its neighbour a rounding away is smooth
            s_mid = run(mid * (1.0 + 1e-9))
        if too_small(s_mid):
            lo, s_lo = mid, s_mid
        else:
            hi, s_hi = mid, s_mid
    s_lo, s_hi = run(lo, RTOL), run(hi, RTOL)
    best = s_lo if s_lo.t[-1] >= s_hi.t[-1] else s_hi
    S_end = float(best.t[-1])
    if S_end < 0.99:
        hint = (
            " For a cone this pair's solution appears to cross a characteristic through "
            "the apex before the surface, which centre shooting cannot follow; "
            "rp.march_cone(primary, secondary) solves the stress equations directly."
            if sys_.kappa
            else ""
        )
        raise ConvergenceError(
            f"shooting from the centre reached only S = {S_end:.4f}; no RSF solution "
            f"satisfying the surface conditions was found.{hint}"
        )
    y_end = best.sol(S_end)

    def sol(S, _best=best):
        S = np.asarray(S, dtype=float)
        y = _best.sol(np.minimum(S, S_end))
        # the last stretch to the surface: join linearly onto s = 0 at S = 1
        w = np.clip((S - S_end) / (1.0 - S_end), 0.0, 1.0)
        return np.where(S > S_end, y_end[:, None] * (1.0 - w), y)

    return [(0.0, 1.0, sol)], None, 0.5 * (lo + hi)


def normal_profile(closure: Closure, S, *, method: str = "rsf") -> Profile:
    """Stresses of the normal 2D pile of ``closure`` as functions of ``S = r/(c z)``.

    Parameters
    ----------
    closure : Closure
        IFE, BCC, FPA, OSL (or any :class:`~raypile.Closure` with ``C`` and ``dC``).
    S : array_like
        Points ``S >= 0``; for ``S > 1`` (outside the pile) stresses are 0 and ``upsilon``,
        ``psi`` NaN.
    method : {'rsf', 'closed'}
        ``'rsf'`` solves the RSF ODEs numerically (any closure); ``'closed'`` uses the exact
        OSL formulas. raypile 0.2's ``'ode'`` means ``'rsf'`` (with a DeprecationWarning).

    Returns
    -------
    Profile

    Examples
    --------
    >>> import raypile as rp
    >>> prof = rp.normal_profile(rp.FPA(rp.Material(30)), [0.0, 1/3])
    >>> [round(float(v), 9) for v in prof.szz]
    [0.5, 0.833333333]
    """
    S = check_args(closure, S)
    method = method_name(method, {"rsf", "closed"}, {"ode": "rsf"})
    if method == "closed":
        return closed_form(closure, S)
    sol = ode_solution(closure)
    sol.warn_if_inaccurate(f"the normal {closure.name} pile", stacklevel=2)
    szz, szr = evaluate_pieces(sol.pieces, S)
    return _finish(closure, S, szz, szr, sol.S0, sol.b0, sol.error)


def evaluate_pieces(pieces, S):
    """``(s_zz, s_zr)`` of a piecewise dense solution at ``S`` (zero for ``S >= 1``)."""
    flat = np.clip(S.ravel(), 0.0, 1.0)
    szz = np.zeros(flat.shape)
    szr = np.zeros(flat.shape)
    for lo, hi, fun in pieces:
        sel = (flat >= lo) & (flat <= hi) if lo == 0.0 else (flat > lo) & (flat <= hi)
        if sel.any():
            y = np.asarray(fun(flat[sel]))
            szz[sel], szr[sel] = y[0], y[1]
    edge = flat >= 1.0
    szz[edge] = szr[edge] = 0.0
    return szz.reshape(S.shape), szr.reshape(S.shape)
