"""Small result types shared by every layer."""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["Force"]


class Force(NamedTuple):
    """A force on a surface, per unit ``rho g`` times the body's units: ``(fx, fz)``.

    ``fx`` is horizontal (positive towards +x, or outwards for a cone's radius), ``fz``
    vertical, positive downwards (compression on the base, or pushing a support down).
    Returned by :meth:`Pile.support_force <raypile.Pile.support_force>`,
    ``Traction.resultant``, ``MarchResult.support_forces`` and every solver's
    ``base_force``. ``Pile.base_force`` and ``LoadResponse.net_force`` keep raypile 0.2's
    order ``(Fz, Fx)`` in this release, and ``Cone.base_force`` its float. For a cone, ``fz`` is the
    total vertical force on the base and ``fx`` is 0 (the radial shear sums to nothing
    over the azimuths).

    Examples
    --------
    >>> import raypile as rp
    >>> f = rp.Force(fx=0.0, fz=2.5)
    >>> f.fz, f.fx, tuple(f)
    (2.5, 0.0, (0.0, 2.5))
    """

    fx: float
    fz: float
