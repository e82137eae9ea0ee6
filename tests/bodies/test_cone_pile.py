"""Axisymmetric piles as objects (rp.Cone): the normal cone against the RSF ODE, carved cones
by weight and convergence, refusals, the 3D crater and focusing onto the axis."""

import math
import warnings

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import raypile as rp
from raypile.march.axisym import march_axisym


def l1(a, b, r):
    """Relative L1 of two base profiles over the base area (weights r dr)."""
    return float(np.sum(np.abs(a - b) * r) / np.sum(np.abs(b) * r))


def closure(name, phi=33.0):
    m = rp.Material(phi)
    if name.startswith("OSL"):
        return rp.OSL(m, eta=float(name[3:]))
    return {"FPA": rp.FPA, "BCC": rp.BCC, "IFE": rp.IFE}[name](m)


PAIRS = [
    ("FPA", "D1"),
    ("FPA", "D2"),
    ("BCC", "D1"),
    ("BCC", "D2"),
    ("BCC", "D3"),
    ("OSL0.8", "D1"),
    ("OSL0.8", "D2"),
    ("OSL1.2", "D3"),
    ("IFE", "D1"),
]


@pytest.mark.slow
@pytest.mark.parametrize("prim, sec", PAIRS)
def test_normal_cone_march_matches_rsf(prim, sec):
    """The march on the default grid against the RSF ODE (an independent route): L1 well
    below the 1e-3 the march promises, and the weight to rounding."""
    cone = rp.Cone.normal(closure(prim), secondary=sec, height=1.0)
    r = np.linspace(0.0, cone.polygon.bounds[2], 801)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rp.CoulombWarning)
        ref = cone.base_stress(r, method="rsf")
    got = cone.base_stress(r, method="march")
    assert ref.method == "rsf" and got.method == "march"
    assert l1(got.szz, ref.szz, r) < 2.5e-4  # measured 4.8e-5 at most (BCC + D1, D3)
    # .error is twice the difference from the march on 200 cells: it covers the error if the
    # march converges at order >= 0.6 (in the max norm, first order at the kinks); measured
    # error / estimate 0.24 (IFE + D1) .. 0.50 (OSL1.2 + D3)
    assert np.max(np.abs(got.szz - ref.szz)) < np.max(got.error) + 1e-4
    assert abs(cone.base_force(method="march").fz / cone.weight - 1) < 1e-9
    assert abs(cone.base_force(method="rsf").fz / cone.weight - 1) < 1e-7


@pytest.mark.slow
def test_march_converges_at_second_order_on_the_normal_cone():
    cone = rp.Cone.normal(rp.FPA(rp.Material(33)), secondary="D1")
    r = np.linspace(0, cone.polygon.bounds[2], 1001)
    ref = cone.base_stress(r, method="rsf").szz
    errs = []
    for nr in (100, 200, 400):
        m = cone.march_solution(nr)
        errs.append(l1(cone.base_march(m, r)[0], ref, r))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 1.4), (errs, orders)


def test_interior_stress_matches_rsf():
    cone = rp.Cone.normal(rp.BCC(rp.Material(30)), secondary="D2", height=2.0, rho_g=3.0)
    R, Y = np.meshgrid(np.linspace(0, 3.0, 40), np.linspace(0.05, 1.8, 30))
    a = cone.stress(R, Y, method="rsf")
    b = cone.stress(R, Y, method="march")
    inside = ~np.isnan(a.szz)
    assert inside.sum() > 300
    scale = 3.0 * 2.0
    for name in ("szz", "srz", "srr", "scc"):
        da = np.abs(getattr(a, name) - getattr(b, name))[inside]
        assert np.mean(da) / scale < 1e-3, name
    # radial scaling of the RSF: s/z depends on r/z only
    z = 2.0 - Y
    S = R / (rp.Material(30).c * z)
    prof = rp.cone_profile(rp.BCC(rp.Material(30)), "D2", np.clip(S, 0, 2).ravel())
    assert_allclose(a.szz[inside], (3.0 * z.ravel() * prof.szz)[inside.ravel()], rtol=1e-9)


