"""Errors raised by raypile.

Every error derives from :class:`RaypileError` and from the built-in exception that
matches it (``ValueError`` or ``TypeError``), so ``except ValueError`` keeps working.
Each message says what was wrong and how to fix it.
"""

from __future__ import annotations

__all__ = [
    "RaypileError",
    "InvalidInputError",
    "InputTypeError",
    "NonFiniteInputError",
    "AngleRangeError",
    "CoulombBoundsError",
    "InvalidGeometryError",
    "OutsideMaterialError",
    "HistoryError",
    "IllPosedInterfaceError",
    "InadmissibleShapeError",
    "AxisFocusingError",
    "ConvergenceError",
    "SupportedRangeError",
    "WeightBalanceError",
    "AccuracyWarning",
    "CoulombWarning",
    "FallbackWarning",
    "AxisWarning",
    "FitWarning",
]

#: Relative accuracy to which every exact solver carries the weight; a result that misses
#: it says so (:class:`AccuracyWarning` and its ``error`` field).
WEIGHT_TOL = 1e-9


class RaypileError(Exception):
    """Base class of every error raised by raypile.

    Examples
    --------
    Catch anything raypile refuses, whatever the reason:

    >>> import raypile as rp
    >>> try:
    ...     rp.Material(120)
    ... except rp.RaypileError as exc:
    ...     print(type(exc).__name__, isinstance(exc, ValueError))
    AngleRangeError True
    """


class InvalidInputError(RaypileError, ValueError):
    """A value has the right type but is not acceptable.

    Examples
    --------
    OSL needs ``eta`` or ``mu`` to place the closure on the IFS line:

    >>> import raypile as rp
    >>> rp.OSL(rp.Material(30))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.InvalidInputError: OSL needs exactly one of eta or mu; ...
    >>> issubclass(rp.InvalidInputError, ValueError)
    True
    """


class InputTypeError(RaypileError, TypeError):
    """A value has the wrong type (e.g. a LineString where a polygon is needed).

    Examples
    --------
    A closure takes a :class:`~raypile.Material`, not the angle of repose itself:

    >>> import raypile as rp
    >>> rp.FPA(30)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.InputTypeError: material must be a raypile.Material, got int; ...
    >>> issubclass(rp.InputTypeError, TypeError)
    True
    """


class NonFiniteInputError(InvalidInputError):
    """A NaN or infinite number was given.

    Examples
    --------
    >>> import raypile as rp
    >>> rp.Material(float("nan"))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.NonFiniteInputError: phi_deg (angle of repose) must be finite, got nan.
    >>> issubclass(rp.NonFiniteInputError, ValueError)
    True
    """


class SupportedRangeError(InvalidInputError):
    """A value outside the range raypile computes to its stated accuracy.

    The ranges (angles of repose, pile sizes, offsets from the origin) are listed in the
    README under "Supported ranges" and in :mod:`raypile.core.validation`.

    Examples
    --------
    >>> import raypile as rp
    >>> rp.Pile.normal(rp.FPA(rp.Material(30)), 1e150)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.SupportedRangeError: height = 1e+150 is outside the supported range ...
    >>> issubclass(rp.SupportedRangeError, ValueError)
    True
    """


class AngleRangeError(SupportedRangeError):
    """An angle lies outside the range the model accepts.

    Examples
    --------
    An angle of repose steeper than vertical:

    >>> import raypile as rp
    >>> rp.Material(95)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.AngleRangeError: phi_deg (angle of repose) = 95.0 degrees is outside ...
    >>> issubclass(rp.AngleRangeError, (rp.SupportedRangeError, ValueError))
    True
    """


