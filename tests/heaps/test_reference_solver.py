"""The 3D heap reference (tests/heap_reference.py) checked on its own, before it checks
raypile's production heap solver.

What is checked: the closure is the issue's; Poisson's formula against d'Alembert, a closed
form and a Hankel transform; the scheme against exact solutions of loaded slabs (BCC: the
wave equation; FPA with an oblique fabric: characteristics); conservation (weight to the
base and the supports) and symmetry; and the heaps against raypile's exact 2D ridge
(``Pile.normal``) and axisymmetric cone (``Cone.normal``, RSF).

Errors are relative L1 over the base, ``sum |ref - exact| / sum |exact|``, against the exact
solution's cell means (3x3 Gauss points per cell). The runs use the half or quarter plan that
the heap's mirror symmetry allows (the plan's sides are mirror planes; the fields are those of
the full plan, see ``test_quarter_plan_is_the_full_plan``). Measured, MC limiter, cfl 0.4::

    ridge (middle |y| < 0.5)                  point pour (cone)
    dx       szz      (order)  sxz            dx         szz D1   (order)  szz D3   (order)
    0.25     4.63e-2           1.29e-1        0.125      8.06e-3           1.22e-2
    0.125    1.98e-2  (1.22)   4.49e-2        0.0625     2.48e-3  (1.70)   3.41e-3  (1.84)
    0.0625   6.92e-3  (1.52)   1.60e-2        0.03125    9.54e-4  (1.38)   9.01e-4  (1.92)
    0.03125  2.61e-3  (1.41)   5.54e-3        0.015625   4.17e-4  (1.19)   2.22e-4  (2.02)
                                              0.0078125  2.07e-4  (1.01)

Ridge: FPA 30, height 1, the middle |y| < 0.5 of a ridge 6 long. Cone: FPA 30, height 1, D1
(mu_t = mu) and D3 (mu_t = -0.6); the two finest measured once (20 s and 86 s). The heaps'
stresses have kinks (the crest's dip, the peak on the characteristic from the apex, the
foot), where a limited scheme is locally first order; the smooth slabs converge at order 2
(BCC 1.9, 2.2; oblique FPA 1.9, 2.0).

Near the axis of the D1 cone (mu_t = mu, kappa = mu/2) the error is mostly a cos(4 theta)
mode from the square grid, and it converges slowly: within r < 0.5, 2.2e-3, 1.6e-3, 9.7e-4 at
dx = 1/32, 1/64, 1/128 (order 0.5, then 0.7). The same region converges at order 2 or more
with kappa = 0 (7.3e-3, 1.8e-3, 3.1e-4 at dx = 1/8, 1/16, 1/32) or with mu_t = -0.6 (1.9e-2,
4.3e-3, 8.4e-4). The axis is where the fabric is singular and where the tangential-shear
family (radial speed kappa, inward for kappa < 0) converges; the cause is not pinned down. A
check of another solver near the axis of a point pour should allow for it.
"""

import math

import heap_reference as hr
import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.interpolate import CubicSpline
from scipy.special import dawsn, j0

import raypile as rp

TAN30 = math.tan(math.radians(30.0))
ETA, MU, MU_T, KAPPA = hr.FPA30
FPA30 = rp.FPA(rp.Material(30))
G3, W3 = np.polynomial.legendre.leggauss(3)


# ---------------------------------------------------------------------------- helpers
def _issue_sigma(eta, mu, mu_t, kappa, n, s, tau):
    """The issue's closure written out (independently of hr.closure_tensor)."""
    n = np.asarray(n, float)
    t = np.array([-n[1], n[0]])
    tn, tt = n @ tau, t @ tau
    return (
        eta * s * np.eye(2)
        + mu * tn * np.outer(n, n)
        + mu_t * tn * np.outer(t, t)
        + kappa * tt * (np.outer(n, t) + np.outer(t, n))
    )


def _cell_mean_1d(f, x, d):
    return sum(0.5 * w * f(x + 0.5 * d * g) for g, w in zip(G3, W3))


def _cell_mean_2d(f, X, Y, d):
    return sum(
        0.25 * wi * wj * f(X + 0.5 * d * gi, Y + 0.5 * d * gj)
        for gi, wi in zip(G3, W3)
        for gj, wj in zip(G3, W3)
    )


def _l1(a, b):
    return float(np.abs(a - b).sum() / np.abs(b).sum())


