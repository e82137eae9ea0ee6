"""Ridge lines of 3D heaps, aligned with the grid or oblique to it (issue 21).

What is pinned here (docs/heaps.rst, "Ridge lines and the line of shear"):

* With the default cross coupling ``kappa = mu/2 < 0`` the characteristics of the shear
  along the ridge converge onto the ridge line from both sides (the speed across the
  line of that family is ``kappa`` on the side of ``n``, ``-kappa`` on the other): a
  closed form from the closure, checked against ``Medium3D.jacobians``.
* So near the ridge's ends, where the conical ends feed that shear, the continuum
  solution carries a line of concentrated shear (a Dirac in the distance from the ridge
  line): the march's along-ridge shear on the line grows like ``1/dx`` while its
  integral across the ridge and the shear off the line converge. This is the model, not
  the scheme: it is the same on an oblique ridge, and absent with ``kappa = 0``.
* With ``kappa = 0`` (and for BCC) an oblique stockpile is compressive and its base
  pressure along the ridge line is the grid-aligned one: the scheme handles an oblique
  ridge; what it cannot do is carry the line of shear on an oblique staircase of cells
  (so a straight ridge is marched on a grid turned along it by default:
  test_heap_aligned.py; the fields here are the raw march of the heap's own domain).

Fields are read at the cell centres of the march's grid (``march_heap`` on the heap's own
domain: no interpolation, no coarse march). The ridges run from ``-1.5 e`` to ``1.5 e``,
``e = (cos a, sin a)``, height 1, FPA at 30 degrees; ``u`` is the coordinate along the
ridge and ``v`` across it.
"""

import numpy as np
import pytest

import raypile as rp
from raypile.march.heap import march_heap

SAND = rp.Material(30)
FPA = rp.FPA(SAND)
M = rp.Medium3D.of(FPA)
NO_CROSS = rp.Medium3D(M.eta, M.mu, kappa=0.0, phi_deg=30.0)
R = 1.0 / np.tan(np.radians(30.0))  # the foot of the section at height 1


def _ridge(closure, deg, cells):
    a = np.radians(deg)
    e = np.array([np.cos(a), np.sin(a)])
    heap = rp.Heap.stockpile(closure, [tuple(-1.5 * e), tuple(1.5 * e)], 1.0, cells=cells)
    d = heap.solver().domain()
    r = march_heap(d)
    u = d.X * e[0] + d.Y * e[1]
    v = -d.X * e[1] + d.Y * e[0]
    along = r.sxz * e[0] + r.syz * e[1]  # the shear along the ridge
    inside = d.weight_per_area() > 0.0
    return r, u, v, along, inside


def _line_shear(closure, deg, cells):
    """Near the end (0.8 < u < 1.4): the largest along-ridge shear on the ridge line
    (within 1.5 cells of it), its integral across the ridge (|v| < 0.15, averaged over
    the strip's length), and the largest one off the line (0.2 < |v| < 0.6)."""
    r, u, v, along, _ = _ridge(closure, deg, cells)
    dx = r.grid.dx
    strip = np.abs(u - 1.1) < 0.3
    on = np.abs(along[strip & (np.abs(v) < 1.5 * dx)]).max()
    across = along[strip & (np.abs(v) < 0.15)].sum() * dx * dx / 0.6
    off = np.abs(along[strip & (np.abs(v) > 0.2) & (np.abs(v) < 0.6)]).max()
    return on, across, off


# ---------------------------------------------------------------------- the closed form
@pytest.mark.parametrize("deg", [0.0, 17.0, 30.0, 36.0, 45.0, 120.0])
@pytest.mark.parametrize("medium", [M, NO_CROSS, rp.Medium3D(M.eta, M.mu, kappa=0.3)])
def test_the_along_ridge_shear_crosses_the_ridge_line_at_speed_kappa(deg, medium):
    """For ``n`` across the ridge and ``t = z x n`` along it, the closure gives
    ``sigma_h(tau = q t) n = kappa q t`` (``tau_n = 0``, ``t . n = 0``, ``n . n = 1``) and
    no ``s``: ``(0, t)`` is a characteristic direction of the flux across the ridge,
    ``A_n = n_x A_x + n_y A_y``, with speed ``kappa``; on the mirror side (fabric
    ``-n``, same direction of travel ``n``) its speed is ``-kappa``. For ``kappa < 0``
    both point at the ridge line."""
    a = np.radians(deg)
    n = np.array([-np.sin(a), np.cos(a)])  # the fabric on the side v > 0
    t = np.array([-n[1], n[0]])
    w = np.array([0.0, t[0], t[1]])
    for side in (1.0, -1.0):
        Ax, Ay = medium.jacobians(side * n[0], side * n[1])
        A_across = n[0] * Ax + n[1] * Ay  # travel along +n, towards v > 0
        np.testing.assert_allclose(A_across @ w, side * medium.kappa * w, atol=1e-14)
    # the default cross coupling of FPA is mu/2 < 0: it converges onto the line
    assert M.kappa == pytest.approx(FPA.right_medium.mu / 2) and M.kappa < 0.0


