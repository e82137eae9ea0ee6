"""Conical piles: RSF ODEs with secondary closures, checked against an axisymmetric FV march."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.integrate import quad

import raypile as rp
from raypile.constitutive.secondary import as_secondary
from raypile.core.errors import WEIGHT_TOL

S = np.linspace(0.0, 1.0, 1001)
PAIRS = [
    ("FPA", "D1"),
    ("FPA", "D2"),
    ("FPA", "D3"),
    ("BCC", "D1"),
    ("BCC", "D2"),
    ("BCC", "D3"),
    ("OSL0.8", "D1"),
    ("OSL0.8", "D2"),
    ("OSL1.2", "D1"),
    ("OSL1.2", "D3"),
    ("IFE", "D1"),
]


def closure(name, phi=33.0):
    m = rp.Material(phi)
    if name.startswith("OSL"):
        return rp.OSL(m, eta=float(name[3:]))
    return {"FPA": rp.FPA, "BCC": rp.BCC, "IFE": rp.IFE}[name](m)


def _weight(prof):
    """Exact-ish integral of 2 S s_zz over the base (split at the kink)."""
    cl = prof
    f = lambda s: 2 * s * np.interp(s, cl.S, cl.szz)  # noqa: E731
    return quad(f, 0, 1, points=[prof.S0] if prof.S0 else None, limit=200)[0]


@pytest.mark.parametrize("prim, sec", PAIRS)
def test_cone_carries_its_weight(prim, sec):
    fine = np.linspace(0, 1, 20001)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rp.CoulombWarning)
        prof = rp.cone_profile(closure(prim), sec, fine)
    assert_allclose(_weight(prof), 1 / 3, rtol=2e-7)  # int 2 S s_zz dS = 1/3
    assert_allclose(prof.srz[0], 0.0, atol=1e-5)
    assert_allclose(prof.srr[0], prof.scc[0], rtol=1e-5)  # axial symmetry, eq. (eqcylindrical)
    assert prof.szz[-1] == 0
    assert_allclose(np.trapezoid(fine * prof.normalised() * 2, fine), 1.0, rtol=1e-5)


# max-norm bounds at least 5x the measured worst of szz and szr (the max norm is first order
# at the profiles' kinks): 5.0e-4, 1.8e-4, 1.1e-4, 3.4e-4, 6.0e-4, 1.9e-4
@pytest.mark.slow
@pytest.mark.parametrize(
    "prim, sec, nr, tol",
    [
        ("FPA", "D1", 600, 3e-3),
        ("FPA", "D2", 600, 1.5e-3),
        ("BCC", "D2", 600, 1.5e-3),
        ("OSL0.8", "D1", 600, 2e-3),
        ("OSL1.2", "D3", 600, 3.5e-3),
        ("IFE", "D1", 300, 1e-2),
    ],
)
def test_cone_matches_axisymmetric_finite_volumes(prim, sec, nr, tol):
    """The axisymmetric stress equations marched in depth (no RSF ODE, no scaling)."""
    cl = closure(prim)
    res = rp.march_cone(cl, sec, nr=nr)
    prof = rp.cone_profile(cl, sec, res.r / cl.material.c, warn=False)
    assert np.max(np.abs(res.szz - prof.szz)) < tol
    assert np.max(np.abs(res.srz - prof.srz)) < tol


@pytest.mark.slow
def test_cone_fv_converges():
    cl = closure("FPA", 30)
    errs = []
    for nr in (150, 600):
        res = rp.march_cone(cl, "D2", nr=nr)
        prof = rp.cone_profile(cl, "D2", res.r / cl.material.c)
        errs.append(np.sum(np.abs(res.szz - prof.szz) * res.r) / np.sum(prof.szz * res.r))
    # x4 refinement: second order gives 16, first order 4; the bound 6 (order 1.3) tells
    # them apart and leaves room for the limiter at the kinks. Measured 13.0 (order 1.85)
    assert errs[0] / errs[1] > 6


def test_secondary_limits_coincide():
    cl = closure("OSL0.8")
    d1 = rp.cone_profile(cl, "D1", S)
    d3 = rp.cone_profile(cl, "D3", S, mu_tilde=cl.mu)  # D3 with mu~ = mu is D1
    assert_allclose(d3.szz, d1.szz, atol=1e-12)
    d2 = rp.cone_profile(cl, "D2", S)
    # on the axis all three give s_cc = s_rr
    for p in (d1, d2, d3):
        assert_allclose(p.scc[0], p.srr[0], rtol=1e-6)
    # D2 is the minor principal stress of the r-z plane: never above the others
    for p in (d1, d2):
        P, R = 0.5 * (p.szz + p.srr), np.hypot(0.5 * (p.szz - p.srr), p.srz)
        assert np.all(p.scc[:-1] <= np.maximum(p.szz, p.srr)[:-1] + 1e-12)
    P, R = 0.5 * (d2.szz + d2.srr), np.hypot(0.5 * (d2.szz - d2.srr), d2.srz)
    assert_allclose(d2.scc, P - R, atol=1e-12)


@pytest.mark.slow
@settings(max_examples=10)
@given(st.floats(20, 40))
def test_weak_geometry_reduces_to_the_plane_pile(phi):
    """The same solver with the geometric terms switched off is normal_profile."""
    from raypile.constitutive.secondary import D1
    from raypile.rsf.profile import evaluate_pieces, ode_solution

    cl = rp.FPA(rp.Material(phi))
    plane = rp.normal_profile(cl, S)
    pieces, S0, _ = ode_solution(cl, 0.0, D1())
    assert_allclose(evaluate_pieces(pieces, S)[0], plane.szz, atol=1e-9)
    # and the cone solution moves away from it continuously with the geometric terms
    weak = evaluate_pieces(ode_solution(cl, 1e-3, D1())[0], S)[0]
    assert 0 < np.max(np.abs(weak - plane.szz)) < 1e-2


def test_dip_of_fpa_and_its_absence_for_bcc_and_ife():
    fpa = rp.cone_profile(closure("FPA"), "D1", S)
    bcc = rp.cone_profile(closure("BCC"), "D1", S)
    ife = rp.cone_profile(closure("IFE"), "D1", S)
    assert fpa.szz[0] < 0.7 * fpa.szz.max()  # a pronounced dip
    assert bcc.szz[0] >= bcc.szz.max() - 1e-9  # a plateau, no dip
    assert ife.szz[0] >= ife.szz.max() - 1e-9
    d2 = rp.cone_profile(closure("FPA"), "D2", S)
    # Smid & Novosad: minimum about 30% below the maximum; D1 and D2 bracket it
    dips = [1 - p.szz[0] / p.szz.max() for p in (d2, fpa)]
    assert dips[0] < 0.30 < dips[1]


def test_fig8_upsilon_below_yield_in_3d():
    for name in ("FPA", "BCC"):
        p = rp.cone_profile(closure(name), "D1", S)
        inner = S < 0.9
        assert np.all(p.upsilon[inner] < 1.0)  # not at yield through the bulk (Fig. 8)
        assert_allclose(p.upsilon[-1], 1.0, rtol=1e-9)  # IFS at the surface
    ife = rp.cone_profile(closure("IFE"), "D1", S)
    assert_allclose(ife.upsilon[:-1], 1.0, rtol=1e-8)


def test_coulomb_warning_names_the_range():
    cl = rp.OSL(rp.Material(33), eta=0.6)
    with pytest.warns(rp.CoulombWarning, match="S in 0.3"):
        p = rp.cone_profile(cl, "D3", S, mu_tilde=cl.mu + 0.5)
    assert p.yield_ranges and p.yield_ranges[0][0] > 0.3
    assert np.nanmax(p.upsilon) > 1.05


@pytest.mark.slow
def test_closure_pairs_without_rsf_solution_fail_clearly_or_fall_back():
    cl = rp.OSL(rp.Material(33), eta=0.35)
    with pytest.raises(rp.ConvergenceError, match="march_cone"):
        rp.cone_profile(cl, "D2", S, method="rsf")
    with pytest.warns(rp.FallbackWarning):
        p = rp.cone_profile(cl, "D2", S, nr=200, warn=False)
    assert_allclose(np.trapezoid(2 * S * p.szz, S), 1 / 3, rtol=2e-3)


def test_physical_units_and_measurements(tmp_path):
    prof = rp.cone_profile(closure("FPA"), "D1", S)
    r, p = prof.base_pressure(height=0.6, rho=1600.0)
    m = rp.Material(33)
    assert_allclose(r[-1], 0.6 * m.c)
    W = 1600.0 * 9.80665 * np.pi * (0.6 * m.c) ** 2 * 0.6 / 3
    assert_allclose(np.trapezoid(2 * np.pi * r * p, r), W, rtol=1e-5)
    f = tmp_path / "data.csv"
    f.write_text("r/R,pressure\n0,0.7\n0.5,1.1\n# comment\n0.9,0.4\n")
    rr, pp = rp.load_measurements(f)
    assert_allclose(rr, [0, 0.5, 0.9]) and len(pp) == 3
    bad = tmp_path / "bad.csv"
    bad.write_text("0,1\nx,y\n")
    with pytest.raises(rp.InvalidInputError):
        rp.load_measurements(bad)


def test_cone_refusals():
    with pytest.raises(rp.InvalidInputError, match="axis"):
        rp.cone_profile(closure("OSL1.2"), "D2", S)  # passive centre: s_cc != s_rr on the axis
    with pytest.raises(rp.InvalidInputError):
        rp.cone_profile(closure("FPA"), "D4", S)
    with pytest.raises(rp.InvalidInputError):
        rp.cone_profile(closure("FPA"), "D1")
    with pytest.raises(rp.NonFiniteInputError):
        rp.cone_profile(closure("FPA"), "D1", [np.nan])


def test_comparison_models():
    m = rp.Material(30)
    fine = np.linspace(0, 1, 200001)
    bcc = rp.normal_profile(rp.BCC(m), fine)
    assert_allclose(rp.trollope_profile(m, 1.0, fine).szz, bcc.szz, atol=1e-12)  # k = 1: BCC
    for k in (0.0, 0.3, 0.7):
        t = rp.trollope_profile(m, k, fine)
        assert_allclose(np.trapezoid(t.szz, fine), 0.5, rtol=1e-6)  # weight
    assert rp.trollope_profile(m, 0.0, [0.0]).szz[0] == 0.0  # full arching: nothing at the centre
    eo = rp.edwards_oakeshott_profile(fine, "cone")
    assert_allclose(np.trapezoid(2 * fine * eo.szz, fine), 1 / 3, rtol=1e-6)
    with pytest.raises(rp.InvalidInputError):
        rp.trollope_profile(m, 1.5, fine)


@pytest.mark.slow
@pytest.mark.parametrize("sec", ["D2", "D3"])
def test_ife_pairs_fall_back_to_the_direct_solver(sec, monkeypatch):
    """IFE + D2 and D3 are solved by the RSF ODE in two regions (raypile.bvp); where
    that fails, method='rsf' says so at once and 'auto' marches, with a warning."""
    from raypile.rsf import bvp, profile

    cl = closure("IFE")
    profile.clear_cache()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no fallback
        p = rp.cone_profile(cl, sec, S)
    assert p.label == f"IFE + {as_secondary(sec, cl)!r}" and p.S0 is not None
    assert_allclose(p.upsilon[:-1], 1.0, atol=1e-9)  # IFE: at yield everywhere
    assert p.szz[0] >= p.szz.max() - 1e-12  # no dip
    profile.clear_cache()
    monkeypatch.setattr(bvp, "two_region", lambda *a, **k: None)
    with pytest.raises(rp.ConvergenceError, match="march_cone"):
        rp.cone_profile(cl, sec, S, method="rsf")
    with pytest.warns(rp.FallbackWarning):
        m = rp.cone_profile(cl, sec, S, nr=200)
    profile.clear_cache()
    assert "finite-volume" in m.label
    assert_allclose(np.trapezoid(2 * S * m.szz, S), 1 / 3, rtol=2e-3)
    assert np.mean(np.abs(m.szz - p.szz)) < 2e-4


@pytest.mark.slow
def test_march_method_agrees_with_rsf():
    cl = closure("FPA")
    a = rp.cone_profile(cl, "D2", S, method="march", nr=400)
    b = rp.cone_profile(cl, "D2", S)
    assert np.max(np.abs(a.szz - b.szz)) < 4e-3  # measured 6.2e-4
    with pytest.raises(rp.InvalidInputError):
        rp.cone_profile(cl, "D2", S, method="shoot")


def _cone_weight(prof, S):
    return float(np.trapezoid(2.0 * S * prof.szz, S))


def test_a_marched_fallback_says_how_well_it_carries_the_weight():
    """OSL eta = 0.35 + D2 has no RSF solution: method='auto' marches, and the warning and
    ``.error`` give the weight error of the profile returned (linear between cell centres),
    as an independent quadrature of what it returns measures it."""
    osl = rp.OSL(rp.Material(30), eta=0.35)
    S_fine = np.linspace(0.0, 1.0, 100001)
    for nr in (32, 400):
        with pytest.warns(rp.FallbackWarning, match="carries the weight to a relative") as rec:
            prof = rp.cone_profile(osl, "D2", S_fine, nr=nr)
        assert f"{abs(prof.error) * 3:.2g}" in str(rec[0].message)
        # trapezoid on 1e5 points of a piecewise-linear profile: exact to ~1e-10
        assert abs(_cone_weight(prof, S_fine) - 1 / 3 - prof.error) < 1e-8
    # 400 cells miss far less than 32 (3.0e-4 and 1.9e-6 measured)
    assert abs(prof.error) < 1e-5


def test_the_ife_shooter_behind_the_collocation_says_what_it_loses(monkeypatch):
    """Where the collocation cannot vouch for a cone (forced here), the centre shooter
    answers the public call; at 55 degrees it misses the weight by ~1e-5, and says so."""
    from raypile.rsf import bvp, profile

    S_fine = np.linspace(0.0, 1.0, 100001)
    cl = rp.IFE(rp.Material(55))
    exact = rp.cone_profile(cl, "D1", S_fine)  # the collocation
    assert abs(exact.error) < WEIGHT_TOL / 3
    monkeypatch.setattr(bvp, "ife_solution", lambda *args: None)
    profile.clear_cache()
    with pytest.warns(rp.AccuracyWarning, match="shooting") as rec:
        shot = rp.cone_profile(cl, "D1", S_fine)
    monkeypatch.undo()
    profile.clear_cache()
    assert "relative" in str(rec[0].message)
    assert 1e-7 < abs(shot.error) < 1e-3
    # the trapezoid's own error on 1e5 points is 1e-9 here (the exact profile's measures it)
    assert abs(_cone_weight(exact, S_fine) - 1 / 3 - exact.error) < 1e-8
    assert abs(_cone_weight(shot, S_fine) - 1 / 3 - shot.error) < 1e-8
    with warnings.catch_warnings():
        warnings.simplefilter("error", rp.AccuracyWarning)
        rp.cone_profile(cl, "D1", S_fine, warn=False)  # warn=False: .error only


def test_one_shear_name_per_geometry_and_the_old_spelling_still_reads():
    """``sxz`` for plane results, ``srz`` for solids of revolution; raypile 0.2's ``szr``
    gives the same array with a DeprecationWarning naming the new one."""
    S = np.linspace(0.0, 1.0, 5)
    fpa = rp.FPA(rp.Material(30))
    cone = rp.Cone.normal(fpa, secondary="D1")
    results = {
        "sxz": [rp.normal_profile(fpa, S), rp.closed_form(fpa, S)],
        "srz": [rp.cone_profile(fpa, "D1", S), cone.base_stress([0.0, 0.5])],
    }
    assert rp.Pile.normal(fpa).base_stress([0.5]).sxz.shape == (1,)
    assert rp.march_cone(fpa, "D1", nr=32).srz.shape == (32,)
    for name, objs in results.items():
        for obj in objs:
            with pytest.warns(DeprecationWarning, match=f"szr is now .*{name}"):
                old = obj.szr
            assert old is getattr(obj, name)
