"""Fabric maps (issue 7): the split kernel, construction operations, the ray engine on any
fabric map against the band engine, the direct march, and the identities."""

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from shapely.geometry import Polygon, box
from strategies import carved_piles, closures, mirror

import raypile as rp
from raypile.constitutive.split import outgoing, split, width_ratio
from raypile.rays.reference import base_szz_by_intersections, szz_by_intersections

SAND = rp.Material(30)
FPA = rp.FPA(SAND)
BCC = rp.BCC(SAND)
C = SAND.c


def windrow(closure=FPA, h=0.45):
    """Six pours: three small rows, two in the valleys, one on top (a windrow stockpile)."""
    p = rp.Pile.normal(closure, h, -1.6)
    for x, y in ((0.0, h), (1.6, h), (-0.8, 1.8 * h), (0.8, 1.8 * h), (0.0, 2.6 * h)):
        p = p.pour(x, y)
    return p


def leaning(closure=FPA, drift=0.3):
    """A centreline that leans: the source drifted by ``drift`` while the pile rose."""
    tri = rp.shapes.parent_triangle(0.0, 1.0, closure.material.c)
    left = tri.intersection(Polygon([(-5, 0), (drift, 0), (0, 1), (-5, 1)]))
    right = tri.difference(left)
    return rp.Pile.from_regions(
        [(left, closure.left_medium), (right, closure.right_medium)], material=closure.material
    )


# ------------------------------------------------------------------ the kernel
@pytest.mark.parametrize("closure", [FPA, BCC, rp.OSL(SAND, eta=0.7), rp.OSL(SAND, eta=1.8)])
def test_vertical_interface_reproduces_reflection_and_transmission(closure):
    c1, c2 = closure.c1, closure.c2
    R, T = (1 - abs(c2 / c1)) / 2, (1 + abs(c2 / c1)) / 2  # eq. (reftrans)
    r, t = split(c2, c1, -c1)  # incoming inward ray -> reflected (c1), transmitted (-c1)
    # the same numbers by other roundings: a few operations on values of order 1, each
    # within eps/2; 16 eps is that with room (measured 2 eps)
    tol = 16 * np.finfo(float).eps
    assert r == pytest.approx(R, abs=tol) and t == pytest.approx(T, abs=tol)
    assert closure.R == pytest.approx(R, abs=tol) and closure.T == pytest.approx(T, abs=tol)


def test_a_layer_on_an_older_surface_sends_both_rays_down():
    """A nearly horizontal interface: both outgoing rays are on the lower side."""
    n_up = np.array([[0.2, 1.0]]) / np.hypot(0.2, 1.0)  # normal into the upper side
    up = np.array([[BCC.right_medium.v_plus, BCC.right_medium.v_minus]])
    low = np.array([[FPA.right_medium.v_plus, FPA.right_medium.v_minus]])
    out_up, out_low, in_up, in_low = outgoing(n_up, up, low)
    assert not out_up.any() and out_low.all() and in_up.all() and not in_low.any()
    for v_in in up[0]:
        a1, a2 = split(v_in, *low[0])
        # force balance: sum a (v, 1) = (v_in, 1)
        assert a1 + a2 == pytest.approx(1.0) and a1 * low[0, 0] + a2 * low[0, 1] == pytest.approx(
            v_in
        )


def test_bundle_widths_follow_the_interface_tangent():
    t = np.array([0.0, 1.0])  # vertical: widths scale with |v|
    assert width_ratio(t, 0.5, -2.0) == pytest.approx(4.0)
    assert width_ratio(np.array([1.0, 0.0]), 0.5, -2.0) == pytest.approx(1.0)  # horizontal


def test_ill_posed_interface_is_refused():
    """Three outgoing characteristics: v+ of the left medium < s < v+ of the right one."""
    left = rp.Medium(1.0, -1.0)  # v+ = 0.618
    right = rp.Medium(1.0, 1.0)  # v+ = 1.618
    s = 1.0  # interface x = s z through the apex: dx/dz = 1
    tri = Polygon([(-3, 0), (3, 0), (0, 1)])
    a = tri.intersection(Polygon([(-5, 0), (1, 0), (0, 1), (-5, 1)]))
    assert s > left.v_plus and s < right.v_plus
    with pytest.raises(rp.IllPosedInterfaceError, match="3 outgoing"):
        rp.Pile.from_regions([(a, left), (tri.difference(a), right)], material=SAND)


