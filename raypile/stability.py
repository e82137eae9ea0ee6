"""Stability of a pile: the Coulomb yield function over it and a verdict.

The critical slopes that follow from it (``beta_max``, the tilted repose angle) are in
:mod:`raypile.repose`."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from ._validate import integer
from .errors import InputTypeError
from .strips import rings_of

__all__ = ["Stability", "stability", "YIELD_TOL"]

#: Upsilon above 1 + YIELD_TOL counts as yield (the outer region of an OSL pile is at 1
#: exactly; points sampled 1e-7 inside a free surface carry ~1e-9 rounding)
YIELD_TOL = 1e-6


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
    """

    stable: bool
    max_upsilon: float
    where: tuple
    yield_fraction: float
    x: np.ndarray
    y: np.ndarray
    upsilon: np.ndarray
    verdict: str


def _surface_samples(pile, per_edge=25):
    """Points just inside every boundary edge (the surface is where yield starts)."""
    minx, _, maxx, maxy = pile.polygon.bounds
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


def stability(pile, n=150) -> Stability:
    """Evaluate ``Upsilon`` on an ``n x n`` grid and just inside every free surface.

    ``n`` (an integer from 2 to 5000) sets the grid; the free surfaces are sampled in
    any case, so even a coarse grid finds yield that starts at the surface.
    """
    if not (hasattr(pile, "stress") and hasattr(pile, "polygon")):
        raise InputTypeError(f"stability needs a raypile.Pile, got {type(pile).__name__}.")
    n = integer(n, "n (grid points per direction)", 2, 5000)
    minx, _, maxx, maxy = pile.polygon.bounds
    gx, gy = np.meshgrid(np.linspace(minx, maxx, n), np.linspace(0.0, maxy, n))
    scale = pile.rho_g * max(maxy, 1e-300)

    def ups_at(x, y):
        st = pile.stress(x, y)
        u = st.upsilon(pile.material.phi_deg)
        # on a free surface the stress vanishes and its ratios are rounding noise; the
        # surface is sampled just inside instead
        return np.where(np.abs(st.P) > 1e-10 * scale, u, np.nan)

    ups = ups_at(gx, gy)
    surf = _surface_samples(pile)
    us = ups_at(surf[:, 0], surf[:, 1])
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
    frac = float(np.mean(ups[inside] > 1 + YIELD_TOL)) if inside.any() else 0.0
    stable = umax <= 1 + YIELD_TOL
    where = (float(allp[k, 0]), float(allp[k, 1]))
    if stable:
        verdict = (
            f"stable: Upsilon <= 1 everywhere (largest {umax:.4f} "
            f"near ({where[0]:.3g}, {where[1]:.3g}))"
        )
    else:
        verdict = (
            f"yields: Upsilon reaches {umax:.4g} near ({where[0]:.3g}, {where[1]:.3g}); "
            f"{100 * frac:.1f}% of the pile is beyond the Coulomb threshold"
        )
        if not math.isfinite(umax):
            verdict += " (the material is in tension there, which cohesionless grains cannot carry)"
    return Stability(stable, umax, where, frac, gx, gy, ups, verdict)
