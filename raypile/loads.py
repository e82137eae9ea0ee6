"""External loads on a pile, carried to the base by the light-ray Green function (Sec. 2.9).

The stress equations are linear in the weight, so a load superposes on the self-weight.
A point load sends its weight down the rays of :func:`~raypile.green.trace_point` (delta
functions on the base). A uniform load on a straight piece of free surface maps, ray family
by ray family, onto base intervals: the response is piecewise constant, exactly. A load
spread over a region (extra density) is strip-integrated like the self-weight.

Loads are vertical forces per unit thickness, in the same units as ``rho_g * area``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LineString

from ._validate import polygon, real_array, real_scalar
from .errors import HistoryError, InputTypeError, InvalidInputError, OutsideMaterialError
from .fabric import FabricMap
from .green import trace_point
from .stress import Stress

__all__ = ["PointLoad", "SurfaceLoad", "AreaLoad", "LoadResponse", "load_response"]


def _finite_fields(obj, *names, nonnegative=()):
    for name in names:
        value = real_scalar(getattr(obj, name), f"{type(obj).__name__}.{name}")
        if name in nonnegative and value < 0:
            raise InvalidInputError(
                f"{type(obj).__name__}.{name} = {value:g} is negative. Loads are downward "
                "(compressive) forces: a cohesionless pile cannot carry a pull, so tension "
                "loads are refused. To study removing weight, carve the pile instead."
            )
        object.__setattr__(obj, name, value)


def as_loads(loads):
    """A tuple of loads from one load, a sequence of loads, or nested sequences of them."""
    if isinstance(loads, (PointLoad, SurfaceLoad, AreaLoad)):
        return (loads,)
    if isinstance(loads, (str, bytes, dict)) or not hasattr(loads, "__iter__"):
        raise InputTypeError(
            "loads must be a PointLoad, SurfaceLoad or AreaLoad, or a sequence of them; "
            f"got {type(loads).__name__} ({loads!r:.60})."
        )
    out = []
    for item in loads:
        out.extend(as_loads(item) if not isinstance(item, (int, float)) else [item])
    for item in out:
        if not isinstance(item, (PointLoad, SurfaceLoad, AreaLoad)):
            raise InputTypeError(
                "loads must be PointLoad, SurfaceLoad or AreaLoad, got "
                f"{type(item).__name__} ({item!r:.60})."
            )
    return tuple(out)


@dataclass(frozen=True)
class PointLoad:
    """A vertical force ``weight`` applied at ``(x, y)`` inside or on the pile."""

    x: float
    y: float
    weight: float

    def __post_init__(self):
        _finite_fields(self, "x", "y", "weight", nonnegative=("weight",))


@dataclass(frozen=True)
class SurfaceLoad:
    """A uniform vertical load ``q`` per unit horizontal length on the top surface,
    between ``x0`` and ``x1`` (e.g. a strip footing or a stored vehicle)."""

    x0: float
    x1: float
    q: float

    def __post_init__(self):
        _finite_fields(self, "x0", "x1", "q", nonnegative=("q",))
        if not self.x1 > self.x0:
            raise InvalidInputError(f"SurfaceLoad needs x0 < x1, got {self.x0} and {self.x1}.")

    @property
    def weight(self):
        return self.q * (self.x1 - self.x0)


@dataclass(frozen=True)
class AreaLoad:
    """Extra weight ``density`` per unit area inside ``region`` (must lie in the pile)."""

    region: object
    density: float

    def __post_init__(self):
        _finite_fields(self, "density", nonnegative=("density",))
        object.__setattr__(self, "region", polygon(self.region, "AreaLoad.region"))


@dataclass(frozen=True)
class LoadResponse:
    """Base response to loads (not including the self-weight).

    Attributes
    ----------
    delta_x, delta_force, delta_slope : ndarray
        Point forces on the base (from point loads): position, vertical force and the slope
        ``dx/dz`` of the arriving ray (``sxz = slope szz``, ``sxx = slope**2 szz``).
    seg_lo, seg_hi, seg_szz, seg_slope : ndarray
        Uniform stresses ``szz`` on base intervals (from surface loads).
    weight : float
        Total applied load.
    """

    delta_x: np.ndarray
    delta_force: np.ndarray
    delta_slope: np.ndarray
    seg_lo: np.ndarray
    seg_hi: np.ndarray
    seg_szz: np.ndarray
    seg_slope: np.ndarray
    weight: float
    _areas: tuple = field(default=(), repr=False)

    def base_stress(self, x) -> Stress:
        """Distributed part of the response at base points ``x`` (point forces excluded:
        they are delta functions; see ``delta_*`` and :meth:`force`)."""
        x = real_array(x, "x")
        inside = (x[..., None] >= self.seg_lo) & (x[..., None] < self.seg_hi)
        szz = np.sum(inside * self.seg_szz, axis=-1)
        sxz = np.sum(inside * self.seg_szz * self.seg_slope, axis=-1)
        sxx = np.sum(inside * self.seg_szz * self.seg_slope**2, axis=-1)
        for eng, dens in self._areas:
            a, b, c = eng.evaluate_base(x)
            szz, sxz, sxx = szz + dens * a, sxz + dens * b, sxx + dens * c
        return Stress(szz, sxz, sxx)

    def force(self, x0=-np.inf, x1=np.inf):
        """Exact vertical force on the base between ``x0`` and ``x1``, deltas included."""
        x0 = -np.inf if x0 == -np.inf else real_scalar(x0, "x0")
        x1 = np.inf if x1 == np.inf else real_scalar(x1, "x1")
        if x1 < x0:
            raise InvalidInputError(f"force(x0, x1) needs x0 <= x1, got {x0:g} and {x1:g}.")
        f = float(np.sum(self.delta_force[(self.delta_x >= x0) & (self.delta_x < x1)]))
        lo, hi = np.maximum(self.seg_lo, x0), np.minimum(self.seg_hi, x1)
        f += float(np.sum(np.clip(hi - lo, 0.0, None) * self.seg_szz))
        for eng, dens in self._areas:
            b = eng.base_breakpoints()
            b = np.unique(np.clip(b, x0, x1)) if np.isfinite(x0) or np.isfinite(x1) else b
            mid = 0.5 * (b[1:] + b[:-1])
            f += dens * float(np.sum(np.diff(b) * eng.evaluate(mid)[0]))
        return f


def _top_surface(polygon, x0, x1, tol):
    """Straight pieces ``(p, q)`` of the upper envelope of ``polygon`` over ``[x0, x1]``."""
    xs = shapely.get_coordinates(polygon)[:, 0]
    knots = np.unique(np.concatenate([[x0, x1], xs[(xs > x0) & (xs < x1)]]))
    miny, maxy = polygon.bounds[1], polygon.bounds[3]

    def top(x):
        cut = polygon.intersection(LineString([(x, miny - 1.0), (x, maxy + 1.0)]))
        if cut.is_empty:
            return None
        return float(shapely.get_coordinates(cut)[:, 1].max())

    pieces = []
    for a, b in zip(knots[:-1], knots[1:]):
        # evaluate just inside the piece so that vertical edges at its ends do not count
        e = 1e-9 * (b - a)
        ya, yb = top(a + e), top(b - e)
        if ya is None or yb is None or min(ya, yb) <= tol:
            raise OutsideMaterialError(
                f"the surface load between x = {x0:g} and {x1:g} is not over material "
                f"everywhere (nothing to rest on near x = {a:g}..{b:g})."
            )
        s = (yb - ya) / (b - a - 2 * e)
        pieces.append(((a, ya - s * e), (b, yb + s * e)))
    return pieces


def _split_points(history, p, q):
    """Parameters in (0, 1) where a source on segment p-q changes ray topology."""
    ts = []
    iface = history.interface
    if iface is None:
        return ts
    xc = iface.x
    (xa, ya), (xb, yb) = p, q
    if (xa - xc) * (xb - xc) < 0:
        ts.append((xc - xa) / (xb - xa))
    for v_in in (iface.right.v_minus, iface.left.v_plus):
        # the inward ray meets the interface exactly at the base: (x - xc)/(-v_in) == y;
        # the condition is linear along the segment
        g0 = (xa - xc) / -v_in - ya
        g1 = (xb - xc) / -v_in - yb
        if g0 * g1 < 0:
            ts.append(g0 / (g0 - g1))
    return sorted(t for t in ts if 0 < t < 1)


def _push_segment(history, p, q, weight):
    """Base intervals of a uniform load on the straight segment p-q: (lo, hi, szz, slope)."""
    out = []
    ts = [0.0, *_split_points(history, p, q), 1.0]
    for t0, t1 in zip(ts[:-1], ts[1:]):
        w = weight * (t1 - t0)
        if w == 0:
            continue
        e = 1e-9 * (t1 - t0)
        ends = []
        for t in (t0 + e, t1 - e):
            x = p[0] + t * (q[0] - p[0])
            y = p[1] + t * (q[1] - p[1])
            ends.append(trace_point(history, x, y))
        ra, rb = ends
        if len(ra) != len(rb):  # pragma: no cover - _split_points separates topologies
            raise InvalidInputError(
                f"the surface load piece from {p} to {q} changes ray topology inside; "
                "please report this shape."
            )
        for k in range(len(ra)):
            if not ra.reaches_base[k]:
                continue
            amp = ra.amplitude[k]
            # extrapolate the nudged ends back to t0, t1 (the map is linear in t)
            xa, xb = ra.x_end[k], rb.x_end[k]
            span = (xb - xa) / (1 - 2e-9)
            lo_x = xa - span * 1e-9
            hi_x = lo_x + span
            lo, hi = min(lo_x, hi_x), max(lo_x, hi_x)
            out.append((lo, hi, w * amp, ra.slope[k]))
    return out


def load_response(pile, loads) -> LoadResponse:
    """Base response of ``pile`` to a sequence of loads (see :meth:`Pile.load_response`)."""
    dx, df, ds = [], [], []
    seg = []
    areas = []
    total = 0.0
    tol = pile._tol
    for load in as_loads(loads):
        if isinstance(load, PointLoad):
            if not shapely.intersects_xy(pile.polygon, load.x, load.y):
                raise OutsideMaterialError(
                    f"the point load at ({load.x:g}, {load.y:g}) is not on or in the pile."
                )
            rays = pile.green(load.x, load.y)
            dx.append(rays.x_base)
            df.append(rays.base_amplitude * load.weight)
            ds.append(rays.slope[rays.reaches_base])
            total += load.weight
        elif isinstance(load, SurfaceLoad):
            if isinstance(pile.history, FabricMap):
                raise HistoryError(
                    "surface loads are carried exactly on band histories (normal, carved, bin "
                    "and tilted piles); on a general fabric map give the load as point loads "
                    "(or an AreaLoad of a thin strip) instead."
                )
            for p, q in _top_surface(pile.polygon, load.x0, load.x1, tol):
                seg += _push_segment(pile.history, p, q, load.q * (q[0] - p[0]))
            total += load.weight
        elif isinstance(load, AreaLoad):
            region = load.region
            outside = region.difference(pile.polygon).area
            if outside > 1e-9 * region.area:
                raise OutsideMaterialError(
                    f"the area load extends {outside:.3g} outside the pile; loads must rest "
                    "on material (intersect the region with pile.polygon)."
                )
            region = region.intersection(pile.polygon)
            areas.append((pile._balanced(region, "the area load"), load.density))
            total += load.density * region.area
        else:
            raise InputTypeError(
                f"loads must be PointLoad, SurfaceLoad or AreaLoad, got {type(load).__name__}."
            )
    lo, hi, szz, slope = (
        (np.array(c, dtype=float) for c in zip(*seg))
        if seg
        else (np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0))
    )
    width = hi - lo
    thin = width <= 1e-12 * max(pile.height, 1e-300)
    # a surface piece parallel to a ray family lands on one point: keep it as a delta
    if np.any(thin):
        dx.append(0.5 * (lo[thin] + hi[thin]))
        df.append(szz[thin])
        ds.append(slope[thin])
    keep = ~thin
    cat = lambda parts: np.concatenate(parts) if parts else np.zeros(0)  # noqa: E731
    return LoadResponse(
        cat(dx),
        cat(df),
        cat(ds),
        lo[keep],
        hi[keep],
        szz[keep] / width[keep],
        slope[keep],
        float(total),
        tuple(areas),
    )
