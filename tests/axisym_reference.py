"""Independent reference solver for the stresses of a carved axisymmetric pile (linear closures).

A method of characteristics on an exact characteristic lattice. It shares no code with
``raypile.axisym`` / ``raypile.march``; from raypile it only reads the closures' ``C(U)`` and
the secondary's ``D(U, primary)`` (to get their linear coefficients).

Equations (rho g = 1, z = depth below the top of the polygon, chi = 1 in the material)::

    d_z (r a) + d_r (r b) = r chi            a = s_zz, b = s_rz
    d_z (r b) + d_r (r s_rr) = s_cc          s_rr = eta a + mu b,  s_cc - s_rr = h b

(h = 0 for D1, h = mu_tilde - mu for D3). Divided by r::

    q_z + A q_r = (chi - b/r, h b/r),   q = (a, b),   A = [[0, 1], [eta, mu]]

The eigenvalues v+ > 0 > v- of A solve v^2 - mu v - eta = 0. With the left eigenvectors
l+- = (-v-+, 1) the variables w+- = b - v-+ a obey, along the straight lines dr/dz = v+-,

    dw+-/dz = -v-+ chi + (v-+ + h) b/r.

Lattice. With a depth step dz, the lines r - v+ z = -m v+ dz and r - v- z = n |v-| dz
(m, n integers) cross at r = (n - m) dr, z = m dz + (n - m) tau, where
dr = v+ |v-| dz / (v+ - v-) and tau = |v-| dz / (v+ - v-). So the nodes lie in columns
r_k = k dr (k = n - m >= 0, the axis is column 0) with nodes at z = m dz + k tau in column k.
A w+ characteristic runs from node (k-1, m) to (k, m) and a w- one from (k+1, m-1) to (k, m);
both are lattice segments, so the transport is exact. Along each segment:

* the weight term ``int chi dz`` is integrated EXACTLY (the segment is clipped against the
  polygon's edges);
* the geometric term ``b/r`` by the trapezoidal rule (implicit at the new node: a scalar
  linear equation per node).

Axis (column 0): ``b = 0``, so ``a = -w-/v+`` and the outgoing ``w+ = -v- a`` (reflection by
symmetry). ``b/r`` on the axis (its limit ``d_r b``) is extrapolated linearly along the
incoming w- characteristic from columns 1 and 2 (the lattice nodes (1, m-1), (2, m-2) lie on
it).

Free surfaces: the material is marched together with the void above and beside it (chi = 0
there, zero stress from the top). For an admissible shape (no characteristic leaves the
material through a free face) that gives exactly zero stress above the free surfaces and
the traction-free data on them. The base: the material is continued below y = 0 (the
footprint extruded downwards; causality keeps that from affecting y >= 0) and each column
is interpolated (cubic Lagrange) to y = 0.

The scheme is second order for smooth solutions (trapezoid on b/r); see
/work/notes/axisym_reference.md for the measured convergence.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely


# ---------------------------------------------------------------------------- geometry
def _edges(geom):
    """All ring edges (p, q) of a Polygon / MultiPolygon, as two (m, 2) arrays."""
    P, Q = [], []
    for part in shapely.get_parts(geom):
        for ring in [part.exterior, *part.interiors]:
            c = np.asarray(ring.coords)
            P.append(c[:-1])
            Q.append(c[1:])
    return np.concatenate(P), np.concatenate(Q)


def inside_fraction(geom, r0, y0, r1, y1):
    """Fraction of each segment (r0, y0)-(r1, y1) that lies inside ``geom`` (exact up to
    rounding): crossings with every edge, then an inside test at each piece's midpoint."""
    r0, y0, r1, y1 = (np.asarray(t, dtype=float).ravel() for t in (r0, y0, r1, y1))
    P, Q = _edges(geom)
    dx, dy = r1 - r0, y1 - y0
    ts = []
    for (px, py), (qx, qy) in zip(P, Q):
        ex, ey = qx - px, qy - py
        den = dx * ey - dy * ex
        with np.errstate(divide="ignore", invalid="ignore"):
            t = ((px - r0) * ey - (py - y0) * ex) / den
            s = ((px - r0) * dy - (py - y0) * dx) / den
        ok = (np.abs(den) > 1e-300) & (t > 0) & (t < 1) & (s >= 0) & (s <= 1)
        ts.append(np.where(ok, t, np.nan))
    T = np.stack(ts, axis=1) if ts else np.zeros((r0.size, 0))
    crossed = np.any(np.isfinite(T), axis=1)
    frac = np.zeros(r0.size)
    # segments with no crossing are wholly inside or outside: test the midpoint
    nc = ~crossed
    frac[nc] = shapely.contains_xy(geom, r0[nc] + 0.5 * dx[nc], y0[nc] + 0.5 * dy[nc])
    idx = np.nonzero(crossed)[0]
    if idx.size:
        Tc = np.sort(np.where(np.isfinite(T[idx]), T[idx], 2.0), axis=1)
        one = np.ones((idx.size, 1))
        Tc = np.concatenate([0.0 * one, np.minimum(Tc, 1.0), one], 1)
        lo, hi = Tc[:, :-1], Tc[:, 1:]
        mid = 0.5 * (lo + hi)
        xm = r0[idx, None] + mid * dx[idx, None]
        ym = y0[idx, None] + mid * dy[idx, None]
        ins = shapely.contains_xy(geom, xm.ravel(), ym.ravel()).reshape(xm.shape)
        frac[idx] = np.sum(np.where(ins, hi - lo, 0.0), axis=1)
    return frac


