"""Straight oblique ridges marched on a grid turned along them (docs/heaps.rst, "Ridge
lines and the line of shear").

With ``kappa != 0`` the along-ridge shear gathers on the ridge line, which the march
resolves on cell faces (a ridge along a grid axis) but not on an oblique staircase of cells
(test_heap_oblique.py pins that raw march). The model is isotropic in plan, so
``HeapMarchSolver`` marches a heap whose ridge segments are all parallel (modulo 90
degrees) in a frame turned along them and turns the results back; ``align_grid=False``
keeps the raw march. What is checked here:

* the heap of the former strict xfail (36 degrees, 80 cells) is compressive;
* a ridge along x and the same ridge turned give the turned field at the turned points;
* random straight ridges carry their weight, with no horizontal force, compressive;
* heaps marched in the frame 0 are bit for bit the march on their own grid;
* the AccuracyWarning stays where no frame aligns the ridges, and only there;
* ``align_grid=False`` is the raw march.
"""

import contextlib
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import raypile as rp
from raypile.march.heap import march_heap

SAND = rp.Material(30)
FPA = rp.FPA(SAND)
M = rp.Medium3D.of(FPA)
R = 1.0 / np.tan(np.radians(30.0))  # the foot's distance from the source at height 1


def _ridge(deg, cells, half=1.5, height=1.0, centre=(0.0, 0.0), closure=FPA, **kw):
    a = np.radians(deg)
    e = half * np.array([np.cos(a), np.sin(a)])
    c = np.asarray(centre, float)
    return rp.Heap.stockpile(closure, [tuple(c - e), tuple(c + e)], height, cells=cells, **kw)


def _centres(heap):
    g = heap.grid
    return np.meshgrid(g.x, g.y)


@contextlib.contextmanager
def _no_accuracy_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", rp.AccuracyWarning)
        yield


# ---------------------------------------------------------------------- the former bug
# fixed: near the ends of an oblique ridge the march could not carry the line of
# along-ridge shear that the model puts on the ridge line (kappa = mu/2 < 0: that shear's
# characteristics converge onto the line from both sides, a Dirac line in the continuum);
# on an oblique staircase of cells its fluxes did not cancel and leaked about 1/dx into
# szz: min szz / peak -0.13 at 36 degrees on 80 cells; at 30 degrees -0.13, -0.26, -0.60 on
# 96, 128, 192 cells. A straight ridge is now marched on a grid turned along it, where the
# line lies on cell faces.
def test_fixed_an_oblique_stockpile_has_no_tension_under_its_ridge_ends():
    t = np.radians(36.0)
    heap = rp.Heap.stockpile(FPA, [(-np.cos(t), -np.sin(t)), (np.cos(t), np.sin(t))], 1.0, cells=80)
    with _no_accuracy_warning():
        X, Y = _centres(heap)
        szz = heap.base_stress(X, Y).szz
    assert heap.solver().frame == pytest.approx(36.0, abs=1e-12)
    assert np.nanmin(szz) > 0.0
    # the 2D section of the ridge peaks at 0.833 (Pile.normal), the march on 60 cells of
    # the frame at 0.798 (measured); the ends (half cones) press less
    assert np.nanmax(szz) < 0.85


@pytest.mark.parametrize("deg", [15.0, 30.0, 36.0, 45.0, -45.0, -30.0, 120.0, 135.0])
def test_the_frame_is_the_ridges_direction_by_the_smallest_turn(deg):
    heap = _ridge(deg, 32)
    s = heap.solver()
    want = (deg + 45.0) % 90.0 - 45.0 if abs(deg) != 45.0 else deg  # in [-45, 45]
    assert s.frame == pytest.approx(want, abs=1e-12)
    # the heap it marches: the ridge along x, cells no wider than the heap's own
    v = s.marched.history.pours[0].source.vertices
    d = v[1] - v[0]
    assert abs(d[1]) <= 1e-12 * abs(d[0]) or abs(d[0]) <= 1e-12 * abs(d[1])
    assert s.marched.grid.dx <= heap.grid.dx
    assert s.marched.with_resolution(s.marched.cells - 1).grid.dx > heap.grid.dx  # the fewest
    # the user's grid is kept for domain() (the raw march)
    assert np.array_equal(s.domain().grid.xe, heap.grid.xe)


