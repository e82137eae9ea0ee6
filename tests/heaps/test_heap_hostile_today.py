"""A hostile pass over the day's changes to the 3D heap march (supports' levels, their top
load by area and the weight beside them, the Lax-Friedrichs vertices, the grid placed on the
first ridge vertex, the turned frame of parallel oblique ridges, the tension warning).

What holds is pinned with the numbers measured (in the comments); each bug found is a
strict xfail whose reason says what is wrong and where. The exact routes are the 2D pile
with a culvert (rays) for a tunnel along a ridge, and symmetry: a heap and a box both
symmetric about a plane have a symmetric field and no horizontal force on the box.
"""

import functools
import math
import re
import warnings

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import raypile as rp

SAND = rp.Material(30)
FPA = rp.FPA(SAND)


def _balance(heap):
    """``(vertical, horizontal)`` misfit of base + supports against the weight (relative)."""
    b = heap.base_force()
    fs = [heap.support_force(i) for i in range(len(heap.supports))]
    w = heap.weight
    vertical = (b.fz + sum(f.fz for f in fs)) / w - 1.0
    horizontal = max(abs(b.fx + sum(f.fx for f in fs)), abs(b.fy + sum(f.fy for f in fs))) / w
    return vertical, horizontal


def _ridge():
    return rp.Heap.stockpile(FPA, [(-1.5, 0.0), (1.5, 0.0)], 1.0, cells=48)


def _sharing():
    """Two boxes that share a column of cells (their common edge 0.3 of a cell past a
    centre), the second buried (zmin = 0.05) and taller: they enter at different levels."""
    h = _ridge()
    dx = h.grid.dx
    xm = h.grid.x[np.argmin(np.abs(h.grid.x - 0.3))] + 0.3 * dx
    return h.with_supports(
        rp.Support3D((-0.5, -0.23, 0.0, xm, 0.27, 0.2)),
        rp.Support3D((xm, -0.23, 0.05, 0.9, 0.27, 0.35)),
    )


def _symmetric_cone():
    """A cone whose apex (0, 0) is a cell centre: a fixed extent with an odd cell count
    (cells of 0.1); the cone and a box centred on x = 0 are symmetric in x."""
    return rp.Heap.cone(FPA, 1.0, cells=61, extent=(-3.05, 3.05, -3.05, 3.05))


# ---------------------------------------------------------------- balance: what holds
def test_boxes_sharing_a_cell_at_different_levels_balance_to_rounding():
    # measured: vertical 0.0, horizontal 1.4e-17 of the weight; loads 0.2476 and 0.2069
    heap = _sharing()
    v, h = _balance(heap)
    assert abs(v) < 1e-12 and h < 1e-12
    assert all(heap.support_force(i).fz > 0 for i in range(2))


def test_a_box_taller_than_the_heap_and_out_past_the_grid_balances():
    # the box reaches z = 5 (the heap is 1 high) and x = 9 (the grid ends near x = 2.6):
    # measured vertical 0.0; its load 0.263
    heap = _ridge().with_supports(rp.Support3D((1.0, -0.2, 0.0, 9.0, 0.2, 5.0)))
    assert heap.grid.xe[-1] < 9.0
    v, h = _balance(heap)
    assert abs(v) < 1e-12 and h < 1e-12
    assert 0 < heap.support_force(0).fz < heap.weight


_box = st.tuples(
    st.floats(-2.2, 1.5),
    st.floats(-2.2, 1.5),
    st.floats(0.02, 1.5),
    st.floats(0.02, 1.5),
    st.sampled_from([0.0, 0.07, 0.31]),
    st.floats(0.02, 1.3),
)


@pytest.mark.slow
@settings(max_examples=12, deadline=None)
@given(which=st.integers(0, 2), spec=st.lists(_box, min_size=1, max_size=3))
def test_random_boxes_keep_both_balances_to_rounding(which, spec):
    """Boxes anywhere (thin ones, buried ones, ones out past the foot or the grid, several
    entering at one level or at several): base + supports carry the weight and no net
    horizontal force. Measured on 40 such heaps (cells=40): worst 3.3e-16 and 2.7e-17."""
    heap = [
        rp.Heap.cone(FPA, 1.0, cells=32),
        rp.Heap.stockpile(FPA, [(-1, 0.1), (1, 0.1)], 1.0, cells=32),
        rp.Heap.cone(FPA, 1.0, cells=32).pour((0.9, 0.4), 0.8),
    ][which]
    boxes = []
    for x0, y0, w, d, z0, zh in spec:
        b = rp.Support3D((x0, y0, z0, x0 + w, y0 + d, z0 + zh))
        if not any(b.overlaps(o) for o in boxes):
            boxes.append(b)
    try:
        heap = heap.with_supports(*boxes)
    except rp.InvalidInputError:  # a box that misses the heap: refused, nothing to check
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rp.AccuracyWarning)  # tall boxes by an apex: tension
        v, h = _balance(heap)
    assert abs(v) < 1e-12 and h < 1e-12
    assert all(heap.support_force(i).fz > -1e-12 for i in range(len(boxes)))


