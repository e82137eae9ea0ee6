"""The public API of this release keeps working (issue 20, item 4).

raypile is about to be reorganised into subpackages; through this release every name in
today's ``rp.__all__`` must still import from ``raypile`` and give the same numbers. This
file freezes both:

* ``FROZEN_ALL``, today's ``rp.__all__`` written out: names may be added, none may vanish;
* ``FROZEN_BASES``: the error and warning classes keep their public bases, so an
  ``except rp.InvalidInputError`` or ``except ValueError`` keeps catching what it caught;
  and the refusals the docstrings show still raise them;
* the results of a few typical calls of every name that computes something, recomputed by
  ``tests/api_calls.py`` and compared with ``tests/data/api_snapshot.json``.

The snapshot is rewritten by hand with ``python tests/make_api_snapshot.py`` (only when a
change is meant to move the numbers; say why in the commit).
"""

from __future__ import annotations

import builtins
import json
import os
import sys
import warnings

import numpy as np
import pytest

import raypile as rp

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import api_calls  # noqa: E402

with open(
    os.path.join(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data", "api_snapshot.json"
    )
) as _f:
    STORED = json.load(_f)

# rp.__all__ of this release, sorted.
FROZEN_ALL = (
    "AccuracyWarning",
    "AngleRangeError",
    "AreaLoad",
    "AxisFocusingError",
    "AxisWarning",
    "AxisymMarch",
    "BCC",
    "Closure",
    "ComparisonProfile",
    "Cone",
    "ConeMarchResult",
    "ConeProfile",
    "ConeStability",
    "ConeStress",
    "ConvergenceError",
    "CoulombBoundsError",
    "CoulombWarning",
    "CraterRepose",
    "D1",
    "D2",
    "D3",
    "FPA",
    "FallbackWarning",
    "FitResult",
    "FitWarning",
    "History",
    "HistoryError",
    "IFE",
    "IllPosedInterfaceError",
    "InadmissibleShapeError",
    "InputTypeError",
    "Interface",
    "InvalidGeometryError",
    "InvalidInputError",
    "LoadResponse",
    "MarchResult",
    "Material",
    "Medium",
    "ModelComparison",
    "NonFiniteInputError",
    "NonlinearHistory",
    "OSL",
    "OutsideMaterialError",
    "Pile",
    "PointLoad",
    "Profile",
    "Quantity",
    "RaypileError",
    "Rays",
    "Reference",
    "Secondary",
    "Stability",
    "Stress",
    "Support",
    "SupportedRangeError",
    "SurfaceLoad",
    "Traction",
    "TunnelLoad",
    "WeightBalanceError",
    "beta_max",
    "closed_form",
    "compare_models",
    "cone_profile",
    "crater_repose",
    "edwards_oakeshott_profile",
    "fit_profile",
    "load_measurements",
    "march",
    "march_axisym",
    "march_cone",
    "normal_profile",
    "psi",
    "reference_data",
    "stability",
    "tilted_repose",
    "trollope_profile",
    "tunnel_load",
    "upsilon",
)

# Public bases (from raypile or builtins) of each error and warning class.
FROZEN_BASES = {
    "AccuracyWarning": ("UserWarning",),
    "AngleRangeError": ("SupportedRangeError", "InvalidInputError", "RaypileError", "ValueError"),
    "AxisFocusingError": (
        "InadmissibleShapeError",
        "InvalidInputError",
        "RaypileError",
        "ValueError",
    ),
    "AxisWarning": ("UserWarning",),
    "ConvergenceError": ("RaypileError", "ValueError", "ArithmeticError"),
    "CoulombBoundsError": ("InvalidInputError", "RaypileError", "ValueError"),
    "CoulombWarning": ("UserWarning",),
    "FallbackWarning": ("UserWarning",),
    "FitWarning": ("UserWarning",),
    "HistoryError": ("InvalidInputError", "RaypileError", "ValueError"),
    "IllPosedInterfaceError": ("HistoryError", "InvalidInputError", "RaypileError", "ValueError"),
    "InadmissibleShapeError": ("InvalidInputError", "RaypileError", "ValueError"),
    "InputTypeError": ("RaypileError", "TypeError"),
    "InvalidGeometryError": ("InvalidInputError", "RaypileError", "ValueError"),
    "InvalidInputError": ("RaypileError", "ValueError"),
    "NonFiniteInputError": ("InvalidInputError", "RaypileError", "ValueError"),
    "OutsideMaterialError": ("InvalidInputError", "RaypileError", "ValueError"),
    "RaypileError": ("Exception",),
    "SupportedRangeError": ("InvalidInputError", "RaypileError", "ValueError"),
    "WeightBalanceError": ("RaypileError", "ValueError", "ArithmeticError"),
}


