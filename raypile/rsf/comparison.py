"""Models the paper compares with (Secs. 1.1 and 2.10), as base-stress profiles.

* Trollope's "systematic arching" (2D): BCC-like rays of equal and opposite slopes
  ``+-c0`` with amplitudes ``A1 = 1/(1+k)`` (outward) and ``A2 = k/(1+k)`` (inward), plus a
  horizontal ray whose thrust ``(A1 - A2) c0`` balances the shear; by symmetry the
  horizontal rays of the two halves meet and cancel on the centreline, so they carry no
  weight to the base. ``k = 1`` is BCC-like (no arching), ``k = 0`` the full-arching limit
  with zero stress under the apex. Rays cross the centreline unchanged.
* Edwards-Oakeshott nested arches parallel to the free surface: every arch carries its own
  weight to its two feet (2D) or to its base ring (cone), so ``s_zz = S`` (2D) or ``S/2``
  (cone) under the pile and nothing beyond: no stress at the centre, a jump at the edge.

All profiles are in the units of :func:`~raypile.normal_profile`: ``s_zz`` at the
base of a pile of unit height, against ``S = r/R``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from shapely.geometry import Polygon, box

from ..constitutive.material import Material
from ..core.errors import InputTypeError, InvalidInputError
from ..core.validation import choice, real_array, real_scalar
from ..geometry.polygons import rings_of
from ..rays.tables import Chord

__all__ = ["ComparisonProfile", "trollope_profile", "edwards_oakeshott_profile"]


@dataclass(frozen=True)
class ComparisonProfile:
    """Base stress of a comparison model: ``szz`` against ``S = r/R``.

    Attributes
    ----------
    S : ndarray
        ``r/R`` with ``R`` the half-width (or radius) of the pile.
    szz : ndarray
        Base stress in units of ``rho g H`` (zero for ``S > 1``).
    label : str
        The model and its parameters.

    Examples
    --------
    >>> import raypile as rp
    >>> arches = rp.edwards_oakeshott_profile([0.0, 0.5, 1.0])
    >>> arches.label, arches.szz.tolist()  # nothing under the apex: full arching
    ('Edwards-Oakeshott arches (plane)', [0.0, 0.5, 1.0])
    """

    S: np.ndarray
    szz: np.ndarray
    label: str


def trollope_profile(material: Material, k: float, S, *, c0: float | None = None):
    """Trollope's three-ray model of a symmetric 2D pile (Sec. 2.10).

    Parameters
    ----------
    material : Material
    k : float
        Amplitude ratio ``A2/A1`` of the inward and outward rays, ``0 <= k <= 1``.
    S : array_like
        ``r/R`` with ``R`` the half-width of the pile.
    c0 : float, optional
        Slope ``|dx/dz|`` of the two rays; Trollope took it from the packing, not from the
        repose angle. Defaults to the BCC value ``sqrt(eta0)``.

    Returns
    -------
    ComparisonProfile

    Notes
    -----
    The base stress at ``x > 0`` collects the outward rays of the sources on the right on
    the backward line of slope ``+c0``, the inward rays of the sources on the left on the
    same line, and the inward rays of the right-hand sources on the line of slope ``-c0``.
    The vertical extents are the exact chord tables of :mod:`raypile.rays.tables`.

    Examples
    --------
    With ``k = 1`` and the default ``c0`` Trollope's rays are those of BCC, and so is the
    base stress; with ``k = 0`` (full arching) nothing reaches the base under the apex.
    Either way the half base carries half the weight, ``int s_zz dS = 1/2``:

    >>> import numpy as np
    >>> import raypile as rp
    >>> sand = rp.Material(30)
    >>> S = [0.0, 0.25, 0.5, 0.75]
    >>> [round(float(v), 6) for v in rp.trollope_profile(sand, 1.0, S).szz]
    [0.690983, 0.690983, 0.625, 0.3125]
    >>> [round(float(v), 6) for v in rp.closed_form(rp.BCC(sand), S).szz]
    [0.690983, 0.690983, 0.625, 0.3125]
    >>> float(rp.trollope_profile(sand, 0.0, [0.0]).szz[0])
    0.0
    >>> fine = np.linspace(0, 1, 2001)
    >>> round(float(np.trapezoid(rp.trollope_profile(sand, 0.5, fine).szz, fine)), 6)
    0.5
    """
    if not isinstance(material, Material):
        raise InputTypeError(f"material must be a raypile.Material, got {type(material).__name__}.")
    k = real_scalar(k, "k")
    if not 0 <= k <= 1:
        raise InvalidInputError(f"k = {k} must lie in [0, 1] (A2/A1).")
    c0 = float(np.sqrt(material.eta0)) if c0 is None else real_scalar(c0, "c0")
    if not 0 < c0 <= material.c:
        raise InvalidInputError(
            f"c0 = {c0:g} must lie in (0, cot(phi) = {material.c:.6g}]: steeper-spread rays "
            "would leave the pile through its flanks and carry weight out of it."
        )
    S = real_array(S, "S")
    c = material.c
    tri = Polygon([(-c, 0.0), (c, 0.0), (0.0, 1.0)])
    right = rings_of(tri.intersection(box(0, -1, 2 * c, 2)))
    left = rings_of(tri.intersection(box(-2 * c, -1, 0, 2)))
    a1, a2 = 1.0 / (1.0 + k), k / (1.0 + k)
    x = np.abs(S) * c
    szz = (
        a1 * Chord(right, c0)(x)
        + a2 * Chord(left, c0)(x)
        + a2 * Chord(right, -c0)(x)
        + a1 * Chord(left, -c0)(x)
    )
    return ComparisonProfile(S, np.where(np.abs(S) <= 1, szz, 0.0), f"Trollope k = {k:g}")


def edwards_oakeshott_profile(S, geometry: str = "plane"):
    """Nested arches parallel to the free surface (Edwards & Oakeshott; Fig. 1b).

    Parameters
    ----------
    S : array_like
        ``r/R``.
    geometry : {'plane', 'cone'}
        A 2D wedge (``szz = S``) or a cone (``szz = S/2``).

    Returns
    -------
    ComparisonProfile

    Examples
    --------
    Both carry the weight of the pile, ``int s_zz dS = 1/2`` for the wedge and
    ``int 2 S s_zz dS = 1/3`` for the cone:

    >>> import numpy as np
    >>> import raypile as rp
    >>> S = np.linspace(0, 1, 1001)
    >>> plane = rp.edwards_oakeshott_profile(S)
    >>> cone = rp.edwards_oakeshott_profile(S, "cone")
    >>> round(float(np.trapezoid(plane.szz, S)), 6)
    0.5
    >>> round(float(np.trapezoid(2 * S * cone.szz, S)), 6)  # 1/3 + dS^2/6
    0.333334
    """
    choice(geometry, "geometry", {"plane", "cone"})
    S = real_array(S, "S")
    slope = 1.0 if geometry == "plane" else 0.5
    szz = np.where((S >= 0) & (S <= 1), slope * S, 0.0)
    return ComparisonProfile(S, szz, f"Edwards-Oakeshott arches ({geometry})")
