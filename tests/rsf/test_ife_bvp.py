"""IFE radial stress fields by collocation (raypile.bvp): checked against the centre
shooter, the direct march, the weight and the RSF ODE itself.

The collocation is the default for the plane IFE pile and the IFE + D1 cone; the shooter
(``profile.general_solution``) is its fallback and its independent reference below
50 degrees; above that the shooter loses accuracy (1e-5) and the direct march, converging
at second order, is the reference.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

import raypile as rp
from raypile.constitutive.secondary import as_secondary
from raypile.rsf import bvp, profile, system


def pieces(phi, kappa):
    ife = rp.IFE(rp.Material(phi))
    sec = as_secondary("D1", ife) if kappa else None
    return ife, sec, bvp.ife_solution(ife, kappa, sec)


def _weight(pieces, kappa):
    """``int_0^1 S^kappa s_zz dS`` by adaptive quadrature of the dense solution."""

    def f(s):
        return s**kappa * profile.evaluate_pieces(pieces, np.array([s]))[0][0]

    return quad(f, 0.0, 1.0, limit=400, epsabs=1e-14, epsrel=1e-13)[0]


@pytest.mark.slow
@pytest.mark.parametrize(("phi", "kappa"), [(33.0, 1.0), (25.0, 0.0), (12.0, 1.0), (6.0, 0.0)])
def test_collocation_matches_the_centre_shooter(phi, kappa):
    """Two independent solvers of the same ODE: Newton on the collocation equations, and
    bisection of ``s_zz(0)`` on adaptive DOP853 trajectories. 12 and 6 degrees are reached
    by the collocation's continuation from 20 degrees."""
    ife, sec, fast = pieces(phi, kappa)
    assert fast is not None
    ref = profile.general_solution(system.RSF(ife, kappa, sec))
    # both integrate at rtol 1e-10; measured at most 8.9e-10 (s_zz(0)) and 2.1e-9 (the
    # profiles), at 6 degrees: 5x
    assert abs(fast[2] - ref[2]) < 5e-9  # s_zz(0)
    S = np.linspace(0.0, 0.98, 981)  # the shooter joins linearly onto the surface beyond
    a, b = profile.evaluate_pieces(fast[0], S), profile.evaluate_pieces(ref[0], S)
    assert np.max(np.abs(a[0] - b[0])) < 1.5e-8
    assert np.max(np.abs(a[1] - b[1])) < 1.5e-8


@pytest.mark.slow
def test_collocation_above_50_degrees_is_what_the_march_converges_to():
    """At 60 degrees the march's mean distance to the collocation shrinks at second order
    (measured 3.0e-5, 9.1e-6, 2.7e-6 and 7.8e-7 on 200, 400, 800 and 1600 cells: x3.3-3.4
    per halving) while its distance to the shooter stalls (3.2e-5, 1.2e-5, 8.1e-6: x1.45
    from 400 to 800): the shooter is the inaccurate one there."""
    ife, sec, fast = pieces(60.0, 1.0)
    errs = []
    for nr in (400, 800):
        res = rp.march_cone(ife, "D1", nr=nr)
        s = res.r / ife.material.c
        inside = s < 0.98
        errs.append(np.mean(np.abs(res.szz - profile.evaluate_pieces(fast[0], s)[0])[inside]))
    assert errs[1] < 1.5e-5  # measured 2.7e-6
    # second order: halving the cells divides the error by ~4; the bound 2.5 leaves room for
    # the limiter at the surface (measured 3.4, order 1.77), and the shooter fails it (1.45)
    assert errs[0] / errs[1] > 2.5


@settings(deadline=None, max_examples=12)
@given(phi=st.floats(6.0, 80.0), kappa=st.sampled_from([0.0, 1.0]))
def test_collocation_carries_the_weight_and_solves_the_ode(phi, kappa):
    """Whenever the collocation answers, its profile carries the weight (1/2 for the plane
    pile, 1/6 for the cone) to 1e-9 and satisfies the RSF ODE ``A y' = r`` of
    ``profile.RSF`` (derivatives by central differences of the dense solution)."""
    ife, sec, fast = pieces(phi, kappa)
    assert fast is not None  # answered at every supported angle (6-80 degrees)
    assert abs(_weight(fast[0], kappa) - (1.0 / 6.0 if kappa else 0.5)) < 1e-9
    sys_ = system.RSF(ife, kappa, sec)
    h = 1e-5
    for S in (0.05, 0.3, 0.6, 0.9, 0.97):
        y = profile.evaluate_pieces(fast[0], np.array([S - h, S, S + h]))
        dy = (np.array([y[0][2], y[1][2]]) - np.array([y[0][0], y[1][0]])) / (2 * h)
        a11, a12, a21, a22, r1, r2 = sys_.parts(S, [y[0][1], y[1][1]])
        res = (a11 * dy[0] + a12 * dy[1] - r1, a21 * dy[0] + a22 * dy[1] - r2)
        assert max(abs(res[0]), abs(res[1])) < 1e-6, (S, res)