# ------------------------------------------------------------------ the new engine vs the old
@pytest.mark.slow
@settings(max_examples=40)
@given(carved_piles())
def test_engine_matches_shapely_ray_intersections_inside_and_on_the_base(piles):
    """The tabulated engine against the obvious per-point, per-ray shapely sum (no code
    shared), on the base and inside, and the band history against the same pile given as
    its fabric map."""
    parent, part = piles
    fab = rp.Pile.from_regions(part.regions, material=part.material)
    x = np.linspace(*part.polygon.bounds[::2], 301)
    ref = base_szz_by_intersections(part, x)
    scale = max(np.max(np.abs(ref)), parent.height)
    assert_allclose(part.base_stress(x).szz, ref, atol=1e-9 * scale)
    assert_allclose(fab.base_stress(x).szz, ref, atol=1e-9 * scale)
    rng = np.random.default_rng(0)
    minx, _, maxx, maxy = part.polygon.bounds
    pts = rng.uniform((minx, 0), (maxx, maxy), (200, 2))
    pts = pts[shapely.contains_xy(part.polygon, pts[:, 0], pts[:, 1])]
    ref = szz_by_intersections(part, pts[:, 0], pts[:, 1])
    assert_allclose(part.stress(pts[:, 0], pts[:, 1]).szz, ref, atol=1e-9 * scale)
    assert_allclose(fab.stress(pts[:, 0], pts[:, 1]).szz, ref, atol=1e-9 * scale)


@pytest.mark.slow
@settings(max_examples=25)
@given(closures(), st.floats(1.05, 3.0))
def test_pouring_at_the_apex_gives_the_taller_normal_pile_exactly(closure, ratio):
    pile = rp.Pile.normal(closure, 1.0).pour(0.0, ratio)
    ref = rp.Pile.normal(closure, ratio)
    x = np.linspace(-ratio * closure.material.c, ratio * closure.material.c, 401)
    a, b = pile.base_stress(x), ref.base_stress(x)
    assert_allclose(a.szz, b.szz, atol=1e-12 * ratio)
    assert_allclose(a.sxz, b.sxz, atol=1e-12 * ratio)
    assert pile.weight == pytest.approx(ref.weight, rel=1e-12)


def test_two_halves_as_regions_are_the_normal_pile():
    pile = rp.Pile.normal(FPA, 1.0)
    fab = rp.Pile.from_regions(pile.regions, material=SAND)
    x = np.linspace(-C, C, 201)
    assert_allclose(fab.base_stress(x).szz, pile.base_stress(x).szz, atol=1e-14)
    assert len(pile.regions) == 2 and {m for _, m in pile.regions} == {
        FPA.left_medium,
        FPA.right_medium,
    }


# ------------------------------------------------------------------ random fabric maps
@st.composite
def fabric_piles(draw):
    closure = draw(closures())
    m = closure.material
    pile = rp.Pile.normal(closure, 1.0)
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["pour", "shell", "refabric"]))
        minx, _, maxx, maxy = pile.polygon.bounds
        try:
            if op == "pour":
                x = draw(st.floats(minx, maxx))
                h = draw(st.floats(0.3, 1.6)) * maxy
                pile = pile.pour(x, h)
            elif op == "shell":
                t = draw(st.floats(0.05, 0.4))
                a = 0.5 * (minx + maxx)
                shell = rp.shapes.parent_triangle(a, maxy + t, m.c).union(
                    shapely.affinity.translate(pile.polygon, 0, 0)
                )
                pile = pile.add(shell, rp.BCC(m).right_medium)
            else:
                y0 = draw(st.floats(0.05, 0.6)) * maxy
                # the grains above y0 slipped and took a normal pile's right-hand fabric
                pile = pile.refabric(box(minx - 1, y0, maxx + 1, maxy + 1), closure.right_medium)
        except rp.WeightBalanceError:
            # a known, loud refusal of rare layered maps (see the strict xfail below); the
            # properties are about the maps the engine accepts
            assume(False)
        except rp.InvalidInputError:
            continue  # an operation that adds nothing; the rest still tests the map
    return pile


