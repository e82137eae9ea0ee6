"""Input checks shared by the public entry points, and the ranges raypile supports.

Inside these ranges every result is computed to the accuracy the README states (the base
carries the weight to 1e-9); outside them raypile refuses with a
:class:`~raypile.SupportedRangeError` rather than return a number it cannot vouch for.
"""

from __future__ import annotations

import csv
import numbers
import warnings

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from .errors import (
    AngleRangeError,
    InputTypeError,
    InvalidGeometryError,
    InvalidInputError,
    NonFiniteInputError,
    SupportedRangeError,
)

#: angles of repose (degrees) for which the ray engine, the profiles and the cones are checked
PHI_MIN, PHI_MAX = 1.0, 89.0
#: pile sizes (largest extent, in the user's length unit) the engine works with
SIZE_MIN, SIZE_MAX = 1e-30, 1e30
#: how far from x = 0 a pile may lie, in units of its own size: beyond it the coordinates
#: themselves no longer resolve the shape to 1e-9 (double precision has 16 digits)
OFFSET_MAX = 1e6


def real_scalar(value, name):
    """Return ``value`` as a finite float or raise with a message naming ``name``."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "fiu":
        value = value.item()
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise InputTypeError(
            f"{name} must be a real number, got {type(value).__name__} ({value!r:.60})."
        )
    try:
        value = float(value)
    except OverflowError:
        raise NonFiniteInputError(
            f"{name} is too large for a float ({len(str(value))} digits)."
        ) from None
    if not np.isfinite(value):
        raise NonFiniteInputError(f"{name} must be finite, got {value!r}.")
    return value


def positive_scalar(value, name):
    value = real_scalar(value, name)
    if value <= 0:
        raise InvalidInputError(f"{name} must be positive, got {value!r}.")
    return value


def angle_deg(value, name, lo, hi, *, lo_open=True, hi_open=True):
    """A finite angle in degrees inside ``(lo, hi)`` (bounds open unless told)."""
    value = real_scalar(value, name)
    bad_lo = value <= lo if lo_open else value < lo
    bad_hi = value >= hi if hi_open else value > hi
    if bad_lo or bad_hi:
        lb = "(" if lo_open else "["
        hb = ")" if hi_open else "]"
        raise AngleRangeError(
            f"{name} = {value!r} degrees is outside {lb}{lo}, {hi}{hb}; "
            "angles are in degrees (did you pass radians?)."
        )
    return value


def real_array(values, name):
    """Return ``values`` as a float ndarray; refuse non-numeric or non-finite entries."""
    if isinstance(values, (str, bytes)) or values is None:
        raise InputTypeError(
            f"{name} must be a number or an array of real numbers, got {type(values).__name__} "
            f"({values!r:.60})."
        )
    try:
        raw = np.asarray(values) if not isinstance(values, np.ndarray) else values
    except (TypeError, ValueError) as exc:  # ragged nested lists and the like
        raise InputTypeError(
            f"{name} must be a number or a regular array of real numbers: {exc}"
        ) from None
    if raw.dtype.kind == "c":
        raise InputTypeError(
            f"{name} must be real; it has complex values (take .real yourself if that is "
            "what you mean)."
        )
    if raw.dtype.kind == "b":
        raise InputTypeError(f"{name} must be real numbers, got booleans.")
    if raw.dtype.kind in "OUSV":
        bad = [v for v in raw.ravel() if isinstance(v, (bool, str, bytes, complex)) or v is None]
        if bad:
            raise InputTypeError(
                f"{name} must be an array of real numbers; it contains {bad[0]!r}."
            )
    try:
        arr = np.asarray(raw, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputTypeError(f"{name} must be an array of real numbers: {exc}") from None
    if not np.all(np.isfinite(arr)):
        bad = int(np.count_nonzero(~np.isfinite(arr)))
        raise NonFiniteInputError(
            f"{name} contains {bad} NaN or infinite value(s); pass finite numbers (drop or "
            "repair the missing points)."
        )
    return arr


def integer(value, name, lo, hi=None):
    """An integer (not a bool, not a float) with ``lo <= value (<= hi)``."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, np.integer)):
        raise InputTypeError(f"{name} must be an integer, got {type(value).__name__} ({value!r}).")
    value = int(value)
    if value < lo or (hi is not None and value > hi):
        rng = f">= {lo}" if hi is None else f"between {lo} and {hi}"
        raise InvalidInputError(f"{name} = {value} must be {rng}.")
    return value


def phi_deg(value, name="phi_deg (angle of repose)"):
    """An angle of repose in degrees inside the supported range ``[PHI_MIN, PHI_MAX]``."""
    value = real_scalar(value, name)
    if not PHI_MIN <= value <= PHI_MAX:
        hint = " (did you pass radians?)" if 0 < value < PHI_MIN else ""
        raise AngleRangeError(
            f"{name} = {value!r} degrees is outside the supported range [{PHI_MIN:g}, "
            f"{PHI_MAX:g}]{hint}; cohesionless materials have angles of repose well inside it."
        )
    return value