@pytest.mark.parametrize(("phi", "kappa"), [(15.0, 0.0), (33.0, 1.0), (70.0, 1.0)])
def test_surface_slope_is_below_the_critical_one(phi, kappa):
    """``det A/t -> 1 - slope/slope_c`` on the surface; the solutions have 2/3 (plane) and
    0.774 (cone) of the critical slope ``slope_c = -c^2/(C''(U_s)(c - U_s))`` at every
    angle (bvp's docstring): ``det A`` stays positive up to the surface, and the start's
    3/4 is close to it."""
    ife, sec, fast = pieces(phi, kappa)
    m = ife.material
    _, b1, d1 = system.surface_slopes(m)
    u_s = d1 / b1
    cpp = (float(ife.dC(u_s + 1e-6)) - float(ife.dC(u_s - 1e-6))) / 2e-6
    crit = -(m.c**2) / (cpp * (m.c - u_s))
    t = np.array([1e-5, 2e-5])
    y = profile.evaluate_pieces(fast[0], 1.0 - t)
    slope = np.polyfit(t, y[1] / y[0] - u_s, 1)[0]
    assert abs(slope / crit - (0.7743 if kappa else 2.0 / 3.0)) < 2e-4


@pytest.mark.slow
def test_profiles_use_the_collocation_and_fall_back_to_the_shooter(monkeypatch):
    """The public API takes the collocation (fast); if it refuses, the shooter answers."""
    m = rp.Material(33.0)
    S = np.linspace(0.0, 1.0, 1001)
    profile.clear_cache()
    fast = rp.cone_profile(rp.IFE(m), "D1", S)
    profile.clear_cache()
    monkeypatch.setattr(bvp, "ife_solution", lambda *a, **k: None)
    slow = rp.cone_profile(rp.IFE(m), "D1", S)
    profile.clear_cache()
    assert fast.label == slow.label == "IFE + D1"
    assert abs(fast.b0 - slow.b0) < 2e-9
    assert np.max(np.abs(fast.szz[S < 0.98] - slow.szz[S < 0.98])) < 1e-8


def test_spurious_and_inaccurate_solutions_are_refused():
    """The validation is not decorative. From a start with 0.4 of the critical surface
    slope (instead of 3/4) Newton's method converges to a spurious solution of the discrete
    equations: it carries the weight like the true one, but crosses a characteristic in a
    layer at the surface (det A < 0), and is refused. A perturbed solution, which no longer
    solves the equations, fails the weight."""
    ife = rp.IFE(rp.Material(33.0))
    out = bvp.solve(ife, 0.0, None, 320)
    model, x, Y, b0, k, s_a, sys_ = out[2]
    assert bvp.checked_pieces(model, x, Y, b0, k, s_a, sys_) is not None
    spurious = bvp.solve(ife, 0.0, None, 320, start=bvp.guess(ife, 0.0, x, fraction=0.4))
    assert spurious is not None  # Newton converged ...
    Ys, bs = spurious[0], spurious[1]
    assert np.max(np.abs(Ys - Y)) > 1e-3  # ... elsewhere
    det = model.det(x[1:], Ys[1:, 0], Ys[1:, 1])
    assert det.min() < 0
    assert bvp.checked_pieces(model, x, Ys, bs, k, s_a, sys_) is None
    bad = Y.copy()
    bad[:, 0] *= 1.0 + 1e-6
    assert bvp.checked_pieces(model, x, bad, b0, k, s_a, sys_) is None


def test_only_the_pairs_it_can_solve():
    m = rp.Material(33.0)
    assert bvp.applies(rp.IFE(m), 0.0, None)
    assert bvp.applies(rp.IFE(m), 1.0, rp.D1())
    assert bvp.applies(rp.IFE(m), 1.0, rp.D2())  # two regions
    assert bvp.applies(rp.IFE(m), 1.0, rp.D3(0.0))
    assert not bvp.applies(rp.FPA(m), 0.0, None)
    assert bvp.ife_solution(rp.FPA(m), 0.0) is None
    assert math.isfinite(bvp.Model(rp.IFE(m), 1.0).psi_star)


# ------------------------------------------------- IFE + D2 and D3: two regions
def _two(phi, sec, mu_tilde=None):
    ife = rp.IFE(rp.Material(phi))
    s = as_secondary(sec if mu_tilde is None else rp.D3(mu_tilde), ife)
    return ife, s, bvp.ife_solution(ife, 1.0, s)


