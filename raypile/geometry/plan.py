"""Plan geometry of heaps: the sources that pour them (points and paths), distances to them
and the direction away from them.

A source is a point ``(x, y)`` (a conical pour) or a polyline ``[(x, y), ...]`` (a
stacker moving along a path: a ridge with conical ends). The direction ``n`` at a point
is the unit vector from the nearest point of the source to it: radial for a point,
perpendicular along a segment, radial beyond the ends and around convex corners. On the
source itself it is undefined and returned as ``0``; so it is within a tolerance of the
source (:meth:`Source.distance`'s ``tol``; a heap uses :data:`ON_SOURCE` times its size),
where the direction of the rounding residue of the distance would be arbitrary.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.errors import InputTypeError, InvalidInputError, NonFiniteInputError
from ..core.validation import integer, real_scalar

__all__ = ["Source", "as_source", "arc", "plan_point", "rotation", "ON_SOURCE"]

#: points closer to a source than this times the heap's plan size are on the source (the
#: apex or the ridge line: no fabric direction, n = 0). Rounding leaves residues ~1e-16 of
#: the size on a path through cell centres; the finest grid's cells are ~2e-4 of it.
ON_SOURCE = 1e-10


class Source:
    """A point or a polyline in plan, the locus a pour is poured from.

    Parameters
    ----------
    vertices : array_like, shape (2,) or (k, 2)
        A point, or the vertices of a path (consecutive duplicates are dropped).

    Examples
    --------
    >>> import raypile as rp
    >>> s = rp.Source([(-2, 0), (2, 0)])
    >>> d, nx, ny = s.distance([0.0, 3.0], [1.0, 0.0])
    >>> [round(float(v), 6) for v in d], [float(v) for v in ny]
    ([1.0, 1.0], [1.0, 0.0])
    """

    def __init__(self, vertices):
        if isinstance(vertices, Source):
            vertices = vertices.vertices
        try:
            v = np.asarray(vertices, dtype=float)
        except (TypeError, ValueError):
            raise InputTypeError(
                f"a source is a point (x, y) or a path [(x, y), ...] of numbers, got "
                f"{vertices!r:.60}."
            ) from None
        if v.ndim == 1:
            v = v[None, :]
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] == 0:
            raise InvalidInputError(
                f"a source is a point (x, y) or a path [(x, y), ...] of 2D vertices, got an "
                f"array of shape {np.shape(vertices)}."
            )
        if not np.all(np.isfinite(v)):
            raise NonFiniteInputError(f"the source's vertices must be finite, got {v.tolist()}.")
        keep = np.ones(len(v), dtype=bool)
        keep[1:] = np.any(np.diff(v, axis=0) != 0.0, axis=1)
        self.vertices = v[keep]
        self.vertices.setflags(write=False)

    @property
    def is_point(self) -> bool:
        return len(self.vertices) == 1

    @property
    def length(self) -> float:
        return float(np.sum(np.hypot(*np.diff(self.vertices, axis=0).T)))

    @property
    def bounds(self):
        lo, hi = self.vertices.min(axis=0), self.vertices.max(axis=0)
        return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])

    def __repr__(self):
        if self.is_point:
            x, y = self.vertices[0]
            return f"Source(({x:.6g}, {y:.6g}))"
        return f"Source({len(self.vertices)} vertices, length {self.length:.6g})"

    def __eq__(self, other):
        return isinstance(other, Source) and np.array_equal(self.vertices, other.vertices)

    def __hash__(self):
        return hash(self.vertices.tobytes())

    def transformed(self, matrix, offset=(0.0, 0.0)) -> Source:
        """The source mapped by ``p -> matrix @ p + offset`` (a rotation or a mirror)."""
        m = np.asarray(matrix, float)
        return Source(self.vertices @ m.T + np.asarray(offset, float))

    def distance(self, x, y, tol=0.0):
        """``(d, nx, ny)``: distance from ``(x, y)`` to the source and the unit vector from
        its nearest point (``0`` on the source itself, and within ``tol`` of it: there the
        direction of ``(dx, dy)`` is rounding noise). Arrays of the broadcast shape."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        v = self.vertices
        if len(v) == 1:
            dx, dy = x - v[0, 0], y - v[0, 1]
        else:
            best = np.full(x.shape, np.inf)
            dx = np.zeros(x.shape)
            dy = np.zeros(x.shape)
            for (x0, y0), (x1, y1) in zip(v[:-1], v[1:]):
                ex, ey = x1 - x0, y1 - y0
                t = np.clip(((x - x0) * ex + (y - y0) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
                ax, ay = x - (x0 + t * ex), y - (y0 + t * ey)
                d2 = ax * ax + ay * ay
                closer = d2 < best
                best = np.where(closer, d2, best)
                dx = np.where(closer, ax, dx)
                dy = np.where(closer, ay, dy)
        d = np.hypot(dx, dy)
        with np.errstate(invalid="ignore", divide="ignore"):
            off = (d > 0) & (d > tol)
            nx = np.where(off, dx / np.where(off, d, 1.0), 0.0)
            ny = np.where(off, dy / np.where(off, d, 1.0), 0.0)
        return d, nx, ny


def as_source(source) -> Source:
    """A :class:`Source` from a point, a path or a Source."""
    return source if isinstance(source, Source) else Source(source)


def arc(center, radius, start_deg, end_deg, segments=48):
    """Vertices of a circular arc (a kidney stockpile's stacker path), counter-clockwise
    from ``start_deg`` to ``end_deg`` (degrees from +x), ``segments`` straight pieces.

    Each kink of the polyline fans the fabric outside it and makes a crease inside: for a
    heap, keep the pieces no longer than a cell or two of the march's grid (docs/heaps.rst,
    "Ridge lines and the line of shear").

    Examples
    --------
    >>> import raypile as rp
    >>> path = rp.arc((0, 0), 3.0, -60, 60, segments=4)
    >>> path.shape, [round(float(v), 6) for v in path[0]]
    ((5, 2), [1.5, -2.598076])
    """
    c = plan_point(center, "the arc's center")
    r = real_scalar(radius, "radius")
    if not r > 0:
        raise InvalidInputError(f"radius = {r!r} must be positive.")
    a0, a1 = real_scalar(start_deg, "start_deg"), real_scalar(end_deg, "end_deg")
    if not 0.0 < a1 - a0 <= 360.0:
        raise InvalidInputError(
            f"an arc runs counter-clockwise from start_deg to end_deg with 0 < end - start "
            f"<= 360, got {a0:g} to {a1:g}."
        )
    segments = integer(segments, "segments (straight pieces of the arc)", 1, 100_000)
    t = np.radians(np.linspace(a0, a1, int(segments) + 1))
    return np.stack([c[0] + r * np.cos(t), c[1] + r * np.sin(t)], axis=1)


def plan_point(value, name) -> np.ndarray:
    """``value`` as a finite plan point ``(x, y)`` (a float array of shape (2,)), or the
    error that says what ``name`` must be."""
    if isinstance(value, (str, bytes)) or value is None:
        raise InputTypeError(
            f"{name} must be a point (x, y), a pair of numbers, got "
            f"{type(value).__name__} ({value!r:.40})."
        )
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputTypeError(
            f"{name} must be a point (x, y), a pair of numbers, got {value!r:.40}."
        ) from None
    if v.shape != (2,):
        raise InvalidInputError(
            f"{name} must be a point (x, y), a pair of numbers, got an array of shape {v.shape}."
        )
    if not np.all(np.isfinite(v)):
        raise NonFiniteInputError(
            f"{name} must be a finite pair (x, y), got ({float(v[0])}, {float(v[1])}): give "
            "a finite point."
        )
    return v


def rotation(deg: float):
    """The 2x2 matrix of a counter-clockwise rotation by ``deg`` degrees."""
    a = math.radians(deg)
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
