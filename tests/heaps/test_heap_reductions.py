"""The 3D march of a heap against its exact reductions (issue 21, item 2).

* a ridge's middle section is the 2D pile of the same closure (``Pile.normal``, the exact
  rays);
* a point pour is the cone (``Cone.normal``, the RSF ODE to ~1e-9) with the secondary
  closure D1 when ``mu_t = mu``, and D3(mu~) when ``mu_t = mu~``;
* the ridge's interior (``Heap.stress``) is the 2D pile's interior (``Pile.stress``);
* the weight is the heap's volume, and the base carries it;
* the march converges at the order it claims (1.5 in L1 for the ridge, whose ridge line
  and foot are kinks of the field; about 2 for the cone).

L1 below is ``int |a - b| / int |b|`` along the section (ridge) or, for the cone,
``int |a - b| r dr / int |b| r dr`` along three azimuths (the plan's area measure).
"""

import math

import numpy as np
import pytest

import raypile as rp

FPA = rp.FPA(rp.Material(30))
R = 1.0 / math.tan(math.radians(30))  # the foot of a pile of height 1


def ridge_l1(cells):
    heap = rp.Heap.stockpile(FPA, path=[(-2, 0), (2, 0)], height=1.0, cells=cells)
    y = np.linspace(-R, R, 2001) * (1 - 1e-12)  # the feet themselves are not inside
    exact = rp.Pile.normal(FPA, 1.0).base_stress(y)
    b = heap.base_stress(np.zeros_like(y), y)
    l1 = np.trapezoid(np.abs(b.szz - exact.szz), y) / np.trapezoid(exact.szz, y)
    # the section's shear is the 2D pile's: syz here, sxz there
    l1s = np.trapezoid(np.abs(b.syz - exact.sxz), y) / np.trapezoid(np.abs(exact.sxz), y)
    return l1, l1s, b, exact, y


def cone_l1(cells, secondary="D1", mu_tilde=None):
    heap = rp.Heap.cone(FPA, height=1.0, secondary=secondary, mu_tilde=mu_tilde, cells=cells)
    cone = rp.Cone.normal(FPA, secondary=secondary if mu_tilde is None else rp.D3(mu_tilde))
    r = np.linspace(0.0, R * (1 - 1e-12), 1001)
    exact = cone.base_stress(r).szz
    out = []
    for a in (0.0, 0.4, math.pi / 4):
        s = heap.base_stress(r * math.cos(a), r * math.sin(a)).szz
        out.append(np.trapezoid(np.abs(s - exact) * r, r) / np.trapezoid(exact * r, r))
    return max(out), heap


@pytest.mark.slow
def test_ridge_middle_section_is_the_2d_pile():
    # measured 6.7e-4 (szz) at the default 256 cells across the section
    l1, l1s, b, exact, y = ridge_l1(256)
    assert l1 < 1e-3
    assert l1s < 3e-3  # measured 1.3e-3: the shear's kink at the ridge line is sharper
    # the dip under the ridge line is there, as in the 2D pile
    assert b.szz[1000] < b.szz[1300]


def test_ridge_interior_is_the_2d_piles_interior():
    """``Heap.stress`` inside the ridge's middle section is the 2D pile's interior field
    (``Pile.stress``, rays): szz, the section's shear (syz here, sxz there) and its
    horizontal stress (syy here, sxx there); the shear along the ridge is zero. Measured
    L1 (szz, shear, horizontal) at z = 0.3 and 0.6: 8.4e-3, 1.6e-2, 4.9e-3 and 1.9e-2,
    3.7e-2, 1.1e-2 on 64 cells; 3.2e-3, 6.2e-3, 1.7e-3 and 6.8e-3, 1.3e-2, 3.9e-3 on 128
    (order 1.4 to 1.5, as the base)."""
    pile = rp.Pile.normal(FPA, 1.0)
    errs = {}
    for cells in (64, 128):
        heap = rp.Heap.stockpile(FPA, path=[(-2, 0), (2, 0)], height=1.0, cells=cells)
        for z in (0.3, 0.6):
            y = np.linspace(-(1 - z) * R + 0.02, (1 - z) * R - 0.02, 200)
            st = heap.stress(0 * y, y, z + 0 * y)
            ex = pile.stress(y, z + 0 * y)

            errs[cells, z] = tuple(
                np.trapezoid(np.abs(a - b), y) / np.trapezoid(np.abs(b), y)
                for a, b in ((st.szz, ex.szz), (st.syz, ex.sxz), (st.syy, ex.sxx))
            )
            assert np.all(st.sxz == 0.0)
    for z in (0.3, 0.6):
        assert max(errs[128, z]) < 2e-2
        # it converges, at better than first order
        assert all(c / f > 2.2 for c, f in zip(errs[64, z], errs[128, z]))


