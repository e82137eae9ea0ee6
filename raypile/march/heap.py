"""Depth march of the 3D stress equations of a heap, without light rays.

Unknowns ``u = (s, tau_x, tau_y) = (szz, sxz, syz)`` on a plan grid of square cells,
marched down in depth ``zeta`` from the top of the heap to its base::

    d_zeta s + d_x tau_x + d_y tau_y = rho g chi        (chi = 1 in the material)
    d_zeta tau_a + d_b sigma_ab = 0,   sigma_h = Medium3D closure with the cell's n

Fields are extended by zero above the free surface: with the weight added only where there
is material, conservation alone makes the surface traction free (the jump conditions of
the conservation laws across ``zeta = H - h(x, y)`` are ``sigma . N = 0``).

The scheme is LeVeque's wave-propagation method in f-wave form for variable
coefficients, dimensionally split (x then y, y then x on alternate steps): at each cell
face the flux jump ``F(u_R; n_R) - F(u_L; n_L)`` is split into the left cell's leftward
wave, the right cell's rightward wave and the middle wave of the side it travels to, so
that at a jump of ``n`` (a ridge line, an interface between pours) the scheme solves the
interface problem of the two media; second-order corrections with the MC limiter make it
second order where the field is smooth and limit it near ridge lines and apexes. The
scheme is conservative: the base and the supports carry the discrete weight (the weight
added, cell by cell, with the surface sub-sampled in each cell) to rounding.

The clawpack layout is followed: the Riemann solver (:class:`FaceWaves`) is separate from
the stepper (:func:`march_heap`), with the coefficients in per-cell arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import InvalidInputError, SupportedRangeError
from ..core.results import Force3D
from ..core.validation import real_scalar

__all__ = ["HeapGrid", "HeapDomain", "HeapMarchResult", "march_heap", "FaceWaves", "depth_levels"]

#: the march refuses to take more cell updates than this (about a minute on one core)
MAX_CELL_STEPS = 1.5e9
#: cells around the material swept at each level (the stencil reaches two per step)
MARGIN = 4
#: stress found in the two outermost rows of cells (relative to the largest) that refuses:
#: the grid's padding was too small to hold what the heap spreads
EDGE_TOL = 1e-6


def limiter(theta):
    """The monotonised-centred limiter."""
    return np.maximum(0.0, np.minimum(np.minimum(2.0 * theta, 0.5 * (1.0 + theta)), 2.0))


@dataclass(frozen=True)
class HeapGrid:
    """A plan grid of square cells: ``x`` and ``y`` cell faces (``len = cells + 1``)."""

    xe: np.ndarray
    ye: np.ndarray

    @property
    def dx(self) -> float:
        return float(self.xe[1] - self.xe[0])

    @property
    def x(self):
        return 0.5 * (self.xe[1:] + self.xe[:-1])

    @property
    def y(self):
        return 0.5 * (self.ye[1:] + self.ye[:-1])

    @property
    def shape(self):
        return self.ye.size - 1, self.xe.size - 1

    @classmethod
    def around(cls, bounds, cells, align=None, pad_cells=12):
        """A grid over ``bounds = (xmin, ymin, xmax, ymax)`` with ``cells`` cells across
        its shorter side, padded by ``pad_cells`` cells and 2%, with ``align`` (a point)
        on a cell corner."""
        x0, y0, x1, y1 = bounds
        w, h = x1 - x0, y1 - y0
        dx = min(w, h) / cells
        pad = 0.02 * max(w, h) + pad_cells * dx
        return cls.placed((x0 - pad, y0 - pad), (x1 + pad, y1 + pad), dx, align)

    @classmethod
    def placed(cls, lo, hi, dx, align=None) -> HeapGrid:
        """Square cells of width ``dx`` from the corner ``lo`` over ``hi`` (points), an
        even number each way (so that the grid twice as coarse covers the same plan). With
        ``align`` (a point) the first corner moves down by less than two cells so that
        ``align`` is a corner of this grid and of the coarse one: a ridge line through it
        along x or y then runs on the cell faces of both (docs/heaps.rst, "Ridge lines and
        the line of shear"). A corner already placed stays bit for bit."""
        lo = np.asarray(lo, dtype=float)
        hi = np.asarray(hi, dtype=float)
        if align is not None:
            a = np.asarray(align, dtype=float)
            k = (lo - a) / dx
            whole = np.abs(k - np.rint(k)) <= 1e-9
            k = np.where(whole, np.rint(k), np.floor(k))
            even = 2.0 * np.floor(k / 2.0)
            lo = np.where(whole & (even == k), lo, a + even * dx)
        n = np.ceil((hi - lo) / dx * (1.0 - 1e-12)).astype(int)
        n += n % 2
        return cls(lo[0] + dx * np.arange(n[0] + 1), lo[1] + dx * np.arange(n[1] + 1))

    def coarsened(self) -> HeapGrid:
        """The grid with cells twice as wide (same corner; an odd count gains a cell)."""
        xe, ye = self.xe, self.ye
        dx = self.dx
        if (xe.size - 1) % 2:
            xe = np.append(xe, xe[-1] + dx)
        if (ye.size - 1) % 2:
            ye = np.append(ye, ye[-1] + dx)
        return HeapGrid(xe[::2], ye[::2])


class HeapDomain:
    """What the march needs of a heap, level by level: the weight added in each cell, the
    pour whose fabric each cell holds, the cells inside each support.

    Parameters
    ----------
    history : PourHistory
    medium : Medium3D
    grid : HeapGrid
    supports : sequence of (xmin, ymin, zmin, xmax, ymax, zmax)
    subsamples : int
        Sub-columns per cell side over which the surface is sampled (midpoint rule) for
        the weight.
    """

    def __init__(self, history, medium, grid, supports=(), subsamples=4, load=None):
        self.history, self.medium, self.grid = history, medium, grid
        self.supports = tuple(tuple(map(float, b)) for b in supports)
        ny, nx = grid.shape
        dx = grid.dx
        X, Y = np.meshgrid(grid.x, grid.y)
        self.X, self.Y = X, Y
        self.surfaces = history.surfaces(X, Y)
        self.surface = self.surfaces[-1]
        self.npours = len(history.pours)
        self.fill = history.fill_owner(X, Y, self.surfaces)
        self.n = history.directions(X, Y)  # (pours, 2, ny, nx)
        # the surface at s x s sub-columns of every cell
        s = int(subsamples)
        off = (np.arange(s) + 0.5) / s - 0.5
        XS = X[:, :, None, None] + dx * off[None, None, None, :]
        YS = Y[:, :, None, None] + dx * off[None, None, :, None]
        XS, YS = np.broadcast_arrays(XS, YS)
        hs = history.surface(XS, YS).reshape(ny, nx, s * s)
        self.hsub = hs
        self.hmax = hs.max(axis=2)
        self.hmin = hs.min(axis=2)
        self.hmean = hs.mean(axis=2)
        # fraction of each cell's sub-columns inside each support's plan box
        self.box_frac = []
        self.box_foot = []
        self.box_cells = []
        for b in self.supports:
            # half-open, so that boxes that touch share no sub-column
            insub = (XS >= b[0]) & (XS < b[3]) & (YS >= b[1]) & (YS < b[4])
            self.box_frac.append(insub.reshape(ny, nx, s * s))
            self.box_foot.append(np.flatnonzero(insub.reshape(ny, nx, s * s).any(axis=2).ravel()))
            self.box_cells.append((X >= b[0]) & (X < b[3]) & (Y >= b[1]) & (Y < b[4]))
        #: the exact fraction of each cell's plan area inside each support's box (a box is
        #: marched on the cells whose centres it holds; its load is taken by area)
        self.box_cover = []
        for b in self.supports:
            ox = np.clip(np.minimum(grid.xe[1:], b[3]) - np.maximum(grid.xe[:-1], b[0]), 0, None)
            oy = np.clip(np.minimum(grid.ye[1:], b[4]) - np.maximum(grid.ye[:-1], b[1]), 0, None)
            self.box_cover.append(np.minimum(oy[:, None] * ox[None, :] / (dx * dx), 1.0))
        for k, cells in enumerate(self.box_cells):
            if not cells.any():
                # a box thinner than a cell that holds no cell centre is marched in the
                # cells it covers most (else it would carry nothing)
                c = self.box_cover[k]
                if c.max() > 0.0:
                    self.box_cells[k] = c >= c.max() * (1.0 - 1e-9)
        self.box_moves = [self._moves(k) for k in range(len(self.supports))]
        self.top = max(float(self.hmax.max()), 0.0)
        #: the pressure on the top of a layer, averaged over each cell's sub-columns
        self.load = None
        if load is not None:
            p = np.asarray(load(XS, YS), dtype=float)
            self.load = np.broadcast_to(p, XS.shape).reshape(ny, nx, s * s).mean(axis=2)

    def _moves(self, k):
        """``(cells, to, share)``: the flat indices of the cells the march counts in support
        ``k`` that its box covers only in part, of their four neighbours (``(4, n)``: left,
        right, below, above; -1 where that neighbour is off the grid or counted in a
        support too) and the share of the cell's part beside the box beyond each of those
        edges (by area: the strips beyond the box's edges). What lies in such a cell beside
        the box (its load at the box's top, the weight beside it) is moved there, to pass
        down beside the box."""
        g, b = self.grid, self.supports[k]
        ny, nx = g.shape
        counted = np.zeros((ny, nx), dtype=bool)
        for cells in self.box_cells:
            counted |= cells
        part = self.box_cells[k] & (self.box_cover[k] < 1.0)
        jj, ii = np.nonzero(part)
        out = np.stack(
            [
                np.clip(b[0] - g.xe[ii], 0.0, None),  # beyond the left edge: to (j, i - 1)
                np.clip(g.xe[ii + 1] - b[3], 0.0, None),  # right: (j, i + 1)
                np.clip(b[1] - g.ye[jj], 0.0, None),  # below: (j - 1, i)
                np.clip(g.ye[jj + 1] - b[4], 0.0, None),  # above: (j + 1, i)
            ]
        )
        total = out.sum(axis=0)
        share = np.divide(out, total, out=np.zeros_like(out), where=total > 0)
        tj = jj[None] + np.array([0, 0, -1, 1])[:, None]
        ti = ii[None] + np.array([-1, 1, 0, 0])[:, None]
        ok = (tj >= 0) & (tj < ny) & (ti >= 0) & (ti < nx)
        ok[ok] &= ~counted[tj[ok], ti[ok]]
        to = np.where(ok, np.clip(tj, 0, ny - 1) * nx + np.clip(ti, 0, nx - 1), -1)
        return jj * nx + ii, to, share

    def move_beside(self, a, k):
        """Move what the cells of :attr:`box_moves` of support ``k`` hold in ``a`` (one
        field, (ny, nx)) to their neighbours beside the box, by the shares of the strips
        beyond its edges; return what has nowhere to go (neighbours off the grid or counted
        in a support), which the support takes."""
        cells, to, share = self.box_moves[k]
        if cells.size == 0:
            return 0.0
        flat = a.reshape(-1)
        v = flat[cells].copy()
        flat[cells] = 0.0
        part = share * v[None]
        free = to >= 0
        np.add.at(flat, to[free], part[free])
        # (a cell with no strip beyond an edge, by rounding: the support takes it whole)
        return float(part[~free].sum() + np.sum(v - part.sum(axis=0)))

    #: cells whose centres lie within this many cell widths of a source's vertex (a cone's
    #: apex, a ridge's end or bend) take the local Lax-Friedrichs flux at their faces: with
    #: kappa != 0 shear gathers there, and where the field around the vertex is not
    #: symmetric the waves' split of it grew into a grid-scale oscillation with tension
    #: (a cone with a tunnel beside it: min szz / max -0.17 and -0.38 on cells of 1/64 and
    #: 1/80; now compressive, max 0.599-0.600 as without the tunnel)
    VERTEX_CELLS = 1.0

    #: and so do those within this many cell widths of a ridge segment whose line does not
    #: run on cell faces (oblique, or along an axis but between faces)
    LINE_CELLS = 1.0

    def diffused_cells(self):
        """The cells whose faces take the local Lax-Friedrichs flux: within
        :attr:`VERTEX_CELLS` cell widths of a vertex of a pour's source, or within
        :attr:`LINE_CELLS` of a ridge segment off the cell faces (:func:`on_faces`); None if
        the closure has no cross coupling (nothing gathers there)."""
        if not self.medium.cross_coupled:
            return None
        r = self.VERTEX_CELLS
        g, dx = self.grid, self.grid.dx
        near = np.zeros(g.shape, dtype=bool)
        for p in self.history.pours:
            source = getattr(p, "source", None)
            if source is None:
                continue
            v = np.asarray(source.vertices, dtype=float)
            for vx, vy in v:
                near |= np.hypot(self.X - vx, self.Y - vy) <= r * dx
            for (x0, y0), (x1, y1) in zip(v[:-1], v[1:]):
                if not self.LINE_CELLS or on_faces(g, x0, y0, x1, y1):
                    continue
                ex, ey = x1 - x0, y1 - y0
                t = np.clip(((self.X - x0) * ex + (self.Y - y0) * ey) / (ex * ex + ey * ey), 0, 1)
                d = np.hypot(self.X - x0 - t * ex, self.Y - y0 - t * ey)
                near |= d <= self.LINE_CELLS * dx
        return near

    def material_below(self, z):
        """Material per unit plan area of each cell between the base and height ``z``."""
        # columns entirely below z hold their whole height, those entirely above hold z;
        # only the cells the level cuts are summed over their sub-columns
        v = np.where(self.hmax <= z, self.hmean, z)
        cut = np.flatnonzero(((self.hmin < z) & (self.hmax > z)).ravel())
        if cut.size:
            v.ravel()[cut] = np.minimum(self.hsub.reshape(-1, self.hsub.shape[2])[cut], z).mean(1)
        for b, frac, cells in zip(self.supports, self.box_frac, self.box_foot):
            lo, hi = b[2], b[5]
            if z <= lo:
                continue
            hs = self.hsub.reshape(-1, self.hsub.shape[2])[cells]
            inside = np.clip(np.minimum(hs, min(z, hi)) - lo, 0.0, None)
            v.ravel()[cells] -= np.where(frac.reshape(-1, frac.shape[2])[cells], inside, 0.0).mean(
                1
            )
        return v

    def weight_per_area(self):
        """Material per unit plan area of each cell (the column integral)."""
        return self.material_below(self.top + 1.0)

    def owner(self, z):
        """The pour whose fabric each cell holds at height ``z`` (the column's top pour
        where there is no material)."""
        if self.npours == 1:
            return np.zeros(self.grid.shape, dtype=np.int32)
        own = self.history.owner(self.X, self.Y, z, self.surfaces)
        return np.where(own >= 0, own, self.fill).astype(np.int32)

    def absorbing(self, z):
        """For each support, the cells inside it at height ``z``."""
        return [
            cells & (b[2] <= z) & (z <= b[5]) for b, cells in zip(self.supports, self.box_cells)
        ]


class FaceWaves:
    """The Riemann solver of one direction: per cell the flux matrix and its
    characteristic speeds and directions (for the cell's pour), per face the split of a
    flux jump into waves.

    At a face, the left cell's leftward wave, the right cell's rightward wave and a middle
    wave form the basis ``M`` in which the flux jump is ``M beta`` (LeVeque's f-waves for
    variable coefficients). The middle wave is the mean of the two cells' (its speed the
    mean of theirs), so that a face between mirror-image media (a ridge line, the axis
    of a cone) is treated symmetrically. Everything that does not depend on the state is
    computed once per pour configuration: the inverse of ``M``, the part of each wave
    that goes left, the second-order coefficients, and the geometric factor of the
    limiter's ratio of a wave to its upwind neighbour (LeVeque's ``theta = Z_up . Z /
    Z . Z``).
    """

    def __init__(self, medium, n, axis):
        self.axis = axis  # 2: x (the last axis of (3, ny, nx)), 1: y
        Ax, Ay = medium.jacobians(n[:, 0], n[:, 1])  # (pours, ny, nx, 3, 3)
        A = Ax if axis == 2 else Ay
        lam, R = np.linalg.eig(A)
        lam, R = lam.real, R.real
        order = np.argsort(lam, axis=-1)
        lam = np.take_along_axis(lam, order, -1)
        R = np.take_along_axis(R, order[..., None, :], -1)
        self.A_p = np.ascontiguousarray(np.moveaxis(A, (-2, -1), (1, 2)))  # (P, 3, 3, ny, nx)
        self.lam_p = np.ascontiguousarray(np.moveaxis(lam, -1, 1))  # (P, wave, ny, nx)
        self.R_p = np.ascontiguousarray(np.moveaxis(R, (-2, -1), (1, 2)))  # (P, comp, wave, ..)
        self.max_speed = float(np.max(np.abs(lam)))
        self.owner = None
        self.ratio = None
        #: faces (bool, the layout of the faces along this axis) where the march takes the
        #: local Lax-Friedrichs flux instead of the waves, or None
        self.diffuse = None

    def _sl(self, a, lo, hi):
        # the direction is the last axis (x) or the one before it (y) of any array
        idx = [slice(None)] * a.ndim
        idx[a.ndim - 1 if self.axis == 2 else a.ndim - 2] = slice(lo, hi)
        return a[tuple(idx)]

    def set_owner(self, owner, ratio):
        """Gather the cells' coefficients for the pours in ``owner`` ((ny, nx) ints) and
        rebuild the faces (for depth steps of ``ratio = dzeta / dx``).

        When only the owner of some cells changed (the seam between two pours moving as
        the march goes down), only the faces beside those cells are rebuilt, and the
        limiter's factor of their neighbours: the per-face arithmetic is the same, so the
        result is bit-identical to a full rebuild."""
        if self.owner is not None and ratio == self.ratio:
            changed = owner != self.owner
            if not changed.any():
                return
            if self.A_p.shape[0] > 1 and changed.sum() < 0.25 * changed.size:
                self._update(owner, changed)
                return
        if self.A_p.shape[0] == 1:
            self.A, lam, R = self.A_p[0], self.lam_p[0], self.R_p[0]
        else:
            jj, ii = np.indices(owner.shape)
            self.A = np.moveaxis(self.A_p[owner, :, :, jj, ii], (0, 1), (-2, -1))
            lam = np.moveaxis(self.lam_p[owner, :, jj, ii], -1, 0)
            R = np.moveaxis(self.R_p[owner, :, :, jj, ii], (-2, -1), (0, 1))
        self.owner, self.ratio = owner.copy(), ratio
        lamL, lamR = self._sl(lam, None, -1), self._sl(lam, 1, None)
        RL, RR = self._sl(R, None, -1), self._sl(R, 1, None)
        AL, AR = self._sl(self.A, None, -1), self._sl(self.A, 1, None)
        M, s, Minv, LM, C = self._faces(lamL, lamR, RL, RR, AL, AR, ratio)
        self.M, self.s = M, s
        self.Minv = np.ascontiguousarray(Minv)
        self.LM = np.ascontiguousarray(LM)
        self.C = np.ascontiguousarray(C)
        # limiter: theta_p = G_p beta_p(upwind face) / beta_p, G_p = M_up . M / M . M
        MM = np.sum(M * M, axis=0)
        up = np.zeros_like(M)
        self._sl(up, 1, None)[...] = self._sl(M, None, -1)  # the face to the left
        down = np.zeros_like(M)
        self._sl(down, None, -1)[...] = self._sl(M, 1, None)
        self.rightward = s > 0.0
        Mup = np.where(self.rightward[None], up, down)
        self.G = np.sum(Mup * M, axis=0) / MM

    def _faces(self, lamL, lamR, RL, RR, AL, AR, ratio):
        """``(M, s, Minv, LM, C)`` of faces between cells ``L`` and ``R`` (arrays with the
        faces on their trailing axes, any layout: the arithmetic is per face)."""
        # the middle wave: the mean of the two cells' (their vectors aligned)
        sgn = np.where(np.sum(RL[:, 1] * RR[:, 1], axis=0) < 0.0, -1.0, 1.0)
        mid = 0.5 * (RL[:, 1] + sgn * RR[:, 1])
        mid /= np.sqrt(np.sum(mid * mid, axis=0))
        mean = 0.5 * (lamL[1] + lamR[1])
        # a standing wave where the two cells' middle speeds cancel (up to rounding): the
        # face between mirror-image cells stays a mirror
        mean = np.where(np.abs(mean) <= 1e-12 * self.max_speed, 0.0, mean)
        s = np.stack([lamL[0], mean, lamR[2]])
        M = np.stack([RL[:, 0], mid, RR[:, 2]], axis=1)  # M[comp, wave, ...]
        M, s = self._mend(M, s, AL, AR, RL, RR, lamL, lamR)
        if not (np.all(s[0] < 0.0) and np.all(s[2] > 0.0)):
            raise InvalidInputError(
                "a cell's characteristic speeds all lean one way: the medium cannot be marched."
            )
        if np.any(np.abs(ratio * s) > 1.0 + 1e-12):
            raise InvalidInputError("the depth step exceeds the Courant limit of a face.")
        Mf = np.moveaxis(M, (0, 1), (-2, -1))
        Minv = np.moveaxis(np.linalg.inv(Mf), (-2, -1), (0, 1))
        # the part of each wave that goes to the face's left cell (half of a standing one)
        wl = np.where(s < 0.0, 1.0, np.where(s > 0.0, 0.0, 0.5))
        LM = M * wl[None]
        C = M * (0.5 * np.sign(s) * (1.0 - ratio * np.abs(s)))[None]
        return M, s, Minv, LM, C

    def _update(self, owner, changed):
        """Rebuild the faces beside the cells whose owner changed (see :meth:`set_owner`)."""
        ny, nx = owner.shape
        cj, ci = np.nonzero(changed)
        k = owner[cj, ci]
        self.A[:, :, cj, ci] = np.moveaxis(self.A_p[k, :, :, cj, ci], 0, -1)
        self.owner[cj, ci] = k
        # the faces with a changed cell on either side: (j, i) joins cell (j, i) to the next
        if self.axis == 2:
            face = changed[:, :-1] | changed[:, 1:]
            dj, di = 0, 1
        else:
            face = changed[:-1, :] | changed[1:, :]
            dj, di = 1, 0
        fj, fi = np.nonzero(face)
        kl, kr = owner[fj, fi], owner[fj + dj, fi + di]
        lamL = np.moveaxis(self.lam_p[kl, :, fj, fi], 0, -1)
        lamR = np.moveaxis(self.lam_p[kr, :, fj + dj, fi + di], 0, -1)
        RL = np.moveaxis(self.R_p[kl, :, :, fj, fi], 0, -1)
        RR = np.moveaxis(self.R_p[kr, :, :, fj + dj, fi + di], 0, -1)
        AL = np.moveaxis(self.A_p[kl, :, :, fj, fi], 0, -1)
        AR = np.moveaxis(self.A_p[kr, :, :, fj + dj, fi + di], 0, -1)
        M, s, Minv, LM, C = self._faces(lamL, lamR, RL, RR, AL, AR, self.ratio)
        self.M[:, :, fj, fi] = M
        self.s[:, fj, fi] = s
        self.Minv[:, :, fj, fi] = Minv
        self.LM[:, :, fj, fi] = LM
        self.C[:, :, fj, fi] = C
        self.rightward[:, fj, fi] = s > 0.0
        # the limiter's factor reads the neighbouring faces' M: the changed faces and the
        # faces either side of them along the sweep
        near = face.copy()
        if self.axis == 2:
            near[:, 1:] |= face[:, :-1]
            near[:, :-1] |= face[:, 1:]
        else:
            near[1:, :] |= face[:-1, :]
            near[:-1, :] |= face[1:, :]
        gj, gi = np.nonzero(near)
        nf = face.shape[1] if self.axis == 2 else face.shape[0]
        pos = gi if self.axis == 2 else gj
        Mg = self.M[:, :, gj, gi]
        up = np.zeros_like(Mg)  # M of the face before (zero at the first face)
        has = pos > 0
        up[:, :, has] = self.M[:, :, gj[has] - dj, gi[has] - di]
        down = np.zeros_like(Mg)  # M of the face after (zero at the last face)
        has = pos < nf - 1
        down[:, :, has] = self.M[:, :, gj[has] + dj, gi[has] + di]
        MM = np.sum(Mg * Mg, axis=0)
        Mup = np.where(self.rightward[None, :, gj, gi], up, down)
        self.G[:, gj, gi] = np.sum(Mup * Mg, axis=0) / MM

    @staticmethod
    def _conditioning(M):
        """``|det M|`` over the product of its columns' lengths (1: orthogonal, 0: singular)."""
        Mf = np.moveaxis(M, (0, 1), (-2, -1))
        return np.abs(np.linalg.det(Mf)) / np.prod(np.sqrt(np.sum(M * M, axis=0)), axis=0)

    def _mend(self, M, s, AL, AR, RL, RR, lamL, lamR):
        """Where the mean middle wave makes the basis nearly singular (a face across which
        ``n`` turns over, e.g. an oblique ridge line: the mean of the two middle waves can
        be a combination of the outer ones), take the middle wave of the mean medium
        ``(A_L + A_R) / 2``, or else the left or right cell's, whichever is best
        conditioned."""
        q = self._conditioning(M)
        bad = q < 0.1  # below this the waves' strengths amplify noise (measured: unstable)
        if not bad.any():
            return M, s
        idx = np.nonzero(bad)

        def cols(a):  # the bad faces first
            return np.moveaxis(a[(Ellipsis,) + idx], -1, 0)

        Ab = 0.5 * (cols(AL) + cols(AR))  # (k, 3, 3)
        lam, vec = np.linalg.eig(Ab)
        order = np.argsort(lam.real, axis=-1)
        lam = np.take_along_axis(lam.real, order, -1)
        vec = np.take_along_axis(vec.real, order[:, None, :], -1)
        trials = [
            (vec[:, :, 1], lam[:, 1]),
            (cols(RL[:, 1]), cols(lamL[1])),
            (cols(RR[:, 1]), cols(lamR[1])),
        ]
        outer_l, outer_r = cols(RL[:, 0]), cols(RR[:, 2])
        best_q = np.full(idx[0].size, -1.0)
        best_v = np.zeros((idx[0].size, 3))
        best_s = np.zeros(idx[0].size)
        for v, sp in trials:
            Mk = np.stack([outer_l, v, outer_r], axis=-1)  # (k, comp, wave)
            qk = np.abs(np.linalg.det(Mk)) / np.prod(np.linalg.norm(Mk, axis=1), axis=-1)
            take = qk > best_q
            best_q = np.where(take, qk, best_q)
            best_v = np.where(take[:, None], v, best_v)
            best_s = np.where(take, sp, best_s)
        if not np.all(best_q > 1e-8):
            raise InvalidInputError(
                "the characteristic directions of two neighbouring cells are nearly parallel: "
                "the medium is too close to losing hyperbolicity for the march."
            )
        M = M.copy()
        s = s.copy()
        for c in range(3):
            M[(c, 1) + idx] = best_v[:, c]
        s[(1,) + idx] = np.where(np.abs(best_s) <= 1e-12 * self.max_speed, 0.0, best_s)
        return M, s

    def sweep(self, u, ratio, box):
        """One split step ``d_zeta u + d_axis F = 0`` of ``ratio = dzeta / dx`` (in place) on
        the cells ``box`` (a pair of slices); the box's sides are closed (no flux), so the
        box conserves what it holds."""
        sl = self._sl
        ub = u[(slice(None),) + box]
        A = self.A[(slice(None), slice(None)) + box]
        # F_0 is the shear along the sweep: row 0 of A is a unit vector
        first = 1 if self.axis == 2 else 2
        F = [ub[first], None, None]
        for a in (1, 2):
            F[a] = A[a, 0] * ub[0] + A[a, 1] * ub[1] + A[a, 2] * ub[2]
        dF = [sl(f, 1, None) - sl(f, None, -1) for f in F]
        j, i = box
        fbox = (
            (j, slice(i.start, i.stop - 1)) if self.axis == 2 else (slice(j.start, j.stop - 1), i)
        )
        pre = (slice(None), slice(None)) + fbox
        Mi, LM, C = self.Minv[pre], self.LM[pre], self.C[pre]
        G = self.G[(slice(None),) + fbox]
        rightward = self.rightward[1][fbox]
        beta = [Mi[p, 0] * dF[0] + Mi[p, 1] * dF[1] + Mi[p, 2] * dF[2] for p in range(3)]
        phib = []
        for p in range(3):
            b = beta[p]
            up = np.zeros_like(b)
            if p == 0:  # leftward: the face to the right is upwind
                sl(up, None, -1)[...] = sl(b, 1, None)
            elif p == 2:  # rightward: the face to the left
                sl(up, 1, None)[...] = sl(b, None, -1)
            else:
                down = np.zeros_like(b)
                sl(down, None, -1)[...] = sl(b, 1, None)
                sl(up, 1, None)[...] = sl(b, None, -1)
                up = np.where(rightward, up, down)
            up *= G[p]
            th = np.divide(up, b, out=np.zeros_like(b), where=b != 0.0)
            t2 = 0.5 * th
            t2 += 0.5
            th *= 2.0
            np.minimum(th, t2, out=th)
            np.minimum(th, 2.0, out=th)
            np.maximum(th, 0.0, out=th)
            th *= b
            phib.append(th)
        diffuse = None
        if self.diffuse is not None:
            diffuse = np.nonzero(self.diffuse[fbox])
            if diffuse[0].size == 0:
                diffuse = None
            else:  # the cell right of each face
                right = (
                    (diffuse[0], diffuse[1] + 1) if self.axis == 2 else (diffuse[0] + 1, diffuse[1])
                )
        for a in range(3):
            L = LM[a, 0] * beta[0]
            L += LM[a, 1] * beta[1]
            L += LM[a, 2] * beta[2]
            K = C[a, 0] * phib[0]
            K += C[a, 1] * phib[1]
            K += C[a, 2] * phib[2]
            L *= ratio
            K *= ratio
            L += K
            if diffuse is not None:
                # the local Lax-Friedrichs (Rusanov) flux at these faces: the left cell's
                # fluctuation is dF / 2 - a du / 2
                du = ub[a][right] - ub[a][diffuse]
                L[diffuse] = ratio * (0.5 * dF[a][diffuse] - 0.5 * self.max_speed * du)
            sl(ub[a], None, -1)[...] -= L  # left cell: its waves and the correction
            dF[a] *= ratio
            dF[a] -= L
            sl(ub[a], 1, None)[...] -= dF[a]  # right cell: the rest, and the correction back


@dataclass(frozen=True)
class HeapMarchResult:
    """Cell averages of a heap's march on its base.

    Attributes
    ----------
    grid : HeapGrid
    szz, sxz, syz : ndarray, shape (ny, nx)
        Base stresses per cell (``rho g`` times length).
    weight : float
        The discrete weight: ``rho g`` times the material the march added (what the base
        and the supports carry, to rounding).
    support_forces : tuple of Force3D
        What each support absorbed: the stress that flowed into its cells.
    nz : int
        Depth steps.
    leaked : float
        Fraction of the vertical stress (summed over all levels) found in cells with no
        material at their level: numerical diffusion beside the free surface (a fraction
        of about a cell over the heap's width), or a face that cannot stand.
    probes : ndarray or None
        ``(3, k)``: ``(szz, sxz, syz)`` at the probe points, if asked for.
    """

    grid: HeapGrid
    szz: np.ndarray
    sxz: np.ndarray
    syz: np.ndarray
    weight: float
    support_forces: tuple = ()
    nz: int = 0
    leaked: float = 0.0
    probes: np.ndarray | None = None
    leak_at: tuple | None = field(default=None, repr=False)

    def base_force(self) -> Force3D:
        """``(fx, fy, fz)`` on the base: the sums of the base stresses times the cell area."""
        a = self.grid.dx**2
        return Force3D(
            float(np.sum(self.sxz) * a), float(np.sum(self.syz) * a), float(np.sum(self.szz) * a)
        )

    def interpolate(self, X, Y):
        """Base ``(szz, sxz, syz)`` at points ``(X, Y)``, bilinear between cell centres."""
        return bilinear(self.grid, np.stack([self.szz, self.sxz, self.syz]), X, Y)


def bilinear(grid, fields, X, Y):
    """Bilinear interpolation of ``fields`` (``(k, ny, nx)`` cell averages) at ``(X, Y)``
    (zero beyond the outermost centres)."""
    xc, yc = grid.x, grid.y
    pad = np.pad(fields, ((0, 0), (1, 1), (1, 1)))
    xs = np.concatenate([[xc[0] - grid.dx], xc, [xc[-1] + grid.dx]])
    ys = np.concatenate([[yc[0] - grid.dx], yc, [yc[-1] + grid.dx]])
    i = np.clip(np.searchsorted(xs, X, side="right") - 1, 0, xs.size - 2)
    j = np.clip(np.searchsorted(ys, Y, side="right") - 1, 0, ys.size - 2)
    tx = np.clip((X - xs[i]) / grid.dx, 0.0, 1.0)
    ty = np.clip((Y - ys[j]) / grid.dx, 0.0, 1.0)
    return (1 - ty) * ((1 - tx) * pad[:, j, i] + tx * pad[:, j, i + 1]) + ty * (
        (1 - tx) * pad[:, j + 1, i] + tx * pad[:, j + 1, i + 1]
    )


def on_faces(grid, x0, y0, x1, y1, tol=1e-9) -> bool:
    """Whether the segment from ``(x0, y0)`` to ``(x1, y1)`` runs along x or y on a line of
    cell faces of ``grid``."""
    dx = grid.dx
    length = math.hypot(x1 - x0, y1 - y0)
    if abs(y1 - y0) <= tol * length:
        k = (y0 - grid.ye[0]) / dx
        return abs(k - round(k)) <= tol * max(1.0, abs(k))
    if abs(x1 - x0) <= tol * length:
        k = (x0 - grid.xe[0]) / dx
        return abs(k - round(k)) <= tol * max(1.0, abs(k))
    return False


def depth_levels(top, steps, supports=()):
    """The heights the march steps through and each step's ``dzeta``: ``steps`` equal
    steps from ``top`` down to 0, with the tops and bottoms of the ``supports`` (boxes
    ``(xmin, ymin, zmin, xmax, ymax, zmax)``) inserted as levels, so that every step lies
    wholly inside or wholly outside each support's height range. A support's level within
    ``1e-9`` of a step of an existing level is that level.

    Returns ``(levels, depths, dzeta)``: ``levels[0] = top > ... > levels[-1] = 0``, the
    depths ``top - levels`` (``k top / steps`` at the equal steps' levels) and the
    thickness of each step (exactly ``top / steps`` for a step no level splits)."""
    dz = top / steps
    levels = [top - k * dz for k in range(steps)] + [0.0]
    depths = [k * dz for k in range(steps + 1)]
    thick = [dz] * steps
    tol = 1e-9 * dz
    for z in sorted({float(v) for b in supports for v in (b[2], b[5])}, reverse=True):
        if not tol < z < top - tol:
            continue
        k = int(np.argmin(np.abs(np.asarray(levels) - z)))
        if abs(levels[k] - z) <= tol:
            continue
        k = int(np.searchsorted(-np.asarray(levels), -z))  # levels[k - 1] > z > levels[k]
        levels.insert(k, z)
        depths.insert(k, top - z)
        thick[k - 1 : k] = [levels[k - 1] - z, z - levels[k + 1]]
    return np.asarray(levels), np.asarray(depths), np.asarray(thick)


def enter(u, domain, entering, absorbed):
    """The load on the tops of the supports ``entering`` (indices) at the first step inside
    their height range, taken by area: each takes the fraction of every cell's content that
    its box covers (:attr:`HeapDomain.box_cover`). The rest of a cell that the march counts
    in a support (its centre inside) but that the box covers only in part is moved to its
    neighbour beyond the box's nearest edge (:meth:`HeapDomain.move_beside`), to pass down
    beside the box; cells whose centres lie outside keep their rest. Conservative, and for
    a box whose edges lie on cell faces the plain emptying of its cells."""
    total = np.zeros(u.shape[1:])
    for k in entering:
        total += domain.box_cover[k]
    touched = total > 0.0
    if not touched.any():
        return
    u0 = u[:, touched]
    for k in entering:
        c = domain.box_cover[k][touched]
        absorbed[k] += ((c * u0[1]).sum(), (c * u0[2]).sum(), (c * u0[0]).sum())
    u[:, touched] = u0 * (1.0 - total[touched])
    for k in entering:
        for a, comp in ((1, 0), (2, 1), (0, 2)):
            absorbed[k][comp] += domain.move_beside(u[a], k)


def absorb(u, hits, absorbed):
    """Move the content of the cells ``hits[i]`` (one mask per support) into
    ``absorbed[i]`` as ``(sxz, syz, szz)`` sums, leaving them empty."""
    for i, hit in enumerate(hits):
        if hit.any():
            absorbed[i] += (u[1][hit].sum(), u[2][hit].sum(), u[0][hit].sum())
            u[:, hit] = 0.0


def march_heap(
    domain: HeapDomain,
    *,
    rho_g: float = 1.0,
    cfl: float = 0.9,
    load=None,
    probes=None,
    progress=None,
) -> HeapMarchResult:
    """March a heap's stresses from its top to its base.

    Parameters
    ----------
    domain : HeapDomain
    rho_g : float
        Unit weight of the grains.
    cfl : float
        Courant number of each split step, in ``(0, 1]``.
    load : ndarray, optional
        ``(ny, nx)`` pressure on the top surface ``z = domain.top`` (a flat-topped layer):
        the march starts from ``s = load``.
    probes : tuple of arrays ``(x, y, z)``, optional
        Points at which to record ``(szz, sxz, syz)`` on the way down (linear in depth
        between levels, bilinear in plan).
    progress : callable, optional
        Called as ``progress(step, steps)`` after each depth step.

    Returns
    -------
    HeapMarchResult
    """
    cfl = real_scalar(cfl, "cfl")
    if not 0.0 < cfl <= 1.0:
        raise InvalidInputError(f"cfl = {cfl:g} must lie in (0, 1] (0.9 is the default).")
    grid = domain.grid
    ny, nx = grid.shape
    dx = grid.dx
    waves = [FaceWaves(domain.medium, domain.n, 2), FaceWaves(domain.medium, domain.n, 1)]
    near = domain.diffused_cells()
    if near is not None and near.any():
        waves[0].diffuse = near[:, :-1] | near[:, 1:]
        waves[1].diffuse = near[:-1, :] | near[1:, :]
    vmax = max(w.max_speed for w in waves)
    top = domain.top
    if top <= 0.0:
        raise InvalidInputError("the heap holds no material on this grid.")
    nz = max(2, int(math.ceil(top / (cfl * dx / vmax))))
    if nz * nx * ny > MAX_CELL_STEPS:
        raise SupportedRangeError(
            f"the march would take {nz} depth steps of {nx} x {ny} cells ({nz * nx * ny:.2g} "
            f"cell updates, more than {MAX_CELL_STEPS:.0e}). March on fewer cells."
        )
    levels, depths, thick = depth_levels(top, nz, domain.supports)
    nz = thick.size
    u = np.zeros((3, ny, nx))
    if load is None:
        load = domain.load
    if load is not None:
        u[0] = np.asarray(load, float)
    below = domain.material_below(top)  # material below the current level
    rowtop = domain.hmax.max(axis=1)
    coltop = domain.hmax.max(axis=0)
    for b in domain.supports:  # the supports' cells belong to the box too
        rows = (domain.grid.y >= b[1]) & (domain.grid.y <= b[4])
        cols = (domain.grid.x >= b[0]) & (domain.grid.x <= b[3])
        rowtop = np.where(rows, np.maximum(rowtop, b[5]), rowtop)
        coltop = np.where(cols, np.maximum(coltop, b[5]), coltop)
    if load is not None:
        rowtop[:] = coltop[:] = np.inf
    j0 = i0 = None
    absorbed = np.zeros((len(domain.supports), 3))
    entered = [False] * len(domain.supports)
    total = lost = 0.0
    leak_at = None
    worst_leak = 0.0
    if probes is not None:
        px, py, pz = (np.asarray(a, float).ravel() for a in probes)
        pzeta = top - pz
        out = np.zeros((3, px.size))
        prev = u.copy()
    for n in range(nz):
        z_hi, z_lo = float(levels[n]), float(levels[n + 1])
        ratio = float(thick[n]) / dx
        now = domain.material_below(z_lo)
        mat = below - now  # material in the slab (geometry: also for a weightless layer)
        src = rho_g * mat
        below = now
        # the cells that hold material (or a support) at this level, and a margin: the
        # region only grows with depth (columns), and outside it everything is zero
        rows = np.flatnonzero(rowtop > z_lo)
        cols = np.flatnonzero(coltop > z_lo)
        if rows.size:
            a0, a1 = max(rows[0] - MARGIN, 0), min(rows[-1] + MARGIN + 1, ny)
            b0, b1 = max(cols[0] - MARGIN, 0), min(cols[-1] + MARGIN + 1, nx)
            if j0 is None:
                j0, j1, i0, i1 = a0, a1, b0, b1
            j0, j1, i0, i1 = min(j0, a0), max(j1, a1), min(i0, b0), max(i1, b1)
        box = (slice(j0, j1), slice(i0, i1))
        hits = domain.absorbing(0.5 * (z_lo + z_hi))
        # a support's cells are empty for the whole of each step inside its height range
        # (the levels meet its top and bottom): what arrived at its top is absorbed before
        # the step (by area at its first step), what flows in through its sides after it
        entering = [k for k, hit in enumerate(hits) if not entered[k] and hit.any()]
        if entering:
            enter(u, domain, entering, absorbed)
            for k in entering:
                entered[k] = True
        absorb(u, hits, absorbed)
        for k, hit in enumerate(hits):
            if hit.any() and domain.box_moves[k][0].size:
                # the weight beside the box in its counted partial cells falls beside it
                absorbed[k][2] += domain.move_beside(src, k)
        u[0] += 0.5 * src
        own = domain.owner(0.5 * (z_lo + z_hi))
        order = waves if n % 2 == 0 else waves[::-1]
        for w in order:
            w.set_owner(own, ratio)
            w.sweep(u, ratio, box)
        u[0] += 0.5 * src
        absorb(u, hits, absorbed)
        void = mat <= 0.0
        for hit in hits:
            void &= ~hit
        a = np.abs(u[0])
        out_s = np.where(void, a, 0.0)
        total += a.sum()
        lost += out_s.sum()
        # where the most stress is found outside the material (relative to its level),
        # once the material is more than a few cells wide (not the spread below an apex)
        if (~void).sum() > 256:
            worst = out_s.max() / max(a.max(), 1e-300)
            if worst > worst_leak:
                worst_leak = worst
                k = np.unravel_index(np.argmax(out_s), out_s.shape)
                leak_at = (float(grid.x[k[1]]), float(grid.y[k[0]]), float(z_lo))
        if probes is not None:
            z0, z1 = depths[n], depths[n + 1]
            sel = np.flatnonzero((pzeta >= z0) & (pzeta <= z1))
            if sel.size:
                t = (pzeta[sel] - z0) / (z1 - z0)
                a0 = bilinear(grid, prev, px[sel], py[sel])
                a1 = bilinear(grid, u, px[sel], py[sel])
                out[:, sel] = (1 - t) * a0 + t * a1
            prev = u.copy()
        if progress is not None:
            progress(n + 1, nz)
    edge = max(
        np.abs(u[:, :2]).max(),
        np.abs(u[:, -2:]).max(),
        np.abs(u[:, :, :2]).max(),
        np.abs(u[:, :, -2:]).max(),
    )
    if edge > EDGE_TOL * max(np.abs(u).max(), 1e-300):
        raise SupportedRangeError(
            "stress reached the edge of the march's grid: the padding is too small for "
            "this heap (a face that cannot stand sends stress out of the material). "
            "Make the faces gentler, or give the heap more room."
        )
    weight = rho_g * float(np.sum(domain.weight_per_area())) * dx * dx
    forces = tuple(Force3D(*(float(v) * dx * dx for v in f)) for f in absorbed)
    return HeapMarchResult(
        grid,
        u[0].copy(),
        u[1].copy(),
        u[2].copy(),
        weight,
        forces,
        nz,
        float(lost / total) if total > 0 else 0.0,
        out if probes is not None else None,
        leak_at,
    )
