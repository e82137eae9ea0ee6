"""The Green function of a point weight: light rays with amplitudes (Sec. 2.9, Fig. 5a).

A unit weight at ``(x0, y0)`` sends the amplitudes ``A+`` and ``A-`` of its medium down the
two characteristics through it (for the right side of a normal pile, ``A1`` down the
outward ray and ``A2`` down the inward one). Where a ray meets an interface it splits into
the two outgoing characteristics there (:mod:`raypile.constitutive.split`; at the centreline of a
normal pile, a reflected ray ``A2 R`` on the same side and a transmitted ray ``A2 T`` on
the other). Each ray is a line delta of ``szz`` with integral equal to its amplitude; it
also carries ``sxz = v szz`` and ``sxx = v**2 szz`` (``v = dx/dz``, z down). The trees are
traced by :meth:`raypile.rays.engine.RayEngine.green`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Rays"]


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
        ``'plus'`` or ``'minus'`` for the source's own rays (families ``v_plus``,
        ``v_minus`` of its medium), ``'reflected'`` for a ray leaving a split on the side
        it arrived from, ``'transmitted'`` for one leaving on the other side.
    reaches_base : ndarray of bool
        ``False`` for an incident ray that ends on the interface.

    Examples
    --------
    The Green function of a unit weight at ``(0.2, 0.5)`` in an FPA pile (Fig. 5a): the
    outward ray carries 3/4 to the base; the inward one (1/4) ends on the centreline and
    splits into a reflected ray (``R = -1``) and a transmitted one (``T = 2``). What
    reaches the base is the whole weight.

    >>> import raypile as rp
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> rays = pile.green(0.2, 0.5)
    >>> rays.kind.tolist(), rays.reaches_base.tolist()
    (['plus', 'minus', 'reflected', 'transmitted'], [True, False, True, True])
    >>> [round(float(a), 6) for a in rays.amplitude]
    [0.75, 0.25, -0.25, 0.5]
    >>> round(float(rays.base_amplitude.sum()), 12)
    1.0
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