# ------------------------------------------------------- a box edge sliding across a cell
@functools.cache
def _slide():
    """The middle metre of a tunnel under a ridge (64 cells, three touching boxes as in
    test_heap_independent.py), its upper edge slid from 0.3 to 0.8 of a cell past a cell
    face (across the cell's centre at 0.5): the march's load per unit length and the 2D
    culvert's."""
    heap = rp.Heap.stockpile(FPA, path=[(-2, 0), (2, 0)], height=1.0, cells=64)
    dx, xe, ye = heap.grid.dx, heap.grid.xe, heap.grid.ye
    a, b = xe[np.argmin(np.abs(xe + 0.5))], xe[np.argmin(np.abs(xe - 0.5))]
    face = ye[np.argmin(np.abs(ye - 0.25))]
    march, exact, bal = [], [], []
    for t in (0.3, 0.4, 0.5, 0.6, 0.7, 0.8):
        top = face + t * dx
        boxes = [(-4.0, a), (a, b), (b, 4.0)]
        h = heap.with_supports(*(rp.Support3D((u, -face, 0.0, v, top, 0.2)) for u, v in boxes))
        culvert = rp.Support(shapely.box(-face, 0.0, top, 0.2))
        exact.append(rp.Pile.normal(FPA, 1.0).with_supports(culvert).support_force(0).fz)
        march.append(h.support_force(1).fz / (b - a))
        bal.append(_balance(h)[0])
    return np.array(march), np.array(exact), np.array(bal)


@pytest.mark.slow
def test_a_sliding_box_edge_keeps_the_load_monotone_and_near_the_2d_culvert():
    # measured march/2D - 1: -0.0038 -0.0063 -0.0071 +0.0080 +0.0052 +0.0043 (64 cells)
    march, exact, bal = _slide()
    assert np.all(np.diff(march) > 0)
    assert np.max(np.abs(march / exact - 1)) < 1.7e-2  # docs/heaps.rst: 1-1.7% on 64-128
    assert np.max(np.abs(bal)) < 1e-12


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="the load on a box jumps when its edge crosses a cell centre: increments of "
    "0.00269, 0.00206, 0.00269 per 0.1 cell, then 0.00807 from 0.5 to 0.6 of a cell (3.4 "
    "times; the 2D culvert's grow 0.0029-0.0030 each), the relative error going from -0.71 "
    "% to +0.80 %. The top load is by area (march/heap.py enter) but the side flux is "
    "absorbed at whole cells (HeapDomain.absorbing counts cells by their centres), so the "
    "box's absorbing side moves by a whole cell as the edge crosses the centre.",
)
def test_the_load_grows_smoothly_as_a_box_edge_crosses_a_cell_centre():
    march, exact, _ = _slide()
    inc = np.diff(march)
    assert inc.max() < 1.6 * np.median(inc)


# ------------------------------------------------------------------ boxes under a cell
# bug found by the hostile pass: a box less than a cell wide that holds no cell centre
# carries nothing: a box 0.9 of a cell wide (x), 0.8 long, 0.2 high beside the apex of a
# cone on cells of 0.1 takes fz = 0.0 centred on a cell face and 0.0885 moved by 0.05 of a
# cell (0.0908 centred on a cell centre). HeapDomain.box_cells (march/heap.py) is empty,
# so march_heap's `hits` never fire and `enter` never takes its top's load by area, while
# material_below still removes its weight. fixed: such a box is marched in the cells it
# covers most.
def test_a_box_between_cell_centres_carries_its_load():
    cone = _symmetric_cone()
    dx = cone.grid.dx
    loads = []
    for c in (0.5 * dx, 0.55 * dx):
        h = cone.with_supports(rp.Support3D((c - 0.45 * dx, -0.4, 0.0, c + 0.45 * dx, 0.4, 0.2)))
        loads.append(h.support_force(0).fz)
        assert abs(_balance(h)[0]) < 1e-12  # measured 0.0 and -1.1e-16: balance holds
    assert loads[0] == pytest.approx(loads[1], rel=0.1)