def _gaussian(w, x0=0.0, y0=0.0):
    def p(X, Y):
        return np.exp(-((X - x0) ** 2 + (Y - y0) ** 2) / w**2)

    def dp(X, Y):
        v = p(X, Y)
        return -2.0 * (X - x0) / w**2 * v, -2.0 * (Y - y0) / w**2 * v

    return p, dp


def _ridge_errors(cells):
    """L1 of szz and sxz on the middle rows |y| < 0.5 of a ridge from (0, -3) to (0, 3),
    height 1, against Pile.normal. Plan (-2, 2) x (0, 5): y = 0 is a mirror plane of the
    ridge; (cells along y, dx = 5 / cells). Also the rows' spread (they must agree)."""
    r = hr.reference_heap(
        ETA,
        MU,
        MU_T,
        KAPPA,
        TAN30,
        [([(0.0, -3.0), (0.0, 3.0)], 1.0)],
        extent=(-2.0, 2.0, 0.0, 5.0),
        cells=cells,
    )
    pile = rp.Pile.normal(FPA30, height=1.0)
    szz = _cell_mean_1d(lambda x: pile.base_stress(x).szz, r.x, r.cell)
    sxz = _cell_mean_1d(lambda x: pile.base_stress(x).sxz, r.x, r.cell)
    mid = r.y < 0.5
    e_szz = max(_l1(row, szz) for row in r.szz[mid])
    e_sxz = max(_l1(row, sxz) for row in r.sxz[mid])
    spread = float(np.abs(r.szz[mid] - r.szz[mid][0]).max())
    return e_szz, e_sxz, spread, r


def _cone_error(cells, mu_t=MU_T):
    """L1 of szz on the base of a point pour (FPA 30, height 1) against Cone.normal (D1 if
    mu_t = mu, else D3(mu_t)). Quarter plan (0, 2)^2, dx = 2 / cells."""
    r = hr.reference_heap(
        ETA, MU, mu_t, KAPPA, TAN30, [((0.0, 0.0), 1.0)], extent=(0.0, 2.0, 0.0, 2.0), cells=cells
    )
    secondary = "D1" if mu_t == MU else rp.D3(mu_t)
    cone = rp.Cone.normal(FPA30, height=1.0, secondary=secondary)
    rr = np.linspace(0.0, 3.0, 30001)  # linear interpolation error ~1e-9 next to 1e-4
    sz = cone.base_stress(rr).szz
    X, Y = np.meshgrid(r.x, r.y)
    exact = _cell_mean_2d(lambda x, y: np.interp(np.hypot(x, y), rr, sz), X, Y, r.cell)
    return _l1(r.szz, exact), r


# ---------------------------------------------------------------------------- closure
def test_closure_tensor_is_the_issues_closure():
    rng = np.random.default_rng(3)
    for _ in range(50):
        eta, mu, mu_t, kappa = rng.uniform(0.2, 1.5), *rng.uniform(-1.5, 1.5, 3)
        th = rng.uniform(0.0, 2.0 * math.pi)
        n = np.array([math.cos(th), math.sin(th)])
        s, tau = rng.normal(), rng.normal(size=2)
        M = hr.closure_tensor(eta, mu, mu_t, kappa, n)
        assert_allclose(
            eta * s * np.eye(2) + M @ tau,
            _issue_sigma(eta, mu, mu_t, kappa, n, s, tau),
            rtol=0,
            atol=1e-14,
        )


def test_closure_reduces_to_the_ridge_and_the_cone():
    s, tau = 0.7, np.array([0.3, -0.2])
    for sign in (1.0, -1.0):  # ridge, n = +-x: s_xx = eta s + mu sign(x) tau_x
        M = hr.closure_tensor(ETA, MU, MU_T, KAPPA, [sign, 0.0])
        assert math.isclose(
            (ETA * s * np.eye(2) + M @ tau)[0, 0], ETA * s + MU * sign * tau[0], abs_tol=1e-15
        )
    th = 0.8  # cone: n radial, tau radial: s_rr = eta s + mu tau_r, s_cc = eta s + mu_t tau_r
    n, t = np.array([math.cos(th), math.sin(th)]), np.array([-math.sin(th), math.cos(th)])
    mu_t = -0.6
    sig = ETA * s * np.eye(2) + hr.closure_tensor(ETA, MU, mu_t, KAPPA, n) @ (0.4 * n)
    assert math.isclose(n @ sig @ n, ETA * s + MU * 0.4, abs_tol=1e-15)
    assert math.isclose(t @ sig @ t, ETA * s + mu_t * 0.4, abs_tol=1e-15)
    assert abs(n @ sig @ t) < 1e-15