# The names with no snapshot numbers, checked through FROZEN_BASES and (but for
# WeightBalanceError, which no admissible pile triggers, and AccuracyWarning) a refusal in
# api_calls.REFUSALS: an error class computes nothing, and no cheap documented call makes
# a solver miss the weight tolerance (AccuracyWarning). The other warnings, and
# AxisFocusingError and InadmissibleShapeError, have numbers from the calls that emit or
# raise them.
HIERARCHY_ONLY = (
    "AccuracyWarning",
    "AngleRangeError",
    "ConvergenceError",
    "CoulombBoundsError",
    "HistoryError",
    "IllPosedInterfaceError",
    "InputTypeError",
    "InvalidGeometryError",
    "InvalidInputError",
    "NonFiniteInputError",
    "OutsideMaterialError",
    "RaypileError",
    "SupportedRangeError",
    "WeightBalanceError",
)

# Tolerance of the snapshot. The values come out bit-identical with OPENBLAS_NUM_THREADS=1
# and on the previous numpy and scipy minor versions (2.3, 1.16; measured for every key), so
# rtol = 1e-9 is far above what BLAS thread counts or minor numpy/scipy versions move them,
# and equal to the weight tolerance raypile promises (errors.WEIGHT_TOL): a result that
# moves by more has changed. atol covers values that are zero up to rounding (the 1e-17
# shears of symmetric piles).
RTOL, ATOL = 1e-9, 1e-12


def _builtin_or_public(name):
    return getattr(rp, name) if name in FROZEN_ALL else getattr(builtins, name)


def test_frozen_all_is_sorted_and_unique():
    assert list(FROZEN_ALL) == sorted(set(FROZEN_ALL))


def test_every_frozen_name_is_still_public():
    missing = [name for name in FROZEN_ALL if name not in rp.__all__]
    assert not missing, f"names of this release's rp.__all__ gone from it: {missing}"
    for name in FROZEN_ALL:
        assert getattr(rp, name) is not None
        namespace = {}
        exec(f"from raypile import {name}", namespace)  # the import a user writes
        assert namespace[name] is getattr(rp, name)


@pytest.mark.parametrize("name", sorted(FROZEN_BASES))
def test_error_and_warning_hierarchy(name):
    cls = getattr(rp, name)
    for base in FROZEN_BASES[name]:
        assert issubclass(cls, _builtin_or_public(base)), f"{name} is no longer a {base}"
    if issubclass(cls, Warning):
        assert not issubclass(cls, rp.RaypileError)
    else:
        assert issubclass(cls, rp.RaypileError)
        assert issubclass(cls, (ValueError, TypeError)) or name == "RaypileError"


@pytest.mark.parametrize("name", sorted(api_calls.REFUSALS))
def test_documented_refusal_still_raises(name):
    # the calls are written in raypile 0.2's spelling, which may be deprecated now
    with warnings.catch_warnings(), pytest.raises(getattr(rp, name)):
        warnings.simplefilter("ignore", DeprecationWarning)
        api_calls.REFUSALS[name]()


def test_every_frozen_name_is_checked():
    with_numbers = api_calls.covered_names()
    assert with_numbers <= set(FROZEN_ALL) | set(rp.__all__)
    assert set(HIERARCHY_ONLY) <= set(FROZEN_BASES)
    assert not set(HIERARCHY_ONLY) & with_numbers
    unchecked = set(FROZEN_ALL) - with_numbers - set(HIERARCHY_ONLY)
    assert not unchecked, f"frozen names with no snapshot numbers: {sorted(unchecked)}"
    stored = {api_calls.name_of(key) for section in STORED.values() for key in section}
    assert stored == with_numbers, "regenerate the snapshot: python tests/make_api_snapshot.py"


def _compare(section, name, slow):
    got = api_calls.snapshot(slow=slow, names={name})
    want = {k: v for k, v in STORED[section].items() if api_calls.name_of(k) == name}
    assert set(got) == set(want), (
        f"snapshot keys of {name} changed: new {sorted(set(got) - set(want))}, "
        f"gone {sorted(set(want) - set(got))}"
    )
    for key in sorted(want):
        actual = np.asarray(got[key], dtype=float)
        expected = api_calls.from_json(want[key])
        assert actual.shape == expected.shape, key
        # NaN where raypile gives NaN by design (outside the material, no kink): same places
        np.testing.assert_array_equal(np.isnan(actual), np.isnan(expected), err_msg=key)
        # rtol 1e-9: see RTOL above (far above BLAS threads or numpy/scipy minor versions)
        np.testing.assert_allclose(actual, expected, rtol=RTOL, atol=ATOL, err_msg=key)


@pytest.mark.parametrize("name", sorted(api_calls.covered_names(slow=False)))
def test_snapshot(name):
    _compare("fast", name, slow=False)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(api_calls.covered_names(slow=True)))
def test_snapshot_default_resolution(name):
    """The same calls on their default grids (0.2 to 1.3 s each: marches of 400 to 800 cells)."""
    _compare("slow", name, slow=True)
