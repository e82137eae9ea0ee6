"""Fabric maps: which linear medium holds where in a pile (the construction history, mapped).

The paper's central claim is that the constitutive relation encodes the construction
history. A fabric map makes that literal: the pile is tiled by polygonal regions, each
holding one linear :class:`~raypile.Medium` (e.g. a closure's left or right medium,
``Medium.principal_axis(psi)``, ``Medium.rotated``). Interfaces are the boundaries shared
by regions of different media, of any orientation; :mod:`raypile.constitutive.split` says how rays
split there. A band history (:class:`~raypile.History`) is the special case of
vertical interfaces.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from ..constitutive.material import Material
from ..constitutive.medium import Medium
from ..core.errors import HistoryError, InputTypeError
from ..core.validation import polygon as _polygon

__all__ = ["FabricMap"]

#: regions may overlap (or leave gaps) by this fraction of the pile's area: rounding
AREA_RTOL = 1e-9
#: region coordinates are snapped to a grid of this fraction of the map's size
SNAP_RTOL = 1e-13


def polygon_parts(geom):
    """The non-empty polygons of any geometry (debris of lower dimension dropped)."""
    return [g for g in shapely.get_parts(geom) if isinstance(g, Polygon) and not g.is_empty]


@dataclass(frozen=True)
class FabricMap:
    """Polygonal regions, each with one linear medium, that tile a pile.

    Parameters
    ----------
    regions : tuple of (Polygon, Medium)
        The regions; they must not overlap (up to rounding).
    material : Material
        The granular material (sets the friction angle of the yield function).
    description : str
        How the pile was built, for reports and figure titles.
    """

    regions: tuple
    material: Material
    description: str = ""

    def __post_init__(self):
        if not isinstance(self.material, Material):
            raise InputTypeError(
                f"material must be a raypile.Material, got {type(self.material).__name__}."
            )
        if isinstance(self.regions, (str, bytes)) or not hasattr(self.regions, "__iter__"):
            raise InputTypeError("regions must be a sequence of (polygon, medium) pairs.")
        out = []
        for k, item in enumerate(self.regions):
            if not (isinstance(item, (tuple, list)) and len(item) == 2):
                raise InputTypeError(
                    f"region {k} must be a (polygon, medium) pair, got {item!r:.60}."
                )
            poly, medium = item
            poly = _polygon(poly, f"region {k}")
            if not isinstance(medium, Medium):
                raise InputTypeError(
                    f"region {k}: the medium must be a raypile.Medium (e.g. "
                    f"rp.FPA(sand).right_medium), got {type(medium).__name__}."
                )
            out.append((poly, medium))
        if not out:
            raise HistoryError("a fabric map needs at least one region.")
        # vertices closer than SNAP_RTOL of the map's size (or rounding far from x = 0) are
        # one vertex, within and across regions: boundaries that agree to rounding become
        # one and slivers thinner than that vanish; every other vertex stays exactly put
        minx, miny, maxx, maxy = shapely.total_bounds([p for p, _ in out])
        mag = max(abs(minx), abs(maxx), abs(maxy))
        tol = max(SNAP_RTOL * max(maxx - minx, maxy - miny), 64 * np.finfo(float).eps * mag)
        out = _merge_close_vertices(out, tol) or out
        # overlay operations leave zero-width spikes along shared boundaries (an
        # intersection point a rounding off the line it lies on): an inward and outward
        # mitred offset by ``tol`` removes them and keeps every corner
        cleaned = []
        for poly, medium in out:
            if shapely.minimum_clearance(poly) > 1e3 * tol:
                cleaned.append((poly, medium))  # no spike: leave the region exactly as given
                continue
            g = poly.buffer(-tol, join_style="mitre", mitre_limit=50.0).buffer(
                tol, join_style="mitre", mitre_limit=50.0
            )
            if abs(g.area - poly.area) > AREA_RTOL * poly.area or g.is_empty:
                g = poly  # a thin region is what it is: keep it as given
            cleaned.extend((p, medium) for p in polygon_parts(g) if p.area > 0)
        out = cleaned or out
        total = sum(p.area for p, _ in out)
        union = shapely.union_all([p for p, _ in out])
        overlap = total - union.area
        if overlap > AREA_RTOL * total:
            i, j = self._overlapping(out)
            raise HistoryError(
                f"regions {i} and {j} overlap (by {overlap:.3g} in all, of a total area "
                f"{total:.3g}); every grain has one fabric. Subtract one from the other."
            )
        object.__setattr__(self, "regions", tuple(out))
        if not isinstance(self.description, str):
            raise InputTypeError("description must be a str.")

    @staticmethod
    def _overlapping(regions):
        for i, (a, _) in enumerate(regions):
            for j in range(i + 1, len(regions)):
                if a.intersection(regions[j][0]).area > 0:
                    return i, j
        return 0, 0  # pragma: no cover - only called when some pair overlaps

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_history(cls, history, polygon) -> FabricMap:
        """The fabric map of a band history restricted to ``polygon``."""
        minx, miny, maxx, maxy = polygon.bounds
        pad = 1.0 + (maxx - minx) + (maxy - miny)
        cuts = [minx - pad, *history.interfaces, maxx + pad]
        regions = []
        for lo, hi, medium in zip(cuts[:-1], cuts[1:], history.media):
            part = polygon.intersection(shapely.box(lo, miny - pad, hi, maxy + pad))
            for g in polygon_parts(part):
                regions.append((g, medium))
        return cls(tuple(regions), history.material, history.description)

    # ------------------------------------------------------------------ queries
    @property
    def polygon(self):
        """The material: the union of the regions (pinholes left by rounding between
        regions, smaller than AREA_RTOL of the area, filled)."""
        return fill_pinholes(shapely.union_all([p for p, _ in self.regions]))

    @property
    def media(self) -> tuple:
        return tuple(m for _, m in self.regions)

    def region_at(self, x, y):
        """Index of the region holding each point (``-1`` outside every region)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        out = np.full(x.shape, -1, dtype=int)
        for k, (poly, _) in enumerate(self.regions):
            todo = out < 0
            if not todo.any():
                break
            hit = shapely.contains_xy(poly, x[todo], y[todo])
            idx = np.flatnonzero(todo.ravel())[hit.ravel()]
            out.ravel()[idx] = k
        return out

    def medium_at(self, x: float, y: float) -> Medium:
        """The medium at one point inside the pile."""
        k = int(self.region_at(float(x), float(y)))
        if k < 0:
            raise HistoryError(f"({x:g}, {y:g}) is in no region of the fabric map.")
        return self.regions[k][1]

    def clip(self, polygon) -> FabricMap:
        """The same fabric restricted to ``polygon`` (carving: grains keep their fabric)."""
        regions = []
        for poly, medium in self.regions:
            for g in polygon_parts(poly.intersection(polygon)):
                if g.area > AREA_RTOL * polygon.area:
                    regions.append((g, medium))
        if not regions:
            raise HistoryError("the polygon holds none of the fabric map's material.")
        return FabricMap(tuple(regions), self.material, self.description)

    def with_region(self, polygon, medium, description=None) -> FabricMap:
        """This map with ``polygon`` given ``medium`` (it replaces what was there)."""
        regions = []
        for poly, m in self.regions:
            for g in polygon_parts(poly.difference(polygon)):
                if g.area > AREA_RTOL * poly.area:
                    regions.append((g, m))
        regions.extend((g, medium) for g in polygon_parts(polygon))
        return FabricMap(tuple(regions), self.material, description or self.description)

    def merged(self) -> FabricMap:
        """Adjacent regions of one medium merged (fewer boundaries for the ray engine)."""
        by_medium: dict = {}
        for poly, m in self.regions:
            by_medium.setdefault(m, []).append(poly)
        regions = []
        for m, polys in by_medium.items():
            regions.extend((g, m) for g in polygon_parts(shapely.union_all(polys)))
        return FabricMap(tuple(regions), self.material, self.description)

    def boundary_pieces(self, tol=None):
        """Every region's boundary cut into pieces that are either free or shared.

        Each edge of each region (rings oriented with the material on the left, so the
        outward normal is exact even for slivers) is split at the vertices of the other
        regions that lie on it; a piece is shared if the point just beyond its middle lies
        in another region. Returns arrays ``p, q`` (``(m, 2)`` ends), ``n`` (outward unit
        normals), ``region`` and ``other`` (``-1`` where the piece is a free surface).
        """
        from ..geometry.polygons import rings_of

        polys = [g for g, _ in self.regions]
        minx, miny, maxx, maxy = shapely.total_bounds(polys)
        size = max(maxx - minx, maxy - miny, 1e-300)
        tol = 1e-9 * size if tol is None else tol
        verts = [np.concatenate([r[:-1] for r in rings_of(g)]) for g in polys]
        out = {k: [] for k in ("p", "q", "n", "region")}
        for k, g in enumerate(polys):
            rings = rings_of(g)
            a = np.concatenate([r[:-1] for r in rings])
            b = np.concatenate([r[1:] for r in rings])
            others = np.concatenate(
                [verts[j] for j in range(len(polys)) if j != k] or [np.zeros((0, 2))]
            )
            for pa, pb in zip(a, b):
                d = pb - pa
                ln = float(np.hypot(*d))
                if ln <= 1e-14 * size:
                    continue
                ts = [0.0, 1.0]
                if len(others):
                    w = others - pa
                    t = (w @ d) / ln**2
                    off = np.abs(w[:, 0] * d[1] - w[:, 1] * d[0]) / ln
                    ts += list(t[(off <= tol) & (t > tol / ln) & (t < 1 - tol / ln)])
                ts = np.unique(ts)
                pts = pa + ts[:, None] * d
                out["p"].append(pts[:-1])
                out["q"].append(pts[1:])
                nrm = np.array([d[1], -d[0]]) / ln  # material on the left
                out["n"].append(np.tile(nrm, (len(ts) - 1, 1)))
                out["region"].append(np.full(len(ts) - 1, k))
        p, q, n = (np.concatenate(out[k]) for k in ("p", "q", "n"))
        region = np.concatenate(out["region"])
        ln = np.hypot(*(q - p).T)
        step = np.minimum(1e-7 * size, 0.25 * ln)
        probe = 0.5 * (p + q) + step[:, None] * n
        other = self.region_at(probe[:, 0], probe[:, 1])
        return p, q, n, region, np.where(other == region, -1, other)

    def interfaces(self):
        """Boundaries between regions of different media: ``(LineString, i, j)`` triples."""
        out = []
        for i, (a, ma) in enumerate(self.regions):
            for j in range(i + 1, len(self.regions)):
                b, mb = self.regions[j]
                if ma == mb or not a.intersects(b):
                    continue
                shared = shapely.line_merge(a.boundary.intersection(b.boundary))
                for g in shapely.get_parts(shared):
                    if g.geom_type == "LineString" and g.length > 0:
                        out.append((g, i, j))
        return out

    def __repr__(self):
        return f"FabricMap({len(self.regions)} regions, {self.description!r})"


