"""One interface for every solver, in the manner of scipy's ``solve_ivp`` and ``OdeSolver``.

A :class:`Solver` computes the stress field of one body by one method. The body (a
:class:`~raypile.Pile` or a :class:`~raypile.Cone`) holds the polygon, the fabric, rho g
and the supports, validates the points it is asked about and masks what lies outside the
material; the solver does the work. Every public ``method=`` argument takes a name from
one vocabulary, or a :class:`Solver` subclass:

``"rays"``
    the exact ray engine (linear media, plane piles of any shape, with supports and loads);
``"march"``
    the finite-volume march of the stress equations (any closure, plane or axisymmetric;
    second order, with an error estimate from half as many cells);
``"rsf"``
    the radial stress field of a normal cone (to about 1e-9);
``"auto"``
    the solver of lowest ``priority`` that applies to the body.

Solvers are registered by :func:`register`; :func:`resolve` turns a ``method=`` argument
into a solver of the body, or raises the error that says why the method cannot serve it.
"""

from __future__ import annotations

from typing import ClassVar

from ..core.errors import InputTypeError, InvalidInputError
from ..core.results import Force
from ..core.validation import choice

__all__ = ["Force", "Solver", "register", "resolve", "registered"]


class Solver:
    """Base class of the solvers: the stress field of one body by one method.

    Subclasses set the class attributes and implement :meth:`stress`,
    :meth:`base_stress` and :meth:`base_force`; :meth:`refusal` says when they do not
    apply. The body has already validated the points (finite arrays of one shape) and
    masks what lies outside its material.

    Attributes
    ----------
    name : str
        The ``method=`` name (``"rays"``, ``"march"``, ``"rsf"``).
    geometry : {'plane', 'axisym'}
        The bodies it serves: plane piles (:class:`~raypile.Pile`) or solids of
        revolution (:class:`~raypile.Cone`).
    exact : bool
        Whether it is exact to rounding (the rays, the RSF to ~1e-9) or a discretisation
        with an error estimate (the march: ``.error`` on its results).
    capabilities : frozenset of str
        What it can do beyond the self-weight stress: ``"sources"`` (the stress of part of
        the weight), ``"loads"``, ``"green"``, ``"tractions"``, ``"nonlinear"`` (non-linear
        closures), ``"carved"`` (any shape, not only the normal pile).
    priority : int
        ``method="auto"`` takes the applicable solver with the lowest priority.

    Examples
    --------
    The solvers of a plane pile, and which one ``"auto"`` picks:

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> [cls.name for cls in rp.solvers.registered("plane")]
    ['rays', 'march']
    >>> type(pile.solver("auto")).__name__, pile.solver("auto").exact
    ('RaySolver', True)
    """

    name: ClassVar[str] = ""
    geometry: ClassVar[str] = ""
    exact: ClassVar[bool] = False
    capabilities: ClassVar[frozenset] = frozenset()
    priority: ClassVar[int] = 100

    def __init__(self, body):
        self.body = body

    @classmethod
    def refusal(cls, body, *, auto: bool = False):
        """``None`` if this solver serves ``body``, else the error that says why not (an
        instance of a :class:`~raypile.RaypileError` subclass). ``auto``: asked by
        ``method="auto"`` (which then tries the next solver instead of raising)."""
        return None

    def stress(self, x, y):
        """Stress at points ``(x, y)`` inside the material (arrays of one shape)."""
        raise NotImplementedError

    def base_stress(self, x):
        """Stress on the base ``y = 0`` at ``x`` (zero off the footprint)."""
        raise NotImplementedError

    def base_force(self) -> Force:
        """The force the base carries, :class:`Force` ``(fx, fz)``."""
        raise NotImplementedError

    @property
    def weight(self) -> float:
        """The body's weight (what :meth:`base_force` carries, with the supports)."""
        return self.body.weight

    def __repr__(self):
        return f"{type(self).__name__}({self.body!r})"


_REGISTRY: list[type[Solver]] = []


def register(cls: type[Solver]) -> type[Solver]:
    """Add a solver class to the registry (usable as a decorator)."""
    if not (isinstance(cls, type) and issubclass(cls, Solver)):
        raise InputTypeError(f"only Solver subclasses can be registered, got {cls!r}.")
    if cls not in _REGISTRY:
        _REGISTRY.append(cls)
    return cls


def registered(geometry: str) -> list[type[Solver]]:
    """The registered solvers of a geometry (``'plane'`` or ``'axisym'``), by priority."""
    return sorted((c for c in _REGISTRY if c.geometry == geometry), key=lambda c: c.priority)


def resolve(method, body, geometry: str) -> type[Solver]:
    """The solver class that ``method`` (a name or a :class:`Solver` subclass) means for
    ``body``; raises the solver's refusal if it does not serve it."""
    options = registered(geometry)
    if isinstance(method, Solver):
        raise InputTypeError(
            f"method takes a name or a Solver class; got an instance of {type(method).__name__} "
            f"(pass type(solver), or its name {method.name!r})."
        )
    if isinstance(method, type) and issubclass(method, Solver):
        if method.geometry != geometry:
            raise InvalidInputError(
                f"{method.__name__} solves {method.geometry or 'no'} bodies; this one is "
                f"{geometry}. Use one of {[c.name for c in options]}."
            )
        chosen = method
    elif isinstance(method, str):
        names = {c.name: c for c in options}
        choice(method, "method", {"auto", *names})
        if method == "auto":
            for cls in options:
                if cls.refusal(body, auto=True) is None:
                    return cls
            why = options[-1].refusal(body, auto=False)  # the last resort's reason
            raise (
                why
                if why is not None
                else InvalidInputError(
                    f"no registered solver serves this body ({[c.name for c in options]})."
                )
            )
        chosen = names[method]
    else:  # as raypile 0.2 did for anything not a known name: a ValueError
        choice(method, "method", {"auto", *(c.name for c in options)})
    why = chosen.refusal(body, auto=False)
    if why is not None:
        raise why
    return chosen
