"""Small result types shared by every layer."""

from __future__ import annotations

import operator
import warnings
from typing import NamedTuple

__all__ = ["Force", "Force3D", "LegacyForce", "LegacyConeForce"]

# what every deprecation below says comes next
_NEXT = "raypile 0.4 makes the positional order (fx, fz), as in every other Force"


class Force(NamedTuple):
    """A force on a surface, per unit ``rho g`` times the body's units: ``(fx, fz)``.

    ``fx`` is horizontal (positive towards +x, or outwards for a cone's radius), ``fz``
    vertical, positive downwards (compression on the base, or pushing a support down).
    Every force-returning call returns one: :meth:`Pile.support_force
    <raypile.Pile.support_force>`, ``Traction.resultant``, ``MarchResult.support_forces``
    and every solver's ``base_force`` a plain ``Force``; :meth:`Pile.base_force
    <raypile.Pile.base_force>`, :meth:`LoadResponse.net_force
    <raypile.LoadResponse.net_force>` and :meth:`MarchResult.force
    <raypile.MarchResult.force>` a :class:`LegacyForce`, and :meth:`Cone.base_force
    <raypile.Cone.base_force>` and :meth:`AxisymMarch.force <raypile.AxisymMarch.force>` a
    :class:`LegacyConeForce`: forces whose ``.fx`` and ``.fz`` are right and whose
    positional or numeric use keeps raypile 0.2's shape, with a ``DeprecationWarning``,
    through this release. Read forces by name, ``f.fx`` and
    ``f.fz``: that works on all of them, now and after. For a cone, ``fz`` is the total
    vertical force on the base and ``fx`` is 0 (the radial shear sums to nothing over the
    azimuths).

    Examples
    --------
    >>> import raypile as rp
    >>> f = rp.Force(fx=0.0, fz=2.5)
    >>> f.fz, f.fx, tuple(f)
    (2.5, 0.0, (0.0, 2.5))
    """

    fx: float
    fz: float


def _rebuild(cls, fx, fz):
    """Unpickle a :class:`LegacyForce` (its constructor takes keywords only)."""
    return cls(fx=fx, fz=fz)


class LegacyForce(Force):
    """A :class:`Force` that keeps raypile 0.2's positional order ``(Fz, Fx)``: transitional.

    ``Pile.base_force``, ``LoadResponse.net_force`` and ``MarchResult.force`` returned the
    plain tuple ``(Fz, Fx)`` in raypile 0.2; they return this now, so that
    ``fz, fx = pile.base_force()`` keeps its numbers while ``f.fx`` and ``f.fz`` already
    read as on every other :class:`Force`. It is a ``Force`` (``isinstance`` holds) and a
    tuple stored in 0.2's order, so every positional or tuple-level use gives 0.2's values
    in 0.2's order: unpacking, iteration, indexing and slicing, ``tuple()``,
    ``numpy.asarray``, ``==`` with a tuple, hashing, ``len`` and pickling. Unpacking,
    iterating and indexing (everything that reads it by position through Python,
    ``numpy.asarray`` included) warn with a ``DeprecationWarning``: raypile 0.4 returns a
    plain ``Force`` there, whose positional order is ``(fx, fz)``. Read it by name,
    ``f.fz`` and ``f.fx``, which keep their meaning.

    ``==`` and hashing are those of the stored tuple, so a ``LegacyForce`` equals the tuple
    ``(fz, fx)``, not the ``Force(fx, fz)`` of the same force: compare forces by their
    fields. ``_fields`` is ``("fz", "fx")`` (the positional order) and ``_make`` takes the
    values in that order; the constructor takes keywords only.

    Parameters
    ----------
    fx, fz : float
        Horizontal and vertical components, as in :class:`Force` (keywords only).

    Examples
    --------
    >>> import raypile as rp
    >>> f = rp.LegacyForce(fx=0.25, fz=2.0)
    >>> f
    LegacyForce(fz=2.0, fx=0.25)
    >>> f.fz, f.fx, isinstance(f, rp.Force), f == (2.0, 0.25)
    (2.0, 0.25, True, True)

    raypile 0.2's spelling still gives 0.2's order, with a warning:

    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     fz, fx = f
    >>> fz, fx, caught[0].category.__name__
    (2.0, 0.25, 'DeprecationWarning')
    """

    __slots__ = ()
    _fields = ("fz", "fx")

    def __new__(cls, *, fx, fz):
        return tuple.__new__(cls, (fz, fx))

    # the stored tuple is (fz, fx): Force's accessors (by position) would swap them
    @property
    def fx(self):
        """Horizontal component (as on every :class:`Force`)."""
        return tuple.__getitem__(self, 1)

    @property
    def fz(self):
        """Vertical component, positive downwards (as on every :class:`Force`)."""
        return tuple.__getitem__(self, 0)

    def __iter__(self):
        # CPython unpacks a tuple subclass through __iter__, and so do tuple(), list()
        # and numpy's conversion: all of them pass here
        warnings.warn(
            "unpacking or iterating a force in raypile 0.2's order (Fz, Fx) is deprecated: "
            f"read it by name, fz, fx = f.fz, f.fx; {_NEXT}.",
            DeprecationWarning,
            stacklevel=2,
        )
        return tuple.__iter__(self)

    def __getitem__(self, index):
        try:
            i = operator.index(index)
        except TypeError:
            old, new = "slicing a force", "f.fz and f.fx"
        else:
            by_name = {0: "f.fz", -2: "f.fz", 1: "f.fx", -1: "f.fx"}
            old, new = f"f[{i}]", by_name.get(i, "f.fz and f.fx")
        warnings.warn(
            f"{old} in raypile 0.2's order (Fz, Fx) is now {new}; {_NEXT}.",
            DeprecationWarning,
            stacklevel=2,
        )
        return tuple.__getitem__(self, index)

    def __repr__(self):
        return f"{type(self).__name__}(fz={self.fz!r}, fx={self.fx!r})"

    def __reduce__(self):
        return (_rebuild, (type(self), self.fx, self.fz))

    def _asdict(self):
        """``{"fz": ..., "fx": ...}`` (in the positional order, as ``_fields``)."""
        return {"fz": self.fz, "fx": self.fx}

    def _replace(self, **changes):
        """A copy with the fields ``fx`` and/or ``fz`` replaced."""
        fx, fz = changes.pop("fx", self.fx), changes.pop("fz", self.fz)
        if changes:
            raise TypeError(f"Got unexpected field names: {sorted(changes)!r}")
        return type(self)(fx=fx, fz=fz)

    def index(self, value, *args):
        """Position of ``value`` in ``(fz, fx)``: deprecated, as any positional use."""
        warnings.warn(
            f"the position of a value in a force (raypile 0.2's order (Fz, Fx)) is "
            f"deprecated: read it by name, f.fz and f.fx; {_NEXT}.",
            DeprecationWarning,
            stacklevel=2,
        )
        return tuple.index(self, value, *args)


