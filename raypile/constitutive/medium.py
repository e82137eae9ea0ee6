"""Linear media: wave speeds, ray amplitudes, and reflection/transmission at interfaces.

A linear medium closes the 2D stress equations (z down, x to the right, compression
positive, paper eq. (eqpde))::

    d_x sxx + d_z sxz = 0
    d_x sxz + d_z szz = rho g

with the Cartesian relation ``sxx = eta szz + mu sxz`` (eq. (eqlinclosurexz): on the right
of a normal pile ``mu`` is the OSL ``mu``, on the left it is ``-mu``). Stress then travels
along two straight characteristics with slopes ``dx/dz`` equal to the roots of
``v**2 - mu v - eta = 0`` (eq. (eqvelocities)). A ray of slope ``v`` carrying ``szz``
carries ``sxz = v szz`` and ``sxx = v**2 szz``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..core.errors import InputTypeError, InvalidInputError, SupportedRangeError
from ..core.validation import real_array, real_scalar
from .split import split

#: characteristic slopes |dx/dz| the engine supports: the chord tables are exact to
#: 1e-12 times (1 + |slope|) of the pile's size, so the base carries the weight to 1e-9 for
#: slopes up to 1e3 (FPA and BCC of any phi in [1, 89] degrees lie in 0.012 .. 115)
SLOPE_MIN, SLOPE_MAX = 1e-3, 1e3

__all__ = ["Medium", "Interface"]


@dataclass(frozen=True)
class Medium:
    """A linear medium ``sxx = eta szz + mu sxz`` in Cartesian coordinates.

    Parameters
    ----------
    eta : float
        Ratio ``sxx/szz`` where ``sxz = 0``; must be positive so that the two
        characteristics lean to opposite sides of the vertical.
    mu : float
        Coupling of ``sxx`` to the shear ``sxz`` (sign as in the paper for ``x > 0``).

    Attributes
    ----------
    v_plus, v_minus : float
        Characteristic slopes ``dx/dz`` (z down), ``v_plus > 0 > v_minus``. On the right of
        a normal pile these are the paper's ``c1`` (outward) and ``c2`` (inward).
    a_plus, a_minus : float
        Fractions of a point weight sent down each ray (``A1, A2`` on the right of a
        normal pile): ``a_plus + a_minus = 1`` (weight) and
        ``a_plus v_plus + a_minus v_minus = 0`` (no net shear), so
        ``a_plus/a_minus = |v_minus/v_plus|``.

    Examples
    --------
    The FPA medium on the right of a normal pile of ``phi = 30`` degrees: its
    characteristics are the principal axes, at ``psi = 30`` degrees to the vertical, and a
    point weight splits between them without net shear:

    >>> import raypile as rp
    >>> m = rp.Medium.principal_axis(30)
    >>> m.eta, round(m.mu, 6), round(rp.FPA(rp.Material(30)).mu, 6)
    (1.0, -1.154701, -1.154701)
    >>> round(m.v_plus, 6), round(m.v_minus, 6)  # tan(psi), -cot(psi)
    (0.57735, -1.732051)
    >>> round(m.a_plus, 6), round(m.a_minus, 6)
    (0.75, 0.25)
    >>> abs(m.a_plus * m.v_plus + m.a_minus * m.v_minus) < 1e-12
    True
    """

    eta: float
    mu: float

    def __post_init__(self):
        eta = real_scalar(self.eta, "eta")
        mu = real_scalar(self.mu, "mu")
        if eta <= 0:
            raise InvalidInputError(
                f"eta = {eta!r} must be positive: with eta <= 0 both characteristics lean "
                "the same way and a point weight cannot be carried without net shear."
            )
        object.__setattr__(self, "eta", eta)
        object.__setattr__(self, "mu", mu)
        slopes = (abs(self.v_plus), abs(self.v_minus))
        if not (SLOPE_MIN <= min(slopes) and max(slopes) <= SLOPE_MAX):
            raise SupportedRangeError(
                f"Medium(eta={eta:.6g}, mu={mu:.6g}) has characteristics of slopes dx/dz = "
                f"{self.v_plus:.6g} and {self.v_minus:.6g}; raypile supports |dx/dz| from "
                f"{SLOPE_MIN:g} to {SLOPE_MAX:g}: beyond them the rays are so nearly "
                "vertical or horizontal that the geometry cannot be resolved to the stated "
                "accuracy. Choose parameters further from that limit."
            )

    @classmethod
    def principal_axis(cls, psi_deg: float) -> Medium:
        """FPA medium whose major principal axis is at ``psi_deg`` to the downward vertical.

        Isotropic where ``sxz = 0`` (eta = 1) with ``mu = -2 cot(2 Psi)``; the
        characteristics are the principal axes. ``psi_deg > 0`` tilts the axis towards +x.
        """
        psi = math.radians(real_scalar(psi_deg, "psi_deg"))
        if not 0 < abs(psi) < math.pi / 2:
            raise InvalidInputError(f"psi_deg = {psi_deg!r} must satisfy 0 < |psi_deg| < 90.")
        try:
            return (
                cls(1.0, -2.0 / math.tan(2.0 * psi)) if abs(psi) != math.pi / 4 else cls(1.0, 0.0)
            )
        except SupportedRangeError as exc:
            raise SupportedRangeError(
                f"principal_axis(psi_deg={psi_deg!r}): the principal axis is within "
                f"{min(abs(psi_deg), 90 - abs(psi_deg)):.3g} deg of the vertical or the "
                f"horizontal. {exc}"
            ) from None

    @property
    def _root(self) -> float:
        # sqrt(mu^2 + 4 eta) without overflowing mu^2
        return math.hypot(self.mu, 2.0 * math.sqrt(self.eta))

    @property
    def v_plus(self) -> float:
        # each root in the form that does not cancel (Vieta: v_plus v_minus = -eta)
        if self.mu >= 0:
            return 0.5 * (self.mu + self._root)
        return 2.0 * self.eta / (self._root - self.mu)

    @property
    def v_minus(self) -> float:
        if self.mu > 0:
            return -2.0 * self.eta / (self.mu + self._root)
        return 0.5 * (self.mu - self._root)

    @property
    def slopes(self) -> tuple[float, float]:
        return self.v_plus, self.v_minus

    @property
    def a_plus(self) -> float:
        return -self.v_minus / (self.v_plus - self.v_minus)

    @property
    def a_minus(self) -> float:
        return self.v_plus / (self.v_plus - self.v_minus)

    def rotated(self, angle_deg: float) -> Medium:
        """The same fabric turned by ``angle_deg``.

        Angles are measured like the principal angle Psi: a material direction at Psi from
        the downward vertical ends up at ``Psi + angle_deg`` (positive turns the downward
        direction towards +x). The closure holds in the rotated body frame; for FPA media,
        ``Medium.principal_axis(p).rotated(t) == Medium.principal_axis(p + t)``.

        Raises
        ------
        InvalidInputError
            If the rotated closure is not hyperbolic with one characteristic on each side
            of the vertical (``eta <= 0``), or if ``sxx`` drops out of it.
        """
        t = math.radians(real_scalar(angle_deg, "angle_deg"))
        c, s = math.cos(t), math.sin(t)
        # body-frame stress S_b = R^T S R with R mapping (sin P, cos P) -> (sin(P+t), cos(P+t))
        # in (x, z) components; the closure is S_b,xx - eta S_b,zz - mu S_b,xz = 0.
        # S_b,xx = c^2 sxx - 2 c s sxz + s^2 szz ; S_b,zz = s^2 sxx + 2 c s sxz + c^2 szz
        # S_b,xz = c s sxx + (c^2 - s^2) sxz - c s szz
        a_xx = c * c - self.eta * s * s - self.mu * c * s
        a_zz = s * s - self.eta * c * c + self.mu * c * s
        a_xz = -2 * c * s - self.eta * 2 * c * s - self.mu * (c * c - s * s)
        if abs(a_xx) < 1e-12:
            raise InvalidInputError(
                f"turned by {angle_deg} deg the closure no longer fixes sxx; "
                "choose a smaller angle."
            )
        return Medium(-a_zz / a_xx, -a_xz / a_xx)

    def mirrored(self) -> Medium:
        """The same medium seen in a mirror ``x -> -x`` (slopes change sign)."""
        return Medium(self.eta, -self.mu)

    def sxx(self, szz, sxz):
        """The closure itself: ``sxx = eta szz + mu sxz``."""
        return self.eta * real_array(szz, "szz") + self.mu * real_array(sxz, "sxz")


@dataclass(frozen=True)
class Interface:
    """A vertical interface at ``x = x`` between two linear media (paper Sec. 2.9).

    A ray arriving from one side (the incoming characteristic of that side) splits into a
    reflected ray (the outgoing characteristic of the same side) and a transmitted ray (the
    outgoing characteristic of the other side). Conservation of ``int szz dx`` and of
    ``int sxz dx`` across the depth of incidence (equivalently continuity of ``sxx`` and
    ``sxz`` at the interface) gives::

        R + T = 1,   R v_reflected + T v_transmitted = v_incident

    For the centreline of a normal OSL pile this is eq. (reftrans):
    ``R = (1 - |c2/c1|)/2`` and ``T = (1 + |c2/c1|)/2``.

    Parameters
    ----------
    x : float
        Position of the interface.
    left, right : Medium
        The media on either side.

    Examples
    --------
    The centreline of a normal FPA pile at ``phi = 30`` degrees, where ``|c2/c1| = 3``:
    the reflected ray carries a negative weight, the transmitted one twice the incident.

    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> iface = rp.Interface(0.0, fpa.left_medium, fpa.right_medium)
    >>> R, T = iface.coefficients("right")
    >>> round(R, 6), round(T, 6), round(R + T, 12)
    (-1.0, 2.0, 1.0)
    """

    x: float
    left: Medium
    right: Medium

    def __post_init__(self):
        object.__setattr__(self, "x", real_scalar(self.x, "Interface.x"))
        for name in ("left", "right"):
            if not isinstance(getattr(self, name), Medium):
                raise InputTypeError(
                    f"Interface.{name} must be a raypile.Medium, got "
                    f"{type(getattr(self, name)).__name__}."
                )

    def coefficients(self, from_side: str) -> tuple[float, float]:
        """``(R, T)`` for a ray arriving from ``'right'`` or ``'left'``."""
        if from_side == "right":
            vi, vr, vt = self.right.v_minus, self.right.v_plus, self.left.v_minus
        elif from_side == "left":
            vi, vr, vt = self.left.v_plus, self.left.v_minus, self.right.v_plus
        else:
            raise InvalidInputError(f"from_side must be 'left' or 'right', got {from_side!r}.")
        r, t = split(vi, vr, vt)  # the one kernel of every interface (raypile.constitutive.split)
        return float(r), float(t)
