"""The 3D heap march against the independent reference solver on heaps nobody had tried.

``tests/heap_reference.py`` is an unsplit central-upwind scheme written without the
production code (its module docstring). Each case below is built twice, as an
``rp.Heap`` and as the reference's pours, on grids with the same cell faces (the march's
``cells=`` counts the shorter side, the reference's the longer one) and box edges on cell
faces (both resolve supports to whole cells). Compared: the base ``szz`` cell by cell,
``L1 = sum |march - ref| / sum |ref|``, and the supports' forces. Both integrate the
weight on the same 4 x 4 sub-columns, so their weights agree to rounding, and each scheme
is conservative: base plus supports carry it to 1e-12.

Measured with cells of 1/16 and 1/32 (L1; the difference halves, as that of two schemes
of order 1 to 2 at the kinks of a heap's field should; the supports' column is the largest
difference of a force component over the support's fz):

=====================  ========  ========  ====================
case                   h = 1/16  h = 1/32  supports, 1/16; 1/32
=====================  ========  ========  ====================
three pours            5.53e-3   2.87e-3
cone on ridge's flank  1.03e-2   5.35e-3
L-shaped path          8.31e-3   4.81e-3
truncated ridge        2.68e-3   1.33e-3
two supports           9.79e-3   5.37e-3   1.3e-2; 5.8e-3
buried box (zmin > 0)  5.32e-3   2.64e-3   6.6e-3; 2.0e-3
tunnel under a cone    7.26e-3   5.80e-3   1.0e-2; 3.7e-3
OSL ridge + cone       3.76e-3   1.92e-3
BCC two cones          5.23e-3   2.06e-3
D3(-0.5) two cones     4.17e-3   2.13e-3
kappa = 0 L path       5.83e-3   2.71e-3
ridge along y, tunnel  7.29e-3   3.48e-3   5.3e-3; 5.2e-4
along it, flat top
=====================  ========  ========  ====================

(Measured with the supports' levels and top loads by area, the grid on the first ridge's
vertex and the Lax-Friedrichs faces around the sources' vertices; before the last, on
1/16: within 10 % of these.)

The tests run at 1/16 and ask for 1.3 times the measured L1 (the grids, the pours and
both schemes are deterministic: the margin is for rounding across platforms and small
changes of either scheme that do not change its order). The tunnel under a cone
converges slowest (order 0.3 then 0.7): its difference sits beside the tunnel's sides
near the axis, where the radial fabric runs along them (a standing family, as for the
tunnel across a ridge), and it is the reference's support load that moves towards the
march's (0.52958, 0.53265, 0.53324 against 0.5349, 0.5346, 0.5345).

Found here and fixed since (tests/heaps/test_heap_tension.py): with ``kappa != 0`` the
cells around a source's vertex (a cone's apex, a ridge's end, the vertex of a bent path)
went unstable once the field around them was not mirror-symmetric (a support on one side,
a pour on one flank): a grid-scale mode grew as the cells shrank. A cone with one box at
``0.5 < x < 1`` had max ``szz`` 0.599, 0.665, 0.844, 1.024 and min -0.17, -0.38 on cells
of 1/32 to 1/80, where the reference stays at 0.594, 0.600, 0.601. Those cells' faces now
take the local Lax-Friedrichs flux, and the cone keeps 0.599 to 0.600 with no tension.
"""

import numpy as np
import pytest
from heap_reference import reference_heap
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import raypile as rp

SAND = rp.Material(30)
FPA = rp.FPA(SAND)
_M = rp.Medium3D.of(FPA)
KAPPA0 = rp.Medium3D(_M.eta, _M.mu, kappa=0.0, phi_deg=30)
RIDGE_Y = ([(0.0, -1.5), (0.0, 1.5)], 1.0)
L_PATH = ([(-1.5, 0.0), (1.0, 0.0), (1.0, 2.0)], 1.0)


def case(closure, pours, extent, *, top=None, supports=(), **kw):
    return dict(closure=closure, pours=pours, extent=extent, top=top, supports=supports, kw=kw)


