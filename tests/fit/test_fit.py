"""Fitting measured base profiles (rp.fit_profile, rp.compare_models, raypile fit).

Synthetic profiles with known eta (and phi) plus Gaussian noise must be recovered within
their stated uncertainty, at the rate the uncertainty promises; the fit's scale must obey the
weight balance; bounds are reported, bad data refused.
"""

import json
import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.integrate import quad

import raypile as rp
from raypile.cli import main


def plane_data(phi, eta, scale, n, noise, seed, x_max=0.97):
    x = np.linspace(0.0, x_max, n)
    p = scale * rp.closed_form(rp.OSL(rp.Material(phi), eta=eta), x).szz
    sigma = noise * scale * float(p.max() / scale)
    rng = np.random.default_rng(seed)
    return x, p + rng.normal(0.0, sigma, n), sigma


def admissible_eta(phi, frac):
    m = rp.Material(phi)
    lo, hi = m.eta_min, m.eta_max
    # stay clear of the Rankine bounds (a bound is tested separately)
    return lo + (0.15 + 0.7 * frac) * (hi - lo) if frac < 0.5 else 1.0 + (frac - 0.5) * 1.2


@pytest.mark.slow
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    phi=st.floats(25.0, 45.0),
    frac=st.floats(0.0, 1.0),
    scale=st.floats(0.5, 5.0),
    n=st.integers(15, 40),
    noise=st.floats(0.003, 0.03),
    seed=st.integers(0, 2**31),
)
def test_plane_recovers_eta_within_its_error(phi, frac, scale, n, noise, seed):
    eta = admissible_eta(phi, frac)
    x, p, sigma = plane_data(phi, eta, scale, n, noise, seed)
    res = rp.fit_profile(x, p, family="OSL", phi=phi, sigma=sigma)
    assert not res.at_bound
    # a 5-sigma miss has probability 6e-7 for a Gaussian error: a failure here is a wrong
    # error bar or a bad fit. The fitted eta's tails are somewhat heavier at the noisy end
    # (n = 15-20, 2-3% noise: |z| > 4 in 3e-4 of 7000 fits, 5x the Gaussian rate; none
    # beyond 5, the largest 4.6); the worst of the default examples is 3.6 sigma
    assert abs(res.params["eta"] - eta) < 5 * res.stderr["eta"]
    assert abs(res.params["scale"] - scale) < 5 * res.stderr["scale"]
    assert res.closure.name == "OSL" and math.isclose(res.closure.eta, res.params["eta"])
    assert_allclose(res.residuals, p - res.predict(x), atol=1e-12)


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    phi=st.floats(28.0, 42.0),
    frac=st.floats(0.2, 0.8),
    seed=st.integers(0, 2**31),
)
def test_plane_recovers_eta_and_phi_together(phi, frac, seed):
    m = rp.Material(20.0)  # the joint eta range for phi in (20, 50) is that of phi = 20
    eta = m.eta_min + (0.2 + 0.6 * frac) * (m.eta_max - m.eta_min)
    x, p, sigma = plane_data(phi, eta, 1.0, 40, 0.005, seed)
    res = rp.fit_profile(x, p, family="OSL", sigma=sigma)
    assert res.vary["phi"] and res.vary["eta"]
    for name, true in (("eta", eta), ("phi", phi)):  # 5 sigma, as above (measured 2.9)
        assert abs(res.params[name] - true) < 5 * res.stderr[name], name
    assert -1.0 < res.correl["eta"]["phi"] < 1.0


@pytest.mark.slow
def test_plane_error_bars_cover_at_the_promised_rate():
    """Over 150 noisy profiles the 1-sigma error bar covers the true eta about 68.3 % of the
    time and the 2-sigma one about 95.4 % (binomial sd 3.8 % and 1.7 %). The bounds are about
    4 sd from those rates (each side missed with probability 3e-5 if the error bars are right);
    measured 69.3 % and 97.3 %."""
    rng = np.random.default_rng(20261213)
    hits1 = hits2 = 0
    trials = 150
    for _ in range(trials):
        phi = rng.uniform(28, 40)
        eta = admissible_eta(phi, rng.uniform(0, 1))
        x, p, sigma = plane_data(phi, eta, 2.0, 25, 0.01, int(rng.integers(2**31)))
        res = rp.fit_profile(x, p, family="OSL", phi=phi, sigma=sigma)
        z = abs(res.params["eta"] - eta) / res.stderr["eta"]
        hits1 += z <= 1.0
        hits2 += z <= 2.0
    assert 0.53 <= hits1 / trials <= 0.83
    assert hits2 / trials >= 0.88


