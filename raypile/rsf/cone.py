"""Conical piles (paper Sec. 3): secondary closures and axisymmetric radial stress fields.

A cone needs a secondary closure for the hoop stress ``s_cc = s_zz D(U)`` besides the
primary ``s_rr = s_zz C(U)``. With RSF scaling the axisymmetric equations become (ERRATA
item 3; the printed eq. (eqDED3) drops the 1/(c S))::

    s_rr'/c + s_zr - S s_zr' + (s_rr - s_cc)/(c S) = 0
    s_zr'/c + s_zz - S s_zz' + s_zr/(c S)         = 1

solved with the same machinery as :func:`~raypile.normal_profile`. The outer region
is integrated in from the IFS surface to the characteristic through the apex, and the inner
region is shot from the axis (a regular singular point, started on its series) and matched
there.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..constitutive.closure import Closure
from ..constitutive.secondary import as_secondary, check_axis_symmetry
from ..core.deprecation import renamed
from ..core.errors import (
    ConvergenceError,
    CoulombWarning,
    FallbackWarning,
    InvalidInputError,
)
from ..core.validation import choice, positive_scalar
from ..march.axisym import march_cone
from .profile import check_args, derived_fields, evaluate_pieces, ode_solution

__all__ = ["ConeProfile", "cone_profile", "rsf_expected"]


@dataclass(frozen=True)
class ConeProfile:
    """Scaled stresses of a conical pile along ``S = r/(c z)``.

    Attributes
    ----------
    S, szz, srz, srr, scc : ndarray
        ``s_ij = sigma_ij / (rho g z)``; ``scc`` is the hoop stress.
    upsilon : ndarray
        Coulomb yield function in the r-z plane, ``R/(P sin phi)``.
    psi : ndarray
        Angle of the major principal axis to the vertical (degrees).
    S0 : float or None
        The characteristic through the apex, if any (a kink for OSL primaries; IFE + D2
        and D3 cross it smoothly).
    b0 : float
        ``s_zz(0)``.
    yield_ranges : tuple of (S_lo, S_hi)
        Ranges where the closure pair exceeds the Coulomb threshold (a warning is issued).
    label : str
        Closure pair (and solver, if not the RSF ODE).
    c : float
        ``cot(phi)`` of the material: the base radius of a cone of unit height.
    error : float
        Weight error of the profile: ``int_0^1 2 S s_zz dS - 1/3`` (the cone's weight).
        Below ``1e-9`` from the RSF solvers; from the march (a fallback, or
        ``method='march'``) that of the profile as returned, linear between cell centres.

    Examples
    --------
    The FPA + D1 cone at ``phi = 30`` degrees: a dip ``s_zz(0) = 0.384378`` below the
    mean base pressure 1/3, the kink at ``S0 = 1/3``, and the weight
    ``int 2 S s_zz dS = 1/3`` (trapezoid rule, accurate to 1e-5 on 201 points):

    >>> import numpy as np
    >>> import raypile as rp
    >>> S = np.linspace(0, 1, 201)
    >>> prof = rp.cone_profile(rp.FPA(rp.Material(30)), "D1", S)
    >>> prof.label, round(prof.b0, 6), round(prof.S0, 6), prof.yield_ranges
    ('FPA + D1', 0.384378, 0.333333, ())
    >>> round(float(np.trapezoid(2 * S * prof.szz, S)), 4)
    0.3333
    >>> r, p = prof.base_pressure(10.0, 1600.0)  # a 10 m cone of 1600 kg/m^3
    >>> round(float(r[-1]), 3), round(float(p[0]))  # base radius (m), axis pressure (Pa)
    (17.321, 60311)
    """

    S: np.ndarray
    szz: np.ndarray
    srz: np.ndarray
    srr: np.ndarray
    scc: np.ndarray
    upsilon: np.ndarray
    psi: np.ndarray
    S0: float | None
    b0: float
    yield_ranges: tuple
    label: str = ""
    c: float = 1.0
    error: float = 0.0

    szr = renamed(
        "srz", "one shear name per geometry: sxz for plane piles, srz for solids of revolution"
    )

    def normalised(self):
        """Base pressure divided by the mean base pressure, ``3 s_zz`` (as in Figs. 6-7:
        the integral over the base is the pile's weight, so a flat base would read 1)."""
        return 3.0 * self.szz

    def base_pressure(self, height, rho, g=9.80665):
        """``(r, p)``: radius (same unit as ``height``) and base pressure ``rho g H s_zz``
        (Pa for ``height`` in m and ``rho`` in kg/m^3) of a cone of height ``height``."""
        height = positive_scalar(height, "height")
        rho = positive_scalar(rho, "rho")
        g = positive_scalar(g, "g")
        return self.S * self.c * height, rho * g * height * self.szz


def _yield_ranges(S, ups, tol=1e-6):
    bad = np.nan_to_num(ups, nan=0.0) > 1 + tol
    ranges = []
    i = 0
    while i < len(S):
        if bad[i]:
            j = i
            while j + 1 < len(S) and bad[j + 1]:
                j += 1
            ranges.append((float(S[i]), float(S[j])))
            i = j + 1
        else:
            i += 1
    return tuple(ranges)


def rsf_expected(primary, sec) -> bool:
    """Whether the RSF solvers are expected to solve the cone of ``primary`` + ``sec``.

    Every built-in pair is: IFE + D2 and IFE + D3, whose stress field crosses a
    characteristic through the apex (at ``S* = 0.710`` and 0.679 for 33 deg), by the two
    regions of :func:`raypile.rsf.bvp.two_region`. IFE with a user's secondary is not (the
    centre shooter has no way past such a characteristic), so ``method='auto'`` goes
    straight to the march instead of spending ~10 s failing.
    """
    from . import bvp

    if primary.name != "IFE" or sec.name == "D1":
        return True
    return bvp.applies(primary, 1.0, sec)


def cone_profile(
    primary: Closure,
    secondary="D1",
    S=None,
    *,
    mu_tilde=None,
    warn=True,
    method="auto",
    nr=400,
):
    """Axisymmetric radial stress field of a conical pile (Sec. 3, Figs. 6-8).

    Parameters
    ----------
    primary : Closure
        IFE, BCC, FPA or OSL (IFS at the surface fixes its parameters as in 2D).
    secondary : {'D1', 'D2', 'D3'} or Secondary
        ``D1``: ``s_cc = s_rr``; ``D2``: ``s_cc = P - R`` (Haar-von Karman);
        ``D3``: ``s_cc/s_zz = eta + mu_tilde U``.
    S : array_like
        Points ``0 <= S`` (zero stress beyond ``S = 1``).
    mu_tilde : float, optional
        For ``D3``; defaults to the primary's ``mu`` (OSL) or 0 (IFE).
    warn : bool
        Issue a :class:`CoulombWarning` if the closure pair yields somewhere, and an
        :class:`~raypile.AccuracyWarning` if the RSF solution misses the weight by
        more than 1e-9 (relative; ``error`` holds it either way).
    method : {'auto', 'rsf', 'march'}
        ``'rsf'``: the RSF ODE (accurate to ~1e-9). ``'march'``: the direct axisymmetric
        finite-volume march :func:`~raypile.march_cone` with ``nr`` cells (second
        order: about 2e-5 on 400 cells). ``'auto'``: RSF, falling back to the march with a
        :class:`FallbackWarning` for the pairs the RSF solvers cannot solve (IFE with a
        secondary of your own goes to the march directly, see :func:`rsf_expected`).
    nr : int
        Cells across the base for the march.

    Returns
    -------
    ConeProfile

    Examples
    --------
    >>> import numpy as np, raypile as rp
    >>> prof = rp.cone_profile(rp.FPA(rp.Material(33)), secondary="D1", S=np.linspace(0, 1, 5))
    >>> bool(prof.szz[0] < prof.szz.max())   # the dip
    True
    """
    if S is None:
        raise InvalidInputError("cone_profile needs the points S (e.g. np.linspace(0, 1, 201)).")
    S = check_args(primary, S)
    sec = as_secondary(secondary, primary, mu_tilde)
    check_axis_symmetry(primary, sec)
    choice(method, "method", {"auto", "rsf", "march"})
    fallback = None  # why method='auto' marched instead
    if method == "auto" and not rsf_expected(primary, sec):
        fallback = (
            f"{primary.name} + {sec!r} has no radial stress field the RSF shooter can reach "
            "(a characteristic through the apex, which it cannot pass)"
        )
        method = "march"
    if method != "march":
        try:
            sol = ode_solution(primary, 1.0, sec)
            szz, szr = evaluate_pieces(sol.pieces, S)
        except ConvergenceError as exc:
            if method == "rsf":
                raise
            fallback = f"the RSF shooter found no solution for {primary.name} + {sec!r} ({exc})"
            method = "march"
        else:
            if warn:
                sol.warn_if_inaccurate(f"the {primary.name} + {sec!r} cone", stacklevel=2)
            S0, b0, error = sol.S0, sol.b0, sol.error
    if method == "march":
        res = march_cone(primary, sec, nr=nr)
        rs = res.r / primary.material.c
        inside = rs < 1.0  # the last cell's centre may lie beyond the foot
        # the march gives cell averages; extend to the axis and to the surface (s = 0)
        grid = np.concatenate([[0.0], rs[inside], [1.0]])
        zz = np.concatenate([[res.szz[0]], res.szz[inside], [0.0]])
        rz = np.concatenate([[0.0], res.srz[inside], [0.0]])
        szz = np.interp(np.clip(S, 0, 1), grid, zz)
        szr = np.interp(np.clip(S, 0, 1), grid, rz)
        szz = np.where(S >= 1, 0.0, szz)
        szr = np.where(S >= 1, 0.0, szr)
        S0, b0 = None, float(res.szz[0])
        error = _linear_weight_error(grid, zz)
        if fallback:
            warnings.warn(
                f"{fallback}; using the direct axisymmetric march ({nr} cells, about 2e-5 "
                "from the converged profile; the profile, linear between cell centres, "
                f"carries the weight to a relative {abs(error) * 3:.2g}, in its error field). "
                "method='rsf' tries the RSF solvers anyway.",
                FallbackWarning,
                stacklevel=2,
            )
    if not (np.all(np.isfinite(szz)) and np.all(np.isfinite(szr))):
        raise ConvergenceError(
            f"the cone solution of {primary.name} + {sec!r} is not finite everywhere; this "
            "closure pair has no regular radial stress field (for D3, keep mu_tilde near "
            "the primary's mu)."
        )
    m = primary.material
    # marched stresses near the surface are small and their ratios noise; there every
    # closure obeys the IFS asymptotics (Sec. 2.4), so report those
    U, szz, szr, srr, ups, ang = derived_fields(
        primary, S, szz, szr, surface_from=0.95 if method == "march" else None
    )
    scc = szz * sec.D(U, primary)
    out = S > 1.0
    ranges = _yield_ranges(S.ravel(), ups.ravel()) if S.ndim else ()
    label = f"{primary.name} + {sec!r}" + (" (finite-volume march)" if method == "march" else "")
    if warn and ranges:
        spans = ", ".join(f"{a:.3g}..{b:.3g}" for a, b in ranges)
        warnings.warn(
            f"{label} exceeds the Coulomb threshold (max Upsilon {np.nanmax(ups):.4g}) for "
            f"S in {spans}; the pile would yield there.",
            CoulombWarning,
            stacklevel=2,
        )
    if warn and np.any(scc[~out] < -1e-12):
        warnings.warn(
            f"{label} puts the hoop stress in tension somewhere.", CoulombWarning, stacklevel=2
        )
    return ConeProfile(S, szz, szr, srr, scc, ups, ang, S0, b0, ranges, label, m.c, error)


def _linear_weight_error(S, szz):
    """``int 2 S s_zz dS - 1/3`` for ``s_zz`` linear between the points ``S`` (Simpson's
    rule, exact for the quadratic integrand of each interval)."""
    h = np.diff(S)
    mid_S, mid_z = 0.5 * (S[1:] + S[:-1]), 0.5 * (szz[1:] + szz[:-1])
    f0, fm, f1 = S[:-1] * szz[:-1], mid_S * mid_z, S[1:] * szz[1:]
    return float(np.sum(h * (f0 + 4.0 * fm + f1) / 3.0) - 1.0 / 3.0)