@pytest.mark.xfail(
    strict=True,
    raises=rp.WeightBalanceError,
    reason="known bug: this layered FPA map (two BCC shells, then the top refabricked) is "
    "refused: the engine's base carries 0.9597 of the weight. Refused loudly, never wrong.",
)
def test_known_refusal_of_a_layered_map():
    m = rp.Material(15.0)
    closure = rp.FPA(m)
    pile = rp.Pile.normal(closure, 1.0).pour(0.0, 1.1337266198811875)
    for t in (0.34842149346822987, 0.2575293563364994):
        minx, _, maxx, maxy = pile.polygon.bounds
        shell = rp.shapes.parent_triangle(0.5 * (minx + maxx), maxy + t, m.c)
        pile = pile.add(shell.union(pile.polygon), rp.BCC(m).right_medium)
    minx, _, maxx, maxy = pile.polygon.bounds
    slipped = pile.refabric(
        box(minx - 1, 0.3358509918474874, maxx + 1, maxy + 1), closure.right_medium
    )
    assert slipped.base_force().fz == pytest.approx(slipped.weight, rel=1e-9)


@pytest.mark.slow
@settings(max_examples=25)
@given(fabric_piles())
def test_random_fabric_maps_carry_their_weight_with_no_net_shear(pile):
    """(Every pile is checked when built; this makes the property explicit.)"""
    force = pile.base_force()
    fz, fx = force.fz, force.fx
    assert fz == pytest.approx(pile.weight, rel=1e-9) and abs(fx) <= 1e-9 * pile.weight


@pytest.mark.slow
@settings(max_examples=20)
@given(fabric_piles())
def test_random_fabric_maps_are_mirror_symmetric(pile):
    mirrored = rp.Pile.from_regions(
        [(mirror(p, 0.0), m.mirrored()) for p, m in pile.regions], material=pile.material
    )
    b = pile.base_breakpoints()
    w = np.diff(b)
    x = (0.5 * (b[1:] + b[:-1]))[w > 1e-6]
    a, m = pile.base_stress(x), mirrored.base_stress(-x)
    scale = np.max(np.abs(a.szz))
    assert_allclose(m.szz, a.szz, atol=1e-10 * scale)
    assert_allclose(m.sxz, -a.sxz, atol=1e-10 * scale)


@pytest.mark.slow
@settings(max_examples=15)
@given(fabric_piles(), st.floats(0.1, 0.9))
def test_random_fabric_maps_superpose(pile, f):
    minx, _, maxx, maxy = pile.polygon.bounds
    cut = box(minx - 1, -1, minx + f * (maxx - minx), maxy + 1)
    a = pile.polygon.intersection(cut)
    b = pile.polygon.difference(cut)
    assume(a.area > 1e-3 * pile.area and b.area > 1e-3 * pile.area)
    x = np.linspace(minx, maxx, 301)
    whole = pile.base_stress(x).szz
    parts = pile.base_stress(x, sources=a).szz + pile.base_stress(x, sources=b).szz
    assert_allclose(parts, whole, atol=1e-10 * np.max(np.abs(whole)))


def test_green_function_on_a_fabric_map_conserves_weight_and_shear():
    pile = windrow()
    for x0, y0 in ((0.1, 0.9), (-0.9, 0.5), (1.3, 0.2)):
        rays = pile.green(x0, y0)
        a, v = rays.base_amplitude, rays.slope[rays.reaches_base]
        assert np.sum(a) == pytest.approx(1.0, abs=1e-12)
        assert abs(np.sum(a * v)) < 1e-12
        assert len(rays) > 2  # the tree split at interfaces


def test_point_loads_reach_the_base_through_the_fabric():
    pile = windrow()
    r = pile.load_response(rp.PointLoad(0.2, 1.0, 2.0))
    assert r.force() == pytest.approx(2.0, rel=1e-12)
    force = r.net_force()
    fz, fx = force.fz, force.fx
    assert fz == pytest.approx(2.0, rel=1e-12) and abs(fx) < 1e-12


def _thin_layer(pile, x0, x1, depth):
    """The material within ``depth`` below the top surface over ``[x0, x1]``."""
    minx, _, maxx, maxy = pile.polygon.bounds
    below = shapely.affinity.translate(pile.polygon, 0.0, -depth)
    return pile.polygon.difference(below).intersection(box(x0, -1, x1, maxy + 1))