def test_the_interior_field_at_the_base_is_the_base_field():
    heap = rp.Heap.cone(FPA, height=1.0, cells=48).pour((1.1, 0.3), height=0.7)
    x, y = np.meshgrid(np.linspace(-1.5, 2.5, 9), np.linspace(-1.5, 1.5, 7))
    a, b = heap.stress(x, y, np.zeros_like(x)), heap.base_stress(x, y)
    for name in ("szz", "sxz", "syz", "sxx", "syy", "sxy"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("secondary, mu_tilde", [("D1", None), ("D3", -0.5)])
def test_point_pour_is_the_cone(secondary, mu_tilde):
    # measured 2.4e-4 (D1) and 2.6e-4 (D3) at the default resolution (1.8e-4 and 2.3e-4
    # before the faces around the apex took the local Lax-Friedrichs flux)
    l1, heap = cone_l1(256, secondary, mu_tilde)
    assert l1 < 1e-3
    assert heap.medium.mu_t == (FPA.mu if mu_tilde is None else mu_tilde)


def test_convergence_at_the_stated_order():
    # L1 falls like dx^1.5 for the ridge (measured 8.0e-3, 2.9e-3 on 48, 96 cells: order
    # 1.47) and like dx^2 for the cone (4.7e-3, 1.3e-3: order 1.9); asked: 1.3 and 1.6
    r48, r96 = ridge_l1(48)[0], ridge_l1(96)[0]
    c48, c96 = cone_l1(48)[0], cone_l1(96)[0]
    assert math.log2(r48 / r96) > 1.3
    assert math.log2(c48 / c96) > 1.6


def test_error_estimate_bounds_the_error():
    # twice the difference from the march on cells twice as wide: an upper bound where
    # the march converges faster than dx^0.6 (here about 4 times the actual L1 error)
    l1, _, b, exact, y = ridge_l1(64)
    est = np.trapezoid(b.error, y) / np.trapezoid(exact.szz, y)
    assert l1 < est < 10 * l1


@pytest.mark.parametrize("cells", [48, 128])
def test_weight_is_the_volume_and_the_base_carries_it(cells):
    cone = rp.Heap.cone(FPA, height=1.0, cells=cells)
    # pi R^2 H / 3; the sub-sampled quadrature of the surface errs by 4e-8 (128 cells)
    # and 7e-7 (48 cells), from the cells cut by the foot and the apex
    assert cone.weight == pytest.approx(math.pi * R * R / 3, rel=5e-6)
    f = cone.base_force()
    assert f.fz == pytest.approx(cone.weight, rel=1e-12)
    assert abs(f.fx) < 1e-12 * cone.weight and abs(f.fy) < 1e-12 * cone.weight
    ridge = rp.Heap.stockpile(FPA, path=[(-2, 0), (2, 0)], height=1.0, cells=cells)
    # a prism of section R H over the length 4, and the two half cones of the ends
    assert ridge.weight == pytest.approx(4 * R + math.pi * R * R / 3, rel=5e-6)
    assert ridge.base_force().fz == pytest.approx(ridge.weight, rel=1e-12)


def test_off_footprint_is_nan_and_the_foot_carries_nothing():
    heap = rp.Heap.cone(FPA, height=1.0, at=(1.0, 0.5), cells=48)
    b = heap.base_stress([1.0, 1.0 + 1.01 * R, 1.0 + 0.999 * R], [0.5, 0.5, 0.5])
    assert np.isfinite(b.szz[0]) and np.isnan(b.szz[1])
    assert abs(b.szz[2]) < 0.05 * b.szz[0]  # a cell (0.075) from the foot: smeared over it
