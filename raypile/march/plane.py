"""Direct numerical solution of the 2D stress equations, without light rays.

An independent route to the stresses of :class:`~raypile.Pile`: march the
conservation laws (paper eq. (eqpde), Cartesian form)::

    d_z szz + d_x sxz = rho g chi(x, z)       (chi = 1 in the material)
    d_z sxz + d_x sxx = 0,   sxx = eta szz + mu sxz   (the medium of each band)

downwards in ``z`` with a second-order, conservative finite-volume scheme (LeVeque's
f-wave method with an MC limiter). Nothing here uses ray amplitudes or reflection and
transmission coefficients: at the centreline the scheme only enforces what conservation
requires (continuous fluxes ``sxz`` and ``sxx``), so agreement with the ray construction
checks eq. (reftrans) and the whole Green-function picture.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely

from ..core.errors import (
    InadmissibleShapeError,
    InputTypeError,
    InvalidInputError,
    SupportedRangeError,
)
from ..core.results import Force, LegacyForce
from ..core.validation import integer, real_array, real_scalar
from ..fabric.maps import FabricMap
from ..geometry.polygons import rings_of

__all__ = ["MarchResult", "march"]


def column_material(rings, xs, levels):
    """Material length below each y level on the lines ``x = xs``, shape (levels, xs)."""
    a = np.concatenate([r[:-1] for r in rings])
    b = np.concatenate([r[1:] for r in rings])
    x0, y0, x1, y1 = a[:, 0], a[:, 1], b[:, 0], b[:, 1]
    X = xs[:, None]
    cross = ((x0 <= X) & (X < x1)) | ((x1 <= X) & (X < x0))
    with np.errstate(divide="ignore", invalid="ignore"):
        yc = y0 + (X - x0) * (y1 - y0) / (x1 - x0)
    yc = np.where(cross, yc, np.inf)
    yc.sort(axis=1)
    k = int(cross.sum(axis=1).max()) if xs.size else 0
    yc = yc[:, :k]
    lo, hi = yc[:, 0::2], yc[:, 1::2]
    lo = np.where(np.isfinite(lo), lo, 0.0)
    hi = np.where(np.isfinite(hi), hi, lo)
    out = np.zeros((levels.size, xs.size))
    for i in range(lo.shape[1]):
        out += np.clip(levels[:, None] - lo[None, :, i], 0.0, (hi - lo)[None, :, i])
    return out


def _fill_void(idx):
    """Region indices with the void (``-1``) filled from the nearest cell of the same row,
    and rows that are all void from the row below them."""
    idx = idx.copy()
    nz, nx = idx.shape
    cols = np.arange(nx)
    for n in range(nz - 1, -1, -1):
        row = idx[n]
        have = row >= 0
        if not have.any():
            idx[n] = idx[n + 1] if n + 1 < nz else 0
            continue
        src = cols[have]
        k = np.clip(np.searchsorted(src, cols), 1, src.size - 1) if src.size > 1 else None
        if k is None:
            idx[n] = row[have][0]
            continue
        left, right = src[k - 1], src[k]
        near = np.where(np.abs(cols - left) <= np.abs(right - cols), left, right)
        idx[n] = np.where(have, row, row[near])
    return idx


def _courant(cfl, hi, scheme, default):
    """A Courant number in ``(0, hi]``, the range in which ``scheme`` is stable."""
    cfl = real_scalar(cfl, "cfl")
    if not 0.0 < cfl <= hi:
        raise InvalidInputError(
            f"cfl = {cfl:g} must lie in (0, {hi:g}]: {scheme} is stable only for Courant "
            f"numbers up to {hi:g} ({default:g} is the default)."
        )
    return cfl


@dataclass(frozen=True)
class MarchResult:
    """Cell averages of a finite-volume march: on the base, and at stored depth levels.

    Attributes
    ----------
    x : ndarray
        Cell centres.
    edges : ndarray
        Cell faces (``len(x) + 1``).
    szz, sxz, sxx : ndarray
        Cell-averaged base stresses (``sxx`` from the constitutive law of each cell).
    nz : int
        Number of steps in z.
    support_forces : tuple
        ``(Fx, Fz)`` absorbed by each support of the pile (in order): what flowed into
        its cells (``Fz > 0`` down).
    levels : ndarray
        Heights ``y`` (descending, from the top of the pile to the base) at which the
        interior fields are stored.
    field_szz, field_sxz : ndarray
        ``(len(levels), len(x))`` cell averages at those heights.
    law : str
        The constitutive law marched (``"linear media"`` or the closure's name).
    leaked : float
        The fraction of the vertical stress, summed over all levels, found in cells that
        hold no material at their level: stress leaving through a free surface. Numerical
        diffusion puts a little there (a fraction of about ``dx`` over the width); a face
        that cannot stand puts much more.

    Examples
    --------
    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> res = rp.march(pile, nx=64)
    >>> len(res.x), len(res.edges), res.law
    (64, 65, 'linear media')
    >>> res.field_szz.shape == (len(res.levels), len(res.x))
    True
    >>> bool(res.leaked < 1e-3)  # numerical diffusion only: the faces stand
    True
    """

    x: np.ndarray
    edges: np.ndarray
    szz: np.ndarray
    sxz: np.ndarray
    sxx: np.ndarray
    nz: int
    support_forces: tuple = ()
    levels: np.ndarray = None
    field_szz: np.ndarray = None
    field_sxz: np.ndarray = None
    law: str = "linear media"
    leaked: float = 0.0
    _sxx_at: object = field(default=None, repr=False, compare=False)

    @property
    def dx(self) -> float:
        return float(self.edges[1] - self.edges[0])

    def force(self) -> LegacyForce:
        """The force on the base cells, ``fz = int szz dx`` and ``fx = int sxz dx`` (the
        march conserves both): a :class:`~raypile.LegacyForce`, read by name (``.fz``,
        ``.fx``); its positional order is raypile 0.2's ``(Fz, Fx)`` through this release,
        with a ``DeprecationWarning``."""
        dx = self.dx
        return LegacyForce(fx=float(np.sum(self.sxz) * dx), fz=float(np.sum(self.szz) * dx))

    def base_stress(self, x):
        """Base stresses at ``x``, linear between cell centres (zero beyond the grid)."""
        from ..core.stress import Stress

        x = real_array(x, "x")
        xs = np.concatenate([[self.edges[0]], self.x, [self.edges[-1]]])

        def at(a):
            return np.interp(x, xs, np.concatenate([[0.0], a, [0.0]]), left=0.0, right=0.0)

        szz, sxz = at(self.szz), at(self.sxz)
        sxx = self._sxx_at(x, np.zeros_like(x), szz, sxz)
        return Stress(szz, sxz, sxx, method="march")

    def stress(self, x, y):
        """Stresses at points ``(x, y)``, bilinear between cell centres and stored levels
        (``sxx`` from the constitutive law at the point)."""
        from ..core.stress import Stress

        x, y = np.broadcast_arrays(real_array(x, "x"), real_array(y, "y"))
        if self.levels is None:
            raise InvalidInputError("this march stored no interior fields (keep=False).")
        lv = self.levels[::-1]  # ascending
        fz, fxz = self.field_szz[::-1], self.field_sxz[::-1]
        xs = np.concatenate([[self.edges[0]], self.x, [self.edges[-1]]])
        pad = lambda a: np.concatenate(  # noqa: E731
            [np.zeros((a.shape[0], 1)), a, np.zeros((a.shape[0], 1))], axis=1
        )
        fz, fxz = pad(fz), pad(fxz)
        i = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, xs.size - 2)
        j = np.clip(np.searchsorted(lv, y, side="right") - 1, 0, lv.size - 2)
        tx = np.clip((x - xs[i]) / (xs[i + 1] - xs[i]), 0.0, 1.0)
        ty = np.clip((y - lv[j]) / (lv[j + 1] - lv[j]), 0.0, 1.0)

        def bil(f):
            return (1 - ty) * ((1 - tx) * f[j, i] + tx * f[j, i + 1]) + ty * (
                (1 - tx) * f[j + 1, i] + tx * f[j + 1, i + 1]
            )

        szz, sxz = bil(fz), bil(fxz)
        return Stress(szz, sxz, self._sxx_at(x, y, szz, sxz), method="march")


class _MediaLaw:
    """Linear media per cell and step (a band history or a fabric map)."""

    nonlinear = False
    name = "linear media"

    def __init__(self, eta_g, mu_g, vp_g, vm_g, fabric):
        self.eta_g, self.mu_g, self.vp_g, self.vm_g = eta_g, mu_g, vp_g, vm_g
        self.fabric = fabric

    def step(self, n, szz, sxz):
        eta, mu = self.eta_g[n], self.mu_g[n]
        return eta * szz + mu * sxz, self.vm_g[n], self.vp_g[n]

    def sxx_at(self, x, y, szz, sxz):
        media = self.fabric.media
        k = self.fabric.region_at(x, np.maximum(y, 0.0))
        k = np.where(k >= 0, k, 0)
        eta = np.array([m.eta for m in media])[k]
        mu = np.array([m.mu for m in media])[k]
        return eta * szz + mu * sxz


class ClosureLaw:
    """A closure ``C(U)`` in the polar frame of a normal pile about ``apex_x``:
    ``sxx = szz C(side U)`` with ``U = sxz/szz`` and ``side = sign(x - apex_x)`` (as the
    paper writes FPA, eq. (fixedpaxz)). The waves at each cell are those of its tangent
    medium, ``mu = d sxx/d sxz`` and ``eta = C - U mu``; the flux is the closure's own."""

    nonlinear = True

    def __init__(self, closure, side, apex_x):
        self.closure = closure
        self.name = getattr(closure, "label", closure.name)
        self.side = side
        self.apex_x = apex_x
        m = closure.material
        #: the closure's own domain (IFE: |U| <= tan phi), if it has one
        self.umax = float(getattr(closure, "U_max", np.inf))
        # wave speeds are taken at most at |U| = cap, so nearly empty cells at a free
        # surface (whose U is rounding noise) keep the Courant number bounded: inside the
        # closure's own domain, or (without one) up to ten times tan phi, far beyond the
        # Coulomb limit of the horizontal plane (|U| <= tan phi)
        self.cap = (1.0 - 1e-9) * self.umax if np.isfinite(self.umax) else 10.0 * m.tan_phi
        self._wave_range()

    @staticmethod
    def reduced(szz, sxz):
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(szz > 0.0, sxz / np.where(szz > 0.0, szz, 1.0), 0.0)

    def tangent(self, U, side, clip=True):
        """Tangent medium ``(eta, mu)`` at ``U`` (clipped to the range of the waves)."""
        if clip:
            lo, hi = self.bounds
            U = np.where(side > 0, np.clip(U, lo, hi), np.clip(U, -hi, -lo))
        C = np.asarray(self.closure.C(side * U), dtype=float)
        mu = side * np.asarray(self.closure.dC(side * U), dtype=float)
        return C - U * mu, mu

    def _wave_range(self):
        """``(lo, hi)``: on the right of the centreline the closure is marched as it is for
        ``U`` in ``[lo, hi]`` (mirrored on the left): within the cap, and where its tangent
        ``eta = C - U C'`` is positive, so that the two characteristics lean to opposite
        sides (the range that holds a pile's interior; beyond it the march continues the
        closure along its tangent, which only the partly filled cells at a free surface
        need)."""
        self.bounds = (-self.cap, self.cap)
        self.eta0 = float(self.tangent(np.zeros(1), 1.0, clip=False)[0][0])
        if not self.eta0 > 0.0:
            raise InvalidInputError(
                f"{self.name}: C(0) = {self.eta0:.4g} must be positive (sxx/szz where there is "
                "no shear), or the two characteristics of an unsheared state lean the same way."
            )
        out = []
        for sgn in (-1.0, 1.0):
            Us = sgn * np.linspace(0.0, self.cap, 8001)
            eta = self.tangent(Us, 1.0, clip=False)[0]
            bad = np.flatnonzero(~(eta > 0.0))  # beyond: both characteristics lean one way
            out.append(Us[bad[0] - 1] if bad.size else Us[-1])
        self.bounds = (float(out[0]), float(out[1]))

    def speeds(self, U, side):
        eta, mu = self.tangent(U, side)
        eta = np.maximum(eta, SONIC_FLOOR * self.eta0)
        disc = mu * mu + 4.0 * eta
        sq = np.sqrt(np.maximum(disc, 0.0))
        return 0.5 * (mu - sq), 0.5 * (mu + sq), disc

    def max_speed(self):
        Us = np.linspace(self.bounds[0], self.bounds[1], 401)
        out = 0.0
        for side in (-1.0, 1.0):
            vm, vp, _ = self.speeds(Us, side)
            out = max(out, float(np.max(np.abs(vm))), float(np.max(np.abs(vp))))
        return out

    def flux(self, szz, sxz, side):
        """``sxx`` of the closure, continued linearly (along its tangent) beyond the range
        of the waves, so that the waves are exactly those of the flux marched."""
        U = self.reduced(szz, sxz)
        eta, mu = self.tangent(U, side)
        return eta * szz + mu * sxz, U

    def step(self, n, szz, sxz):
        fx, U = self.flux(szz, sxz, self.side)
        vm, vp, _ = self.speeds(U, self.side)
        return fx, vm, vp

    def face_speeds(self, szz, sxz, vm, vp):
        """Wave speeds at each face: those of the tangent medium at the face's mean state
        (an approximate Riemann solver), except across the centreline (where ``side``
        changes), where the cells' own media meet as at an interface."""
        zz = szz[:-1] + szz[1:]
        U = self.reduced(zz, sxz[:-1] + sxz[1:])
        s1, s2, _ = self.speeds(U, self.side[1:])
        iface = self.side[:-1] != self.side[1:]
        return np.where(iface, vm[:-1], s1), np.where(iface, vp[1:], s2)

    def sxx_at(self, x, y, szz, sxz):
        side = np.where(x >= self.apex_x, 1.0, -1.0)
        return self.flux(szz, sxz, side)[0]


def limiter(theta):
    """The monotonised-centred limiter."""
    return np.maximum(
        0.0, np.minimum.reduce([2.0 * theta, 0.5 * (1.0 + theta), 2.0 * np.ones_like(theta)])
    )


#: the wave speeds of a non-linear closure are those of a tangent medium whose ``eta`` is
#: at least this fraction of its value at ``U = 0``: where ``C - U C'`` vanishes (the free
#: surface of an IFE pile, a slip line) one characteristic stands still, and waves sent the
#: wrong way there grow into spikes. Only the split of each flux jump into waves is
#: affected: the scheme stays conservative for the closure's own flux
SONIC_FLOOR = 0.01

#: inside the material, a cell may pass the end of the wave range (the sonic point, where
#: ``C - U C'`` vanishes) by this fraction of it before the march refuses: the free surface
#: of an IFE pile lies at the sonic point, and at small phi the interior comes within 2%
#: of it, so the scheme's own overshoot reaches it (the closure, continued along its
#: tangent there, differs from C by less than 1e-4 of it)
SONIC_SLACK = 0.03

#: interior fields are stored at most at this many levels
_MAX_LEVELS = 1500


#: a cell's stress is significant (its U is not rounding noise) above this fraction of
#: the largest vertical stress in its level
_SIGNIFICANT = 1e-3
#: the march refuses to take more cell updates than this (about half a minute)
MAX_CELL_STEPS = 5e7
#: the base of a non-linear march must carry the weight to this fraction of it
MARCH_WEIGHT_RTOL = 1e-6
#: the closure's domain is checked in cells at least this many cells inside the material
INNER_CELLS = 3
#: leaked fractions above this many cell widths (relative to the pile's width) refuse
LEAK_CELLS = 4.0


class Checker:
    """What a non-linear march must not meet inside the material: states outside the
    closure's domain, or beyond the range of its waves (near-sonic, or not hyperbolic);
    stress leaving through a free surface. Raises naming the place."""

    def __init__(self, law, pile, xm, levels):
        self.law, self.xm, self.levels = law, xm, levels
        self.name = law.name
        self.tol = 1e-9
        self.width = float(pile.polygon.bounds[2] - pile.polygon.bounds[0])
        self.polygon = pile.polygon

    def __call__(self, n, szz, sxz, full):
        top = float(np.max(szz)) if szz.size else 0.0
        if top <= 0.0:
            return
        # cells cut by a free surface (and their neighbours) hold a little weight and the
        # shear their neighbours send them, so their U is noise: only cells INNER_CELLS or
        # more cells inside the material are checked
        inner = full.copy()
        for k in range(1, INNER_CELLS + 1):
            inner[k:] &= full[:-k]
            inner[:-k] &= full[k:]
        sig = (szz > _SIGNIFICANT * top) & inner
        if not sig.any():
            return
        U = self.law.reduced(szz, sxz)
        y = float(self.levels[n])
        umax = self.law.umax
        if np.isfinite(umax):
            bad = sig & (np.abs(U) > umax * (1.0 + self.tol))
            if bad.any():
                k = int(np.flatnonzero(bad)[np.argmax(np.abs(U[bad]))])
                raise InadmissibleShapeError(
                    f"{self.name} cannot carry this shape: at ({self.xm[k]:.4g}, {y:.4g}) the "
                    f"march reaches |U| = |sxz/szz| = {abs(U[k]):.4g}, beyond the closure's "
                    f"domain |U| <= {umax:.4g} (no stress state of the closure exists "
                    "there: the grains would slip). Make the faces above that point gentler.",
                    where=(float(self.xm[k]), y),
                )
        # beyond the range of the waves the march continues the closure along its tangent
        # (so that the waves are exact): allowed only beside a free surface
        lo, hi = self.law.bounds
        lo, hi = lo * (1.0 + SONIC_SLACK), hi * (1.0 + SONIC_SLACK)
        side = self.law.side
        bad = sig & np.where(side > 0, (U < lo) | (U > hi), (U > -lo) | (U < -hi))
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            eta, mu = self.law.tangent(U[k : k + 1], side[k : k + 1], clip=False)
            disc = float(mu[0] ** 2 + 4.0 * eta[0])
            if abs(U[k]) >= self.law.cap:
                what = (
                    f"is beyond the range |U| <= {self.law.cap:.4g} the march supports for it "
                    f"(the horizontal plane itself slips beyond |U| = tan phi = "
                    f"{self.law.closure.material.tan_phi:.4g})"
                )
            elif disc < 0:
                what = f"loses hyperbolicity (C'^2 + 4 (C - U C') = {disc:.3g} < 0)"
            else:
                what = (
                    f"has C - U C' = {float(eta[0]):.3g} <= 0: both characteristics lean the "
                    "same way, so stress cannot be marched down from the surface"
                )
            raise InadmissibleShapeError(
                f"{self.name} cannot carry this shape: at ({self.xm[k]:.4g}, {y:.4g}), "
                f"U = sxz/szz = {U[k]:.4g}, where the closure {what}. Make the faces above "
                "that point gentler.",
                where=(float(self.xm[k]), y),
            )

    def balance(self, fz, fx, weight, where, nx):
        """The base must carry the weight with no net shear: stress that flows out of the
        grid's sides (past a face that cannot stand) is lost to it."""
        if abs(fz - weight) <= MARCH_WEIGHT_RTOL * weight and abs(fx) <= MARCH_WEIGHT_RTOL * weight:
            return
        near = (
            f" (it first left the material near ({where[0]:.4g}, {where[1]:.4g}))" if where else ""
        )
        raise InadmissibleShapeError(
            f"{self.name} cannot carry this shape: the march's base misses "
            f"{1 - fz / weight:.3g} of the weight (net shear {fx / weight:.3g} of it; the "
            f"march must carry it to {MARCH_WEIGHT_RTOL:g}), so stress left the material "
            f"through a free face{near}. Either a face is steeper than the closure's "
            "characteristics and cannot stand, or the grid is too coarse for the shape "
            f"({nx} cells across: march on more, with rp.march(pile, nx=...) or "
            "pile.march_nx).",
            where=where,
        )

    def leak(self, leaked, where, dx):
        if leaked <= LEAK_CELLS * dx / self.width:
            return
        edge = None
        face = "a free surface"
        if where is not None:
            rings = rings_of(self.polygon)
            a = np.concatenate([r[:-1] for r in rings])
            b = np.concatenate([r[1:] for r in rings])
            d = b - a
            t = np.clip(
                np.sum((np.asarray(where) - a) * d, 1) / np.maximum(np.sum(d * d, 1), 1e-300),
                0.0,
                1.0,
            )
            k = int(np.argmin(np.hypot(*(a + t[:, None] * d - np.asarray(where)).T)))
            edge = (tuple(map(float, a[k])), tuple(map(float, b[k])))
            face = (
                f"the free surface from ({edge[0][0]:.4g}, {edge[0][1]:.4g}) to "
                f"({edge[1][0]:.4g}, {edge[1][1]:.4g}) (leaving near ({where[0]:.4g}, "
                f"{where[1]:.4g}))"
            )
        raise InadmissibleShapeError(
            f"{self.name} cannot carry this shape: the march sends {100 * leaked:.3g}% of "
            f"the vertical stress out of the material through {face}, so that face could "
            "not stand (a characteristic leaves through it). Make it gentler or keep the "
            "material beyond it; if the pile has parts only a few cells wide, march on more "
            "cells (rp.march(pile, nx=...) or pile.march_nx).",
            edge=edge,
            where=where,
        )


def _law_of(pile, xm, ymax, dz, nz):
    """The constitutive law of every cell: linear media (per column for a band history,
    per cell for a fabric map; void cells take their nearest material neighbour's) or a
    non-linear closure."""
    hist = pile.history
    if getattr(hist, "nonlinear", False):
        side = np.where(xm >= hist.apex_x, 1.0, -1.0)
        return ClosureLaw(hist.closure, side, hist.apex_x)
    supports = getattr(pile, "supports", ())
    bands = not isinstance(hist, FabricMap)
    media = hist.media if (bands and not supports) else pile.fabric.media
    if bands and not supports:
        idx = np.broadcast_to(hist.band(xm), (nz, xm.size))
    else:
        # cells of a support take the medium of the nearest material (in their row), so
        # the waves at a face between material and a support are the material's
        ymid = ymax - dz * (np.arange(nz) + 0.5)
        X, Y = np.meshgrid(xm, ymid)
        idx = _fill_void(pile.fabric.region_at(X, Y))
    table = np.array([(m.eta, m.mu, m.v_plus, m.v_minus) for m in media])
    eta_g, mu_g, vp_g, vm_g = (table[:, i][idx] for i in range(4))
    return _MediaLaw(eta_g, mu_g, vp_g, vm_g, pile.fabric)


def _grid(pile, nx):
    hist = pile.history
    minx, _, maxx, ymax = pile.polygon.bounds
    pad = 0.02 * (maxx - minx)
    lo, hi = minx - pad, maxx + pad
    dx = (hi - lo) / nx
    xc = None
    if getattr(hist, "nonlinear", False):
        xc = hist.apex_x
    elif not isinstance(hist, FabricMap) and hist.interfaces:
        xc = hist.interfaces[0]
    if xc is not None and lo < xc < hi:  # the centreline on a cell face
        lo = xc + np.floor((lo - xc) / dx) * dx
        nx = int(np.ceil((hi - lo) / dx))
    return lo + dx * np.arange(nx + 1), ymax


def march(pile, nx: int = 800, cfl: float = 0.9, subsamples: int = 4, *, keep=True):
    """Solve the stress equations of ``pile`` by marching in depth, without light rays.

    Works for every pile: linear media (band histories and fabric maps, with supports)
    and non-linear closures (``Pile.normal(rp.IFE(sand))``, ``rp.FPA(sand, form="abs")``,
    or a closure of your own). Each cell carries its tangent medium, so the scheme is
    conservative for the closure's own flux; it is second order where the stress is smooth.

    Parameters
    ----------
    pile : Pile
    nx : int
        Cells across the pile's footprint (the centreline is put on a cell face).
    cfl : float
        Courant number, ``dz max|v| / dx``.
    subsamples : int
        Sub-columns per cell used to integrate the weight source exactly in z.
    keep : bool
        Store the interior fields (at most 1500 levels) for :meth:`MarchResult.stress`.

    Returns
    -------
    MarchResult

    Raises
    ------
    InadmissibleShapeError
        For a non-linear closure, if the march meets a state outside the closure's domain
        (IFE beyond incipient failure), loses hyperbolicity, or sends stress out of the
        material through a free surface. The message names the place.

    Examples
    --------
    The march conserves the weight on any grid, and converges to the exact rays (here
    ``s_zz = 0.5`` under the apex of the FPA pile, smoothed by the coarse grid, and
    ``0.528312`` at ``x = 1``):

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> res = rp.march(pile, nx=200)
    >>> round(res.force().fz / pile.weight, 9)
    1.0
    >>> [round(float(v), 2) for v in res.base_stress([0.0, 1.0]).szz]
    [0.51, 0.53]
    >>> [round(float(v), 6) for v in pile.base_stress([0.0, 1.0]).szz]  # the rays
    [0.5, 0.528312]
    """
    if not (hasattr(pile, "history") and hasattr(pile, "polygon")):
        raise InputTypeError(f"march needs a raypile.Pile, got {type(pile).__name__}.")
    nx = integer(nx, "nx (cells across the pile)", 8, 200_000)
    cfl = _courant(cfl, 1.0, "the f-wave scheme", 0.9)
    subsamples = integer(subsamples, "subsamples", 1, 64)
    if not isinstance(keep, (bool, np.bool_)):
        raise InputTypeError(f"keep must be True or False, got {keep!r:.40}.")
    edges, ymax = _grid(pile, nx)
    nx = edges.size - 1
    dx = edges[1] - edges[0]
    lo = edges[0]
    xm = 0.5 * (edges[1:] + edges[:-1])
    hist = pile.history
    nonlinear = getattr(hist, "nonlinear", False)
    if nonlinear:
        vmax = ClosureLaw(hist.closure, 1.0, 0.0).max_speed()
    else:
        media = hist.media if not getattr(pile, "supports", ()) else pile.fabric.media
        vmax = max(max(abs(m.v_plus), abs(m.v_minus)) for m in media)
    steps = ymax / (cfl * dx / vmax)
    if steps * nx > MAX_CELL_STEPS:
        raise SupportedRangeError(
            f"the march would take {steps:.3g} depth steps of {nx} cells ({steps * nx:.2g} "
            f"cell updates, more than {MAX_CELL_STEPS:.0e}): its characteristics are as flat as "
            f"|dx/dz| = {vmax:.3g}, and the depth step is limited by the fastest. March on "
            "fewer cells (nx, or pile.march_nx), or use the exact rays for a linear closure."
        )
    nz = int(np.ceil(steps))
    dz = ymax / nz
    lam = dz / dx
    law = _law_of(pile, xm, ymax, dz, nz)

    sub = lo + dx * (np.arange(nx * subsamples) + 0.5) / subsamples
    levels = ymax - dz * np.arange(nz + 1)
    rings = rings_of(pile.polygon)
    below = column_material(rings, sub, levels)
    source = (below[:-1] - below[1:]).reshape(nz, nx, subsamples).mean(axis=2)  # per step
    # the material length of a column is piecewise linear in x with kinks at the outline's
    # vertices: the cells holding one are integrated on a 64 times finer sub-grid, so the
    # march carries the weight to ~1e-9 of it even for thin piles
    vx = np.concatenate([r[:, 0] for r in rings])
    kinked = np.unique(np.clip(((vx - lo) / dx).astype(int), 0, nx - 1))
    fine = 64 * subsamples
    xs = lo + dx * (kinked[:, None] + (np.arange(fine)[None, :] + 0.5) / fine)
    b = column_material(rings, xs.ravel(), levels).reshape(nz + 1, kinked.size, fine)
    source[:, kinked] = (b[:-1] - b[1:]).mean(axis=2)
    void = source <= 0.0  # cells with no material at that step
    full = source >= dz * (1.0 - 1e-9)  # cells all material at that step
    rho_g = pile.rho_g

    every = max(1, int(np.ceil(nz / _MAX_LEVELS)))
    stored = [0] + list(range(every, nz, every)) + [nz] if keep else []
    stored = sorted(set(stored))
    f_zz = np.zeros((len(stored), nx)) if keep else None
    f_xz = np.zeros((len(stored), nx)) if keep else None
    slot = {n: k for k, n in enumerate(stored)}

    szz = np.zeros(nx)
    sxz = np.zeros(nx)
    # rigid supports absorb what flows into their cells (nothing comes back out)
    bodies = [s.geometry for s in getattr(pile, "supports", ())]
    absorbed = np.zeros((len(bodies), 2))
    if bodies:
        ylev = ymax - dz * (np.arange(nz) + 0.5)
        inside = [
            shapely.intersects_xy(g, *np.meshgrid(xm, ylev)) for g in bodies
        ]  # (nz, nx) at each step
    # frictional walls: the traction on a vertical cell face between material and the wall
    # obeys |shear| = mu_w normal (the wave leaving the wall is fixed by it; first order)
    walls = [
        (i, float(s.friction))
        for i, s in enumerate(getattr(pile, "supports", ()))
        if s.friction is not None
    ]
    total = lost = 0.0
    leak_at = None
    check = Checker(law, pile, xm, levels) if nonlinear else None

    for n in range(nz):
        szz += 0.5 * source[n] * rho_g
        fz = sxz
        fx, vm, vp = law.step(n, szz, sxz)
        if check is not None:
            check(n, szz, sxz, full[n])
        # face f between cells f and f+1: the left cell's smaller speed, the right cell's
        # larger one (for linear media the two waves of the interface problem)
        if law.nonlinear:
            s1, s2 = law.face_speeds(szz, sxz, vm, vp)
        else:
            s1, s2 = vm[:-1], vp[1:]
        d1 = fz[1:] - fz[:-1]
        d2 = fx[1:] - fx[:-1]
        # dF = b1 (1, s1) + b2 (1, s2)
        with np.errstate(divide="ignore", invalid="ignore"):
            b2 = np.where(s2 != s1, (d2 - s1 * d1) / (s2 - s1), 0.0)
        b1 = d1 - b2
        wall_faces = np.zeros(nx - 1, dtype=bool)
        for i, mu_w in walls:
            cells = inside[i][n]
            right = ~cells[:-1] & cells[1:]  # material | wall
            left = cells[:-1] & ~cells[1:]  # wall | material
            f = np.flatnonzero(right)
            b1[f] = (mu_w * fx[f] - fz[f]) / (1.0 - mu_w * s1[f])
            b2[f] = 0.0
            absorbed[i] += dz * np.array([np.sum(fx[f] + b1[f] * s1[f]), np.sum(fz[f] + b1[f])])
            f = np.flatnonzero(left)
            b2[f] = (fz[f + 1] + mu_w * fx[f + 1]) / (1.0 + mu_w * s2[f])
            b1[f] = 0.0
            absorbed[i] -= dz * np.array(
                [np.sum(fx[f + 1] - b2[f] * s2[f]), np.sum(fz[f + 1] - b2[f])]
            )
            wall_faces |= right | left
        # first-order fluctuations: each f-wave goes to the side its speed points to
        dq_zz = np.zeros(nx)
        dq_xz = np.zeros(nx)
        for b, s in ((b1, s1), (b2, s2)):
            go_left = s < 0.0
            wl = np.where(go_left, b, 0.0)
            wr = b - wl
            dq_zz[:-1] -= lam * wl
            dq_xz[:-1] -= lam * wl * s
            dq_zz[1:] -= lam * wr
            dq_xz[1:] -= lam * wr * s
        # second-order corrections with limited waves (f-wave form: Z = b r, speed s);
        # the upwind face is on the side the wave comes from
        corr_zz = np.zeros(nx - 1)
        corr_xz = np.zeros(nx - 1)
        for b, s in ((b1, s1), (b2, s2)):
            up = np.zeros_like(b)
            up[:-1] = b[1:]  # for waves going left: the face to the right
            upr = np.zeros_like(b)
            upr[1:] = b[:-1]  # going right: the face to the left
            up = np.where(s < 0.0, up, upr)
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                th = np.where(b != 0, up / np.where(b != 0, b, 1.0), 0.0)
            z = limiter(th) * b
            z[wall_faces] = 0.0
            c = 0.5 * np.sign(s) * (1.0 - lam * np.abs(s)) * z
            corr_zz += c
            corr_xz += c * s
        dq_zz[:-1] -= lam * corr_zz
        dq_zz[1:] += lam * corr_zz
        dq_xz[:-1] -= lam * corr_xz
        dq_xz[1:] += lam * corr_xz
        szz += dq_zz
        sxz += dq_xz
        szz += 0.5 * source[n] * rho_g
        for i, cells in enumerate(inside if bodies else ()):
            hit = cells[n]
            if hit.any():
                absorbed[i] += (np.sum(sxz[hit]) * dx, np.sum(szz[hit]) * dx)
                szz[hit] = 0.0
                sxz[hit] = 0.0
        out = np.abs(np.where(void[n], szz, 0.0))
        total += np.sum(np.abs(szz))
        lost += np.sum(out)
        # where stress first leaves the material in earnest (a free face that cannot
        # stand), not the diffusion beside every surface
        if (
            leak_at is None
            and np.count_nonzero(~void[n]) >= 16  # not the first spread below an apex
            and np.max(out) > 0.05 * np.max(np.abs(szz))
        ):
            k = int(np.argmax(out))
            leak_at = (float(xm[k]), float(levels[n + 1]))
        if keep and (n + 1) in slot:
            f_zz[slot[n + 1]] = szz
            f_xz[slot[n + 1]] = sxz
    leaked = float(lost / total) if total > 0 else 0.0
    if check is not None:
        check.leak(leaked, leak_at, dx)
        fz = float(np.sum(szz) * dx + np.sum(absorbed[:, 1]))
        fxs = float(np.sum(sxz) * dx + np.sum(absorbed[:, 0]))
        check.balance(fz, fxs, rho_g * pile.polygon.area, leak_at, nx)
    forces = tuple(Force(float(a), float(b)) for a, b in absorbed)
    fx, _, _ = law.step(nz - 1, szz, sxz)
    return MarchResult(
        xm,
        edges,
        szz,
        sxz,
        fx,
        nz,
        forces,
        levels[stored] if keep else None,
        f_zz,
        f_xz,
        law.name,
        leaked,
        law.sxx_at,
    )