@pytest.mark.slow
@pytest.mark.parametrize(
    "make", [windrow, leaning, lambda: rp.Pile.normal(FPA, 1.0).crater(0.3, 20)]
)
def test_surface_load_is_the_limit_of_a_thin_loaded_layer(make):
    """A uniform load q on the top surface against extra density q/d in the layer of
    vertical thickness d under it (a different code path: source extents along rays). The
    difference is O(d) and shrinks with it, inside and on the base."""
    pile = make()
    minx, _, maxx, maxy = pile.polygon.bounds
    x0, x1 = minx + 0.3 * (maxx - minx), minx + 0.62 * (maxx - minx)
    load = rp.SurfaceLoad(x0, x1, 2.0)
    r = pile.load_response(load)
    force = r.net_force()
    fz, fx = force.fz, force.fx
    assert fz == pytest.approx(load.weight, rel=1e-9) and abs(fx) < 1e-9 * load.weight
    b = r.base_stress(np.linspace(minx, maxx, 2001))
    pts = np.random.default_rng(1).uniform((minx, 0.0), (maxx, 0.6 * maxy), (400, 2))
    pts = pts[shapely.contains_xy(pile.polygon, pts[:, 0], pts[:, 1])]
    inside = pile.stress(pts[:, 0], pts[:, 1], loads=load).szz - pile.stress(*pts.T).szz
    errs = []
    for d in (0.02, 0.005):
        layer = _thin_layer(pile, x0, x1, d)
        thin = rp.AreaLoad(layer, load.weight / layer.area)
        rl = pile.load_response(thin)
        # compare forces over base intervals (the layer's jumps are smeared over O(d))
        edges = np.linspace(minx, maxx, 41)
        f = np.array([r.force(a, c) - rl.force(a, c) for a, c in zip(edges[:-1], edges[1:])])
        inner = pile.stress(pts[:, 0], pts[:, 1], loads=thin).szz - pile.stress(*pts.T).szz
        errs.append((np.max(np.abs(f)), np.median(np.abs(inner - inside))))
    # O(d): a quarter of the thickness divides the difference by 4 (measured 4.0 for the
    # base forces); the bound 2 is order 1/2
    assert errs[1][0] < 0.5 * errs[0][0] and errs[1][0] < 0.02 * load.weight
    assert errs[1][1] < 0.5 * errs[0][1] + 1e-12 and errs[1][1] < 0.02 * load.q
    assert np.all(np.isfinite(b.szz))


@pytest.mark.slow
def test_surface_load_on_a_fabric_map_is_the_sum_of_point_loads():
    pile = windrow()
    r = pile.load_response(rp.SurfaceLoad(-0.9, 0.7, 1.0))
    xs = np.linspace(-0.9, 0.7, 2001)
    xm = 0.5 * (xs[1:] + xs[:-1])
    top = [pile.polygon.intersection(shapely.LineString([(a, -1), (a, 3)])).bounds[3] for a in xm]
    pts = pile.load_response(
        *[rp.PointLoad(a, b - 1e-12, w) for a, b, w in zip(xm, top, np.diff(xs))]
    )
    edges = np.linspace(-3, 3, 25)
    for lo, hi in zip(edges[:-1], edges[1:]):
        assert abs(r.force(lo, hi) - pts.force(lo, hi)) < 3e-3


@pytest.mark.slow
def test_loads_reach_the_interior_and_superpose():
    pile = windrow()
    pts = np.array([[0.0, 0.5], [-0.8, 0.3], [1.2, 0.2], [0.4, 0.9]])
    area = rp.AreaLoad(pile.polygon, 0.5)
    both = pile.stress(*pts.T, loads=[area])
    assert_allclose(both.szz, 1.5 * pile.stress(*pts.T).szz, rtol=1e-12)
    a, b = rp.SurfaceLoad(-0.5, 0.1, 1.0), rp.SurfaceLoad(0.1, 0.6, 3.0)
    s_ab = pile.stress(*pts.T, loads=[a, b]).szz
    s_a = pile.stress(*pts.T, loads=a).szz
    s_b = pile.stress(*pts.T, loads=b).szz
    assert_allclose(s_ab + pile.stress(*pts.T).szz, s_a + s_b, rtol=1e-12)
    with pytest.raises(rp.InvalidInputError, match="line deltas"):
        pile.stress(*pts.T, loads=rp.PointLoad(0.0, 0.5, 1.0))


