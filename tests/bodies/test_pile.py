import numpy as np
import pytest
import shapely
from hypothesis import given, note, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from shapely.geometry import LineString, MultiPolygon, Polygon, box
from strategies import carved_piles, closures, mirror

import raypile as rp

SAND = rp.Material(30)


def _probe(pile, n=400, seed=0):
    rng = np.random.default_rng(seed)
    minx, _, maxx, _ = pile.polygon.bounds
    return rng.uniform(minx - 0.1, maxx + 0.1, n)


# ---------------------------------------------------------------- force balance
@pytest.mark.slow
@given(carved_piles())
def test_base_carries_exactly_the_weight(piles):
    _, part = piles
    force = part.base_force()
    fz, fx = force.fz, force.fx
    assert_allclose(fz, part.weight, rtol=1e-9)
    assert abs(fx) <= 1e-9 * part.weight  # a point weight produces no net shear


@pytest.mark.slow
@settings(max_examples=20)
@given(carved_piles())
def test_base_breakpoints_are_complete(piles):
    """Between breakpoints the directly evaluated base stress really is linear, and the
    tabulated base stress used by ``base_stress`` equals the direct evaluation."""
    _, part = piles
    b = part.base_breakpoints()
    engine = part.engine
    # four points per piece: a linear function has equal divided differences
    t = np.array([0.1, 0.35, 0.6, 0.9])
    x = b[:-1, None] + np.diff(b)[:, None] * t
    szz = np.stack(engine.evaluate(x.ravel())).reshape(3, *x.shape)
    wide = np.diff(b) > 1e-9 * part.height
    xw = x[wide]
    for comp in szz[:, wide]:
        d1 = (comp[:, 1] - comp[:, 0]) / (xw[:, 1] - xw[:, 0])
        d2 = (comp[:, 3] - comp[:, 2]) / (xw[:, 3] - xw[:, 2])
        assert_allclose(d1, d2, atol=1e-6, rtol=1e-6)
    probe = _probe(part, n=2000, seed=4)
    direct = engine.evaluate(probe)
    table = part.base_stress(probe)
    for a, c in zip(direct, (table.szz, table.sxz, table.sxx)):
        assert_allclose(c, a, atol=1e-12 * part.height)


# ---------------------------------------------------------------- symmetries
@pytest.mark.slow
@given(carved_piles())
def test_mirror_symmetry(piles):
    pile, part = piles
    a = pile.history.interfaces[0]
    flipped = pile.carve(mirror(part.polygon, a))
    x = _probe(part)
    s1 = part.base_stress(x)
    s2 = flipped.base_stress(2 * a - x)
    assert_allclose(s2.szz, s1.szz, atol=1e-10 * part.height)
    assert_allclose(s2.sxz, -s1.sxz, atol=1e-10 * part.height)
    assert_allclose(s2.sxx, s1.sxx, atol=1e-10 * part.height)


@pytest.mark.slow
@given(carved_piles(), st.floats(0.1, 10.0))
def test_scaling(piles, lam):
    pile, part = piles
    a = pile.history.interfaces[0]
    closure_pile = rp.Pile(
        shapely.affinity.scale(pile.polygon, lam, lam, origin=(a, 0)), pile.history
    )
    big = closure_pile.carve(shapely.affinity.scale(part.polygon, lam, lam, origin=(a, 0)))
    x = _probe(part)
    assert_allclose(
        big.base_stress(a + lam * (x - a)).szz,
        lam * part.base_stress(x).szz,
        atol=1e-9 * lam * part.height,
    )
    rng = np.random.default_rng(1)
    minx, _, maxx, maxy = part.polygon.bounds
    px, py = rng.uniform(minx, maxx, 300), rng.uniform(0, maxy, 300)
    s1 = part.stress(px, py)
    s2 = big.stress(a + lam * (px - a), lam * py)
    ok = ~np.isnan(s1.szz) & ~np.isnan(s2.szz)
    assert_allclose(s2.sxz[ok], lam * s1.sxz[ok], atol=1e-9 * lam * part.height)


@pytest.mark.slow
@given(carved_piles(), st.floats(0.05, 0.95), st.floats(0.05, 0.95))
def test_superposition_of_pieces(piles, fx, fy):
    _, part = piles
    note(f"polygon: {part.polygon.wkt}")
    minx, _, maxx, maxy = part.polygon.bounds
    xs, ys = minx + fx * (maxx - minx), fy * maxy
    pieces = [
        box(minx - 1, -1, xs, ys),
        box(xs, -1, maxx + 1, ys),
        box(minx - 1, ys, maxx + 1, maxy + 1),
    ]
    x = _probe(part)
    total = part.base_stress(x)
    parts = [part.base_stress(x, sources=p) for p in pieces]
    for name in ("szz", "sxz", "sxx"):
        assert_allclose(
            sum(getattr(p, name) for p in parts), getattr(total, name), atol=1e-10 * part.height
        )


