import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.integrate import quad
from strategies import closures

import raypile as rp
from raypile.core.errors import WEIGHT_TOL

S = np.linspace(0.0, 1.0, 1001)


@pytest.mark.slow
@settings(max_examples=15)
@given(closures())
def test_ode_agrees_with_closed_form(cl):
    a = rp.normal_profile(cl, S)
    b = rp.closed_form(cl, S)
    assert_allclose(a.S0, cl.c1 / cl.material.c, rtol=1e-10)
    for name in ("szz", "sxz", "srr"):
        assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=1e-9)


@pytest.mark.slow
@given(closures())
def test_closed_form_weight_and_continuity(cl):
    b = lambda s: rp.closed_form(cl, [s]).szz[0]  # noqa: E731
    S0 = cl.c1 / cl.material.c
    w = quad(b, 0, S0)[0] + quad(b, S0, 1)[0]
    assert_allclose(w, 0.5, rtol=1e-10)  # half the weight of a 2D pile
    left, right = rp.closed_form(cl, [S0 * (1 - 1e-12), S0 * (1 + 1e-12)]).szz
    assert_allclose(left, right, rtol=1e-9)


def test_bcc_plateau_and_fpa_dip():
    sand = rp.Material(30)
    bcc = rp.normal_profile(rp.BCC(sand), S)
    c0 = np.sqrt(sand.eta0)
    inner = S < c0 / sand.c
    assert_allclose(bcc.szz[inner], 1 / (1 + c0 / sand.c), rtol=1e-9)
    fpa = rp.normal_profile(rp.FPA(sand), S)
    assert_allclose(fpa.szz[0], 0.5, rtol=1e-9)
    peak = rp.normal_profile(rp.FPA(sand), [fpa.S0]).szz[0]
    assert peak >= fpa.szz.max()
    assert_allclose(peak / fpa.szz[0], 1 + 2 * sand.tan_phi**2, rtol=1e-9)
    # FPA: principal axis fixed at psi everywhere except the isotropic centreline
    assert_allclose(fpa.psi[1:-1], sand.psi_deg, atol=1e-7)
    assert_allclose(fpa.upsilon[0], 0.0, atol=1e-9)
    outer = S >= fpa.S0 + 1e-9
    assert_allclose(fpa.upsilon[outer], 1.0, rtol=1e-8)


@pytest.mark.parametrize("phi", [20.0, 30.0, 40.0])
def test_ife_shooting(phi):
    sand = rp.Material(phi)
    p = rp.normal_profile(rp.IFE(sand), S)
    assert_allclose(p.upsilon[:-1], 1.0, rtol=1e-9)  # incipient failure everywhere
    b1 = (1 + 2 * sand.tan_phi**2) / (1 + sand.tan_phi**2)
    # force balance: the trapezoid rule on this grid errs by h^2/12 (szz'(1) - szz'(0)) =
    # -h^2 b1 / 12 (Euler-Maclaurin; szz' = -b1 at the surface, 0 on the centreline), 1.2e-7
    # here. Less that, what remains is the profile's own weight error (WEIGHT_TOL, relative)
    # and the h^4 term; measured 4.5e-13 at most
    h = S[1] - S[0]
    trap = np.trapezoid(p.szz, S) + h**2 * b1 / 12
    assert abs(trap - 0.5) < 0.5 * WEIGHT_TOL + 1e-12
    assert_allclose(p.sxz[0], 0.0, atol=1e-12)
    assert p.szz[0] == pytest.approx(p.szz.max())  # a hump, no dip
    # IFS surface asymptotics (eq. (eqabdonslope)) and Psi -> psi (eq. (eqPsionslope)):
    # szz / (1 - S) = b1 + O(1 - S) and Psi = psi + O(1 - S) (measured: -0.32 b1 (1 - S) and
    # -19 deg (1 - S) at 40 deg). Extrapolating linearly from S = 0.99 and 0.995 removes the
    # O(1 - S) term; the O((1 - S)^2) rest is measured 9e-6 (relative) and 5e-4 deg
    i, j = 990, 995  # S = 0.99, 0.995
    lim = 2 * p.szz[j] / (1 - S[j]) - p.szz[i] / (1 - S[i])
    assert_allclose(lim, b1, rtol=1e-3)
    assert_allclose(2 * p.psi[j] - p.psi[i], sand.psi_deg, atol=0.02)