class LegacyConeForce(float):
    """The vertical force on a cone's base as raypile 0.2's float, with ``.fx`` and ``.fz``:
    transitional.

    ``Cone.base_force`` and ``AxisymMarch.force`` returned a float in raypile 0.2 (the
    vertical force on the base); they return this now: a ``float`` of the same value whose
    ``.fz`` is that value, as a plain float, and ``.fx`` 0 (the radial shear sums to
    nothing over the azimuths), as on a :class:`Force`. It is not a ``Force`` (a float
    cannot be a tuple); the solver's ``cone.solver().base_force()`` is one, and so is
    ``rp.Force(f.fx, f.fz)``.

    Using it as a number (arithmetic, comparisons, ``abs``, ``round``, ``float()``,
    ``int()``, ``bool()``, and numpy, which converts it with ``float()``) gives 0.2's
    numbers with a ``DeprecationWarning``: raypile 0.4 returns a :class:`Force` there.
    Read ``f.fz``, which keeps its meaning. Printing, formatting, hashing and pickling do
    not warn, and neither does ``math`` (it reads the float's value directly); their
    numbers are 0.2's too.

    Parameters
    ----------
    fz : float
        The vertical force on the base.

    Examples
    --------
    >>> import raypile as rp
    >>> f = rp.LegacyConeForce(fz=0.5)
    >>> f
    LegacyConeForce(fz=0.5)
    >>> f.fz, f.fx, isinstance(f, float)
    (0.5, 0.0, True)

    raypile 0.2's use as a number still gives its numbers, with a warning:

    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     ratio = f / 0.25
    >>> ratio, caught[0].category.__name__
    (2.0, 'DeprecationWarning')
    """

    __slots__ = ()

    def __new__(cls, fz):
        return float.__new__(cls, fz)

    @property
    def fx(self):
        """Horizontal component: 0 (the radial shear sums to nothing over the azimuths)."""
        return 0.0

    @property
    def fz(self):
        """The vertical force on the base, as a plain float."""
        return float.__float__(self)

    def __repr__(self):
        return f"{type(self).__name__}(fz={self.fz!r})"

    def __reduce__(self):
        return (type(self), (self.fz,))

    # str() and format() print the number as 0.2 did (float's own, which do not warn)
    __str__ = float.__repr__
    __hash__ = float.__hash__


def _warning_number_use(name):
    """``float.<name>``, with the DeprecationWarning of using a cone's force as a number."""
    method = getattr(float, name)

    def use(self, *args):
        warnings.warn(
            "using a cone's base force (Cone.base_force(), AxisymMarch.force()) as a number, "
            "raypile 0.2's float, is deprecated: read its vertical force by name, "
            "cone.base_force().fz; raypile 0.4 returns a Force (fx, fz) there.",
            DeprecationWarning,
            stacklevel=2,
        )
        return method(self, *args)

    use.__name__ = use.__qualname__ = name
    use.__doc__ = f"``float.{name}``: deprecated, read ``.fz``."
    return use


for _name in (
    *("__add__", "__sub__", "__mul__", "__truediv__", "__floordiv__", "__mod__"),
    *("__radd__", "__rsub__", "__rmul__", "__rtruediv__", "__rfloordiv__", "__rmod__"),
    *("__divmod__", "__rdivmod__", "__pow__", "__rpow__", "__neg__", "__pos__", "__abs__"),
    *("__lt__", "__le__", "__gt__", "__ge__", "__eq__", "__ne__"),
    *("__bool__", "__float__", "__int__", "__trunc__", "__floor__", "__ceil__", "__round__"),
):
    setattr(LegacyConeForce, _name, _warning_number_use(_name))
del _name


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