def test_rho_g_scales_stress():
    pile = rp.Pile.normal(rp.FPA(SAND), 2.0, rho_g=16e3)
    ref = rp.Pile.normal(rp.FPA(SAND), 2.0)
    x = np.linspace(-3, 3, 11)
    assert_allclose(pile.base_stress(x).szz, 16e3 * ref.base_stress(x).szz, rtol=1e-14)
    assert_allclose(pile.base_force().fz, pile.weight, rtol=1e-12)


# ---------------------------------------------------------------- closed form
@pytest.mark.slow
@given(closures(), st.floats(0.2, 5.0), st.floats(-3, 3))
def test_normal_pile_equals_closed_form_everywhere(cl, height, apex):
    pile = rp.Pile.normal(cl, height, apex)
    rng = np.random.default_rng(2)
    c = cl.material.c
    x = apex + rng.uniform(-1.05, 1.05, 2000) * c * height
    y = rng.uniform(0, height, 2000)
    st_ = pile.stress(x, y)
    z = height - y
    r = np.abs(x - apex)
    ok = r < c * z
    prof = rp.closed_form(cl, r[ok] / (c * z[ok]))
    assert np.all(np.isnan(st_.szz[~ok & (r > c * z * (1 + 1e-9))]))
    assert_allclose(st_.szz[ok], z[ok] * prof.szz, atol=1e-12 * height)
    assert_allclose(st_.sxz[ok], np.sign(x[ok] - apex) * z[ok] * prof.sxz, atol=1e-12 * height)
    assert_allclose(st_.sxx[ok], z[ok] * prof.srr, atol=1e-12 * height)


def test_sign_convention_and_derived_fields():
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    st_ = pile.base_stress([-1.0, 1.0])
    assert st_.sxz[1] > 0 > st_.sxz[0]  # sxz positive under the right flank
    assert_allclose(pile.psi([0.5], [0.3]), SAND.psi_deg, rtol=1e-12)
    assert_allclose(pile.psi([-0.5], [0.3]), -SAND.psi_deg, rtol=1e-12)
    assert_allclose(pile.upsilon([1.0], [0.1]), 1.0, rtol=1e-12)  # outer region at yield
    assert pile.upsilon([0.05], [0.2])[0] < 1.0
    assert np.isnan(pile.upsilon([3.0], [0.5])[0])  # outside the material


# ---------------------------------------------------------------- Green function
@pytest.mark.slow
@given(closures(), st.floats(0.02, 0.98), st.floats(0.02, 0.98))
def test_green_rays_conserve_weight_and_shear(cl, fx, fy):
    pile = rp.Pile.normal(cl, 1.0)
    c = cl.material.c
    y0 = fy
    x0 = (2 * fx - 1) * c * (1 - y0)
    rays = pile.green(x0, y0)
    a, v = rays.base_amplitude, rays.slope[rays.reaches_base]
    assert_allclose(a.sum(), 1.0, rtol=1e-12)
    assert_allclose((a * v).sum(), 0.0, atol=1e-12)
    assert np.all(rays.y_end[rays.reaches_base] == 0)
    inside = shapely.intersects_xy(pile.polygon, rays.x_end, rays.y_end)
    assert np.all(inside | (np.abs(rays.x_end) <= 1e-12))


def test_green_fpa_amplitudes_with_reflection():
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    rays = pile.green(0.2, 0.6)
    amp = dict(zip(rays.kind, rays.amplitude))
    assert_allclose(
        [amp["plus"], amp["minus"], amp["reflected"], amp["transmitted"]],  # out, in
        [0.75, 0.25, -0.25, 0.5],
        rtol=1e-12,
    )