@pytest.mark.slow
def test_stress_conventions_and_outside():
    cone = rp.Cone.normal(rp.FPA(rp.Material(33)), secondary="D1")
    st_ = cone.stress([0.5, 5.0], [0.2, 0.2])
    assert st_.srz[0] > 0  # shear outward under the flank
    assert np.isnan(st_.szz[1])  # outside the material
    b = cone.base_stress([0.0, cone.polygon.bounds[2], 10.0], method="march")
    assert b.szz[1] == 0 and b.szz[2] == 0 and b.szz[0] > 0
    assert_allclose(b.srr[0], b.scc[0], rtol=1e-6)  # on the axis s_rr = s_cc
    ups = st_.upsilon(33.0)
    ups3 = st_.upsilon(33.0, three_d=True)
    assert ups3[0] >= ups[0] - 1e-12  # the hoop stress can only widen the Mohr circle


# ---------------------------------------------------------------------- carved cones
def _carved(cone, kind, a, b):
    if kind == "truncate":
        return cone.truncate(a * cone.height)
    if kind == "crater":
        return cone.crater(a * cone.height, b * 18.0)
    return cone.terraced([a * 0.6 * cone.height], 0.2 * b * cone.polygon.bounds[2])


@pytest.mark.slow
@settings(max_examples=12)
@given(
    prim=st.sampled_from(["FPA", "BCC", "OSL0.8", "OSL1.2"]),
    sec=st.sampled_from(["D1", "D2", "D3"]),
    phi=st.floats(25.0, 40.0),
    kind=st.sampled_from(["truncate", "crater", "terraced"]),
    a=st.floats(0.2, 0.8),
    b=st.floats(0.2, 1.0),
)
def test_carved_cones_carry_their_weight_and_converge(prim, sec, phi, kind, a, b):
    """Every carved cone: the march carries the weight to 1e-6 (here to 1e-9), or the pair
    is refused loudly for focusing weight onto the axis (D2 under a crater)."""
    cl = closure(prim, phi)
    if sec == "D2" and cl.eta > 1:
        with pytest.raises(rp.InvalidInputError, match="passive centre"):
            rp.Cone.normal(cl, secondary=sec)
        return
    cone = rp.Cone.normal(cl, secondary=sec, height=1.5)
    cone.march_nr = 200
    part = _carved(cone, kind, a, b)
    try:
        force = part.base_force().fz
    except rp.AxisFocusingError as exc:
        # D2 (a corner on FPA's axis; steep K(U) for eta near 1): inward shear at the axis
        assert sec == "D2" and exc.K > 0 and exc.amplification > 0
        return
    assert abs(force / part.weight - 1) < 1e-9
    r = np.linspace(0, part.polygon.bounds[2], 600)
    fine = part.base_stress(r)
    coarse = part.march_solution(100)
    # measured 1.4e-3 at most (default examples), 1.6e-3 (HYPOTHESIS_PROFILE=dev runs): 5x
    assert l1(part.base_march(coarse, r)[0], fine.szz, r) < 8e-3
    assert np.all(fine.szz >= -1e-9)


@pytest.mark.slow
def test_carved_cone_converges_on_refinement():
    """Self-convergence on a cone with a crater (kinks where the characteristics from the
    rim and the tip cross): the differences between successive grids shrink."""
    part = rp.Cone.normal(rp.FPA(rp.Material(33)), secondary="D1").crater(0.4, 15)
    r = np.linspace(0, part.polygon.bounds[2], 1001)
    prof = [part.base_march(part.march_solution(n), r)[0] for n in (100, 200, 400, 800)]
    d = [l1(prof[i], prof[-1], r) for i in range(3)]
    assert d[0] > d[1] > d[2]
    assert d[2] < 1e-3  # the default grid (400) is within 1e-3 of the 800-cell solution


