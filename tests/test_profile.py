import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.integrate import quad
from strategies import closures

import raypile as rp

S = np.linspace(0.0, 1.0, 1001)


@settings(max_examples=15)
@given(closures())
def test_ode_agrees_with_closed_form(cl):
    a = rp.normal_profile(cl, S)
    b = rp.closed_form(cl, S)
    assert_allclose(a.S0, cl.c1 / cl.material.c, rtol=1e-10)
    for name in ("szz", "szr", "srr"):
        assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=1e-9)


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
    assert_allclose(np.trapezoid(p.szz, S), 0.5, rtol=1e-6)  # force balance
    assert_allclose(p.szr[0], 0.0, atol=1e-12)
    assert p.szz[0] == pytest.approx(p.szz.max())  # a hump, no dip
    # IFS surface asymptotics (eq. (eqabdonslope)) and Psi -> psi (eq. (eqPsionslope))
    i = np.searchsorted(S, 0.99)
    b1 = (1 + 2 * sand.tan_phi**2) / (1 + sand.tan_phi**2)
    assert_allclose(p.szz[i] / (1 - S[i]), b1, rtol=5e-3)
    assert_allclose(p.psi[i], sand.psi_deg, atol=0.3)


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


@given(st.floats(20, 40))
def test_profile_matches_ray_engine(phi):
    """The RSF profile and the ray construction are two routes to the same stresses."""
    cl = rp.FPA(rp.Material(phi))
    pile = rp.Pile.normal(cl, 2.0)
    x = S * pile.material.c * 2.0
    st_ = pile.base_stress(x)
    prof = rp.normal_profile(cl, S)
    assert_allclose(st_.szz, 2.0 * prof.szz, atol=1e-9)
    assert_allclose(st_.sxz, 2.0 * prof.szr, atol=1e-9)
    assert_allclose(st_.sxx, 2.0 * prof.srr, atol=1e-9)


@pytest.mark.parametrize("phi", [12.0, 43.0, 53.0])
def test_ife_shooting_survives_a_ragged_trajectory(phi):
    """At these angles one bisection step used to trip scipy's event root finder and the
    whole IFE profile was refused. The shooter is now the fallback of the collocation
    (raypile.bvp), so it is called directly: it must solve, carry its weight and match the
    march and the collocation."""
    from raypile import profile

    sand = rp.Material(phi)
    S = np.linspace(0.0, 1.0, 20001)
    pieces, _, _ = profile._ode_solution_uncached(profile._RSF(rp.IFE(sand)))
    szz = profile.evaluate_pieces(pieces, S)[0]
    # above phi ~ 52 deg the shooting carries the weight to only ~3e-5 (its surface end)
    assert abs(np.trapezoid(szz, S) - 0.5) < (1e-6 if phi < 50 else 3e-5)
    r = rp.march(rp.Pile.normal(rp.IFE(sand)), nx=400)
    exact = np.interp(np.abs(r.x) / sand.c, S, szz, right=0.0)
    assert np.sum(np.abs(r.szz - exact)) / np.sum(exact) < 5e-4
    fast = rp.normal_profile(rp.IFE(sand), S)  # the collocation
    # the shooter near its end: 1.1e-8 at 12 deg, 1e-5 above 50 (see tests/test_ife_bvp.py)
    assert np.max(np.abs(fast.szz - szz)[S < 0.98]) < (3e-8 if phi < 50 else 1e-4)