class CoulombBoundsError(InvalidInputError):
    """Closure parameters that put the centre of a normal pile beyond Coulomb yield.

    OSL parameters must lie on the segment of the IFS line bounded by Rankine's
    coefficients, ``eta_min <= eta <= eta_max`` (paper, eq. (limits), Fig. 4).

    Examples
    --------
    >>> import raypile as rp
    >>> sand = rp.Material(30)
    >>> round(sand.eta_min, 6), round(sand.eta_max, 6)  # Rankine's coefficients
    (0.333333, 3.0)
    >>> rp.OSL(sand, eta=5)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.CoulombBoundsError: OSL eta = 5 (mu = -12.7017) violates the Coulomb ...
    >>> issubclass(rp.CoulombBoundsError, ValueError)
    True
    """


class InvalidGeometryError(InvalidInputError):
    """A polygon that is empty or invalid (the message carries ``shapely.is_valid_reason``).

    Examples
    --------
    >>> import raypile as rp
    >>> from shapely.geometry import Polygon
    >>> history = rp.History.normal(rp.FPA(rp.Material(30)))
    >>> bowtie = Polygon([(0, 0), (1, 1), (1, 0), (0, 1)])
    >>> rp.Pile(bowtie, history)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.InvalidGeometryError: polygon is not a valid polygon: Self-intersection...
    >>> issubclass(rp.InvalidGeometryError, ValueError)
    True
    """


class OutsideMaterialError(InvalidInputError):
    """A polygon or point that is not inside the material the history contains.

    Examples
    --------
    A point weight in the air above the pile (whose apex is at ``(0, 1)``):

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> pile.green(5, 5)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.OutsideMaterialError: the point (5, 5) is not inside the pile's material.
    >>> issubclass(rp.OutsideMaterialError, ValueError)
    True
    """


class HistoryError(InvalidInputError):
    """A construction history that the engine cannot represent or evaluate.

    Examples
    --------
    IFE is not linear, so no band history of straight rays can hold it:

    >>> import raypile as rp
    >>> rp.History.normal(rp.IFE(rp.Material(30)))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.HistoryError: IFE is not a linear closure, so stress does not travel ...
    >>> issubclass(rp.HistoryError, ValueError)
    True
    """


class IllPosedInterfaceError(HistoryError):
    """A boundary between two media where the history does not determine the stress.

    Force balance fixes how a characteristic splits at an interface only when exactly two
    characteristics leave it downwards (:mod:`raypile.constitutive.split`); the message names the
    point and the slopes of the media either side.

    Examples
    --------
    Two media whose ``v_plus`` lie either side of the slope of the boundary between them
    (``dx/dz = 1``): three characteristics leave it downwards.

    >>> import raypile as rp
    >>> from shapely.geometry import Polygon
    >>> left, right = rp.Medium(1.0, -1.0), rp.Medium(1.0, 1.0)
    >>> round(left.v_plus, 6), round(right.v_plus, 6)
    (0.618034, 1.618034)
    >>> tri = Polygon([(-3, 0), (3, 0), (0, 1)])
    >>> a = tri.intersection(Polygon([(-5, 0), (1, 0), (0, 1), (-5, 1)]))
    >>> regions = [(a, left), (tri.difference(a), right)]
    >>> rp.Pile.from_regions(regions, material=rp.Material(30))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.IllPosedInterfaceError: the interface at (0.5, 0.5) ... has 3 outgoing ...
    >>> issubclass(rp.IllPosedInterfaceError, (rp.HistoryError, ValueError))
    True
    """


