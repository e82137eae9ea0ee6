"""Input checks shared by the public entry points."""

from __future__ import annotations

import csv
import numbers

import numpy as np

from .errors import AngleRangeError, InputTypeError, InvalidInputError, NonFiniteInputError


def real_scalar(value, name):
    """Return ``value`` as a finite float or raise with a message naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        if isinstance(value, np.ndarray) and value.ndim == 0:
            value = value.item()
        else:
            raise InputTypeError(
                f"{name} must be a real number, got {type(value).__name__} ({value!r})."
            )
    value = float(value)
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
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputTypeError(f"{name} must be an array of real numbers: {exc}") from None
    if not np.all(np.isfinite(arr)):
        bad = int(np.count_nonzero(~np.isfinite(arr)))
        raise NonFiniteInputError(
            f"{name} contains {bad} NaN or infinite value(s); pass finite coordinates."
        )
    return arr


def choice(value, name, options):
    if value not in options:
        raise InvalidInputError(f"{name} must be one of {sorted(options)!r}, got {value!r}.")
    return value


def two_columns(text, where):
    """Rows of two numbers from CSV text; ``#`` lines and one leading header are skipped.

    Returns an ``(n, 2)`` float array; refuses a malformed row after data has started.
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
    if not rows:
        raise InvalidInputError(f"{where}: no data rows.")
    return np.array(rows, dtype=float)
