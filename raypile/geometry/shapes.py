"""Polygons carved out of a normal pile (paper Sec. 4, Figs. 9-12, and beyond).

Every function takes the parent's apex ``(a, H)`` and ``c = cot(phi)`` and returns a shapely
polygon lying inside the parent triangle. :class:`~raypile.Pile` wraps them as methods
(``pile.truncate(...)`` etc.), which also check that the result can stand.
"""

from __future__ import annotations

import math

from shapely.geometry import Polygon, box

from ..core.errors import InputTypeError, InvalidInputError, SupportedRangeError
from ..core.validation import OFFSET_MAX, angle_deg, length, positive_scalar, real_scalar

__all__ = [
    "parent_triangle",
    "truncated",
    "flattened",
    "one_sided",
    "asymmetric",
    "crater",
    "terraced",
]


def parent_of(a, H, c):
    """Check the parent's apex ``(a, H)`` and ``c = cot(phi)`` against the supported ranges."""
    a = real_scalar(a, "apex_x")
    H = length(H, "height")
    c = positive_scalar(c, "c (cot of the repose angle)")
    width = 2.0 * c * H
    if abs(a) > OFFSET_MAX * width:
        raise SupportedRangeError(
            f"apex_x = {a:.6g} is {abs(a) / width:.3g} times the pile's width {width:.3g}; "
            f"raypile supports offsets up to {OFFSET_MAX:g} times the size, beyond which "
            "double precision cannot resolve the pile. Measure x from nearer the pile."
        )
    return a, H, c


def parent_triangle(a, H, c):
    """The normal pile with apex ``(a, H)`` and flanks ``|x - a| = c (H - y)``."""
    a, H, c = parent_of(a, H, c)
    return Polygon([(a - c * H, 0.0), (a + c * H, 0.0), (a, H)])


def truncated(a, H, c, top):
    """Fig. 12: the normal pile with everything above ``y = top`` removed."""
    a, H, c = parent_of(a, H, c)
    top = positive_scalar(top, "top")
    if top >= H:
        raise InvalidInputError(f"top = {top:g} must be below the apex height {H:g}.")
    return parent_triangle(a, H, c).intersection(box(a - 2 * c * H, 0.0, a + 2 * c * H, top))


def flattened(a, H, c, alpha_deg):
    """Fig. 9a: the symmetric pile of slope ``alpha`` on the same base (top removed)."""
    a, H, c = parent_of(a, H, c)
    phi = math.degrees(math.atan(1.0 / c)) + 1e-9  # the repose angle itself is allowed
    alpha = angle_deg(alpha_deg, "alpha_deg", 0.0, phi, hi_open=False)
    h = c * H * math.tan(math.radians(alpha))
    return Polygon([(a - c * H, 0.0), (a + c * H, 0.0), (a, min(h, H))])


def one_sided(a, H, c, beta_deg, side="left", foot=0.0):
    """Fig. 10a: material only from one half; the new face has slope ``beta``.

    The kept flank is the parent's own; the new face runs from the base at ``a - foot``
    (left half; ``foot >= 0`` moves it away from the centreline) up to that flank.
    """
    a, H, c = parent_of(a, H, c)
    if side not in ("left", "right"):
        raise InvalidInputError(f"side must be 'left' or 'right', got {side!r}.")
    beta = math.radians(angle_deg(beta_deg, "beta_deg", 0.0, 90.0))
    foot = real_scalar(foot, "foot")
    if foot < 0 or foot >= c * H * (1.0 - 1e-9):
        raise InvalidInputError(
            f"foot = {foot:g} must lie in [0, {c * H:g}) and leave more than a sliver of the "
            "half pile."
        )
    tp, tb = 1.0 / c, math.tan(beta)
    # flank y = (x - (a - cH)) tan(phi); face y = ((a - foot) - x) tan(beta)
    width = c * H - foot
    xa = (a - c * H) + width * tb / (tp + tb)
    ya = (xa - (a - c * H)) * tp
    poly = Polygon([(a - c * H, 0.0), (a - foot, 0.0), (xa, ya)])
    if side == "right":
        from shapely.affinity import scale

        poly = scale(poly, -1.0, 1.0, origin=(a, 0.0))
    return poly


def asymmetric(a, H, c, alpha_left_deg, alpha_right_deg):
    """Fig. 11: both halves kept, apex on the centreline, flanks at two slopes.

    The apex is as high as both flanks allow inside the parent.
    """
    a, H, c = parent_of(a, H, c)
    phi = math.degrees(math.atan(1.0 / c)) + 1e-9  # the repose angle itself is allowed
    al = math.radians(angle_deg(alpha_left_deg, "alpha_left_deg", 0.0, phi, hi_open=False))
    ar = math.radians(angle_deg(alpha_right_deg, "alpha_right_deg", 0.0, phi, hi_open=False))
    h = H * min(1.0, c * math.tan(al), c * math.tan(ar))
    return Polygon([(a - h / math.tan(al), 0.0), (a + h / math.tan(ar), 0.0), (a, h)])


def crater(a, H, c, depth, inner_deg):
    """A volcano crater: a V-shaped hole under the apex, walls at ``inner_deg``."""
    a, H, c = parent_of(a, H, c)
    depth = positive_scalar(depth, "depth")
    theta = math.radians(angle_deg(inner_deg, "inner_deg", 0.0, 90.0))
    yb = H - depth
    # the V reaches above the apex and beyond the flanks whatever its angle
    top = max(H, yb) + H
    X = max((top - yb) / math.tan(theta), 2.0 * c * H)
    top = yb + X * math.tan(theta)
    v = Polygon([(a, yb), (a + X, top), (a - X, top)])
    return parent_triangle(a, H, c).difference(v)


def terraced(a, H, c, levels, bench):
    """A terraced stockpile: benches of width ``bench`` at heights ``levels`` on both flanks.

    Below the first level the flanks are the parent's; each bench sets the face above it
    back by ``bench`` (faces parallel to the parent flanks, benches horizontal).
    """
    a, H, c = parent_of(a, H, c)
    bench = positive_scalar(bench, "bench")
    if isinstance(levels, (str, bytes, dict, set)) or not hasattr(levels, "__iter__"):
        raise InputTypeError(f"levels must be a sequence of heights, got {levels!r}.")
    ys = sorted(real_scalar(y, "level") for y in levels)
    if not ys or ys[0] <= 0 or ys[-1] >= H:
        raise InvalidInputError(
            f"terrace levels {ys} must be non-empty and lie strictly between 0 and {H:g}."
        )
    if len(set(ys)) != len(ys):
        raise InvalidInputError(f"terrace levels {ys} repeat a level; give each once.")
    pts = [(a + c * H, 0.0)]
    for k, y in enumerate(ys):
        x = a + c * (H - y) - k * bench
        if x - bench <= a:
            where = f"only {x - a:.4g} from" if x > a else "already past"
            raise InvalidInputError(
                f"bench = {bench:g} is too wide: at level {y:g} the face is {where} the "
                "centreline, so the bench would cut through the whole pile. Use narrower "
                "benches or fewer, lower levels."
            )
        pts += [(x, y), (x - bench, y)]
    k = len(ys)
    y_top = H - k * bench / c
    if y_top <= pts[-1][1]:
        raise InvalidInputError("the benches are too wide: nothing is left above the last one.")
    right = pts + [(a, y_top)]
    left = [(2 * a - x, y) for x, y in reversed(pts)]
    return Polygon(right + left).intersection(parent_triangle(a, H, c))
