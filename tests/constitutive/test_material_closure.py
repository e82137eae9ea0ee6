import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from strategies import ANGLES, closures

import raypile as rp


def test_material_derived_quantities():
    sand = rp.Material(30)
    assert_allclose(sand.psi_deg, 30.0, rtol=1e-14)
    assert_allclose(sand.c, math.sqrt(3.0), rtol=1e-14)
    assert_allclose(sand.eta0, 0.6, rtol=1e-14)
    assert_allclose(sand.eta_min, 1 / 3, rtol=1e-14)
    assert_allclose(sand.eta_max, 3.0, rtol=1e-14)


def test_fpa_medium_matches_paper():
    fpa = rp.FPA(rp.Material(30))
    psi = math.radians(30)
    assert_allclose([fpa.eta, fpa.mu], [1.0, -2 * math.tan(math.radians(30))], rtol=1e-14)
    assert_allclose([fpa.c1, fpa.c2], [math.tan(psi), -1 / math.tan(psi)], rtol=1e-14)
    assert_allclose([fpa.R, fpa.T], [-1.0, 2.0], rtol=1e-12)  # ERRATA item 2
    assert_allclose([fpa.A1, fpa.A2], [0.75, 0.25], rtol=1e-12)


@given(closures())
def test_osl_lies_on_ifs_line_and_rays_conserve(cl):
    m = cl.material
    assert_allclose(cl.eta, m.eta0 * (1 - cl.mu * m.tan_phi), rtol=1e-12)
    c1, c2 = cl.c1, cl.c2
    assert c1 > 0 > c2
    assert_allclose([c1 + c2, c1 * c2], [cl.mu, -cl.eta], rtol=1e-12, atol=1e-14)
    assert_allclose(cl.A1 + cl.A2, 1.0, rtol=1e-14)
    assert_allclose(cl.A1 * c1 + cl.A2 * c2, 0.0, atol=1e-14)
    ratio = abs(c2 / c1)
    assert_allclose([cl.R, cl.T], [(1 - ratio) / 2, (1 + ratio) / 2], rtol=1e-12, atol=1e-14)
    # a ray v carries sxx = v^2 szz, which must satisfy the closure sxx = eta szz + mu sxz
    for v in (c1, c2):
        assert_allclose(v * v, cl.eta + cl.mu * v, rtol=1e-12)


@given(ANGLES, st.floats(0, 1))
def test_interface_conserves_weight_and_shear(phi, t):
    sand = rp.Material(phi)
    eta = sand.eta_min + t * (min(sand.eta_max, 3) - sand.eta_min)
    iface = rp.OSL(sand, eta=eta).interface()
    for side, (vi, vr, vt) in {
        "right": (iface.right.v_minus, iface.right.v_plus, iface.left.v_minus),
        "left": (iface.left.v_plus, iface.left.v_minus, iface.right.v_plus),
    }.items():
        r, tr = iface.coefficients(side)
        assert_allclose(r + tr, 1.0, rtol=1e-14)
        assert_allclose(r * vr + tr * vt, vi, rtol=1e-12, atol=1e-14)


def test_principal_axis_medium():
    for psi in (10.0, 30.0, 60.0):
        m = rp.Medium.principal_axis(psi)
        assert_allclose(m.eta, 1.0)
        assert_allclose(math.degrees(math.atan(m.v_plus)), psi, rtol=1e-12)
        assert_allclose(m.v_plus * m.v_minus, -1.0, rtol=1e-12)  # characteristics orthogonal


def test_ife_closure_is_at_yield():
    ife = rp.IFE(rp.Material(30))
    U = np.linspace(-0.5, 0.5, 41)
    assert_allclose(ife.upsilon(U), 1.0, rtol=1e-12)
    h = 1e-6
    assert_allclose(ife.dC(U), (ife.C(U + h) - ife.C(U - h)) / (2 * h), rtol=1e-6, atol=1e-8)
    assert_allclose(ife.C(0.0), rp.Material(30).eta_min, rtol=1e-12)


@pytest.mark.parametrize(
    "call, exc",
    [
        (lambda: rp.Material(95), rp.AngleRangeError),
        (lambda: rp.Material(0), rp.AngleRangeError),
        (lambda: rp.Material(float("nan")), rp.NonFiniteInputError),
        (lambda: rp.Material("30"), rp.InputTypeError),
        (lambda: rp.OSL(rp.Material(30), eta=3.5), rp.CoulombBoundsError),
        (lambda: rp.OSL(rp.Material(30), eta=0.2), rp.CoulombBoundsError),
        (lambda: rp.OSL(rp.Material(30)), rp.InvalidInputError),
        (lambda: rp.OSL(rp.Material(30), eta=1, mu=0), rp.InvalidInputError),
        (lambda: rp.OSL(rp.Material(30), eta=float("inf")), rp.NonFiniteInputError),
        (lambda: rp.FPA(30), rp.InputTypeError),
        (lambda: rp.Medium(-1.0, 0.0), rp.InvalidInputError),
    ],
)
def test_bad_parameters_are_refused(call, exc):
    with pytest.raises(exc) as info:
        call()
    assert isinstance(info.value, rp.RaypileError)
    assert isinstance(info.value, (ValueError, TypeError))
    assert len(str(info.value)) > 20


def test_coulomb_error_message_names_bounds():
    with pytest.raises(ValueError, match="Coulomb bounds"):
        rp.OSL(rp.Material(30), eta=3.5)
