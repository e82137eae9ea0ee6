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
]


class RaypileError(Exception):
    """Base class of every error raised by raypile."""


class InvalidInputError(RaypileError, ValueError):
    """A value has the right type but is not acceptable."""


class InputTypeError(RaypileError, TypeError):
    """A value has the wrong type (e.g. a LineString where a polygon is needed)."""


class NonFiniteInputError(InvalidInputError):
    """A NaN or infinite number was given."""


class SupportedRangeError(InvalidInputError):
    """A value outside the range raypile computes to its stated accuracy.

    The ranges (angles of repose, pile sizes, offsets from the origin) are listed in the
    README under "Supported ranges" and in :mod:`raypile._validate`.
    """


class AngleRangeError(SupportedRangeError):
    """An angle lies outside the range the model accepts."""


class CoulombBoundsError(InvalidInputError):
    """Closure parameters that put the centre of a normal pile beyond Coulomb yield.

    OSL parameters must lie on the segment of the IFS line bounded by Rankine's
    coefficients, ``eta_min <= eta <= eta_max`` (paper, eq. (limits), Fig. 4).
    """


class InvalidGeometryError(InvalidInputError):
    """A polygon that is empty or invalid (the message carries ``shapely.is_valid_reason``)."""


class OutsideMaterialError(InvalidInputError):
    """A polygon or point that is not inside the material the history contains."""


class HistoryError(InvalidInputError):
    """A construction history that the engine cannot represent or evaluate."""


class IllPosedInterfaceError(HistoryError):
    """A boundary between two media where the history does not determine the stress.

    Force balance fixes how a characteristic splits at an interface only when exactly two
    characteristics leave it downwards (:mod:`raypile.interface`); the message names the
    point and the slopes of the media either side.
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
    """


class WeightBalanceError(RaypileError, ValueError, ArithmeticError):
    """The base would not carry exactly the weight (to 1e-9): raypile refuses the result.

    Every pile is checked when it is built, so a wrong answer is never returned. This
    error means the shape defeats the engine's geometry (please report it with the
    polygon's WKT); the message gives the mismatch.
    """