# extents: the footprints with a margin of 1 (the march refuses stress in its outermost
# cells, and its error estimate marches cells twice as wide), on multiples of 1/4
CASES = {
    "three pours": case(
        FPA, [((0.0, 0.0), 1.0), ((1.25, 0.5), 0.8), ((-0.75, 1.0), 0.6)], (-3, 3.75, -2.75, 3.25)
    ),
    "cone on a ridge's flank": case(
        FPA, [([(-2.0, 0.0), (2.0, 0.0)], 1.0), ((0.5, 1.0), 1.1)], (-4.75, 4.75, -2.75, 4.0)
    ),
    "L-shaped path": case(FPA, [L_PATH], (-4.25, 3.75, -2.75, 4.75)),
    "truncated ridge": case(
        FPA, [([(-1.5, 0.0), (1.5, 0.0)], 1.0)], (-4.25, 4.25, -2.75, 2.75), top=0.6
    ),
    "two supports": case(
        FPA,
        [((0.0, 0.0), 1.0)],
        (-2.75, 2.75, -2.75, 2.75),
        supports=[(-1.0, -0.5, 0.0, -0.5, 0.5, 0.25), (0.5, -0.25, 0.0, 1.0, 0.25, 0.5)],
    ),
    "buried box": case(
        FPA,
        [((0.0, 0.0), 1.0)],
        (-2.75, 2.75, -2.75, 2.75),
        supports=[(-0.25, -0.25, 0.25, 0.25, 0.25, 0.5)],
    ),
    "tunnel under a cone": case(
        FPA,
        [((0.0, 0.0), 1.0)],
        (-2.75, 2.75, -2.75, 2.75),
        supports=[(-2.0, -0.25, 0.0, 2.0, 0.25, 0.25)],
    ),
    "OSL ridge and cone": case(
        rp.OSL(SAND, eta=0.8),
        [([(-1.5, 0.0), (1.0, 0.0)], 1.0), ((1.5, 0.5), 0.9)],
        (-4.25, 4.25, -2.75, 3.25),
    ),
    "BCC two cones": case(
        rp.BCC(SAND), [((0.0, 0.0), 1.0), ((1.25, 0.5), 0.8)], (-2.75, 3.75, -2.75, 3.0)
    ),
    "D3 two cones": case(
        FPA,
        [((0.0, 0.0), 1.0), ((1.25, 0.5), 0.8)],
        (-2.75, 3.75, -2.75, 3.0),
        secondary="D3",
        mu_tilde=-0.5,
    ),
    "kappa = 0 L-shaped path": case(KAPPA0, [L_PATH], (-4.25, 3.75, -2.75, 4.75)),
    "ridge along y, tunnel along it, flat top": case(
        FPA,
        [RIDGE_Y],
        (-2.75, 3.0, -4.25, 4.25),
        top=0.8,
        supports=[(-0.25, -1.0, 0.0, 0.25, 1.0, 0.2)],
    ),
}

# (L1 measured at h = 1/16, largest |support force difference| / support fz at 1/16)
MEASURED = {
    "three pours": (5.53e-3, None),
    "cone on a ridge's flank": (1.03e-2, None),
    "L-shaped path": (8.31e-3, None),
    "truncated ridge": (2.68e-3, None),
    "two supports": (9.79e-3, 1.3e-2),  # the second box's fx: 0.0083 against 0.0099
    "buried box": (5.32e-3, 6.6e-3),
    "tunnel under a cone": (7.26e-3, 1.03e-2),
    "OSL ridge and cone": (3.76e-3, None),
    "BCC two cones": (5.23e-3, None),
    "D3 two cones": (4.17e-3, None),
    "kappa = 0 L-shaped path": (5.83e-3, None),
    "ridge along y, tunnel along it, flat top": (7.29e-3, 5.3e-3),
}
SLOW = {"three pours", "cone on a ridge's flank", "L-shaped path", "OSL ridge and cone"}  # > 2 s


def build(c, h):
    """The march's heap and the reference's result for case ``c`` on cells of side ``h``."""
    x0, x1, y0, y1 = c["extent"]
    short, long_ = sorted((x1 - x0, y1 - y0))
    cells, ref_cells = round(short / h), round(long_ / h)
    (src, height), rest = c["pours"][0], c["pours"][1:]
    make = rp.Heap.cone if np.ndim(src) == 1 else rp.Heap.stockpile
    kw = dict(cells=cells, extent=c["extent"], **c["kw"])
    heap = (
        make(c["closure"], height, at=src, **kw)
        if np.ndim(src) == 1
        else make(c["closure"], src, height, **kw)
    )
    for s, hk in rest:
        heap = heap.pour(s, hk)
    if c["top"] is not None:
        heap = heap.truncate(c["top"])
    heap = heap.with_supports(*(rp.Support3D(b) for b in c["supports"]))
    m = heap.medium
    ref = reference_heap(
        m.eta,
        m.mu,
        m.mu_t,
        m.kappa,
        m.tan_phi,
        c["pours"],
        extent=c["extent"],
        cells=ref_cells,
        top=c["top"],
        supports=c["supports"],
    )
    return heap, ref