def test_a_fixed_extent_is_turned_and_the_cells_kept_as_narrow():
    heap = _ridge(30.0, 40, extent=(-4.0, 4.0, -3.0, 3.0))
    s = heap.solver()
    assert s.frame == pytest.approx(30.0, abs=1e-12)
    # the bounding box of the window turned by -30 degrees: half-widths 4 cos + 3 sin and
    # 4 sin + 3 cos
    c, sn = np.cos(np.radians(30.0)), np.sin(np.radians(30.0))
    hx, hy = 4 * c + 3 * sn, 4 * sn + 3 * c
    np.testing.assert_allclose(s.marched.extent, (-hx, hx, -hy, hy), rtol=0, atol=1e-12)
    assert s.marched.grid.dx <= heap.grid.dx == pytest.approx(6.0 / 40)
    f = heap.base_force()
    assert f.fz == pytest.approx(heap.weight, rel=1e-9)
    assert heap.weight == pytest.approx(
        np.pi * R * R / 3 + R * 3.0, rel=1e-4
    )  # cone + section R H times L


# ---------------------------------------------------------------------- rotation symmetry
@pytest.mark.parametrize("deg", [15.0, 30.0, 36.0])
@pytest.mark.parametrize("about", [(0.0, 0.0), (0.7, -0.4)])
def test_a_turned_ridge_has_the_turned_field_of_the_ridge_along_x(deg, about):
    """The turned ridge is marched in the frame turned back (about the origin), on the
    fewest cells no wider than its own grid's. The ridge along x given that many cells has
    the same grid, relative to the ridge (aligned on the first vertex): the fields agree
    to rounding, measured up to 5.7e-13 of the peak in szz and 2.0e-13 and 4.4e-13 in the
    shears at 48 cells (1e-15 where no limiter branch flips), the forces to 2e-15."""
    turned = rp.Heap.stockpile(FPA, [(-1.5, 0.0), (1.5, 0.0)], 1.0, cells=48).rotated(
        deg, about=about
    )
    cells = turned.solver().marched.cells
    along_x = rp.Heap.stockpile(FPA, [(-1.5, 0.0), (1.5, 0.0)], 1.0, cells=cells)
    X, Y = _centres(along_x)
    b = along_x.base_stress(X, Y)
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    px, py = X - about[0], Y - about[1]
    bt = turned.base_stress(about[0] + c * px - s * py, about[1] + s * px + c * py)
    back = (bt.szz, c * bt.sxz + s * bt.syz, -s * bt.sxz + c * bt.syz)
    scale = np.nanmax(b.szz)
    for got, want in zip(back, (b.szz, b.sxz, b.syz)):
        # the footprint's mask differs only at the foot, where the turned point's surface
        # is rounding (the march is compared where both are finite)
        differ = np.isnan(got) != np.isnan(want)
        assert np.all(np.abs(along_x.surface(X, Y)[differ]) < 1e-12)
        ok = ~np.isnan(got) & ~np.isnan(want)
        np.testing.assert_allclose(got[ok], want[ok], rtol=0, atol=1e-11 * scale)
    f, ft = along_x.base_force(), turned.base_force()
    assert ft.fz == pytest.approx(f.fz, rel=1e-13)
    assert turned.weight == pytest.approx(along_x.weight, rel=1e-13)
    assert abs(ft.fx) < 1e-14 * f.fz and abs(ft.fy) < 1e-14 * f.fz


