"""The ray engine: forward Green trees, exact backward sums and the tables built from them.

Works on any :class:`~raypile.fabric.FabricMap` (many media, interfaces of any
orientation); a band history is a fabric map of one or two regions, so every pile runs on
this engine.

Backward sum (the stress at a point ``P``, ERRATA item 2 generalised). Follow each of the
two characteristics of ``P``'s medium upwards. Every element of weight on that line, in
``P``'s region, sends its amplitude ``A`` down it, so the line contributes ``A`` times its
vertical extent up to where it leaves the region. If it leaves through an interface at
``J``, the ray below ``J`` is an outgoing ray of the split there
(:mod:`~raypile.constitutive.split`): it is fed by the incoming characteristics at ``J``
(of either side), each with the split
amplitude times the ratio of bundle widths; follow those upwards in turn. A line that
leaves through a free surface ends (no weight above it), unless a surface load ``q`` (per
unit horizontal length) lies there: a face of slope ``m = dy/dx`` then adds ``A q / |1 + m
v|``, the vertical extent of a thin loaded layer on it. Each branch climbs, so the tree is
finite; ``szz`` is the sum over all branches, and ``sxz``, ``sxx`` add ``v`` and ``v^2`` of
the two first rays.

Forward tree (the Green function of a point weight, Fig. 5a generalised): the rays of the
source's medium go down, splitting at every interface, to the base.

Exactness: the base stress is piecewise linear between the base points that the forward
trees of all vertices reach (where a backward path passes a vertex). It is tabulated from
two exact evaluations per piece and checked at a third; the base must carry the weight.
Inside, the stress at ``P`` is, per family, ``A t + W(J)``: ``t`` is the vertical distance
up to where the ray leaves ``P``'s region at ``J`` (an
:class:`~raypile.rays.tables.ExitTable`), and ``W`` is what the rays above that edge send down
it, piecewise linear along the edge between the points where the vertices' forward trees
meet it (tabulated and checked the same way). All geometry runs in coordinates relative to
the middle of the footprint, scaled by the pile's size.
"""

from __future__ import annotations

import numpy as np
import shapely

from ..constitutive.split import PARALLEL_TOL, check_well_posed, outgoing, split, width_ratio
from ..core.errors import WEIGHT_TOL, WeightBalanceError
from ..fabric.maps import FabricMap, as_polygon
from ..geometry.polygons import rings_of
from .green import Rays
from .tables import SNAP_RTOL, ExitTable

__all__ = ["RayEngine"]

#: branches carrying less than this fraction of a unit source are dropped (their weight is
#: still accounted for by the force-balance check of every pile)
PRUNE = 1e-14
#: steps (in units of the pile's size) for probing which region lies beyond a point
_PROBE = 1e-9
_TMIN = 1e-15


