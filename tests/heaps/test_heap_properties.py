"""Properties of 3D heaps (issue 21) that hold whatever the heap: the base and the supports
carry the weight, the stress is NaN exactly off the footprint, the weight is the volume,
and the field follows the heap when it is mirrored or rotated.

The march is conservative, so force balance holds to rounding. Mirror images are exact up
to rounding: a mirrored heap gets the mirrored grid (the grid is aligned on the first
source vertex and padded symmetrically), and the scheme treats left and right alike. A
rotation by 90 degrees swaps the x and y sweeps, which the split scheme alternates, so it
holds to the splitting error; other angles turn the grid under the heap and hold to the
grid orientation error. The tolerances below are measured, and say why.

Fields are compared at the cell centres of the march's grid (``heap.grid``): there the
bilinear interpolation of ``base_stress`` returns the cell values, so nothing but the
march is compared.

The strict xfails at the end are bugs found here (reported with them); the property
tests skip (``assume(False)``) the heaps two of those bugs refuse, so they test every
other heap the engine accepts (see ``_solved``).
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from strategies import heaps

import raypile as rp

# oblique ridges here on purpose: their warning is tested in test_heap_oblique.py
pytestmark = pytest.mark.filterwarnings("ignore:a ridge line of this heap:raypile.AccuracyWarning")

SAND = rp.Material(30)
FPA = rp.FPA(SAND)
R = 1.0 / np.tan(np.radians(30.0))  # the foot's distance from the source at height 1


def _centres(heap):
    g = heap.grid
    return np.meshgrid(g.x, g.y)


def _solved(heap):
    """``heap.base_force()`` (every random heap is solved: no example is skipped)."""
    return heap.base_force()


def _balance(heap):
    f = heap.base_force()
    fx, fy, fz = f.fx, f.fy, f.fz
    for i in range(len(heap.supports)):
        s = heap.support_force(i)
        fx, fy, fz = fx + s.fx, fy + s.fy, fz + s.fz
    return fx, fy, fz


def _under_a_support(heap, x, y):
    """Plan points covered by a support resting on the base (no base stress there)."""
    out = np.zeros(np.shape(x), dtype=bool)
    for s in heap.supports:
        x0, y0, z0, x1, y1, _ = s.box
        if z0 == 0.0:
            out |= (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
    return out


# ---------------------------------------------------------------------- balance, footprint
@pytest.mark.slow
@settings(max_examples=12)
@given(heaps())
def test_random_heaps_carry_their_weight_and_are_nan_exactly_off_the_footprint(heap):
    _solved(heap)
    fx, fy, fz = _balance(heap)
    w = heap.weight
    # the march is conservative: what it adds, the base and the supports absorb, to
    # rounding of the sums (about 1e-15 of the weight per cell; 1e-9 is the house bound)
    assert fz == pytest.approx(w, rel=1e-9)
    assert abs(fx) <= 1e-9 * w and abs(fy) <= 1e-9 * w
    # NaN exactly where there is no material on the base: off the footprint, and under a
    # support that rests on the base; finite everywhere else
    X, Y = _centres(heap)
    rng = np.random.default_rng(0)
    x0, y0, x1, y1 = heap.bounds
    x = np.concatenate([X.ravel(), rng.uniform(x0, x1, 500)])
    y = np.concatenate([Y.ravel(), rng.uniform(y0, y1, 500)])
    b = heap.base_stress(x, y)
    off = (heap.surface(x, y) <= 0.0) | _under_a_support(heap, x, y)
    for field in (b.szz, b.sxz, b.syz, b.sxx, b.syy, b.sxy):
        assert np.array_equal(np.isnan(field), off)


def test_a_cone_on_a_buried_box_and_a_tunnel_carry_the_weight():
    heap = rp.Heap.cone(FPA, 1.0, cells=48).with_supports(
        rp.Support3D((-0.3, -0.3, 0.2, 0.3, 0.3, 0.4)),  # buried under the apex
        rp.Support3D((-3.0, 0.5, 0.0, 3.0, 0.8, 0.15)),  # a tunnel out under the foot
    )
    fx, fy, fz = _balance(heap)
    assert fz == pytest.approx(heap.weight, rel=1e-9)  # conservative (see above)
    assert abs(fx) <= 1e-9 * heap.weight and abs(fy) <= 1e-9 * heap.weight
    # the buried box carries the column above its roof and some more (arching onto it)
    # and the tunnel a part; both push down
    assert heap.support_force(0).fz > 0 and heap.support_force(1).fz > 0
    assert heap.base_force().fz < heap.weight
    # the tunnel lies on the base: no base stress under it, stress beside it
    b = heap.base_stress([0.0, 0.0], [0.65, 0.0])
    assert np.isnan(b.szz[0]) and np.isfinite(b.szz[1])


# ---------------------------------------------------------------------- weight = volume
def _volume_and_tolerance(heap):
    """The heap's volume by an independent midpoint rule on a grid ``q`` twice as fine as
    the march's sub-columns, and a bound of the difference from the march's weight.

    The midpoint rule on cells of side ``h`` errs by at most ``h^2/8`` times the total
    variation of the slope per unit plan area: ``|h_xx| + |h_yy|`` integrated, kinks
    (feet, ridges, rims) counted as line masses of their slope jump. That integral is
    estimated from the second differences of the surface on the fine grid. A support is
    resolved by the march to the sub-columns whose centres it holds, so its plan is off by
    at most one sub-column ``s`` on each axis: ``(s (wx + wy) + s^2) (zmax - zmin)`` more.
    The bound is doubled for the crudeness of the second-difference estimate."""
    s = heap.grid.dx / heap.subsamples
    q = s / 2.0
    x0, y0, x1, y1 = heap.history.bounds()
    xs = np.arange(x0 - q / 2, x1 + q, q)
    ys = np.arange(y0 - q / 2, y1 + q, q)
    X, Y = np.meshgrid(xs, ys)
    h = heap.surface(X, Y)
    vol = float(h.sum()) * q * q
    variation = float(np.abs(np.diff(h, 2, axis=0)).sum() + np.abs(np.diff(h, 2, axis=1)).sum())
    tol = 2.0 * (s * s + q * q) / 8.0 * variation
    for sup in heap.supports:
        bx0, by0, z0, bx1, by1, z1 = sup.box
        inside = (X >= bx0) & (X <= bx1) & (Y >= by0) & (Y <= by1)
        vol -= (
            float(np.where(inside, np.clip(np.minimum(h, z1) - z0, 0.0, None), 0.0).sum()) * q * q
        )
        wx = min(bx1, x1) - max(bx0, x0)  # the part of the box where there is material
        wy = min(by1, y1) - max(by0, y0)
        tol += 2.0 * (s * (wx + wy) + s * s) * (z1 - z0)
    return vol, tol


@settings(max_examples=15)
@given(heaps())
def test_the_weight_is_the_volume_of_the_heap(heap):
    vol, tol = _volume_and_tolerance(heap)
    # measured |weight - vol| up to 0.23 of the bound (with a support: its plan on the
    # sub-columns), below 0.01 of it without; the bound is 3e-4 .. 2e-2 of the weight
    assert abs(heap.weight - vol) <= tol, (heap.weight, vol, tol)


@pytest.mark.parametrize(
    "make, exact",
    [
        # pi R^2 H / 3 for a cone of height H = 1 (R = H cot phi)
        (lambda: rp.Heap.cone(FPA, 1.0, at=(0.3, -0.2), cells=48), np.pi * R * R / 3.0),
        # a ridge of length L (a triangle of area R H in section) and two half cones
        (
            lambda: rp.Heap.stockpile(FPA, [(-1.0, 0.5), (1.4, -0.3)], 1.0, cells=48),
            np.pi * R * R / 3.0 + R * np.hypot(2.4, 0.8),
        ),
    ],
)
def test_the_weight_of_a_single_pour_is_its_exact_volume(make, exact):
    heap = make()
    _, tol = _volume_and_tolerance(heap)
    # measured 1.9e-6 and 2.6e-7 relative: the bound (about 2e-4) is loose, but holds
    # for every heap; 1e-5 is well above the measured errors
    assert heap.weight == pytest.approx(exact, abs=tol, rel=1e-5)


# ---------------------------------------------------------------------- mirror images
@pytest.mark.slow
@settings(max_examples=6)
@given(heaps(), st.sampled_from(["x", "y"]))
def test_a_mirrored_heap_has_the_mirrored_field(heap, axis):
    _solved(heap)
    m = heap.mirrored(axis)
    _solved(m)
    X, Y = _centres(heap)
    b = heap.base_stress(X, Y)
    if axis == "x":
        bm = m.base_stress(-X, Y)
        flipped = (bm.szz, -bm.sxz, bm.syz)
    else:
        bm = m.base_stress(X, -Y)
        flipped = (bm.szz, bm.sxz, -bm.syz)
    # the mirrored grid is the mirror of the grid up to one rounding of its corner (both
    # are aligned on the first source vertex), so the fields agree to rounding, which the
    # limiter's branches can amplify a little: measured up to 3e-11 of the peak (median
    # 1e-15) over about 90 random heaps; bound 1e-9
    scale = np.nanmax(np.abs(b.szz))
    for got, want in zip(flipped, (b.szz, b.sxz, b.syz)):
        assert np.array_equal(np.isnan(got), np.isnan(want))
        assert_allclose(got, want, rtol=0, atol=1e-9 * scale)
    fm = m.base_force()
    f = heap.base_force()
    assert fm.fz == pytest.approx(f.fz, rel=1e-12)


def _symmetric_heaps():
    cone = rp.Heap.cone(FPA, 1.0, cells=48)
    ridge = rp.Heap.stockpile(FPA, [(0.0, -1.0), (0.0, 1.0)], 1.0, cells=48)
    return {
        "cone at the origin": cone,
        "cone off the x axis": rp.Heap.cone(FPA, 1.0, at=(0.0, 0.7), cells=48),
        "ridge along the y axis": ridge,
        "cone and two mirror-image pours": cone.pour((0.9, 0.4), 0.6).pour((-0.9, 0.4), 0.6),
        "truncated and excavated cone": cone.truncate(0.8).excavate(
            [(-0.3, -0.2), (0.3, -0.2), (0.0, 0.4)], depth=0.3, wall_deg=20
        ),
        "ridge over a tunnel": ridge.with_supports(rp.Support3D((-0.3, -3, 0, 0.3, 3, 0.2))),
    }


@pytest.mark.parametrize("name", list(_symmetric_heaps()))
def test_a_heap_symmetric_about_x_0_has_a_symmetric_field(name):
    """The grid is aligned on the first source vertex; it is symmetric about x = 0 when
    that vertex lies on x = 0 and the heap is symmetric (its padding is). Not for a ridge
    from (-2, 0) to (2, 0): its cell corners lie at -2 + k dx, and there the field at -x
    is interpolated between cells (measured 1.1e-1 of the peak at 48 cells)."""
    heap = _symmetric_heaps()[name]
    _solved(heap)
    g = heap.grid
    assert_allclose(g.xe, -g.xe[::-1], rtol=0, atol=1e-14 * np.abs(g.xe).max())
    X, Y = _centres(heap)
    b = heap.base_stress(X, Y)
    bm = heap.base_stress(-X, Y)
    scale = np.nanmax(b.szz)
    # the same grid, the same heap: rounding only (measured 6e-14 of the peak, and 1.2e-12
    # where a ridge line's faces take the middle wave of the mean medium, an eigenvector
    # computed by LAPACK on each side)
    for got, want in ((bm.szz, b.szz), (-bm.sxz, b.sxz), (bm.syz, b.syz)):
        assert np.array_equal(np.isnan(got), np.isnan(want))
        assert_allclose(got, want, rtol=0, atol=1e-10 * scale)
    f = heap.base_force()
    assert abs(f.fx) <= 1e-12 * heap.weight


# ---------------------------------------------------------------------- rotations
def _rotated_fields(heap, deg):
    """The base fields of ``heap`` at its cell centres ``q``, and those of the heap rotated
    by ``deg`` at ``R q`` with the shear rotated back: equal if the march is isotropic."""
    X, Y = _centres(heap)
    b = heap.base_stress(X, Y)
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    br = heap.rotated(deg).base_stress(c * X - s * Y, s * X + c * Y)
    back = (br.szz, c * br.sxz + s * br.syz, -s * br.sxz + c * br.syz)
    return (b.szz, b.sxz, b.syz), back


def _l1(got, want):
    ok = np.isfinite(want)
    return float(np.sum(np.abs(got[ok] - want[ok])) / np.sum(np.abs(want[ok])))


def test_a_half_turn_gives_the_rotated_field_to_rounding():
    # a half turn maps the grid onto itself and keeps the order of the sweeps: rounding
    # only (sin(pi) = 1.2e-16 tilts the sources; measured 1.2e-13 of the peak)
    heap = rp.Heap.cone(FPA, 1.0, cells=48).pour((1.1, 0.3), height=0.7)
    want, got = _rotated_fields(heap, 180)
    scale = np.nanmax(want[0])
    for g, w in zip(got, want):
        assert np.array_equal(np.isnan(g), np.isnan(w))
        assert_allclose(g, w, rtol=0, atol=1e-11 * scale)


@pytest.mark.parametrize("deg", [90, -90])
def test_a_quarter_turn_of_a_cone_gives_the_rotated_field_to_the_splitting_error(deg):
    """A quarter turn maps the grid onto itself but swaps the x and y sweeps, which the
    split scheme alternates (x then y on even steps): the difference is the splitting
    error. Measured at 48 and 64 cells: max 1.1e-3 and 7.6e-4 of the peak, L1 1.5e-4 and
    8.6e-5 (second order in L1: 96 cells give 3.9e-5)."""
    errs = []
    for cells, bound in ((48, 2e-3), (64, 1.5e-3)):
        want, got = _rotated_fields(rp.Heap.cone(FPA, 1.0, cells=cells), deg)
        scale = np.nanmax(want[0])
        for g, w in zip(got, want):
            assert np.array_equal(np.isnan(g), np.isnan(w))
            assert_allclose(g, w, rtol=0, atol=bound * scale)
        errs.append(_l1(got[0], want[0]))
    assert errs[0] < 3e-4 and errs[1] < 0.75 * errs[0]  # (48/64)^2 = 0.56


def test_the_cone_is_symmetric_under_x_y_to_the_splitting_error():
    """x <-> y maps the cone and its grid to themselves but swaps the sweeps: the same
    splitting error as a quarter turn (measured max 6.7e-4 of the peak in szz and 1.1e-3
    in the shears at 48 cells)."""
    heap = rp.Heap.cone(FPA, 1.0, cells=48)
    X, Y = _centres(heap)
    b = heap.base_stress(X, Y)
    t = heap.base_stress(Y, X)
    scale = np.nanmax(b.szz)
    for got, want in ((t.szz, b.szz), (t.syz, b.sxz), (t.sxz, b.syz)):
        assert np.array_equal(np.isnan(got), np.isnan(want))
        assert_allclose(got, want, rtol=0, atol=2e-3 * scale)
    assert _l1(t.szz, b.szz) < 3e-4  # measured 1.5e-4


def test_a_quarter_turn_of_two_pours_gives_the_rotated_field_in_l1():
    """Where two pours meet, the fabric jumps and so does the stress: there the sweep
    order moves a few cells by a fraction of the jump, which does not fall with the cells
    (max 2.3e-2 of the peak at 48 cells, 2.0e-2 at 96), but the L1 difference does
    (1.7e-3 at 48, 8.4e-4 at 96: first order, as at a jump); the shears' L1 alike
    (9.5e-3 and 9.8e-3 of their own L1 norms at 48, 4.9e-3 and 4.4e-3 at 96)."""
    heap = rp.Heap.cone(FPA, 1.0, cells=48).pour((1.1, 0.3), height=0.7)
    want, got = _rotated_fields(heap, 90)
    for g, w in zip(got, want):
        assert np.array_equal(np.isnan(g), np.isnan(w))
    assert _l1(got[0], want[0]) < 4e-3
    assert _l1(got[1], want[1]) < 2e-2 and _l1(got[2], want[2]) < 2e-2
    assert_allclose(got[0], want[0], rtol=0, atol=0.06 * np.nanmax(want[0]))


def test_a_stockpile_turned_30_degrees_gives_the_rotated_field_to_the_grid_orientation():
    """Turned by 30 degrees, the ridge crosses the cells obliquely: the grid orientation
    error. Measured L1 (szz) 2.08e-2, 1.31e-2, 7.0e-3, 4.6e-3 on 48, 64, 96, 128 cells
    (order 1.5: the ridge and the foot are kinks of the field; the faces along the oblique
    ridge line take the Lax-Friedrichs flux); the shears relative to their own L1 norms
    6.1e-2 and 3.6e-2 at 48. (Before those faces did, L1 was 1.10e-2 and 8.4e-3 at 48 and
    64 but levelled off at about 6e-3 from 96 cells: the unstable ridge ends of the raw
    march, docs/heaps.rst "Ridge lines and the line of shear".)"""
    errs = []
    for cells in (48, 64):
        # the raw march on the turned heap's own grid (align_grid=False, kept by rotated):
        # the default would march the turned ridge on a grid turned along it
        # (test_heap_aligned.py: the rotated field to rounding)
        heap = rp.Heap.stockpile(FPA, [(-2.0, 0.0), (2.0, 0.0)], 1.0, cells=cells, align_grid=False)
        want, got = _rotated_fields(heap, 30)
        assert np.array_equal(np.isnan(got[0]), np.isnan(want[0]))
        errs.append(_l1(got[0], want[0]))
        assert _l1(got[1], want[1]) < 8e-2 and _l1(got[2], want[2]) < 5e-2
    assert errs[0] < 2.5e-2 and errs[1] < 0.75 * errs[0]


# ---------------------------------------------------------------------- stress inside
def test_the_stress_on_the_base_is_the_base_stress_and_nan_outside():
    heap = rp.Heap.cone(FPA, 1.0, cells=48).pour((1.1, 0.3), height=0.7)
    rng = np.random.default_rng(1)
    x = rng.uniform(-2.0, 2.5, 200)
    y = rng.uniform(-2.0, 2.0, 200)
    b = heap.base_stress(x, y)
    st = heap.stress(x, y, np.zeros_like(x))
    # the march that records points ends on the base: the same numbers
    for got, want in zip((st.szz, st.sxz, st.syz), (b.szz, b.sxz, b.syz)):
        assert_allclose(got, want, rtol=1e-12, atol=1e-15)
    h = heap.surface(x, y)
    above = heap.stress(x, y, h + 0.05)
    assert np.all(np.isnan(above.szz))
    inside = heap.stress(x, y, 0.5 * h)
    assert np.array_equal(np.isnan(inside.szz), h <= 0.0)
    # compression inside, and less of it higher up (the column above is lighter)
    ok = h > 0.2
    assert np.all(inside.szz[ok] > 0.0) and np.all(inside.szz[ok] < b.szz[ok])


# ---------------------------------------------------------------------- known bugs
@pytest.mark.parametrize(
    "make",
    [
        lambda: rp.Heap.cone(FPA, 1.0, cells=32),
        lambda: rp.Heap.cone(FPA, 1.0, cells=40),
        lambda: rp.Heap.stockpile(FPA, [(-2, -2), (2, 2)], 1.0, cells=48),
        lambda: rp.Heap.stockpile(FPA, [(-1, 0), (0, 1), (1, 0)], 1.0, cells=48),
        # gentler than repose, refused with "a face that cannot stand"
        lambda: rp.Heap.cone(FPA, 1.0, cells=48).cut((0.3, 0), (1, 0), face_deg=20),
    ],
)
def test_fixed_valid_heaps_refused_by_the_coarse_march(make):
    heap = make()
    assert heap.base_force().fz == pytest.approx(heap.weight, rel=1e-9)


@pytest.mark.parametrize(
    "make",
    [
        lambda: rp.Heap.stockpile(FPA, [(-2.0, -0.35), (2.0, 0.35)], 1.0, cells=48),  # 10 deg
        lambda: rp.Heap.stockpile(FPA, [(-2.0, 0.0), (2.0, 0.0)], 1.0, cells=48).rotated(90),
        lambda: rp.Heap.stockpile(FPA, [(1e-16, -2.0), (-1e-16, 2.0)], 1.0, cells=48),
    ],
)
def test_fixed_ridges_near_a_grid_axis_are_refused(make):
    heap = make()
    assert heap.base_force().fz == pytest.approx(heap.weight, rel=1e-9)


# fixed: an oblique stockpile had tension under its ridge ends (strict xfail until the
# grid was turned along straight ridges: tests/heaps/test_heap_aligned.py, which holds the
# test; reason kept there as "# fixed: ...").


# fixed: Source.distance returned a unit vector (dx, dy)/d for any d > 0, so on a path
# through cell centres (a diagonal ridge on its aligned grid) the rounding residue (d ~
# 1e-16) gave those cells fabric in arbitrary directions: a 1e-15 move of a vertex changed
# szz by 34% of the peak (cells=96). Within ON_SOURCE of the heap's size n is now 0.
def test_fixed_a_rounding_level_move_of_a_ridge_does_not_change_the_stress():
    a = rp.Heap.stockpile(FPA, [(1.0, -1.0), (-1.0, 1.0)], 1.0, cells=96)
    b = rp.Heap.stockpile(FPA, [(1.0, -1.0), (-1.0, 1.0 + 1e-15)], 1.0, cells=96)
    assert np.array_equal(a.grid.xe, b.grid.xe)
    X, Y = _centres(a)
    sa, sb = a.base_stress(X, Y).szz, b.base_stress(X, Y).szz
    assert_allclose(sb, sa, rtol=0, atol=1e-9 * np.nanmax(sa))


def test_cells_centred_on_the_ridge_line_have_no_fabric_direction():
    """The diagonal x + y = 0 runs through cell centres of the aligned grid: those cells
    (found here by exact grid arithmetic, not by the distance) get n = 0, both heaps the
    same, and every other cell a unit vector perpendicular to the ridge."""
    for end in (1.0, 1.0 + 1e-15):
        heap = rp.Heap.stockpile(FPA, [(1.0, -1.0), (-1.0, end)], 1.0, cells=96)
        g = heap.grid
        # centres are corner + (i + 1/2) dx: on x + y = 0 where the integer offsets from
        # the vertex (1, -1) (a cell corner) sum to -1, between the path's ends
        i = np.rint((g.x - 0.5 * g.dx - 1.0) / g.dx).astype(int)
        j = np.rint((g.y - 0.5 * g.dx + 1.0) / g.dx).astype(int)
        I, J = np.meshgrid(i, j)
        X, Y = np.meshgrid(g.x, g.y)
        on = (I + J == -1) & (X >= -1.0) & (X <= 1.0)
        assert on.sum() == round(2.0 / g.dx)  # one centre per cell width along x
        n = heap.history.directions(X, Y)[0]
        assert np.all(n[:, on] == 0.0)
        ln = np.hypot(n[0], n[1])
        assert_allclose(ln[~on], 1.0, rtol=1e-12)
        mid = ~on & (np.abs(X - Y) < 1.5)  # beside the ridge, not beyond its ends
        assert_allclose(np.abs(n[0][mid] * 1.0 - n[1][mid] * 1.0), 0.0, atol=1e-12)


@pytest.mark.parametrize("path", [[(1.0, -1.0), (-1.0, 1.0)], [(0.3, -0.7), (-0.9, 0.5)]])
def test_fixed_a_mirrored_diagonal_ridge_has_the_mirrored_field(path):
    """Diagonal ridges through cell centres: their fabric there was rounding noise, which
    the mirror does not mirror (measured 0.41 of the peak apart before the fix; 3e-13
    after). Bound 1e-9 of the peak, as for the random heaps above."""
    heap = rp.Heap.stockpile(FPA, path, 1.0, cells=64)
    m = heap.mirrored("x")
    X, Y = _centres(heap)
    b, bm = heap.base_stress(X, Y), m.base_stress(-X, Y)
    scale = np.nanmax(b.szz)
    for got, want in zip((bm.szz, -bm.sxz, bm.syz), (b.szz, b.sxz, b.syz)):
        assert np.array_equal(np.isnan(got), np.isnan(want))
        assert_allclose(got, want, rtol=0, atol=1e-9 * scale)


def test_source_distance_tolerance():
    src = rp.Source([(0.0, 0.0), (2.0, 0.0)])
    d, nx, ny = src.distance([1.0, 1.0, 1.0], [0.0, 1e-13, -3e-9], tol=1e-10)
    assert_allclose(d, [0.0, 1e-13, 3e-9], rtol=1e-12)
    assert nx.tolist() == [0.0, 0.0, 0.0] and ny.tolist() == [0.0, 0.0, -1.0]
    # without the tolerance a residue of 1e-13 has a direction
    _, _, ny0 = src.distance([1.0], [1e-13])
    assert ny0.tolist() == [1.0]


# fixed: Heap.rotated / Heap.mirrored kept the old extent=, so the turned heap's pours lay
# outside its own grid and it was refused ("a pour reaches outside the grid's extent")
@pytest.mark.parametrize("turn", [lambda h: h.rotated(90), lambda h: h.mirrored("x")])
def test_fixed_a_turned_heap_turns_its_extent(turn):
    heap = rp.Heap.cone(FPA, 1.0, at=(3.0, 0.0), cells=48, extent=(0.0, 6.0, -3.0, 3.0))
    assert turn(heap).base_force().fz == pytest.approx(heap.base_force().fz, rel=1e-6)


@pytest.mark.parametrize(
    "turn, window",
    [
        (lambda h: h.rotated(90), (-3.0, 3.0, 0.0, 6.0)),
        (lambda h: h.rotated(180), (-6.0, 0.0, -3.0, 3.0)),
        (lambda h: h.rotated(90, about=(3.0, 0.0)), (0.0, 6.0, -3.0, 3.0)),
        (lambda h: h.mirrored("x"), (-6.0, 0.0, -3.0, 3.0)),
        (lambda h: h.mirrored("y"), (0.0, 6.0, -3.0, 3.0)),
        # 45 degrees: the square's corners (0, +-3), (6, +-3) turn to a diamond whose
        # bounding box has half-width 3 sqrt(2) around the turned centre (3, 3) / sqrt(2)
        (
            lambda h: h.rotated(45),
            (
                3 / np.sqrt(2) - 3 * np.sqrt(2),
                3 / np.sqrt(2) + 3 * np.sqrt(2),
                3 / np.sqrt(2) - 3 * np.sqrt(2),
                3 / np.sqrt(2) + 3 * np.sqrt(2),
            ),
        ),
    ],
)
def test_a_turned_extent_is_the_bounding_box_of_the_turned_window(turn, window):
    heap = rp.Heap.cone(FPA, 1.0, at=(3.0, 0.0), cells=32, extent=(0.0, 6.0, -3.0, 3.0))
    turned = turn(heap)
    assert_allclose(turned.extent, window, rtol=0, atol=1e-12)
    # the turned apex lies inside the turned grid, and the heap's volume pi R^2 H / 3
    # (R = sqrt(3)) is on it: nothing was clipped (measured 8e-7, and 4e-5 at 45 degrees)
    g = turned.grid
    apex = turned.history.pours[0].source.vertices[0]
    assert g.xe[0] < apex[0] < g.xe[-1] and g.ye[0] < apex[1] < g.ye[-1]
    assert turned.weight == pytest.approx(np.pi, rel=1e-4)


# ---------------------------------------------------------------------- the march's faces
def _multi_pour_heaps():
    return {
        "two pours": rp.Heap.cone(FPA, 1.0, cells=48).pour((1.1, 0.3), height=0.7),
        "three pours": rp.Heap.stockpile(FPA, [(-1, 0), (1, 0.4)], 1.0, cells=48)
        .pour((1.5, -0.6), 0.8)
        .pour((-0.8, 0.9), 0.6),
    }


@pytest.mark.parametrize("name", list(_multi_pour_heaps()))
def test_the_faces_rebuilt_where_the_seam_moves_equal_a_full_rebuild(name):
    """As the march goes down, the seam between pours moves and FaceWaves rebuilds only the
    faces beside the cells that changed owner; at every level its arrays must equal, bit
    for bit, those of a full rebuild for that level's owners."""
    from raypile.march.heap import FaceWaves

    heap = _multi_pour_heaps()[name]
    d = heap.solver().domain()
    ratio = 0.3
    levels = np.linspace(d.top, 0.0, 40)
    for axis in (2, 1):
        inc = FaceWaves(d.medium, d.n, axis)
        full = FaceWaves(d.medium, d.n, axis)
        partial = 0
        prev = None
        for z in levels:
            own = d.owner(z)
            if prev is not None:
                frac = np.mean(own != prev)
                partial += 0 < frac < 0.25
            prev = own
            inc.set_owner(own, ratio)
            full.owner = None  # forget the last level: a full rebuild
            full.set_owner(own, ratio)
            for attr in ("A", "Minv", "LM", "C", "G", "rightward", "owner"):
                assert np.array_equal(getattr(inc, attr), getattr(full, attr)), (z, attr)
        assert partial > 5  # the partial rebuild was exercised


@pytest.mark.parametrize("name", list(_multi_pour_heaps()))
def test_the_march_with_partial_face_rebuilds_is_bit_identical(name, monkeypatch):
    """The base stress of a multi-pour heap is the same array whether the faces are rebuilt
    in part or in full at each level."""
    from raypile.march import heap as march

    heap = _multi_pour_heaps()[name]
    X, Y = _centres(heap)
    fast = heap.base_stress(X, Y)

    def full_rebuild(self, owner, changed):
        self.owner = None
        self.set_owner(owner, self.ratio)

    monkeypatch.setattr(march.FaceWaves, "_update", full_rebuild)
    slow = _multi_pour_heaps()[name].base_stress(X, Y)
    for a, b in zip(
        (fast.szz, fast.sxz, fast.syz, fast.error), (slow.szz, slow.sxz, slow.syz, slow.error)
    ):
        assert np.array_equal(a, b, equal_nan=True)