# ---------------------------------------------------------------------------- Poisson
# Gauss-Legendre in theta and the trapezoid rule in the angle converge spectrally for these
# smooth loads: measured errors 1e-16 .. 8e-15 at the default 48 x 96 nodes; 1e-12 is over
# 100x that.
@pytest.mark.parametrize("depth", [0.2, 0.5, 1.0])
def test_poisson_bcc_of_a_plane_load_is_dalembert(depth):
    w, c = 0.3, 1.3

    def p(X, Y):
        return np.exp(-((X - 0.1) ** 2) / w**2) + 0.0 * Y

    def dp(X, Y):
        return -2.0 * (X - 0.1) / w**2 * p(X, Y), 0.0 * Y

    x = np.linspace(-1.5, 1.5, 61)
    s = hr.poisson_bcc(p, dp, c, depth, x, 0.7)
    assert_allclose(s, 0.5 * (p(x - c * depth, 0) + p(x + c * depth, 0)), rtol=0, atol=1e-12)


@pytest.mark.parametrize("depth", [0.2, 0.5, 1.0])
def test_poisson_bcc_of_a_gaussian(depth):
    """At the centre: 1 - 2 a D(a), a = c depth / w (D: Dawson's integral). Elsewhere: the
    Hankel transform, s(r) = int (w^2/2) exp(-k^2 w^2/4) cos(c k depth) J0(k r) k dk."""
    w, c = 0.3, 1.0
    p, dp = _gaussian(w)
    a = c * depth / w
    assert abs(hr.poisson_bcc(p, dp, c, depth, 0.0, 0.0) - (1 - 2 * a * dawsn(a))) < 1e-12
    g, wk = np.polynomial.legendre.leggauss(400)
    kmax = 20.0 / w  # the transform is below exp(-100) beyond
    k, wk = 0.5 * kmax * (g + 1.0), 0.5 * kmax * wk
    r = np.linspace(0.0, 1.5, 31)
    hankel = np.sum(
        0.5
        * w
        * w
        * np.exp(-k * k * w * w / 4)
        * np.cos(c * k * depth)
        * j0(k * r[:, None])
        * k
        * wk,
        axis=1,
    )
    s = hr.poisson_bcc(p, dp, c, depth, r * math.cos(0.3), r * math.sin(0.3))
    assert_allclose(s, hankel, rtol=0, atol=1e-12)


# ---------------------------------------------------------------------------- slabs
@pytest.mark.slow
def test_bcc_slab_converges_to_poisson():
    """BCC (mu = mu_t = kappa = 0): d_zeta^2 s = eta lap s. A Gaussian load (w = 0.3) on a
    slab 0.6 thick, eta = 0.64. Measured L1: 0.174, 0.0480, 0.0105 at 32, 64, 128 cells on
    (-2, 2)^2 (order 1.9, 2.2). The scheme is second order on this smooth solution: each
    halving divides the error by more than 2.5; the finest within 5x of the measured."""
    w, depth, eta = 0.3, 0.6, 0.64  # c = sqrt(eta) = 0.8
    p, dp = _gaussian(w)
    # the load is radial, so is s: Poisson's formula on a ray, a spline between (its error
    # measured 7e-13 on this grid of 1e-3)
    rr = np.linspace(0.0, 3.0, 3001)
    s_ray = hr.poisson_bcc(p, dp, math.sqrt(eta), depth, rr, 0.0 * rr)
    spline = CubicSpline(rr, s_ray, bc_type=((1, 0.0), "not-a-knot"))
    errors = []
    for cells in (32, 64, 128):
        r = hr.reference_layer_load(
            eta, 0.0, 0.0, 0.0, (1.0, 0.0), p, depth, (-2.0, 2.0, -2.0, 2.0), cells
        )
        X, Y = np.meshgrid(r.x, r.y)
        errors.append(_l1(r.szz, _cell_mean_2d(lambda x, y: spline(np.hypot(x, y)), X, Y, r.cell)))
        # a weightless slab passes the load on whole (rounding)
        assert abs(r.base_force[2] - r.weight) < 1e-12 * r.weight
    assert errors[0] / errors[1] > 2.5 and errors[1] / errors[2] > 2.5, errors
    assert errors[2] < 5 * 0.0105, errors


