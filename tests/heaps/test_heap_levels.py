"""The depth levels of the heap march (``raypile.march.heap.depth_levels``): equal steps
with the supports' tops and bottoms inserted, so that every step lies wholly inside or
wholly outside each support's height range (a support's cells are then empty for the
whole of every step inside it; see test_heap_independent.py for what a step off did)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from raypile.march.heap import depth_levels

heights = st.floats(0.05, 5.0)
boxes = st.lists(st.tuples(st.floats(0.0, 1.0), st.floats(0.0, 1.0)), max_size=4)


@settings(max_examples=200, deadline=None)
@given(top=heights, steps=st.integers(2, 200), spans=boxes)
def test_every_step_is_inside_or_outside_each_support(top, steps, spans):
    sup = [(0, 0, top * min(a, b), 1, 1, top * max(a, b) + 1e-3) for a, b in spans]
    levels, depths, thick = depth_levels(top, steps, sup)
    assert levels[0] == top and levels[-1] == 0.0
    assert np.all(np.diff(levels) < 0.0)
    assert thick.size == levels.size - 1 == depths.size - 1
    np.testing.assert_allclose(levels[:-1] - levels[1:], thick, rtol=0, atol=1e-12 * top)
    np.testing.assert_allclose(top - levels, depths, rtol=0, atol=1e-12 * top)
    for b in sup:
        for z in (b[2], b[5]):
            # no support's top or bottom strictly inside a step (beyond 1e-9 of a step)
            inside = (levels[1:] < z - 1e-9 * top / steps) & (z + 1e-9 * top / steps < levels[:-1])
            assert not inside.any()
    # steps no level splits keep the equal step exactly
    dz = top / steps
    assert np.sum(thick == dz) >= steps - 2 * 2 * len(sup)


def test_without_supports_the_levels_are_the_equal_steps_bit_for_bit():
    levels, depths, thick = depth_levels(1.7, 37)
    dz = 1.7 / 37
    assert np.array_equal(levels, np.array([1.7 - k * dz for k in range(37)] + [0.0]))
    assert np.array_equal(depths, np.array([k * dz for k in range(38)]))
    assert np.all(thick == dz)


def test_a_support_top_on_a_level_adds_none_and_one_between_splits_a_step():
    _, _, thick = depth_levels(1.0, 4, [(0, 0, 0.0, 1, 1, 0.5)])  # 0.5 is a level
    assert thick.size == 4
    levels, _, thick = depth_levels(1.0, 4, [(0, 0, 0.1, 1, 1, 0.6)])
    np.testing.assert_allclose(levels, [1.0, 0.75, 0.6, 0.5, 0.25, 0.1, 0.0], atol=1e-15)
    np.testing.assert_allclose(thick, [0.25, 0.15, 0.1, 0.25, 0.15, 0.1], atol=1e-15)