def _extended(polygon, below):
    """The polygon with its footprint extruded down to y = -below (causality: nothing
    below y = 0 affects y >= 0; this only lets each column be interpolated at y = 0)."""
    base = polygon.intersection(shapely.box(-1.0, -1e-12, polygon.bounds[2] + 1.0, 1e-12))
    feet = []
    for g in shapely.get_parts(base):
        x0, _, x1, _ = g.bounds
        if x1 > x0:
            feet.append(shapely.box(x0, -below, x1, 0.0))
    return shapely.union_all([polygon, *feet]), feet


def footprint_ends(polygon):
    """The r-intervals of the footprint on y = 0."""
    seg = polygon.intersection(shapely.LineString([(0.0, 0.0), (10 * polygon.bounds[2] + 10, 0.0)]))
    out = []
    for g in shapely.get_parts(seg):
        if g.is_empty:
            continue
        x = shapely.get_coordinates(g)[:, 0]
        if x.max() > x.min():
            out.append((float(x.min()), float(x.max())))
    return sorted(out)


# ---------------------------------------------------------------------------- closures
def linear_coefficients(closure, secondary):
    """``(eta, mu, h)`` of a linear primary closure and secondary: s_rr = eta a + mu b,
    s_cc - s_rr = h b. Read from ``C`` and ``D`` (and checked to be linear)."""
    U = np.array([-0.3, 0.0, 0.2, 0.5])
    C = np.asarray(closure.C(U), dtype=float)
    D = np.asarray(secondary.D(U, closure), dtype=float)
    eta = float(closure.C(0.0))
    mu = float((C[3] - C[1]) / 0.5)
    h = float((D[3] - C[3]) / 0.5 - (D[1] - C[1]) / 0.5)
    if not (np.allclose(C, eta + mu * U, atol=1e-12) and np.allclose(D - C, h * U, atol=1e-12)):
        raise ValueError("the reference solver needs a linear (OSL) primary with D1 or D3")
    return eta, mu, h


AXIS_W = 1.0
AXIS = "euler"