def test_without_sigma_the_scatter_sets_the_error():
    x, p, sigma = plane_data(33.0, 0.8, 1.0, 40, 0.01, 7)
    with_s = rp.fit_profile(x, p, family="OSL", phi=33.0, sigma=sigma)
    without = rp.fit_profile(x, p, family="OSL", phi=33.0)
    assert without.sigma is None
    assert_allclose(without.params["eta"], with_s.params["eta"], rtol=1e-6)
    # scale_covar: the errors scale with the root of the reduced chi-square
    ratio = without.stderr["eta"] / with_s.stderr["eta"]
    assert_allclose(ratio, math.sqrt(with_s.redchi), rtol=1e-3)


@pytest.mark.slow
@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    sec=st.sampled_from(["D1", "D2"]),
    frac=st.floats(0.1, 0.9),
    seed=st.integers(0, 2**31),
)
def test_cone_recovers_eta(sec, frac, seed):
    phi = 33.0
    m = rp.Material(phi)
    eta = 0.5 + 0.45 * frac if sec == "D2" else m.eta_min + (0.2 + 0.5 * frac) * (1.5 - m.eta_min)
    r = np.linspace(0.0, 0.96, 24)
    truth = 3.0 * rp.cone_profile(rp.OSL(m, eta=eta), sec, r).szz
    sigma = 0.01 * truth.max()
    p = truth + np.random.default_rng(seed).normal(0.0, sigma, r.size)
    res = rp.fit_profile(r, p, geometry="cone", family="OSL", secondary=sec, phi=phi, sigma=sigma)
    assert abs(res.params["eta"] - eta) < 5 * res.stderr["eta"]
    assert res.secondary.name == sec and res.label == f"OSL + {sec}"


@pytest.mark.slow
def test_fitted_scale_obeys_the_weight_balance():
    """With the weight given, the fitted profile carries exactly that weight (the base
    integral of predict, by quadrature), for the plane and for the cone."""
    x, p, _ = plane_data(33.0, 0.9, 2.0, 30, 0.01, 1)
    res = rp.fit_profile(x, p, family="OSL", phi=33.0, weight=2.0)
    assert not res.vary["scale"] and res.stderr["scale"] == 0.0
    total, _ = quad(lambda s: float(res.predict(s)), -1.0, 1.0, points=[0.0], limit=200)
    assert_allclose(total, 2.0, rtol=1e-7)
    r = np.linspace(0, 0.95, 15)
    pc = rp.cone_profile(rp.FPA(rp.Material(33)), "D1", r).szz
    resc = rp.fit_profile(
        r, pc, geometry="cone", family="FPA", secondary="D1", phi=33.0, weight=5.0, sigma=0.01
    )
    s0 = resc.closure.S0
    tot = sum(
        quad(lambda s: 2 * math.pi * s * float(resc.predict(s)), a, b, limit=200)[0]
        for a, b in ((0.0, s0), (s0, 1.0))
    )
    assert_allclose(tot, 5.0, rtol=1e-7)
    # a free scale fitted to the same data agrees with the given weight's
    free = rp.fit_profile(x, p, family="OSL", phi=33.0)
    assert abs(free.params["scale"] - 2.0) < 5 * free.stderr["scale"]