class InadmissibleShapeError(InvalidInputError):
    """A shape that cannot stand under its history.

    A characteristic ("light ray") of the material beside a free surface points out of
    the material through it, so weight would leave the pile through a free surface.
    The error names the offending edge, the medium and the ray.

    Attributes
    ----------
    edge : tuple of two (x, y) points
        The free-surface edge through which the ray leaves.
    slope : float
        ``dx/dz`` of the offending ray (z pointing down).
    side : str
        ``'left'`` or ``'right'`` of the parent centreline.
    where : tuple or None
        For the march (non-linear closures): the point ``(x, y)`` where it met a state the
        closure cannot carry.

    Examples
    --------
    A vertical cut through the left flank of an FPA pile: the left medium's ray of slope
    ``dx/dz = -tan(psi)`` would carry weight out through the new face.

    >>> import raypile as rp
    >>> import shapely
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> try:
    ...     pile.carve(shapely.box(-1, 0, 0.5, 0.3))
    ... except rp.InadmissibleShapeError as exc:
    ...     print(exc.side, round(exc.slope, 6), [tuple(map(float, p)) for p in exc.edge])
    left -0.57735 [(-1.0, 0.3), (-1.0, 0.0)]
    >>> pile.carve(shapely.box(-1, 0, 0.5, 0.3))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.InadmissibleShapeError: the free surface from (-1, 0.3) to (-1, 0) ...
    >>> issubclass(rp.InadmissibleShapeError, ValueError)
    True
    """

    def __init__(self, message, *, edge=None, slope=None, side=None, where=None):
        super().__init__(message)
        self.edge = edge
        self.slope = slope
        self.side = side
        self.where = where


class AxisFocusingError(InadmissibleShapeError):
    """A cone whose closures focus weight onto the axis: no regular stress field.

    The hoop source ``(s_cc - s_rr)/r`` of the axisymmetric equations amplifies shear that
    arrives at the axis with one sign (for FPA + D2, whose ``s_cc = P - R`` has a corner
    where FPA's axis stress is isotropic, inward shear, as under a crater) at a rate
    ``K / r``; the march's axis cells then grow without bound as the grid is refined, a
    line load on the axis rather than a stress field.

    Attributes
    ----------
    where : tuple
        ``(r, y)`` of the first cell found beyond the bound.
    K : float
        ``(s_cc - s_rr) / s_rz`` of the closures as ``U -> 0`` with the sign found there
        (the growth rate of that shear is ``K / r``); regular pairs have ``K <= 0``.
    amplification : float
        The largest stress found, in units of the lithostatic ``rho_g * height``.
    nr : int
        Cells of the march that found it.

    Examples
    --------
    A crater opened in an FPA + D2 cone brings inward shear to the axis at its tip:

    >>> import math
    >>> import raypile as rp
    >>> crater = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D2").crater(0.3, 15)
    >>> try:
    ...     rp.march_axisym(crater, nr=32)
    ... except rp.AxisFocusingError as exc:
    ...     K = exc.K
    >>> round(K, 6), round(math.tan(math.radians(30)) + 1 / math.cos(math.radians(30)), 6)
    (1.732051, 1.732051)
    >>> rp.march_axisym(crater, nr=32)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.AxisFocusingError: FPA + D2 has no regular stress field in this cone: ...
    >>> issubclass(rp.AxisFocusingError, (rp.InadmissibleShapeError, ValueError))
    True
    """

    def __init__(self, message, *, where=None, K=None, amplification=None, nr=None):
        super().__init__(message, where=where)
        self.K = K
        self.amplification = amplification
        self.nr = nr


class ConvergenceError(RaypileError, ValueError, ArithmeticError):
    """A numerical solution (shooting, root finding) did not converge.

    Also a ``ValueError``: the inputs (closure, angle, grid) are ones the solver cannot
    handle, and the message says which and what to try instead.

    Examples
    --------
    At Rankine's active bound the centre of the pile is already at yield, so the search
    for the steepest stable face finds none:

    >>> import raypile as rp
    >>> sand = rp.Material(30)
    >>> at_limit = rp.OSL(sand, eta=sand.eta_min)
    >>> rp.beta_max(30, method="rays", closure=at_limit)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    raypile.core.errors.ConvergenceError: under OSL(...) even a face at 1 deg yields, so no ...
    >>> issubclass(rp.ConvergenceError, (ValueError, ArithmeticError))
    True
    """