@pytest.mark.slow
def test_strip_integral_equals_sum_of_point_green_functions():
    """Summing the rays of a grid of point weights converges on the exact strip integral."""
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    part = pile.carve(Polygon([(-1.2, 0), (1.6, 0), (0.9, 0.35), (-0.1, 0.6)]))
    n = 220
    minx, _, maxx, maxy = part.polygon.bounds
    gx, gy = np.meshgrid(np.linspace(minx, maxx, n), np.linspace(0, maxy, n))
    dA = (gx[0, 1] - gx[0, 0]) * (gy[1, 0] - gy[0, 0])
    keep = shapely.contains_xy(part.polygon, gx, gy)
    edges = np.linspace(minx, maxx, 15)
    r = part.load_response(*[rp.PointLoad(x0, y0, dA) for x0, y0 in zip(gx[keep], gy[keep])])
    force = np.histogram(r.delta_x, edges, weights=r.delta_force)[0]
    for x0, y0 in zip(gx[keep][::997], gy[keep][::997]):  # the same trees one by one
        rays = part.green(x0, y0)
        one = part.load_response(rp.PointLoad(x0, y0, 1.0))
        assert_allclose(np.sort(rays.x_base), np.sort(one.delta_x), atol=1e-14)
    exact = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        xx = np.linspace(lo, hi, 401)
        exact.append(np.trapezoid(part.base_stress(xx).szz, xx))
    assert_allclose(force, exact, atol=0.02 * max(exact))
    # every point weight reaches the base (weight balance)
    assert_allclose(force.sum(), dA * keep.sum(), rtol=1e-9)
    # and the grid holds the pile's weight up to the cells the outline crosses: an edge of
    # length l crosses at most l (1/hx + 1/hy) + 2 cells of area dA = hx hy (the bound is 10%
    # of the weight here; measured 0.37%)
    hx, hy = gx[0, 1] - gx[0, 0], gy[1, 0] - gy[0, 0]
    crossed = part.polygon.length * (hx + hy) + 2 * (len(part.polygon.exterior.coords) - 1) * dA
    rho_g = part.weight / part.polygon.area
    assert abs(dA * keep.sum() - part.polygon.area) * rho_g < crossed * rho_g


# ---------------------------------------------------------------- accepted shapes
def test_shapely_operations_on_the_outline_are_accepted():
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    trunc = pile.carve(pile.polygon.intersection(box(-5, 0, 5, 0.6)))
    assert_allclose(trunc.base_force().fz, trunc.weight, rtol=1e-12)
    sloped = pile.carve(
        pile.polygon.intersection(Polygon([(-5, -1), (5, -1), (5, -0.9), (-5, 2.1)]))
    )
    assert sloped.weight < pile.weight
    rot = shapely.affinity.rotate(pile.polygon, 1e-12, origin=(0, 0))
    pile.carve(rot.intersection(pile.polygon))


def test_fig11_apex_fixed_asymmetric_pile_jumps_under_apex():
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    h, t12 = 0.3, np.tan(np.radians(12))
    part = pile.carve(Polygon([(-h * SAND.c, 0), (h / t12, 0), (0, h)]))
    st_ = part.base_stress([-1e-12, 1e-12])
    assert abs(st_.szz[0] - st_.szz[1]) > 0.1 * st_.szz.max()
    assert_allclose(st_.sxz[0], st_.sxz[1], atol=1e-10)
    assert_allclose(st_.sxx[0], st_.sxx[1], atol=1e-10)
    bcc = rp.Pile.normal(rp.BCC(SAND), 1.0).carve(part.polygon)
    s = bcc.base_stress([-1e-12, 1e-12])
    assert_allclose(s.szz[0], s.szz[1], atol=1e-10)  # no interface for BCC


def test_multipolygon_piles():
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    a = pile.polygon.intersection(Polygon([(-2, 0), (-0.4, 0), (-1.0, 0.3), (-2, 0.3)]))
    b = pile.polygon.intersection(Polygon([(0.4, 0), (2, 0), (2, 0.1), (1.0, 0.3)]))
    both = pile.carve(MultiPolygon([a, b]))
    x = np.linspace(-2, 2, 301)
    assert_allclose(
        both.base_stress(x).szz,
        pile.carve(a).base_stress(x).szz + pile.carve(b).base_stress(x).szz,
        atol=1e-12,
    )


# ---------------------------------------------------------------- refusals
def _err(pile, geom, exc):
    with pytest.raises(exc) as info:
        pile.carve(geom)
    assert isinstance(info.value, rp.RaypileError) and isinstance(
        info.value, (ValueError, TypeError)
    )
    return info.value


def test_invalid_and_empty_polygons():
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    bowtie = Polygon([(-0.5, 0), (0.5, 0.3), (0.5, 0), (-0.5, 0.3)])
    e = _err(pile, bowtie, rp.InvalidGeometryError)
    assert "Self-intersection" in str(e)
    _err(pile, Polygon(), rp.InvalidGeometryError)
    _err(pile, LineString([(0, 0), (1, 0)]), rp.InputTypeError)
    _err(pile, "POLYGON ((0 0, 1 0, 0 1, 0 0))", rp.InputTypeError)