@pytest.mark.slow
def test_oblique_fabric_slab_matches_characteristics():
    """FPA 30 closure, fabric n at 0.4 rad to x, a load depending on x only (w = 0.3), slab
    0.4 thick: the exact solution is q = sum_k r_k (l_k . q0)(x - lambda_k zeta) with the
    x-flux Jacobian built from the issue's closure (here, not in the module). The mirror
    sides y = +-1.5 break y-independence (their image has the mirrored fabric) but within
    |y| < 0.5 their effect (speed <= 1.8) has not arrived. Measured L1 of (szz, sxz, syz)
    over sum |szz|: 7.99e-2, 2.10e-2, 5.31e-3 (szz) at 32, 64, 128 cells (order 1.9, 2.0)."""
    th, w, depth = 0.4, 0.3, 0.4
    n = np.array([math.cos(th), math.sin(th)])
    J = np.zeros((3, 3))
    J[0, 1] = 1.0
    for c, (s, tau) in enumerate([(1.0, (0.0, 0.0)), (0.0, (1.0, 0.0)), (0.0, (0.0, 1.0))]):
        sig = _issue_sigma(ETA, MU, MU_T, KAPPA, n, s, np.array(tau))
        J[1, c], J[2, c] = sig[0, 0], sig[0, 1]
    lam, R = np.linalg.eig(J)
    assert np.all(np.isreal(lam))
    L = np.linalg.inv(R)

    def P(x):
        return np.exp(-x * x / w**2)

    errors = []
    for cells in (32, 64, 128):
        r = hr.reference_layer_load(
            ETA,
            MU,
            MU_T,
            KAPPA,
            tuple(n),
            lambda x, y: P(x) + 0 * y,
            depth,
            (-2.0, 2.0, -1.5, 1.5),
            cells,
        )
        exact = sum(
            np.outer(R[:, k] * L[k, 0], _cell_mean_1d(P, r.x - lam[k] * depth, r.cell))
            for k in range(3)
        )
        mid = np.abs(r.y) < 0.5
        norm = np.abs(exact[0]).sum()
        e = [
            max(np.abs(row - exact[c]).sum() / norm for row in f[mid])
            for c, f in enumerate((r.szz, r.sxz, r.syz))
        ]
        errors.append(e)
    errors = np.array(errors)
    assert np.all(errors[:-1] / errors[1:] > 2.5), errors
    assert np.all(errors[-1] < 5 * np.array([5.31e-3, 5.76e-3, 1.07e-3])), errors


# ---------------------------------------------------------------------------- conservation
HISTORY = [([(-1.0, -0.5), (0.5, -0.5), (0.5, 0.8)], 0.8), ((0.9, 0.3), 1.1), ((-0.8, 0.6), 0.9)]
SUPPORTS = [(-0.3, -0.9, 0.0, 0.3, -0.3, 0.25), (0.2, 0.0, 0.3, 0.6, 0.5, 0.5)]


@pytest.mark.slow
def test_base_and_supports_carry_the_weight():
    """Three pours (a bent polyline, two points), truncated at z = 1, two supports (one on
    the base, one buried). The vertical total is exact up to rounding (the sides pass no
    s); the horizontal total vanishes up to what reaches the sides (measured 3e-17 of the
    weight at 96 cells)."""
    r = hr.reference_heap(
        ETA,
        MU,
        MU_T,
        KAPPA,
        TAN30,
        HISTORY,
        extent=(-3.0, 3.0, -2.5, 2.5),
        cells=96,
        top=1.0,
        supports=SUPPORTS,
    )
    fx, fy, fz = (sum(f[k] for f in r.support_forces) for k in range(3))
    assert all(f[2] > 0.01 * r.weight for f in r.support_forces)
    assert abs(r.base_force[2] + fz - r.weight) < 1e-10 * r.weight
    assert abs(r.base_force[0] + fx) < 1e-12 * r.weight
    assert abs(r.base_force[1] + fy) < 1e-12 * r.weight


