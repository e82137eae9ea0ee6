"""A slow reference for the base stress: shapely intersections per point and per ray.

The same Green-function sum as :mod:`raypile.rays.tables` (ERRATA item 2), evaluated the obvious
way: for every base point and every backward ray, the ray is built as a shapely LineString,
clipped to the pile on the relevant side of the centreline, and its vertical extent is
weighted by the ray amplitude. It shares no code with the strip tabulation, so agreement
checks the exact integration; it is also the baseline of ``benchmarks/``.
"""

from __future__ import annotations

import numpy as np
import shapely

__all__ = ["base_szz_by_intersections", "szz_by_intersections"]


def base_szz_by_intersections(part, x):
    """szz on the base from shapely intersections of every backward ray (ERRATA item 2)."""
    x = np.asarray(x, dtype=float)
    return szz_by_intersections(part, x, np.zeros_like(x))


def szz_by_intersections(part, x, y):
    """szz at points ``(x, y)`` inside a pile with a band history (one vertical interface),
    from shapely intersections of every backward ray."""
    x, y = (np.asarray(a, dtype=float) for a in np.broadcast_arrays(x, y))
    hist = part.history
    iface = hist.interface
    xc = iface.x
    poly = part.polygon
    minx, _, maxx, maxy = poly.bounds
    span = max(maxx - minx, maxy, abs(maxx - xc), abs(minx - xc))  # the pile's scale
    top = maxy + span
    pad = 10.0 * span * (1.0 + max(abs(iface.left.v_minus), abs(iface.right.v_minus)))
    nudge = 1e-13 * span
    out = np.zeros_like(x)

    def extent(x0, y0, v, y1, side):
        """Vertical extent inside the pile of the backward rays from (x0, y0) up to y1,
        restricted to one side of the centreline."""
        lines = shapely.linestrings(
            np.stack([np.stack([x0, y0], -1), np.stack([x0 - v * (y1 - y0), y1], -1)], 1)
        )
        half = (
            shapely.box(xc, -span, xc + pad, top + pad)
            if side > 0
            else shapely.box(xc - pad, -span, xc, top + pad)
        )
        clipped = shapely.intersection(lines, shapely.intersection(poly, half))
        return shapely.length(clipped) / np.hypot(v, 1.0)

    for side, near, far, key in (
        (1, iface.right, iface.left, "right"),
        (-1, iface.left, iface.right, "left"),
    ):
        sel = (x >= xc) if side > 0 else (x < xc)
        if not sel.any():
            continue
        xs, y0 = x[sel], y[sel]
        v_out, v_in = (near.v_plus, near.v_minus) if side > 0 else (near.v_minus, near.v_plus)
        a_out, a_in = (near.a_plus, near.a_minus) if side > 0 else (near.a_minus, near.a_plus)
        far_in = far.v_plus if side > 0 else far.v_minus
        far_a = far.a_plus if side > 0 else far.a_minus
        r, _ = iface.coefficients(key)
        t_far = iface.coefficients("left" if side > 0 else "right")[1]
        yq = y0 + np.abs(xs - xc) / abs(v_out)
        h1 = extent(xs, y0, v_out, np.minimum(yq, top), side)
        h2 = extent(xs, y0, v_in, np.full_like(xs, top), side)
        qx = np.full_like(xs, xc)
        h3s = extent(qx + side * nudge, yq, v_in, np.maximum(yq, top), side)
        h3o = extent(qx - side * nudge, yq, far_in, np.maximum(yq, top), -side)
        out[sel] = (
            a_out * h1
            + a_in * h2
            + a_in * r * abs(v_in) / abs(v_out) * h3s
            + far_a * t_far * abs(far_in) / abs(v_out) * h3o
        )
    return out
