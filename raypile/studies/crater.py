"""The inner repose angle of a volcano crater opened in a conical heap (Sec. 4 in 3D).

Two limits set it: the state beside the wall (where the hoop stress is negligible, so the
wall yields as the plane face of Fig. 10: :func:`~raypile.beta_max`, exact),
and the interior next to the axis, found by bisection on the wall angle with the
axisymmetric march's stability verdict.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..bodies.cone import Cone
from ..constitutive.closure import OSL, Closure
from ..core.errors import (
    AxisFocusingError,
    AxisWarning,
    ConvergenceError,
    InadmissibleShapeError,
    InputTypeError,
    InvalidInputError,
)
from ..core.validation import positive_scalar
from .repose import beta_max

__all__ = ["CraterRepose", "crater_repose"]


def _wall_limit(closure):
    """The steepest crater wall the fabric can carry at all (degrees): a wall rising
    outwards at ``w`` faces inwards and up, and a characteristic ``dr/dz = v < 0`` leaves
    through it once ``tan w > -1/v``; IFE carries no face steeper than its repose angle."""
    phi = closure.material.phi_deg
    if isinstance(closure, OSL):
        v = min(closure.right_medium.slopes)
        lim = math.degrees(math.atan(-1.0 / v)) if v < 0 else 90.0
        return min(lim, phi)
    return phi


@dataclass(frozen=True)
class CraterRepose:
    """The steepest stable inner wall of a volcano crater (:func:`crater_repose`).

    Attributes
    ----------
    angle : float
        The crater's inner repose angle (degrees): ``min(face, interior)``.
    face : float
        The limit set by the state beside the wall itself (degrees). Within a few grains of
        a free face the hoop stress is negligible (it is of order the distance to the face
        over ``r``), so this is the plane limit of :func:`~raypile.beta_max` for the
        closure (exact); for IFE, the repose angle.
    interior : float or None
        The steepest wall for which the axisymmetric march finds the interior stable, if
        that is below ``face`` (the 3D effect of the axis); ``None`` if the interior is
        stable up to ``face``.
    depth : float
        The crater's depth (fraction of the height).
    resolution : float
        Degrees: the bisection tolerance (the march resolves Upsilon to 0.03 plus its
        error estimate, outside four cells of every free face).

    Examples
    --------
    Under BCC + D1 the wall of a crater can stand at the angle of repose, and the
    interior does not lower that (FPA's walls stand only to its plane ``beta_max``, 19.1
    degrees: :func:`crater_repose`):

    >>> import raypile as rp
    >>> res = rp.crater_repose(rp.BCC(rp.Material(30)), "D1", nr=32, full=True)
    >>> round(res.angle, 6), round(res.face, 6), res.interior, res.depth
    (30.0, 30.0, None, 0.5)
    """

    angle: float
    face: float
    interior: float | None
    depth: float
    resolution: float


def crater_repose(
    closure: Closure,
    secondary="D1",
    *,
    depth: float = 0.5,
    mu_tilde=None,
    nr: int | None = None,
    xtol: float = 0.1,
    full: bool = False,
):
    """Steepest stable inner wall (degrees) of a volcano crater opened in a normal cone.

    A conical hole is opened down from the apex of the normal cone (height 1) to
    ``depth``, with walls rising outwards at ``w`` (paper Sec. 4). Two things limit ``w``:

    - the state beside the wall: there the hoop stress is negligible, so the wall yields
      exactly as the face of the plane one-sided pile (:func:`~raypile.beta_max`
      with this closure, from the exact rays; for IFE, the repose angle);
    - the interior near the axis, where the cone's geometry matters: the axisymmetric
      march (:meth:`Cone.stability`) is asked whether the crater with the face-limited
      wall is stable, and if it is not, the wall is bisected down to the steepest stable
      one.

    Parameters
    ----------
    closure : Closure
        Primary closure of the parent cone.
    secondary : {'D1', 'D2', 'D3'} or Secondary
    depth : float
        Depth of the crater's tip below the apex, as a fraction of the height, in (0, 1).
    mu_tilde : float, optional
        For ``D3``.
    nr : int, optional
        Cells of the march (default :attr:`Cone.march_nr`).
    xtol : float
        Bisection tolerance (degrees) for an interior limit.
    full : bool
        Return a :class:`CraterRepose` (both limits) instead of the angle.

    Returns
    -------
    float or CraterRepose
        The crater's inner repose angle in degrees, or (``full=True``) both limits.

    Raises
    ------
    AxisFocusingError
        If the closure pair focuses weight onto the axis under the crater (FPA + D2): there
        is no regular stress field, so no repose angle.

    Examples
    --------
    >>> import raypile as rp
    >>> w = rp.crater_repose(rp.FPA(rp.Material(30)), "D1", nr=100)
    >>> round(w, 2)   # the plane beta_max: the wall, not the axis, sets it
    19.11
    """
    if not isinstance(closure, Closure):
        raise InputTypeError(
            f"closure must be a raypile closure (IFE, BCC, FPA, OSL), got {type(closure).__name__}."
        )
    depth = positive_scalar(depth, "depth")
    if not depth < 1.0:
        raise InvalidInputError(
            f"depth = {depth:g} must lie in (0, 1): it is the crater's depth below the apex as a "
            "fraction of the cone's height."
        )
    xtol = positive_scalar(xtol, "xtol")
    if not isinstance(full, (bool, np.bool_)):
        raise InputTypeError(f"full must be True or False, got {full!r:.40}.")
    parent = Cone.normal(closure, 1.0, secondary=secondary, mu_tilde=mu_tilde)
    if nr is not None:
        parent.march_nr = nr
    phi = closure.material.phi_deg
    if isinstance(closure, OSL):
        face = float(beta_max(phi, method="rays", closure=closure))
    else:
        face = float(phi)
    face = min(face, _wall_limit(closure) - 1e-9)

    at_failure = math.isfinite(getattr(closure, "U_max", math.inf))

    def stable(w):
        try:
            with warnings.catch_warnings():
                # the verdict already counts the march's error estimate; the axis of a
                # crater's tip converges slowly, and saying so at every bisection step is noise
                warnings.simplefilter("ignore", AxisWarning)
                return _stable(w)
        except AxisFocusingError:
            raise
        except InadmissibleShapeError:
            return False  # a state the closure cannot carry (IFE beyond failure)

    def _stable(w):
        part = parent.crater(depth, w)
        if at_failure:
            # IFE is at Upsilon = 1 wherever its state exists: the crater stands if the
            # march finds that state everywhere (it refuses states beyond the domain)
            part.base_force(method="march")
            return True
        return part.stability(method="march").stable

    interior = None
    if not stable(face):
        lo = min(1.0, 0.5 * face)
        if not stable(lo):
            raise ConvergenceError(
                f"under {closure!r} + {parent.secondary!r} even a crater wall of {lo:.3g} deg "
                "yields: no crater of this depth stands."
            )
        hi = face
        while hi - lo > xtol:
            mid = 0.5 * (lo + hi)
            if stable(mid):
                lo = mid
            else:
                hi = mid
        interior = float(lo)
    angle = face if interior is None else interior
    out = CraterRepose(angle, face, interior, depth, xtol)
    return out if full else angle
