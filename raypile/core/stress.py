"""Stress results and the quantities derived from them: yield function and principal angle.

Conventions (paper Sec. 2.1): ``z`` points down, ``x`` to the right, compression positive.
``sxz`` is positive under the right flank of a normal pile. The principal angle ``psi`` is
the angle of the major principal axis to the downward vertical, positive when the axis
leans towards +x going down; it lies in ``(-90, 90]`` degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .deprecation import renamed
from .errors import InputTypeError, InvalidInputError
from .validation import angle_deg

__all__ = ["StressField", "Stress", "ConeStress", "HeapStress", "upsilon", "psi", "mohr"]


def _components(szz, sxz, sxx):
    """The three components as float arrays of one broadcast shape (NaN allowed: a pile's
    stress is NaN outside its material)."""
    out = []
    for name, a in (("szz", szz), ("sxz", sxz), ("sxx", sxx)):
        if isinstance(a, (str, bytes)) or a is None:
            raise InputTypeError(f"{name} must be a number or an array, got {a!r:.60}.")
        arr = np.asarray(a)
        if arr.dtype.kind not in "fiu":
            raise InputTypeError(
                f"{name} must be real numbers, got an array of dtype {arr.dtype} "
                "(complex, boolean or object values are not stresses)."
            )
        out.append(arr.astype(float))
    try:
        return np.broadcast_arrays(*out)
    except ValueError:
        raise InvalidInputError(
            f"szz, sxz and sxx must broadcast to one shape; got {[a.shape for a in out]}."
        ) from None


def mohr(szz, sxz, sxx):
    """Mean stress ``P`` and Mohr radius ``R`` (eq. (eqPRPsitosigma))."""
    szz, sxz, sxx = _components(szz, sxz, sxx)
    with np.errstate(over="ignore", invalid="ignore"):
        return 0.5 * (szz + sxx), np.hypot(0.5 * (szz - sxx), sxz)


def upsilon(szz, sxz, sxx, phi_deg):
    """Coulomb yield function ``R / (P sin phi)`` (eq. (eqCoulomb2)); ``<= 1`` is stable.

    A cohesionless material cannot carry tension: where the mean stress ``P`` is negative,
    or zero with a non-zero Mohr radius, the result is ``inf``. Where the stress vanishes
    altogether (a free surface, outside the material) it is NaN.

    Parameters
    ----------
    szz, sxz, sxx : array_like
        Stress components (compression positive; broadcast together).
    phi_deg : float
        Angle of repose (friction angle) in degrees.

    Returns
    -------
    ndarray
        ``Upsilon`` at each point.

    Examples
    --------
    Rankine's active state ``sxx = szz (1 - sin phi)/(1 + sin phi)`` is exactly at yield;
    an isotropic stress is far from it; tension cannot be carried:

    >>> import raypile as rp
    >>> round(float(rp.upsilon(1.0, 0.0, 1 / 3, 30)), 12)
    1.0
    >>> float(rp.upsilon(1.0, 0.0, 1.0, 30))
    0.0
    >>> float(rp.upsilon(-1.0, 0.0, -1.0, 30)), float(rp.upsilon(0.0, 0.0, 0.0, 30))
    (inf, nan)
    """
    phi_deg = angle_deg(phi_deg, "phi_deg", 0.0, 90.0)
    p, r = mohr(szz, sxz, sxx)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = r / (p * np.sin(np.radians(phi_deg)))
    out = np.where(p > 0, out, np.inf)
    return np.where((p == 0) & (r == 0) | np.isnan(p), np.nan, out)


def psi(szz, sxz, sxx):
    """Angle (degrees) of the major principal axis to the downward vertical.

    Parameters
    ----------
    szz, sxz, sxx : array_like
        Stress components (compression positive, ``z`` down; broadcast together).

    Returns
    -------
    ndarray
        The angle in degrees, in ``(-90, 90]``; positive when the axis leans towards +x
        (``sxz > 0``).

    Examples
    --------
    >>> import raypile as rp
    >>> float(rp.psi(1.0, 0.0, 0.5))  # vertical compression is the major one
    0.0
    >>> float(rp.psi(0.5, 0.0, 1.0))  # horizontal
    90.0
    >>> float(rp.psi(1.0, 0.5, 1.0)), float(rp.psi(1.0, -0.5, 1.0))  # pure shear
    (45.0, -45.0)
    """
    szz, sxz, sxx = _components(szz, sxz, sxx)
    with np.errstate(over="ignore", invalid="ignore"):
        ang = 0.5 * np.degrees(np.arctan2(2.0 * sxz, szz - sxx))
    return np.where(ang <= -90.0, ang + 180.0, ang)


class StressField:
    """Base of the stress results, :class:`Stress` (plane piles) and :class:`ConeStress`
    (solids of revolution): the vertical stress ``szz``, the shear and the horizontal
    normal stress of the plane of the section (``sxz``, ``sxx`` for a plane pile; ``srz``,
    ``srr`` in a cone's meridian), the solver that produced them (``method``) and its error
    estimate (``error``, ``None`` for the exact solvers).

    ``shear`` and ``horizontal`` name the section's components whatever the geometry, and
    ``P``, ``R`` are the mean stress and the Mohr radius of that plane.

    Examples
    --------
    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> plane = rp.Pile.normal(fpa).base_stress([0.5])
    >>> cone = rp.Cone.normal(fpa).base_stress([0.5])
    >>> isinstance(plane, rp.StressField), isinstance(cone, rp.StressField)
    (True, True)
    >>> plane.shear is plane.sxz, cone.shear is cone.srz, round(float(plane.P[0]), 6)
    (True, True, 0.644338)
    """

    shear_name: ClassVar[str] = "sxz"
    horizontal_name: ClassVar[str] = "sxx"

    @property
    def shear(self):
        """The shear of the section: ``sxz`` (plane) or ``srz`` (meridian of a cone)."""
        return getattr(self, self.shear_name)

    @property
    def horizontal(self):
        """The horizontal normal stress of the section: ``sxx`` or ``srr``."""
        return getattr(self, self.horizontal_name)

    @property
    def P(self):
        """Mean stress of the section's plane."""
        return mohr(self.szz, self.shear, self.horizontal)[0]

    @property
    def R(self):
        """Mohr radius of the section's plane."""
        return mohr(self.szz, self.shear, self.horizontal)[1]


@dataclass(frozen=True)
class Stress(StressField):
    """Stress components at a set of points (same shape as the query).

    Attributes
    ----------
    szz, sxz, sxx : ndarray
        Vertical normal, shear and horizontal normal stress (units of ``rho_g`` times length;
        with the default ``rho_g = 1`` the scale is the weight of a unit column).
    method : str
        The solver that produced them: ``"rays"`` (the exact ray engine, to rounding) or
        ``"march"`` (the finite-volume march, :func:`raypile.march`).
    error : ndarray or None
        For the march: the estimated discretisation error of ``szz`` at each point, twice
        the difference from the same march on a grid half as fine (an upper bound wherever
        the march converges at least like ``dx**0.6``; where it converges at second order,
        about six times the actual error). ``None`` for the rays.

    Examples
    --------
    At ``x = 0.5`` on the base of the normal FPA pile (``phi = 30`` degrees) the major
    principal axis is at the fixed ``psi = 30`` degrees, below yield:

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> st = pile.base_stress([0.5])
    >>> st.method, st.error is None
    ('rays', True)
    >>> [round(float(v[0]), 6) for v in (st.szz, st.sxz, st.sxx)]
    [0.788675, 0.25, 0.5]
    >>> round(float(st.psi[0]), 6), round(float(st.upsilon(30)[0]), 6)
    (30.0, 0.896037)
    """

    szz: np.ndarray
    sxz: np.ndarray
    sxx: np.ndarray
    method: str = "rays"
    error: np.ndarray | None = None

    def upsilon(self, phi_deg):
        return upsilon(self.szz, self.sxz, self.sxx, phi_deg)

    @property
    def psi(self):
        return psi(self.szz, self.sxz, self.sxx)


@dataclass(frozen=True)
class ConeStress(StressField):
    """Stress components of an axisymmetric pile at a set of points (the query's shape).

    Attributes
    ----------
    szz, srz, srr, scc : ndarray
        Vertical, shear, radial and hoop stress (units of ``rho_g`` times length). NaN
        outside the material.
    method : str
        ``"rsf"`` (the RSF ODE of the normal cone) or ``"march"`` (the axisymmetric march).
    error : ndarray or None
        For the march: the estimated error of ``szz``, twice the difference from the march
        on half as many cells.

    Examples
    --------
    On the base of the normal FPA + D1 cone (``phi = 30`` degrees, height 1) the hoop
    stress equals the radial one (D1), and the axis carries ``s_zz = 0.384378``, the dip
    of Fig. 7:

    >>> import numpy as np
    >>> import raypile as rp
    >>> cone = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D1")
    >>> st = cone.base_stress([0.0, 0.5])
    >>> st.method, [round(float(v), 6) for v in st.szz]
    ('rsf', [0.384378, 0.562093])
    >>> bool(np.allclose(st.scc, st.srr))
    True
    >>> [round(float(u), 6) for u in st.upsilon(30)]  # isotropic on the axis
    [0.0, 0.751062]
    """

    shear_name: ClassVar[str] = "srz"
    horizontal_name: ClassVar[str] = "srr"

    szz: np.ndarray
    srz: np.ndarray
    srr: np.ndarray
    scc: np.ndarray
    method: str = "rsf"
    error: np.ndarray | None = None

    szr = renamed(
        "srz", "one shear name per geometry: sxz for plane piles, srz for solids of revolution"
    )

    def upsilon(self, phi_deg, *, three_d=False):
        """Coulomb yield function ``R / (P sin phi)``: of the r-z plane (as the paper, Fig. 8)
        or, with ``three_d=True``, of the largest and smallest of the three principal
        stresses (the hoop stress is the third)."""
        P, R = mohr(self.szz, self.srz, self.srr)
        s = math.sin(math.radians(phi_deg))
        if three_d:
            hi = np.maximum(P + R, self.scc)
            lo = np.minimum(P - R, self.scc)
            P, R = 0.5 * (hi + lo), 0.5 * (hi - lo)
        with np.errstate(invalid="ignore", divide="ignore"):
            out = R / (P * s)
        out = np.where(P > 0, out, np.inf)
        return np.where(((P == 0) & (R == 0)) | np.isnan(P), np.nan, out)

    @property
    def psi(self):
        """Angle (degrees) of the major principal axis of the r-z plane to the downward
        vertical, positive leaning outwards."""
        with np.errstate(invalid="ignore"):
            ang = 0.5 * np.degrees(np.arctan2(2.0 * self.srz, self.szz - self.srr))
        return np.where(ang <= -90.0, ang + 180.0, ang)


@dataclass(frozen=True)
class HeapStress(StressField):
    """Stress components inside a 3D heap at a set of points (the query's shape).

    Attributes
    ----------
    szz, sxz, syz : ndarray
        Vertical normal stress and the two vertical shears (``z`` down, compression
        positive; ``sxz > 0`` where the shear pushes material below towards +x, as in a
        plane pile's right flank), in units of ``rho_g`` times length. NaN outside the
        material.
    sxx, syy, sxy : ndarray
        Horizontal stresses from the heap's 3D closure with the fabric at each point.
    method : str
        ``"march"`` (the 3D depth march).
    error : ndarray or None
        The estimated error of ``szz``: twice the difference from the march on cells twice
        as wide.

    Examples
    --------
    >>> import raypile as rp
    >>> heap = rp.Heap.cone(rp.FPA(rp.Material(30)), height=1.0, cells=64)
    >>> st = heap.base_stress([0.0, 0.5], [0.0, 0.0])
    >>> st.shear is st.sxz, st.szz.shape, st.method
    (True, (2,), 'march')
    >>> bool(abs(st.szz[1] - 0.5621) < 0.01)  # the cone's RSF value there: 0.562093
    True
    """

    szz: np.ndarray
    sxz: np.ndarray
    syz: np.ndarray
    sxx: np.ndarray
    syy: np.ndarray
    sxy: np.ndarray
    method: str = "march"
    error: np.ndarray | None = None

    def tensor(self):
        """The full stress tensor, shape ``query + (3, 3)`` in ``(x, y, z)`` order."""
        rows = [
            [self.sxx, self.sxy, self.sxz],
            [self.sxy, self.syy, self.syz],
            [self.sxz, self.syz, self.szz],
        ]
        return np.stack([np.stack(r, -1) for r in rows], -2)

    def principal(self):
        """The principal stresses, ascending, shape ``query + (3,)`` (NaN outside)."""
        T = self.tensor()
        bad = ~np.all(np.isfinite(T), axis=(-2, -1))
        out = np.linalg.eigvalsh(np.where(bad[..., None, None], 0.0, T))
        return np.where(bad[..., None], np.nan, out)

    def upsilon(self, phi_deg):
        """Coulomb yield function of the largest and smallest principal stresses,
        ``(s1 - s3) / ((s1 + s3) sin phi)``: 1 at incipient failure, ``inf`` in tension, NaN
        outside the material or where the stress vanishes."""
        phi = angle_deg(phi_deg, "phi_deg", 0.0, 90.0)
        ev = self.principal()
        lo, hi = ev[..., 0], ev[..., 2]
        P, R = 0.5 * (hi + lo), 0.5 * (hi - lo)
        with np.errstate(invalid="ignore", divide="ignore"):
            out = R / (P * math.sin(math.radians(phi)))
        out = np.where(P > 0, out, np.inf)
        return np.where(((P == 0) & (R == 0)) | np.isnan(P), np.nan, out)
