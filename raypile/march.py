"""Direct numerical solution of the 2D stress equations, without light rays.

An independent route to the stresses of :class:`~raypile.pile.Pile`: march the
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

from dataclasses import dataclass

import numpy as np
import shapely

from ._validate import integer, real_scalar
from .closure import Closure
from .errors import InputTypeError, InvalidInputError
from .fabric import FabricMap
from .secondary import as_secondary
from .strips import rings_of

__all__ = ["MarchResult", "march", "ConeMarchResult", "march_cone"]


@dataclass(frozen=True)
class MarchResult:
    """Cell averages on the base after a finite-volume march.

    Attributes
    ----------
    x : ndarray
        Cell centres.
    edges : ndarray
        Cell faces (``len(x) + 1``).
    szz, sxz, sxx : ndarray
        Cell-averaged base stresses (``sxx`` from the medium of each cell).
    nz : int
        Number of steps in z.
    support_forces : tuple
        ``(Fx, Fz)`` absorbed by each support of the pile (in order): what flowed into
        its cells (``Fz > 0`` down).
    """

    x: np.ndarray
    edges: np.ndarray
    szz: np.ndarray
    sxz: np.ndarray
    sxx: np.ndarray
    nz: int
    support_forces: tuple = ()


def _column_material(rings, xs, levels):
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


def march(pile, nx: int = 800, cfl: float = 0.9, subsamples: int = 4) -> MarchResult:
    """Solve the stress equations of ``pile`` by marching in depth; return base stresses.

    Parameters
    ----------
    pile : Pile
    nx : int
        Cells across the pile's footprint (the interface is put on a cell face).
    cfl : float
        Courant number, ``dz max|v| / dx``.
    subsamples : int
        Sub-columns per cell used to integrate the weight source exactly in z.
    """
    if not (hasattr(pile, "history") and hasattr(pile, "polygon")):
        raise InputTypeError(f"march needs a raypile.Pile, got {type(pile).__name__}.")
    nx = integer(nx, "nx (cells across the pile)", 8, 200_000)
    cfl = _courant(cfl, 1.0, "the f-wave scheme", 0.9)
    subsamples = integer(subsamples, "subsamples", 1, 64)
    hist = pile.history
    minx, _, maxx, ymax = pile.polygon.bounds
    pad = 0.02 * (maxx - minx)
    lo, hi = minx - pad, maxx + pad
    dx = (hi - lo) / nx
    bands = not isinstance(hist, FabricMap)
    if bands and hist.interfaces:
        xc = hist.interfaces[0]
        lo = xc + np.floor((lo - xc) / dx) * dx
        nx = int(np.ceil((hi - lo) / dx))
    edges = lo + dx * np.arange(nx + 1)
    xm = 0.5 * (edges[1:] + edges[:-1])
    supports = getattr(pile, "supports", ())
    media = hist.media if not supports else pile.fabric.media
    vmax = max(max(abs(m.v_plus), abs(m.v_minus)) for m in media)
    steps = ymax / (cfl * dx / vmax)
    if steps * nx > 2e9:
        raise InvalidInputError(
            f"the march would take {steps:.3g} depth steps of {nx} cells; raise cfl "
            f"(now {cfl:g}) or lower nx."
        )
    nz = int(np.ceil(steps))
    dz = ymax / nz
    lam = dz / dx
    # the medium of every cell: per column for a band history, per cell (mid-step) for a
    # fabric map; cells in the void take the medium of their nearest material neighbour
    if bands and not supports:
        idx = np.broadcast_to(hist.band(xm), (nz, nx))
    else:
        # cells of a support take the medium of the nearest material (in their row), so
        # the waves at a face between material and a support are the material's
        ymid = ymax - dz * (np.arange(nz) + 0.5)
        X, Y = np.meshgrid(xm, ymid)
        idx = _fill_void(pile.fabric.region_at(X, Y))
    table = np.array([(m.eta, m.mu, m.v_plus, m.v_minus) for m in media])
    eta_g, mu_g, vp_g, vm_g = (table[:, i][idx] for i in range(4))

    sub = lo + dx * (np.arange(nx * subsamples) + 0.5) / subsamples
    levels = ymax - dz * np.arange(nz + 1)
    below = _column_material(rings_of(pile.polygon), sub, levels)
    source = (below[:-1] - below[1:]).reshape(nz, nx, subsamples).mean(axis=2)  # per step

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

    def limiter(theta):
        return np.maximum(
            0.0, np.minimum.reduce([2.0 * theta, 0.5 * (1.0 + theta), 2.0 * np.ones_like(theta)])
        )

    for n in range(nz):
        eta, mu = eta_g[n], mu_g[n]
        # face f between cells f and f+1 (interior faces only; the ends stay empty):
        # left-going speed of the left cell, right-going speed of the right cell
        vl, vr = vm_g[n, :-1], vp_g[n, 1:]
        szz += 0.5 * source[n] * pile.rho_g
        fz = sxz
        fx = eta * szz + mu * sxz
        d1 = fz[1:] - fz[:-1]
        d2 = fx[1:] - fx[:-1]
        # dF = b1 (1, vl) + b2 (1, vr)
        b2 = (d2 - vl * d1) / (vr - vl)
        b1 = d1 - b2
        wall_faces = np.zeros(nx - 1, dtype=bool)
        for i, mu_w in walls:
            cells = inside[i][n]
            right = ~cells[:-1] & cells[1:]  # material | wall
            left = cells[:-1] & ~cells[1:]  # wall | material
            f = np.flatnonzero(right)
            b1[f] = (mu_w * fx[f] - fz[f]) / (1.0 - mu_w * vl[f])
            b2[f] = 0.0
            absorbed[i] += dz * np.array([np.sum(fx[f] + b1[f] * vl[f]), np.sum(fz[f] + b1[f])])
            f = np.flatnonzero(left)
            b2[f] = (fz[f + 1] + mu_w * fx[f + 1]) / (1.0 + mu_w * vr[f])
            b1[f] = 0.0
            absorbed[i] -= dz * np.array(
                [np.sum(fx[f + 1] - b2[f] * vr[f]), np.sum(fz[f + 1] - b2[f])]
            )
            wall_faces |= right | left
        # first-order fluctuations
        dq_zz = np.zeros(nx)
        dq_xz = np.zeros(nx)
        dq_zz[:-1] -= lam * b1
        dq_xz[:-1] -= lam * b1 * vl
        dq_zz[1:] -= lam * b2
        dq_xz[1:] -= lam * b2 * vr
        # second-order corrections with limited waves (f-wave form: Z = b r, speed s)
        th1 = np.ones_like(b1)
        th2 = np.ones_like(b2)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            th1[:-1] = np.where(b1[:-1] != 0, b1[1:] / b1[:-1], 0.0)  # upwind is to the right
            th2[1:] = np.where(b2[1:] != 0, b2[:-1] / b2[1:], 0.0)  # upwind is to the left
        th1[-1] = th2[0] = 0.0
        z1 = limiter(th1) * b1
        z2 = limiter(th2) * b2
        z1[wall_faces] = 0.0
        z2[wall_faces] = 0.0
        c1 = 0.5 * (-1.0) * (1.0 - lam * np.abs(vl)) * z1
        c2 = 0.5 * (1.0) * (1.0 - lam * np.abs(vr)) * z2
        corr_zz = c1 + c2
        corr_xz = c1 * vl + c2 * vr
        dq_zz[:-1] -= lam * corr_zz
        dq_zz[1:] += lam * corr_zz
        dq_xz[:-1] -= lam * corr_xz
        dq_xz[1:] += lam * corr_xz
        szz += dq_zz
        sxz += dq_xz
        szz += 0.5 * source[n] * pile.rho_g
        for i, cells in enumerate(inside if bodies else ()):
            hit = cells[n]
            if hit.any():
                absorbed[i] += (np.sum(sxz[hit]) * dx, np.sum(szz[hit]) * dx)
                szz[hit] = 0.0
                sxz[hit] = 0.0
    forces = tuple((float(a), float(b)) for a, b in absorbed)
    return MarchResult(xm, edges, szz, sxz, eta * szz + mu * sxz, nz, forces)


@dataclass(frozen=True)
class ConeMarchResult:
    """Base stresses of a cone from :func:`march_cone` (cell averages).

    Attributes
    ----------
    r : ndarray
        Cell centres (cone of unit height: base radius ``c = cot phi``).
    szz, srz : ndarray
        Base stresses per unit ``rho g`` (``sigma_zz``, ``sigma_rz`` at ``z = 1``).
    nz : int
    """

    r: np.ndarray
    szz: np.ndarray
    srz: np.ndarray
    nz: int


def march_cone(primary, secondary="D1", nr: int = 400, *, mu_tilde=None, cfl: float = 0.4):
    """Direct solution of the axisymmetric stress equations of a cone, without the RSF ODE.

    Marches, downwards from the apex of a cone of unit height with flanks at the angle of
    repose, the conservation laws in the r-weighted variables ``Q = r (s_zz, s_rz)``::

        d_z (r s_zz) + d_r (r s_rz) = r chi          (chi = 1 in the material)
        d_z (r s_rz) + d_r (r s_rr) = s_cc

    with ``s_rr = s_zz C(U)``, ``s_cc = s_zz D(U)`` (paper eq. (pdeD3)). The flux vanishes
    on the axis exactly. Space: MUSCL (minmod) with the local Lax-Friedrichs flux, which
    needs nothing but the closures; depth: SSP-RK2. It is first-order at kinks, so compare
    with a tolerance of a few 1e-3.
    """
    if not isinstance(primary, Closure):
        raise InputTypeError(
            f"primary must be a raypile closure (IFE, BCC, FPA, OSL), got {type(primary).__name__}."
        )
    nr = integer(nr, "nr (cells across the base)", 8, 100_000)
    cfl = _courant(cfl, 0.5, "the MUSCL-Rusanov scheme with SSP-RK2", 0.4)
    sec = as_secondary(secondary, primary, mu_tilde)
    c = primary.material.c
    R = c * (1.0 + 0.04)
    dr = R / nr
    r = (np.arange(nr) + 0.5) * dr
    faces = np.arange(nr + 1) * dr
    U_max = getattr(primary, "U_max", np.inf)

    def split(Q):
        q1, q2 = Q
        with np.errstate(invalid="ignore", divide="ignore"):
            U = np.where(np.abs(q1) > 1e-300, q2 / np.where(np.abs(q1) > 1e-300, q1, 1.0), 0.0)
        # IFE is defined up to |U| = tan(phi); inside the pile |U| stays well below it, so
        # clipping only tames nearly empty cells at the edge, keeping wave speeds bounded
        return np.clip(U, -0.95 * U_max, 0.95 * U_max)

    def flux(Q):
        U = split(Q)
        return np.stack([Q[1], Q[0] * primary.C(U)])

    def speed(Q):
        U = split(Q)
        C, Cp = primary.C(U), primary.dC(U)
        return 0.5 * (np.abs(Cp) + np.sqrt(Cp * Cp + 4.0 * np.abs(C - U * Cp)))

    def minmod(a, b):
        return np.where(a * b > 0, np.sign(a) * np.minimum(np.abs(a), np.abs(b)), 0.0)

    def rhs(Q):
        # reconstruct the stresses themselves (not r times them): dissipating r s would put
        # a spurious flux next to the axis, where r s has a gradient even for uniform s
        sig = Q / r
        d = np.diff(sig, axis=1)
        slope = np.zeros_like(sig)
        slope[:, 1:-1] = minmod(d[:, :-1], d[:, 1:])
        rf = faces[1:-1]
        QL = rf * (sig[:, :-1] + 0.5 * slope[:, :-1])
        QR = rf * (sig[:, 1:] - 0.5 * slope[:, 1:])
        a = np.maximum(speed(QL), speed(QR))
        F = 0.5 * (flux(QL) + flux(QR)) - 0.5 * a * (QR - QL)
        Ff = np.zeros((2, nr + 1))
        Ff[:, 1:-1] = F  # axis: r s = 0; outer edge: nothing leaves (no material there)
        Ff[:, -1] = flux(Q[:, -1:])[:, 0]
        div = (Ff[:, 1:] - Ff[:, :-1]) / dr
        U = split(Q)
        src = np.zeros_like(Q)
        src[1] = Q[0] / r * sec.D(U, primary)
        return -div + src

    def weight_source(z0, z1):
        """Exact average of r chi over each cell and depth step (chi: r <= c z)."""
        zs = np.linspace(z0, z1, 5)
        acc = np.zeros(nr)
        for z in 0.5 * (zs[1:] + zs[:-1]):
            top = np.clip(c * z, faces[:-1], faces[1:])
            acc += 0.5 * (top**2 - faces[:-1] ** 2) / dr
        return acc / (len(zs) - 1)

    Us = np.linspace(-0.95, 0.95, 41) * (U_max if np.isfinite(U_max) else 1.0)
    vmax = float(np.max(speed(np.stack([np.ones_like(Us), Us]))))
    nz = int(np.ceil(1.0 / (cfl * dr / vmax)))
    dz = 1.0 / nz
    Q = np.zeros((2, nr))
    for n in range(nz):
        z0, z1 = n * dz, (n + 1) * dz
        w = weight_source(z0, z1)
        k1 = rhs(Q)
        Q1 = Q + dz * k1
        Q1[0] += dz * w
        k2 = rhs(Q1)
        Q = 0.5 * (Q + Q1 + dz * k2)
        Q[0] += 0.5 * dz * w
    return ConeMarchResult(r, Q[0] / r, Q[1] / r, nz)