def test_a_parameter_on_a_coulomb_bound_is_reported_not_clipped():
    m = rp.Material(30.0)
    x = np.linspace(0, 0.95, 20)
    # a passive pile of a steeper sand: at phi = 30 it wants eta beyond eta_max(30)
    steeper = rp.Material(34.0)
    p = rp.closed_form(rp.OSL(steeper, eta=steeper.eta_max), x).szz
    with pytest.warns(rp.FitWarning, match="bound"):
        res = rp.fit_profile(x, p, family="OSL", phi=30.0)
    assert "eta" in res.at_bound and "upper Coulomb bound" in res.at_bound["eta"]
    assert res.params["eta"] == pytest.approx(m.eta_max, rel=1e-12)
    assert math.isnan(res.stderr["eta"])
    assert "AT BOUND" in res.summary()


@pytest.mark.slow
def test_cone_d2_bound_is_where_its_radial_stress_field_ends():
    """OSL + D2 cones have a radial stress field only above some eta (0.438 at 33 deg): a
    deeper dip than D2 can make ends on that bound, reported with its meaning."""
    m = rp.Material(33.0)
    r = np.linspace(0, 0.95, 18)
    p = rp.cone_profile(rp.OSL(m, eta=0.32), "D1", r).szz  # deeper than any D2 dip
    with pytest.warns(rp.FitWarning, match="no radial stress field"):
        res = rp.fit_profile(r, p, geometry="cone", secondary="D2", phi=33.0)
    lo = res.params["eta"]
    assert "no radial stress field" in res.at_bound["eta"]
    # the 0.438 of the docstring (measured 0.4384; the two lines below pin lo to the edge
    # within 1e-4 from above)
    assert abs(lo - 0.438) < 3e-3 and m.eta_min < lo
    rp.cone_profile(rp.OSL(m, eta=lo), "D2", r, method="rsf")  # solvable on the bound
    with pytest.raises(rp.RaypileError):
        rp.cone_profile(rp.OSL(m, eta=lo - 1e-4), "D2", r, method="rsf")


@pytest.mark.slow
def test_profile_and_emcee_intervals_agree_with_the_error_bar_when_quadratic():
    x, p, sigma = plane_data(33.0, 0.85, 2.0, 30, 0.005, 11)
    res = rp.fit_profile(x, p, family="OSL", phi=33.0, sigma=sigma, intervals="profile")
    lo, hi = res.intervals["eta"]
    e, s = res.params["eta"], res.stderr["eta"]
    assert lo < e < hi
    assert_allclose([e - lo, hi - e], [s, s], rtol=0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rp.FitWarning)
        mc = rp.fit_profile(
            x, p, family="OSL", phi=33.0, sigma=sigma, intervals="emcee", emcee_steps=300, seed=3
        )
    lo, hi = mc.intervals["eta"]
    assert mc.interval_method == "emcee"
    assert_allclose(0.5 * (hi - lo), s, rtol=0.3)


def test_profile_interval_of_a_bounded_parameter_ends_on_the_bound():
    m = rp.Material(30.0)
    x = np.linspace(0, 0.95, 20)
    p = rp.closed_form(rp.OSL(m, eta=m.eta_max * 0.995), x).szz
    noisy = p + np.random.default_rng(2).normal(0, 0.01, x.size)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rp.FitWarning)
        res = rp.fit_profile(x, noisy, family="OSL", phi=30.0, sigma=0.01, intervals="profile")
    assert res.intervals["eta"][1] == pytest.approx(m.eta_max, rel=1e-6)


def test_fpa_reports_its_principal_axis_angle():
    x, _, _ = plane_data(33.0, 1.0, 1.0, 30, 0.0, 0)
    p = rp.closed_form(rp.FPA(rp.Material(36.0)), x).szz
    p = p + np.random.default_rng(5).normal(0, 0.003, x.size)
    res = rp.fit_profile(x, p, family="FPA", sigma=0.003)
    assert abs(res.params["phi"] - 36.0) < 5 * res.stderr["phi"]
    assert_allclose(res.params["psi"], 45.0 - res.params["phi"] / 2, rtol=1e-12)
    assert_allclose(res.stderr["psi"], res.stderr["phi"] / 2, rtol=1e-5)
    assert res.params["eta"] == 1.0 and not res.vary["eta"]
    # psi is FPA's c1 = tan(psi) (eq. (fixedpa))
    assert_allclose(math.tan(math.radians(res.params["psi"])), res.closure.c1, rtol=1e-12)