# ---------------------------------------------------------------------------- solution
@dataclass
class Reference:
    """Lattice solution. ``r`` (columns), ``zc`` (column offsets), ``dz``; ``a``, ``b`` on
    the lattice ``[k, i]`` at ``z = (i + m0[k]) dz + k tau``; ``top`` = polygon's y-max."""

    r: np.ndarray
    z: np.ndarray  # (K+1, L+1) depths of the nodes
    a: np.ndarray
    b: np.ndarray
    top: float
    dr: float
    dz: float
    base_szz: np.ndarray  # at the columns r, y = 0 (0 off the footprint)
    base_srz: np.ndarray
    feet: list
    polygon: object
    seconds: float = 0.0

    def base(self, r):
        """``s_zz`` on the base at radii ``r``: linear between columns, zero at the feet
        and off the footprint."""
        r = np.asarray(r, dtype=float)
        nodes, vals = self._base_nodes()
        out = np.interp(r, nodes, vals, left=vals[0], right=0.0)
        on = np.zeros(r.shape, bool)
        for x0, x1 in self.feet:
            on |= (r >= x0) & (r <= x1)
        return np.where(on, out, 0.0)

    def _base_nodes(self):
        on = np.zeros(self.r.size, bool)
        for x0, x1 in self.feet:
            on |= (self.r >= x0 - 1e-12) & (self.r <= x1 + 1e-12)
        ends = [x for f in self.feet for x in f if x > 1e-12]
        nodes = np.concatenate([self.r[on], ends])
        vals = np.concatenate([self.base_szz[on], np.zeros(len(ends))])
        o = np.argsort(nodes, kind="stable")
        return nodes[o], vals[o]

    def base_force(self):
        """``2 pi int r s_zz dr`` of the piecewise-linear base stress (exact for it)."""
        x, f = self._base_nodes()
        x0, x1, f0, f1 = x[:-1], x[1:], f[:-1], f[1:]
        h = x1 - x0
        seg = h * (x0 * (2 * f0 + f1) + x1 * (f0 + 2 * f1)) / 6.0
        # a gap in the footprint (two feet): no stress between them
        gap = np.zeros(h.size, bool)
        for (_, e0), (s1, _) in zip(self.feet[:-1], self.feet[1:]):
            gap |= (x0 >= e0 - 1e-12) & (x1 <= s1 + 1e-12)
        return float(2.0 * math.pi * np.sum(np.where(gap, 0.0, seg)))

    def at(self, r, y):
        """``(s_zz, s_rz)`` at points (r, y): linear in z within the two nearest columns,
        then linear in r (zero outside the material)."""
        r, y = np.broadcast_arrays(np.asarray(r, float), np.asarray(y, float))
        z = self.top - y
        k = np.clip((r / self.dr).astype(int), 0, self.r.size - 2)
        t = r / self.dr - k
        out = []
        for f in (self.a, self.b):
            vals = []
            for kk in (k, k + 1):
                z0 = self.z[kk, 0]
                fi = (z - z0) / self.dz
                i = np.clip(fi.astype(int), 0, self.z.shape[1] - 2)
                s = fi - i
                vals.append((1 - s) * f[kk, i] + s * f[kk, i + 1])
            out.append((1 - t) * vals[0] + t * vals[1])
        inside = shapely.contains_xy(self.polygon, r, y) | shapely.intersects_xy(self.polygon, r, y)
        return np.where(inside, out[0], 0.0), np.where(inside, out[1], 0.0)


