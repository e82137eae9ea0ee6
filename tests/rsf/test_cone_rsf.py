"""IFE cones by the RSF ODE: weight, closure, Upsilon = 1, agreement with the direct march.

What is tested here is the behaviour as it stands: IFE + D1 is solved by the RSF ODE (by
collocation, raypile.bvp; tests/rsf/test_ife_bvp.py compares it with the centre shooter it
replaced); IFE + D2 and IFE + D3 in two regions joined at a characteristic through the
apex (tests/rsf/test_ife_bvp.py), with the direct march as their fallback
(tests/rsf/test_cone.py, test_ife_pairs_fall_back_to_the_direct_solver).
"""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.integrate import quad

import raypile as rp
from raypile.constitutive.secondary import as_secondary
from raypile.rsf import profile, system

S = np.linspace(0.0, 1.0, 2001)


def _base_weight(primary, secondary):
    """``int_0^1 S s_zz dS`` of the cached piecewise RSF solution, by adaptive quadrature
    (no interpolation error); a cone of unit height carries 1/6 (rho g = 1, r = c S)."""
    pieces, S0, _ = profile.ode_solution(primary, 1.0, as_secondary(secondary, primary))

    def f(s):
        return s * profile.evaluate_pieces(pieces, np.array([s]))[0][0]

    return quad(f, 0.0, 1.0, points=[S0] if S0 else None, limit=400, epsabs=1e-13)[0]


@settings(deadline=None, max_examples=3, derandomize=True)
@given(st.floats(20.0, 45.0))
def test_ife_d1_carries_the_weight(phi):
    cl = rp.IFE(rp.Material(phi))
    assert abs(_base_weight(cl, "D1") - 1.0 / 6.0) < 1e-7


def test_ife_d1_obeys_its_closure_and_is_at_yield_everywhere():
    cl = rp.IFE(rp.Material(33.0))
    p = rp.cone_profile(cl, "D1", S)
    inside = S < 1.0
    U = p.srz[inside] / p.szz[inside]
    assert_allclose(p.srr[inside], p.szz[inside] * cl.C(U), rtol=1e-12)
    assert_allclose(p.scc, p.srr, rtol=1e-12)  # D1
    assert_allclose(p.upsilon[:-1], 1.0, rtol=1e-8)  # IFE: Upsilon = 1 in the r-z plane
    assert_allclose(p.srz[0], 0.0, atol=1e-5)
    assert p.label == "IFE + D1"  # the RSF ODE, not the march


@pytest.mark.slow
def test_ife_d1_agrees_with_the_direct_march():
    """Mean |difference| to ``march_cone`` must shrink with resolution and be small.

    Measured at phi = 33 deg with the march of this checkout (Dec 2026): 4.6e-5 (nr = 100)
    and 1.2e-5 (nr = 200), second order. The git-HEAD march is first-order-ish (a few 1e-3,
    tests/rsf/test_cone.py allows 1e-2 max at nr = 300), so the bound 1e-3 at nr = 200 and the
    shrink factor 1.5 hold for either march; the RSF profile is the converged reference.
    """
    cl = rp.IFE(rp.Material(33.0))
    fine = np.linspace(0.0, 1.0, 8001)
    prof = rp.cone_profile(cl, "D1", fine)
    errs = []
    for nr in (100, 200):
        res = rp.march_cone(cl, "D1", nr=nr)
        s = res.r / cl.material.c
        errs.append(
            max(
                np.mean(np.abs(res.szz - np.interp(s, fine, prof.szz))),
                np.mean(np.abs(res.srz - np.interp(s, fine, prof.srz))),
            )
        )
    assert errs[1] < 1e-3  # measured 1.4e-5
    # halving the cells: second order gives 4, first order 2; the bound 1.5 (order 0.58)
    # holds for a first-order march too. Measured 3.8 (order 1.9)
    assert errs[0] / errs[1] > 1.5


def test_plane_ife_still_solved():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        p = rp.normal_profile(rp.IFE(rp.Material(30.0)), S)
    assert_allclose(np.trapezoid(p.szz, S), 0.5, rtol=1e-6)
    assert_allclose(p.upsilon[:-1], 1.0, rtol=1e-9)


# ------------------------------------------------------------- the fast OSL cone solver
def _general(primary, secondary):
    """The general RSF solver (adaptive DOP853 with event location), bypassing the fast
    OSL path: the independent reference for it."""
    sec = as_secondary(secondary, primary)
    return profile.general_solution(system.RSF(primary, 1.0, sec))


