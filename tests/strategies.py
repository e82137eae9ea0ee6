"""Hypothesis strategies that build admissible carved piles by construction.

A carved pile is the part of a normal pile below a random piecewise-linear top surface
``y = f(x)``. A free surface with material below it is admissible when every downward ray
of the local medium points into the material: for a ray ``dx/dz = v`` that means
``v f'(x) >= -1``, i.e. ``-1/v_plus <= f' <= 1/|v_minus|``. Slopes are drawn inside that
range (shrunk a little so rounding cannot cross it) separately on each side of the
centreline, which is always a knot; intersecting with the parent keeps every slope in range.
"""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Polygon

import raypile as rp

ANGLES = st.floats(min_value=15.0, max_value=45.0)


@st.composite
def closures(draw, phi=ANGLES):
    sand = rp.Material(draw(phi))
    kind = draw(st.sampled_from(["FPA", "BCC", "OSL"]))
    if kind == "FPA":
        return rp.FPA(sand)
    if kind == "BCC":
        return rp.BCC(sand)
    lo, hi = sand.eta_min, min(sand.eta_max, 2.5)
    return rp.OSL(sand, eta=draw(st.floats(min_value=lo * 1.05, max_value=hi * 0.95)))


def slope_range(medium, shrink=0.97):
    return -shrink / medium.v_plus, shrink / -medium.v_minus


def _slope(draw, medium, parallel):
    """A top-surface slope dy/dx that no ray of ``medium`` leaves through; with
    ``parallel`` it is often exactly at a limit, i.e. the face is parallel to a ray."""
    lo, hi = slope_range(medium)
    if parallel:
        lim = slope_range(medium, shrink=1.0)
        return draw(st.one_of(st.sampled_from(lim), st.floats(lo, hi)))
    return draw(st.floats(lo, hi))


@st.composite
def carved_piles(draw, closure=None, min_knots=3, max_knots=12, parallel=False):
    closure = draw(closures()) if closure is None else closure
    height = draw(st.floats(min_value=0.3, max_value=3.0))
    apex = draw(st.floats(min_value=-2.0, max_value=2.0, allow_subnormal=False))
    pile = rp.Pile.normal(closure, height, apex)
    return pile, pile.carve(
        draw(carved_polygons(closure, height, apex, min_knots, max_knots, parallel))
    )