def test_inside_a_turned_ridge_the_stress_is_the_turned_stress():
    """Interior fields go through the frame as well (a march that records the points)."""
    turned = _ridge(30.0, 40)
    along_x = _ridge(0.0, turned.solver().marched.cells)
    rng = np.random.default_rng(3)
    x = rng.uniform(-2.0, 2.0, 60)
    y = rng.uniform(-0.8, 0.8, 60)
    z = rng.uniform(0.0, 0.6, 60) * along_x.surface(x, y)
    st0 = along_x.stress(x, y, z)
    c, s = np.cos(np.radians(30.0)), np.sin(np.radians(30.0))
    st1 = turned.stress(c * x - s * y, s * x + c * y, z)
    ok = np.isfinite(st0.szz) & np.isfinite(st1.szz)
    assert ok.sum() > 30
    scale = np.nanmax(st0.szz)
    np.testing.assert_allclose(st1.szz[ok], st0.szz[ok], rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(
        (c * st1.sxz + s * st1.syz)[ok], st0.sxz[ok], rtol=0, atol=1e-11 * scale
    )
    np.testing.assert_allclose(
        (-s * st1.sxz + c * st1.syz)[ok], st0.syz[ok], rtol=0, atol=1e-11 * scale
    )
    # and on the base, the interior march ends on the base fields
    b = turned.base_stress(x, y)
    on = turned.stress(x, y, np.zeros_like(x))
    np.testing.assert_allclose(on.szz, b.szz, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(on.sxz, b.sxz, rtol=1e-12, atol=1e-15)


# ---------------------------------------------------------------------- random ridges
oblique_angles = st.floats(1.5, 88.5).flatmap(lambda a: st.sampled_from([a, -a, a + 90.0]))


@settings(max_examples=12, deadline=None)
@given(
    oblique_angles,
    st.floats(0.4, 1.4),
    st.floats(0.3, 2.0),
    st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)),
)
def test_random_straight_ridges_in_their_frame_balance_and_press(deg, height, half, centre):
    heap = _ridge(deg, 32, half=half, height=height, centre=centre)
    with _no_accuracy_warning():
        f = heap.base_force()
    assert heap.solver().frame != 0.0
    w = heap.weight
    # conservative: the discrete weight arrives at the base, and the shear sums (which
    # start at 0 and only move between cells) stay 0 to rounding in the frame and turned
    assert f.fz == pytest.approx(w, rel=1e-9)
    assert abs(f.fx) <= 1e-13 * w and abs(f.fy) <= 1e-13 * w
    X, Y = _centres(heap)
    szz = heap.base_stress(X, Y).szz
    assert np.nanmin(szz) >= -1e-9 * np.nanmax(szz)
    cells = heap.solver().result.szz
    assert cells.min() >= -1e-9 * cells.max()


# ---------------------------------------------------------------------- frame 0
def _frame_zero_heaps(**kw):
    ridge = rp.Heap.stockpile(FPA, [(-1.5, 0.0), (1.5, 0.0)], 1.0, cells=40, **kw)
    tunnel = rp.Support3D((-3.0, -0.2, 0.0, 3.0, 0.2, 0.25))
    box = rp.Support3D((-0.2, -0.2, 0.2, 0.2, 0.2, 0.4))
    no_cross = rp.Medium3D(M.eta, M.mu, kappa=0.0, phi_deg=30.0)
    return {
        "cone": rp.Heap.cone(FPA, 1.0, cells=40, **kw),
        "aligned ridge": ridge,
        "ridge with a tunnel": ridge.with_supports(tunnel),
        "oblique ridge without cross coupling": _ridge(30.0, 40, closure=no_cross, **kw),
        "oblique ridge with a buried box": _ridge(30.0, 40, **kw).with_supports(box),
    }


