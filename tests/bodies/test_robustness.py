"""No silent weight loss: faces parallel to a ray family, near-degenerate vertices, extreme
scales and far offsets (issue 12).

Every property either holds to 1e-9 or the shape is refused with a RaypileError; here the
shapes are admissible by construction, so they must be accepted and exact.
"""

import numpy as np
import pytest
import shapely
from hypothesis import example, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from shapely import affinity
from strategies import carved_piles, extreme_piles, with_near_duplicates

import raypile as rp
from raypile.rays.reference import base_szz_by_intersections

RTOL = 1e-9
FPA30 = rp.FPA(rp.Material(30))


def _balanced(pile):
    force = pile.base_force()
    fz, fx = force.fz, force.fx
    assert abs(fz - pile.weight) <= RTOL * pile.weight
    assert abs(fx) <= RTOL * pile.weight


def _midpoints(pile, min_width=1e-6):
    """Middles of the base pieces wider than ``min_width`` of the footprint."""
    b = pile.base_breakpoints()
    w = np.diff(b)
    keep = w > min_width * (b[-1] - b[0])
    return 0.5 * (b[1:] + b[:-1])[keep]


# ------------------------------------------------------------------ the reported cases
@pytest.mark.parametrize(
    "make",
    [
        pytest.param(lambda p: p.crater(0.3, 30), id="crater-walls-at-psi"),
        pytest.param(lambda p: p.crater(0.5, 30), id="deep-crater-walls-at-psi"),
        pytest.param(
            lambda p: p.carve(
                affinity.translate(affinity.scale(p.polygon, 0.4, 0.4, origin=(0, 0)), 0.7)
            ),
            id="small-copy-moved-sideways",
        ),
        pytest.param(
            lambda p: p.carve(
                affinity.translate(affinity.scale(p.polygon, 0.3, 0.3, origin=(0, 0)), -1.1)
            ),
            id="small-copy-moved-left",
        ),
        pytest.param(lambda p: p.one_sided(30), id="one-sided-face-at-psi"),
    ],
)
def test_faces_parallel_to_a_characteristic_carry_the_weight(make):
    pile = make(rp.Pile.normal(FPA30, 1.0))
    _balanced(pile)
    x = _midpoints(pile)[:40]
    # the shapely per-ray reference shares no code with the chord tables
    ref = base_szz_by_intersections(pile, x)
    st_ = pile.base_stress(x)
    assert_allclose(st_.szz, ref, atol=1e-9 * np.max(np.abs(ref)))
    assert np.all(st_.szz >= -1e-12)


def test_the_force_balance_check_has_teeth(monkeypatch):
    """A pile whose engine loses weight cannot be built: break the ray amplitudes on purpose."""
    from raypile.rays.engine import RayEngine

    pile = rp.Pile.normal(FPA30, 1.0).crater(0.3, 30)
    original = RayEngine.amplitude
    monkeypatch.setattr(RayEngine, "amplitude", lambda self, r, k: 0.999 * original(self, r, k))
    with pytest.raises(rp.WeightBalanceError, match="0.999"):
        pile.carve(pile.polygon)


def test_the_interior_tables_check_themselves():
    """A missed breakpoint along an interface is caught, not interpolated across."""
    from raypile.rays.engine import RayEngine

    pile = rp.Pile.normal(FPA30, 1.0).pour(0.9, 0.8)
    engine = RayEngine(pile.fabric)
    engine.local_breakpoints()
    # drop the points where the vertices' forward trees meet the interfaces
    engine.tree_points = np.unique(np.concatenate([a for a, _ in engine.edges]), axis=0)
    with pytest.raises(rp.WeightBalanceError, match="not linear along the boundary"):
        engine.interior_tables()


# ------------------------------------------------------------------ hypothesis properties
@pytest.mark.slow
@settings(max_examples=60)
@given(carved_piles(parallel=True))
def test_random_faces_parallel_to_each_ray_family(piles):
    _, part = piles
    _balanced(part)
    x = _midpoints(part)
    if x.size > 12:
        x = x[np.linspace(0, x.size - 1, 12).astype(int)]
    ref = base_szz_by_intersections(part, x)
    assert_allclose(
        part.base_stress(x).szz,
        ref,
        atol=1e-9 * max(np.max(np.abs(ref)), 1e-300),
        err_msg=f"{part.history.description}: {part.polygon.wkt}",
    )


