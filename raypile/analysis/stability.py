"""Stability of a pile: the Coulomb yield function over it and a verdict.

The critical slopes that follow from it (``beta_max``, the tilted repose angle) are in
:mod:`raypile.studies.repose`."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from ..core.errors import InputTypeError, SupportedRangeError
from ..core.stress import Stress
from ..core.validation import integer
from ..geometry.polygons import rings_of

__all__ = ["Stability", "stability", "YIELD_TOL"]

#: Upsilon above 1 + YIELD_TOL counts as yield (the outer region of an OSL pile is at 1
#: exactly; points sampled 1e-7 inside a free surface carry ~1e-9 rounding)
YIELD_TOL = 1e-6
#: for stresses from the march, Upsilon counts as yield only beyond 1 + MARCH_YIELD_TOL +
#: its error estimate (the difference from the march on half as many cells): Upsilon is a
#: ratio, and near the apex and the kinks of the stress the march resolves it to 1e-2 to 3e-2
MARCH_YIELD_TOL = 0.03
#: and it is not sampled closer than this many cells to a free surface, where partly filled
#: cells make Upsilon (a ratio of stresses that vanish there) unresolved
MARCH_SURFACE_CELLS = 4
#: and it is given for angles of repose from this many degrees
MARCH_PHI_MIN = 6.0


@dataclass(frozen=True)
class Stability:
    """The yield function over a pile.

    Attributes
    ----------
    stable : bool
        ``True`` if ``Upsilon <= 1`` (within ``YIELD_TOL``) everywhere sampled.
    max_upsilon : float
        The largest value found (``inf`` where the material would be in tension).
    where : tuple
        ``(x, y)`` of that maximum.
    yield_fraction : float
        Fraction of the interior sample points beyond the threshold.
    x, y, upsilon : ndarray
        The interior grid (NaN outside the material) used for plots.
    verdict : str
        One sentence for a report.

    Examples
    --------
    The normal FPA pile is at incipient failure along its flanks and stable inside:

    >>> import raypile as rp
    >>> report = rp.stability(rp.Pile.normal(rp.FPA(rp.Material(30))), n=20)
    >>> report.stable, round(report.max_upsilon, 6), report.yield_fraction
    (True, 1.0, 0.0)
    >>> report.upsilon.shape == report.x.shape == (20, 20)
    True
    """

    stable: bool
    max_upsilon: float
    where: tuple
    yield_fraction: float
    x: np.ndarray
    y: np.ndarray
    upsilon: np.ndarray
    verdict: str


def _surface_samples(pile, per_edge=25, eps=None):
    """Points just inside every boundary edge (the surface is where yield starts), by
    ``eps`` (default 1e-7 of the pile's size)."""
    minx, _, maxx, maxy = pile.polygon.bounds
    if eps is None:
        eps = 1e-7 * max(maxx - minx, maxy)
    pts = []
    for ring in rings_of(pile.polygon):
        a, b = ring[:-1], ring[1:]
        d = b - a
        length = np.hypot(d[:, 0], d[:, 1])
        keep = length > 0
        a, d, length = a[keep], d[keep], length[keep]
        inward = np.stack([-d[:, 1], d[:, 0]], axis=1) / length[:, None]  # material on the left
        t = (np.arange(per_edge) + 0.5) / per_edge
        p = a[:, None, :] + t[None, :, None] * d[:, None, :] + eps * inward[:, None, :]
        pts.append(p.reshape(-1, 2))
    p = np.concatenate(pts)
    p = p[p[:, 1] > eps]
    return p[shapely.intersects_xy(pile.polygon, p[:, 0], p[:, 1])]


def stability(pile, n=150, *, method="auto") -> Stability:
    """Evaluate ``Upsilon`` on an ``n x n`` grid and just inside every free surface.

    ``n`` (an integer from 2 to 5000) sets the grid; the free surfaces are sampled in
    any case, so even a coarse grid finds yield that starts at the surface. ``method`` is
    passed to :meth:`Pile.stress` (``"auto"``: rays for a linear closure, else the march).

    Parameters
    ----------
    pile : Pile
    n : int
        Grid points per direction, from 2 to 5000.
    method : {"auto", "rays", "march"}
        As for :meth:`Pile.stress`.

    Returns
    -------
    Stability

    Examples
    --------
    A one-sided FPA pile whose face is steeper than ``beta_max = 19.1`` degrees
    (Fig. 10b) yields:

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> rp.stability(pile.one_sided(15), n=20).stable
    True
    >>> report = rp.stability(pile.one_sided(25), n=20)
    >>> report.stable, bool(report.max_upsilon > 1)
    (False, True)
    >>> report.verdict.split(":")[0]
    'yields'
    """
    if not (hasattr(pile, "stress") and hasattr(pile, "polygon")):
        raise InputTypeError(f"stability needs a raypile.Pile, got {type(pile).__name__}.")
    n = integer(n, "n (grid points per direction)", 2, 5000)
    minx, _, maxx, maxy = pile.polygon.bounds
    gx, gy = np.meshgrid(np.linspace(minx, maxx, n), np.linspace(0.0, maxy, n))
    scale = pile.rho_g * max(maxy, 1e-300)

    def ups_at(x, y, coarse=False):
        if coarse:
            inside = shapely.intersects_xy(pile.polygon, x, y)
            st = pile.march_solution(pile.march_nx // 2).stress(x, y)
            st = Stress(*(np.where(inside, a, np.nan) for a in (st.szz, st.sxz, st.sxx)))
        else:
            st = pile.stress(x, y, method=method)
        u = st.upsilon(pile.material.phi_deg)
        # on a free surface the stress vanishes and its ratios are rounding noise; the
        # surface is sampled just inside instead
        return np.where(np.abs(st.P) > 1e-10 * scale, u, np.nan)

    marched = _resolve(pile, method) == "march"
    if marched and pile.material.phi_deg < MARCH_PHI_MIN:
        raise SupportedRangeError(
            f"stability from the march is checked for angles of repose from {MARCH_PHI_MIN:g} "
            f"degrees (this pile: {pile.material.phi_deg:g}): below that the pile is so flat "
            "that the march resolves Upsilon only to about 5e-2. Use a linear closure and "
            "method='rays', or pile.upsilon on points of your choice."
        )
    # the march resolves a free surface over a few cells: its surface samples lie five
    # cells inside, and each value counts as yield only beyond 1 + MARCH_YIELD_TOL and its
    # own error estimate (the difference from the march on half as many cells)
    eps = (MARCH_SURFACE_CELLS + 1.0) * pile.march_solution().dx if marched else None
    surf = _surface_samples(pile, eps=eps)
    ups = ups_at(gx, gy)
    tol = np.full(ups.size + len(surf), YIELD_TOL)
    if marched:
        # close to the surface (and to a corner) the march has no resolved value of Upsilon
        band = MARCH_SURFACE_CELLS * pile.march_solution().dx
        free = _free_surface(pile)
        near = shapely.distance(free, shapely.points(surf)) < band
        surf = surf[~near]
        grid_near = shapely.distance(free, shapely.points(gx, gy)) < band
        ups = np.where(grid_near, np.nan, ups)
        if not (np.isfinite(ups).any() or len(surf)):
            raise SupportedRangeError(
                f"the march does not resolve Upsilon anywhere in this pile: every sample lies "
                f"within {MARCH_SURFACE_CELLS} cells of a free surface. March on more cells "
                f"(pile.march_nx, now {pile.march_nx})."
            )
        tol = np.full(ups.size + len(surf), MARCH_YIELD_TOL)
    us = ups_at(surf[:, 0], surf[:, 1])
    if marched:
        coarse = np.concatenate([ups_at(gx, gy, coarse=True).ravel(), ups_at(*surf.T, coarse=True)])
        fine = np.concatenate([ups.ravel(), us])
        with np.errstate(invalid="ignore"):
            tol = tol + np.nan_to_num(np.abs(fine - coarse), nan=0.0, posinf=0.0)
    allv = np.concatenate(
        [
            np.nan_to_num(ups.ravel(), nan=-1.0, posinf=np.inf),
            np.nan_to_num(us, nan=-1.0, posinf=np.inf),
        ]
    )
    allp = np.concatenate([np.stack([gx.ravel(), gy.ravel()], 1), surf])
    k = int(np.argmax(allv))
    umax = float(allv[k])
    inside = ~np.isnan(ups)
    beyond = allv > 1.0 + tol
    grid_beyond = beyond[: ups.size].reshape(ups.shape)
    frac = float(np.mean(grid_beyond[inside])) if inside.any() else 0.0
    stable = not beyond.any()
    if marched and not stable:  # the largest value that is beyond its error
        k = int(np.argmax(np.where(beyond, allv, -np.inf)))
        umax = float(allv[k])
    where = (float(allp[k, 0]), float(allp[k, 1]))
    if stable:
        verdict = (
            f"stable: Upsilon <= 1 everywhere (largest {umax:.4f} "
            f"near ({where[0]:.3g}, {where[1]:.3g}))"
        )
        if marched:
            verdict += (
                f" within the march's resolution of Upsilon ({MARCH_YIELD_TOL:g} plus its "
                "error estimate)"
            )
    else:
        verdict = (
            f"yields: Upsilon reaches {umax:.4g} near ({where[0]:.3g}, {where[1]:.3g}); "
            f"{100 * frac:.1f}% of the pile is beyond the Coulomb threshold"
        )
        if not math.isfinite(umax):
            verdict += " (the material is in tension there, which cohesionless grains cannot carry)"
    return Stability(stable, umax, where, frac, gx, gy, ups, verdict)


def _free_surface(pile):
    """The pile's boundary without the base ``y = 0`` (lines)."""
    lines = []
    tol = 1e-9 * max(pile.polygon.bounds[2] - pile.polygon.bounds[0], pile.polygon.bounds[3])
    for ring in rings_of(pile.polygon):
        for a, b in zip(ring[:-1], ring[1:]):
            if not (abs(a[1]) <= tol and abs(b[1]) <= tol):
                lines.append(shapely.LineString([a, b]))
    return shapely.MultiLineString(lines) if lines else pile.polygon.boundary


def _resolve(pile, method):
    """The solver ``pile.stress`` uses for ``method``."""
    solver = getattr(pile, "solver", None)
    return solver(method).name if solver is not None else "rays"