def test_weight_and_volume():
    cone = rp.Cone.normal(rp.FPA(rp.Material(33)), secondary="D1", height=2.0, rho_g=10.0)
    c = rp.Material(33).c
    assert_allclose(cone.volume, math.pi * (2 * c) ** 2 * 2.0 / 3.0, rtol=1e-12)
    assert_allclose(cone.weight, 10.0 * cone.volume)
    top = cone.truncate(1.0)
    # frustum volume
    r1, r2, h = 2 * c, c, 1.0
    assert_allclose(top.volume, math.pi * h * (r1**2 + r1 * r2 + r2**2) / 3, rtol=1e-12)
    assert abs(top.base_force().fz / top.weight - 1) < 1e-9


def test_carving_composes_and_keeps_fabric():
    cone = rp.Cone.normal(rp.BCC(rp.Material(30)), secondary="D3", mu_tilde=0.1)
    part = cone.truncate(0.7).crater(0.5, 10)
    assert part.secondary.mu_tilde == 0.1
    assert part.closure is cone.closure
    assert part.polygon.area < cone.truncate(0.7).polygon.area
    poly = shapely.Polygon([(0, 0), (1.2, 0), (0.6, 0.3), (0, 0.45)])
    notch = cone.carve(poly)
    assert abs(notch.base_force().fz / notch.weight - 1) < 1e-9
    assert not notch.is_normal and cone.is_normal


def test_base_map():
    cone = rp.Cone.normal(rp.FPA(rp.Material(33)), secondary="D1")
    X, Y, p = cone.base_map(101)
    R = np.hypot(X, Y)
    assert p.shape == (101, 101)
    assert np.all(p[R > cone.polygon.bounds[2]] == 0)
    # the integral over the plane is the weight (the grid spans the footprint)
    dA = (X[0, 1] - X[0, 0]) ** 2
    assert abs(np.sum(p) * dA / cone.weight - 1) < 2e-2
    # the ring of maximum pressure: off the axis (the dip)
    k = np.unravel_index(np.argmax(p), p.shape)
    assert R[k] > 0.2


# ---------------------------------------------------------------------- refusals
def test_bad_input_is_refused():
    fpa = rp.FPA(rp.Material(33))
    cone = rp.Cone.normal(fpa, secondary="D1")
    with pytest.raises(rp.InputTypeError):
        rp.Cone.normal("FPA")
    with pytest.raises(rp.OutsideMaterialError, match="r >= 0"):
        rp.Cone(shapely.Polygon([(-0.1, 0), (1, 0), (0, 0.5)]), fpa)
    with pytest.raises(rp.OutsideMaterialError, match="outside"):
        cone.carve(shapely.Polygon([(0, 0), (3, 0), (0, 0.5)]))
    with pytest.raises(rp.InvalidGeometryError, match="Self-intersection"):
        cone.carve(shapely.Polygon([(0, 0), (1, 0.3), (1, 0), (0, 0.3)]))
    with pytest.raises(rp.InadmissibleShapeError, match="does not rest"):
        rp.Cone(shapely.Polygon([(0, 0.1), (0.5, 0.1), (0, 0.5)]), fpa)
    with pytest.raises(rp.InadmissibleShapeError, match="hole"):
        ring = shapely.Polygon([(0, 0), (1.4, 0), (0, 0.9)]).difference(
            shapely.Point(0.5, 0.3).buffer(0.1)
        )
        cone.carve(ring)
    with pytest.raises(rp.InvalidInputError, match="passive centre"):
        rp.Cone.normal(rp.OSL(rp.Material(33), eta=1.2), secondary="D2")
    with pytest.raises(rp.InvalidInputError, match="r must be >= 0"):
        cone.stress(-1.0, 0.1)
    with pytest.raises(rp.NonFiniteInputError):
        cone.base_stress([np.nan])
    with pytest.raises(rp.InvalidInputError, match="rsf"):
        cone.truncate(0.5).stress(0.1, 0.1, method="rsf")
    with pytest.raises(rp.InvalidInputError):
        cone.crater(0.4, 95)
    with pytest.raises(rp.InvalidInputError):
        cone.march_nr = 4


