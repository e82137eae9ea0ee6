"""The march says so when the base of a heap under its own weight is in tension.

Cohesionless grains cannot carry tension. With the default cross coupling ``kappa = mu/2 <
0`` the model gathers shear on lines where the fabric turns over (a ridge line, a seam
between pours near an apex: docs/heaps.rst, "Ridge lines and the line of shear"); where
the grid does not resolve such a line, the march's base pressure shows tension that grows
as the cells shrink. The march checks its result and gives an AccuracyWarning naming the
point. Measured (a random campaign of 30 heaps of 1 to 3 point or axis-aligned pours on 96
cells): 1 in tension (-0.10 of the maximum), 7 before the faces around the sources'
vertices took the local Lax-Friedrichs flux (between -0.04 and -0.6).
"""

import warnings

import numpy as np
import pytest

import raypile as rp

FPA = rp.FPA(rp.Material(30))
M = rp.Medium3D.of(FPA)
NO_CROSS = rp.Medium3D(M.eta, M.mu, kappa=0.0, phi_deg=30.0)


def _three_pours(closure, cells=96):
    """A cone, a short ridge along y beside it and a second cone between them: of a random
    campaign of 30 heaps (96 cells) the one left in tension once the faces around the
    sources' vertices took the local Lax-Friedrichs flux (-0.10 of the maximum; 7 of the 30
    were in tension before, from -0.04 to -0.6)."""
    return (
        rp.Heap.cone(closure, 0.61, at=(-0.74, -0.05), cells=cells)
        .pour([(0.21, -0.87), (0.21, -0.22)], 0.77)
        .pour((-0.17, -0.33), 0.82)
    )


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


def test_a_heap_in_tension_is_reported_where_it_is():
    heap = _three_pours(FPA)
    caught = _warnings(heap)
    assert len(caught) == 1
    msg = str(caught[0].message)
    assert "tension" in msg and "kappa=0" in msg
    szz = heap.solver().result.szz
    assert szz.min() < -0.05 * szz.max()  # measured -0.10
    # it names the cell of the minimum
    x, y = (float(v) for v in msg.split("near (x, y) = (")[1].split(")")[0].split(", "))
    g = heap.grid
    j, i = np.unravel_index(np.argmin(szz), szz.shape)
    assert abs(x - g.x[i]) < 1e-3 and abs(y - g.y[j]) < 1e-3
    # the base still carries the weight (the warning is about where, not how much)
    assert heap.base_force().fz == pytest.approx(heap.weight, rel=1e-12)


def test_a_seam_near_an_apex_gathers_shear_as_the_cells_shrink():
    """A cone, then a ridge that buries its flanks: compressive on 96 cells, in tension at
    the cone's apex on 192 (measured -0.17; -0.65 on 256; the reference solver shows it
    too, smeared: docs/heaps.rst)."""
    assert _warnings(_cone_in_a_ridge(FPA, 96)) == []
    caught = _warnings(_cone_in_a_ridge(FPA, 192))
    assert len(caught) == 1 and "(x, y) = (0.3" in str(caught[0].message)


@pytest.mark.parametrize(
    "make",
    [
        lambda: _three_pours(NO_CROSS),  # the same heaps without cross coupling
        lambda: _cone_in_a_ridge(NO_CROSS),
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


# fixed (found by the cross-check campaign against the reference solver): with kappa != 0
# the march went unstable at a source's vertex (a cone's apex, a ridge's end) once the
# field around it was not mirror-symmetric: a grid-scale oscillation in the cells around
# the vertex, growing as the cells shrink into tension. Those cells' faces now take the
# local Lax-Friedrichs flux (HeapDomain.VERTEX_CELLS).
@pytest.mark.slow
def test_fixed_a_cone_with_a_tunnel_beside_its_apex_stays_compressive():
    """Cells of 1/64: min szz / max -0.171 and max 0.844 before (0.599 without the box);
    now 0 and 0.600. The reference solver: smooth, max 0.601."""
    box = rp.Support3D((0.5, -0.25, 0.0, 1.0, 0.25, 0.5))
    heap = rp.Heap.cone(FPA, 1.0, cells=352, extent=(-2.75, 2.75, -2.75, 2.75))
    heap = heap.with_supports(box)
    assert heap.grid.dx == pytest.approx(1 / 64)
    assert _warnings(heap) == []
    szz = heap.solver().result.szz
    assert szz.min() >= -1e-9 * szz.max()
    assert szz.max() < 0.61


@pytest.mark.parametrize("cells", [128, 192])
def test_fixed_a_cone_poured_beside_a_ridge_end_stays_bounded(cells):
    """A ridge along y, then a cone at its end: max 1.26 and 1.77 (min -0.36) on the finer
    cells before; now 0.837 and 0.843, as the reference's 0.833 and 0.841."""
    heap = rp.Heap.stockpile(FPA, [(0, -1.5), (0, 1.5)], 1.0, cells=cells).pour((0.75, 1.5), 0.7)
    assert _warnings(heap) == []
    szz = heap.solver().result.szz
    assert szz.min() >= -1e-9 * szz.max()
    assert szz.max() < 0.86
