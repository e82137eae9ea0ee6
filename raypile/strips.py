"""Exact strip integration of the light-ray Green function over a polygon (Sec. 2.9, Fig. 5b).

Every element of weight sends rays down the characteristics of its medium (see
:mod:`raypile.green`). The vertical stress at a point is ``rho g`` times the sum, over the
backward rays through that point, of ray amplitude times the *vertical extent* of the
material on the backward ray (ERRATA item 2)::

    szz(P) = A+ h1 + A- h2 + A- R (|v-|/v+) h3_same + A'+ T' (v'+/v+) h3_other

For a family of parallel lines ``x = u - v y`` (slope ``v = dx/dz``, ``y`` up) the vertical
extent ``h(u)`` of a polygon is piecewise linear in ``u`` with breakpoints at the vertices'
offsets, so it is tabulated once per family (:class:`Chord`) and the stress anywhere is a few
``searchsorted`` look-ups: exact, not sampled.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon, box
from shapely.geometry.polygon import orient

from .errors import WeightBalanceError
from .history import History
from .medium import Medium

__all__ = ["Chord", "StripIntegrator", "balanced_engine", "one_side", "rings_of"]

#: the base must carry the weight (and no net shear) to this fraction of the weight
WEIGHT_RTOL = 1e-9


def _polygons(geom):
    if geom.is_empty:
        return []
    if isinstance(geom, Polygon):
        return [geom]
    if isinstance(geom, MultiPolygon):
        return list(geom.geoms)
    return [g for g in getattr(geom, "geoms", []) if isinstance(g, Polygon) and not g.is_empty]


def rings_of(geom):
    """Rings as ``(n, 2)`` arrays oriented so that the material is on the left of each edge."""
    rings = []
    for poly in _polygons(geom):
        poly = orient(poly, sign=1.0)
        rings.append(np.asarray(poly.exterior.coords, dtype=float))
        rings.extend(np.asarray(r.coords, dtype=float) for r in poly.interiors)
    return rings


#: breakpoints of one ray family closer than this fraction of the family's offset span are
#: one breakpoint: an edge between them is parallel to the family up to rounding
SNAP_RTOL = 1e-12


class Chord:
    """Vertical extent ``h(u)`` of the lines ``x = u - v y`` inside a polygon.

    Parameters
    ----------
    rings : list of (n, 2) arrays
        Closed rings with the material on the left of every edge (see :func:`rings_of`).
    v : float
        Slope ``dx/dz`` of the family (z down), so ``u = x + v y`` is where a line meets
        ``y = 0``.

    Notes
    -----
    Walking up a line, the boundary is entered where an edge has ``du > 0`` and left where
    ``du < 0``; ``h = sum(exits y) - sum(entries y)``, linear in ``u`` between the vertices'
    offsets. Offsets closer than ``SNAP_RTOL`` of the offset span are merged into one
    breakpoint, so an edge parallel to the family up to rounding contributes a clean jump
    instead of a slope of ``1/rounding`` (which would destroy the table). The table holds the
    one-sided limits ``h(b-)`` and ``h(b+)`` at every breakpoint, each summed from the edges
    that span it, evaluated locally on the edge: no long running sums, so no cancellation.
    The cost is the number of (edge, spanned breakpoint) pairs, a few per breakpoint for
    piles; ``h`` is exact to rounding and may jump only where an edge is parallel to the
    family.
    """

    def __init__(self, rings, v: float):
        self.v = v = float(v)
        rings = [np.asarray(r, dtype=float) for r in rings if len(r) > 3]
        if rings:
            verts = [r[:-1] for r in rings]
            nxt = []
            start = 0
            for r in verts:
                n = len(r)
                nxt.append(start + (np.arange(n) + 1) % n)
                start += n
            xy = np.concatenate(verts)
            ib = np.concatenate(nxt)
        else:
            xy = np.zeros((0, 2))
            ib = np.zeros(0, dtype=int)
        u = xy[:, 0] + v * xy[:, 1]
        y = xy[:, 1]
        if u.size:
            order = np.argsort(u, kind="stable")
            su = u[order]
            tol = SNAP_RTOL * max(su[-1] - su[0], np.max(np.abs(su)) * 1e-4, 1e-300)
            new = np.concatenate([[True], np.diff(su) > tol])
            cid_sorted = np.cumsum(new) - 1
            breaks = su[new]
            cid = np.empty(u.size, dtype=int)
            cid[order] = cid_sorted
        else:
            breaks = np.zeros(0)
            cid = np.zeros(0, dtype=int)
        ca, cb = cid, cid[ib]
        keep = ca != cb  # edges parallel to the family (up to rounding) only make a jump
        ca, cb = ca[keep], cb[keep]
        ya, yb = y[keep], y[ib][keep]
        sgn = np.where(cb > ca, -1.0, 1.0)  # du > 0 enters the material, du < 0 leaves it
        lo, hi = np.minimum(ca, cb), np.maximum(ca, cb)
        y_lo = np.where(cb > ca, ya, yb)
        y_hi = np.where(cb > ca, yb, ya)
        m = breaks.size
        counts = hi - lo + 1
        edge = np.repeat(np.arange(lo.size), counts)
        offs = np.concatenate([[0], np.cumsum(counts)[:-1]]) if lo.size else np.zeros(0, int)
        k = lo[edge] + (np.arange(edge.size) - offs[edge])
        t = (breaks[k] - breaks[lo[edge]]) / (breaks[hi[edge]] - breaks[lo[edge]])
        val = sgn[edge] * (y_lo[edge] + t * (y_hi[edge] - y_lo[edge]))
        plus = k < hi[edge]  # contributes to h just right of breaks[k]
        minus = k > lo[edge]  # ... and just left of it
        self.breaks = breaks
        self.h_right = np.bincount(k[plus], weights=val[plus], minlength=m)[:m]
        self.h_left = np.bincount(k[minus], weights=val[minus], minlength=m)[:m]
        scale = float(np.max(np.abs(self.h_right), initial=0.0))
        self.continuous = m >= 2 and bool(
            np.all(np.abs(self.h_right - self.h_left) <= 1e-12 * max(scale, 1e-300))
        )

    def __call__(self, u):
        u = np.asarray(u, dtype=float)
        b = self.breaks
        if b.size < 2:
            return np.zeros(u.shape)
        if self.continuous:
            return np.interp(u, b, self.h_right, left=0.0, right=0.0)
        k = np.searchsorted(b, u, side="right") - 1
        inside = (k >= 0) & (k < b.size - 1)
        kk = np.clip(k, 0, b.size - 2)
        t = (u - b[kk]) / (b[kk + 1] - b[kk])
        h = self.h_right[kk] + t * (self.h_left[kk + 1] - self.h_right[kk])
        return np.where(inside, h, 0.0)


class _Side:
    """Rays reaching points on one side of the interface, in local coordinates.

    Local coordinates put the interface at ``x = 0`` and this side at ``x >= 0`` (the left
    side of a pile is handled by mirroring). ``far`` is the medium across the interface, or
    ``None`` for a history without interface (then ``x`` is just shifted).
    """

    def __init__(self, near: Medium, far: Medium | None, rings_near, rings_far, r, t_far):
        self.near, self.far = near, far
        self.h_plus = Chord(rings_near, near.v_plus)
        self.h_minus = Chord(rings_near, near.v_minus)
        self.h_far = Chord(rings_far, far.v_plus) if far is not None else None
        a1, a2 = near.v_plus, near.v_minus
        if far is not None:
            # per unit vertical extent of source material: the reflected / transmitted
            # strips are wider than the incident one by |v_in| / v_out (ERRATA item 2)
            self.k_same = near.a_minus * r * (-a2) / a1
            self.k_other = far.a_plus * t_far * far.v_plus / a1

    def evaluate(self, x, y=None):
        """``(szz, sxz, sxx)`` at local ``(x >= 0, y)``; ``y=None`` means on the base."""
        near = self.near
        a1, a2 = near.v_plus, near.v_minus
        if y is None:  # on the base nothing lies below the point
            h1 = self.h_plus(x)
            h2 = self.h_minus(x)
            yq = x / a1
        else:
            h1 = self.h_plus(x + a1 * y) - y
            if self.far is None:
                h2 = self.h_minus(x + a2 * y) - y
            else:
                h2 = self.h_minus(x + a2 * y) - np.minimum(y, x / (-a2))
            yq = y + x / a1
        f1 = near.a_plus * np.maximum(h1, 0.0)
        if self.far is not None:
            f1 += self.k_same * self.h_minus(a2 * yq)
            f1 += self.k_other * self.h_far(self.far.v_plus * yq)
        f2 = near.a_minus * np.maximum(h2, 0.0)
        return f1 + f2, a1 * f1 + a2 * f2, a1 * a1 * f1 + a2 * a2 * f2

    def breakpoints_base(self):
        """Local base positions where the base stress may kink or jump."""
        a1, a2 = self.near.v_plus, self.near.v_minus
        pts = [self.h_plus.breaks, self.h_minus.breaks]
        if self.far is not None:
            pts.append(self.h_minus.breaks * a1 / a2)
            pts.append(self.h_far.breaks * a1 / self.far.v_plus)
        out = np.concatenate(pts)
        return out[out >= 0] if self.far is not None else out


def one_side(geom, history: History):
    """Index of the medium if every ray of ``geom`` stays on one side of the interface.

    A source on the right of the interface meets it only through its inward ray, which lands
    on the base at ``x + v_minus y``; if that is right of the interface for every vertex (the
    condition is linear, so vertices suffice) the interface plays no part. Returns ``None``
    when the interface matters (or there is none).
    """
    iface = history.interface
    if iface is None:
        return None
    xy = shapely.get_coordinates(geom)
    x, y = xy[:, 0] - iface.x, xy[:, 1]
    if np.all(x >= 0) and np.all(x + iface.right.v_minus * y >= 0):
        return 1
    if np.all(x <= 0) and np.all(x + iface.left.v_plus * y <= 0):
        return 0
    return None


class StripIntegrator:
    """Exact stress of the self-weight of ``geom`` under ``history`` (rho g = 1).

    The geometry is split at the interface; each side is tabulated once. Left-side points
    are evaluated in a mirror image so that one kernel serves both sides.

    All tables live in local, scaled coordinates: the interface (or the middle of the
    footprint) at ``x = 0`` and the pile's size ``L`` as the unit of length. Stress scales
    with ``L``, so the same relative accuracy holds for piles of any size and at any
    position (within the ranges of :mod:`raypile._validate`).
    """

    def __init__(self, geom, history: History):
        self.history = history
        iface = history.interface
        side = one_side(geom, history)
        if side is not None:  # no ray meets the interface: one medium is all there is
            history = History.uniform(history.media[side], history.material)
            iface = None
        minx, miny, maxx, maxy = geom.bounds
        self.scale = L = max(maxx - minx, maxy - miny, 1e-300)
        to_local = lambda g, x0: shapely.affinity.scale(  # noqa: E731
            shapely.affinity.translate(g, -x0, 0.0), 1.0 / L, 1.0 / L, origin=(0.0, 0.0)
        )
        if iface is None:
            self.xc = 0.5 * (minx + maxx)
            local = to_local(geom, self.xc)
            self.sides = {"all": _Side(history.media[0], None, rings_of(local), None, 0, 0)}
            return
        self.xc = xc = iface.x
        # the interface at exactly x = 0, so that the clipping box and vertices on the
        # interface agree to the last bit
        local = to_local(geom, xc)
        minx, miny, maxx, maxy = local.bounds
        pad = 1.0 + (maxx - minx) + (maxy - miny)
        right = shapely.intersection(local, box(0.0, miny - pad, max(maxx, 0.0) + pad, maxy + pad))
        left = shapely.intersection(local, box(min(minx, 0.0) - pad, miny - pad, 0.0, maxy + pad))
        flip = lambda g: shapely.affinity.scale(g, -1.0, 1.0, origin=(0.0, 0.0))  # noqa: E731
        r_right, _ = iface.coefficients("right")
        r_left, t_left_to_right = iface.coefficients("left")
        t_right_to_left = 1.0 - r_right
        self.sides = {
            "right": _Side(
                iface.right,
                iface.left,
                rings_of(right),
                rings_of(left),
                r_right,
                t_left_to_right,
            ),
            "left": _Side(
                iface.left.mirrored(),
                iface.right.mirrored(),
                rings_of(flip(left)),
                rings_of(flip(right)),
                r_left,
                t_right_to_left,
            ),
        }

    def evaluate(self, x, y=None):
        """``(szz, sxz, sxx)`` at points inside the material (per unit ``rho g``).

        ``y=None`` evaluates on the base ``y = 0``.
        """
        L = self.scale
        x = (np.asarray(x, dtype=float) - self.xc) / L
        if y is not None:
            x, y = np.broadcast_arrays(x, np.asarray(y, dtype=float) / L)
        return tuple(L * s for s in self._evaluate_local(x, y))

    def _evaluate_local(self, x, y=None):
        """Stress per unit ``rho g L`` at local, scaled coordinates."""
        if "all" in self.sides:
            return self.sides["all"].evaluate(x, y)
        szz = np.empty(x.shape)
        sxz = np.empty(x.shape)
        sxx = np.empty(x.shape)
        right = x >= 0.0
        for name, mask, sign in (("right", right, 1.0), ("left", ~right, -1.0)):
            if not mask.any():
                continue
            xs = sign * x[mask]
            a, b, c = self.sides[name].evaluate(xs, None if y is None else y[mask])
            szz[mask], sxz[mask], sxx[mask] = a, sign * b, c
        return szz, sxz, sxx

    def base_table(self):
        """Exact piecewise-linear table of the base stress: ``(breaks, start, slope)``.

        On piece ``k`` (from ``breaks[k-1]`` to ``breaks[k]``) every component is
        ``start[:, k] + slope[:, k] * (x - breaks[k-1])`` (three rows: szz, sxz, sxx; index
        0 and the last index are the zero stress off the pile). The coefficients come from
        exact evaluations at two interior points of each piece, and are kept relative to the
        piece's start so that no precision is lost to the pile's offset.
        """
        if getattr(self, "_table", None) is None:
            b = self.base_breakpoints()
            lo, hi = b[:-1], b[1:]
            w = hi - lo
            x1, x2 = lo + w / 3.0, lo + 2.0 * w / 3.0
            s1 = np.array(self.evaluate(x1))
            s2 = np.array(self.evaluate(x2))
            dx = x2 - x1
            wide = dx > 0  # a piece narrower than rounding is taken as constant
            slope = np.where(wide, (s2 - s1) / np.where(wide, dx, 1.0), 0.0)
            start = s1 - slope * (x1 - lo)
            pad = np.zeros((3, 1))
            self._table = (b, np.hstack([pad, start, pad]), np.hstack([pad, slope, pad]))
        return self._table

    def evaluate_base(self, x):
        """Base stress from :meth:`base_table`: one search for all three components."""
        b, start, slope = self.base_table()
        if getattr(self, "_x0", None) is None:
            self._x0 = np.concatenate([[0.0], b])
        k = np.searchsorted(b, x, side="right")
        d = x - self._x0[k]
        return tuple(start[i].take(k) + slope[i].take(k) * d for i in range(3))

    def base_breakpoints(self):
        """Sorted x positions on ``y = 0`` between which the base stress is linear.

        Breakpoints closer than ``SNAP_RTOL`` of the pile's size are one: the same kink seen
        through two ray families, rounded differently. A piece narrower than rounding would
        otherwise get a slope from two nearly equal points, i.e. noise.
        """
        return self.scale * self._local_breakpoints() + self.xc

    def _local_breakpoints(self):
        if getattr(self, "_local_b", None) is None:
            if "all" in self.sides:
                local = self.sides["all"].breakpoints_base()
            else:
                local = np.concatenate(
                    [self.sides["right"].breakpoints_base(), -self.sides["left"].breakpoints_base()]
                )
            b = np.unique(local)
            if b.size:
                b = b[np.concatenate([[True], np.diff(b) > SNAP_RTOL * max(b[-1] - b[0], 1.0)])]
            if "all" not in self.sides:  # the interface itself, exactly: szz may jump there
                b = np.union1d(b[np.abs(b) > SNAP_RTOL], [0.0])
            self._local_b = b
        return self._local_b

    def force(self):
        """``(int szz dx, int sxz dx)`` over the base, exactly (midpoint rule on each linear
        piece, by direct evaluation rather than from the table), in local coordinates so
        that the pile's offset costs no precision."""
        b = self._local_breakpoints()
        szz, sxz, _ = self._evaluate_local(0.5 * (b[1:] + b[:-1]))
        w = np.diff(b) * self.scale**2
        return float(np.sum(w * szz)), float(np.sum(w * sxz))


def balanced_engine(geom, history, what):
    """The strip integrator of ``geom``, checked: its base carries exactly its weight.

    Force balance is an invariant of the ray construction, so a violation means the geometry
    defeated the engine; the result is refused rather than returned (no silent weight loss).
    """
    engine = StripIntegrator(geom, history)
    fz, fx = engine.force()
    area = float(geom.area)
    if not (abs(fz - area) <= WEIGHT_RTOL * area and abs(fx) <= WEIGHT_RTOL * area):
        raise WeightBalanceError(
            f"internal check failed for {what}: the base would carry {fz / area:.12g} of "
            f"the weight with a net shear of {fx / area:.3g} of it (tolerance "
            f"{WEIGHT_RTOL:g}). raypile refuses to return this result; please report it "
            f"with the polygon: {shapely.to_wkt(geom, rounding_precision=17)[:2000]}"
        )
    return engine