def test_faces_that_cannot_stand_are_refused_naming_the_face():
    fpa = rp.FPA(rp.Material(30))
    cone = rp.Cone.normal(fpa, secondary="D1")
    # a crater wall steeper than the inward characteristic (30 deg for FPA at 30 deg)
    with pytest.raises(rp.InadmissibleShapeError, match="characteristic") as exc:
        cone.crater(0.4, 40)
    (p, q) = exc.value.edge
    assert p[0] == 0.0 or q[0] == 0.0  # the wall starts on the axis
    # an outer face steeper than the outward characteristic
    with pytest.raises(rp.InadmissibleShapeError, match="cannot stand"):
        cone.carve(shapely.Polygon([(0, 0), (0.8, 0), (0.8, 0.3), (0, 0.5)]))
    # an overhang
    with pytest.raises(rp.InadmissibleShapeError, match="overhang"):
        cone.carve(shapely.Polygon([(0, 0), (0.5, 0), (0.9, 0.2), (0, 0.4)]))
    # IFE cannot carry a face steeper than its repose angle
    ife = rp.Cone.normal(rp.IFE(rp.Material(30)), secondary="D1")
    with pytest.raises(rp.InadmissibleShapeError, match="steeper"):
        ife.crater(0.4, 31)


def test_march_refuses_a_lost_weight(monkeypatch):
    """The march's own balance check stays behind the geometric one."""
    fpa = rp.FPA(rp.Material(30))
    cone = rp.Cone.normal(fpa, secondary="D1")
    monkeypatch.setattr(rp.Cone, "_check_admissible", lambda self: None)
    bad = cone.carve(shapely.Polygon([(0, 0), (0.6, 0), (0.6, 0.6), (0, 0.6)]))
    with pytest.raises(rp.InadmissibleShapeError, match="weight|left"):
        march_axisym(bad, nr=100)


# ---------------------------------------------------------------------- the 3D crater
@pytest.mark.slow
def test_fpa_d2_focuses_onto_the_axis_under_a_crater():
    """FPA + D2: the hoop source amplifies inward shear next to the axis at the rate
    (tan phi + sec phi)/r and damps outward shear; under a crater inward shear reaches the
    axis at its tip, and it is reported there on every grid, never smoothed away."""
    phi = math.radians(30)
    part = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D2").crater(0.3, 15)
    for nr in (50, 100, 200):
        with pytest.raises(rp.AxisFocusingError, match="line load") as exc:
            march_axisym(part, nr=nr)
        assert_allclose(exc.value.K, math.tan(phi) + 1 / math.cos(phi), rtol=1e-6)
        r, y = exc.value.where
        # the tip (0, 0.7), to the march's cells: measured 2.55, 1.53, 0.51 cells from the
        # axis and 0.004, 0.027, 0.019 from y = 0.7 at nr = 50, 100, 200
        assert r < 4.5 * part.polygon.bounds[2] / nr and abs(y - 0.7) < 0.15
    # the same march without the hoop source's corner (D1) is regular there
    d1 = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D1").crater(0.3, 15)
    res = march_axisym(d1, nr=100)
    assert np.min(res.field_srz[:, 0]) < 0  # inward shear does reach the axis
    # outward shear at the axis (the normal cone, a low terrace) is regular under D2
    normal = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D2")
    assert abs(normal.base_force(method="march").fz / normal.weight - 1) < 1e-9
    low = normal.terraced([0.3], 0.2)
    assert abs(low.base_force().fz / low.weight - 1) < 1e-9
    # a truncation leaves the axis isotropic (U = 0 exactly, at D2's corner): regular, and
    # rounding there is not allowed to seed the instability (the same on every grid)
    for h in (0.6, 0.8, 0.9):
        top = normal.truncate(h)
        axis = [top.march_solution(n).axis_value(top.march_solution(n).szz) for n in (100, 400)]
        assert abs(axis[0] - axis[1]) < 1.5e-3  # discretisation: measured 2.5e-4 at most
        assert abs(top.base_force().fz / top.weight - 1) < 1e-9
    # a terrace whose characteristics bring inward shear to the axis near the base is not
    with pytest.raises(rp.AxisFocusingError):
        normal.terraced([0.5], 0.1).base_force()
    with pytest.raises(rp.AxisFocusingError):
        rp.crater_repose(rp.FPA(rp.Material(30)), "D2", nr=100)
    # a smooth hoop source with a positive rate (D3, mu~ > mu) is not a corner: regular
    d3 = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary=rp.D3(rp.FPA(rp.Material(30)).mu + 0.3))
    assert abs(d3.crater(0.3, 15).base_force().fz / d3.crater(0.3, 15).weight - 1) < 1e-9


