"""The ray construction against a direct finite-volume solution of the stress equations."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from numpy.testing import assert_allclose
from shapely.geometry import Polygon
from strategies import carved_piles

import raypile as rp
from raypile.rays import engine

SAND = rp.Material(30)


def _fig11(closure):
    h, t12 = 0.3, np.tan(np.radians(12))
    c = closure.material.c
    return rp.Pile.normal(closure, 1.0).carve(Polygon([(-h * c, 0), (h / t12, 0), (0, h)]))


def _l1(result, pile):
    exact = pile.base_stress(result.x)
    scale = np.sum(np.abs(exact.szz))
    return (
        np.sum(np.abs(result.szz - exact.szz)) / scale,
        np.sum(np.abs(result.sxz - exact.sxz)) / scale,
    )


@pytest.mark.slow
@pytest.mark.parametrize("closure", [rp.FPA(SAND), rp.OSL(SAND, eta=0.7), rp.OSL(SAND, eta=1.5)])
def test_asymmetric_pile_matches_finite_volumes(closure):
    pile = _fig11(closure)
    errs = [_l1(rp.march(pile, nx=n), pile)[0] for n in (400, 1600)]
    # measured 3.1e-5, 3.8e-5, 2.9e-5 for the three closures at 1600 cells: 5x is 1.9e-4
    assert errs[1] < 2e-4
    # converging: x4 refinement, second order away from kinks gives 16; the jump of szz at the
    # centreline converges like dx^(2/3) in L1 (x2.5); the bound 2 is order 1/2. Measured
    # 9.0, 9.5, 8.7 (order 1.6)
    assert errs[0] / errs[1] > 2
    res = rp.march(pile, nx=1600)
    assert_allclose(np.sum(res.szz) * (res.edges[1] - res.edges[0]), pile.weight, rtol=1e-6)


def test_finite_volumes_detect_swapped_reflection_and_transmission(monkeypatch):
    """The check can fail: with R and T swapped the rays disagree with the PDE by ~10%.

    The force-balance invariant catches the swap too (a net base shear of 5% of the weight),
    so a pile with swapped coefficients cannot even be built; the raw engine shows the PDE
    disagreement."""
    pile = _fig11(rp.FPA(SAND))
    res = rp.march(pile, nx=800)
    good = _l1(res, pile)[0]
    original = engine.split
    monkeypatch.setattr(engine, "split", lambda *a: original(*a)[::-1])
    with pytest.raises(rp.WeightBalanceError, match="net shear"):
        pile.carve(pile.polygon)  # rebuilt with the patched coefficients
    szz = engine.RayEngine(pile.fabric).evaluate(res.x)[0]
    exact = pile.base_stress(res.x).szz
    bad = np.sum(np.abs(res.szz - szz)) / np.sum(np.abs(exact))
    # measured good = 8.9e-5, bad = 0.093: the bound 0.01 is 9x below the swap's difference
    # and 10x above the march's bound 1e-3 (110x its error here)
    assert good < 1e-3 and bad > 0.01


@pytest.mark.slow
@settings(max_examples=10)
@given(carved_piles())
def test_random_carved_piles_match_finite_volumes(piles):
    pile, part = piles
    # the grid spans the footprint: a pile much smaller than it is not resolved
    minx, _, maxx, _ = part.polygon.bounds
    assume(part.height > 0.2 * pile.height and part.area > 0.1 * part.height * (maxx - minx))
    coarse = _l1(rp.march(part, nx=400), part)
    fine = _l1(rp.march(part, nx=1200), part)
    # worst measured 2.9e-3 (the default examples; 1.5e-3 over six HYPOTHESIS_PROFILE=dev
    # runs): 5x. The convergence below is what ties the march to the rays.
    assert max(fine) < 1.5e-2
    # the difference is discretisation error: it shrinks with the grid (slowest at the jump
    # of szz under the centreline, where a limited scheme converges like dx^(2/3): x3
    # refinement gives 2.08); the bound 1.6 is order 0.43. Measured at least 2.41 (order 0.8,
    # the default examples; 2.88 over six dev runs)
    assert fine[0] < coarse[0] / 1.6