def test_a_point_on_an_interface_gets_the_limit_from_below():
    pile = rp.Pile.normal(FPA, 1.0)
    shell = pile.add(rp.Pile.normal(FPA, 1.2).polygon, BCC.right_medium)
    x = 0.8
    y = (C - x) / C  # on the old surface, now an interface
    s = [shell.stress([x], [y + d]).szz[0] for d in (-1e-10, 0.0, 1e-10)]
    assert s[1] == pytest.approx(s[0], abs=1e-8) and s[1] > 0.1
    assert s[2] == pytest.approx(s[0], abs=1e-8)  # szz is continuous across it


def test_a_load_on_a_face_parallel_to_a_ray_runs_down_that_ray():
    """The face of a one-sided pile at psi is parallel to the inward ray: that ray family's
    share of the load is one point force, which arrives on the base as a delta."""
    part = rp.Pile.normal(FPA, 1.0).one_sided(30.0)
    load = rp.SurfaceLoad(-0.5, -0.1, 1.0)
    r = part.load_response(load)
    assert r.delta_force.size >= 1
    force = r.net_force()
    fz, fx = force.fz, force.fx
    assert fz == pytest.approx(load.weight, rel=1e-9) and abs(fx) < 1e-9 * load.weight


# ------------------------------------------------------------------ the independent march
def _l1(res, pile):
    exact = pile.base_stress(res.x).szz
    return np.sum(np.abs(res.szz - exact)) / np.sum(np.abs(exact))


@pytest.mark.slow
@pytest.mark.parametrize(
    "make",
    [
        pytest.param(lambda: leaning(), id="leaning"),
        pytest.param(
            lambda: rp.Pile.normal(FPA, 1.0).add(
                rp.shapes.parent_triangle(0, 1.25, C), BCC.right_medium
            ),
            id="rained-shell",
        ),
        pytest.param(lambda: rp.Pile.normal(FPA, 1.0).pour(0.9, 0.8), id="two-pour"),
        pytest.param(lambda: windrow(), id="windrow"),
    ],
)
def test_fabric_maps_match_the_direct_march_and_converge(make):
    pile = make()
    coarse, fine = (_l1(rp.march(pile, nx=n), pile) for n in (300, 1200))
    # measured 5.7e-4 (leaning), 3.2e-4 (rained shell), 8.7e-4 (two pours), 7.8e-3 (windrow):
    # 5x the windrow's
    assert fine < 4e-2
    # interfaces cut the grid at any angle, so the march converges at first order there: x4
    # refinement gives 4, the bound 1.8 is order 0.42. Measured 3.4, 3.9, 3.2, 3.3
    assert fine < coarse / 1.8


# ------------------------------------------------------------------ refusals
@pytest.mark.parametrize(
    "call, error, text",
    [
        (lambda: rp.Pile.normal(FPA, 1.0).pour(0.0, 0.5), rp.InvalidInputError, "inside the pile"),
        (lambda: rp.Pile.normal(FPA, 1.0).pour(0.0, 1.0), rp.InvalidInputError, "inside the pile"),
        (lambda: rp.Pile.normal(FPA, 1.0).pour(0.0, 0.0), rp.InvalidInputError, "height"),
        (lambda: rp.Pile.normal(FPA, 1.0).pour("a", 1.0), rp.InputTypeError, "x"),
        (
            lambda: rp.Pile.normal(FPA, 1.0).pour(0.5, 2.0, rp.FPA(rp.Material(40))),
            rp.InvalidInputError,
            "another material",
        ),
        (
            lambda: rp.Pile.normal(FPA, 1.0).add(box(-0.1, 0, 0.1, 0.2), BCC.right_medium),
            rp.InvalidInputError,
            "adds no material",
        ),
        (
            lambda: rp.Pile.normal(FPA, 1.0).add(box(-3, 0, 3, 0.1), "BCC"),
            rp.InputTypeError,
            "medium",
        ),
        (
            lambda: rp.Pile.normal(FPA, 1.0).refabric(box(5, 0, 6, 1), BCC.right_medium),
            rp.InvalidInputError,
            "none of the pile",
        ),
        (
            lambda: rp.Pile.from_regions(
                [(box(-1, 0, 1, 0.2), BCC.right_medium), (box(0, 0, 2, 0.2), BCC.right_medium)],
                material=SAND,
            ),
            rp.HistoryError,
            "overlap",
        ),
        (lambda: rp.Pile.from_regions([box(0, 0, 1, 1)], material=SAND), rp.InputTypeError, "pair"),
        (lambda: rp.Pile.from_regions([], material=SAND), rp.HistoryError, "at least one"),
        (
            lambda: rp.Pile.from_regions([(box(0, 0, 1, 1), BCC.right_medium)], material=30),
            rp.InputTypeError,
            "material",
        ),
        (
            lambda: rp.Pile.from_regions([(box(0, 0, 1, 1), "BCC")], material=SAND),
            rp.InputTypeError,
            "medium",
        ),
    ],
)
def test_construction_refusals(call, error, text):
    with pytest.raises(rp.RaypileError) as info:
        call()
    assert type(info.value) is error and text in str(info.value), str(info.value)


