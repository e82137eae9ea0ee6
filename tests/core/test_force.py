"""The force types (issue 20): ``Force`` everywhere, and the transitional ``LegacyForce``
(``Pile.base_force``, ``LoadResponse.net_force``, ``MarchResult.force``) and
``LegacyConeForce`` (``Cone.base_force``, ``AxisymMarch.force``), which keep raypile 0.2's
shapes, ``(Fz, Fx)`` and a float, with a DeprecationWarning on every positional or numeric
use that raypile 0.4 changes."""

import copy
import json
import math
import pickle
import warnings

import numpy as np
import pytest

import raypile as rp

FX, FZ = 0.25, 2.0
OLD = (FZ, FX)  # raypile 0.2's order
POSITIONAL = "raypile 0.4 makes the positional order \\(fx, fz\\)"


def _legacy():
    return rp.LegacyForce(fx=FX, fz=FZ)


def _no_warning(call):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return call()


def _warns_here(call, *args, match):
    """``call(*args)``, asserting DeprecationWarnings that match and point at the line of
    this file that made the access (the one-line lambda ``call``)."""
    with pytest.warns(DeprecationWarning, match=match) as caught:
        value = call(*args)
    for w in caught:
        assert (w.filename, w.lineno) == (__file__, call.__code__.co_firstlineno)
    return value


def test_legacy_force_is_a_force_with_the_right_fields():
    f = _legacy()
    assert isinstance(f, rp.Force) and isinstance(f, tuple)
    assert _no_warning(lambda: (f.fx, f.fz)) == (FX, FZ)
    assert f._fields == ("fz", "fx")  # the positional order
    assert f._asdict() == {"fz": FZ, "fx": FX}
    assert f._replace(fx=1.0).fx == 1.0 and f._replace(fx=1.0).fz == FZ
    with pytest.raises(TypeError, match="unexpected field names"):
        f._replace(fy=1.0)
    with pytest.raises(TypeError):
        rp.LegacyForce(FX, FZ)  # keywords only: the positions would be ambiguous


def test_legacy_force_unpacks_in_the_old_order_with_a_warning():
    f = _legacy()

    def unpack():
        fz, fx = f  # the line the warning must point at
        return fz, fx

    with pytest.warns(DeprecationWarning, match=POSITIONAL) as caught:
        assert unpack() == OLD
    assert caught[0].filename == __file__
    assert caught[0].lineno == unpack.__code__.co_firstlineno + 1
    assert "f.fz" in str(caught[0].message) and "f.fx" in str(caught[0].message)


@pytest.mark.parametrize(
    ("access", "want", "match"),
    [
        (lambda f: f[0], FZ, r"f\[0\] .* is now f\.fz"),
        (lambda f: f[1], FX, r"f\[1\] .* is now f\.fx"),
        (lambda f: f[-1], FX, r"f\[-1\] .* is now f\.fx"),
        (lambda f: f[np.int64(0)], FZ, r"f\[0\] .* is now f\.fz"),
        (lambda f: f[:], OLD, "slicing a force"),
        (lambda f: f[::-1], OLD[::-1], "slicing a force"),
        (lambda f: [v for v in f], list(OLD), "unpacking or iterating"),
        (lambda f: tuple(f), OLD, "unpacking or iterating"),
        (lambda f: list(f), list(OLD), "unpacking or iterating"),
        (lambda f: f.index(FX), 1, "position of a value"),
    ],
)
def test_every_positional_access_gives_the_old_order_with_a_warning(access, want, match):
    f = _legacy()
    got = _warns_here(access, f, match=match)
    assert got == want and type(got) is type(want)


def test_numpy_converts_through_iteration_in_the_old_order():
    f = _legacy()
    arr = _warns_here(lambda: np.asarray(f), match=POSITIONAL)
    np.testing.assert_array_equal(arr, OLD)
    arr = _warns_here(lambda: np.array([f, f], dtype=float), match=POSITIONAL)
    np.testing.assert_array_equal(arr, [OLD, OLD])


def test_tuple_level_uses_give_the_old_values_without_python_access():
    f = _legacy()
    assert _no_warning(lambda: f == OLD) and _no_warning(lambda: f != OLD[::-1])
    assert _no_warning(lambda: hash(f)) == hash(OLD)
    assert _no_warning(lambda: len(f)) == 2
    assert _no_warning(lambda: "%g %g" % f) == "2 0.25"  # noqa: UP031  (0.2's printf use)
    assert _no_warning(lambda: FX in f)


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_legacy_force_pickles_and_copies(protocol):
    f = _legacy()
    for back in (
        _no_warning(lambda: pickle.loads(pickle.dumps(f, protocol))),
        _no_warning(lambda: copy.copy(f)),
        _no_warning(lambda: copy.deepcopy(f)),
    ):
        assert type(back) is rp.LegacyForce and (back.fx, back.fz) == (FX, FZ)
        assert back == OLD