def test_material_outside_the_pile_is_refused():
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    e = _err(pile, Polygon([(-1, 0), (1, 0), (0, 1.2)]), rp.OutsideMaterialError)
    assert "outside" in str(e)
    _err(pile, Polygon([(-1, -0.1), (1, -0.1), (0, 0.5)]), rp.OutsideMaterialError)


def test_shapes_that_cannot_stand_are_refused_naming_the_edge():
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    # right half alone: the vertical cut at x = 0 would shed the inward rays
    e = _err(pile, pile.polygon.intersection(box(0, 0, 5, 5)), rp.InadmissibleShapeError)
    assert e.edge is not None and e.side == "right"
    assert all(abs(p[0]) < 1e-12 for p in e.edge)
    # a crater whose walls are steeper than the inward characteristics
    crater = pile.polygon.difference(Polygon([(-0.3, 0.8), (0, 0.2), (0.3, 0.8), (0, 2)]))
    _err(pile, crater, rp.InadmissibleShapeError)
    # a hole: its roof sheds weight into the void
    holed = Polygon(pile.polygon.exterior.coords, [[(-0.2, 0.2), (0.2, 0.2), (0, 0.4)]])
    e = _err(pile, holed, rp.InadmissibleShapeError)
    assert "free surface" in str(e)
    # floating material
    _err(pile, Polygon([(-0.5, 0.1), (0.5, 0.1), (0, 0.5)]), rp.InadmissibleShapeError)
    # a one-sided pile steeper than the characteristic (Fig. 10 with beta > psi)
    steep = Polygon([(-SAND.c, 0), (0, 0), (-0.5, 0.6)])
    _err(pile, steep.intersection(pile.polygon), rp.InadmissibleShapeError)


def test_gentle_crater_and_one_sided_pile_stand():
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    crater = pile.polygon.difference(Polygon([(-0.8, 0.7), (0, 0.4), (0.8, 0.7), (0, 2)]))
    part = pile.carve(crater)
    assert_allclose(part.base_force().fz, part.weight, rtol=1e-10)
    beta = np.radians(15)
    one = Polygon([(-SAND.c, 0), (0, 0), (-0.6 / np.tan(beta) * np.tan(beta), 0)])
    apex_y = 0.35
    apex_x = -SAND.c * (1 - apex_y)
    one = Polygon([(-SAND.c, 0), (apex_x + apex_y / np.tan(beta), 0), (apex_x, apex_y)])
    part = pile.carve(one)
    assert_allclose(part.base_force().fz, part.weight, rtol=1e-10)


def test_bad_query_points_and_histories():
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    with pytest.raises(rp.NonFiniteInputError):
        pile.base_stress([0.0, np.nan])
    with pytest.raises(rp.NonFiniteInputError):
        pile.stress([0.0], [np.inf])
    with pytest.raises(rp.OutsideMaterialError):
        pile.green(3.0, 0.5)
    with pytest.raises(rp.InvalidInputError, match="broadcast"):
        pile.stress([0.0, 0.1], [0.1, 0.2, 0.3])
    with pytest.raises(rp.InputTypeError):
        pile.base_stress(["a"])
    with pytest.raises(rp.HistoryError, match="linear"):
        rp.Pile.normal(rp.IFE(SAND), 1.0).green(0.0, 0.5)
    with pytest.raises(rp.InvalidInputError):
        rp.Pile.normal(rp.FPA(SAND), -1.0)
    with pytest.raises(rp.InputTypeError):
        rp.Pile.normal("FPA", 1.0)


@pytest.mark.slow
@settings(max_examples=15)
@given(carved_piles())
def test_exact_strips_equal_shapely_ray_intersections(piles):
    from raypile.rays.reference import base_szz_by_intersections

    _, part = piles
    x = _probe(part, n=300, seed=3)
    assert_allclose(
        base_szz_by_intersections(part, x), part.base_stress(x).szz, atol=1e-9 * part.height
    )


def test_tiny_edges_next_to_the_centreline_take_their_own_side():
    """Regression: a 3e-9 long face just left of the centreline was judged with the
    right-hand medium because its midpoint lay within rounding of the centreline."""
    pile = rp.Pile.normal(rp.FPA(SAND), 1.0)
    # a mound on the right whose left face meets the base 1e-9 left of the centreline
    poly = Polygon([(-1e-9, 0), (1.2, 0), (0.5, 0.25), (0.0, 1e-9)])
    part = pile.carve(poly)
    assert_allclose(part.base_force().fz, part.weight, rtol=1e-9)
    # and a face lying on the centreline still uses the medium on its material side
    e = _err(pile, pile.polygon.intersection(box(0, 0, 5, 5)), rp.InadmissibleShapeError)
    assert e.side == "right"