class RayEngine:
    """Exact stresses of the self-weight of a fabric map (``rho g = 1``).

    Parameters
    ----------
    fabric : FabricMap
        The pile: its regions and their media.
    """

    def __init__(self, fabric: FabricMap, sources=None, surface=(), supports=(), friction=None):
        fabric = fabric.merged()
        self.fabric = fabric
        geom = fabric.polygon
        minx, miny, maxx, maxy = geom.bounds
        self.scale = L = max(maxx - minx, maxy - miny, 1e-300)
        self.xc = 0.5 * (minx + maxx)
        self._to_local = lambda g: shapely.affinity.scale(  # noqa: E731
            shapely.affinity.translate(g, -self.xc, 0.0), 1.0 / L, 1.0 / L, origin=(0.0, 0.0)
        )
        self.polys = [self._to_local(p) for p, _ in fabric.regions]
        for p in self.polys:
            shapely.prepare(p)
        media = fabric.media
        self.vp = np.array([m.v_plus for m in media])
        self.vm = np.array([m.v_minus for m in media])
        self.ap = np.array([m.a_plus for m in media])
        self.am = np.array([m.a_minus for m in media])
        self.edges = []
        for p in self.polys:
            rings = rings_of(p)
            a = np.concatenate([r[:-1] for r in rings])
            b = np.concatenate([r[1:] for r in rings])
            keep = np.hypot(*(b - a).T) > 0
            self.edges.append((a[keep], b[keep]))
        self._check_interfaces()
        # which region rests on each stretch of the base (x in [lo, hi): the right limit)
        lo, hi, reg = [], [], []
        for r, (a, b) in enumerate(self.edges):
            # on the base, with the material above (rings have the material on the left)
            flat = (np.abs(a[:, 1]) <= 1e-12) & (np.abs(b[:, 1]) <= 1e-12) & (b[:, 0] > a[:, 0])
            lo.append(np.minimum(a[flat, 0], b[flat, 0]))
            hi.append(np.maximum(a[flat, 0], b[flat, 0]))
            reg.append(np.full(int(flat.sum()), r))
        self.base_edges = [
            (np.abs(a[:, 1]) <= 1e-12) & (np.abs(b[:, 1]) <= 1e-12) for a, b in self.edges
        ]
        order = np.argsort(np.concatenate(lo))
        self._base = tuple(np.concatenate(c)[order] for c in (lo, hi, reg))
        # only the weight inside ``sources`` counts (its rays still run through the pile)
        self.sources = None if sources is None else self._to_local(as_polygon(sources))
        if self.sources is not None:
            shapely.prepare(self.sources)
        #: uniform surface loads ``(x0, x1, q)`` (global), carried instead of the weight
        self.surface = tuple((float(a), float(b), float(q)) for a, b, q in surface)
        self.self_weight = not self.surface
        self.surface_local = tuple(
            ((a - self.xc) / L, (b - self.xc) / L, q / L) for a, b, q in self.surface
        )
        #: rigid supports (polygons): rays that enter one end there
        #: (:mod:`~raypile.geometry.supports`);
        #: ``friction`` holds each one's wall friction (NaN: perfectly rough, absorbing)
        self.friction = np.array(
            [np.nan if f is None else float(f) for f in (friction or [None] * len(supports))]
        )
        self.supports = [self._to_local(g) for g in supports]
        for g in self.supports:
            shapely.prepare(g)

    # ------------------------------------------------------------------ geometry kernels
    def _slopes(self, region, k):
        return np.where(k == 0, self.vp[region], self.vm[region])

    def amplitude(self, region, k):
        return np.where(k == 0, self.ap[region], self.am[region])

    def region_at(self, x, y, boundary=False):
        """Region index at local points (``-1`` in the void). With ``boundary``, a point on
        the boundary between regions belongs to the first region that touches it."""
        out = np.full(np.shape(x), -1, dtype=int)
        tests = (shapely.contains_xy, shapely.intersects_xy) if boundary else (shapely.contains_xy,)
        for test in tests:
            for r, poly in enumerate(self.polys):
                todo = out < 0
                if not todo.any():
                    return out
                hit = test(poly, x[todo], y[todo])
                out[np.flatnonzero(todo)[hit]] = r
        return out

    def base_region(self, lx):
        """Region resting on the base at local ``x`` (``-1`` off the footprint)."""
        lo, hi, reg = self._base
        k = np.searchsorted(lo, lx, side="right") - 1
        kk = np.clip(k, 0, max(lo.size - 1, 0))
        ok = (k >= 0) & (lx < hi[kk]) if lo.size else np.zeros(np.shape(lx), bool)
        return np.where(ok, reg[kk] if lo.size else -1, -1)

    def _same_medium(self, ra, rb):
        """Whether regions ``ra`` and ``rb`` (``-1``: void, never the same) share a medium."""
        rbs = np.maximum(rb, 0)
        return (rb >= 0) & (self.vp[rbs] == self.vp[ra]) & (self.vm[rbs] == self.vm[ra])

    def _edge_at(self, jx, jy, region):
        """Index of the edge of each point's region that passes nearest to the point."""
        out = np.zeros(jx.size, dtype=int)
        for r in np.unique(region):
            sel = np.flatnonzero(region == r)
            a, b = self.edges[r]
            e = b - a
            wx = jx[sel, None] - a[None, :, 0]
            wy = jy[sel, None] - a[None, :, 1]
            ee = np.maximum(np.einsum("ij,ij->i", e, e), 1e-300)
            t = np.clip((wx * e[None, :, 0] + wy * e[None, :, 1]) / ee, 0.0, 1.0)
            d = np.hypot(wx - t * e[None, :, 0], wy - t * e[None, :, 1])
            out[sel] = np.argmin(d, axis=1)
        return out

    def _cast(self, px, py, v, region, down, skip=None, start=False):
        """First boundary crossing of the rays from ``(px, py)`` with slopes ``v`` in their
        regions, going up (``down=False``) or down. ``skip`` names an edge (of the ray's
        region) each ray starts on, which it must not meet again; rays going up never meet
        the base. Only crossings that leave the region count; with ``start``, points on
        the boundary they leave through meet it at ``t = 0``. Returns
        ``(t, edge, ex, ey)``: the vertical distance, the edge index in the region, and
        the edge's unit direction."""
        n = px.size
        t = np.full(n, np.inf)
        edge = np.zeros(n, dtype=int)
        tx = np.zeros(n)
        ty = np.zeros(n)
        sgn = -1.0 if down else 1.0
        for r in np.unique(region):
            sel = np.flatnonzero(region == r)
            a, b = self.edges[r]
            e = b - a
            chunk = max(1, 2_000_000 // max(len(a), 1))
            for lo in range(0, sel.size, chunk):
                s = sel[lo : lo + chunk]
                ux, uy = (-sgn * v[s])[:, None], sgn
                wx = a[None, :, 0] - px[s, None]
                wy = a[None, :, 1] - py[s, None]
                den = ux * e[None, :, 1] - uy * e[None, :, 0]
                with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                    tt = (wx * e[None, :, 1] - wy * e[None, :, 0]) / den
                    ss = (wx * uy - wy * ux) / den
                tmin = _TMIN * (1.0 + np.abs(v[s]))[:, None]  # rounding of a start on a vertex
                if start:  # a point on its region's boundary leaves through it at once
                    tmin = -1e3 * tmin
                # rings have the material on the left, so den > 0 is where a ray leaves
                ok = (den > 1e-14) & (ss >= -1e-12) & (ss <= 1 + 1e-12) & (tt > tmin)
                if not down:
                    ok &= ~self.base_edges[r][None, :]
                if skip is not None:
                    ok &= np.arange(len(a))[None, :] != skip[s, None]
                tt = np.where(ok, tt, np.inf)
                k = np.argmin(tt, axis=1)
                best = tt[np.arange(s.size), k]
                t[s] = best
                edge[s] = k
                tx[s] = e[k, 0]
                ty[s] = e[k, 1]
        norm = np.hypot(tx, ty)
        norm[norm == 0] = 1.0
        return t, edge, tx / norm, ty / norm

    def _junction(self, jx, jy, ux, uy, ra, tx, ty, beside=False):
        """The region beyond ``J`` along ``u`` and the split there.

        With ``beside`` (the first leg of a point weight's own rays), a ray that meets the
        void runs along a free face from a corner: it continues in the region beside it.
        Returns ``(rb, n_a, out_a, out_b, in_a, in_b)`` with ``rb = -1`` for the void.
        """
        # unit normal into side a (where the ray comes from): against u
        nx, ny = -ty, tx
        flip = nx * ux + ny * uy > 0
        nx = np.where(flip, -nx, nx)
        ny = np.where(flip, -ny, ny)
        n_a = np.stack([nx, ny], -1)
        # probe just beyond J along the ray, pushed across the edge: a ray that crosses
        # it at a grazing angle would otherwise probe its own side
        rb = self.region_at(jx + _PROBE * (ux - nx), jy + _PROBE * (uy - ny))
        void = np.flatnonzero((rb < 0) & (uy < 0)) if beside else np.zeros(0, int)
        if void.size:
            # a ray that runs along a free face from a vertex (a weight at an apex): the
            # region beside the face, just off the ray's line on either side
            for sgn in (1.0, -1.0):
                todo = void[rb[void] < 0]
                if not todo.size:
                    break
                px = jx[todo] + _PROBE * (ux[todo] - sgn * uy[todo])
                py = jy[todo] + _PROBE * (uy[todo] + sgn * ux[todo])
                hold = self.supports_hold(
                    jx[todo] + _PROBE * ux[todo], jy[todo] + _PROBE * uy[todo]
                )
                got = self.region_at(px, py)
                rb[todo[~hold]] = got[~hold]
        rbs = np.where(rb >= 0, rb, ra)
        sa = np.stack([self.vp[ra], self.vm[ra]], -1)
        sb = np.stack([self.vp[rbs], self.vm[rbs]], -1)
        out_a, out_b, in_a, in_b = outgoing(n_a, sa, sb)
        return rb, n_a, sa, sb, out_a, out_b, in_a, in_b

    def _check_interfaces(self):
        """Every interface piece must have exactly two outgoing characteristics."""
        p, q, n, region, other = self.fabric.boundary_pieces()
        sel = (other >= 0) & (np.hypot(*(q - p).T) > 1e-12 * self.scale)
        sel &= ~self._same_medium(region, other)  # one medium on both sides: no interface
        p, q, n, i, j = p[sel], q[sel], n[sel], region[sel], other[sel]
        n_a = -n  # into region i
        sa = np.stack([self.vp[i], self.vm[i]], -1)
        sb = np.stack([self.vp[j], self.vm[j]], -1)
        out_a, out_b, _, _ = outgoing(n_a, sa, sb)
        count = out_a.sum(-1) + out_b.sum(-1)
        mid = 0.5 * (p + q)
        where = [
            f"({m[0]:.6g}, {m[1]:.6g}) between regions {a} and {b}" for m, a, b in zip(mid, i, j)
        ]
        slopes = [
            f"({x[0]:.6g}, {x[1]:.6g}) in region {a}, ({y[0]:.6g}, {y[1]:.6g}) in region {b}"
            for x, y, a, b in zip(sa, sb, i, j)
        ]
        check_well_posed(count, where, slopes)

    # ------------------------------------------------------------------ backward sums
    def _backward(self, px, py, region, family=None, at_edge=None):
        """Per-family ``szz`` densities at local points: ``(n, 2)`` for families 0, 1.

        With ``family`` and ``at_edge`` (arrays), each point lies on that edge of its
        region, reached from below along that family: the result is what the rays above
        the edge send down it (the point's own segment has no length).
        """
        n = px.size
        acc = np.zeros((n, 2))
        pts = np.arange(n)
        valid = region >= 0
        if at_edge is None:
            bx = np.concatenate([px[valid], px[valid]])
            by = np.concatenate([py[valid], py[valid]])
            br = np.concatenate([region[valid], region[valid]])
            bk = np.concatenate([np.zeros(valid.sum(), int), np.ones(valid.sum(), int)])
            bp = np.concatenate([pts[valid], pts[valid]])
        else:
            bx, by, br, bk, bp = px[valid], py[valid], region[valid], family[valid], pts[valid]
        bw = np.ones(bx.size)
        bf = bk.copy()
        bs = np.full(bx.size, -1)  # the edge a branch starts on (-1: none)
        first_leg = True
        for _ in range(10_000):
            if bx.size == 0:
                break
            v = self._slopes(br, bk)
            if first_leg and at_edge is not None:
                t = np.zeros(bx.size)
                edge = at_edge[valid]
                tx, ty = self._edge_direction(br, edge)
            else:
                t, edge, tx, ty = self._cast(bx, by, v, br, down=False, skip=bs, start=first_leg)
            first_leg = False
            lost = ~np.isfinite(t)  # no boundary above: cannot happen inside a polygon
            t = np.where(lost, 0.0, np.maximum(t, 0.0))
            ux, uy = -v / np.hypot(v, 1.0), 1.0 / np.hypot(v, 1.0)
            jx, jy = bx - v * t, by + t
            if not self.self_weight:
                h = 0.0
            elif self.sources is None:
                h = t
            else:
                h = self._source_extent(bx, by, jx, jy, v)
            np.add.at(acc, (bp, bf), bw * self.amplitude(br, bk) * h)
            rb, n_a, sa, sb, out_a, out_b, in_a, in_b = self._junction(jx, jy, ux, uy, br, tx, ty)
            if self.surface:
                load = ~lost & (rb < 0)
                if self.supports and load.any():  # a support's contact carries no load
                    ii = np.flatnonzero(load)
                    at = self.support_at(jx[ii] + _PROBE * ux[ii], jy[ii] + _PROBE * uy[ii])
                    load[ii[at >= 0]] = False
                if load.any():
                    q = self._surface_density(jx[load])
                    c = np.abs(tx[load]) / np.abs(tx[load] + v[load] * ty[load])
                    w = bw[load] * self.amplitude(br[load], bk[load]) * q * c
                    np.add.at(acc, (bp[load], bf[load]), w)
            go = (rb >= 0) & ~lost
            wall_new = []
            if self.supports and np.isfinite(self.friction).any():
                ii = np.flatnonzero((rb < 0) & ~lost)
                if ii.size:
                    # our branch leaves a frictional wall going down: the other family,
                    # arriving at the wall, feeds it (reversed: the wall kernel at J)
                    kin = 1 - bk[ii]
                    vk = self._slopes(br[ii], kin)
                    hyp = np.hypot(vk, 1.0)
                    at, a_out, _, _ = self._wall(
                        jx[ii], jy[ii], vk / hyp, -1.0 / hyp, br[ii], kin, n_a[ii]
                    )
                    feed = (at >= 0) & (np.abs(a_out) > 0)
                    if feed.any():
                        jj = ii[feed]
                        vin = self._slopes(br[jj], kin[feed])
                        t_vec = np.stack([tx[jj], ty[jj]], -1)
                        w = bw[jj] * a_out[feed] * width_ratio(t_vec, v[jj], vin)
                        wall_new.append(
                            (jx[jj], jy[jj], br[jj], kin[feed], w, bp[jj], bf[jj], edge[jj])
                        )
            if not go.any() and not wall_new:
                break
            # one medium on both sides (regions that merely touch): the ray passes on
            same = go & self._same_medium(br, rb)
            go &= ~same
            # the two outgoing rays at each junction; ours is (side a, family bk)
            o_slope, cols, v1, v2, two = _outgoing_pair(out_a, out_b, sa, sb)
            go &= two
            first = (cols[:, 0] < 2) & (cols[:, 0] % 2 == bk)
            new = list(wall_new)
            if same.any():
                sel = np.flatnonzero(same)
                new.append(
                    (
                        jx[sel],
                        jy[sel],
                        rb[sel],
                        bk[sel],
                        bw[sel],
                        bp[sel],
                        bf[sel],
                        self._edge_at(jx[sel], jy[sel], rb[sel]),
                    )
                )
            i_mask = np.concatenate([in_a, in_b], -1)
            for col in range(4):
                sel = np.flatnonzero(go & i_mask[:, col])
                if not sel.size:
                    continue
                vin = o_slope[sel, col]
                a1, a2 = split(vin, v1[sel], v2[sel])
                coef = np.where(first[sel], a1, a2)
                t_vec = np.stack([tx[sel], ty[sel]], -1)
                coef = coef * width_ratio(t_vec, v[sel], vin)
                side_b = col >= 2
                reg = np.where(side_b, rb[sel], br[sel])
                w = bw[sel] * coef
                keep = np.abs(w) > PRUNE
                sel, reg, w = sel[keep], reg[keep], w[keep]
                start = edge[sel] if not side_b else self._edge_at(jx[sel], jy[sel], reg)
                new.append(
                    (jx[sel], jy[sel], reg, np.full(sel.size, col % 2), w, bp[sel], bf[sel], start)
                )
            if not new:
                break
            bx, by, br, bk, bw, bp, bf, bs = (np.concatenate(c) for c in zip(*new))
        return acc

    def _to_global(self, p):
        return (p[0] * self.scale + self.xc, p[1] * self.scale)

    def _wall(self, jx, jy, ux, uy, region, k, n_a):
        """What a frictional wall does with the rays of family ``k`` (of ``region``) that
        arrive at it at ``J`` going down (``u``; ``n_a`` is the unit normal into the
        material).

        With the other family leaving the wall into the material, the wall takes the force
        ``F (n + mu t)`` (``t``: the contact's downward tangent; the sense that holds the
        grains up) and the other family carries ``a_out`` away: force balance
        ``a_out (v_out, 1) + F d = (v_in, 1)`` fixes both (a reflection law like R at the
        centreline). Otherwise (a roof: both families enter the wall, or a rough support)
        the wall absorbs everything. Returns ``(support, a_out, fx, fz)`` per ray (``a_out``
        0 where it absorbs; ``(fx, fz)`` the wall's share per unit incoming amplitude)."""
        sup = self.support_at(jx + _PROBE * ux, jy + _PROBE * uy)
        v_in = self._slopes(region, k)
        fx, fz = v_in.astype(float).copy(), np.ones(jx.size)
        a_out = np.zeros(jx.size)
        mu = np.where(sup >= 0, self.friction[np.maximum(sup, 0)], np.nan)
        fric = np.isfinite(mu)
        if fric.any():
            nx, ny = -n_a[:, 0], -n_a[:, 1]  # into the wall
            v_o = self._slopes(region, 1 - k)
            out = (v_o * nx - ny) / np.hypot(v_o, 1.0) < -PARALLEL_TOL  # leaves the wall
            nzz = -ny  # (x, z) components, z down
            tx, tz = nzz, -nx
            flip = tz < 0
            tx, tz = np.where(flip, -tx, tx), np.where(flip, -tz, tz)
            law = fric & out & (np.abs(tz) > 1e-12)
            dfx, dfz = nx + mu * tx, nzz + mu * tz
            det = v_o * dfz - dfx
            with np.errstate(divide="ignore", invalid="ignore"):
                a = (v_in * dfz - dfx) / det
                f = (v_o - v_in) / det
            a_out = np.where(law, a, 0.0)
            fx = np.where(law, f * dfx, fx)
            fz = np.where(law, f * dfz, fz)
        return sup, a_out, fx, fz

    def supports_hold(self, lx, ly):
        """Whether each local point lies in a support."""
        return self.support_at(lx, ly) >= 0 if self.supports else np.zeros(np.shape(lx), bool)

    def support_at(self, lx, ly):
        """Index of the support holding each local point (``-1``: none)."""
        out = np.full(np.shape(lx), -1, dtype=int)
        for i, g in enumerate(self.supports):
            hit = (out < 0) & shapely.intersects_xy(g, lx, ly)
            out[hit] = i
        return out

    def contacts(self):
        """Boundary pieces of the material against each support, in local coordinates:
        ``(p, q, n, region, support)`` with ``n`` the unit normal into the support."""
        if getattr(self, "_contacts", None) is None:
            p, q, n, region, other = self.fabric.boundary_pieces()
            L = self.scale
            p = np.stack([(p[:, 0] - self.xc) / L, p[:, 1] / L], -1)
            q = np.stack([(q[:, 0] - self.xc) / L, q[:, 1] / L], -1)
            ln = np.hypot(*(q - p).T)
            mid = 0.5 * (p + q) + np.minimum(_PROBE, 0.25 * ln)[:, None] * n
            sup = self.support_at(mid[:, 0], mid[:, 1]) if self.supports else np.full(ln.size, -1)
            sel = (other < 0) & (sup >= 0) & (ln > 1e-12)
            self._contacts = (p[sel], q[sel], n[sel], region[sel], sup[sel])
        return self._contacts

    def contact_table(self, i):
        """Exact pieces of the contact with support ``i``: ``(p, q, n, start, slope)``
        with the stress ``(szz, sxz, sxx)`` linear in the position ``s`` (0..1) along each
        piece between the points where the vertices' forward trees meet it."""
        cache = getattr(self, "_contact_tables", None)
        if cache is None:
            cache = self._contact_tables = {}
        if i in cache:
            return cache[i]
        self.local_breakpoints()
        p, q, n, region, sup = (c[self.contacts()[4] == i] for c in self.contacts())
        pts = self.tree_points
        lo_p, hi_p, pn, pr = [], [], [], []
        for a, b, nn, r in zip(p, q, n, region):
            d = b - a
            dd = float(d @ d)
            w = pts - a
            s = (w @ d) / dd
            off = np.abs(w[:, 0] * d[1] - w[:, 1] * d[0]) / np.sqrt(dd)
            ss = np.unique(np.concatenate([[0.0, 1.0], s[(off <= 1e-12) & (s > 0) & (s < 1)]]))
            ss = ss[np.concatenate([[True], np.diff(ss) > 1e-12])]
            lo_p.append(a + ss[:-1, None] * d)
            hi_p.append(a + ss[1:, None] * d)
            pn.append(np.tile(nn, (ss.size - 1, 1)))
            pr.append(np.full(ss.size - 1, r))
        cat = lambda c, k=2: np.concatenate(c) if c else np.zeros((0, k))  # noqa: E731
        lo, hi, nrm = cat(lo_p), cat(hi_p), cat(pn)
        reg = np.concatenate(pr).astype(int) if pr else np.zeros(0, int)
        pos = [lo + f * (hi - lo) for f in (1.0 / 3.0, 2.0 / 3.0, 0.5)]
        xs = np.concatenate([c[:, 0] for c in pos])
        ys = np.concatenate([c[:, 1] for c in pos])
        vals = np.array(self._stress_local(xs, ys, np.tile(reg, 3))).reshape(3, 3, -1)
        s1, s2, sm = vals[:, 0], vals[:, 1], vals[:, 2]
        slope = 3.0 * (s2 - s1)  # per unit of the piece's parameter
        start = s1 - slope / 3.0
        err = np.abs(start + 0.5 * slope - sm) - SNAP_RTOL * np.abs(slope)
        scale = max(
            float(np.max(np.abs(sm), initial=0.0)), 1e-3
        )  # stresses are O(1) in local units (rho g L)
        if np.max(err, initial=0.0) > 1e-9 * scale:
            raise WeightBalanceError(
                f"internal check failed: the stress on the contact with support {i} is not "
                "linear between the breakpoints (a breakpoint was missed); raypile refuses "
                "the result. Please report this pile."
            )
        cache[i] = (lo, hi, nrm, start, slope, sm)
        return cache[i]

    def support_force(self, i):
        """``(Fx, Fz)`` on support ``i`` (global units, ``Fz > 0`` down), exactly."""
        from ..geometry.supports import traction_of

        lo, hi, nrm, start, slope, sm = self.contact_table(i)
        length = np.hypot(*(hi - lo).T)
        fx, fz, _, _ = traction_of(sm[0], sm[1], sm[2], nrm[:, 0], nrm[:, 1])
        L2 = self.scale**2
        return float(np.sum(fx * length) * L2), float(np.sum(fz * length) * L2)

    def _edge_direction(self, region, edge):
        """Unit direction of edge ``edge`` of each point's region."""
        d = np.zeros((region.size, 2))
        for r in np.unique(region):
            sel = np.flatnonzero(region == r)
            a, b = self.edges[r]
            d[sel] = (b - a)[edge[sel]]
        norm = np.hypot(d[:, 0], d[:, 1])
        norm[norm == 0] = 1.0
        return d[:, 0] / norm, d[:, 1] / norm

    def _surface_density(self, lx):
        """Surface load per unit horizontal length at local ``x`` (local units)."""
        q = np.zeros(lx.size)
        for x0, x1, dens in self.surface_local:
            q += np.where((lx >= x0) & (lx < x1), dens, 0.0)
        return q

    def _source_extent(self, x0, y0, x1, y1, v):
        """Vertical extent of the source region on the segments ``(x0, y0)-(x1, y1)``.

        The segments are cut where they cross the sources' boundary and each piece is
        tested at its middle, a generic point (an intersection of the segment with the
        polygon as a whole is ambiguous where a segment meets a vertex or a boundary that
        two parts of the sources share)."""
        if not hasattr(self, "_src_edges"):
            rings = rings_of(self.sources)
            self._src_edges = (
                np.concatenate([r[:-1] for r in rings]),
                np.concatenate([r[1:] for r in rings]),
            )
        a, b = self._src_edges
        e = b - a
        out = np.zeros(x0.size)
        chunk = max(1, 2_000_000 // max(len(a), 1))
        for lo in range(0, x0.size, chunk):
            sl = slice(lo, lo + chunk)
            dx, dy = (x1 - x0)[sl, None], (y1 - y0)[sl, None]
            wx = a[None, :, 0] - x0[sl, None]
            wy = a[None, :, 1] - y0[sl, None]
            den = dx * e[None, :, 1] - dy * e[None, :, 0]
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (wx * e[None, :, 1] - wy * e[None, :, 0]) / den
                s = (wx * dy - wy * dx) / den
            ok = (np.abs(den) > 1e-300) & (s >= 0.0) & (s <= 1.0) & (t > 0.0) & (t < 1.0)
            m = x0[sl].size
            ts = np.sort(
                np.concatenate([np.zeros((m, 1)), np.where(ok, t, 1.0), np.ones((m, 1))], 1), 1
            )
            mid = 0.5 * (ts[:, 1:] + ts[:, :-1])
            w = np.diff(ts, axis=1)
            keep = w > 0
            r, c = np.nonzero(keep)
            px = x0[sl][r] + mid[r, c] * dx[r, 0]
            py = y0[sl][r] + mid[r, c] * dy[r, 0]
            inside = shapely.contains_xy(self.sources, px, py)
            frac = np.zeros(m)
            np.add.at(frac, r, np.where(inside, w[r, c], 0.0))
            out[sl] = frac * np.abs(dy[:, 0])
        return out

    def _stress_local(self, px, py, region):
        acc = self._backward(px, py, region)
        r = np.maximum(region, 0)
        v0, v1 = self.vp[r], self.vm[r]
        szz = acc[:, 0] + acc[:, 1]
        sxz = v0 * acc[:, 0] + v1 * acc[:, 1]
        sxx = v0 * v0 * acc[:, 0] + v1 * v1 * acc[:, 1]
        bad = region < 0
        return (np.where(bad, 0.0, szz), np.where(bad, 0.0, sxz), np.where(bad, 0.0, sxx))

    def evaluate(self, x, y=None):
        """``(szz, sxz, sxx)`` at points inside the material (``y=None``: on the base)."""
        x = np.asarray(x, dtype=float)
        shape = np.broadcast_shapes(x.shape, np.shape(y)) if y is not None else x.shape
        L = self.scale
        lx = np.broadcast_to((x - self.xc) / L, shape).ravel()
        if y is None:  # on the base the stress is the limit from the right, as in the table
            ly = np.zeros(lx.size)
            region = self.base_region(lx)
            out = self._stress_local(lx, ly, region)
        else:
            ly = np.broadcast_to(np.asarray(y, dtype=float) / L, shape).ravel()
            # a point on a boundary between regions: the limit from below (or below right)
            region = self._region_of_points(lx, ly)
            inside = region >= 0
            out = [np.zeros(lx.size) for _ in range(3)]
            if self.sources is None and inside.any():
                vals = self._stress_tabulated(lx[inside], ly[inside], region[inside])
            else:
                vals = self._stress_local(lx[inside], ly[inside], region[inside])
            for o, val in zip(out, vals):
                o[inside] = val
        return tuple(L * o.reshape(shape) for o in out)

    # ------------------------------------------------------------------ forward trees
    def _forward(self, px, py, region, k, amp, start=False, absorbed=None):
        """Forward trees from local points: all segments ``(x0, y0, x1, y1, slope,
        amplitude, reaches_base, kind)`` with ``kind`` 0/1 for the sources' own rays of
        family 0/1, 2 for a ray reflected at a split (same side) and 3 for a transmitted
        one. With ``start``, a source on its region's boundary meets it at once (a weight
        on an interface is the limit from the side of its region). With ``absorbed`` (a
        list), the forces the rays put on supports are appended to it as ``(source,
        support, x, y, fz, fx)`` arrays; frictional walls reflect (:meth:`_wall`)."""
        segs = []
        skip = np.full(px.size, -1)
        kind = k.copy()
        src = np.arange(px.size)
        for _ in range(10_000):
            if px.size == 0:
                break
            v = self._slopes(region, k)
            t, edge, tx, ty = self._cast(px, py, v, region, down=True, skip=skip, start=start)
            first_leg, start = start, False
            t = np.where(np.isfinite(t), t, py)  # nothing below: straight to the base
            t = np.clip(t, 0.0, py)  # the base is y = 0
            jx, jy = px + v * t, py - t
            base = jy <= 1e-12
            segs.append((px, py, jx, np.where(base, 0.0, jy), v, amp, base, kind, src))
            inner = ~base
            if not inner.any():
                break
            px, py, v, region, amp = px[inner], py[inner], v[inner], region[inner], amp[inner]
            jx, jy, tx, ty, k = jx[inner], jy[inner], tx[inner], ty[inner], k[inner]
            edge, kind, src = edge[inner], kind[inner], src[inner]
            ux, uy = v / np.hypot(v, 1.0), -1.0 / np.hypot(v, 1.0)
            # a point weight's own rays that run along a free face from a corner (a weight
            # at an apex) continue in the region beside that face
            rb, n_a, sa, sb, out_a, out_b, in_a, in_b = self._junction(
                jx, jy, ux, uy, region, tx, ty, beside=first_leg
            )
            # our ray arrives from side a; the junction's outgoing rays take its force
            _, oc, v1, v2, two = _outgoing_pair(out_a, out_b, sa, sb)
            same = (rb >= 0) & self._same_medium(region, rb)
            ok = (rb >= 0) & two & ~same
            a1, a2 = split(v, v1, v2)
            nxt = []
            if self.supports and np.any(rb < 0):
                ii = np.flatnonzero(rb < 0)
                at, a_out, wfx, wfz = self._wall(
                    jx[ii], jy[ii], ux[ii], uy[ii], region[ii], k[ii], n_a[ii]
                )
                hit = at >= 0
                ii, at, a_out, wfx, wfz = ii[hit], at[hit], a_out[hit], wfx[hit], wfz[hit]
                if absorbed is not None:
                    absorbed.append((src[ii], at, jx[ii], jy[ii], amp[ii] * wfz, amp[ii] * wfx))
                back = np.abs(amp[ii] * a_out) > PRUNE  # reflected off a frictional wall
                if back.any():
                    jj = ii[back]
                    nxt.append(
                        (
                            jx[jj],
                            jy[jj],
                            region[jj],
                            1 - k[jj],
                            (amp[ii] * a_out)[back],
                            edge[jj],
                            np.full(jj.size, 2),
                            src[jj],
                        )
                    )
            if same.any():
                sel = np.flatnonzero(same)
                nxt.append(
                    (
                        jx[sel],
                        jy[sel],
                        rb[sel],
                        k[sel],
                        amp[sel],
                        self._edge_at(jx[sel], jy[sel], rb[sel]),
                        kind[sel],
                        src[sel],
                    )
                )
            for i, aa in ((0, a1), (1, a2)):
                col = oc[:, i]
                reg = np.where(col >= 2, rb, region)
                sel = ok & (np.abs(amp * aa) > PRUNE)
                first = np.where(col >= 2, -1, edge)[sel]
                side_b = col[sel] >= 2
                if side_b.any():
                    first[side_b] = self._edge_at(
                        jx[sel][side_b], jy[sel][side_b], reg[sel][side_b]
                    )
                nxt.append(
                    (
                        jx[sel],
                        jy[sel],
                        reg[sel],
                        col[sel] % 2,
                        (amp * aa)[sel],
                        first,
                        np.where(side_b, 3, 2),
                        src[sel],
                    )
                )
            px, py, region, k, amp, skip, kind, src = (np.concatenate(c) for c in zip(*nxt))
        if not segs:
            z = np.zeros(0)
            zi = np.zeros(0, dtype=int)
            return [z, z, z, z, z, z, np.zeros(0, dtype=bool), zi, zi]
        return [np.concatenate(c) for c in zip(*segs)]

    def landings(self, x0, y0, absorbed=None):
        """Where the ray trees of unit point weights at ``(x0, y0)`` (global arrays) reach
        the base: ``(source index, x, amplitude, slope)`` arrays, all sources at once.
        With ``absorbed`` (a list), the forces the rays put on supports are appended to
        it as ``(source, support, x, y, fz, fx)`` arrays (local coordinates)."""
        L = self.scale
        lx = (np.asarray(x0, dtype=float).ravel() - self.xc) / L
        ly = np.asarray(y0, dtype=float).ravel() / L
        r = self._region_of_points(lx, ly)
        n = lx.size
        k = np.concatenate([np.zeros(n, int), np.ones(n, int)])
        region = np.concatenate([r, r])
        amp = self.amplitude(region, k).astype(float)
        got = [] if absorbed is not None else None
        _, _, x1, _, v, a, base, _, src = self._forward(
            np.concatenate([lx, lx]), np.concatenate([ly, ly]), region, k, amp, True, got
        )
        tot = np.bincount(src[base] % n, weights=a[base], minlength=n).astype(float)
        for s, _, _, _, fz, _ in got:
            tot += np.bincount(s % n, weights=fz, minlength=n)
        self._check_trees(tot, lx, ly)
        if absorbed is not None:
            absorbed.extend((s % n, i, x, y, am, sl) for s, i, x, y, am, sl in got)
        return src[base] % n, x1[base] * L + self.xc, a[base], v[base]

    def _check_trees(self, total, lx, ly):
        """Every point weight's rays must deliver all of it to the base and supports."""
        bad = np.abs(total - 1.0) > WEIGHT_TOL
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            x, y = self._to_global((lx[i], ly[i]))
            raise WeightBalanceError(
                f"internal check failed: the rays of a point weight at ({x:.9g}, {y:.9g}) "
                f"deliver {total[i]:.12g} of it to the base and supports; raypile refuses "
                "to lose weight. A point exactly on a corner of the material is the likely "
                "cause: move it inside by a rounding. Please report this pile."
            )

    def _region_of_points(self, lx, ly):
        """Region of local points; on a boundary the one below (then below right, right,
        below left; on the base, above)."""
        region = self.region_at(lx, ly)
        probes = (
            (0.0, -_PROBE),
            (_PROBE, -_PROBE),
            (_PROBE, 0.0),
            (-_PROBE, -_PROBE),
            (0.0, _PROBE),
        )
        for dx, dy in probes:
            on = np.flatnonzero(region < 0)
            if on.size:
                got = self.region_at(lx[on] + dx, ly[on] + dy)
                for r in np.unique(got[got >= 0]):  # it must touch the point itself
                    sel = np.flatnonzero(got == r)
                    far = ~shapely.dwithin(
                        self.polys[r], shapely.points(lx[on][sel], ly[on][sel]), 1e-14
                    )
                    got[sel[far]] = -1
                region[on] = got
        on = np.flatnonzero(region < 0)
        if on.size:
            region[on] = self.region_at(lx[on], ly[on], boundary=True)
        return region

    def green(self, x0, y0, family=None, absorbed=None):
        """Rays of a unit point weight at ``(x0, y0)`` (global coordinates); with
        ``family`` (0 or 1), a unit force sent down that ray family only. With
        ``absorbed`` (a list), the forces on supports are appended (see :meth:`landings`)."""
        L = self.scale
        lx, ly = np.array([(x0 - self.xc) / L]), np.array([y0 / L])
        r = self._region_of_points(lx, ly)
        k = np.array([0, 1]) if family is None else np.array([family])
        region = np.full(k.size, r[0])
        amp = self.amplitude(region, k).astype(float) if family is None else np.ones(1)
        got = []
        x0s, y0s, x1s, y1s, v, a, base, code, _ = self._forward(
            np.repeat(lx, k.size), np.repeat(ly, k.size), region, k, amp, True, got
        )
        total = float(np.sum(a[base])) + sum(float(np.sum(g[4])) for g in got)
        self._check_trees(np.array([total]), lx, ly)
        if absorbed is not None:
            absorbed.extend(got)
        kind = np.array(["plus", "minus", "reflected", "transmitted"], dtype=object)[code]
        return Rays(
            x_start=x0s * L + self.xc,
            y_start=y0s * L,
            x_end=x1s * L + self.xc,
            y_end=y1s * L,
            slope=v,
            amplitude=a,
            kind=kind,
            reaches_base=base.astype(bool),
        )

    # ------------------------------------------------------------------ the base table
    def local_breakpoints(self):
        if getattr(self, "_local_b", None) is not None:
            return self._local_b
        starts = []
        verts = [np.asarray(a) for a, _ in self.edges]
        if self.sources is not None:
            # the sources' corners, and where their boundary crosses a region's boundary:
            # there the extent of source material along a branch ending on it kinks
            verts.append(shapely.get_coordinates(self.sources))
            cross = shapely.intersection(
                self.sources.boundary, shapely.union_all([p.boundary for p in self.polys])
            )
            verts.append(shapely.get_coordinates(cross))
        for x0, x1, _ in self.surface_local:  # where a surface load starts and ends
            for lx in (x0, x1):
                top = self._top(lx)
                if top is not None:
                    verts.append(np.array([[lx, top]]))
        pts = np.unique(np.concatenate(verts), axis=0)
        for r in range(len(self.polys)):
            for k in (0, 1):
                v = self.vp[r] if k == 0 else self.vm[r]
                d = np.array([v, -1.0]) / np.hypot(v, 1.0)
                probe = pts + _PROBE * d
                inside = shapely.contains_xy(self.polys[r], probe[:, 0], probe[:, 1])
                near = shapely.dwithin(self.polys[r], shapely.points(pts), 1e-9)
                sel = inside & near & (pts[:, 1] > 1e-12)
                starts.append((pts[sel], np.full(sel.sum(), r), np.full(sel.sum(), k)))
        p = np.concatenate([s[0] for s in starts])
        region = np.concatenate([s[1] for s in starts])
        k = np.concatenate([s[2] for s in starts])
        x0, y0, x1, y1, v, a, base, _, _ = self._forward(
            p[:, 0], p[:, 1], region, k, np.ones(len(p))
        )
        #: every point where a vertex's forward tree meets a boundary: where tables break
        self.tree_points = np.concatenate([pts, np.stack([x1[~base], y1[~base]], -1)])
        self.tree_segments = (x0, y0, x1, y1)
        feet = pts[np.abs(pts[:, 1]) <= 1e-12, 0]
        # vertices too close to the base for a probe step (slivers along it): their rays
        # land within rounding of x + v y
        low = pts[(pts[:, 1] > 1e-12) & (pts[:, 1] <= 2.0 * _PROBE)]
        slopes = np.unique(np.concatenate([self.vp, self.vm]))
        feet = np.concatenate([feet, (low[:, :1] + low[:, 1:] * slopes[None, :]).ravel()])
        b = np.unique(np.concatenate([x1[base], feet]))
        if b.size:
            b = b[np.concatenate([[True], np.diff(b) > 1e-12 * max(b[-1] - b[0], 1.0)])]
        self._local_b = b
        return b

    def _top(self, lx):
        """Height of the top surface at local ``x`` (``None`` off the material)."""
        line = shapely.LineString([(lx, -1.0), (lx, 2.0)])
        cut = shapely.intersection(line, shapely.union_all(self.polys))
        c = shapely.get_coordinates(cut)
        return float(c[:, 1].max()) if c.size else None

    def base_breakpoints(self):
        return self.scale * self.local_breakpoints() + self.xc

    # ------------------------------------------------------------------ interior tables
    def interior_tables(self):
        """Exact tables for the stress anywhere inside: per region and ray family, an
        :class:`~raypile.rays.tables.ExitTable` (where the backward ray of a point leaves the
        region) and, along every edge it leaves through, the piecewise-linear sum ``W(s)``
        of everything the rays above the edge send down it. ``W`` is linear between the
        points where the forward trees of the vertices meet the edge; each piece is built
        from two exact backward sums and checked at a third."""
        if getattr(self, "_fast", None) is not None:
            return self._fast
        self.local_breakpoints()
        pts = self.tree_points
        jobs = []
        for r, (a, b) in enumerate(self.edges):
            for k in (0, 1):
                et = ExitTable(a, b, self.vp[r] if k == 0 else self.vm[r])
                ex = et.exits
                ea, d = a[ex], (b - a)[ex]
                dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
                wx = pts[:, None, 0] - ea[None, :, 0]
                wy = pts[:, None, 1] - ea[None, :, 1]
                ss = (wx * d[None, :, 0] + wy * d[None, :, 1]) / dd
                off = np.abs(wx * d[None, :, 1] - wy * d[None, :, 0]) / np.sqrt(dd)
                near = (off <= 1e-12) & (ss > 0.0) & (ss < 1.0)
                ip, ie = np.nonzero(near)
                keys = np.concatenate([2.0 * ex, 2.0 * ex + 1.0, 2.0 * ex[ie] + ss[ip, ie]])
                keys = np.unique(keys)
                keys = keys[np.concatenate([[True], np.diff(keys) > 1e-12])]
                lo, hi = keys[:-1], keys[1:]
                piece = hi <= 2.0 * np.floor(lo / 2.0) + 1.0 + 1e-12  # both ends on one edge
                jobs.append((r, k, et, lo[piece], hi[piece]))
        # all samples in one backward sum
        xs, ys, rs, ks, es = [], [], [], [], []
        for r, k, _, lo, hi in jobs:
            a, b = self.edges[r]
            e = np.floor(lo / 2.0).astype(int)
            w = hi - lo
            for f in (1.0 / 3.0, 2.0 / 3.0, 0.5):
                sv = lo - 2.0 * e + f * w
                p = a[e] + sv[:, None] * (b - a)[e]
                xs.append(p[:, 0])
                ys.append(p[:, 1])
                rs.append(np.full(e.size, r))
                ks.append(np.full(e.size, k))
                es.append(e)
        cat = np.concatenate
        acc = self._backward(cat(xs), cat(ys), cat(rs), family=cat(ks), at_edge=cat(es))
        val = acc[np.arange(acc.shape[0]), cat(ks)]
        tables = {}
        pos = 0
        for r, k, et, lo, hi in jobs:
            m = lo.size
            w1, w2, wm = (val[pos + i * m : pos + (i + 1) * m] for i in range(3))
            pos += 3 * m
            w = hi - lo
            slope = (w2 - w1) / np.where(w > 0, w / 3.0, 1.0)
            start = w1 - slope * (w / 3.0)
            err = np.abs(start + slope * (0.5 * w) - wm) - SNAP_RTOL * np.abs(slope)
            scale = max(
                float(np.max(np.abs(wm), initial=0.0)), 1e-3
            )  # O(1) in local units: noise where W vanishes
            if np.max(err, initial=0.0) > 1e-9 * scale:
                i = int(np.argmax(err))
                e = int(lo[i] // 2)
                a, b = self.edges[r]
                pa, pb = (self._to_global(p) for p in (a[e], b[e]))
                raise WeightBalanceError(
                    "internal check failed: the stress inside is not linear along the "
                    f"boundary of region {r} from ({pa[0]:.9g}, {pa[1]:.9g}) to "
                    f"({pb[0]:.9g}, {pb[1]:.9g}), between {lo[i] - 2 * e:.9g} and "
                    f"{hi[i] - 2 * e:.9g} of its length (ray family {k}; a breakpoint was "
                    f"missed, error {err[i]:.3g}); raypile refuses the result. Please report "
                    "this fabric map."
                )
            tables[r, k] = (et, lo, start, slope)
        self._fast = tables
        return tables

    def _stress_tabulated(self, px, py, region):
        """``(szz, sxz, sxx)`` at local points from the interior tables (``region >= 0``);
        points the tables cannot place (none, in exact arithmetic) are summed directly."""
        tables = self.interior_tables()
        acc = np.zeros((px.size, 2))
        lost = np.zeros(px.size, dtype=bool)
        for r in np.unique(region):
            sel = np.flatnonzero(region == r)
            for k in (0, 1):
                et, lo, start, slope = tables[r, k]
                t, e, sv = et.query(px[sel], py[sel])
                key = 2.0 * e + sv
                j = np.clip(np.searchsorted(lo, key, side="right") - 1, 0, max(lo.size - 1, 0))
                if lo.size:
                    w = start[j] + slope[j] * (key - lo[j])
                    amp = self.ap[r] if k == 0 else self.am[r]
                    acc[sel, k] = (amp * t if self.self_weight else 0.0) + w
                lost[sel] |= ~np.isfinite(t) | (lo.size == 0)
        if lost.any():
            acc[lost] = self._backward(px[lost], py[lost], region[lost])
        v0, v1 = self.vp[region], self.vm[region]
        return (
            acc[:, 0] + acc[:, 1],
            v0 * acc[:, 0] + v1 * acc[:, 1],
            v0 * v0 * acc[:, 0] + v1 * v1 * acc[:, 1],
        )

    def base_table(self):
        """Exact piecewise-linear base stress, as in :meth:`StripIntegrator.base_table`."""
        if getattr(self, "_table", None) is None:
            b = self.local_breakpoints()
            lo, hi = b[:-1], b[1:]
            w = hi - lo
            xs = np.concatenate([lo + w / 3.0, lo + 2.0 * w / 3.0, lo + 0.5 * w])
            ys = np.zeros(xs.size)
            region = self.base_region(xs)
            s = np.array(self._stress_local(xs, ys, region)).reshape(3, 3, -1)
            s1, s2, sm = s[:, 0], s[:, 1], s[:, 2]
            slope = (s2 - s1) / np.where(w > 0, w / 3.0, 1.0)
            start = s1 - slope * (w / 3.0)
            check = start + slope * (0.5 * w)
            scale = max(float(np.max(np.abs(sm), initial=0.0)), 1e-300)
            # exact up to a shift of x by SNAP_RTOL of the size: a piece beside a face
            # within rounding of parallel to a ray has a slope of 1/rounding, and its
            # values are as uncertain as the geometry (its force is not: checked)
            err = np.abs(check - sm) - SNAP_RTOL * np.abs(slope)
            if np.max(err, initial=0.0) > 1e-9 * scale:
                k = int(np.argmax(np.max(err, axis=0)))
                raise WeightBalanceError(
                    "internal check failed: the base stress is not linear between "
                    f"x = {lo[k] * self.scale + self.xc:.9g} and "
                    f"{hi[k] * self.scale + self.xc:.9g} (a breakpoint was missed); "
                    "raypile refuses the result. Please report this fabric map."
                )
            L = self.scale
            gb = L * b + self.xc
            pad = np.zeros((3, 1))
            self._table = (
                gb,
                np.hstack([pad, L * start, pad]),
                np.hstack([pad, slope, pad]),
            )
            self._x0 = np.concatenate([[0.0], gb])
            self._mid = (sm, w)
        return self._table

    def evaluate_base(self, x):
        b, start, slope = self.base_table()
        k = np.searchsorted(b, x, side="right")
        d = x - self._x0[k]
        return tuple(start[i].take(k) + slope[i].take(k) * d for i in range(3))

    def force(self):
        """``(int szz dx, int sxz dx)`` over the base, exactly (pieces' midpoints)."""
        self.base_table()
        sm, w = self._mid
        L2 = self.scale**2
        return float(np.sum(w * sm[0]) * L2), float(np.sum(w * sm[1]) * L2)


def _outgoing_pair(out_a, out_b, sa, sb):
    """The two outgoing rays at each junction, from the classification of the kernel.

    Columns 0..3 are side a's plus and minus rays, then side b's. Returns the slopes of all
    four, the columns of the (first) two outgoing ones, their slopes, and whether there
    are exactly two.
    """
    mask = np.concatenate([out_a, out_b], -1)
    slope = np.concatenate([sa, sb], -1)
    cols = np.argsort(~mask, axis=1, kind="stable")[:, :2]
    rows = np.arange(mask.shape[0])[:, None]
    v = slope[rows, cols]
    return slope, cols, v[:, 0], v[:, 1], mask.sum(-1) == 2


def balanced(fabric, what="the pile", sources=None, supports=(), friction=None):
    """A :class:`RayEngine` whose base and supports carry exactly the weight (of
    ``sources``, if given) of the fabric map, with no net horizontal force (else refuse)."""
    eng = RayEngine(fabric, sources, supports=supports, friction=friction)
    fz, fx = eng.force()
    for i in range(len(eng.supports)):
        sx, sz = eng.support_force(i)
        fz, fx = fz + sz, fx + sx
    area = float((fabric.polygon if sources is None else sources).area)
    if not (abs(fz - area) <= WEIGHT_TOL * area and abs(fx) <= WEIGHT_TOL * area):
        raise WeightBalanceError(
            f"internal check failed for {what}: the base (and supports) would carry "
            f"{fz / area:.12g} of the "
            f"weight with a net shear of {fx / area:.3g} of it (tolerance {WEIGHT_TOL:g}); "
            "raypile refuses to return this result. Please report this fabric map."
        )
    return eng
