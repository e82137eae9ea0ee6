"""Construction history: which medium holds where in a pile.

A history divides the plane into vertical bands, each holding one linear
:class:`~raypile.Medium`, separated by vertical interfaces (for a normal pile: the
centreline of the original pile, Sec. 2.9). Carving a pile later (Sec. 4) does not change
its history: the grains that remain keep the medium they were buried with, and the
centreline of the parent stays where it was even if it is no longer inside the pile.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..constitutive.closure import OSL, Closure, check_closure
from ..constitutive.material import Material
from ..constitutive.medium import Interface, Medium
from ..core.errors import HistoryError, InputTypeError
from ..core.validation import real_array, real_scalar

__all__ = ["History", "NonlinearHistory"]


@dataclass(frozen=True)
class History:
    """Media in vertical bands ``media[0] | x0 | media[1] | x1 | ...``.

    Parameters
    ----------
    media : tuple of Medium
        One medium per band, left to right.
    interfaces : tuple of float
        Sorted x positions of the interfaces; one fewer than ``media``.
    material : Material
        Sets the friction angle used by the yield function.
    description : str
        Human-readable account of how the pile was built.

    Examples
    --------
    A normal pile has two bands, one each side of the centreline it was poured along.
    BCC's two media are the same (``mu = 0``), so a single medium filling the whole pile
    gives the same base stress, ``s_zz(0) = 0.690983`` for ``phi = 30`` degrees:

    >>> import raypile as rp
    >>> sand = rp.Material(30)
    >>> poured = rp.History.normal(rp.BCC(sand))
    >>> poured.interfaces, len(poured.media)
    ((0.0,), 2)
    >>> [int(b) for b in poured.band([-1.0, 0.0, 1.0])]  # the centreline is in the right band
    [0, 1, 1]
    >>> uniform = rp.History.uniform(rp.Medium(sand.eta0, 0.0), sand, "filled in a bin")
    >>> triangle = rp.Pile.normal(rp.BCC(sand)).polygon
    >>> [round(float(rp.Pile(triangle, h).base_stress([0.0]).szz[0]), 6) for h in (poured, uniform)]
    [0.690983, 0.690983]
    """

    media: tuple
    interfaces: tuple
    material: Material
    description: str = ""

    def __post_init__(self):
        if isinstance(self.media, Medium) or not isinstance(self.media, (tuple, list)):
            raise InputTypeError(
                "History.media must be a non-empty tuple or list of Medium, got "
                f"{type(self.media).__name__}."
            )
        media = tuple(self.media)
        if not media or not all(isinstance(m, Medium) for m in media):
            raise InputTypeError("History.media must be a non-empty sequence of Medium.")
        if not isinstance(self.interfaces, (tuple, list)):
            raise InputTypeError(
                "History.interfaces must be a tuple or list of x positions, got "
                f"{type(self.interfaces).__name__} (write (x,) for one interface)."
            )
        if not isinstance(self.description, str):
            raise InputTypeError(
                f"History.description must be a str, got {type(self.description).__name__}."
            )
        interfaces = tuple(real_scalar(x, "interface x") for x in self.interfaces)
        if len(interfaces) != len(media) - 1:
            raise HistoryError(
                f"a history with {len(media)} media needs {len(media) - 1} interfaces, "
                f"got {len(interfaces)}."
            )
        if any(b <= a for a, b in zip(interfaces, interfaces[1:])):
            raise HistoryError(f"interfaces must be strictly increasing, got {interfaces}.")
        if len(interfaces) > 1:
            raise HistoryError(
                "the ray engine handles at most one interface (the centreline of a normal "
                f"pile); this history has {len(interfaces)}."
            )
        if not isinstance(self.material, Material):
            raise InputTypeError("History.material must be a raypile.Material.")
        object.__setattr__(self, "media", media)
        object.__setattr__(self, "interfaces", interfaces)

    @classmethod
    def normal(cls, closure: Closure, apex_x: float = 0.0) -> History:
        """A normal pile poured from a point source above ``apex_x`` (Fig. 1a)."""
        if not isinstance(closure, Closure):
            raise InputTypeError(
                f"closure must be a raypile closure (FPA, BCC, OSL), got {type(closure).__name__}."
            )
        if not closure.linear:
            raise HistoryError(
                f"{closure.name} is not a linear closure, so stress does not travel along "
                "straight light rays and a band history cannot hold it; use "
                "rp.NonlinearHistory.normal (rp.Pile.normal does so for you), whose piles "
                "are solved by the march."
            )
        if not isinstance(closure, OSL):
            raise InputTypeError(
                f"{type(closure).__name__} says it is linear but is not an OSL closure (which "
                "provides left_medium and right_medium); subclass rp.OSL, or set "
                "linear = False to have its piles solved by the march."
            )
        U = np.linspace(-closure.material.tan_phi, closure.material.tan_phi, 9)
        if not np.allclose(closure.C(U), closure.eta + closure.mu * U, rtol=1e-12, atol=1e-12):
            raise HistoryError(
                f"{type(closure).__name__} overrides C(U), which is no longer eta + mu U, yet "
                "says it is linear: the rays would use eta and mu and ignore it. Set "
                "linear = False (the march then solves its piles)."
            )
        apex_x = real_scalar(apex_x, "apex_x")
        return cls(
            (closure.left_medium, closure.right_medium),
            (apex_x,),
            closure.material,
            f"normal pile, {closure!r}, poured at x = {apex_x:g}",
        )

    @classmethod
    def uniform(cls, medium: Medium, material: Material, description: str = "") -> History:
        """One medium everywhere (no interface)."""
        return cls((medium,), (), material, description or f"uniform {medium!r}")

    @property
    def interface(self) -> Interface | None:
        if not self.interfaces:
            return None
        return Interface(self.interfaces[0], self.media[0], self.media[1])

    def band(self, x):
        """Index of the band holding each x (``x`` on an interface belongs to the right)."""
        return np.searchsorted(np.asarray(self.interfaces), real_array(x, "x"), side="right")

    def medium_at(self, x: float) -> Medium:
        """The medium at the position ``x`` (a number)."""
        return self.media[int(self.band(real_scalar(x, "x")))]


@dataclass(frozen=True)
class NonlinearHistory:
    """A pile poured from a point source above ``apex_x`` with a non-linear closure.

    The closure ``s_rr/s_zz = C(U)`` is written in the polar frame of that normal pile
    (``r = |x - apex_x|``), so in Cartesian coordinates ``s_xx = s_zz C(side U)`` with
    ``U = s_xz/s_zz`` and ``side = sign(x - apex_x)`` (as the paper turns eq. (fixedpa)
    into eq. (fixedpaxz)). For a closure even in ``U`` (IFE, the |U| form of FPA) the
    side does not matter. Carving keeps ``apex_x``. Stress does not travel along straight
    rays, so these piles are solved by the march (:func:`raypile.march`).

    Parameters
    ----------
    closure : Closure
        IFE, ``FPA(material, form="abs")``, or a subclass of :class:`~raypile.Closure`
        with ``C(U)`` and ``dC(U)`` (and ``U_max`` if it is defined only for
        ``|U| <= U_max``).
    apex_x : float
        The centreline of the pile as it was poured.
    description : str
        Human-readable account of how the pile was built (made up from the closure and
        ``apex_x`` if empty).

    Examples
    --------
    :meth:`Pile.normal` gives a non-linear closure this history; its piles are solved by
    the march, whose base carries the weight to the march's accuracy:

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.IFE(rp.Material(30)))
    >>> type(pile.history).__name__, pile.history.interfaces
    ('NonlinearHistory', (0.0,))
    >>> pile.history.description
    'normal pile, IFE(Material(phi_deg=30.0)), poured at x = 0'
    >>> result = pile.march_solution(nx=64)
    >>> result.law, round(result.force().fz / pile.weight, 4)
    ('IFE', 1.0)
    """

    closure: Closure
    apex_x: float = 0.0
    description: str = ""

    #: a non-linear history: its piles are solved by the march only
    nonlinear = True

    def __post_init__(self):
        if not isinstance(self.closure, Closure):
            raise InputTypeError(
                "closure must be a raypile closure (IFE, FPA(..., form='abs'), or a subclass "
                f"of rp.Closure), got {type(self.closure).__name__}."
            )
        check_closure(self.closure)
        object.__setattr__(self, "apex_x", real_scalar(self.apex_x, "apex_x"))
        if not isinstance(self.description, str):
            raise InputTypeError(
                f"description must be a str, got {type(self.description).__name__}."
            )
        if not self.description:
            object.__setattr__(
                self,
                "description",
                f"normal pile, {self.closure!r}, poured at x = {self.apex_x:g}",
            )

    @classmethod
    def normal(cls, closure: Closure, apex_x: float = 0.0) -> NonlinearHistory:
        """A normal pile of ``closure`` poured above ``apex_x``."""
        return cls(closure, apex_x)

    @property
    def material(self) -> Material:
        return self.closure.material

    @property
    def interfaces(self) -> tuple:
        """The centreline (where ``side`` changes), as for a band history."""
        return (self.apex_x,)
