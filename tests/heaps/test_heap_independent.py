"""The heap's march against independent solutions where no reduction applies.

* two overlapping pours: against the unsplit central-upwind reference of
  ``tests/heap_reference.py`` (a different scheme, written without the production code);
* a tunnel along a ridge: its middle section against the exact 2D pile with a culvert
  (rays);
* a tunnel across a ridge: against the reference, and the exact route for a support whose
  sides run along the fabric (a loaded layer, the 1D characteristics in closed form);
* a weightless BCC layer under a smooth surface load: against Poisson's formula for the
  2+1 wave equation ``d2 s / d zeta2 = eta lap s`` (``heap_reference.poisson_bcc``,
  itself checked against d'Alembert, a closed form and a Hankel transform).
"""

import math

import numpy as np
import pytest
import shapely
from heap_reference import poisson_bcc, reference_heap

import raypile as rp

SAND = rp.Material(30)
FPA = rp.FPA(SAND)


@pytest.mark.slow
def test_overlapping_pours_match_the_reference_solver():
    m = rp.Medium3D.of(FPA)
    pours = [((0.0, 0.0), 1.0), ((1.1, 0.3), 0.7)]
    # 5.2 x 4.4: the reference needs a whole number of cells on both sides
    ref = reference_heap(
        m.eta, m.mu, m.mu_t, m.kappa, m.tan_phi, pours, extent=(-2.0, 3.2, -2.0, 2.4), cells=130
    )
    heap = rp.Heap.cone(FPA, height=1.0, cells=130).pour((1.1, 0.3), 0.7)
    X, Y = np.meshgrid(ref.x, ref.y)
    s = np.nan_to_num(heap.base_stress(X, Y).szz)
    # the two differ by 5.4e-3 on 65 cells and 2.4e-3 on 130 (each about 1e-3 from the
    # converged field, judged by their convergence on the cone and the ridge)
    assert np.sum(np.abs(s - ref.szz)) / np.sum(np.abs(ref.szz)) < 5e-3
    # the same weight, integrated two ways (4 x 4 sub-columns each): 3e-7 apart
    assert heap.weight == pytest.approx(ref.weight, rel=1e-5)


@pytest.mark.slow
def test_tunnel_along_a_ridge_is_the_2d_culvert():
    pile = rp.Pile.normal(FPA, 1.0).with_supports(rp.Support(shapely.box(-0.25, 0, 0.25, 0.2)))
    heap = rp.Heap.stockpile(FPA, path=[(-2, 0), (2, 0)], height=1.0, cells=128)
    heap = heap.with_supports(rp.Support3D((-6.0, -0.25, 0.0, 6.0, 0.25, 0.2)))
    y = np.linspace(-1.7, 1.7, 341)
    exact = np.nan_to_num(pile.base_stress(y).szz)
    s = np.nan_to_num(heap.base_stress(np.zeros_like(y), y).szz)
    # measured 3.2e-2 on 64 cells and 2.0e-2 on 128 (the culvert is resolved to whole
    # cells, 0.5 wide = 18 cells): first order at its corners
    assert np.trapezoid(np.abs(s - exact), y) / np.trapezoid(exact, y) < 3e-2
    b, t = heap.base_force(), heap.support_force(0)
    assert b.fz + t.fz == pytest.approx(heap.weight, rel=1e-12)


def _culvert_load(heap, half, roof=0.2):
    """A culvert ``|y| < half``, ``z < roof`` under the whole ridge of ``heap``, cut at cell
    faces into three boxes that touch: the middle one's load per unit length (1 long),
    the same culvert's under the 2D section (rays), and what the base and the boxes
    carry together over the weight."""
    xe = heap.grid.xe
    a, b = xe[np.argmin(np.abs(xe + 0.5))], xe[np.argmin(np.abs(xe - 0.5))]
    boxes = [(-4.0, a), (a, b), (b, 4.0)]
    buried = heap.with_supports(*(rp.Support3D((u, -half, 0.0, v, half, roof)) for u, v in boxes))
    culvert = rp.Support(shapely.box(-half, 0.0, half, roof))
    exact = rp.Pile.normal(FPA, 1.0).with_supports(culvert).support_force(0).fz
    total = buried.base_force().fz + sum(buried.support_force(i).fz for i in range(3))
    return buried.support_force(1).fz / (b - a), exact, total / buried.weight