def test_a_pour_on_a_pile_that_cannot_stand_is_refused():
    """A steep bin-filled block: the new material is fine, the old face is not."""
    with pytest.raises(rp.InadmissibleShapeError):
        rp.Pile.from_regions([(box(0, 0, 1, 1), FPA.right_medium)], material=SAND)


# ------------------------------------------------------------------ the CLI
OPS = [
    {"op": "normal", "closure": "FPA", "height": 1.0},
    {"op": "pour", "x": 0.9, "height": 0.8},
    {
        "op": "add",
        "region": "POLYGON ((-3 0, 3 0, 0 1.3, -3 0))",
        "medium": {"closure": "BCC", "side": "right"},
    },
    {
        "op": "refabric",
        "region": "POLYGON ((-3 0.9, 3 0.9, 3 2, -3 2, -3 0.9))",
        "medium": {"principal_axis": 30},
    },
    {"op": "carve", "polygon": "POLYGON ((-5 0, 5 0, 5 1.0, -5 1.0, -5 0))"},
]


def test_cli_builds_a_history_from_operations(tmp_path, capsys):
    import json

    from raypile.cli import main, pile_from_ops

    path = tmp_path / "ops.json"
    path.write_text(json.dumps(OPS))
    assert main(["base", "--ops", str(path), "--format", "json", "--points", "11"]) == 0
    table = json.loads(capsys.readouterr().out)
    assert table["base_force"] == pytest.approx(table["weight"], rel=1e-9)
    pile = pile_from_ops(OPS, SAND)
    x = np.array(table["x"])
    assert_allclose(table["szz"], pile.base_stress(x).szz, atol=1e-12)
    assert len(pile.regions) >= 4