@pytest.mark.filterwarnings("ignore:a ridge line of this heap:raypile.AccuracyWarning")
@pytest.mark.parametrize("name", list(_frame_zero_heaps()))
def test_heaps_of_frame_zero_are_the_march_on_their_own_grid_bit_for_bit(name):
    """The cone, the aligned ridge (with a tunnel or not) and the oblique ridges that are
    not turned (kappa = 0, a support) give the march of their own domain, unchanged."""
    heap = _frame_zero_heaps()[name]
    s = heap.solver()
    assert s.frame == 0.0 and s.marched is heap
    raw = march_heap(s.domain(), rho_g=heap.rho_g)
    X, Y = _centres(heap)
    b = heap.base_stress(X, Y)
    inside = np.isfinite(b.szz)
    # at the cell centres the bilinear interpolation returns the cell values
    for got, want in zip((b.szz, b.sxz, b.syz), (raw.szz, raw.sxz, raw.syz)):
        assert np.array_equal(got[inside], want[inside])
    assert heap.base_force() == raw.base_force()
    # align_grid=False changes nothing here either
    off = _frame_zero_heaps(align_grid=False)[name]
    bo = off.base_stress(X, Y)
    for got, want in zip((bo.szz, bo.sxz, bo.syz, bo.error), (b.szz, b.sxz, b.syz, b.error)):
        assert np.array_equal(got, want, equal_nan=True)
    assert off.weight == heap.weight


# ---------------------------------------------------------------------- the warning
@pytest.mark.parametrize(
    "make, why",
    [
        (lambda: rp.Heap.stockpile(FPA, rp.arc((0, 0), 3.0, -60, 60), 1.0, cells=32), "bend"),
        (lambda: rp.Heap.stockpile(FPA, [(-1.5, 0), (0, 0), (1, 1)], 1.0, cells=32), "bend"),
        (
            lambda: _ridge(30.0, 32).with_supports(rp.Support3D((-0.2, -0.2, 0.2, 0.2, 0.2, 0.4))),
            "supports",
        ),
        (lambda: _ridge(30.0, 32).pour([(0.0, 1.0), (1.0, 1.5)], 0.6), "bend"),  # not parallel
        (lambda: _ridge(30.0, 32, align_grid=False), "align_grid=False"),
    ],
)
def test_the_warning_stays_where_no_frame_aligns_the_ridges(make, why):
    heap = make()
    with pytest.warns(rp.AccuracyWarning, match="a ridge line of this heap") as rec:
        heap.base_force()
    assert why in str(rec[0].message)
    assert rec[0].filename == __file__
    assert heap.solver().frame == 0.0


@pytest.mark.parametrize(
    "make",
    [
        lambda: _ridge(30.0, 32),
        lambda: _ridge(-63.0, 32),
        # parallel pours (one direction modulo 90 degrees) and a cone beside them
        lambda: (
            _ridge(30.0, 32)
            .pour([(0.0, 1.2), (1.0 * np.cos(np.radians(30)), 1.2 + np.sin(np.radians(30)))], 0.6)
            .pour(
                [
                    (1.0, -0.6),
                    (1.0 - 0.5 * np.sin(np.radians(30)), -0.6 + 0.5 * np.cos(np.radians(30))),
                ],
                0.5,
            )
            .pour((-1.0, 0.8), 0.7)
        ),
    ],
)
def test_no_warning_for_parallel_ridges_marched_in_their_frame(make):
    heap = make()
    with _no_accuracy_warning():
        f = heap.base_force()
        heap.base_stress([0.0], [0.0])
    assert heap.solver().frame != 0.0
    assert f.fz == pytest.approx(heap.weight, rel=1e-9)


# ---------------------------------------------------------------------- the raw march
def test_align_grid_false_is_the_raw_march():
    heap = _ridge(36.0, 48, align_grid=False)
    s = heap.solver()
    with pytest.warns(rp.AccuracyWarning, match="36 degrees to the plan grid"):
        res = s.result
    raw = march_heap(s.domain())
    for got, want in zip((res.szz, res.sxz, res.syz), (raw.szz, raw.sxz, raw.syz)):
        assert np.array_equal(got, want)
    assert s.frame == 0.0 and np.array_equal(s.domain().grid.xe, heap.grid.xe)
    # it keeps the old march's tension at the ridge's ends (docs/heaps.rst: on 96 cells and
    # more it grows), where the default turns the grid
    assert not heap.align_grid and _ridge(36.0, 48).align_grid
    # it is kept through the heap's methods
    assert not heap.pour((2.0, 2.0), 0.4).rotated(10.0).with_resolution(40).align_grid


