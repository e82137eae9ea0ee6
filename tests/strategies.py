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


@st.composite
def carved_piles(draw, closure=None, min_knots=3, max_knots=12):
    closure = draw(closures()) if closure is None else closure
    height = draw(st.floats(min_value=0.3, max_value=3.0))
    apex = draw(st.floats(min_value=-2.0, max_value=2.0))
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
    ys = np.empty_like(xs)
    k = int(np.searchsorted(xs, apex))
    ys[k] = y_apex
    for i in range(k + 1, xs.size):  # walk right from the centreline
        lo, hi = slope_range(closure.right_medium)
        ys[i] = ys[i - 1] + draw(st.floats(lo, hi)) * (xs[i] - xs[i - 1])
    for i in range(k - 1, -1, -1):  # walk left
        lo, hi = slope_range(closure.left_medium)
        ys[i] = ys[i + 1] - draw(st.floats(lo, hi)) * (xs[i + 1] - xs[i])
    floor = -2.0 * height
    ys = np.maximum(ys, -height)  # below the base anyway; keeps the outline simple
    under = Polygon([(xs[0], floor), *zip(xs, ys), (xs[-1], floor)])
    cut = pile.polygon.intersection(under)
    parts = [
        g for g in shapely.get_parts(cut) if isinstance(g, Polygon) and g.area > 1e-6 * pile.area
    ]
    if not parts:
        parts = [pile.polygon]
    geom = parts[0] if len(parts) == 1 else MultiPolygon(parts)
    return pile, pile.carve(geom)


def mirror(geom, x0):
    return shapely.affinity.scale(geom, -1.0, 1.0, origin=(x0, 0.0))