def _merge_close_vertices(regions, tol):
    """Regions with every cluster of vertices closer than ``tol`` replaced by its first."""
    coords = [shapely.get_coordinates(p) for p, _ in regions]
    xy = np.concatenate(coords)
    order = np.lexsort((xy[:, 1], xy[:, 0]))
    parent = np.arange(len(xy))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    sx = xy[order]
    for a in range(len(sx)):
        b = a + 1
        while b < len(sx) and sx[b, 0] - sx[a, 0] <= tol:
            if abs(sx[b, 1] - sx[a, 1]) <= tol:
                ra, rb = find(order[a]), find(order[b])
                if ra != rb:
                    parent[max(ra, rb)] = min(ra, rb)
            b += 1
    roots = np.array([find(i) for i in range(len(xy))])
    if np.all(roots == np.arange(len(xy))):
        return list(regions)  # nothing to merge: leave the geometry untouched
    new_xy = xy[roots]
    out, start = [], 0
    for (poly, medium), c in zip(regions, coords):
        g = shapely.set_coordinates(poly, new_xy[start : start + len(c)].copy())
        start += len(c)
        if not g.is_valid:
            g = shapely.make_valid(g)
        out.extend((p, medium) for p in polygon_parts(g) if p.area > 0)
    return out


def fill_pinholes(geom, rtol=AREA_RTOL):
    """``geom`` as a Polygon or MultiPolygon with holes smaller than ``rtol`` of its area
    (rounding debris of overlay operations) filled."""
    area = geom.area
    parts = []
    for g in polygon_parts(geom):
        keep = [r for r in g.interiors if Polygon(r).area > rtol * area]
        parts.append(Polygon(g.exterior, keep))
    return parts[0] if len(parts) == 1 else MultiPolygon(parts)


def as_polygon(geom):
    """``geom`` as a Polygon or MultiPolygon (dropping lower-dimensional debris)."""
    if isinstance(geom, (Polygon, MultiPolygon)):
        return geom
    parts = polygon_parts(geom)
    return parts[0] if len(parts) == 1 else MultiPolygon(parts)
