"""Construction histories of Sec. 4: carved, flattened, one-sided, tilted, bin-filled piles."""

import json

import numpy as np
import pytest
import shapely
from hypothesis import assume, given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from strategies import carved_piles

import raypile as rp
from raypile.cli import main

SAND = rp.Material(30)
PILE = rp.Pile.normal(rp.FPA(SAND), 1.0)


def _dip(pile):
    x = np.linspace(-2, 2, 4001)
    szz = pile.base_stress(x).szz
    return (
        1
        - pile.base_stress([pile.history.interfaces[0] if pile.history.interfaces else 0]).szz[0]
        / szz.max()
    )


# ---------------------------------------------------------------- media
@given(st.floats(5, 40), st.floats(-30, 30))
def test_rotated_fpa_medium_is_fpa_with_turned_axes(psi, t):
    a = rp.Medium.principal_axis(psi).rotated(t)
    b = rp.Medium.principal_axis(psi + t) if abs(psi + t) > 1e-6 else None
    if b is not None:
        assert_allclose([a.eta, a.mu], [b.eta, b.mu], rtol=1e-9, atol=1e-9)


@given(st.floats(0.2, 3), st.floats(-1.5, 1.5), st.floats(-20, 20))
def test_rotation_round_trip(eta, mu, t):
    m = rp.Medium(eta, mu)
    try:
        back = m.rotated(t).rotated(-t)
    except ValueError:
        return  # the rotated closure is not hyperbolic: refused, not returned wrong
    assert_allclose([back.eta, back.mu], [eta, mu], rtol=1e-9, atol=1e-9)


# ---------------------------------------------------------------- Fig. 10
@pytest.mark.parametrize("phi", [20.0, 25.0, 30.0, 35.0, 40.0])
def test_beta_max_closed_form_equals_engine(phi):
    closed = rp.beta_max(phi)
    psi = np.radians(rp.Material(phi).psi_deg)
    assert_allclose(np.tan(psi - np.radians(closed)), np.tan(psi) ** 3, rtol=1e-12)
    assert_allclose(rp.beta_max(phi, method="rays"), closed, atol=1e-6)


def test_beta_max_paper_value_and_stability_verdicts():
    # the paper's value to three decimals: its rounding alone is up to 5e-4 (measured 3.9e-4)
    assert rp.beta_max(30) == pytest.approx(19.107, abs=1e-3)
    b = rp.beta_max(30)
    assert PILE.one_sided(b - 0.5).stability(60).stable
    bad = PILE.one_sided(b + 1.0).stability(60)
    assert not bad.stable and bad.max_upsilon > 1 and "yields" in bad.verdict
    assert PILE.stability(60).stable


def test_fig10c_one_sided_pile_has_lopsided_hump():
    part = PILE.one_sided(15.0)
    x = np.linspace(-SAND.c, 0, 20001)
    szz = part.base_stress(x).szz
    apex = max(part.polygon.exterior.coords, key=lambda p: p[1])
    # the maximum sits where the outgoing (leftmost) ray from the new apex meets the base
    c1 = rp.FPA(SAND).c1
    # the argmax on the grid finds the peak to half a step (measured 4.4e-5, half of 8.7e-5)
    assert_allclose(x[np.argmax(szz)], apex[0] - c1 * apex[1], atol=2 * (x[1] - x[0]))
    assert szz.max() > part.base_stress([apex[0]]).szz[0]
    assert_allclose(part.base_force().fz, part.weight, rtol=1e-10)


# ---------------------------------------------------------------- Figs. 9, 11, 12
def test_fig9b_flattened_pile_has_the_larger_dip():
    carved = PILE.flatten(20.0)
    natural = rp.Pile.normal(rp.FPA(rp.Material(20)), carved.height)
    assert_allclose(carved.height, natural.height)
    assert _dip(carved) > _dip(natural) > 0


def test_fig12_truncation_removes_the_dip():
    dips = [_dip(PILE.truncate(h)) for h in (0.9, 0.7, 0.55)]
    assert all(a > b > 0 for a, b in zip(dips, dips[1:]))
    # a plateau once the cut reaches the apex characteristics' crossing (here h <= 1/2)
    for h in (0.5, 0.3):
        assert _dip(PILE.truncate(h)) < 1e-9
    # the centre does not feel the cut until then: szz(0) stays 1/2 (rays from above
    # the cut reach the centre only through the outer region)
    assert_allclose(PILE.truncate(0.6).base_stress([0.0]).szz, 0.5, rtol=1e-12)


def test_fig11_asymmetric_pile_geometry():
    part = PILE.asymmetric(30, 12)
    apex = max(part.polygon.exterior.coords, key=lambda p: p[1])
    assert_allclose(apex, (0.0, np.tan(np.radians(12)) / np.tan(np.radians(30))), atol=1e-12)
    st_ = part.base_stress([-1e-12, 1e-12])
    assert abs(st_.szz[1] - st_.szz[0]) > 0.05