def test_a_support_under_the_whole_heap_takes_all():
    r = hr.reference_heap(
        ETA,
        MU,
        MU_T,
        KAPPA,
        TAN30,
        [((0.0, 0.0), 1.0)],
        extent=(-2.0, 2.0, -2.0, 2.0),
        cells=16,
        supports=[(-1.9, -1.9, 0.0, 1.9, 1.9, 0.3)],
    )
    ((fx, fy, fz),) = r.support_forces
    assert np.all(r.szz == 0.0)
    assert abs(fz - r.weight) < 1e-12 * r.weight


def test_discrete_weight_is_the_cones_volume():
    """4x4 sub-points per cell: the midpoint rule on a surface with kinks (apex, foot);
    measured relative error 1.8e-6 at 32 cells."""
    r = hr.reference_heap(
        ETA, MU, MU_T, KAPPA, TAN30, [((0.0, 0.0), 1.0)], extent=(-2.0, 2.0, -2.0, 2.0), cells=32
    )
    assert abs(r.weight / (math.pi * (1.0 / TAN30) ** 2 / 3.0) - 1.0) < 1e-5


# ---------------------------------------------------------------------------- symmetry
def test_mirror_symmetric_history_gives_mirror_symmetric_stress():
    """Each pour symmetric under x -> -x and y -> -y (the order of pours matters: two
    mirror-image pours in turn are not a symmetric history): szz even, sxz odd in x, syz odd
    in y, to rounding."""
    pours = [([(0.0, -0.6), (0.0, 0.6)], 0.9), ((0.0, 0.0), 1.15), ([(-1.2, 0.0), (1.2, 0.0)], 0.8)]
    r = hr.reference_heap(
        ETA, MU, MU_T, KAPPA, TAN30, pours, extent=(-2.5, 2.5, -2.0, 2.0), cells=40
    )
    tol = 1e-12 * np.abs(r.szz).max()
    assert np.abs(r.szz).max() > 0.5
    for flip, odd in ((np.fliplr, r.sxz), (np.flipud, r.syz)):
        assert_allclose(flip(r.szz), r.szz, rtol=0, atol=tol)
        assert_allclose(flip(odd), -odd, rtol=0, atol=tol)
    assert_allclose(np.flipud(r.sxz), r.sxz, rtol=0, atol=tol)
    assert_allclose(np.fliplr(r.syz), r.syz, rtol=0, atol=tol)


@pytest.mark.slow
def test_transposed_history_gives_transposed_stress():
    """The diagonal mirror (x <-> y) of an asymmetric history, with supports and a top: the
    transposed field with sxz and syz exchanged (checks that both directions' fluxes use the
    closure alike)."""
    swap = [([(p[1], p[0]) for p in s] if np.ndim(s) == 2 else (s[1], s[0]), h) for s, h in HISTORY]
    boxes = [(b[1], b[0], b[2], b[4], b[3], b[5]) for b in SUPPORTS]
    kw = dict(extent=(-3.0, 3.0, -3.0, 3.0), cells=48, top=1.0)
    a = hr.reference_heap(ETA, MU, MU_T, KAPPA, TAN30, HISTORY, supports=SUPPORTS, **kw)
    b = hr.reference_heap(ETA, MU, MU_T, KAPPA, TAN30, swap, supports=boxes, **kw)
    tol = 1e-12 * np.abs(a.szz).max()
    assert_allclose(b.szz, a.szz.T, rtol=0, atol=tol)
    assert_allclose(b.sxz, a.syz.T, rtol=0, atol=tol)
    assert_allclose(b.syz, a.sxz.T, rtol=0, atol=tol)
    assert_allclose(np.array(b.support_forces)[:, [1, 0, 2]], a.support_forces, rtol=1e-12)


def test_quarter_plan_is_the_full_plan():
    """The plan's sides are mirror planes: a quarter of a symmetric heap gives the full
    plan's field (to rounding)."""
    full = hr.reference_heap(
        ETA, MU, MU_T, KAPPA, TAN30, [((0.0, 0.0), 1.0)], extent=(-2.0, 2.0, -2.0, 2.0), cells=32
    )
    quarter = hr.reference_heap(
        ETA, MU, MU_T, KAPPA, TAN30, [((0.0, 0.0), 1.0)], extent=(0.0, 2.0, 0.0, 2.0), cells=16
    )
    tol = 1e-13 * np.abs(full.szz).max()
    for f, q in ((full.szz, quarter.szz), (full.sxz, quarter.sxz), (full.syz, quarter.syz)):
        assert_allclose(f[16:, 16:], q, rtol=0, atol=tol)