def test_predict_is_symmetric_and_zero_beyond_the_toe():
    x = np.linspace(-0.95, 0.95, 21)
    p = rp.closed_form(rp.FPA(rp.Material(33)), np.abs(x)).szz
    res = rp.fit_profile(x, p, family="FPA", phi=33.0, sigma=0.01)
    q = res.predict([-0.4, 0.4, 1.0, -1.3, 1.3])
    assert q[0] == q[1] and np.all(q[2:] == 0.0)


@pytest.mark.slow
def test_compare_models_ranks_the_generating_pair_first():
    r = np.linspace(0, 0.96, 26)
    truth = rp.cone_profile(rp.FPA(rp.Material(33)), "D2", r).szz
    p = truth + np.random.default_rng(4).normal(0, 0.004, r.size)
    cmp = rp.compare_models(r, p, geometry="cone", phi=33.0, sigma=0.004)
    labels = [res.label for res in cmp.results]
    assert labels[0] in ("FPA + D2", "OSL + D2")
    assert labels.index("BCC + D2") > 1 and labels.index("FPA + D1") > 1
    text = cmp.table()
    assert "weight" in text and labels[0] in text.splitlines()[1]
    # BCC data: OSL (which contains BCC at eta = eta0) may win by chance, never by much:
    # its Delta chi^2 is chi^2(1) distributed, P(> 25) = 6e-7 (5 sigma; Delta AIC = Delta
    # chi^2 - 2 for the one parameter more). This noise happens to be a 3.2-sigma draw:
    # Delta AIC = 8.5, |eta - eta0| = 3.2 stderr
    bcc = rp.closed_form(rp.BCC(rp.Material(33)), r).szz
    noisy = bcc + np.random.default_rng(8).normal(0, 0.004, r.size)
    plane = rp.compare_models(r, noisy, phi=33.0, sigma=0.004)
    by = {res.family: res for res in plane.results}
    assert by["BCC"].aic <= plane.best.aic + 23.0
    osl = by["OSL"]
    assert abs(osl.params["eta"] - rp.Material(33).eta0) < 5 * osl.stderr["eta"]
    assert plane.results[-1].family == "FPA"
    assert rp.compare_models(r, p, geometry="cone", phi=33.0, criterion="bic").criterion == "bic"


@pytest.mark.slow
def test_fit_and_cli_with_reference_data_angle(tmp_path):
    sn = rp.reference_data["smid_novosad_1981"]
    phi = sn.facts["repose_deg"].value
    r = np.linspace(0, 0.95, 20)
    p = 50 * rp.cone_profile(rp.OSL(rp.Material(phi), eta=0.9), "D1", r).szz
    p = p * (1 + 0.01 * np.sin(13 * r))
    data = tmp_path / "data.csv"
    np.savetxt(data, np.c_[r, p], delimiter=",", header="r_over_R,pressure")
    fig, out = tmp_path / "fit.png", tmp_path / "fit.json"
    argv = ["fit", str(data), "--geometry", "cone", "--secondary", "D1", "--phi", str(phi)]
    assert main(argv + ["--figure", str(fig), "--out", str(out)]) == 0
    got = json.loads(out.read_text())[0]
    # the 1% ripple (no noise) pulls eta off by 0.0125: 5x
    assert got["model"] == "OSL + D1" and abs(got["params"]["eta"] - 0.9) < 0.065
    assert fig.stat().st_size > 10000
    assert (
        main(
            [
                "fit",
                str(data),
                "--geometry",
                "cone",
                "--phi",
                "33",
                "--compare",
                "--out",
                str(tmp_path / "t.txt"),
            ]
        )
        == 0
    )
    assert "OSL + D1" in (tmp_path / "t.txt").read_text()


