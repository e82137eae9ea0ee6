"""Rigid supports (issue 8): tunnels, plates and walls as absorbing bodies in the ray engine,
checked by force balance, by the paper's inscribed-plane statement and by the direct march
with absorbing cells."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from shapely.geometry import LineString, Polygon, box
from strategies import carved_piles

import raypile as rp

SAND = rp.Material(30)
FPA = rp.FPA(SAND)
PILE = rp.Pile.normal(FPA, 1.0)
TUNNEL = rp.Support(box(-0.25, 0.0, 0.25, 0.2))


def _balance(p):
    force = p.base_force()
    fz, fx = force.fz, force.fx
    for i in range(len(p.supports)):
        sx, sz = p.support_force(i)
        fz, fx = fz + sz, fx + sx
    return fz, fx


@pytest.mark.slow
@pytest.mark.parametrize(
    "body",
    [
        box(-0.25, 0.0, 0.25, 0.2),  # a culvert on the base
        box(-0.25, 0.1, 0.25, 0.3),  # a buried tunnel (a hole filled by the support)
        box(0.8, 0.0, 3.0, 2.0),  # a wall cutting the right flank
        box(0.3, 0.2, 0.5, 0.35),  # a buried plate off the centreline
    ],
)
def test_supports_carry_the_weight_and_the_march_agrees(body):
    p = PILE.with_supports(rp.Support(body))
    fz, fx = _balance(p)
    assert fz == pytest.approx(p.weight, rel=1e-9) and abs(fx) <= 1e-9 * p.weight
    coarse, fine = rp.march(p, nx=400), rp.march(p, nx=1600)
    errs = []
    # the march absorbs what flows into the support's cells; its faces cut the cells, so the
    # force converges unevenly: measured 0.3%, 0.6%, 2.0%, 1.4% on 400 cells and 0.23%,
    # 0.20%, 0.09%, 0.16% on 1600 for the four bodies (bounds 5x the worst)
    for res, rel in ((coarse, 0.12), (fine, 0.012)):
        exact = p.base_stress(res.x).szz
        errs.append(np.sum(np.abs(res.szz - exact)) / np.sum(np.abs(exact)))
        assert res.support_forces[0][1] == pytest.approx(p.support_force(0)[1], rel=rel)
    # measured errs[1] = 2.2e-3, 2.5e-3, 4.5e-5, 3.2e-3 (5x: 1.6e-2). Converging: x4
    # refinement; the shadows' edges are jumps of szz, where a limited scheme converges like
    # dx^(2/3) in L1 (x2.5); the bound 1/0.6 is order 0.37. Measured 3.3, 3.3, 7.0, 2.9
    assert errs[1] < 2e-2 and errs[1] < 0.6 * errs[0]
    # a comparison, not a tolerance: refining does not make the absorbed force worse (its
    # error changes sign between the grids; 1e-4 of the weight of 1.6 for that)
    assert (
        abs(fine.support_forces[0][1] - p.support_force(0)[1])
        < abs(coarse.support_forces[0][1] - p.support_force(0)[1]) + 1e-4
    )


def test_a_tunnel_on_the_base_casts_a_shadow():
    p = PILE.with_supports(TUNNEL)
    x = np.array([-0.2, 0.0, 0.2])
    assert_allclose(p.base_stress(x).szz, 0.0)  # the tunnel covers the base there
    # above the roof the stress is the normal pile's: only material above a point loads it
    pts = np.array([[0.0, 0.5], [0.3, 0.4], [-0.6, 0.25]])
    assert_allclose(p.stress(*pts.T).szz, PILE.stress(*pts.T).szz, rtol=1e-12)
    # beside the tunnel, below its roof, the material above the roof is hidden
    assert p.stress([0.3], [0.1]).szz[0] < PILE.stress([0.3], [0.1]).szz[0]


def test_a_sloping_plate_feels_the_inscribed_plane_of_the_normal_pile():
    """Sec. 4: a pile poured onto a sloping plate presses on it exactly as the stress on
    the inclined plane inscribed through a normal pile."""
    slope = math.tan(math.radians(10.0))
    y0 = 0.2
    plate = Polygon([(-3, -1), (3, -1), (3, y0 + 3 * slope), (-3, y0 - 3 * slope)])
    p = PILE.with_supports(rp.Support(plate))
    t = p.support_traction(0, n=400)
    # the same plane through the pile without the plate, walked with the material above
    # on its left, as the contact is
    line = LineString([(-1.6, y0 - 1.6 * slope), (1.6, y0 + 1.6 * slope)])
    line = line.intersection(PILE.polygon)
    cut = PILE.traction(line, n=400)
    assert_allclose(np.interp(cut.x, t.x, t.fz), cut.fz, atol=1e-9)
    assert_allclose(np.interp(cut.x, t.x, t.fx), cut.fx, atol=1e-9)
    assert_allclose(t.resultant, cut.resultant, rtol=1e-9, atol=1e-12)
    fz, fx = _balance(p)
    assert fz == pytest.approx(p.weight, rel=1e-9) and abs(fx) < 1e-9


def test_a_body_no_ray_reaches_changes_nothing():
    """A plate lying on the flank, outside the material, neither carries nor hides."""
    c = SAND.c
    on_flank = Polygon([(0.2 * c, 0.8), (0.6 * c, 0.4), (0.6 * c + 0.3, 0.7), (0.2 * c + 0.3, 1.1)])
    p = PILE.with_supports(rp.Support(on_flank))
    x = np.linspace(-1.7, 1.7, 301)
    assert_allclose(p.base_stress(x).szz, PILE.base_stress(x).szz, atol=1e-14)
    assert p.support_force(0) == pytest.approx((0.0, 0.0), abs=1e-14)


@st.composite
def supported_piles(draw):
    parent, part = draw(carved_piles())
    minx, _, maxx, maxy = part.polygon.bounds
    bodies = []
    for _ in range(draw(st.integers(1, 3))):
        x0 = draw(st.floats(0.0, 0.9)) * (maxx - minx) + minx
        w = draw(st.floats(0.02, 0.3)) * (maxx - minx)
        # on the base, or clear of it: a gap of rounding size (1e-9) leaves a sliver of
        # material thinner than the engine's probe steps, which it may refuse
        y0 = draw(st.one_of(st.just(0.0), st.floats(0.02, 0.7))) * maxy
        h = draw(st.floats(0.02, 0.3)) * maxy
        bodies.append(box(x0, y0, x0 + w, y0 + h))
    return part, bodies


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(supported_piles())
def test_random_supports_balance_the_weight_exactly(piles):
    part, bodies = piles
    sups = [rp.Support(b) for b in bodies if b.intersects(part.polygon)]
    assume(sups)
    try:
        p = part.with_supports(*sups)
    except rp.InadmissibleShapeError:
        assume(False)  # a cut that leaves an overhang of free surface cannot stand
    except rp.InvalidInputError as exc:
        assert "no material" in str(exc)
        assume(False)
    fz, fx = _balance(p)
    assert fz == pytest.approx(p.weight, rel=1e-9) and abs(fx) <= 1e-9 * p.weight


@pytest.mark.parametrize("kind", ["surface", "point", "area"])
def test_loads_on_a_supported_pile_are_carried_by_base_and_supports(kind):
    p = PILE.with_supports(rp.Support(box(0.3, 0.0, 0.9, 0.25)))
    load = {
        "surface": rp.SurfaceLoad(0.1, 0.5, 2.0),
        "point": rp.PointLoad(0.35, 0.6, 0.8),
        "area": rp.AreaLoad(box(-0.2, 0.4, 0.4, 0.6).intersection(p.polygon), 1.5),
    }[kind]
    r = p.load_response(load)
    force = r.net_force()
    fz, fx = force.fz, force.fx
    sx, sz = r.support_forces[0]
    assert sz > 0.05 * r.weight  # part of the load lands on the culvert
    assert fz + sz == pytest.approx(r.weight, rel=1e-9) and abs(fx + sx) < 1e-9 * r.weight


@pytest.mark.parametrize(
    "call, error, text",
    [
        (lambda: rp.Support(box(0, 0, 1, 1), friction=-0.1), rp.InvalidInputError, "friction"),
        (
            lambda: rp.Support(box(0, 0, 1, 1), friction=math.inf),
            rp.InvalidInputError,
            "friction",
        ),
        (lambda: rp.Support(box(0, 0, 1, 1), friction=math.nan), rp.InvalidInputError, "friction"),
        (lambda: rp.Support("box"), rp.InputTypeError, "Support.geometry"),
        (lambda: PILE.with_supports(box(0, 0, 1, 1)), rp.InputTypeError, "Support"),
        (lambda: PILE.with_supports(), rp.InvalidInputError, "at least one"),
        (lambda: PILE.with_supports(rp.Support(box(5, 0, 6, 1))), rp.InvalidInputError, "nothing"),
        (
            lambda: PILE.with_supports(rp.Support(box(-3, 0, 3, 2))),
            rp.InvalidInputError,
            "no material",
        ),
        (lambda: PILE.with_supports(TUNNEL).support_force(1), rp.InvalidInputError, "out of range"),
        (lambda: PILE.with_supports(TUNNEL).support_force(True), rp.InputTypeError, "integer"),
        (
            lambda: PILE.traction(LineString([(-3, 0.3), (3, 0.3)])),
            rp.OutsideMaterialError,
            "outside",
        ),
        (lambda: PILE.traction("line"), rp.InputTypeError, "LineString"),
    ],
)
def test_support_refusals(call, error, text):
    with pytest.raises(error, match=text):
        call()


def test_tunnel_load_is_an_envelope_over_histories():
    body = box(-0.25, 0.0, 0.25, 0.2)
    r = rp.tunnel_load(SAND, body, n_eta=5)
    fpa = r.by_history["FPA (poured from a point)"]
    assert fpa == pytest.approx(PILE.with_supports(rp.Support(body)).support_force(0))
    fz = [f[1] for f in r.by_history.values()]
    assert r.vertical == (min(fz), max(fz)) and len(fz) == 7
    assert max(abs(f[0]) for f in r.by_history.values()) < 1e-12  # symmetric: no side thrust
    # the naive load: the weight of the column above the roof
    assert r.overburden == pytest.approx(
        PILE.polygon.intersection(box(-0.25, 0.2, 0.25, 2)).area, rel=1e-12
    )
    one = rp.tunnel_load(PILE, body)
    assert list(one.by_history.values()) == [fpa]
    with pytest.raises(rp.InputTypeError, match="Pile or a raypile.Material"):
        rp.tunnel_load("sand", body)
    with pytest.raises(rp.InvalidInputError, match="carries nothing"):
        rp.tunnel_load(SAND, box(5, 0, 6, 1))


def test_cli_base_with_a_support(tmp_path, capsys):
    from raypile.cli import main

    out = tmp_path / "base.json"
    code = main(
        [
            "base",
            "POLYGON ((-1.7 0, 1.7 0, 0 1, -1.7 0))",
            "--support",
            "POLYGON ((-0.25 0, 0.25 0, 0.25 0.2, -0.25 0.2, -0.25 0))",
            "--out",
            str(out),
        ]
    )
    assert code == 0
    import json

    data = json.loads(out.read_text())
    fz = data["base_force"] + sum(f["Fz"] for f in data["support_forces"])
    assert fz == pytest.approx(data["weight"], rel=1e-9)
    bad = main(["base", "POLYGON ((-1.7 0, 1.7 0, 0 1, -1.7 0))", "--support", "POLYGON ((0 0"])
    assert bad == 2
    assert "--support 1" in capsys.readouterr().err
    wall = "POLYGON ((0.8 0, 3 0, 3 2, 0.8 2, 0.8 0))"
    tri = "POLYGON ((-1.7320508075688772 0, 1.7320508075688772 0, 0 1, -1.7320508075688772 0))"
    code = main(["base", tri, "--support", wall, "--friction", "0.3", "--out", str(out)])
    assert code == 0
    f = json.loads(out.read_text())["support_forces"][0]
    assert f["Fz"] == pytest.approx(0.3 * f["Fx"], rel=1e-9)
    assert main(["base", tri, "--friction", "0.3"]) == 2
    assert "--friction goes with --support" in capsys.readouterr().err
    assert main(["base", tri, "--support", wall, "--friction", "-1"]) == 2
    assert "friction" in capsys.readouterr().err


WALL = box(0.8, 0.0, 3.0, 2.0)


def test_a_rough_vertical_wall_is_the_friction_law_with_mu_equal_to_one_over_v():
    v_in = FPA.right_medium.v_plus  # the ray that arrives at the wall
    rough = PILE.with_supports(rp.Support(WALL))
    law = PILE.with_supports(rp.Support(WALL, friction=1.0 / v_in))
    x = np.linspace(-1.7, 0.8, 251)
    assert_allclose(law.base_stress(x).szz, rough.base_stress(x).szz, atol=1e-12)
    assert_allclose(law.support_force(0), rough.support_force(0), atol=1e-12)
    assert rough.support_traction(0).friction_needed == pytest.approx(1.0 / v_in, rel=1e-9)


@pytest.mark.parametrize("mu", [0.0, 0.3, 1.0])
def test_a_frictional_wall_mobilises_its_friction_and_balances(mu):
    p = PILE.with_supports(rp.Support(WALL, friction=mu))
    t = p.support_traction(0, n=50)
    live = t.normal > 1e-9
    assert_allclose(np.abs(t.shear[live]), mu * t.normal[live], rtol=1e-9, atol=1e-14)
    fx, fz = p.support_force(0)
    assert fz == pytest.approx(mu * fx, rel=1e-9, abs=1e-15)  # a smooth wall takes no weight
    assert fx > 0  # the grains push the wall outwards
    gz, gx = _balance(p)
    assert gz == pytest.approx(p.weight, rel=1e-9) and abs(gx) < 1e-9


@pytest.mark.slow
def test_frictional_wall_forward_trees_agree_with_backward_sums():
    """Point weights traced down (forward, reflecting off the wall) against the base
    stress summed upwards (backward, fed at the wall): two codings of one law."""
    p = PILE.with_supports(rp.Support(WALL, friction=0.4))
    minx, _, maxx, maxy = p.polygon.bounds
    edges = np.linspace(minx, maxx, 11)
    exact = np.array(
        [
            p.load_response(rp.AreaLoad(p.polygon, 1.0)).force(a, b)
            for a, b in zip(edges[:-1], edges[1:])
        ]
    )

    def forward(n):
        gx, gy = np.meshgrid(np.linspace(minx, maxx, n), np.linspace(0, maxy, n))
        dA = (gx[0, 1] - gx[0, 0]) * (gy[1, 0] - gy[0, 0])
        keep = shapely.contains_xy(p.polygon, gx, gy)
        r = p.load_response(*[rp.PointLoad(a, b, dA) for a, b in zip(gx[keep], gy[keep])])
        return np.histogram(r.delta_x, edges, weights=r.delta_force)[0], r.support_forces[0][1]

    # the grid of point weights is a first-order quadrature of the area load (its error
    # goes like the spacing: 3.4% of the wall's force and 0.8% of the largest bin at n = 160,
    # twice that at 80); Richardson's 2 f(n) - f(n/2) removes that term, leaving 0.28% and
    # 0.32% (bounds 5x)
    (f80, w80), (f160, w160) = forward(80), forward(160)
    assert_allclose(2 * f160 - f80, exact, atol=0.02 * max(exact))
    assert 2 * w160 - w80 == pytest.approx(p.support_force(0)[1], rel=0.015)


@pytest.mark.slow
@settings(max_examples=25, deadline=None)
@given(
    st.floats(0.2, 1.5),
    st.floats(0.0, 2.0),
    st.sampled_from([FPA, rp.BCC(SAND), rp.OSL(SAND, eta=1.2)]),
)
def test_random_walls_balance_exactly(xw, mu, closure):
    pile = rp.Pile.normal(closure, 1.0)
    try:
        p = pile.with_supports(rp.Support(box(xw, 0.0, 5.0, 3.0), friction=mu))
    except rp.InvalidInputError:
        assume(False)
    gz, gx = _balance(p)
    assert gz == pytest.approx(p.weight, rel=1e-9) and abs(gx) < 1e-9 * p.weight


def test_a_bin_with_walls_follows_janssen_and_saturates():
    mu, width = 0.3, 1.0
    K = rp.BCC(SAND).right_medium.eta  # sxx = eta szz everywhere in the BCC fabric
    for height in (0.5, 2.0, 8.0):
        b = rp.Pile.bin(SAND, box(-0.5, 0, 0.5, height), walls=mu)
        mean = b.base_force().fz / width
        janssen = width / (2 * K * mu) * (1 - np.exp(-2 * K * mu * height / width))
        # Janssen's slice theory takes the stress uniform across the bin; the rays do not
        # (measured 1.3%, 1.2%, 0.3% from it at heights 0.5, 2, 8): 5x
        assert mean == pytest.approx(janssen, rel=0.07)
        gz, gx = _balance(b)
        assert gz == pytest.approx(b.weight, rel=1e-9) and abs(gx) < 1e-9 * b.weight
        assert b.support_force(0)[1] == pytest.approx(b.support_force(1)[1], rel=1e-9)
    with pytest.raises(rp.InadmissibleShapeError):  # without its walls the fill cannot stand
        rp.Pile.bin(SAND, box(-0.5, 0, 0.5, 0.2))


@pytest.mark.slow
@pytest.mark.parametrize(
    "make",
    [
        lambda: PILE.with_supports(rp.Support(WALL, friction=0.3)),
        lambda: PILE.with_supports(rp.Support(WALL, friction=0.0)),
        lambda: rp.Pile.bin(SAND, box(-0.5, 0, 0.5, 2.0), walls=0.3),
    ],
    ids=["push-wall-0.3", "smooth-wall", "bin-0.3"],
)
def test_frictional_walls_match_the_march_with_a_traction_condition(make):
    """The march knows nothing of rays: at a wall face it imposes |shear| = mu_w normal."""
    p = make()
    errs, wall = [], []
    for nx in (400, 1600):
        res = rp.march(p, nx=nx)
        exact = p.base_stress(res.x).szz
        errs.append(np.sum(np.abs(res.szz - exact)) / np.sum(np.abs(exact)))
        wall.append(
            max(
                abs(a - b)
                for a, b in zip(res.support_forces[-1], p.support_force(len(p.supports) - 1))
            )
        )
    # converging: x4 refinement, the bound 2 is order 1/2 (a limited scheme at a jump: 2/3);
    # measured 5.3 (the bin) at least
    assert errs[1] < 1e-3 and errs[1] < 0.5 * errs[0]
    assert wall[1] < 2e-3 * p.weight and wall[1] <= wall[0] + 1e-6


def test_stability_sees_the_single_ray_family_beside_a_rough_wall():
    """Beside a perfectly rough vertical contact only one ray family survives: beyond
    Coulomb. A wall with moderate friction reflects the other family and stands."""
    rough = PILE.with_supports(rp.Support(WALL)).stability(60)
    assert not rough.stable and rough.max_upsilon > 1.5 and rough.where[0] == pytest.approx(0.8)
    assert PILE.with_supports(rp.Support(WALL, friction=0.3)).stability(60).stable


@pytest.mark.slow
@settings(max_examples=30, deadline=None)
@given(carved_piles(), st.floats(0.0, 1.0), st.floats(0.05, 1.0))
def test_a_body_resting_on_a_top_face_changes_nothing(piles, f, h):
    """A body on the free surface, above the material: no ray reaches it (rays go down)
    and the material it would hide from a point lies above that face, where there is none."""
    _, part = piles
    p, q, n, _, other = part.fabric.boundary_pieces(part.tol)
    ln = np.hypot(*(q - p).T)
    top = np.flatnonzero((other < 0) & (n[:, 1] > 0.05) & (ln > 1e-3 * part.height))
    assume(top.size)
    k = top[int(f * (top.size - 1))]
    a, b = p[k], q[k]
    dh = h * part.height
    body = Polygon([tuple(a), tuple(b), (b[0], b[1] + dh), (a[0], a[1] + dh)])
    body = body.difference(part.polygon)
    assume(body.area > 1e-6 and body.geom_type == "Polygon")
    try:
        sup = part.with_supports(rp.Support(body))
    except rp.InvalidInputError:
        assume(False)  # it touches the pile only within rounding
    x = np.linspace(*part.polygon.bounds[::2], 201)
    scale = max(np.max(np.abs(part.base_stress(x).szz)), part.height)
    assert_allclose(sup.base_stress(x).szz, part.base_stress(x).szz, atol=1e-12 * scale)
    assert np.hypot(*sup.support_force(0)) <= 1e-12 * part.weight


def test_a_load_on_a_face_parallel_to_a_ray_reaches_a_support_whole():
    """The face of a one-sided pile at psi runs along a ray: that share of a load on it
    travels down the face, here into a culvert at its foot."""
    part = PILE.one_sided(30.0).with_supports(rp.Support(box(-0.3, 0, -0.02, 0.05)))
    load = rp.SurfaceLoad(-0.5, -0.1, 1.0)
    r = part.load_response(load)
    force = r.net_force()
    fz, fx = force.fz, force.fx
    sx, sz = r.support_forces[0]
    assert sz > 0.1 * load.weight
    assert fz + sz == pytest.approx(load.weight, rel=1e-9) and abs(fx + sx) < 1e-9


@pytest.mark.slow
def test_hostile_pass_regressions():
    tunnel = PILE.with_supports(TUNNEL)
    # a point load whose rays all end on the tunnel roof
    r = tunnel.load_response(rp.PointLoad(0.0, 0.5, 0.7))
    net = r.net_force()
    assert (net.fx, net.fz) == pytest.approx((0.0, 0.0), abs=1e-14)
    assert r.support_forces[0] == pytest.approx((0.0, 0.7), abs=1e-12)
    # tunnel_load on a pile that already has a support reports the new tunnel
    other = PILE.with_supports(rp.Support(box(-1.0, 0, -0.6, 0.2)))
    (force,) = rp.tunnel_load(other, box(-0.25, 0, 0.25, 0.2)).by_history.values()
    assert force == pytest.approx(other.with_supports(TUNNEL).support_force(1))
    # a surface load where a support covers the top is refused, not mis-balanced
    capped = PILE.with_supports(rp.Support(box(-0.2, 0.9, 0.2, 1.5)))
    with pytest.raises(rp.OutsideMaterialError, match="lies on a support"):
        capped.load_response(rp.SurfaceLoad(-0.05, 0.05, 1.0))
    # the march with a wall face on a band pile's centreline takes the material's waves
    wall = PILE.with_supports(rp.Support(box(0.0, 0.0, 3.0, 2.0)))
    res = rp.march(wall, nx=800)
    exact = wall.base_stress(res.x).szz
    assert np.sum(np.abs(res.szz - exact)) / np.sum(np.abs(exact)) < 1e-3
    assert res.support_forces[0] == pytest.approx(wall.support_force(0), rel=1e-3)