@pytest.mark.slow
@settings(deadline=None, max_examples=8)
@given(
    phi=st.floats(20.0, 45.0),
    eta=st.floats(0.05, 0.95),
    sec=st.sampled_from(["D1", "D2", "D3"]),
)
def test_fast_osl_cone_matches_the_general_solver(phi, eta, sec):
    m = rp.Material(phi)
    lo, hi = m.eta_min, min(m.eta_max, 1.0 if sec == "D2" else 2.0)
    cl = rp.OSL(m, eta=lo + eta * (hi - lo))
    s = as_secondary(sec, cl)
    fast = profile.osl_cone(cl, s)
    try:
        ref = _general(cl, sec)
    except rp.ConvergenceError:
        return  # no RSF solution to compare with (the march takes over)
    assert fast is not None
    S = np.linspace(0.0, 1.0, 1501)
    a = profile.evaluate_pieces(fast[0], S)
    b = profile.evaluate_pieces(ref[0], S)
    assert abs(fast[1] - ref[1]) < 1e-12  # the kink, in closed form v_plus / c
    assert abs(fast[2] - ref[2]) < 1e-9  # s_zz on the axis
    assert np.max(np.abs(a[0] - b[0])) < 1e-7 and np.max(np.abs(a[1] - b[1])) < 1e-7
    profile.clear_cache()
    assert abs(_base_weight(cl, sec) - 1.0 / 6.0) < 1e-9


def test_fpa_cone_takes_the_fast_path_and_the_cache_keeps_exact_parameters():
    m = rp.Material(33)
    assert profile.osl_cone(rp.FPA(m), rp.D1()) is not None
    assert profile.osl_cone(rp.FPA(m, form="abs"), rp.D1()) is None  # non-linear form
    assert profile.osl_cone(rp.IFE(m), rp.D1()) is None
    # two closures whose repr rounds to the same text must not share a solution
    a, b = rp.OSL(m, eta=0.8), rp.OSL(m, eta=0.8 + 3e-8)
    assert repr(a) == repr(b)
    pa = rp.cone_profile(a, "D1", [0.0]).szz[0]
    pb = rp.cone_profile(b, "D1", [0.0]).szz[0]
    assert pa != pb


@pytest.mark.slow
def test_user_classes_are_solved_as_themselves_and_cached_apart():
    """A user's secondary or closure is called as it is (never taken for the built-in of
    the same name), and the RSF cache keeps their objects apart."""
    m = rp.Material(30)

    class Quad(rp.Secondary):
        name = "D1"  # a misleading name must not select the built-in D1

        def __init__(self, a):
            self.a = a

        def D(self, U, primary):
            return primary.C(U) + self.a * np.asarray(U) ** 2

    a0 = rp.cone_profile(rp.BCC(m), Quad(0.0), [0.0]).szz[0]
    a1 = rp.cone_profile(rp.BCC(m), Quad(1.0), [0.0]).szz[0]
    d1 = rp.cone_profile(rp.BCC(m), "D1", [0.0]).szz[0]
    assert a0 == pytest.approx(d1, abs=1e-8) and abs(a1 - a0) > 1e-3
    # the march agrees that the hoop source of Quad(1) changes the cone
    res = rp.march_cone(rp.BCC(m), Quad(1.0), nr=200)
    assert abs(res.szz[0] - a1) < 5e-3

    class Stiffer(rp.OSL):
        linear = False  # it overrides C

        def C(self, U):
            return self.eta + self.mu * np.asarray(U) + 0.2 * np.asarray(U) ** 2

        def dC(self, U):
            return self.mu + 0.4 * np.asarray(U)

    s = Stiffer(m, eta=0.6)
    assert profile.osl_cone(s, rp.D1()) is None
    assert profile.osl_cone(rp.BCC(m), Quad(0.0)) is None
    plane = rp.normal_profile(s, [0.0, 0.5]).szz
    assert not np.allclose(plane, rp.normal_profile(rp.BCC(m), [0.0, 0.5]).szz)


@pytest.mark.slow
def test_the_fast_path_never_returns_what_the_general_solver_refuses():
    """BCC + D3(mu~ = 5): a trajectory through a singular point; the fast path's weight
    check hands it to the general solver, which refuses it."""
    cl = rp.BCC(rp.Material(30))
    assert profile.osl_cone(cl, rp.D3(5.0)) is None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            p = rp.cone_profile(cl, "D3", np.linspace(0, 1, 11), mu_tilde=5.0)
        except rp.RaypileError:
            return
    assert np.all(np.abs(p.szz) < 10)  # if anything comes back, it is the march's