@pytest.mark.slow
def test_crater_repose_fpa_d1_is_beta_max_at_every_depth():
    b = rp.beta_max(30)
    for depth in (0.3, 0.6):
        res = rp.crater_repose(rp.FPA(rp.Material(30)), "D1", depth=depth, nr=200, full=True)
        assert res.interior is None and res.angle == res.face
        assert_allclose(res.angle, b, atol=1e-6)
    # and the march sees the yield just beyond it, in the interior beside the wall
    part = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D1", height=1.0).crater(0.5, b + 2.0)
    part.march_nr = 200
    assert not part.stability().stable


@pytest.mark.slow
def test_crater_repose_bcc_d2_is_set_by_the_axis():
    """BCC + D2: the walls themselves could stand up to phi, but the interior near the tip
    yields first: a 3D effect, nearly independent of the depth."""
    bcc = rp.BCC(rp.Material(30))
    res = [rp.crater_repose(bcc, "D2", depth=d, nr=200, full=True) for d in (0.3, 0.6)]
    for r in res:
        assert r.interior is not None and r.angle < r.face - 2.0
    assert abs(res[0].angle - res[1].angle) < 1.0
    # just below the angle the crater stands; well above it, it yields
    cone = rp.Cone.normal(bcc, secondary="D2")
    cone.march_nr = 200
    assert cone.crater(0.3, res[0].angle - 0.5).stability().stable
    assert not cone.crater(0.3, res[0].angle + 2.0).stability().stable


def test_crater_repose_bad_input():
    fpa = rp.FPA(rp.Material(30))
    with pytest.raises(rp.InvalidInputError, match="depth"):
        rp.crater_repose(fpa, depth=1.2)
    with pytest.raises(rp.InputTypeError):
        rp.crater_repose("FPA")
    with pytest.raises(rp.InvalidInputError):
        rp.crater_repose(fpa, "D4")