# bug found by the hostile pass: a box thinner than a cell centred on a cell centre of a
# symmetric heap breaks the symmetry: 0.2 of a cell wide on the axis of a cone (cells of
# 0.1), the box's fx is 7.8e-3 (fz 0.081; 0 by symmetry) and szz at -dx, +dx is 0.148 and
# 0.0995. HeapDomain._moves (march/heap.py) sends the part of a counted cell beside the
# box to ONE neighbour, np.argmax over (left, right, below, above): on a tie (or a
# rounding residue) always the left one. So mirror images are not mirrored either. fixed:
# the part beyond each edge goes to the neighbour beyond it, by the area of its strip.
def test_a_thin_box_on_a_symmetric_heap_has_a_symmetric_field():
    cone = _symmetric_cone()
    dx = cone.grid.dx
    h = cone.with_supports(rp.Support3D((-0.1 * dx, -0.4, 0.0, 0.1 * dx, 0.4, 0.2)))
    f = h.support_force(0)
    assert abs(f.fx) < 1e-9 * f.fz
    s = h.base_stress([-dx, dx], [0.0, 0.0]).szz
    assert s[0] == pytest.approx(s[1], rel=1e-9)


def test_a_box_more_than_a_cell_wide_on_a_symmetric_heap_has_a_symmetric_field():
    # 1.6 cells wide: measured fx 1.1e-16 (fz 0.1068), szz at +-dx 0.08559 both
    cone = _symmetric_cone()
    dx = cone.grid.dx
    h = cone.with_supports(rp.Support3D((-0.8 * dx, -0.4, 0.0, 0.8 * dx, 0.4, 0.2)))
    f = h.support_force(0)
    assert abs(f.fx) < 1e-12 * f.fz
    s = h.base_stress([-dx, dx, -3 * dx], [0.0, 0.0, 0.0]).szz
    assert s[0] == pytest.approx(s[1], rel=1e-9)


# ---------------------------------------------------------- turning heaps with supports
def test_a_mirrored_heap_with_shared_cells_has_the_same_loads():
    # measured -2.2e-16 and 0.0 relative
    heap = _sharing()
    m = heap.mirrored("y")
    for i in range(2):
        assert m.support_force(i).fz == pytest.approx(heap.support_force(i).fz, rel=1e-12)


def test_a_quarter_turn_of_a_heap_with_supports_turns_the_loads_to_the_splitting_error():
    # rotated(-90) (accepted; +90 is refused, below): loads -9.5e-4 and +4.5e-4 apart
    # relative, the split sweeps' order (x then y) swapped; balance 0.0
    heap = _sharing()
    r = heap.rotated(-90)
    for i in range(2):
        assert r.support_force(i).fz == pytest.approx(heap.support_force(i).fz, rel=2e-3)
    assert abs(_balance(r)[0]) < 1e-12


# bug found by the hostile pass: rotated(90), (180), (270), (450) of a heap with two boxes
# that touch (x = 0.1 shared) is refused as 'support 1 ... overlaps support 0':
# bodies/heap.py rotated uses rotation(a) (cos 90 = 6e-17, sin 180 = 1.2e-16), so the
# turned corners differ by an ulp and Support3D.overlaps sees an overlap. Touching boxes
# are the documented way to read a tunnel's middle. fixed: quarter turns use the exact
# matrix (np.rint).
@pytest.mark.parametrize("deg", [90, 180, 270, 450])
def test_a_heap_with_touching_boxes_turns_by_quarter_turns(deg):
    heap = _ridge().with_supports(
        rp.Support3D((-0.5, -0.2, 0.0, 0.1, 0.2, 0.2)),
        rp.Support3D((0.1, -0.2, 0.0, 0.7, 0.2, 0.2)),
    )
    heap.rotated(deg)


# --------------------------------------------------------------- refusals and frames
# bug found by the hostile pass: Heap.stress (and upsilon with z) on a heap with a
# vertical cut returns numbers (szz 0.286 at (0, 0, 0.2), cells=48) where base_force
# refuses it with InadmissibleShapeError: HeapMarchSolver._march (solvers/heap.py) runs
# _check_leak only when probes is None, and fields() marches with probes without ever
# computing result, so neither the refusal nor the AccuracyWarnings come. fixed: fields()
# runs the heap's own march (with its checks) first.
def test_stress_inside_a_heap_that_cannot_stand_is_refused():
    cut = rp.Heap.cone(FPA, 1.0, cells=48).cut((0.3, 0.0), (1.0, 0.0))
    with pytest.raises(rp.InadmissibleShapeError):
        cut.stress([0.0], [0.0], [0.2])