def length(value, name):
    """A positive length inside the supported size range."""
    value = positive_scalar(value, name)
    if not SIZE_MIN <= value <= SIZE_MAX:
        raise SupportedRangeError(
            f"{name} = {value:g} is outside the supported range [{SIZE_MIN:g}, {SIZE_MAX:g}]; "
            "rescale the lengths (stresses scale with them)."
        )
    return value


def extent(bounds, what="the pile"):
    """Check a shape's size and offset against the supported ranges; return its size."""
    minx, miny, maxx, maxy = bounds
    size = max(maxx - minx, maxy - miny)
    if not SIZE_MIN <= size <= SIZE_MAX:
        raise SupportedRangeError(
            f"{what} is {size:.3g} across; raypile supports sizes from {SIZE_MIN:g} to "
            f"{SIZE_MAX:g} (in any length unit). Rescale the lengths (stresses scale with them)."
        )
    offset = max(abs(minx), abs(maxx))
    if offset > OFFSET_MAX * size:
        raise SupportedRangeError(
            f"{what} lies at |x| = {offset:.3g}, {offset / size:.3g} times its size "
            f"{size:.3g}; raypile supports offsets up to {OFFSET_MAX:g} times the size, beyond "
            "which double precision cannot resolve the shape. Move the origin near the pile."
        )
    return size


def choice(value, name, options):
    try:
        ok = value in options
    except TypeError:  # unhashable (an array passed in the wrong place)
        ok = False
    if not ok:
        raise InvalidInputError(f"{name} must be one of {sorted(options)!r}, got {value!r:.60}.")
    return value


def method_name(method, options, renamed=None):
    """``method`` checked against ``options`` (a set of names); a name of raypile 0.2 in
    ``renamed`` (old -> new) is mapped to the new one with a ``DeprecationWarning``."""
    renamed = renamed or {}
    if isinstance(method, str) and method in renamed:
        new = renamed[method]
        warnings.warn(
            f"method={method!r} is now method={new!r} (one method vocabulary across raypile: "
            "'auto', 'rays', 'march', 'rsf', 'closed').",
            DeprecationWarning,
            stacklevel=3,
        )
        return new
    return choice(method, "method", options)


def two_columns(text, where, exact=False):
    """Rows of two numbers from CSV text; ``#`` lines and one leading header are skipped.

    Returns an ``(n, 2)`` float array; refuses a malformed row after data has started, and
    with ``exact`` a row with more than two non-empty columns.
    """
    rows = []
    for k, row in enumerate(csv.reader(text.splitlines()), 1):
        if not row or row[0].strip().startswith("#"):
            continue
        try:
            rows.append((float(row[0]), float(row[1])))
        except (ValueError, IndexError):
            if rows:
                raise InvalidInputError(
                    f"{where}, line {k}: expected two numbers, got {row!r}."
                ) from None
            continue
        if exact and len([c for c in row if c.strip()]) > 2:
            raise InvalidInputError(
                f"{where}, line {k}: expected two columns, got {len(row)} ({str(row):.60}); "
                "remove the extra columns."
            )
    if not rows:
        raise InvalidInputError(f"{where}: no data rows.")
    return np.array(rows, dtype=float)


def polygon(geom, what="polygon"):
    """A valid, non-empty, 2D shapely Polygon or MultiPolygon with finite coordinates."""
    if not isinstance(geom, BaseGeometry):
        raise InputTypeError(
            f"{what} must be a shapely Polygon or MultiPolygon, got {type(geom).__name__}"
            + (" (read WKT text with shapely.from_wkt)" if isinstance(geom, str) else "")
            + "."
        )
    if not isinstance(geom, (Polygon, MultiPolygon)):
        raise InputTypeError(
            f"{what} must be a Polygon or MultiPolygon, got a {geom.geom_type}; "
            "a pile is a region of material."
        )
    if geom.is_empty:
        raise InvalidGeometryError(f"{what} is empty: there is no material.")
    if shapely.has_z(geom):
        raise InvalidGeometryError(
            f"{what} has z coordinates (a 3D polygon); raypile works in the (x, y) plane of "
            "a cross-section. Drop them with shapely.force_2d if that is what you mean."
        )
    coords = shapely.get_coordinates(geom)
    if not np.all(np.isfinite(coords)):
        raise InvalidGeometryError(f"{what} has NaN or infinite coordinates.")
    if np.max(np.abs(coords)) > SIZE_MAX * OFFSET_MAX:
        raise SupportedRangeError(
            f"{what} has coordinates up to {np.max(np.abs(coords)):.3g}; raypile supports "
            f"pile sizes up to {SIZE_MAX:g} within {OFFSET_MAX:g} sizes of x = 0. Rescale "
            "the lengths."
        )
    if not shapely.is_valid(geom):
        raise InvalidGeometryError(
            f"{what} is not a valid polygon: {shapely.is_valid_reason(geom)}. "
            "Repair it explicitly (e.g. shapely.make_valid) if that is what you mean."
        )
    if geom.area == 0.0:
        raise InvalidGeometryError(f"{what} has zero area: there is no material.")
    return geom