def test_tilted_repose():
    assert rp.tilted_repose(30, 0) == pytest.approx(30.0)
    vals = [rp.tilted_repose(30, t) for t in (1, 3, 6, 10)]
    assert all(a > b for a, b in zip(vals, vals[1:]))
    assert 30 - vals[0] < 0.05  # hardly any change for a small tilt (Fig. 9d)
    t = 6.0
    alpha = vals[2] - t
    assert rp.Pile.tilted(rp.FPA(SAND), alpha - 0.2, t).stability(60).stable
    assert not rp.Pile.tilted(rp.FPA(SAND), alpha + 0.5, t).stability(60).stable


@pytest.mark.slow
def test_tilted_and_bin_piles_match_finite_volumes():
    for pile in (
        rp.Pile.tilted(rp.FPA(SAND), 22, 5),
        rp.Pile.bin(SAND, PILE.truncate(0.5).polygon),
    ):
        res = rp.march(pile, nx=1200)
        ex = pile.base_stress(res.x)
        assert np.sum(np.abs(res.szz - ex.szz)) / np.sum(np.abs(ex.szz)) < 5e-4


def test_bin_pile_is_bcc_like():
    tri = PILE.polygon
    binned = rp.Pile.bin(SAND, tri)
    bcc = rp.Pile.normal(rp.BCC(SAND), 1.0)
    x = np.linspace(-1.8, 1.8, 301)
    assert_allclose(binned.base_stress(x).szz, bcc.base_stress(x).szz, atol=1e-12)
    assert _dip(binned) < 1e-12  # a plateau, no dip


def test_crater_and_terraces():
    # the inner wall of a crater is a one-sided face: its repose angle is beta_max
    b = rp.beta_max(30)
    for depth in (0.3, 0.6):
        assert PILE.crater(depth, b - 0.3).stability(60).stable
        assert not PILE.crater(depth, b + 0.3).stability(60).stable
    crater = PILE.crater(0.5, 15.0)
    assert_allclose(crater.base_force().fz, crater.weight, rtol=1e-10)
    with pytest.raises(rp.InadmissibleShapeError):
        PILE.crater(0.5, 40.0)  # steeper than the inward characteristics (30 deg)
    terr = PILE.terraced([0.2, 0.45], 0.15)
    assert_allclose(terr.base_force().fz, terr.weight, rtol=1e-10)
    assert terr.weight < PILE.weight


def test_history_refusals():
    with pytest.raises(rp.AngleRangeError):
        PILE.flatten(35)
    with pytest.raises(rp.HistoryError):
        rp.Pile.bin(SAND, PILE.polygon).truncate(0.5)
    with pytest.raises(rp.InvalidInputError):
        PILE.truncate(1.5)
    with pytest.raises(rp.InvalidInputError):
        PILE.one_sided(10, side="up")


def test_upsilon_flags_tension():
    part = rp.Pile.normal(rp.OSL(SAND, eta=1.4), 1.0).asymmetric(30, 12)
    st_ = part.base_stress([1e-9])
    assert st_.szz[0] < 0
    s = part.stress(1e-6, 1e-6)
    assert np.isinf(rp.upsilon(s.szz, s.sxz, s.sxx, 30)) or s.upsilon(30) > 1


# ---------------------------------------------------------------- loads
@pytest.mark.slow
@given(carved_piles(), st.floats(0, 1), st.floats(0, 1), st.floats(0.1, 3), st.floats(0, 1))
def test_loads_on_random_carved_piles_are_carried_exactly(piles, f0, f1, q, fp):
    _, part = piles
    geom = max(shapely.get_parts(part.polygon), key=lambda g: g.area)
    # where the material is at least 2% of the height thick (the strategy also makes
    # slivers along the base, on which nothing can rest)
    inner = geom.buffer(-0.02 * part.height)
    assume(inner.geom_type == "Polygon" and not inner.is_empty)
    minx, _, maxx, _ = inner.bounds
    a, b = sorted((f0, f1))
    x0 = minx + (0.01 + 0.97 * a) * (maxx - minx)
    x1 = minx + (0.02 + 0.97 * b) * (maxx - minx)
    p = inner.exterior.interpolate(fp, normalized=True)
    loads = [rp.SurfaceLoad(x0, x1, q), rp.PointLoad(p.x, p.y, 2.0 * q), rp.AreaLoad(inner, 0.5)]
    try:
        r = part.load_response(*loads)
    except rp.WeightBalanceError:
        # a rare loud refusal (an area load whose buffered outline has many tiny arcs; see
        # the closing note of issue 7): the property is about the answers given
        assume(False)
    expected = sum(
        0.5 * ld.region.area if isinstance(ld, rp.AreaLoad) else ld.weight for ld in loads
    )
    assert_allclose(r.force(), expected, rtol=1e-9)
    assert_allclose(r.weight, expected, rtol=1e-9)
    # vertical loads put no net shear on the base (rays conserve int sxz dx)
    point_and_surface = part.load_response(*[ld for ld in loads if not isinstance(ld, rp.AreaLoad)])
    assert abs(point_and_surface.net_force().fx) <= 1e-9 * expected