# ---------------------------------------------------------------------- the line of shear
@pytest.mark.slow
def test_an_aligned_ridge_carries_a_line_of_along_ridge_shear():
    """The default FPA stockpile along x: the along-ridge shear on the ridge line near
    the end doubles when the cells halve (measured 0.267 and 0.514 at 64 and 128 cells:
    ratio 1.93), while its integral across the ridge (0.0268, 0.0250) and its value off
    the line (0.057, 0.056) converge: a Dirac line in the continuum, not an instability.
    Without the cross coupling there is none (on the line 0.078 and 0.077)."""
    on64, int64, off64 = _line_shear(FPA, 0.0, 64)
    on128, int128, off128 = _line_shear(FPA, 0.0, 128)
    assert on128 / on64 > 1.7  # like 1/dx
    assert int128 == pytest.approx(int64, rel=0.15)
    assert off128 == pytest.approx(off64, rel=0.1)
    assert int128 > 0.0  # fed by the ends: the shear points along the ridge, outward
    k64, _, _ = _line_shear(NO_CROSS, 0.0, 64)
    k128, _, _ = _line_shear(NO_CROSS, 0.0, 128)
    assert k128 == pytest.approx(k64, rel=0.1)
    assert k128 < 0.25 * on128


@pytest.mark.slow
def test_the_line_of_shear_is_the_same_on_an_oblique_ridge():
    """The continuum turns with the ridge: at 30 degrees the integral of the along-ridge
    shear across the ridge is the aligned ridge's (measured 0.0249 and 0.0250 at 128
    cells) and it is concentrated on the line as well (0.62 there, 0.058 off it)."""
    on0, int0, _ = _line_shear(FPA, 0.0, 128)
    on30, int30, off30 = _line_shear(FPA, 30.0, 128)
    assert int30 == pytest.approx(int0, rel=0.1)
    assert on30 > 5.0 * off30


# ---------------------------------------------------------------------- without it
@pytest.mark.parametrize("deg", [30.0, 36.0])
def test_without_cross_coupling_an_oblique_stockpile_is_compressive(deg):
    """``kappa = 0``: no line of shear, and the oblique ridge is compressive (measured min
    szz / max 6e-4 at 30 and 36 degrees on 96 cells, against -0.13 and -0.05 with the
    default kappa), nowhere above the peak of the 2D pile ``Pile.normal`` (0.833; the
    march's largest 0.806, against 1.20 and 1.24 with the default kappa), and its middle
    section is that pile (L1 3.4e-3, as the aligned ridge's 2.9e-3)."""
    r, _, _, _, inside = _ridge(NO_CROSS, deg, 96)
    s = r.szz[inside]
    y = np.linspace(-R, R, 2001) * (1 - 1e-12)
    exact = rp.Pile.normal(FPA, 1.0).base_stress(y).szz
    assert s.min() >= -1e-3 * s.max()
    assert s.max() < exact.max()
    a = np.radians(deg)
    got = r.interpolate(-y * np.sin(a), y * np.cos(a))[0]
    assert np.trapezoid(np.abs(got - exact), y) / np.trapezoid(exact, y) < 6e-3
    assert r.base_force().fz == pytest.approx(r.weight, rel=1e-9)


def _along_the_line(closure, deg, cells):
    r, u, v, _, _ = _ridge(closure, deg, cells)
    a = np.radians(deg)
    q = np.linspace(-1.45, 1.45, 59)
    return r.interpolate(q * np.cos(a), q * np.sin(a))[0]


@pytest.mark.slow
def test_without_cross_coupling_the_ridge_line_turns_with_the_grid():
    """``kappa = 0``: the base pressure along the ridge line of the 30-degree ridge is the
    aligned ridge's, to the grid-orientation error (measured max difference 0.0076 of
    the peak on 128 cells; with the default kappa 0.80, the oblique line going from
    tension to overshoot)."""
    s0 = _along_the_line(NO_CROSS, 0.0, 128)
    s30 = _along_the_line(NO_CROSS, 30.0, 128)
    assert np.max(np.abs(s30 - s0)) < 0.02 * np.max(s0)
    assert np.min(s30) > 0.0


def test_a_bcc_oblique_stockpile_is_compressive():
    """BCC (``mu = mu_t = kappa = 0``): no fabric coupling, nothing special at the ridge
    line (measured min szz / max 4e-3 on 96 cells at 30 degrees)."""
    r, _, _, _, inside = _ridge(rp.BCC(SAND), 30.0, 96)
    s = r.szz[inside]
    assert s.min() >= -1e-3 * s.max()
    assert r.base_force().fz == pytest.approx(r.weight, rel=1e-9)


def test_an_oblique_ridge_with_kappa_says_its_ends_are_not_converged():
    import warnings

    fpa = rp.FPA(rp.Material(30))
    a = np.radians(30)
    path = [(-1.5 * np.cos(a), -1.5 * np.sin(a)), (1.5 * np.cos(a), 1.5 * np.sin(a))]
    # the raw march (a straight ridge is turned by default: no warning, test_heap_aligned.py)
    with pytest.warns(rp.AccuracyWarning, match="30 degrees to the plan grid") as rec:
        rp.Heap.stockpile(fpa, path=path, height=1.0, cells=32, align_grid=False).base_force()
    assert rec[0].filename == __file__  # at the user's line
    # aligned, or kappa = 0: no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error", rp.AccuracyWarning)
        rp.Heap.stockpile(fpa, path=[(-1.5, 0), (1.5, 0)], height=1.0, cells=32).base_force()
        rp.Heap.stockpile(fpa, path=[(0, -1.5), (0, 1.5)], height=1.0, cells=32).base_force()
        m = rp.Medium3D(fpa.right_medium.eta, fpa.right_medium.mu, kappa=0.0)
        rp.Heap.stockpile(m, path=path, height=1.0, cells=32).base_force()
