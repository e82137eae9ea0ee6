"""Polygons as the engines read them: parts, oriented rings, free edges.

Coordinates are ``x`` right (``r`` for a cone's meridian) and ``y`` up, the base on
``y = 0``; a ring is an ``(n, 2)`` array with the material on the left of each edge.
"""

from __future__ import annotations

import numpy as np
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.polygon import orient

__all__ = ["polygons_of", "rings_of", "free_edges", "GEOMETRY_RTOL"]

#: relative tolerance (of the pile's size) for touching the parent outline and the base
GEOMETRY_RTOL = 1e-9


def polygons_of(geom):
    """The non-empty polygons of ``geom`` (a Polygon, MultiPolygon or collection)."""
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
    for poly in polygons_of(geom):
        poly = orient(poly, sign=1.0)
        rings.append(np.asarray(poly.exterior.coords, dtype=float))
        rings.extend(np.asarray(r.coords, dtype=float) for r in poly.interiors)
    return rings


def free_edges(geom, xc, tol):
    """Boundary edges (split at the interface) that are not on the base.

    Returns arrays ``(p, q, n)``: start and end points ``(m, 2)`` and outward unit normals
    (the material is on the left of every edge).
    """
    rings = rings_of(geom)
    a = np.concatenate([r[:-1] for r in rings])
    b = np.concatenate([r[1:] for r in rings])
    if xc is not None:  # split the edges that cross the interface
        cross = (a[:, 0] - xc) * (b[:, 0] - xc) < 0
        s = (xc - a[cross, 0]) / (b[cross, 0] - a[cross, 0])
        m = np.stack([np.full(s.size, xc), a[cross, 1] + s * (b[cross, 1] - a[cross, 1])], 1)
        a = np.concatenate([a[~cross], a[cross], m])
        b = np.concatenate([b[~cross], m, b[cross]])
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    keep = length > 10.0 * tol  # slivers from rounding are far too short to shed any weight
    a, b, d, length = a[keep], b[keep], d[keep], length[keep]
    n = np.stack([d[:, 1], -d[:, 0]], 1) / length[:, None]
    on_base = (np.abs(a[:, 1]) <= tol) & (np.abs(b[:, 1]) <= tol) & (n[:, 1] < 0)
    return a[~on_base], b[~on_base], n[~on_base]
