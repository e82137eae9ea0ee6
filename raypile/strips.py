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

from .history import History
from .medium import Medium

__all__ = ["Chord", "StripIntegrator", "rings_of"]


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
    ``du < 0``; ``h = sum(exits y) - sum(entries y)``. Each edge contributes a linear function
    of ``u`` on its offset range, accumulated with difference arrays over the sorted
    breakpoints in ``O((n) log n)``. ``h`` is exact; it may jump where an edge is parallel to
    the family.
    """

    def __init__(self, rings, v: float):
        self.v = float(v)
        if rings:
            pts = [(r[:-1], r[1:]) for r in rings if len(r) > 1]
            a = np.concatenate([p[0] for p in pts])
            b = np.concatenate([p[1] for p in pts])
        else:
            a = b = np.zeros((0, 2))
        ua = a[:, 0] + v * a[:, 1]
        ub = b[:, 0] + v * b[:, 1]
        du = ub - ua
        keep = du != 0.0
        ua, ub, du = ua[keep], ub[keep], du[keep]
        ya, yb = a[keep, 1], b[keep, 1]
        sgn = -np.sign(du)
        beta = sgn * (yb - ya) / du
        alpha = sgn * ya - beta * ua
        breaks = np.unique(np.concatenate([ua, ub]))
        lo = np.searchsorted(breaks, np.minimum(ua, ub))
        hi = np.searchsorted(breaks, np.maximum(ua, ub))
        da = np.zeros(breaks.size + 1)
        db = np.zeros(breaks.size + 1)
        np.add.at(da, lo, alpha)
        np.add.at(da, hi, -alpha)
        np.add.at(db, lo, beta)
        np.add.at(db, hi, -beta)
        self.breaks = breaks
        n = max(breaks.size - 1, 0)
        # padded so that searchsorted's 0 (left of all) and len(breaks) (right) give h = 0
        self.alpha = np.zeros(n + 2)
        self.beta = np.zeros(n + 2)
        self.alpha[1 : n + 1] = np.cumsum(da)[:n]
        self.beta[1 : n + 1] = np.cumsum(db)[:n]
        # h is continuous unless an edge is parallel to the family; then it jumps
        left = self.alpha[:-1] + self.beta[:-1] * breaks
        right = self.alpha[1:] + self.beta[1:] * breaks
        scale = float(np.max(np.abs(right), initial=0.0))
        self.continuous = breaks.size >= 2 and bool(
            np.all(np.abs(right - left) <= 1e-12 * max(scale, 1e-300))
        )
        self.values = right

    def __call__(self, u):
        u = np.asarray(u, dtype=float)
        if self.continuous:
            return np.interp(u, self.breaks, self.values, left=0.0, right=0.0)
        k = np.searchsorted(self.breaks, u, side="right")
        return self.alpha[k] + self.beta[k] * u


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


class StripIntegrator:
    """Exact stress of the self-weight of ``geom`` under ``history`` (rho g = 1).

    The geometry is split at the interface; each side is tabulated once. Left-side points
    are evaluated in a mirror image so that one kernel serves both sides.
    """

    def __init__(self, geom, history: History):
        self.history = history
        iface = history.interface
        if iface is None:
            self.xc = 0.0
            self.sides = {"all": _Side(history.media[0], None, rings_of(geom), None, 0, 0)}
            return
        self.xc = xc = iface.x
        # work in local coordinates with the interface at exactly x = 0, so that the
        # clipping box and vertices on the interface agree to the last bit
        local = shapely.affinity.translate(geom, -xc, 0.0)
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
        x = np.asarray(x, dtype=float)
        if y is not None:
            x, y = np.broadcast_arrays(x, np.asarray(y, dtype=float))
        if "all" in self.sides:
            return self.sides["all"].evaluate(x - self.xc, y)
        szz = np.empty(x.shape)
        sxz = np.empty(x.shape)
        sxx = np.empty(x.shape)
        right = x >= self.xc
        for name, mask, sign in (("right", right, 1.0), ("left", ~right, -1.0)):
            if not mask.any():
                continue
            xs = sign * (x[mask] - self.xc)
            a, b, c = self.sides[name].evaluate(xs, None if y is None else y[mask])
            szz[mask], sxz[mask], sxx[mask] = a, sign * b, c
        return szz, sxz, sxx

    def base_table(self):
        """Exact piecewise-linear table of the base stress: ``(breaks, alpha, beta)``.

        Between consecutive breakpoints every component is ``alpha[k] + beta[k] x`` (three
        rows: szz, sxz, sxx; index 0 and the last index are the zero stress off the pile).
        The coefficients come from exact evaluations at two interior points of each piece.
        """
        if getattr(self, "_table", None) is None:
            b = self.base_breakpoints()
            lo, hi = b[:-1], b[1:]
            x1, x2 = lo + (hi - lo) / 3.0, lo + 2.0 * (hi - lo) / 3.0
            s1 = np.array(self.evaluate(x1))
            s2 = np.array(self.evaluate(x2))
            dx = x2 - x1
            wide = dx > 0  # a piece narrower than rounding is taken as constant
            beta = np.where(wide, (s2 - s1) / np.where(wide, dx, 1.0), 0.0)
            alpha = s1 - beta * x1
            pad = np.zeros((3, 1))
            self._table = (b, np.hstack([pad, alpha, pad]), np.hstack([pad, beta, pad]))
        return self._table

    def evaluate_base(self, x):
        """Base stress from :meth:`base_table`: one search for all three components."""
        b, alpha, beta = self.base_table()
        k = np.searchsorted(b, x, side="right")
        return tuple(alpha[i][k] + beta[i][k] * x for i in range(3))

    def base_breakpoints(self):
        """Sorted x positions on ``y = 0`` between which the base stress is linear."""
        if "all" in self.sides:
            return np.unique(self.sides["all"].breakpoints_base() + self.xc)
        r = self.sides["right"].breakpoints_base() + self.xc
        left = self.xc - self.sides["left"].breakpoints_base()
        return np.unique(np.concatenate([r, left, [self.xc]]))