def solve(polygon, closure, secondary, n: int = 800, *, eta_mu_h=None) -> Reference:
    """Solve the linear axisymmetric equations in the solid of revolution of ``polygon``.

    Parameters
    ----------
    polygon : shapely (Multi)Polygon in (r, y), base on y = 0
    closure : an OSL-type raypile closure (C linear in U)
    secondary : a raypile secondary (D1 or D3)
    n : int
        Lattice columns across the polygon's largest radius.
    """
    import time

    t0 = time.perf_counter()
    if eta_mu_h is None:
        eta, mu, h = linear_coefficients(closure, secondary)
    else:
        eta, mu, h = eta_mu_h
    disc = math.sqrt(mu * mu + 4 * eta)
    vp, vm = 0.5 * (mu + disc), 0.5 * (mu - disc)
    D = vp - vm
    rmax = polygon.bounds[2]
    top = polygon.bounds[3]
    dr = rmax / n
    dz = dr * D / (vp * -vm)
    tau = -vm * dz / D  # z-offset per column; the w+ segment's depth
    sig = vp * dz / D  # the w- segment's depth
    K = n + 3
    L = int(math.ceil((top + 3.0 * dz) / dz)) + 2
    k = np.arange(K + 1)
    m0 = np.floor(-k * tau / dz).astype(int) - 1  # first node of each column above the top
    i = np.arange(L + 1)
    Z = (m0[:, None] + i[None, :]) * dz + k[:, None] * tau  # (K+1, L+1)
    R = np.broadcast_to(k[:, None] * dr, Z.shape)
    ext, _ = _extended(polygon, 4.0 * dz)
    shapely.prepare(ext)
    # exact int chi dz along the w+ segment ending at each node (from (k-1, m)) and the w-
    # one (from (k+1, m-1)); the start points are (r - dr, z - tau) and (r + dr, z - sig)
    Yn = top - Z
    Xp = np.zeros(Z.shape)
    Xm = np.zeros(Z.shape)
    live = Z > -max(tau, sig)  # nodes above that see only void
    rr, yy = R[live], Yn[live]
    Xp[live] = tau * inside_fraction(ext, rr - dr, yy + tau, rr, yy)
    Xm[live] = sig * inside_fraction(ext, rr + dr, yy + sig, rr, yy)
    Xp[0, :] = 0.0  # no w+ segment ends on the axis (reflection instead)
    # int chi dz along the axis from the axis node above (just off the axis edge)
    eps = 1e-9 * dr
    Xa = dz * inside_fraction(ext, np.full(L + 1, eps), Yn[0] + dz, np.full(L + 1, eps), Yn[0])

    a = np.zeros(Z.shape)
    b = np.zeros(Z.shape)
    br = np.zeros(Z.shape)  # b / r (on the axis: its limit)
    wp = np.zeros(Z.shape)
    wm = np.zeros(Z.shape)
    # node (k, m) has index i = m - m0[k]; d = 2 m + k
    mm = m0[:, None] + i[None, :]
    dgrid = 2 * mm + k[:, None]
    dmin, dmax = int(dgrid.min()), int(dgrid.max())
    # per column: index of node (k-1, m) and (k+1, m-1) for node (k, m)
    ip = np.full(Z.shape, -1)
    im = np.full(Z.shape, -1)
    ip[1:] = mm[1:] - m0[:-1, None]
    im[:-1] = mm[:-1] - 1 - m0[1:, None]
    ip[(ip < 0) | (ip > L)] = -1
    im[(im < 0) | (im > L)] = -1
    rk = k * dr
    cp = 0.5 * tau * (vm + h)  # trapezoid weights of b/r on each segment
    cm = 0.5 * sig * (vp + h)
    # the diagonal d holds the nodes with k = d - 2 m: for each d, the columns of its parity
    order = {}
    flat_d = dgrid.ravel()
    srt = np.argsort(flat_d, kind="stable")
    bounds = np.searchsorted(flat_d[srt], np.arange(dmin, dmax + 2))
    for d in range(dmin, dmax + 1):
        sel = srt[bounds[d - dmin] : bounds[d - dmin + 1]]
        if sel.size == 0:
            continue
        kk, ii = np.divmod(sel, L + 1)
        order[d] = (kk, ii)
    for d in range(dmin, dmax + 1):
        if d not in order:
            continue
        kk, ii = order[d]
        # incoming w- from (k+1, m-1)
        jm = im[kk, ii]
        okm = jm >= 0
        wm_o = np.where(okm, wm[np.minimum(kk + 1, K), np.maximum(jm, 0)], 0.0)
        brm_o = np.where(okm, br[np.minimum(kk + 1, K), np.maximum(jm, 0)], 0.0)
        Pm = wm_o - vp * Xm[kk, ii] + cm * brm_o
        ax = kk == 0
        nax = ~ax
        # interior nodes: incoming w+ from (k-1, m)
        k1, i1 = kk[nax], ii[nax]
        jp = ip[k1, i1]
        okp = jp >= 0
        wp_o = np.where(okp, wp[k1 - 1, np.maximum(jp, 0)], 0.0)
        brp_o = np.where(okp, br[k1 - 1, np.maximum(jp, 0)], 0.0)
        Pp = wp_o - vm * Xp[k1, i1] + cp * brp_o
        Pmn = Pm[nax]
        r1 = rk[k1]
        gp, gm = cp / r1, cm / r1
        # w+ = Pp + gp b, w- = Pm + gm b, b = (vp w+ - vm w-)/D
        bn = (vp * Pp - vm * Pmn) / (D - vp * gp + vm * gm)
        wpn = Pp + gp * bn
        wmn = Pmn + gm * bn
        an = (wpn - wmn) / D
        a[k1, i1], b[k1, i1], br[k1, i1] = an, bn, bn / r1
        wp[k1, i1], wm[k1, i1] = wpn, wmn
        if np.any(ax):
            i0 = ii[ax]
            Pma = Pm[ax]
            if AXIS == "euler":
                # the axis: b = 0, a = -w-/v+, and the limit f = b/r = d_r b obeys the axis
                # equation d_z a = chi - 2 f, here by backward Euler from the axis node
                # above (int chi dz exact): one linear equation for f with the incoming w-
                prev = np.maximum(i0 - 1, 0)
                a_o = np.where(i0 >= 1, a[0, prev], 0.0)
                f0 = (Xa[i0] + a_o + Pma / vp) / (2.0 * dz - cm / vp)
            else:
                # f from the incoming w- line's node at column 1, (1, m-1)
                j1 = im[0, i0]
                f0 = np.where(j1 >= 0, br[1, np.maximum(j1, 0)], 0.0) * AXIS_W
            wmn = Pma + cm * f0
            an = -wmn / vp
            a[0, i0], b[0, i0], br[0, i0] = an, 0.0, f0
            wm[0, i0], wp[0, i0] = wmn, -vm * an
    # base: cubic Lagrange in z per column at z = top
    zb = top
    j = np.floor((zb - Z[:, 0]) / dz).astype(int)  # Z[k, j] <= zb < Z[k, j+1]
    j = np.clip(j, 1, L - 2)
    s = (zb - Z[k, j]) / dz
    wts = [
        -(s) * (s - 1) * (s - 2) / 6,
        (s + 1) * (s - 1) * (s - 2) / 2,
        -(s + 1) * s * (s - 2) / 2,
        (s + 1) * s * (s - 1) / 6,
    ]
    base_a = sum(w * a[k, j + o] for w, o in zip(wts, (-1, 0, 1, 2)))
    base_b = sum(w * b[k, j + o] for w, o in zip(wts, (-1, 0, 1, 2)))
    feet = footprint_ends(polygon)
    on = np.zeros(K + 1, bool)
    for x0, x1 in feet:
        on |= (rk >= x0 - 1e-12) & (rk <= x1 + 1e-12)
    base_a = np.where(on, base_a, 0.0)
    base_b = np.where(on, base_b, 0.0)
    return Reference(
        rk, Z, a, b, top, dr, dz, base_a, base_b, feet, polygon, time.perf_counter() - t0
    )


def l1_difference(ref: Reference, szz_other):
    """``sum |other - ref| r dr / sum |ref| r dr`` on the reference's columns (``szz_other``:
    a callable of r or values at ``ref.r``)."""
    vals = szz_other(ref.r) if callable(szz_other) else np.asarray(szz_other)
    w = ref.r
    return float(np.sum(np.abs(vals - ref.base_szz) * w) / np.sum(np.abs(ref.base_szz) * w))


def volume(polygon):
    """Pappus: 2 pi area centroid_r."""
    return 2.0 * math.pi * polygon.area * polygon.centroid.x
