"""The march says so when the base of a heap under its own weight is in tension.

Cohesionless grains cannot carry tension. With the default cross coupling ``kappa = mu/2 <
0`` the model gathers shear on lines where the fabric turns over (a ridge line, a seam
between pours near an apex: docs/heaps.rst, "Ridge lines and the line of shear"); where
the grid does not resolve such a line, the march's base pressure shows tension that grows
as the cells shrink. The march checks its result and gives an AccuracyWarning naming the
point. Measured (a random campaign of 30 heaps of 1 to 3 point or axis-aligned pours on 96
cells): 7 in tension, between -0.04 and -0.6 of the maximum.
"""

import warnings

import numpy as np
import pytest

import raypile as rp

FPA = rp.FPA(rp.Material(30))
M = rp.Medium3D.of(FPA)
NO_CROSS = rp.Medium3D(M.eta, M.mu, kappa=0.0, phi_deg=30.0)


def _cone_in_a_ridge(closure, cells=64):
    """A cone poured first, then a ridge beside its apex that buries the cone's flanks."""
    return rp.Heap.cone(closure, 1.0, at=(0.37, 0.61), cells=cells).pour(
        [(-2, 0.05), (2, 0.05)], 1.0
    )


def _warnings(heap):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        heap.base_force()
    return [w for w in caught if issubclass(w.category, rp.AccuracyWarning)]


@pytest.mark.parametrize("cells", [64, 96])
def test_a_seam_near_an_apex_in_tension_is_reported_where_it_is(cells):
    heap = _cone_in_a_ridge(FPA, cells)
    caught = _warnings(heap)
    assert len(caught) == 1
    msg = str(caught[0].message)
    assert "tension" in msg and "kappa=0" in msg
    szz = heap.solver().result.szz
    assert szz.min() < -0.1 * szz.max()  # measured -0.99 on 96 cells, -0.67 on 128
    # it names the cell of the minimum, at the cone's apex
    x, y = (float(v) for v in msg.split("near (x, y) = (")[1].split(")")[0].split(", "))
    assert np.hypot(x - 0.37, y - 0.61) < 3 * heap.grid.dx
    # the base still carries the weight (the warning is about where, not how much)
    assert heap.base_force().fz == pytest.approx(heap.weight, rel=1e-12)


@pytest.mark.parametrize(
    "make",
    [
        lambda: _cone_in_a_ridge(NO_CROSS),  # the same heap without cross coupling
        lambda: rp.Heap.cone(FPA, 1.0, cells=64),
        lambda: rp.Heap.stockpile(FPA, [(-2, 0), (2, 0)], 1.0, cells=64),
        lambda: rp.Heap.stockpile(FPA, [(-2, 0), (2, 0)], 1.0, cells=64).with_supports(
            rp.Support3D((-3, -0.2, 0.0, 3, 0.2, 0.25))
        ),
        lambda: rp.Heap.cone(FPA, 1.0, cells=64).truncate(0.6),
        lambda: rp.Heap.stockpile(FPA, [(-1, -1), (1, 0.2)], 1.0, cells=64),  # turned frame
    ],
)
def test_compressive_heaps_give_no_warning(make):
    heap = make()
    assert _warnings(heap) == []
    szz = heap.solver().result.szz
    assert szz.min() >= -1e-3 * szz.max()


def test_a_loaded_layer_is_not_checked():
    """A BCC layer's response to a load has tension inside its ring: the model's, not the
    march's (test_heap_independent.py checks it against Poisson's formula)."""
    bcc = rp.BCC(rp.Material(30))
    heap = rp.Heap.layer(
        bcc, 1.0, (-2, 2, -2, 2), load=lambda x, y: np.exp(-(x * x + y * y) / 0.0625), cells=48
    )
    assert _warnings(heap) == []
    assert heap.solver().result.szz.min() < -0.05


def test_an_oblique_ridge_warns_once():
    """A kidney pile gets the warning about its oblique ridge line, not a second one."""
    heap = rp.Heap.stockpile(FPA, rp.arc((0, 0), 3.0, -60, 60), 1.0, cells=64)
    caught = _warnings(heap)
    assert len(caught) == 1 and "ridge line" in str(caught[0].message)