def test_align_grid_must_be_a_bool():
    with pytest.raises(rp.InputTypeError, match="align_grid must be True or False"):
        _ridge(30.0, 32, align_grid="yes")
    with pytest.raises(TypeError):
        _ridge(30.0, 32, align_grid=1)


@pytest.mark.filterwarnings("ignore:a ridge line of this heap:raypile.AccuracyWarning")
def test_a_face_that_cannot_stand_is_named_in_the_users_frame():
    """The turned heap's march refuses a vertical cut across the ridge, as the raw march
    does; the point it names is turned back into the heap's frame: measured 0.27 (two
    cells of the raw march) from the raw march's point, where the frame's own coordinates
    of it lie 0.62 away."""
    a = np.radians(30.0)
    e = np.array([np.cos(a), np.sin(a)])
    heaps = [_ridge(30.0, 40, align_grid=g).cut(tuple(0.8 * e), tuple(e)) for g in (True, False)]
    assert heaps[0].solver().frame == pytest.approx(30.0)
    where, text = [], []
    for heap in heaps:
        with pytest.raises(rp.InadmissibleShapeError, match="cannot stand") as exc:
            heap.base_force()
        where.append(exc.value.where)
        text.append(str(exc.value))
    (x, y, z), (xr, yr, zr) = where
    assert f"near ({x:.4g}, {y:.4g}, z = {z:.4g})" in text[0]
    assert np.hypot(x - xr, y - yr) < 3.0 * heaps[1].grid.dx
    assert abs(z - zr) < 2.0 * heaps[1].grid.dx


# ---------------------------------------------------------------------- the grid's placement
def _cone_then_ridge(deg, cells):
    """A low cone poured first, then a ridge through the origin at ``deg`` degrees: the
    heap's own grid is placed on the cone's apex, not on the ridge."""
    m = rp.geometry.plan.rotation(deg)
    apex, end = m @ np.array([-2.5, 1.03]), m @ np.array([1.5, 0.0])
    return rp.Heap.cone(FPA, 0.5, at=tuple(apex), cells=cells).pour([tuple(-end), tuple(end)], 1.0)


def test_the_turned_grid_puts_a_later_ridge_on_cell_faces():
    """In the frame the grid is placed on the first ridge's vertex: the ridge line y = 0 of
    the turned heap lies on cell faces, and the heap is compressive (measured max 0.814 on
    128 cells of the frame, the lone ridge's 0.813)."""
    heap = _cone_then_ridge(30.0, 192)
    s = heap.solver()
    assert s.frame == pytest.approx(30.0)
    g = s.frame_grid
    assert g.dx <= heap.grid.dx
    k = (0.0 - g.ye[0]) / g.dx
    assert abs(k - round(k)) < 1e-9
    szz = s.result.szz
    assert szz.min() >= -1e-9 * szz.max() and szz.max() < 0.83


# fixed: a ridge along x whose line was not on cell faces (a later pour: the grid was
# placed on the first pour's apex) had tension and overshoot growing as the cells shrink,
# like an oblique ridge: min szz / max -0.30 and max 1.54 on 128 cells (ridge line 0.66 of
# a cell off a face), -0.52 and 2.42 on 192 (0.49 off). The grid is now placed on the
# first ridge's vertex (Heap.ridge_vertex, HeapGrid.placed), on the coarse grid's faces
# too: measured min 0, max 0.8125 and 0.8180 (the lone ridge's 0.8132 and 0.8180).
@pytest.mark.parametrize("cells", [128, 192])
def test_fixed_a_later_ridge_along_x_runs_on_cell_faces(cells):
    heap = _cone_then_ridge(0.0, cells)
    assert heap.solver().frame == 0.0
    g = heap.grid
    for grid in (g, g.coarsened()):
        off = (0.0 - grid.ye[0]) / grid.dx
        assert abs(off - round(off)) < 1e-9
    szz = heap.solver().result.szz
    assert szz.min() >= -1e-9 * szz.max()
    assert szz.max() < 0.83