@pytest.mark.slow
@pytest.mark.parametrize("sec", ["D2", "D3"])
def test_two_regions_are_what_the_march_converges_to(sec):
    """The direct march (no RSF ODE) converges at second order to the two-region solution
    (measured at 33 degrees for D3: 7.9e-6, 2.0e-6, 5.3e-7, 1.4e-7 on 200-1600 cells), and
    its characteristic through the apex is where the march's own det A changes sign."""
    ife, s, (pieces, S_star, b0) = _two(33.0, sec)
    errs = []
    for nr in (100, 200):
        res = rp.march_cone(ife, sec, nr=nr)
        r = res.r / ife.material.c
        inside = r < 0.98
        errs.append(np.mean(np.abs(res.szz - profile.evaluate_pieces(pieces, r)[0])[inside]))
    assert errs[1] < 4e-5  # measured 7.8e-6 (D2), 7.9e-6 (D3)
    # second order: halving the cells divides the error by ~4; the bound 2.5 leaves room for
    # the limiter (measured 3.94, 3.95)
    assert errs[0] / errs[1] > 2.5
    res = rp.march_cone(ife, sec, nr=200)
    r = res.r / ife.material.c
    sys_ = system.RSF(ife, 1.0, s)
    inside = r < 0.98
    det = np.array(
        [sys_.det(a, [p, q]) for a, p, q in zip(r[inside], res.szz[inside], res.srz[inside])]
    )
    first = r[inside][np.nonzero(det < 0)[0][0]]
    # the march locates a sign change to its cells (1/200 of r/c): two cells (measured 0.4)
    assert abs(first - S_star) < 2.0 / 200


@settings(deadline=None, max_examples=10)
@given(
    phi=st.floats(12.0, 80.0),
    sec=st.sampled_from(["D2", "D3"]),
    mu=st.one_of(st.none(), st.floats(-0.5, 0.2)),
)
def test_two_regions_carry_the_weight_and_solve_the_ode(phi, sec, mu):
    """Two regions joined at S*: s_zz and s_zr continuous there, det A > 0 inside and < 0
    outside, the weight 1/6 to 1e-9, and the RSF ODE of ``profile.RSF`` satisfied on both
    sides (central differences of the dense solution)."""
    ife, s, out = _two(phi, sec, None if sec == "D2" else mu)
    assert out is not None
    pieces, S_star, b0 = out
    assert 0.0 < S_star < 1.0
    w = quad(
        lambda a: a * profile.evaluate_pieces(pieces, np.array([a]))[0][0],
        0.0,
        1.0,
        points=[S_star],
        limit=400,
        epsabs=1e-14,
    )[0]
    assert abs(w - 1.0 / 6.0) < 1e-9
    lo, hi = profile.evaluate_pieces(pieces, np.array([S_star - 1e-12, S_star + 1e-12]))
    assert abs(lo[0] - lo[1]) < 1e-9 and abs(hi[0] - hi[1]) < 1e-9
    sys_ = system.RSF(ife, 1.0, s)
    h = 1e-6
    for S in (0.3 * S_star, 0.8 * S_star, 0.5 * (S_star + 1.0), S_star + 0.9 * (1.0 - S_star)):
        y = profile.evaluate_pieces(pieces, np.array([S - h, S, S + h]))
        dy = (np.array([y[0][2], y[1][2]]) - np.array([y[0][0], y[1][0]])) / (2 * h)
        a11, a12, a21, a22, r1, r2 = sys_.parts(S, [y[0][1], y[1][1]])
        assert abs(a11 * dy[0] + a12 * dy[1] - r1) < 1e-5
        assert abs(a21 * dy[0] + a22 * dy[1] - r2) < 1e-5
        det = sys_.det(S, [y[0][1], y[1][1]])
        assert (det > 0) == (S < S_star)


@pytest.mark.slow
def test_two_regions_at_small_angles_and_their_refusal():
    """Below 20 degrees the inner solution is continued from 20 degrees (IFE + D2 at 8
    degrees does not converge from the plain start); b0 and S* stay smooth in phi. With no
    square-root layer (D3 with s_cc > s_rr at the surface: sigma^2 < 0) the pair is refused
    at once and the cone is marched, with a FallbackWarning (never a wrong profile)."""
    ife, s, out = _two(8.0, "D2")
    assert bvp.two_region(ife, s, 320) is None  # the plain start
    assert out is not None
    near = [_two(phi, "D2")[2] for phi in (7.5, 8.5)]
    # smooth in phi: the second differences over 0.5 deg are h^2 f'' (measured -8.0e-5 for
    # b0 and 2.8e-4 for S*, a quarter of those over 1 deg), against first differences of
    # -1.3e-2 and 3.0e-2 that a jump between branches would show: bounds >= 5x the measured
    assert abs(out[2] - 0.5 * (near[0][2] + near[1][2])) < 5e-4  # b0 smooth in phi
    assert abs(out[1] - 0.5 * (near[0][1] + near[1][1])) < 1.5e-3  # and S*
    ife, s, out = _two(33.0, "D3", mu_tilde=0.8)
    assert out is None
    with pytest.raises(rp.ConvergenceError, match=r"s_cc >= s_rr .* below 0\.703"):
        rp.cone_profile(ife, s, [0.0], method="rsf")
    with pytest.warns(rp.FallbackWarning):
        prof = rp.cone_profile(ife, s, np.linspace(0.0, 1.0, 11), nr=64)
    assert "finite-volume" in prof.label
