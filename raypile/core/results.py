"""Small result types shared by every layer."""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["Force", "Force3D"]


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


class Force3D(NamedTuple):
    """A force in three dimensions, per unit ``rho g`` times the heap's units cubed:
    ``(fx, fy, fz)``.

    ``fx``, ``fy`` are horizontal (positive towards +x, +y), ``fz`` vertical, positive
    downwards (compression on the base, or pushing a support down), as :class:`Force`.
    Returned by :meth:`Heap.base_force <raypile.Heap.base_force>` and
    :meth:`Heap.support_force <raypile.Heap.support_force>`.

    Examples
    --------
    >>> import raypile as rp
    >>> f = rp.Force3D(fx=0.0, fy=0.0, fz=1.5)
    >>> f.fz, tuple(f)
    (1.5, (0.0, 0.0, 1.5))
    """

    fx: float
    fy: float
    fz: float