@st.composite
def carved_polygons(draw, closure, height, apex, min_knots=3, max_knots=12, parallel=False):
    """The part of the normal pile ``(closure, height, apex)`` under a random admissible
    piecewise-linear top surface (``parallel``: many faces exactly parallel to a ray)."""
    pile = rp.Pile.normal(closure, height, apex)
    half = height * closure.material.c
    n_left = draw(st.integers(min_value=min_knots // 2 + 1, max_value=max_knots // 2 + 1))
    n_right = draw(st.integers(min_value=min_knots // 2 + 1, max_value=max_knots // 2 + 1))
    xl = np.sort(draw(st.lists(st.floats(0.02, 0.98), min_size=n_left - 1, max_size=n_left - 1)))
    xr = np.sort(draw(st.lists(st.floats(0.02, 0.98), min_size=n_right - 1, max_size=n_right - 1)))
    xs = np.concatenate([apex - 1.1 * half + 1.1 * half * xl, [apex], apex + 1.1 * half * xr])
    xs = np.unique(np.concatenate([[apex - 1.1 * half], xs, [apex + 1.1 * half]]))
    # a negative apex knot leaves a crater or a one-sided pile
    y_apex = draw(st.floats(min_value=-0.6, max_value=1.3)) * height
    if 0.0 < y_apex < 1e-6 * height:
        # a cut within rounding above the base at the centreline leaves a sliver there:
        # the known refusal test_fabric.py::test_known_refusal_of_a_sliver_at_the_centreline
        y_apex = 0.0
    ys = np.empty_like(xs)
    k = int(np.searchsorted(xs, apex))
    ys[k] = y_apex
    for i in range(k + 1, xs.size):  # walk right from the centreline
        ys[i] = ys[i - 1] + _slope(draw, closure.right_medium, parallel) * (xs[i] - xs[i - 1])
    for i in range(k - 1, -1, -1):  # walk left
        ys[i] = ys[i + 1] - _slope(draw, closure.left_medium, parallel) * (xs[i + 1] - xs[i])
    floor = -2.0 * height
    ys = np.maximum(ys, -height)  # below the base anyway; keeps the outline simple
    under = Polygon([(xs[0], floor), *zip(xs, ys), (xs[-1], floor)])
    cut = pile.polygon.intersection(under)
    parts = [
        g for g in shapely.get_parts(cut) if isinstance(g, Polygon) and g.area > 1e-6 * pile.area
    ]
    if not parts:
        parts = [pile.polygon]
    return parts[0] if len(parts) == 1 else MultiPolygon(parts)


@st.composite
def extreme_piles(draw):
    """A carved pile at unit scale with faces parallel to rays, and the same pile scaled by
    ``lam`` (1e-12 .. 1e12) and moved to ``x = offset * lam`` (|offset| up to 1e6):
    ``(unit_pile, pile, lam, offset)``."""
    closure = draw(closures())
    unit = rp.Pile.normal(closure, 1.0)
    poly = draw(carved_polygons(closure, 1.0, 0.0, parallel=True))
    lam = 10.0 ** draw(st.floats(-12.0, 12.0))
    # offsets up to 0.9e6 times the carved shape's own size (the supported range)
    minx, _, maxx, maxy = poly.bounds
    size = max(maxx - minx, maxy)
    ratio = draw(
        st.one_of(st.just(0.0), st.floats(-6.0, 6.0).map(lambda e: np.sign(e) * 10 ** abs(e)))
    )
    offset = 0.9 * ratio * size
    far = rp.Pile.normal(closure, lam, offset * lam)
    moved = shapely.affinity.affine_transform(poly, [lam, 0.0, 0.0, lam, offset * lam, 0.0])
    return unit.carve(poly), far.carve(moved), lam, offset


def with_near_duplicates(geom, rng_seed, rel=1e-13):
    """``geom`` with extra vertices on its edges: pairs ``rel`` of the size apart, and
    points nudged ``rel`` into the material (near-degenerate vertices)."""
    rng = np.random.default_rng(rng_seed)
    minx, miny, maxx, maxy = geom.bounds
    eps = rel * max(maxx - minx, maxy - miny)
    out = []
    for poly in shapely.get_parts(geom):
        ring = np.asarray(shapely.geometry.polygon.orient(poly).exterior.coords)
        pts = [ring[0]]
        for a, b in zip(ring[:-1], ring[1:]):
            d = b - a
            ln = float(np.hypot(*d))
            if ln > 1e3 * eps and rng.random() < 0.5:
                t = rng.uniform(0.2, 0.8)
                inward = np.array([-d[1], d[0]]) / ln  # material on the left
                pts += [
                    a + t * d,
                    a + (t + eps / ln) * d,
                    a + (t + 0.5 * (1 - t)) * d + eps * inward,
                ]
            pts.append(b)
        dented = Polygon(pts)
        # a nudge next to a sharp vertex can cross the other side: keep the duplicates only
        out.append(dented if dented.is_valid else Polygon(_drop_nudges(pts, ring)))
    return out[0] if len(out) == 1 else MultiPolygon(out)


def _drop_nudges(pts, ring):
    """The points of ``pts`` that lie on the edges of ``ring`` (up to rounding)."""
    line = shapely.geometry.LinearRing(ring)
    scale = max(np.ptp(ring[:, 0]), np.ptp(ring[:, 1]))
    return [p for p in pts if line.distance(shapely.geometry.Point(p)) < 1e-15 * scale]


def mirror(geom, x0):
    return shapely.affinity.scale(geom, -1.0, 1.0, origin=(x0, 0.0))


# ---------------------------------------------------------------------------- 3D heaps
HEAP_ANGLES = st.floats(min_value=25.0, max_value=35.0)


@st.composite
def heap_sources(draw, centre, scale):
    """A point or a 2-3 vertex path within ``scale`` of ``centre`` (segments 0.2..1.5
    ``scale`` long, so every vertex is distinct)."""
    x0 = centre[0] + draw(st.floats(-1.0, 1.0)) * scale
    y0 = centre[1] + draw(st.floats(-1.0, 1.0)) * scale
    k = draw(st.integers(min_value=1, max_value=3))
    pts = [(x0, y0)]
    for _ in range(k - 1):
        ang = draw(st.floats(0.0, 2.0 * np.pi))
        ln = draw(st.floats(0.2, 1.5)) * scale
        x, y = pts[-1]
        pts.append((x + ln * np.cos(ang), y + ln * np.sin(ang)))
    return pts[0] if k == 1 else pts


@st.composite
def heaps(draw, cells=48, carve=True, supports=True, closure=None):
    """A heap poured by 1-3 pours (points or 2-3 vertex paths within a couple of heights of
    each other, heights 0.3..1.2), then optionally truncated, gently excavated (walls no
    steeper than 25 degrees, gentler than the grains' repose) and given one rigid box that
    meets its material (on the base or buried, under the first source)."""
    if closure is None:
        sand = rp.Material(draw(HEAP_ANGLES))
        closure = draw(st.sampled_from([rp.FPA, rp.BCC]))(sand)
    n = draw(st.integers(min_value=1, max_value=3))
    h0 = draw(st.floats(0.3, 1.2))
    centre = (draw(st.floats(-1.0, 1.0)), draw(st.floats(-1.0, 1.0)))
    first = draw(heap_sources(centre, 0.5))
    heap = (
        rp.Heap.cone(closure, h0, at=first, cells=cells)
        if isinstance(first, tuple)
        else rp.Heap.stockpile(closure, first, h0, cells=cells)
    )
    for _ in range(n - 1):
        heap = heap.pour(draw(heap_sources(centre, 2.0 * h0)), draw(st.floats(0.3, 1.2)))
    if carve and draw(st.booleans()):
        heap = heap.truncate(draw(st.floats(0.6, 0.95)) * heap.top)
    if carve and draw(st.booleans()):
        cx, cy = heap.history.pours[0].source.vertices[0]
        a = draw(st.floats(0.1, 0.4)) * h0
        b = draw(st.floats(0.1, 0.4)) * h0
        hc = float(heap.surface(cx, cy))
        wall = draw(st.floats(10.0, min(25.0, closure.material.phi_deg - 5.0)))
        heap = heap.excavate(
            [(cx - a, cy - b), (cx + a, cy - b), (cx + a, cy + b), (cx - a, cy + b)],
            floor=draw(st.floats(0.3, 0.8)) * hc,
            wall_deg=wall,
        )
    if supports and draw(st.booleans()):
        cx, cy = heap.history.pours[0].source.vertices[0]
        hc = float(heap.surface(cx, cy))  # > 0: the box meets the material there
        z0 = draw(st.one_of(st.just(0.0), st.floats(0.05, 0.5).map(lambda f: f * hc)))
        z1 = z0 + draw(st.floats(0.1, 0.4)) * hc
        a = draw(st.floats(0.05, 0.3)) * h0
        if draw(st.booleans()):  # a tunnel running out under the foot
            box = (cx - 10.0 * h0, cy - a, z0, cx + 10.0 * h0, cy + a, z1)
        else:
            box = (cx - a, cy - a, z0, cx + a, cy + a, z1)
        heap = heap.with_supports(rp.Support3D(box))
    return heap