def test_legacy_force_repr_names_the_fields_in_the_old_order():
    f = _legacy()
    assert _no_warning(lambda: repr(f)) == "LegacyForce(fz=2.0, fx=0.25)" == str(f)
    assert eval(repr(f), {"LegacyForce": rp.LegacyForce}) == f


def _cone_force():
    return rp.LegacyConeForce(FZ)


def test_cone_force_is_a_float_with_force_fields():
    c = _cone_force()
    assert isinstance(c, float) and not isinstance(c, rp.Force)
    assert _no_warning(lambda: (c.fx, c.fz)) == (0.0, FZ)
    assert type(c.fz) is float
    assert _no_warning(lambda: rp.Force(c.fx, c.fz)) == (0.0, FZ)


@pytest.mark.parametrize(
    ("use", "want"),
    [
        (lambda c: c / 4, FZ / 4),
        (lambda c: 1 / c, 1 / FZ),
        (lambda c: c - 1, FZ - 1),
        (lambda c: 1 - c, 1 - FZ),
        (lambda c: c + 1, FZ + 1),
        (lambda c: 3 * c, 3 * FZ),
        (lambda c: c**2, FZ**2),
        (lambda c: -c, -FZ),
        (lambda c: abs(c), FZ),
        (lambda c: round(c, 3), FZ),
        (lambda c: c == FZ, True),
        (lambda c: c < 1, False),
        (lambda c: float(c), FZ),
        (lambda c: int(c), int(FZ)),
        (lambda c: bool(c), True),
        (lambda c: math.floor(c), math.floor(FZ)),
        (lambda c: np.asarray(c), FZ),  # numpy converts it with float()
    ],
)
def test_cone_force_as_a_number_gives_the_old_value_with_a_warning(use, want):
    c = _cone_force()
    got = _warns_here(use, c, match=r"cone\.base_force\(\)\.fz")
    assert got == want and type(got) is not rp.LegacyConeForce


def test_cone_force_prints_hashes_and_pickles_without_a_warning():
    c = _cone_force()
    shown = _no_warning(lambda: (str(c), f"{c}", f"{c:.3f}", "%.3f" % c))  # noqa: UP031
    assert shown == ("2.0", "2.0", "2.000", "2.000")
    assert _no_warning(lambda: repr(c)) == "LegacyConeForce(fz=2.0)"
    assert _no_warning(lambda: hash(c)) == hash(FZ)
    assert _no_warning(lambda: json.dumps(c)) == "2.0"
    assert _no_warning(lambda: math.isclose(c, FZ))
    for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
        back = _no_warning(lambda p=protocol: pickle.loads(pickle.dumps(c, p)))
        assert type(back) is rp.LegacyConeForce and back.fz == FZ
    assert _no_warning(lambda: copy.deepcopy(c)).fz == FZ


def test_the_bodies_return_them_with_the_numbers_of_their_solvers():
    sand = rp.FPA(rp.Material(30))
    pile = rp.Pile.normal(sand).truncate(0.5)
    f, g = pile.base_force(), pile.solver().base_force()
    assert type(f) is rp.LegacyForce and type(g) is rp.Force
    assert (f.fx, f.fz) == (g.fx, g.fz) and f == (g.fz, g.fx)
    resp = pile.load_response(rp.PointLoad(0.1, 0.2, 1.0))
    net = resp.net_force()
    assert type(net) is rp.LegacyForce and net.fz == pytest.approx(1.0, rel=1e-12)
    cone = rp.Cone.normal(sand)
    c = cone.base_force()
    assert type(c) is rp.LegacyConeForce and c.fz == cone.solver().base_force().fz
    assert c.fx == 0.0
    march, axisym = rp.march(pile, nx=64), rp.march_axisym(cone, nr=50)
    assert type(march.force()) is rp.LegacyForce and type(axisym.force()) is rp.LegacyConeForce
    # both marches conserve the weight exactly (their docstrings' examples)
    assert march.force().fz == pytest.approx(pile.weight, rel=1e-9)
    assert axisym.force().fz == pytest.approx(cone.weight, rel=1e-9)
    # raypile 0.2's spellings: the same numbers, with the warning
    with pytest.warns(DeprecationWarning, match=POSITIONAL):
        fz, fx = pile.base_force()
    assert (fz, fx) == (g.fz, g.fx)
    with pytest.warns(DeprecationWarning, match=POSITIONAL):
        assert resp.net_force()[0] == net.fz
    with pytest.warns(DeprecationWarning, match=r"\.fz"):
        assert cone.base_force() / cone.weight == c.fz / cone.weight