@pytest.mark.slow
@settings(max_examples=40)
@given(carved_piles(parallel=True), st.integers(0, 2**31))
def test_near_degenerate_vertices_change_nothing(piles, seed):
    parent, part = piles
    dented = parent.carve(with_near_duplicates(part.polygon, seed))
    _balanced(dented)
    x = _midpoints(part, 1e-4)
    a, b = part.base_stress(x), dented.base_stress(x)
    scale = np.max(np.abs(a.szz))
    assert_allclose(b.szz, a.szz, atol=1e-9 * scale)
    assert_allclose(b.sxz, a.sxz, atol=1e-9 * scale)


def _flat_pile_far_away():
    """Found by ``HYPOTHESIS_PROFILE=dev``: a flat pile (0.04 high, 1.23 wide) 1.1e6 away.
    Its coordinates near 1.1e6 are rounded to eps 1.1e6 = 2.5e-10 whatever its height."""
    closure = rp.FPA(rp.Material(39.0))
    poly = shapely.from_wkt(
        "POLYGON ((1.2348971565350515 0, 0 0, 0.0848991795117848 0.0404948313732703, "
        "1.1848902044178335 0.0404948313732703, 1.2348971565350515 0))"
    )
    lam, offset = 1.0, 1111407.4408815464
    far = rp.Pile.normal(closure, lam, offset * lam)
    moved = affinity.affine_transform(poly, [lam, 0.0, 0.0, lam, offset * lam, 0.0])
    return rp.Pile.normal(closure, 1.0).carve(poly), far.carve(moved), lam, offset


@pytest.mark.slow
@settings(max_examples=60)
@given(extreme_piles())
@example(_flat_pile_far_away())
def test_extreme_scales_and_far_offsets(piles):
    unit, far, lam, offset = piles
    _balanced(far)
    x = _midpoints(unit, 1e-4)
    a = unit.base_stress(x)
    b = far.base_stress(lam * x + offset * lam)
    scale = np.max(np.abs(a.szz))
    # Rounding: in the unit pile's lengths the far pile's coordinates lam (x + offset) are
    # rounded to eps (|offset| + |x|) each (the absolute offset's own rounding, whatever the
    # pile's height), and the engine works on lengths up to the pile's size max(width,
    # height) (its own scale); 8 eps covers the handful of roundings (the shift, the scaling,
    # the evaluation points). Where the stress is steep (beside a face parallel to a ray)
    # that moves it by slope x shift. Was size = height, which shrank the offset's rounding
    # for a flat pile (the example above: 1.70e-10 against an allowance of 1.31e-10; now
    # 0.075 of the allowance).
    minx, _, maxx, maxy = unit.polygon.bounds
    size = max(maxx - minx, maxy)
    h = 1e-9 * size
    slope = [
        np.abs(getattr(unit.base_stress(x + h), f) - getattr(unit.base_stress(x - h), f)) / (2 * h)
        for f in ("szz", "sxz", "sxx")
    ]
    shift = 8.0 * np.finfo(float).eps * (abs(offset) + np.abs(x) + size)
    # stresses scale with the length (rho g = 1): the same pile at any size and place
    for f, s in zip(("szz", "sxz", "sxx"), slope):
        assert np.all(np.abs(getattr(b, f) / lam - getattr(a, f)) <= RTOL * scale + s * shift), f


@pytest.mark.slow
@settings(max_examples=30)
@given(carved_piles(parallel=True), st.floats(-12, 12), st.integers(0, 2**31))
def test_interior_stress_scales_exactly(piles, e, seed):
    _, part = piles
    lam = 10.0**e
    hist = part.history
    big = rp.Pile(
        affinity.scale(part.polygon, lam, lam, origin=(0.0, 0.0)),
        rp.History(hist.media, tuple(lam * x for x in hist.interfaces), hist.material),
    )
    _balanced(big)
    rng = np.random.default_rng(seed)
    minx, miny, maxx, maxy = part.polygon.bounds
    pts = rng.uniform((minx, miny), (maxx, maxy), size=(200, 2))
    core = part.polygon.buffer(-1e-3 * part.height)
    pts = pts[shapely.intersects_xy(core, pts[:, 0], pts[:, 1])]
    a = part.stress(pts[:, 0], pts[:, 1])
    b = big.stress(lam * pts[:, 0], lam * pts[:, 1])
    scale = max(np.max(np.abs(a.szz), initial=0.0), 1e-300)
    assert_allclose(b.szz / lam, a.szz, atol=RTOL * scale)
    assert_allclose(b.sxz / lam, a.sxz, atol=RTOL * scale)