class WeightBalanceError(RaypileError, ValueError, ArithmeticError):
    """The base would not carry exactly the weight (to 1e-9): raypile refuses the result.

    Every pile is checked when it is built, so a wrong answer is never returned. This
    error means the shape defeats the engine's geometry (please report it with the
    polygon's WKT); the message gives the mismatch.

    Examples
    --------
    The check that raises it is passed by every admissible pile: the base carries the
    weight and no net shear.

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> f = pile.base_force()
    >>> round(f.fz / pile.weight, 9), abs(f.fx) < 1e-9
    (1.0, True)
    >>> issubclass(rp.WeightBalanceError, (ValueError, ArithmeticError))
    True
    """


class AccuracyWarning(UserWarning):
    """A result that carries the weight less accurately than ``WEIGHT_TOL`` (1e-9).

    Every exact solver of raypile carries the weight to 1e-9 of the discrete weight. Where
    a call is answered by a less accurate method (a fallback, such as the IFE centre
    shooter behind the collocation), the result says so: this warning names the method
    and its weight error, and the result's ``error`` field holds it.

    Examples
    --------
    >>> import raypile as rp
    >>> from raypile.core.errors import WEIGHT_TOL
    >>> issubclass(rp.AccuracyWarning, UserWarning), WEIGHT_TOL
    (True, 1e-09)
    """


class CoulombWarning(UserWarning):
    """A closure pair that puts part of the pile beyond the Coulomb threshold.

    Examples
    --------
    A D3 hoop closure far from the primary's ``mu`` makes part of the cone yield;
    :func:`cone_profile` says where, and records it in ``yield_ranges``:

    >>> import warnings
    >>> import numpy as np
    >>> import raypile as rp
    >>> osl = rp.OSL(rp.Material(33), eta=0.6)
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     prof = rp.cone_profile(osl, "D3", np.linspace(0, 1, 5), mu_tilde=osl.mu + 0.3)
    >>> [w.category.__name__ for w in caught], prof.yield_ranges
    (['CoulombWarning'], ((0.5, 0.75),))
    >>> issubclass(rp.CoulombWarning, UserWarning)
    True
    """


class FallbackWarning(UserWarning):
    """A cone profile computed by the direct finite-volume march instead of the RSF ODE.

    Examples
    --------
    OSL with eta = 0.35 and D2 has no radial stress field the RSF solvers reach, so
    ``method='auto'`` marches instead, and says so:

    >>> import warnings
    >>> import numpy as np
    >>> import raypile as rp
    >>> osl = rp.OSL(rp.Material(30), eta=0.35)
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     prof = rp.cone_profile(osl, "D2", np.linspace(0, 1, 5), nr=32)
    >>> [w.category.__name__ for w in caught], prof.label
    (['FallbackWarning'], 'OSL + D2 (finite-volume march)')
    >>> issubclass(rp.FallbackWarning, UserWarning)
    True
    """


class AxisWarning(UserWarning):
    """The march resolves the stress next to a cone's axis poorly (its two grids differ by
    more than 2% of the largest stress there; ``.error`` holds the estimate).

    Examples
    --------
    The tip of a crater converges slowly; on a very coarse grid the march says so:

    >>> import warnings
    >>> import raypile as rp
    >>> crater = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D1").crater(0.3, 15)
    >>> crater.march_nr = 32
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     st = crater.base_stress([0.0])
    >>> [w.category.__name__ for w in caught], st.method
    (['AxisWarning'], 'march')
    >>> issubclass(rp.AxisWarning, UserWarning)
    True
    """


class FitWarning(UserWarning):
    """A fit ended on a parameter bound, or its covariance could not be estimated.

    Examples
    --------
    >>> import warnings, numpy as np, raypile as rp
    >>> m = rp.Material(30)
    >>> x = np.linspace(0, 0.95, 12)
    >>> p = rp.closed_form(rp.OSL(m, eta=m.eta_max), x).szz      # on the passive bound
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     res = rp.fit_profile(x, p, family="OSL", phi=30.0)
    >>> any(issubclass(i.category, rp.FitWarning) for i in w), sorted(res.at_bound)
    (True, ['eta'])
    """
