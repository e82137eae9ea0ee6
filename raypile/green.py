"""The Green function of a point weight: light rays with amplitudes (Sec. 2.9, Fig. 5a).

A unit weight at ``(x0, y0)`` on side ``s`` of the centreline sends ``A1`` down its
outward ray and ``A2`` down its inward ray. Where the inward ray meets the centreline it
splits into a reflected ray (``A2 R``, same side) and a transmitted ray (``A2 T``, other
side). Each ray is a line delta of ``szz`` with integral equal to its amplitude; it also
carries ``sxz = v szz`` and ``sxx = v**2 szz`` (``v = dx/dz``, z down).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .history import History

__all__ = ["Rays", "trace_point"]


@dataclass(frozen=True)
class Rays:
    """A bundle of straight ray segments, one array per field (struct of arrays).

    Attributes
    ----------
    x_start, y_start, x_end, y_end : ndarray
        Segment end points (``y`` up). Rays that reach the base end at ``y_end = 0``.
    slope : ndarray
        ``dx/dz`` of each segment (z down): ``sxz = slope szz``, ``sxx = slope**2 szz``.
    amplitude : ndarray
        Weight carried (integral of ``szz`` across the ray), per unit source weight.
    kind : ndarray of str
        ``'outward'``, ``'inward'``, ``'reflected'`` or ``'transmitted'`` (or ``'plus'``,
        ``'minus'`` in a history without interface).
    reaches_base : ndarray of bool
        ``False`` for an incident ray that ends on the interface.
    """

    x_start: np.ndarray
    y_start: np.ndarray
    x_end: np.ndarray
    y_end: np.ndarray
    slope: np.ndarray
    amplitude: np.ndarray
    kind: np.ndarray
    reaches_base: np.ndarray

    @property
    def x_base(self):
        """Where the rays that reach the base meet ``y = 0``."""
        return self.x_end[self.reaches_base]

    @property
    def base_amplitude(self):
        return self.amplitude[self.reaches_base]

    def __len__(self):
        return int(self.slope.size)


def trace_point(history: History, x0: float, y0: float) -> Rays:
    """Rays of a unit point weight at ``(x0, y0)``, followed down to ``y = 0``."""
    segs = []

    def add(xs, ys, v, amp, kind, to_base=True, y_stop=0.0):
        xe = xs + v * (ys - y_stop)
        segs.append((xs, ys, xe, y_stop, v, amp, kind, to_base))

    iface = history.interface
    if iface is None:
        m = history.media[0]
        add(x0, y0, m.v_plus, m.a_plus, "plus")
        add(x0, y0, m.v_minus, m.a_minus, "minus")
    else:
        xc = iface.x
        side = "right" if x0 >= xc else "left"
        near = iface.right if side == "right" else iface.left
        other = iface.left if side == "right" else iface.right
        v_out, v_in = (
            (near.v_plus, near.v_minus) if side == "right" else (near.v_minus, near.v_plus)
        )
        a_out, a_in = (
            (near.a_plus, near.a_minus) if side == "right" else (near.a_minus, near.a_plus)
        )
        add(x0, y0, v_out, a_out, "outward")
        depth_to_iface = (x0 - xc) / -v_in  # >= 0: inward ray moves towards xc
        # a ray that meets the interface on the base (to rounding) does not split: its
        # reflected and transmitted parts would have no length and land where it does
        if depth_to_iface < y0 - 1e-12 * (abs(y0) + abs(x0 - xc)):
            yq = y0 - depth_to_iface
            add(x0, y0, v_in, a_in, "inward", to_base=False, y_stop=yq)
            r, t = iface.coefficients(side)
            v_tr = other.v_minus if side == "right" else other.v_plus
            add(xc, yq, v_out, a_in * r, "reflected")
            add(xc, yq, v_tr, a_in * t, "transmitted")
        else:
            add(x0, y0, v_in, a_in, "inward")
    cols = list(zip(*segs))
    return Rays(
        x_start=np.array(cols[0], dtype=float),
        y_start=np.array(cols[1], dtype=float),
        x_end=np.array(cols[2], dtype=float),
        y_end=np.array(cols[3], dtype=float),
        slope=np.array(cols[4], dtype=float),
        amplitude=np.array(cols[5], dtype=float),
        kind=np.array(cols[6], dtype=object),
        reaches_base=np.array(cols[7], dtype=bool),
    )