# ---------------------------------------------------------------------------- heaps
# The heaps' stresses have kinks, where a limited scheme is first order: each halving of dx
# must divide the L1 error by more than 1.5 (order 0.58; measured 2.3 .. 3.3, and 2.0 at the
# cone's finest measured step); the finest error within 5x of the measured.
@pytest.mark.slow
def test_ridge_middle_converges_to_pile_normal():
    e1, s1, spread1, _ = _ridge_errors(40)
    e2, s2, spread2, _ = _ridge_errors(80)
    assert e1 / e2 > 1.5 and s1 / s2 > 1.5, (e1, e2, s1, s2)
    assert e2 < 5 * 6.92e-3 and s2 < 5 * 1.60e-2, (e2, s2)
    # the middle is out of reach of the ends: every row the same (measured 1e-15)
    assert spread2 < 1e-12


@pytest.mark.slow
def test_ridge_middle_converges_to_pile_normal_fine():
    e1, s1, _, _ = _ridge_errors(80)
    e2, s2, _, r = _ridge_errors(160)
    assert e1 / e2 > 1.5 and s1 / s2 > 1.5, (e1, e2, s1, s2)
    assert e2 < 5 * 2.61e-3 and s2 < 5 * 5.54e-3, (e2, s2)
    assert np.abs(r.syz[r.y < 0.5]).max() < 1e-12


@pytest.mark.slow
def test_point_pour_converges_to_the_cone():
    e1, _ = _cone_error(16)
    e2, r = _cone_error(32)
    assert e1 / e2 > 1.5, (e1, e2)
    assert e2 < 5 * 2.48e-3, e2
    # tau is radial (tau_t = 0 on the axes and diagonals by symmetry; elsewhere O(dx))
    X, Y = np.meshgrid(r.x, r.y)
    tau_t = (-Y * r.sxz + X * r.syz) / np.hypot(X, Y)
    assert np.abs(tau_t).max() < 0.05 * np.abs(r.sxz).max()


@pytest.mark.slow
def test_point_pour_converges_to_the_cone_fine():
    e1, _ = _cone_error(32)
    e2, _ = _cone_error(64)
    assert e1 / e2 > 1.5, (e1, e2)
    assert e2 < 5 * 9.54e-4, e2


@pytest.mark.slow
def test_point_pour_with_hoop_coefficient_converges_to_the_d3_cone():
    errors = [_cone_error(cells, mu_t=-0.6)[0] for cells in (16, 32, 64)]
    assert errors[0] / errors[1] > 1.5 and errors[1] / errors[2] > 1.5, errors
    assert errors[2] < 5 * 9.01e-4, errors


# ---------------------------------------------------------------------------- refusals
def test_refusals():
    with pytest.raises(ValueError, match="whole number of cells"):
        hr.reference_heap(
            ETA, MU, MU_T, KAPPA, TAN30, [((0, 0), 1.0)], extent=(-2, 2, -1.3, 1.3), cells=10
        )
    with pytest.raises(ValueError, match="overlap"):
        hr.reference_heap(
            ETA,
            MU,
            MU_T,
            KAPPA,
            TAN30,
            [((0, 0), 1.0)],
            extent=(-2, 2, -2, 2),
            cells=8,
            supports=[(0, 0, 0, 1, 1, 1), (0.5, 0.5, 0.5, 2, 2, 2)],
        )
    with pytest.raises(ValueError, match="not hyperbolic"):
        hr.reference_heap(
            1.0, 0.0, -3.0, 1.0, TAN30, [((0, 0), 1.0)], extent=(-2, 2, -2, 2), cells=8
        )
    with pytest.raises(ValueError, match="eta > 0"):
        hr.reference_heap(
            -1.0, 0.0, 0.0, 0.0, TAN30, [((0, 0), 1.0)], extent=(-2, 2, -2, 2), cells=8
        )
    with pytest.raises(ValueError, match="limiter"):
        hr.reference_heap(
            ETA,
            MU,
            MU_T,
            KAPPA,
            TAN30,
            [((0, 0), 1.0)],
            extent=(-2, 2, -2, 2),
            cells=8,
            limiter="superbee",
        )