def base_cells(heap, ref):
    """The march's base ``szz`` at the reference's cell centres: the same cells (the
    bilinear interpolation returns cell values there), zero off the footprint and under
    the boxes, as the reference's."""
    g = heap.grid
    assert g.x.size == ref.x.size and g.y.size == ref.y.size
    np.testing.assert_allclose(g.x, ref.x, atol=1e-12)
    np.testing.assert_allclose(g.y, ref.y, atol=1e-12)
    X, Y = np.meshgrid(ref.x, ref.y)
    return np.nan_to_num(heap.base_stress(X, Y).szz)


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW else n for n in CASES]
)
def test_the_march_agrees_with_the_reference(name):
    heap, ref = build(CASES[name], 1 / 16)
    l1_measured, force_measured = MEASURED[name]
    s = base_cells(heap, ref)
    l1 = np.sum(np.abs(s - ref.szz)) / np.sum(np.abs(ref.szz))
    assert l1 < 1.3 * l1_measured
    w = heap.weight
    assert w == pytest.approx(ref.weight, rel=1e-12)  # the same sub-columns
    b = heap.base_force()
    loads = [heap.support_force(i) for i in range(len(heap.supports))]
    assert b.fz + sum(f.fz for f in loads) == pytest.approx(w, rel=1e-12)
    assert b.fx + sum(f.fx for f in loads) == pytest.approx(0.0, abs=1e-12 * w)
    assert b.fy + sum(f.fy for f in loads) == pytest.approx(0.0, abs=1e-12 * w)
    for f, r in zip(loads, ref.support_forces):
        diff = max(abs(f.fx - r[0]), abs(f.fy - r[1]), abs(f.fz - r[2]))
        assert diff < 1.3 * force_measured * f.fz


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason=(
        "a cone poured first and a ridge along y over it: the march's and the reference's "
        "base szz differ by L1 1.07e-2 and 7.0e-3 on cells of 1/16 and 1/32, and both grow "
        "with refinement (max 1.73, 2.97 in the march; 0.91, 1.50, 1.74 in the reference on "
        "1/8 to 1/32; min -0.27 in the reference), so neither converges; with kappa = 0 the "
        "march is bounded (0.88, 0.93, 0.97). The ridge line's along-ridge shear (a line "
        "of shear for kappa < 0) runs at depth into the cone's oblique radial fabric: "
        "whether the exact szz is measure-valued there or both schemes fail is not settled"
    ),
)
def test_a_ridge_over_an_earlier_cone_agrees_with_the_reference():
    c = case(FPA, [((0.75, 1.5), 0.7), RIDGE_Y], (-3.25, 3.25, -3.75, 3.75))
    heap, ref = build(c, 1 / 16)
    s = base_cells(heap, ref)
    # what the agreeing cases meet at 1/16, and a bounded peak
    assert np.sum(np.abs(s - ref.szz)) / np.sum(np.abs(ref.szz)) < 1e-2
    assert s.max() == pytest.approx(ref.szz.max(), rel=0.05)


# ------------------------------------------------------------------------ random heaps
EXT = (-4.5, 4.5, -4.5, 4.5)  # holds every drawn heap with a margin of 1.5 or more


@st.composite
def pours(draw):
    """A point or an x- or y-aligned segment, on multiples of 1/8, with its height."""
    c = np.array([draw(st.integers(-4, 4)), draw(st.integers(-4, 4))]) / 8
    height = draw(st.integers(4, 8)) / 8
    kind = draw(st.sampled_from(["point", "x", "y"]))
    if kind == "point":
        return (float(c[0]), float(c[1])), height
    half = draw(st.integers(2, 6)) / 8
    d = np.array([half, 0.0]) if kind == "x" else np.array([0.0, half])
    return [tuple(map(float, c - d)), tuple(map(float, c + d))], height


@st.composite
def boxes(draw):
    """No support, or a box 1/2 by 1/2 on cell faces, on the base or buried 1/4 deep."""
    if not draw(st.booleans()):
        return []
    x0, y0 = draw(st.integers(-4, 2)) / 4, draw(st.integers(-4, 2)) / 4
    z0 = draw(st.sampled_from([0.0, 0.25]))
    return [(x0, y0, z0, x0 + 0.5, y0 + 0.5, z0 + 0.25)]


@pytest.mark.slow
@settings(max_examples=8, deadline=None)
@given(st.lists(pours(), min_size=1, max_size=3), boxes())
def test_random_axis_aligned_heaps_carry_their_loads_as_the_reference(sequence, supports):
    """On cells of 1/8 (72 across), the base's and the support's forces of the march and the
    reference. Without a support both carry the whole weight and no horizontal force, to
    rounding. With one (4 cells wide), measured over 30 random heaps of this kind: the
    base's (fx, fy, fz) differ by at most 1.6e-3, 3.7e-3 and 5.4e-3 of the weight (the
    support's by the same, by the balance); asked: 1e-2, about twice the worst. The
    difference is the two schemes' first-order error at the box's edges (the tunnel
    across a ridge: the reference 1 % low on cells of 1/16)."""
    c = case(FPA, sequence, EXT, supports=supports)
    try:
        heap, ref = build(c, 1 / 8)
    except rp.InvalidInputError as exc:  # the box misses the heap: refused, rightly
        assume("lies outside the heap" not in str(exc))
        raise
    w = heap.weight
    assert w == pytest.approx(ref.weight, rel=1e-12)
    b, rb = heap.base_force(), ref.base_force
    loads = [heap.support_force(i) for i in range(len(supports))]
    assert b.fz + sum(f.fz for f in loads) == pytest.approx(w, rel=1e-12)
    tol = 1e-2 * w if supports else 1e-12 * w
    assert abs(b.fx - rb[0]) < tol and abs(b.fy - rb[1]) < tol and abs(b.fz - rb[2]) < tol
    for f, r in zip(loads, ref.support_forces):
        assert abs(f.fx - r[0]) < tol and abs(f.fy - r[1]) < tol and abs(f.fz - r[2]) < tol
