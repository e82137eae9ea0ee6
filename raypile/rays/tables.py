"""Tables over a family of parallel rays (Sec. 2.9, Fig. 5b).

Every element of weight sends rays down the characteristics of its medium (see
:mod:`raypile.rays.green`), and the stress at a point is ``rho g`` times the sum, over the
backward rays through it, of ray amplitude times the *vertical extent* of material on the
ray (ERRATA item 2). For a family of parallel lines ``x = u - v y`` (slope ``v = dx/dz``,
``y`` up) two functions of the offset ``u`` are piecewise linear (or piecewise constant in
their choice of edge) between the vertices' offsets, so they are tabulated once per family:

- :class:`Chord`: the vertical extent ``h(u)`` of a polygon on each line (the comparison
  models of :mod:`raypile.rsf.comparison` use it);
- :class:`ExitTable`: where the line through a point leaves a region upwards (the ray
  engine of :mod:`raypile.rays.engine` uses it for the stress inside).
"""

from __future__ import annotations

import numpy as np

__all__ = ["Chord", "ExitTable", "SNAP_RTOL"]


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


class ExitTable:
    """Where the lines ``x = u - v y`` leave a region upwards, tabulated by offset ``u``.

    The companion of :class:`Chord` for the ray engine: for a point inside the region, the
    first boundary crossing above it along the family ``v`` is the nearest *exit* edge
    (``du < 0`` with the material on the left) above it on its line. Between the sorted
    offsets of the exit edges' ends the set of exit edges a line crosses is fixed, so each
    piece keeps the list of them; a query is one ``searchsorted`` and a minimum over a
    few candidates.

    Parameters
    ----------
    a, b : (m, 2) arrays
        Edge ends, material on the left of every edge.
    v : float
        Slope ``dx/dz`` of the family.
    """

    def __init__(self, a, b, v: float):
        self.v = v = float(v)
        self.a, self.b = a, b
        self.ua = ua = a[:, 0] + v * a[:, 1]
        self.ub = ub = b[:, 0] + v * b[:, 1]
        # exits, not parallel to the family (the ray engine's cast uses the same test)
        ln = np.maximum(np.hypot(*(b - a).T), 1e-300)
        self.exits = ex = np.flatnonzero((ua - ub) / (ln * np.hypot(v, 1.0)) > 1e-14)
        lo, hi = ub[ex], ua[ex]
        br = np.unique(np.concatenate([lo, hi]))
        i0 = np.searchsorted(br, lo)
        i1 = np.searchsorted(br, hi)
        counts = i1 - i0
        piece = np.repeat(i0, counts) + (
            np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        )
        edge = np.repeat(ex, counts)
        n = max(br.size - 1, 0)
        per = np.bincount(piece, minlength=n)[:n] if n else np.zeros(0, int)
        width = int(per.max(initial=0))
        order = np.argsort(piece, kind="stable")
        piece, edge = piece[order], edge[order]
        slot = np.arange(piece.size) - np.repeat(np.cumsum(per) - per, per)
        self.table = np.full((n, max(width, 1)), -1, dtype=int)
        self.table[piece, slot] = edge
        self.breaks = br

    def query(self, x, y, tol=1e-12):
        """``(t, edge, s)``: vertical distance up to the exit (``inf`` if none), the edge
        index and the position ``s`` in ``[0, 1]`` along it from ``a`` to ``b``. A point
        within ``tol`` below (or on) an exit edge leaves through it at ``t = 0``."""
        u = x + self.v * y
        br, n = self.breaks, self.table.shape[0]
        i = np.searchsorted(br, u, side="right") - 1
        if n:
            i = np.where((i == n) & (u <= br[-1]), n - 1, i)
        ok = (i >= 0) & (i < n)
        cand = self.table[np.clip(i, 0, max(n - 1, 0))] if n else np.full((u.size, 1), -1)
        valid = ok[:, None] & (cand >= 0)
        ce = np.maximum(cand, 0)
        ua, ub = self.ua[ce], self.ub[ce]
        with np.errstate(divide="ignore", invalid="ignore"):
            s = np.clip((ua - u[:, None]) / (ua - ub), 0.0, 1.0)
        ya, yb = self.a[ce, 1], self.b[ce, 1]
        t = ya + s * (yb - ya) - y[:, None]
        valid &= t >= -tol
        t = np.where(valid, t, np.inf)
        k = np.argmin(t, axis=1)
        rows = np.arange(u.size)
        return np.maximum(t[rows, k], 0.0), ce[rows, k], s[rows, k]