# ---------------------------------------------------------------------- command line
@pytest.mark.slow
def test_cli_cone_writes_table_and_figure(tmp_path, capsys):
    import json

    from raypile.cli import main

    out = tmp_path / "cone.json"
    fig = tmp_path / "cone.png"
    args = ["cone", "--crater", "0.4,15", "--nr", "100", "--out", str(out), "--figure", str(fig)]
    assert main(args) == 0
    table = json.loads(out.read_text())
    assert table["method"] == "march" and "error" in table
    assert table["base_force"] == pytest.approx(table["weight"], rel=1e-9)
    cone = rp.Cone.normal(rp.FPA(rp.Material(33)), secondary="D1").crater(0.4, 15)
    assert table["weight"] == pytest.approx(cone.weight, rel=1e-12)
    assert fig.stat().st_size > 5000
    assert capsys.readouterr().out == ""
    # the normal cone by the RSF, as CSV on stdout, at given radii
    assert main(["cone", "--closure", "BCC", "--secondary", "D2", "--r", "0,0.5"]) == 0
    text = capsys.readouterr().out
    assert "method rsf" in text and text.count("\n") == 4  # comment, header, two rows
    # a carving given as WKT in the (r, y) half-plane
    wkt = "POLYGON ((0 0, 1.2 0, 0.6 0.3, 0 0.45, 0 0))"
    assert main(["cone", wkt, "--points", "5"]) == 0
    assert "r,szz,srz,srr,scc" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, text",
    [
        (["cone", "--crater", "0.4"], "DEPTH,WALL"),
        (["cone", "--terraced", "0.3"], "LEVELS:BENCH"),
        (["cone", "--eta", "0.8"], "--closure OSL"),
        (["cone", "--closure", "OSL"], "needs --eta"),
        (["cone", "--mu-tilde", "0.3"], "--secondary D3"),
        (["cone", "--secondary", "D2", "--crater", "0.3,15", "--nr", "64"], "line load"),
        (["cone", "--crater", "0.4,45"], "cannot stand"),
        (["cone", "--r", "a,b"], "comma-separated"),
        (["cone", "POLYGON ((0 0, 3 0, 0 1, 0 0))"], "outside"),
    ],
)
def test_cli_cone_errors_are_one_line(tmp_path, capsys, monkeypatch, argv, text):
    from raypile.cli import main

    monkeypatch.chdir(tmp_path)
    fig = tmp_path / "f.png"
    assert main(argv + ["--figure", str(fig)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and text in err
    assert not fig.exists()


# ---------------------------------------------------------------------- from a hostile review
def test_a_pair_that_puts_the_cone_in_tension_is_refused():
    """FPA + D3(mu~ = 0): the RSF has s_zz < 0 on the axis. It is refused by both solvers,
    never returned."""
    cone = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary=rp.D3(0.0))
    with pytest.raises(rp.InadmissibleShapeError, match="tension"):
        cone.base_stress([0.0, 0.5])
    with pytest.raises(rp.InadmissibleShapeError):
        cone.base_stress([0.0, 0.5], method="march")
    from raypile.cli import main

    assert main(["cone", "--phi", "30", "--secondary", "D3", "--mu-tilde", "0", "--r", "0"]) == 2


@pytest.mark.slow
def test_steep_ife_cones_are_marched_when_the_rsf_loses_weight(monkeypatch):
    """At 55 degrees the collocation (raypile.bvp) carries the weight and is used; if only
    the centre shooter answers (it loses 1e-5 of the weight there), the cone marches, and
    method='rsf' is refused."""
    from raypile.rsf import bvp, profile

    cone = rp.Cone.normal(rp.IFE(rp.Material(55)), secondary="D1")
    r = np.linspace(0.0, cone.polygon.bounds[2], 201)
    b = cone.base_stress(r)
    assert b.method == "rsf"
    assert abs(cone.base_force().fz / cone.weight - 1) < 1e-9
    assert l1(cone.base_stress(r, method="march").szz, b.szz, r) < 2.5e-4  # measured 4.6e-5
    profile.clear_cache()
    monkeypatch.setattr(bvp, "ife_solution", lambda *a, **k: None)
    shot = rp.Cone.normal(rp.IFE(rp.Material(55)), secondary="D1")
    assert shot.base_stress([0.0, 0.3]).method == "march"
    assert abs(shot.base_force().fz / shot.weight - 1) < 1e-9
    with pytest.raises(rp.WeightBalanceError, match="carries the weight only"):
        shot.base_stress([0.0], method="rsf")
    profile.clear_cache()


@pytest.mark.slow
def test_a_strongly_damping_hoop_source_is_marched_not_refused():
    """BCC + D3(mu~ = -1): the hoop source damps shear at 1/r next to the axis; the depth
    step resolves it (it used to blow up and be refused as focusing)."""
    cone = rp.Cone.normal(rp.BCC(rp.Material(30)), secondary=rp.D3(-1.0))
    r = np.linspace(0, cone.polygon.bounds[2], 401)
    a = cone.base_stress(r, method="rsf").szz
    b = cone.base_stress(r, method="march").szz
    assert l1(b, a, r) < 1e-3
    part = cone.crater(0.3, 15)
    assert abs(part.base_force().fz / part.weight - 1) < 1e-9
    # at mu~ = -2 the explicit step used to blow up next to the axis (refused as focusing);
    # now the march runs and finds what the RSF finds: hoop tension near the surface
    strong = rp.Cone.normal(rp.BCC(rp.Material(30)), secondary=rp.D3(-2.0))
    for method in ("rsf", "march"):
        with pytest.raises(rp.InadmissibleShapeError, match="tension") as exc:
            strong.base_stress([0.0], method=method)
        assert not isinstance(exc.value, rp.AxisFocusingError)


@pytest.mark.slow
def test_finite_inward_shear_focuses_under_a_smooth_d2():
    """OSL eta = 0.9 + D2: D2 is smooth at the axis (no corner), but for inward shear of a
    few tenths its hoop source amplifies at K(U) > 1, and under a crater that is refused."""
    cone = rp.Cone.normal(rp.OSL(rp.Material(30), eta=0.9), secondary="D2")
    with pytest.raises(rp.AxisFocusingError) as exc:
        cone.crater(0.3, 15).base_force()
    assert exc.value.K > 1.0
    assert abs(cone.base_force(method="march").fz / cone.weight - 1) < 1e-9  # normal: regular


@pytest.mark.slow
def test_ife_crater_repose_tends_to_the_repose_angle():
    """IFE is at Upsilon = 1 wherever its state exists: a crater stands while the march finds
    that state. Walls near phi put the cells beside them at the edge of IFE's domain, which
    a coarse march overshoots near the tip; the limit rises towards phi with the grid."""
    a = [rp.crater_repose(rp.IFE(rp.Material(30)), "D1", nr=n, full=True) for n in (100, 200)]
    assert a[0].face == pytest.approx(30.0, abs=1e-6)
    # never above phi: the bisection ends at or below the face-limited wall, which
    # crater_repose keeps 1e-9 deg inside phi (measured 29.999999999 on 200 cells); the slack
    # is the face's own tolerance above
    assert a[0].angle <= a[1].angle <= 30.0 + 1e-6
    assert a[1].angle > 28.5


def test_stress_of_mismatched_shapes_is_refused():
    cone = rp.Cone.normal(rp.FPA(rp.Material(30)))
    with pytest.raises(rp.InvalidInputError, match="broadcast"):
        cone.stress([0.1, 0.2], [0.1, 0.2, 0.3])
    with pytest.raises(rp.AngleRangeError, match="wall_deg"):
        cone.crater(0.4, 95)


@pytest.mark.slow
def test_an_axis_artefact_is_not_taken_for_tension():
    """FPA + D3(mu~ = -0.2): the march's first cells next to the axis overshoot below zero
    by an amount that halves with the grid; carved cones of this pair are marched, not
    refused for tension, and the normal cone agrees with the RSF."""
    cone = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary=rp.D3(-0.2))
    part = cone.crater(0.3, 15)
    assert abs(part.base_force().fz / part.weight - 1) < 1e-9
    r = np.linspace(0, cone.polygon.bounds[2], 401)
    a = cone.base_stress(r, method="rsf").szz
    b = cone.base_stress(r, method="march").szz
    assert l1(b, a, r) < 1e-3


