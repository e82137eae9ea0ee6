"""The granular material: a cohesionless Coulomb medium fixed by its angle of repose."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..core.deprecation import renamed
from ..core.validation import phi_deg as _phi_deg

__all__ = ["Material"]


@dataclass(frozen=True)
class Material:
    """A cohesionless Coulomb material with angle of repose (friction angle) ``phi``.

    The paper identifies the angle of repose of a normal pile with the friction angle
    of the Coulomb criterion ``|s_nm| <= tan(phi) s_nn`` (eq. (eqCoulomb1)).

    Parameters
    ----------
    phi_deg : float
        Angle of repose in degrees, in the supported range ``1 <= phi_deg <= 89``
        (:class:`~raypile.AngleRangeError` outside it).

    Attributes
    ----------
    phi_rad : float
        Angle of repose in radians (public angles are in degrees; radians carry ``_rad``).
    psi_deg, psi_rad : float
        ``(pi - 2 phi)/4``: the angle of the major principal axis to the vertical at an IFS
        free surface (eq. (eqPsionslope)), in degrees and radians. raypile 0.2's ``phi``
        and ``psi`` (radians) still read, with a ``DeprecationWarning``.
    c : float
        ``cot(phi)``: the free surface of a normal pile is ``r = c z``.
    eta0 : float
        ``1/(1 + 2 tan^2 phi)``, the IFS ratio ``s_rr/s_zz`` at the surface (eq. (eqby2b)).
    eta_min, eta_max : float
        Rankine's active and passive coefficients ``(1 - sin phi)/(1 + sin phi)`` and its
        inverse (eq. (limits)).

    Examples
    --------
    >>> sand = Material(30)
    >>> round(sand.psi_deg, 12), round(sand.eta0, 12)
    (30.0, 0.6)
    """

    phi_deg: float
    phi_rad: float = field(init=False, repr=False)

    def __post_init__(self):
        phi_deg = _phi_deg(self.phi_deg)
        object.__setattr__(self, "phi_deg", phi_deg)
        object.__setattr__(self, "phi_rad", math.radians(phi_deg))

    phi = renamed("phi_rad", "public angles are in degrees, radians carry the suffix _rad")
    psi = renamed("psi_rad", "public angles are in degrees, radians carry the suffix _rad")

    @property
    def tan_phi(self) -> float:
        return math.tan(self.phi_rad)

    @property
    def sin_phi(self) -> float:
        return math.sin(self.phi_rad)

    @property
    def c(self) -> float:
        return 1.0 / math.tan(self.phi_rad)

    @property
    def psi_rad(self) -> float:
        return (math.pi - 2.0 * self.phi_rad) / 4.0

    @property
    def psi_deg(self) -> float:
        return math.degrees(self.psi_rad)

    @property
    def eta0(self) -> float:
        return 1.0 / (1.0 + 2.0 * self.tan_phi**2)

    @property
    def eta_min(self) -> float:
        s = self.sin_phi
        return (1.0 - s) / (1.0 + s)

    @property
    def eta_max(self) -> float:
        return 1.0 / self.eta_min
