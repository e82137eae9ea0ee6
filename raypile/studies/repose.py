"""Critical slopes of Sec. 4: ``beta_max`` (the steepest stable face of a one-sided pile,
Fig. 10b) and the repose angle of a tilted pile (Fig. 9d), from the exact stresses of
:mod:`raypile.bodies.pile` and the yield function of :mod:`raypile.analysis.stability`."""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ..bodies.pile import Pile
from ..constitutive.closure import FPA, OSL
from ..constitutive.material import Material
from ..core.errors import ConvergenceError, InputTypeError, InvalidInputError
from ..core.validation import angle_deg, method_name

__all__ = ["beta_max", "tilted_repose"]

#: threshold excess used when root-finding critical slopes (self-similar piles, exact stresses)
_ROOT_TOL = 1e-9


def _max_upsilon_selfsimilar(pile):
    """Max Upsilon of a pile whose stress is self-similar about its apex: sample the base.

    The base stress is exactly linear between breakpoints, so each piece is sampled at its
    middle and just inside both ends (the one-sided limits at the kinks). Where the stress
    vanishes at an end (a foot of a free surface) the end sample is mere rounding noise; but
    there the whole piece is proportional to the distance from the foot and Upsilon is
    constant on it, so the middle sample already holds its value.
    """
    b = pile.base_breakpoints()
    w = np.diff(b)
    d = 1e-9 * w
    x = np.concatenate([b[:-1] + 0.5 * w, b[:-1] + d, b[1:] - d])
    st = pile.base_stress(x)
    P = st.P.reshape(3, -1)
    ups = st.upsilon(pile.material.phi_deg).reshape(3, -1)
    live = P > 1e-6 * np.max(P[0])  # P of each end against the largest middle value
    live[1:] &= P[1:] > 1e-6 * P[0]
    return float(np.max(np.where(live & ~np.isnan(ups), ups, -1.0)))


def _material(phi_deg, closure=None, needs_linear=True):
    """The material of ``phi_deg`` (degrees or a Material), checked against ``closure``."""
    m = phi_deg if isinstance(phi_deg, Material) else Material(phi_deg)
    if closure is not None:
        if not isinstance(closure, OSL if needs_linear else object):
            raise InputTypeError(
                f"closure must be a linear closure (OSL, BCC, FPA), got {type(closure).__name__}."
            )
        if closure.material.phi_deg != m.phi_deg:
            raise InvalidInputError(
                f"phi_deg = {m.phi_deg:g} but the closure {closure!r} is for phi = "
                f"{closure.material.phi_deg:g} deg; give one angle (pass the closure's own "
                "material, or leave closure out)."
            )
    return m


def beta_max(phi_deg, *, method: str = "closed", closure=None) -> float:
    """Steepest stable right-hand slope (degrees) of a pile carved from the left half of a
    normal pile (Fig. 10b).

    Parameters
    ----------
    phi_deg : float
        Angle of repose of the parent pile, degrees.
    method : {'closed', 'rays'}
        ``'closed'``: the FPA result ``tan(psi - beta) = tan^3 psi`` (eq. (tangent)).
        ``'engine'``: the largest beta for which the ray engine finds ``Upsilon <= 1``
        throughout the carved pile (any OSL closure).
    closure : OSL, optional
        For ``method='rays'``; FPA of the material by default.

    Returns
    -------
    float
        ``beta_max`` in degrees.

    Examples
    --------
    For ``phi = 30`` degrees (``psi = 30`` degrees) a face carved from a normal FPA pile
    stands only up to about 19 degrees, well below the angle of repose:

    >>> import math
    >>> import raypile as rp
    >>> beta = rp.beta_max(30)
    >>> round(beta, 6)
    19.106605
    >>> psi = math.radians(30)
    >>> round(math.tan(psi - math.radians(beta)), 9), round(math.tan(psi) ** 3, 9)
    (0.19245009, 0.19245009)
    """
    method = method_name(method, {"closed", "rays"}, {"engine": "rays"})
    m = _material(phi_deg, closure)
    if method == "closed":
        if closure is not None and not isinstance(closure, FPA):
            raise InputTypeError(
                "the closed form of beta_max holds for FPA only; use method='rays'."
            )
        psi = m.psi_rad
        return math.degrees(psi - math.atan(math.tan(psi) ** 3))
    closure = FPA(m) if closure is None else closure
    parent = Pile.normal(closure, 1.0)
    # the face must not shed the left medium's inward ray: beta < atan(1/v_plus)
    b_adm = math.degrees(math.atan(1.0 / closure.left_medium.v_plus))

    def excess(beta):
        return _max_upsilon_selfsimilar(parent.one_sided(beta)) - 1.0 - _ROOT_TOL

    hi = min(b_adm, m.phi_deg) * (1.0 - 1e-9)
    lo = min(1.0, 0.5 * hi)
    if excess(hi) <= 0:
        return hi
    if excess(lo) > 0:
        raise ConvergenceError(
            f"under {closure!r} even a face at {lo:.3g} deg yields, so no one-sided pile of "
            "this closure is stable (its centre is at the Coulomb limit); choose an eta "
            "inside the Rankine bounds."
        )
    return brentq(excess, lo, hi, xtol=1e-10)


def tilted_repose(phi_deg, t_deg, *, closure=None) -> float:
    """Final repose angle ``alpha + t_max`` (degrees) of the tilted pile of Fig. 9(c, d).

    A normal pile (repose ``phi``) is flattened to slope ``alpha`` and then tilted
    symmetrically by ``t``: its flanks steepen to ``alpha + t`` and its fabric (principal
    axes) turns by ``t`` relative to gravity (:meth:`Pile.tilted`). The engine finds the
    largest ``alpha <= phi`` for which ``Upsilon <= 1`` throughout, and returns
    ``alpha + t``.

    Parameters
    ----------
    phi_deg : float or Material
        Angle of repose of the normal pile, degrees.
    t_deg : float
        Tilt in degrees, from 0 to ``90 - phi_deg``.
    closure : OSL, optional
        The linear closure of the pile; FPA of the material by default.

    Returns
    -------
    float
        The final repose angle ``alpha + t_max`` in degrees.

    Raises
    ------
    ConvergenceError
        If no slope is stable at that tilt.

    Examples
    --------
    Without tilt the pile stands at its angle of repose; tilted by 10 degrees its fabric
    no longer fits the flanks, and the steepest stable flank is below the repose angle:

    >>> import raypile as rp
    >>> rp.tilted_repose(30, 0)
    30.0
    >>> round(rp.tilted_repose(30, 10), 4)
    27.5157
    """
    m = _material(phi_deg, closure)
    t = angle_deg(t_deg, "t_deg", 0.0, 90.0 - m.phi_deg, lo_open=False)
    closure = FPA(m) if closure is None else closure

    def excess(alpha):
        try:
            pile = Pile.tilted(closure, alpha, t, 1.0)
        except ValueError:  # the tilted fabric cannot carry that shape at all
            return 1.0
        return _max_upsilon_selfsimilar(pile) - 1.0 - _ROOT_TOL

    hi = m.phi_deg
    if excess(hi) <= 0:
        return hi + t
    lo = 1e-3
    if excess(lo) > 0:
        raise ConvergenceError(f"no stable slope for a tilt of {t:g} degrees.")
    return brentq(excess, lo, hi, xtol=1e-10) + t