def test_cli_fit_errors_are_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("0.1,1\n0.1,2\n0.3,1\n0.4,1\n0.5,1\n")
    assert main(["fit", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "strictly increasing" in err


X = np.linspace(0, 0.9, 10)
P = rp.closed_form(rp.FPA(rp.Material(33)), X).szz


@pytest.mark.parametrize(
    "kwargs, exc, words",
    [
        (dict(x=np.r_[X[:3], np.nan, X[4:]]), rp.NonFiniteInputError, "NaN"),
        (dict(pressure=np.r_[P[:3], np.inf, P[4:]]), rp.NonFiniteInputError, "NaN or infinite"),
        (dict(x=X[::-1].copy()), rp.InvalidInputError, "unsorted"),
        (dict(x=np.r_[X[:5], X[4], X[6:]]), rp.InvalidInputError, "duplicated"),
        (dict(x=X[:3], pressure=P[:3]), rp.InvalidInputError, "too few points"),
        (dict(x=X[:5]), rp.InvalidInputError, "one pressure per point"),
        (dict(x=X * 30), rp.InvalidInputError, "Divide by R"),
        (dict(sigma=-1.0), rp.InvalidInputError, "sigma"),
        (dict(sigma=np.ones(3)), rp.InvalidInputError, "one value per point"),
        (dict(secondary="D1"), rp.InvalidInputError, "cones only"),
        (dict(geometry="cone"), rp.InvalidInputError, "secondary closure"),
        (dict(geometry="wedge"), rp.InvalidInputError, "geometry"),
        (dict(family="IFE"), rp.InvalidInputError, "family"),
        (dict(phi=0.5), rp.AngleRangeError, "radians"),
        (dict(phi=95.0), rp.AngleRangeError, "phi"),
        (dict(intervals="bootstrap"), rp.InvalidInputError, "intervals"),
        (dict(weight=-2.0), rp.InvalidInputError, "weight"),
        (dict(pressure=np.zeros_like(P)), rp.InvalidInputError, "nothing to fit"),
        (dict(x="0, 0.5"), rp.InputTypeError, "x must be"),
        (dict(phi_bounds=(40.0, 30.0)), rp.InvalidInputError, "increasing"),
    ],
)
def test_fit_refuses_bad_data(kwargs, exc, words):
    args = dict(x=X, pressure=P, family="OSL", phi=33.0)
    if "phi_bounds" in kwargs:
        args.pop("phi")
    args.update(kwargs)
    x, p = args.pop("x"), args.pop("pressure")
    with pytest.raises(exc, match=words) as info:
        rp.fit_profile(x, p, **args)
    assert isinstance(info.value, rp.RaypileError)
    assert isinstance(info.value, (ValueError, TypeError))


def test_reference_data_has_provenance_for_every_fact():
    assert set(rp.reference_data) == {"smid_novosad_1981", "vanel_1999"}
    for ref in rp.reference_data.values():
        assert ref.citation and ref.system and ref.measured and ref.provenance
        assert ref.findings
        for q in ref.facts.values():
            assert q.meaning and q.provenance and q.unit
        assert ref.key in str(ref)
    sn = rp.reference_data["smid_novosad_1981"]
    assert sn.facts["height_m"].value == (0.20, 0.60)
    assert sn.facts["central_dip"].value == 0.30 and sn.facts["central_dip"].uncertainty is None
    with pytest.raises(rp.InvalidInputError, match="available"):
        rp.reference_data["jotaki"]


@pytest.mark.parametrize("unit", [1e-300, 1e-20, 1e-12, 1.0, 1e154, 1e200, 1e300])
def test_the_fit_is_the_same_in_any_unit_of_pressure(unit):
    x, p, sigma = plane_data(30.0, 1.2, 3.0, 20, 0.01, 12)
    ref = rp.fit_profile(x, p, family="OSL", phi=30.0, sigma=sigma)
    for s in (sigma * unit, None):
        res = rp.fit_profile(x, p * unit, family="OSL", phi=30.0, sigma=s)
        assert not res.at_bound
        assert_allclose(res.params["eta"], ref.params["eta"], rtol=1e-6)
        assert_allclose(res.params["scale"] / unit, ref.params["scale"], rtol=1e-6)
        if s is not None:
            assert_allclose(res.stderr["eta"], ref.stderr["eta"], rtol=1e-4)
            assert_allclose(res.chisqr, ref.chisqr, rtol=1e-6)
        assert_allclose(res.residuals / unit, ref.residuals, rtol=1e-4, atol=1e-9)


@pytest.mark.slow
def test_with_phi_free_eta_reaches_the_coulomb_bounds_at_the_fitted_phi():
    """eta = 3.0 is beyond eta_max(20 deg) = 2.04 but admissible at 40 deg: with phi free
    in (20, 50) the fit must still reach it."""
    x, p, sigma = plane_data(40.0, 3.0, 1.0, 40, 0.003, 21)
    res = rp.fit_profile(x, p, family="OSL", sigma=sigma)
    assert not res.at_bound and res.vary["eta"]
    assert abs(res.params["eta"] - 3.0) < 5 * res.stderr["eta"]
    assert abs(res.params["phi"] - 40.0) < 5 * res.stderr["phi"]
    # chi^2 / 37 has mean 1 and sd 0.23: 2.0 is 4.3 sd above (measured 0.95)
    assert res.redchi < 2.0
    prof = rp.fit_profile(x, p, family="OSL", sigma=sigma, intervals="profile")
    lo, hi = prof.intervals["eta"]
    assert lo < res.params["eta"] < hi
    assert_allclose(0.5 * (hi - lo), res.stderr["eta"], rtol=0.2)


def test_derived_parameters_of_a_bounded_phi_are_flagged():
    x = np.linspace(0, 0.95, 25)
    p = rp.closed_form(rp.FPA(rp.Material(25.0)), x).szz
    with pytest.warns(rp.FitWarning, match="bound"):
        res = rp.fit_profile(x, p, family="FPA", sigma=0.01, phi_bounds=(30.0, 50.0))
    assert res.params["phi"] == 30.0 and {"phi", "psi"} <= set(res.at_bound)
    assert math.isnan(res.stderr["psi"]) and math.isnan(res.stderr["phi"])


@pytest.mark.slow
def test_an_error_bar_that_reaches_a_bound_is_called_one_sided():
    m = rp.Material(33.0)
    r = np.linspace(0, 0.95, 18)
    p = rp.cone_profile(rp.OSL(m, eta=1.3), "D1", r).szz  # D2 wants eta at its bound 1
    with pytest.warns(rp.FitWarning, match="one-sided"):
        res = rp.fit_profile(r, p, geometry="cone", secondary="D2", phi=33.0)
    assert res.params["eta"] <= 1.0
    assert "eta" in res.near_bound or "eta" in res.at_bound


def test_more_bad_input_is_refused_clearly():
    x, p, sigma = plane_data(33.0, 0.9, 1.0, 20, 0.01, 3)
    cases = [
        (dict(intervals="emcee", seed=2**40), rp.InvalidInputError, "seed"),
        (dict(mu_tilde=0.1), rp.InvalidInputError, "D3"),
        (dict(geometry="cone", secondary="D3", mu_tilde="a"), rp.InputTypeError, "mu_tilde"),
        (
            dict(geometry="cone", secondary="D3", mu_tilde=math.nan),
            rp.NonFiniteInputError,
            "mu_tilde",
        ),
        (
            dict(family="FPA", weight=1.0, intervals="profile"),
            rp.InvalidInputError,
            "nothing is fitted",
        ),
    ]
    for kw, exc, words in cases:
        args = dict(family="OSL", phi=33.0, sigma=sigma)
        args.update(kw)
        with pytest.raises(exc, match=words):
            rp.fit_profile(x, p, **args)
    with pytest.raises(rp.InputTypeError, match="masked"):
        rp.fit_profile(np.ma.masked_array(x, mask=x > 0.5), p, phi=33.0)
    for kw, words in ((dict(family="OSL"), "families"), (dict(secondary="D1"), "secondaries")):
        with pytest.raises(rp.InvalidInputError, match=words):
            rp.compare_models(x, p, phi=33.0, **kw)
    with pytest.raises(rp.InputTypeError, match="lists"):
        rp.compare_models(x, p, phi=33.0, families=None)
    one = rp.compare_models(x, p, phi=33.0, sigma=sigma, families="OSL")
    assert [r.family for r in one.results] == ["OSL"]