def test_an_unstable_rsf_is_not_returned_over_the_march():
    """BCC (phi = 10) + D3(mu~ = 1.5): the hoop source amplifies the normal cone's outward
    shear at the axis; the march blows up there, and the normal cone is refused whichever
    solver is asked."""
    cone = rp.Cone.normal(rp.BCC(rp.Material(10)), secondary=rp.D3(1.5))
    with pytest.raises(rp.AxisFocusingError):
        cone.base_stress([0.0])
    with pytest.raises(rp.AxisFocusingError):
        cone.base_stress([0.0], method="march")


@pytest.mark.slow
def test_a_terraced_ife_cone_is_carried():
    """The faces of a terrace stand at the repose angle, which IFE carries (as in 2D); the
    march checks IFE's domain only several cells from every free surface, below a bench as
    well as beside a face (the corner where a bench meets the face above it is not)."""
    ife = rp.Cone.normal(rp.IFE(rp.Material(30)), secondary="D1")
    for part in (ife.terraced([0.3], 0.2), ife.terraced([0.3, 0.6], 0.1)):
        assert abs(part.base_force().fz / part.weight - 1) < 1e-9
        assert part.stability().stable
    two_d = rp.Pile.normal(rp.IFE(rp.Material(30))).terraced([0.3], 0.2)
    assert abs(two_d.base_force().fz / two_d.weight - 1) < 1e-6