def test_surface_load_equals_sum_of_point_loads():
    pile = rp.Pile.normal(rp.OSL(SAND, eta=0.8), 1.0)
    r = pile.load_response(rp.SurfaceLoad(-0.6, 0.5, 1.0))
    xs = np.linspace(-0.6, 0.5, 4001)
    xm = 0.5 * (xs[1:] + xs[:-1])
    ym = 1 - np.abs(xm) * SAND.tan_phi - 1e-12
    edges = np.linspace(-2, 2, 21)
    pts = pile.load_response(*[rp.PointLoad(a, b, w) for a, b, w in zip(xm, ym, np.diff(xs))])
    for lo, hi in zip(edges[:-1], edges[1:]):
        assert abs(r.force(lo, hi) - pts.force(lo, hi)) < 2e-3


def test_area_load_is_extra_density():
    part = PILE.truncate(0.6)
    r = part.load_response(rp.AreaLoad(part.polygon, 0.5))
    x = np.linspace(-1.7, 1.7, 101)
    assert_allclose(r.base_stress(x).szz, 0.5 * part.base_stress(x).szz, atol=1e-12)
    both = part.base_stress(x, loads=[rp.AreaLoad(part.polygon, 0.5)])
    assert_allclose(both.szz, 1.5 * part.base_stress(x).szz, atol=1e-12)


def test_footprint_differs_between_closures():
    load = rp.SurfaceLoad(0.30, 0.36, 10.0)
    x = np.linspace(-1.7, 1.7, 3401)
    shapes = {}
    for cl in (rp.FPA(SAND), rp.BCC(SAND), rp.OSL(SAND, eta=0.8)):
        r = rp.Pile.normal(cl, 1.0).load_response(load)
        shapes[cl.name] = r.base_stress(x).szz
        assert_allclose(r.force(), load.weight, rtol=1e-10)
    # BCC has no reflection: nothing reaches the far side of the centreline beyond its ray
    assert np.abs(shapes["FPA"] - shapes["BCC"]).max() > 1.0
    assert shapes["FPA"].min() < 0 <= shapes["BCC"].min()  # R < 0: FPA's reflected ray pulls


def test_load_refusals():
    with pytest.raises(rp.OutsideMaterialError):
        PILE.load_response(rp.PointLoad(3.0, 0.5, 1.0))
    with pytest.raises(rp.OutsideMaterialError):
        PILE.load_response(rp.SurfaceLoad(1.5, 2.5, 1.0))
    with pytest.raises(rp.InvalidInputError):
        rp.SurfaceLoad(1.0, 0.5, 1.0)
    with pytest.raises(rp.InvalidInputError, match="delta"):
        PILE.base_stress([0.0], loads=[rp.PointLoad(0.0, 0.5, 1.0)])
    with pytest.raises(rp.InputTypeError):
        PILE.load_response("heavy")
    with pytest.raises(rp.NonFiniteInputError):
        rp.PointLoad(0.0, float("nan"), 1.0)


# ---------------------------------------------------------------- command line
@pytest.mark.slow
def test_cli_base_formats(tmp_path, capsys):
    wkt = "POLYGON ((-1.7 0, 1.7 0, 0.3 0.6, -0.3 0.6, -1.7 0))"
    assert main(["base", wkt, "--points", "11"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1] == "x,szz,sxz,sxx" and len(out) > 12
    gj = tmp_path / "p.geojson"
    gj.write_text(
        json.dumps(
            {
                "type": "Feature",
                "geometry": {
                    "type": "Polygon",
                    "coordinates": [[[-1.7, 0], [1.7, 0], [0.3, 0.6], [-0.3, 0.6], [-1.7, 0]]],
                },
            }
        )
    )
    js = tmp_path / "o.json"
    png = tmp_path / "o.png"
    assert (
        main(
            [
                "base",
                str(gj),
                "--closure",
                "OSL",
                "--eta",
                "0.8",
                "--out",
                str(js),
                "--figure",
                str(png),
            ]
        )
        == 0
    )
    data = json.loads(js.read_text())
    assert_allclose(data["base_force"], data["weight"], rtol=1e-9)
    assert png.stat().st_size > 10000
    cs = tmp_path / "p.csv"
    cs.write_text("x,y\n-1.7,0\n1.7,0\n0.3,0.6\n-0.3,0.6\n")
    assert main(["base", str(cs), "--history", "bin", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["history"].startswith("filled into a bin")


@pytest.mark.parametrize(
    "args",
    [
        ["POLYGON ((0 0, 1 0, 0 1, 0 0))"],  # vertical wall: cannot stand
        ["no-such-file.csv"],
        ["POLYGON ((0 0, 1 1, 1 0, 0 1, 0 0))"],  # self-intersecting
        ["POLYGON ((-1 0, 1 0, 0 0.5, -1 0))", "--closure", "OSL"],  # OSL without eta
        ["POLYGON ((-1 0, 1 0, 0 0.5, -1 0))", "--phi", "95"],
        ["POLYGON ((-1 0, 1 0, 0 0.5, -1 0))", "--height", "0.3"],  # outside the parent
    ],
)
def test_cli_base_errors_are_one_line(args, capsys):
    assert main(["base", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("raypile: error:") and err.count("\n") == 1