def test_a_vertical_cut_across_a_turned_ridge_is_refused_at_a_point_of_the_users_frame():
    # the ridge (0, 0)-(2, 1) is marched in a frame turned by 26.57 degrees; the point
    # named lies off the material beyond the cut (measured 0.19 past its plane, surface
    # 0; on the heap's own grid, align_grid=False, 0.13 past it)
    d = np.array([2.0, 1.0]) / math.sqrt(5.0)
    ridge = rp.Heap.stockpile(FPA, [(0, 0), (2, 1)], 1.0, cells=48)
    cut = ridge.cut((1.5, 0.75), tuple(d))
    assert cut.solver().frame == pytest.approx(math.degrees(math.atan2(1, 2)), abs=1e-9)
    with pytest.raises(rp.InadmissibleShapeError) as e:
        cut.base_force()
    x, y, _ = e.value.where
    beyond = (x - 1.5) * d[0] + (y - 0.75) * d[1]
    assert 0.0 < beyond < 0.3
    assert cut.surface(x, y) == 0.0
    assert abs(-d[1] * x + d[0] * y) < 0.2  # near the ridge line, in the user's frame


def test_with_resolution_keeps_align_grid():
    off = rp.Heap.stockpile(FPA, [(0, 0), (2, 1)], 1.0, cells=32, align_grid=False)
    assert off.with_resolution(40).align_grid is False
    assert off.with_resolution(40).solver().frame == 0.0
    on = rp.Heap.stockpile(FPA, [(0, 0), (2, 1)], 1.0, cells=32).with_resolution(40)
    assert on.solver().frame == pytest.approx(26.565051177, abs=1e-8)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_boxes_are_refused(bad):
    with pytest.raises(rp.NonFiniteInputError):
        rp.Support3D((0.0, 0.0, 0.0, bad, 1.0, 0.2))


# ----------------------------------------------------------------------------- warnings
def _accuracy_warnings(heap):
    with warnings.catch_warnings(record=True) as ws:
        warnings.simplefilter("always")
        heap.base_force()
        heap.base_force()
        heap.base_stress([0.1], [0.2])
        for i in range(len(heap.supports)):
            heap.support_force(i)
    return [w for w in ws if issubclass(w.category, rp.AccuracyWarning)]


def test_a_heap_in_tension_warns_once_naming_its_minimum():
    # a cone with a box 0.8 high, 0.013 beside its apex: min szz -0.203 of the maximum
    # 0.598 on 64 cells (-0.007 on 40, -0.53 on 96; with kappa = 0, -0.03 on 64)
    heap = rp.Heap.cone(FPA, 1.0, cells=64).with_supports(
        rp.Support3D((0.0127, -0.354, 0.0, 0.645, 0.682, 0.797))
    )
    ws = _accuracy_warnings(heap)
    assert len(ws) == 1
    msg = str(ws[0].message)
    ratio, top, x, y = map(
        float,
        re.search(
            r"szz = (\S+) of its maximum \((\S+)\) near \(x, y\) = \((\S+), (\S+)\)", msg
        ).groups(),
    )
    res = heap.solver().result
    assert ratio == pytest.approx(res.szz.min() / res.szz.max(), abs=1e-3)
    assert ratio < -1e-3
    assert top == pytest.approx(res.szz.max(), rel=1e-3)
    # the named point is the cell of the minimum
    j, i = np.unravel_index(np.argmin(res.szz), res.szz.shape)
    assert abs(x - res.grid.x[i]) < 1e-3 and abs(y - res.grid.y[j]) < 1e-3


@pytest.mark.parametrize(
    "make",
    [
        lambda: rp.Heap.cone(FPA, 1.0, cells=48),
        lambda: rp.Heap.cone(rp.BCC(SAND), 1.0, cells=48),
        lambda: rp.Heap.stockpile(FPA, [(0, 0), (2, 1)], 1.0, cells=48),  # turned frame
        lambda: rp.Heap.cone(FPA, 1.0, cells=48).truncate(0.6),
        lambda: rp.Heap.cone(FPA, 1.0, cells=48).cut((0.3, 0), (1, 0), face_deg=25),
        lambda: rp.Heap.stockpile(FPA, [(-1, 0), (1, 0)], 1.0, cells=48).excavate(
            [(-0.3, -0.3), (0.3, -0.3), (0.3, 0.3), (-0.3, 0.3)], depth=0.5, wall_deg=25
        ),
        # a loaded BCC layer: min szz -1.28 of its maximum (the ring: the model's)
        lambda: rp.Heap.layer(
            rp.BCC(SAND),
            0.5,
            (-2, 2, -2, 2),
            load=lambda x, y: np.exp(-(x * x + y * y) / 0.0625),
            cells=48,
        ),
    ],
    ids=["cone", "bcc-cone", "oblique-ridge", "truncated", "gentle-cut", "excavated", "bcc-layer"],
)
def test_compressive_heaps_and_loaded_layers_never_warn(make):
    assert _accuracy_warnings(make()) == []