@pytest.mark.parametrize(
    "ops, text",
    [
        ([{"op": "pour", "x": 0, "height": 1}], "first step"),
        ([{"op": "normal"}, {"op": "melt"}], "unknown op"),
        ([{"op": "normal"}, {"op": "add", "region": 3, "medium": {}}], "WKT"),
        (
            [
                {"op": "normal"},
                {"op": "add", "region": "POLYGON ((0 0, 1 0, 0 1, 0 0))", "medium": 1},
            ],
            "medium is a JSON object",
        ),
        ([{"op": "normal", "closure": "XYZ"}], "closure must be"),
        ({"op": "normal"}, "JSON list"),
    ],
)
def test_cli_refuses_bad_operations_in_one_line(tmp_path, capsys, ops, text):
    import json

    from raypile.cli import main

    path = tmp_path / "ops.json"
    path.write_text(json.dumps(ops))
    assert main(["base", "--ops", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and text in err, err


@pytest.mark.parametrize(
    "ops, text",
    [
        ([{"op": "normal", "hieght": 3}], "misspelt"),
        ([{"op": "normal"}, {"op": "pour", "x": 0.9, "height": 0.8, "heigth": 5}], "misspelt"),
        (
            [
                {"op": "normal"},
                {
                    "op": "add",
                    "region": "POLYGON ((-3 0, 3 0, 0 1.3, -3 0))",
                    "medium": {"closure": "BCC"},
                },
            ],
            "got keys",
        ),
        (
            [
                {"op": "normal"},
                {
                    "op": "add",
                    "region": "POLYGON ((-3 0, 3 0, 0 1.3, -3 0))",
                    "medium": {"principal_axis": 30, "eta": 2, "mu": 0},
                },
            ],
            "got keys",
        ),
    ],
)
def test_cli_refuses_keys_it_would_ignore(tmp_path, capsys, ops, text):
    import json

    from raypile.cli import main

    path = tmp_path / "ops.json"
    path.write_text(json.dumps(ops))
    assert main(["base", "--ops", str(path)]) == 2
    assert text in capsys.readouterr().err


def test_successive_pours_moving_sideways_stand():
    """Cracks that overlay rounding leaves along old flanks are not new material."""
    pile = rp.Pile.normal(FPA, 0.5, apex_x=-3).pour(-2.63, 0.57).pour(-2.26, 0.64)
    force = pile.base_force()
    fz, fx = force.fz, force.fx
    assert fz == pytest.approx(pile.weight, rel=1e-9) and abs(fx) < 1e-9 * pile.weight


def test_media_on_the_wrong_sides_are_computed_not_crashed():
    tri = rp.shapes.parent_triangle(0, 1, C)
    left, right = tri.intersection(box(-5, 0, 0, 5)), tri.intersection(box(0, 0, 5, 5))
    pile = rp.Pile.from_regions([(left, FPA.right_medium), (right, FPA.left_medium)], material=SAND)
    assert pile.base_force().fz == pytest.approx(pile.weight, rel=1e-9)
    with pytest.raises(rp.InputTypeError, match="sequence"):
        rp.Pile.from_regions(None, material=SAND)


@pytest.mark.parametrize("phi, well_posed", [(20.0, True), (30.0, True), (40.0, False)])
def test_a_second_fpa_pour_on_a_flank_is_well_posed_only_up_to_30_degrees(phi, well_posed):
    """The new grains' inward ray has slope cot(psi); the old flank has slope cot(phi). For
    phi < 30 deg the ray leaves upwards, at 30 deg it runs along the flank (parallel), and for
    phi > 30 deg it leaves downwards into the new grains too: three outgoing rays, and the
    history does not fix the stress on the old flank."""
    m = rp.Material(phi)
    pile = rp.Pile.normal(rp.FPA(m), 1.0)
    x = 0.6 * m.c
    if well_posed:
        two = pile.pour(x, 0.9)
        assert two.base_force().fz == pytest.approx(two.weight, rel=1e-9)
    else:
        with pytest.raises(rp.IllPosedInterfaceError, match="3 outgoing"):
            pile.pour(x, 0.9)


@pytest.mark.parametrize("closure", [FPA, rp.OSL(SAND, eta=1.5), BCC])
def test_a_point_weight_at_the_apex_arrives_whole(closure):
    """Rays from a corner of the material run along a free face: none may be lost."""
    pile = rp.Pile.normal(closure, 1.0)
    for x, y in ((0.0, 1.0), (0.0, 1.0 - 1e-9), (-0.5 * closure.material.c, 0.5)):
        force = pile.load_response(rp.PointLoad(x, y, 1.0)).net_force()
        fz, fx = force.fz, force.fx
        assert fz == pytest.approx(1.0, abs=1e-12) and abs(fx) < 1e-12
        assert pile.green(x, y).base_amplitude.sum() == pytest.approx(1.0, abs=1e-12)


def test_a_point_just_above_a_region_corner_is_not_given_to_that_region():
    tri = Polygon([(-0.5, 0.1), (0.5, 0.1), (0.0, 0.5)])
    pile = rp.Pile.normal(FPA, 1.0).refabric(tri, BCC.right_medium)
    for eps in (1e-8, 3e-9, 1e-10, 1e-13):
        assert pile.stress([0.0], [0.5 + eps]).szz[0] == pytest.approx(0.25, abs=1e-7)


@pytest.mark.xfail(
    strict=True,
    raises=rp.WeightBalanceError,
    reason="known bug: a cut that crosses the base within 5e-10 left of the centreline leaves "
    "a sliver there (6e-9 of the carved pile); the engine misses a breakpoint in it and "
    "refuses the pile. Refused loudly, never wrong. (Found by hypothesis, Dec 2026.)",
)
def test_known_refusal_of_a_sliver_at_the_centreline():
    closure = rp.OSL(rp.Material(44.99999999999999), eta=0.8631854843938334)
    pile = rp.Pile.normal(closure, 0.405378655684015, 0.5074958997137169)
    poly = shapely.from_wkt(
        "POLYGON ((0.5074958992069936 0, 0.5074958997137169 4.05378655684015e-10, "
        "0.5884329126010827 0.0068849415607649, 0.5953755969643583 0, 0.5074958992069936 0))"
    )
    part = pile.carve(poly)
    assert abs(part.base_force().fz / part.weight - 1) < 1e-9
