"""raypile 0.2's spellings keep working through this release, with a DeprecationWarning
that names the new one, and give the same numbers as the new spellings."""

import math

import numpy as np
import pytest

import raypile as rp

SAND = rp.Material(30)
FPA = rp.FPA(SAND)


def test_angles_in_radians_carry_the_rad_suffix():
    assert SAND.phi_rad == math.radians(30) and SAND.psi_deg == pytest.approx(30.0)
    with pytest.warns(DeprecationWarning, match="phi_rad"):
        assert SAND.phi == SAND.phi_rad
    with pytest.warns(DeprecationWarning, match="psi_rad"):
        assert SAND.psi == SAND.psi_rad == pytest.approx(math.pi / 6)


@pytest.mark.parametrize(
    ("call", "old", "new"),
    [
        (lambda m: rp.beta_max(30, method=m), "engine", "rays"),
        (lambda m: rp.normal_profile(FPA, [0.0, 0.5], method=m).szz, "ode", "rsf"),
    ],
)
def test_one_method_vocabulary(call, old, new):
    with pytest.warns(DeprecationWarning, match=f"method='{old}' is now method='{new}'"):
        was = call(old)
    np.testing.assert_array_equal(was, call(new))


def test_cone_normal_takes_the_arguments_of_pile_normal():
    new = rp.Cone.normal(FPA, 2.0, secondary="D2")
    for old_call in (
        lambda: rp.Cone.normal(FPA, "D2", 2.0),
        lambda: rp.Cone.normal(FPA, "D2", height=2.0),
        lambda: rp.Cone.normal(FPA, rp.D2(), 2.0),
    ):
        with pytest.warns(DeprecationWarning, match="in the order of Pile.normal"):
            old = old_call()
        assert old.weight == new.weight and repr(old.secondary) == repr(new.secondary)
    assert rp.Cone.normal(FPA).parent_height == 1.0
    with pytest.raises(rp.InputTypeError, match="height twice"):
        rp.Cone.normal(FPA, 2.0, height=2.0)


def test_geometry_arguments_are_named_alike():
    cone, pile = rp.Cone.normal(FPA), rp.Pile.normal(FPA)
    with pytest.warns(DeprecationWarning, match="truncate"):
        old = cone.truncate(h=0.5)
    assert old.weight == cone.truncate(top=0.5).weight == cone.truncate(0.5).weight
    assert pile.truncate(top=0.5).weight == pile.truncate(0.5).weight
    with pytest.warns(DeprecationWarning, match="wall_deg"):
        old = pile.crater(0.3, inner_deg=20)
    assert old.weight == pile.crater(0.3, wall_deg=20).weight == pile.crater(0.3, 20).weight
    assert cone.crater(0.3, wall_deg=20).weight == cone.crater(0.3, 20).weight


@pytest.mark.parametrize(
    ("old", "name"), [("profile", "normal_profile"), ("errors", "RaypileError")]
)
def test_old_module_paths_still_import(old, name, monkeypatch):
    import importlib
    import sys

    # as on a first import: no earlier test's import of the old path is remembered
    # (vars, not hasattr: asking the package for an old name imports it)
    if old in vars(rp):
        monkeypatch.delattr(rp, old)
    monkeypatch.delitem(sys.modules, f"raypile.{old}", raising=False)
    with pytest.warns(DeprecationWarning, match=f"raypile.{old} moved to"):
        module = importlib.import_module(f"raypile.{old}")
    assert getattr(module, name) is getattr(rp, name)


def test_old_paths_keep_the_package_names_and_export_every_name():
    import importlib
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        from raypile.stability import Stability  # noqa: F401

        assert callable(rp.stability)  # not rebound to the old module
        strips = importlib.import_module("raypile.strips")
        assert {"rings_of", "Chord", "ExitTable"} <= set(strips.__all__)
        conepile = importlib.import_module("raypile.conepile")
        assert {"ConeStress", "crater_repose", "RSF_WEIGHT_RTOL"} <= set(dir(conepile)) | {
            "RSF_WEIGHT_RTOL"
        }
        assert conepile.RSF_WEIGHT_RTOL == 1e-6
    from raypile.fabric import AREA_RTOL, fill_pinholes  # noqa: F401
    from raypile.fit import X_MAX  # noqa: F401
    from raypile.march import MARCH_WEIGHT_RTOL  # noqa: F401


def test_old_and_new_keyword_together_are_refused():
    with pytest.raises(rp.InputTypeError, match="top only"):
        rp.Cone.normal(FPA).truncate(0.5, h=0.6)
    with pytest.raises(rp.InputTypeError, match="wall_deg only"):
        rp.Pile.normal(FPA).crater(0.3, 20, inner_deg=25)
