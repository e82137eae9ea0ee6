"""External loads on a pile, carried to the base by the light-ray Green function (Sec. 2.9).

The stress equations are linear in the weight, so a load superposes on the self-weight.
A point load sends its weight down its Green function (:meth:`Pile.green`: delta functions
on the base). A uniform load ``q`` on the top surface is carried by the same ray engine as
the self-weight (:mod:`raypile.rays.engine`): a backward ray that leaves the material through a
loaded face of slope ``m = dy/dx`` picks up ``A q / |1 + m v|`` (the vertical extent of a
thin loaded layer on that face), so the response is exact and piecewise constant on the
base. A load spread over a region (extra density) is summed like the self-weight.

Loads are vertical forces per unit thickness, in the same units as ``rho_g * area``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LineString

from ..constitutive.split import PARALLEL_TOL
from ..core.errors import InputTypeError, InvalidInputError, OutsideMaterialError
from ..core.results import LegacyForce
from ..core.stress import Stress
from ..core.validation import polygon, real_array, real_scalar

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
    """A vertical force ``weight`` applied at ``(x, y)`` inside or on the pile.

    Parameters
    ----------
    x, y : float
        Where the force acts (``y`` up).
    weight : float
        The force, ``>= 0`` (pushing down).

    Examples
    --------
    In an FPA pile at ``phi = 30`` degrees the point load sends 3/4 of itself down the
    outward ray and 1/4 down the inward one, which splits at the centreline with
    ``R = -1``, ``T = 2``: three delta forces on the base, one of them a pull, that add up
    to the load.

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> resp = pile.load_response(rp.PointLoad(0.2, 0.5, 1.0))
    >>> [round(float(f), 6) for f in resp.delta_force]
    [0.75, -0.25, 0.5]
    >>> [round(float(x), 6) for x in resp.delta_x]
    [0.488675, 0.222008, -0.222008]
    >>> round(resp.force(), 9)
    1.0
    """

    x: float
    y: float
    weight: float

    def __post_init__(self):
        _finite_fields(self, "x", "y", "weight", nonnegative=("weight",))


@dataclass(frozen=True)
class SurfaceLoad:
    """A uniform vertical load ``q`` per unit horizontal length on the top surface,
    between ``x0`` and ``x1`` (e.g. a strip footing or a stored vehicle).

    Parameters
    ----------
    x0, x1 : float
        Ends of the loaded stretch, ``x0 < x1``.
    q : float
        Load per unit horizontal length, ``>= 0``.

    Examples
    --------
    A footing of width 0.2 carrying 2 per unit length on the apex of an FPA pile: the base
    takes the whole load, 0.4, besides the pile's own weight.

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> footing = rp.SurfaceLoad(-0.1, 0.1, 2.0)
    >>> round(footing.weight, 9), round(pile.load_response(footing).force(), 9)
    (0.4, 0.4)
    """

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
    """Extra weight ``density`` per unit area inside ``region`` (must lie in the pile).

    Parameters
    ----------
    region : shapely Polygon or MultiPolygon
        Where the extra weight is (inside the pile's material).
    density : float
        Extra weight per unit area, ``>= 0``.

    Examples
    --------
    >>> import raypile as rp
    >>> import shapely
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> block = rp.AreaLoad(shapely.box(-0.2, 0.1, 0.2, 0.3), 3.0)  # 3 times 0.08
    >>> round(pile.load_response(block).force(), 9)
    0.24
    """

    region: object
    density: float

    def __post_init__(self):
        _finite_fields(self, "density", nonnegative=("density",))
        object.__setattr__(self, "region", polygon(self.region, "AreaLoad.region"))


@dataclass(frozen=True)
class LoadResponse:
    """Response of a pile to loads (not including its self-weight).

    Attributes
    ----------
    delta_x, delta_force, delta_slope : ndarray
        Point forces on the base: position, vertical force and the slope ``dx/dz`` of the
        arriving ray (``sxz = slope szz``, ``sxx = slope**2 szz``). Point loads give them,
        and so does a surface load on a face parallel to a ray family (all its rays run
        along one line).
    weight : float
        Total applied load.
    support_forces : tuple
        ``(Fx, Fz)`` of the loads on each support of the pile (in order), exactly; with
        the base force they balance the loads.

    Examples
    --------
    The loads' base forces balance them exactly, with no net shear:

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> resp = pile.load_response(rp.PointLoad(0.2, 0.5, 1.0), rp.SurfaceLoad(-0.1, 0.1, 2.0))
    >>> round(resp.weight, 9)
    1.4
    >>> f = resp.net_force()
    >>> round(f.fz, 9), abs(f.fx) < 1e-9
    (1.4, True)
    >>> round(resp.force(0.0, 10.0), 6)  # the right half of the base, deltas included
    0.7
    """

    delta_x: np.ndarray
    delta_force: np.ndarray
    delta_slope: np.ndarray
    weight: float
    _engines: tuple = field(default=(), repr=False)
    support_forces: tuple = ()

    def base_stress(self, x) -> Stress:
        """Distributed part of the response at base points ``x`` (point forces excluded:
        they are delta functions; see ``delta_*`` and :meth:`force`)."""
        x = real_array(x, "x")
        szz, sxz, sxx = np.zeros(x.shape), np.zeros(x.shape), np.zeros(x.shape)
        for eng, dens in self._engines:
            a, b, c = eng.evaluate_base(x)
            szz, sxz, sxx = szz + dens * a, sxz + dens * b, sxx + dens * c
        return Stress(szz, sxz, sxx)

    def stress(self, x, y) -> Stress:
        """Distributed part of the response at points ``(x, y)`` inside the pile (the line
        deltas of point loads excluded); the caller checks that the points are inside."""
        szz = sxz = sxx = 0.0
        for eng, dens in self._engines:
            a, b, c = eng.evaluate(x, y)
            szz, sxz, sxx = szz + dens * a, sxz + dens * b, sxx + dens * c
        shape = np.broadcast_shapes(np.shape(x), np.shape(y))
        return Stress(
            *(np.broadcast_to(np.asarray(s, dtype=float), shape) for s in (szz, sxz, sxx))
        )

    def force(self, x0=-np.inf, x1=np.inf):
        """Exact vertical force on the base between ``x0`` and ``x1``, deltas included."""
        return self._forces(x0, x1)[0]

    def net_force(self) -> LegacyForce:
        """The whole force the loads put on the base: ``fz`` vertical, ``fx`` the shear.

        A :class:`~raypile.LegacyForce`: read it by name, ``.fz`` and ``.fx``. Through this
        release its positional order is raypile 0.2's ``(Fz, Fx)``, with a
        ``DeprecationWarning``; raypile 0.4 makes it ``(fx, fz)``, as on every
        :class:`~raypile.Force`.
        """
        fz, fx = self._forces(-np.inf, np.inf)
        return LegacyForce(fx=fx, fz=fz)

    def _forces(self, x0, x1):
        x0 = -np.inf if x0 == -np.inf else real_scalar(x0, "x0")
        x1 = np.inf if x1 == np.inf else real_scalar(x1, "x1")
        if x1 < x0:
            raise InvalidInputError(f"force(x0, x1) needs x0 <= x1, got {x0:g} and {x1:g}.")
        sel = (self.delta_x >= x0) & (self.delta_x < x1)
        fz = float(np.sum(self.delta_force[sel]))
        fx = float(np.sum((self.delta_force * self.delta_slope)[sel]))
        for eng, dens in self._engines:
            b = eng.base_breakpoints()
            b = np.unique(np.clip(b, x0, x1)) if np.isfinite(x0) or np.isfinite(x1) else b
            mid = 0.5 * (b[1:] + b[:-1])
            s = eng.evaluate_base(mid)
            fz += dens * float(np.sum(np.diff(b) * s[0]))
            fx += dens * float(np.sum(np.diff(b) * s[1]))
        return fz, fx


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


def _refuse_load_on_supports(pile, load, pieces):
    """A surface load must rest on free surface, not where a support covers the top."""
    supports = getattr(pile, "supports", ())
    if not supports:
        return
    bodies = shapely.union_all([s.geometry for s in supports])
    step = 1e-7 * max(pile.height, 1e-300)
    for (xa, ya), (xb, yb) in pieces:
        mx, my = 0.5 * (xa + xb), 0.5 * (ya + yb)
        if shapely.intersects_xy(bodies, mx, my + step):
            raise OutsideMaterialError(
                f"the surface load between x = {load.x0:g} and {load.x1:g} lies on a support "
                f"near x = {mx:g} (the top of the material is a contact there, not a free "
                "surface); load the support itself, or only the free surface."
            )


def _parallel_pieces(pile, load):
    """Pieces of the loaded top surface parallel to a ray family of the region under them:
    every ray from such a piece runs along one line, so the family's share of its load
    (``A q dx``) is a point force from the piece's lower end. Returns the point forces as
    ``(x, y, family, force)`` tuples."""
    fabric = pile.fabric
    p, q, n, region, other = fabric.boundary_pieces(pile.tol)
    top = (other < 0) & (n[:, 1] > 0)
    out = []
    for (xa, ya), (xb, yb), r in zip(p[top], q[top], region[top]):
        if xa > xb:
            (xa, ya), (xb, yb) = (xb, yb), (xa, ya)
        lo, hi = max(xa, load.x0), min(xb, load.x1)
        if not hi > lo:
            continue
        d = np.array([xb - xa, yb - ya]) / math.hypot(xb - xa, yb - ya)
        medium = fabric.regions[r][1]
        for k, (v, amp) in enumerate(
            ((medium.v_plus, medium.a_plus), (medium.v_minus, medium.a_minus))
        ):
            ray = np.array([v, -1.0]) / math.hypot(v, 1.0)
            if abs(ray[0] * d[1] - ray[1] * d[0]) <= PARALLEL_TOL:
                s = (lo - xa) / (xb - xa), (hi - xa) / (xb - xa)
                ys = [ya + t * (yb - ya) for t in s]
                low = (lo, ys[0]) if ys[0] < ys[1] else (hi, ys[1])
                out.append((low[0], low[1], k, amp * load.q * (hi - lo)))
    return out


def load_response(pile, loads) -> LoadResponse:
    """Response of ``pile`` to a sequence of loads (see :meth:`Pile.load_response`)."""
    dx, df, ds = [], [], []
    engines = []
    total = 0.0
    tol = pile.tol
    loads = as_loads(loads)
    sup = np.zeros((len(getattr(pile, "supports", ())), 2))
    points = [ld for ld in loads if isinstance(ld, PointLoad)]
    if points:  # all point loads at once, down their ray trees
        px, py, pw = (np.array([getattr(ld, a) for ld in points]) for a in ("x", "y", "weight"))
        off = ~shapely.intersects_xy(pile.polygon, px, py)
        if off.any():
            i = int(np.flatnonzero(off)[0])
            raise OutsideMaterialError(
                f"the point load at ({px[i]:g}, {py[i]:g}) is not on or in the pile."
            )
        got = []
        src, xb, amp, slope = pile.engine.landings(px, py, absorbed=got)
        dx.append(xb)
        df.append(amp * pw[src])
        ds.append(slope)
        total += float(np.sum(pw))
        for s, i, _, _, fz, fx in got:  # the forces the rays put on each support
            np.add.at(sup, i, np.stack([fx * pw[s], fz * pw[s]], -1))
    for load in loads:
        if isinstance(load, PointLoad):
            continue
        elif isinstance(load, SurfaceLoad):
            pieces = _top_surface(pile.polygon, load.x0, load.x1, tol)  # material under it
            _refuse_load_on_supports(pile, load, pieces)
            lines = _parallel_pieces(pile, load)
            for x, y, k, force in lines:
                got = []
                rays = pile.engine.green(x, y, family=k, absorbed=got)
                dx.append(rays.x_base)
                df.append(rays.base_amplitude * force)
                ds.append(rays.slope[rays.reaches_base])
                for _, i, _, _, fz, fx in got:
                    np.add.at(sup, i, np.stack([fx * force, fz * force], -1))
            eng = pile.balanced_load_engine(load, lines)
            engines.append((eng, 1.0))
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
            engines.append((pile.balanced_engine(region, "the area load"), load.density))
            total += load.density * region.area
        else:
            raise InputTypeError(
                f"loads must be PointLoad, SurfaceLoad or AreaLoad, got {type(load).__name__}."
            )
    for eng, dens in engines:
        for i in range(sup.shape[0]):
            sup[i] += dens * np.asarray(eng.support_force(i))
    cat = lambda parts: np.concatenate(parts) if parts else np.zeros(0)  # noqa: E731
    forces = tuple((float(a), float(b)) for a, b in sup)
    return LoadResponse(cat(dx), cat(df), cat(ds), float(total), tuple(engines), forces)