def test_profile_outside_and_bad_input():
    cl = rp.FPA(rp.Material(30))
    p = rp.normal_profile(cl, [0.5, 1.5])
    assert p.szz[1] == 0 and np.isnan(p.upsilon[1])
    with pytest.raises(rp.InvalidInputError):
        rp.normal_profile(cl, [-0.1])
    with pytest.raises(rp.NonFiniteInputError):
        rp.normal_profile(cl, [np.nan])
    with pytest.raises(rp.InvalidInputError):
        rp.normal_profile(cl, S, method="euler")
    with pytest.raises(rp.InputTypeError):
        rp.closed_form(rp.IFE(rp.Material(30)), S)


@pytest.mark.slow
@given(st.floats(20, 40))
def test_profile_matches_ray_engine(phi):
    """The RSF profile and the ray construction are two routes to the same stresses."""
    cl = rp.FPA(rp.Material(phi))
    pile = rp.Pile.normal(cl, 2.0)
    x = S * pile.material.c * 2.0
    st_ = pile.base_stress(x)
    prof = rp.normal_profile(cl, S)
    assert_allclose(st_.szz, 2.0 * prof.szz, atol=1e-9)
    assert_allclose(st_.sxz, 2.0 * prof.sxz, atol=1e-9)
    assert_allclose(st_.sxx, 2.0 * prof.srr, atol=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("phi", [12.0, 43.0, 53.0])
def test_ife_shooting_survives_a_ragged_trajectory(phi, monkeypatch):
    """At these angles one bisection step used to trip scipy's event root finder and the
    whole IFE profile was refused. The shooter is the fallback of the collocation
    (raypile.bvp): with the collocation refusing every result, it must answer the public
    call, report its weight error truthfully (and warn where it exceeds 1e-9), and match
    the march and the collocation."""
    from raypile.rsf import bvp, profile

    sand = rp.Material(phi)
    S = np.linspace(0.0, 1.0, 20001)
    fast = rp.normal_profile(rp.IFE(sand), S)  # the collocation
    monkeypatch.setattr(bvp, "ife_solution", lambda *args: None)
    profile.clear_cache()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        prof = rp.normal_profile(rp.IFE(sand), S)
    monkeypatch.undo()
    profile.clear_cache()
    szz = prof.szz
    # the trapezoid rule on 20001 points is itself off by at most 2e-7 here (measured on the
    # collocation's profile, exact to 1e-13): the reported error is what it measures
    assert abs(np.trapezoid(fast.szz, S) - 0.5) < 1e-6
    assert abs(np.trapezoid(szz, S) - 0.5 - prof.error) < 1e-6
    loud = [w for w in caught if issubclass(w.category, rp.AccuracyWarning)]
    assert bool(loud) == (abs(prof.error) / 0.5 > WEIGHT_TOL)
    # the shooter carries the weight to 5e-9 at 12 degrees, 1e-12 at 30-45; above ~52 only to
    # ~3e-5 (its surface end): the result says so wherever it misses 1e-9
    if phi < 50:
        assert abs(prof.error) < 1e-7
    else:
        assert "shooting" in str(loud[0].message) and 1e-6 < abs(prof.error) < 1e-3
    r = rp.march(rp.Pile.normal(rp.IFE(sand)), nx=400)
    exact = np.interp(np.abs(r.x) / sand.c, S, szz, right=0.0)
    # the march's L1 error on 400 cells: measured 1.4e-4 at 43 deg, 2.1e-4 at 53 deg (5x)
    assert np.sum(np.abs(r.szz - exact)) / np.sum(exact) < 1.1e-3
    # the shooter near its end: measured 1.1e-8 at 12 deg, 7.8e-5 at 53 deg (above 50 it loses
    # accuracy, see tests/rsf/test_ife_bvp.py): 5x
    assert np.max(np.abs(fast.szz - szz)[S < 0.98]) < (6e-8 if phi < 50 else 4e-4)


@settings(max_examples=10)
@given(closures())
def test_profiles_report_the_weight_error_they_have(cl):
    """``Profile.error`` is the weight the solution misses, as an independent quadrature
    (the trapezoid rule on 200001 points: its own error is below 1e-9 here, the kink
    included) measures it; the ODE solvers carry the weight to 1e-9, the closed form
    exactly."""
    S_fine = np.linspace(0.0, 1.0, 200001)
    with warnings.catch_warnings():
        warnings.simplefilter("error", rp.AccuracyWarning)
        prof = rp.normal_profile(cl, S_fine)
    assert abs(prof.error) < 0.5 * WEIGHT_TOL
    assert abs(np.trapezoid(prof.szz, S_fine) - 0.5 - prof.error) < 1e-9
    assert rp.normal_profile(cl, S, method="closed").error == 0.0