@pytest.mark.parametrize("cells", [64, 96])
def test_the_load_on_a_tunnel_along_a_ridge_is_the_2d_culverts(cells):
    """The middle part of a tunnel under the ridge line carries, per unit length, what the
    same culvert carries under the 2D section (rays). The tunnel is a whole number of
    cells wide (supports are resolved to whole cells) and cut at cell faces into three
    boxes that touch; the middle one, 1 long, is read (the culvert's width is the grid's,
    so the exact load differs between the two grids). Measured 2.4e-5 and 8e-5 apart
    (6.5 % and 3.8 % too low when the box's cells emptied a step late)."""
    heap = rp.Heap.stockpile(FPA, path=[(-2, 0), (2, 0)], height=1.0, cells=cells)
    dx = heap.grid.dx
    half = dx * round(0.25 / dx)
    load, exact, carried = _culvert_load(heap, half)
    assert load == pytest.approx(exact, rel=5e-4)
    assert carried == pytest.approx(1.0, rel=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("half", [0.2, 0.25, 0.33])
def test_a_culvert_not_on_cell_faces_carries_the_2d_load_by_area(half):
    """The same, for culverts whose width is not a whole number of cells (18.5, 14.8 and
    24.4 cells of 1/37 on 128 cells across): the march counts a box's cells by their
    centres, takes the load on its top by area and lets the weight beside it in the cells
    it covers in part fall beside it. Measured -0.98 %, -0.42 %, -0.29 % (-2.4 % for 0.25
    when the top's load was taken by whole cells, and up to 7 % before the levels met the
    box's top); on 64, 96, 192 cells within 1.7 %, 1.6 %, 0.3 %."""
    heap = rp.Heap.stockpile(FPA, path=[(-2, 0), (2, 0)], height=1.0, cells=128)
    load, exact, carried = _culvert_load(heap, half)
    assert load == pytest.approx(exact, rel=1.5e-2)
    assert carried == pytest.approx(1.0, rel=1e-12)


def test_bcc_layer_is_poissons_formula():
    bcc = rp.BCC(SAND)
    c = math.sqrt(bcc.right_medium.eta)
    w = 0.25

    def p(x, y):
        return np.exp(-(x * x + y * y) / w**2)

    def grad(x, y):
        return -2 * x / w**2 * p(x, y), -2 * y / w**2 * p(x, y)

    r = np.linspace(0.0, 1.5, 301)
    exact = poisson_bcc(p, grad, c, 1.0, r, 0 * r)
    errs = []
    for cells in (64, 128):
        heap = rp.Heap.layer(bcc, 1.0, (-2, 2, -2, 2), load=p, cells=cells)
        assert heap.base_force().fz == pytest.approx(math.pi * w * w, rel=1e-9)
        s = heap.base_stress(r, 0 * r).szz
        errs.append(np.trapezoid(np.abs(s - exact) * r, r) / np.trapezoid(np.abs(exact) * r, r))
        # the ring (at r = c z for a point load, a little further out for this one), with
        # tension inside it
        assert r[np.argmax(s)] == pytest.approx(r[np.argmax(exact)], abs=0.03)
        assert s.min() < -0.1 and exact.min() < -0.1
    # measured 1.9e-2 and 5.4e-3: second order for a smooth load
    assert errs[1] < 1e-2
    assert math.log2(errs[0] / errs[1]) > 1.5


# A tunnel running ACROSS a ridge (fixed; it was a strict xfail). The fabric n = +-y runs
# along the tunnel's sides, where the flux across them has a characteristic of zero speed
# (eigenvalues 0 and +-sqrt(eta + kappa mu_t) of Medium3D.jacobians(0, 1)[0]). Three
# things kept the two solvers 4.5 % apart: (1) both started or stopped absorbing a step
# off the box's top (the march a step late, the reference a step early: first order in
# the step); (2) the reference's central-upwind flux at the box's faces diffused the
# standing family into the box (order 0.4 to 0.5 in dx); (3) the box's edges were not on
# cell faces (supports are resolved to whole cells). Now the supports' tops and bottoms are
# levels of both marches, the reference takes the characteristic flux into a support, and
# the box below has its edges on faces at every resolution used. Measured, support load:
# march 0.66483, 0.66571, 0.66579, 0.66579, 0.66567 on cells of 1/8 to 1/64 (48 to 384
# across); reference 0.65916, 0.66436, 0.66492, 0.66523, 0.66541 on cells of 1/8 to 1/48.
# The exact route is test_a_tunnel_under_a_layer_absorbs_eta_over_2c_through_each_side.
ACROSS = (-0.25, -2.0, 0.0, 0.25, 2.0, 0.25)


def _across(cells):
    heap = rp.Heap.stockpile(
        FPA, path=[(-2, 0), (2, 0)], height=1.0, cells=cells, extent=(-5, 5, -3, 3)
    )
    return heap.with_supports(rp.Support3D(ACROSS))


@pytest.mark.slow
def test_tunnel_across_a_ridge_matches_the_reference_solver():
    m = rp.Medium3D.of(FPA)
    ref = reference_heap(
        m.eta,
        m.mu,
        m.mu_t,
        m.kappa,
        m.tan_phi,
        [([(-2, 0), (2, 0)], 1.0)],
        extent=(-5, 5, -3, 3),
        cells=160,  # cells of 1/16, as the march's
        supports=[ACROSS],
    )
    heap = _across(96)
    assert heap.grid.dx == pytest.approx(1 / 16, rel=1e-12)
    t = heap.support_force(0)
    # measured 0.66571 against 0.66436 (2.0e-3 apart; 0.4 % with a box step off before)
    assert t.fz == pytest.approx(ref.support_forces[0][2], rel=5e-3)
    assert t.fx == pytest.approx(ref.support_forces[0][0], abs=1e-3 * t.fz)
    assert t.fy == pytest.approx(ref.support_forces[0][1], abs=1e-3 * t.fz)
    assert heap.base_force().fz + t.fz == pytest.approx(heap.weight, rel=1e-12)


def test_a_tunnel_load_converges_when_its_top_is_not_a_level_of_the_march():
    """The box's top z = 0.25 is not a level of the equal depth steps on either grid; its
    load on cells of 1/8 and 1/16 was 0.6308 and 0.6483 when the box's cells emptied a step
    late (first order); now 0.66483 and 0.66571."""
    coarse, fine = (_across(c).support_force(0).fz for c in (48, 96))
    assert coarse == pytest.approx(fine, rel=3e-3)


@pytest.mark.parametrize("cells", [64, 128])
def test_a_tunnel_under_a_layer_absorbs_eta_over_2c_through_each_side(cells):
    """The exact route for a support whose sides run along the fabric. A weightless layer
    with the fabric n = y everywhere, a uniform pressure 1 on its top over a wide area, and
    a tunnel |x| < a, z < zb across all of it: near y = 0 nothing depends on y, and the
    march in x is the 1D system u_zeta + A u_x = 0 with A the x-flux Jacobian, eigenvalues
    0 and +-c, c = sqrt(eta + kappa mu_t). Above the tunnel s = 1, tau = 0. Below its top
    the tunnel (rigid, absorbing) sends nothing out: the characteristic coming from it is
    zero, the standing one carries no flux, and the one going into it keeps its amplitude.
    Decomposing (1, 0, 0) on the eigenvectors r0 = (mu_t, 0, -eta), r+- = (1, +-c, kappa)
    gives the amplitude alpha = eta / (2 c^2) on each moving family, so each side takes the
    vertical flux c alpha = eta / (2 c) per unit depth: the material beside the tunnel is
    short of exactly zb eta / (2 c) per unit length on each side, at the base."""
    m = rp.Medium3D.of(FPA)
    c = math.sqrt(m.eta + m.kappa * m.mu_t)
    a, zb = 0.3, 0.25

    def step(u):
        return 0.5 * (1.0 + np.tanh(u / 0.3))

    def load(x, y):
        return step(3.5 - np.abs(x)) * step(3.5 - np.abs(y))

    ext = (-6.5, 6.5, -6.5, 6.5)
    free = rp.Heap.layer(FPA, 1.0, ext, load=load, direction=(0.0, 1.0), cells=cells)
    g = free.grid
    lo, hi = (g.xe[np.argmin(np.abs(g.xe - v))] for v in (-a, a))  # its sides on faces
    tunnel = free.with_supports(rp.Support3D((lo, -6.5, 0.0, hi, 6.5, zb)))
    x = g.x[(g.x > hi) & (g.x < 1.0)]  # the cells beside the tunnel (a shadow c zb wide)
    y = np.full_like(x, g.y[np.argmin(np.abs(g.y))])  # the row of cells nearest y = 0
    short = np.sum(free.base_stress(x, y).szz - tunnel.base_stress(x, y).szz) * g.dx
    # measured 1.5e-5 (64 cells) and 4e-6 (128) from exact, the load's far edges; it was
    # 0.0796 and 0.0838 (-18 %, -13 %) when the box's cells emptied a step late
    assert short == pytest.approx(zb * m.eta / (2.0 * c), rel=1e-4)
    # the load is carried whole, by the base and the tunnel together
    b, t = tunnel.base_force(), tunnel.support_force(0)
    assert b.fz + t.fz == pytest.approx(free.base_force().fz, rel=1e-12)
