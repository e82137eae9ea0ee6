"""The interface split kernel: how a characteristic divides where two media meet.

One kernel serves every orientation of interface (and, with void on one side, the
admissibility of free surfaces). Coordinates are ``x`` right and ``y`` up; a ray of slope
``v = dx/dz`` (z down) travels down along ``d = (v, -1)`` and transmits the force
``a (v, 1)`` (its ``int sxz dx``, ``int szz dx``) through any cut across it (paper
Sec. 2.9: a ray carrying ``szz`` carries ``sxz = v szz``, ``sxx = v^2 szz``).

At a point of an interface with unit normal ``n`` pointing into side ``a``:

- a characteristic of side ``a``'s medium is *outgoing* (leaves the interface downwards into
  ``a``) if ``d . n > 0`` and *incoming* (arrives from within ``a``) if ``d . n < 0``; on side
  ``b`` the signs are reversed; ``d . n = 0`` is a characteristic parallel to the interface,
  which travels along it without interacting;
- force balance at the point, ``sum_in a_j (v_j, 1) = sum_out a_k (v_k, 1)``, fixes the
  outgoing amplitudes uniquely when there are exactly two outgoing characteristics (one on
  each side: reflection and transmission, as at the centreline of a normal pile; or both on
  the lower side, as when a layer lies on an older surface). Any other count means the
  history does not determine the stress there (:class:`~raypile.IllPosedInterfaceError`).

For a vertical interface this is eq. (reftrans): ``R = (1 - |c2/c1|)/2``, ``T = (1 + |c2/c1|)/2``.

A bundle of parallel rays keeps its force, but its width changes where it splits: a bundle
of horizontal width ``w`` and slope ``v`` meets a length ``w / |t x d|`` of an interface of
unit tangent ``t``, so the outgoing bundle is ``|t x d_out| / |t x d_in|`` times as wide.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import IllPosedInterfaceError

__all__ = ["split", "outgoing", "width_ratio", "PARALLEL_TOL"]

#: ``|d . n|`` (unit vectors) below which a characteristic counts as parallel to an interface
PARALLEL_TOL = 1e-9


def _dot(v, n):
    """``d . n`` of the unit downward direction of slope ``v`` with the normal ``n``."""
    v = np.asarray(v, dtype=float)
    return (v * n[..., 0] - n[..., 1]) / np.hypot(v, 1.0)


def outgoing(n, slopes_a, slopes_b, tol=PARALLEL_TOL):
    """Classify the characteristics at an interface point (vectorised over points).

    Parameters
    ----------
    n : (..., 2) array
        Unit normal pointing into side ``a``.
    slopes_a, slopes_b : (..., 2) arrays
        ``(v_plus, v_minus)`` of the media on side ``a`` and side ``b``.

    Returns
    -------
    out_a, out_b, in_a, in_b : (..., 2) bool arrays
        Which characteristics of each side leave the interface into their side (``out``) or
        arrive at it from their side (``in``); parallel ones are in neither.
    """
    da = _dot(slopes_a, n[..., None, :])
    db = -_dot(slopes_b, n[..., None, :])
    return da > tol, db > tol, da < -tol, db < -tol


def split(v_in, v_out1, v_out2):
    """Amplitudes ``(a1, a2)`` of the two outgoing rays fed by a unit incoming ray.

    Solves ``a1 (v_out1, 1) + a2 (v_out2, 1) = (v_in, 1)`` (force balance at the point).
    """
    v_in, v1, v2 = (np.asarray(a, dtype=float) for a in (v_in, v_out1, v_out2))
    den = v1 - v2
    return (v_in - v2) / den, (v1 - v_in) / den


def width_ratio(t, v_from, v_to):
    """Width of a bundle of slope ``v_to`` over that of ``v_from`` meeting the same piece of
    an interface of unit tangent ``t`` (see the module notes)."""
    cf = np.abs(-t[..., 0] - t[..., 1] * np.asarray(v_from, dtype=float))
    ct = np.abs(-t[..., 0] - t[..., 1] * np.asarray(v_to, dtype=float))
    return ct / cf


def check_well_posed(n_out, where, slopes):
    """Raise :class:`IllPosedInterfaceError` unless every point has two outgoing rays."""
    bad = np.asarray(n_out) != 2
    if np.any(bad):
        i = int(np.flatnonzero(bad.ravel())[0])
        raise IllPosedInterfaceError(
            f"the interface at {where[i]} has {int(np.asarray(n_out).ravel()[i])} outgoing "
            f"characteristics instead of 2 (slopes dx/dz of the media either side: "
            f"{slopes[i]}): the history does not determine the stress there. Change the "
            "fabric on one side, or the orientation of the boundary between them."
        )
