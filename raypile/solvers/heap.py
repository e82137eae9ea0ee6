"""The solver of 3D heaps: the depth march of :mod:`raypile.march.heap` behind the
:class:`~raypile.solvers.Solver` interface (``geometry = "3d"``).

The model is isotropic in plan, so a heap whose ridge segments all run in one direction
(modulo 90 degrees) is marched in a frame turned so that its ridges run along a grid axis,
and the results are turned back (docs/heaps.rst, "Ridge lines and the line of shear")."""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..core.errors import AccuracyWarning, InadmissibleShapeError
from ..core.results import Force3D
from ..geometry.plan import rotation
from ..march.heap import HeapDomain, march_heap
from .base import Solver, register

__all__ = ["HeapMarchSolver", "LEAK_CELLS", "aligned_frame"]

#: a march that finds more of the vertical stress than this many cell widths (relative to
#: the heap's width) in cells without material refuses: a face cannot stand
LEAK_CELLS = 2.0
#: below this fraction, stress outside the material is not told from numerical diffusion
LEAK_FLOOR = 3e-4
#: above the floor, a leak that does not fall below this fraction of the leak on cells
#: twice as wide is not diffusion (which falls with the cell size) but a characteristic
#: leaving the material: refused
LEAK_RATIO = 0.7


def _callers_level() -> int:
    """The ``stacklevel`` of the first frame outside raypile (the user's line)."""
    import os
    import sys

    package = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    frame, level = sys._getframe(1), 1
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(package):
        frame, level = frame.f_back, level + 1
    return level


#: a ridge segment more than this many degrees off both grid axes is oblique
OBLIQUE_DEG = 1.0
#: a heap under its own weight whose base has szz below -TENSION_TOL times its maximum is
#: in tension, which the grains cannot carry: the march warns (rounding and the diffusion
#: at a free foot stay far below it)
TENSION_TOL = 1e-3
#: ridge segments whose directions (modulo 90 degrees) differ by less than this many
#: radians are parallel: one turned frame aligns them all
PARALLEL_RAD = 1e-9
#: the most cells across the turned heap's shorter side (Heap's own bound on ``cells``)
MAX_FRAME_CELLS = 4096


def _segment_angles(history):
    """The smallest turn (radians, in [-pi/4, pi/4]) that lays each ridge segment of each
    pour with a path source along a grid axis.

    A segment's direction ``d`` (modulo pi, in (-pi/2, pi/2]) turns onto x by ``d`` if
    ``|d| <= pi/4``, else onto y by ``d -+ pi/2``. At ``|d| = pi/4`` both turns are
    smallest; taking ``d`` keeps mirror images mirrored (a mirror maps ``d`` to ``-d``)."""
    out = []
    for pour in history.pours:
        source = getattr(pour, "source", None)
        if source is None:
            continue
        v = np.asarray(source.vertices, dtype=float)
        for dx, dy in np.diff(v, axis=0):
            a = math.atan2(dy, dx)
            a -= math.pi * round(a / math.pi)  # in [-pi/2, pi/2]
            if abs(a) > math.pi / 4:
                a -= math.copysign(math.pi / 2, a)
            out.append(a)
    return out


def aligned_frame(heap):
    """The angle (degrees, counter-clockwise) of the plan frame in which the march of
    ``heap`` lays its ridge lines along a grid axis, and why it is 0 if it is.

    The frame is turned (``theta != 0``) when all of these hold: the heap asks for it
    (``align_grid=True``, the default), the cross coupling ``kappa`` is not 0 (without it
    an oblique ridge line carries no concentrated shear and the march converges on it),
    it has no supports (axis-aligned boxes) and no layers (neither can be turned), every
    ridge segment of every pour has one direction modulo 90 degrees (to
    :data:`PARALLEL_RAD`) and that direction is more than :data:`OBLIQUE_DEG` off the grid
    axes. ``theta`` is then the smallest turn that lays the first segment along a grid
    axis, in [-45, 45] (at 45 degrees exactly, the turn onto x: mirror images get mirrored
    frames).

    Returns
    -------
    theta : float
        Degrees; 0 for the march on the user's grid.
    reason : str or None
        Why an oblique ridge is marched on the user's grid (None if there is none or it
        is turned), for the :class:`~raypile.AccuracyWarning`.

    Examples
    --------
    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> ridge = rp.Heap.stockpile(fpa, [(0, 0), (2, 1)], 1.0, cells=32)
    >>> theta, why = aligned_frame(ridge)
    >>> round(theta, 6), why  # atan(1/2)
    (26.565051, None)
    >>> aligned_frame(rp.Heap.stockpile(fpa, [(0, 0), (2, 1), (3, 3)], 1.0, cells=32))[1]
    'its ridge segments run in more than one direction (a bend or a curve)'
    """
    angles = _segment_angles(heap.history)
    oblique = [a for a in angles if abs(a) > math.radians(OBLIQUE_DEG)]
    if not oblique or not heap.medium.cross_coupled:
        return 0.0, None
    if not getattr(heap, "align_grid", True):
        return 0.0, "align_grid=False asks for the march on the plan grid as given"
    if heap.supports:
        return 0.0, "its supports (axis-aligned boxes) cannot be turned with it"
    if any(getattr(p, "source", None) is None for p in heap.history.pours):
        return 0.0, "its layers cannot be turned with it"
    first = angles[0]
    for a in angles[1:]:
        d = a - first
        d -= 0.5 * math.pi * round(d / (0.5 * math.pi))
        if abs(d) > PARALLEL_RAD:
            return 0.0, "its ridge segments run in more than one direction (a bend or a curve)"
    return math.degrees(first), None


def _turned_heap(heap, theta):
    """``heap`` turned by ``-theta`` degrees about the origin (its ridges along a grid
    axis), with the fewest cells that keep its cells no wider than the untouched heap's,
    and its grid placed so that a vertex of its first ridge lies on a cell corner (so the
    ridge line runs on cell faces); None if that takes more than
    :data:`MAX_FRAME_CELLS`."""
    dx0 = heap.grid.dx
    turned = heap.rotated(-theta)
    span = turned.grid.dx * turned.cells  # the shorter side the turned heap's cells divide
    cells = max(16, math.ceil(span / dx0 * (1.0 - 1e-12)))
    while cells <= MAX_FRAME_CELLS:
        t = turned.with_resolution(cells)
        if t.grid.dx <= dx0:
            return t  # its grid has a corner on its first ridge vertex (Heap.ridge_vertex)
        cells += 1
    return None


@register
class HeapMarchSolver(Solver):
    """The 3D depth march of a :class:`~raypile.Heap` (second order where the field is
    smooth; its error estimate is twice the difference from the march on cells twice as
    wide).

    The march is run once per heap and kept; :meth:`stress` marches again, recording the
    field at the points asked for on the way down (interior fields are not stored: a 512²
    plan would need gigabytes).

    A heap whose ridge segments are all parallel (modulo 90 degrees) and oblique to the
    grid, with ``kappa != 0`` and without supports or layers, is marched in a turned frame
    (:func:`aligned_frame`): the heap turned by ``-frame`` degrees about the origin, on
    cells no wider than those of its own grid, so that its ridge lines run along a grid
    axis; every result is turned back. ``Heap(..., align_grid=False)`` keeps the march on
    the heap's own grid.

    Attributes
    ----------
    frame : float
        The angle (degrees, counter-clockwise) of the frame the march runs in; 0 when it
        runs on the heap's own grid (:meth:`domain`), and then everything is as without
        the frame, bit for bit.
    marched : Heap
        The heap the march solves: the body itself, or the body turned by ``-frame``.
    frame_grid : HeapGrid
        The grid the march runs on: the body's own, or the turned heap's placed with its
        first ridge line on cell faces.
    """

    name = "march"
    geometry = "3d"
    exact = False
    capabilities = frozenset({"carved", "supports"})
    priority = 10

    def __init__(self, body):
        super().__init__(body)
        self._result = None
        self._coarse = None
        self._frame_domain = None
        self._frame = None

    def _decide_frame(self):
        """The frame angle, the heap it marches and why an oblique ridge is not turned
        (decided once, when first needed)."""
        if self._frame is None:
            theta, why = aligned_frame(self.body)
            turned = _turned_heap(self.body, theta) if theta != 0.0 else None
            if theta != 0.0 and turned is None:
                theta, why = 0.0, f"its turned grid would need more than {MAX_FRAME_CELLS} cells"
            # user -> frame: p_f = m p; frame -> user: p = m.T p_f
            self._frame = (
                theta,
                self.body if turned is None else turned,
                why,
                rotation(-theta),
            )
        return self._frame

    @property
    def frame(self) -> float:
        return self._decide_frame()[0]

    @property
    def marched(self):
        return self._decide_frame()[1]

    @property
    def frame_grid(self):
        """The plan grid the march runs on (in the frame): the heap's own when
        :attr:`frame` is 0, else the turned heap's, placed so that its first ridge line
        runs on cell faces."""
        return self.marched.grid

    @property
    def _m(self):
        return self._decide_frame()[3]

    # ---- frames ---------------------------------------------------------------------------
    def _to_frame(self, X, Y):
        if self.frame == 0.0:
            return X, Y
        (a, b), (c, d) = self._m
        X, Y = np.asarray(X, dtype=float), np.asarray(Y, dtype=float)
        return a * X + b * Y, c * X + d * Y

    def _to_user(self, u):
        """``(szz, sxz, syz)`` stacked (first axis) from the frame to the user's: the shear
        vector turned back."""
        if self.frame == 0.0:
            return u
        (a, c), (b, d) = self._m  # the transpose
        return np.stack([u[0], a * u[1] + b * u[2], c * u[1] + d * u[2]])

    def _force_to_user(self, f: Force3D) -> Force3D:
        if self.frame == 0.0:
            return f
        (a, c), (b, d) = self._m
        return Force3D(a * f.fx + b * f.fy, c * f.fx + d * f.fy, f.fz)

    # ---- domains --------------------------------------------------------------------------
    @staticmethod
    def _domain_of(heap, grid):
        return HeapDomain(
            heap.history,
            heap.medium,
            grid,
            [s.box for s in heap.supports],
            subsamples=heap.subsamples,
            load=heap.load,
        )

    def domain(self, grid=None):
        """The march's view of the heap on its grid (or on ``grid``), in the heap's own
        plan frame (the raw march there: ``march_heap(solver.domain())`` is the march
        without a turned :attr:`frame`); the heap's own is built once."""
        if grid is None:
            if getattr(self, "_domain", None) is None:
                self._domain = self._domain_of(self.body, self.body.grid)
            return self._domain
        return self._domain_of(self.body, grid)

    def frame_domain(self, grid=None):
        """The domain the march solves: :meth:`domain` if :attr:`frame` is 0, else that of
        the turned heap :attr:`marched` (on its grid, or on ``grid``)."""
        if self.frame == 0.0:
            return self.domain(grid)
        if grid is None:
            if self._frame_domain is None:
                self._frame_domain = self._domain_of(self.marched, self.frame_grid)
            return self._frame_domain
        return self._domain_of(self.marched, grid)

    def _march(self, grid=None, probes=None, progress=None):
        b = self.body
        res = march_heap(self.frame_domain(grid), rho_g=b.rho_g, probes=probes, progress=progress)
        if probes is None:
            self._check_leak(res, self.coarse)
        return res

    def _check_leak(self, res, coarse):
        """Stress outside the material that does not go away as the cells shrink means a
        characteristic leaves through a free face: the heap could not stand."""
        b = self.body
        x0, y0, x1, y1 = self.marched.bounds
        width = min(x1 - x0, y1 - y0)
        stays = res.leaked > LEAK_FLOOR and res.leaked > LEAK_RATIO * coarse.leaked
        if stays or res.leaked > LEAK_CELLS * res.grid.dx / width:
            where = res.leak_at
            if where and self.frame != 0.0:
                x, y = self._m.T @ np.array(where[:2], dtype=float)
                where = (float(x), float(y), where[2])
            near = (
                f" (most of it near ({where[0]:.4g}, {where[1]:.4g}, z = {where[2]:.4g}))"
                if where
                else ""
            )
            raise InadmissibleShapeError(
                f"this heap cannot stand under {b.medium!r}: the march finds "
                f"{100 * res.leaked:.3g}% of the vertical stress outside the material{near} "
                f"({100 * coarse.leaked:.3g}% on cells twice as wide: it does not fall like "
                "numerical diffusion), so a characteristic leaves through a free face (a cut "
                "or a wall steeper than the grains can hold). Make the face gentler "
                "(face_deg=, wall_deg=) or keep the material beyond it.",
                where=where,
            )

    @property
    def result(self):
        """The march of the heap (computed once), in the frame it runs in: on the grid of
        :attr:`marched`, its shears along that grid's axes (the heap's own when
        :attr:`frame` is 0). :meth:`base_fields` gives them in the heap's frame."""
        if self._result is None:
            self._result = self._march(progress=self.body.progress)
            if not self._warn_oblique_ridges():
                self._warn_tension(self._result)
        return self._result

    def _warn_tension(self, res):
        """Say so when the base of a heap under its own weight is in tension: cohesionless
        grains cannot carry it, and the march there has not converged (a line of
        concentrated shear the grid does not resolve: docs/heaps.rst, "Ridge lines and the
        line of shear"). Loaded layers are not checked: a BCC layer's response to a load
        has tension that is the model's (the ring)."""
        b = self.body
        if b.load is not None or not b.rho_g > 0:
            return False
        szz = res.szz
        top = float(szz.max())
        k = int(np.argmin(szz))
        low = float(szz.ravel()[k])
        if not (top > 0 and low < -TENSION_TOL * top):
            return False
        j, i = np.unravel_index(k, szz.shape)
        x, y = float(res.grid.x[i]), float(res.grid.y[j])
        if self.frame != 0.0:
            x, y = (float(v) for v in self.to_user(x, y))
        warnings.warn(
            f"the march finds tension on the base of this heap, szz = {low / top:.3g} of its "
            f"maximum ({top:.4g}) near (x, y) = ({x:.4g}, {y:.4g}): cohesionless grains "
            "cannot carry it. Either the march has not converged there, or the model asks "
            "for it (beside a tall support even the 2D rays can). With kappa = "
            f"{float(b.medium.kappa):.4g} the model gathers shear on lines where the fabric "
            "turns over (a ridge line, a seam between pours near an apex), which the grid "
            "resolves only on cell faces (docs/heaps.rst, 'Ridge lines and the line of "
            "shear'). Compare with a finer grid (cells=) or with Medium3D(..., kappa=0).",
            AccuracyWarning,
            stacklevel=_callers_level(),
        )
        return True

    def _warn_oblique_ridges(self):
        """Say so when a ridge line runs obliquely to the grid the march runs on, with
        kappa != 0: its line of along-ridge shear is then not resolved near the ridge's
        ends (docs/heaps.rst, "Ridge lines and the line of shear")."""
        if self.frame != 0.0 or not self.body.medium.cross_coupled:
            return False
        angles = _segment_angles(self.body.history)
        worst = max((abs(a) for a in angles), default=0.0)
        worst = math.degrees(worst)
        if worst > OBLIQUE_DEG:
            why = self._decide_frame()[2] or "it cannot be turned"
            warnings.warn(
                f"a ridge line of this heap runs at {worst:.3g} degrees to the plan grid, and "
                f"with kappa = {float(self.body.medium.kappa):.4g} the along-ridge shear "
                "gathers on the ridge line, which an oblique line of cells cannot hold: the "
                "march takes the Lax-Friedrichs flux at the faces along it, first order there "
                "(an oblique straight ridge's base is 1.8e-3 in L1 from the one marched along "
                "its ridge on 256 cells; docs/heaps.rst, 'Ridge lines and the line of "
                "shear'). A heap whose ridges are all parallel is marched on a grid turned "
                f"along them, but not this one: {why}. For the best accuracy keep straight "
                "ridges without supports, or turn the heap so that its ridge runs along x or "
                "y (Heap.rotated).",
                AccuracyWarning,
                stacklevel=_callers_level(),
            )
            return True
        return False

    @property
    def coarse(self):
        """The same march on cells twice as wide (for the error estimate), in the frame."""
        if self._coarse is None:
            grid = self.frame_grid.coarsened()
            self._coarse = march_heap(self.frame_domain(grid), rho_g=self.body.rho_g)
        return self._coarse

    def base_fields(self, X, Y, *, error=True):
        """``(szz, sxz, syz)`` on the base at ``(X, Y)`` (bilinear between the cell centres
        of the grid the march runs on), and the error of ``szz`` (or ``None``)."""
        Xf, Yf = self._to_frame(X, Y)
        fine = self._to_user(self.result.interpolate(Xf, Yf))
        err = None
        if error:
            err = 2.0 * np.abs(fine[0] - self.coarse.interpolate(Xf, Yf)[0])
        return fine, err

    def base_cells(self):
        """The march's base cells in the heap's frame: ``(X, Y, szz, sxz, syz)``, arrays
        of the shape of :attr:`result`'s fields, at the centres of the grid the march runs
        on turned back (the heap's own grid's centres when :attr:`frame` is 0), the shears
        turned back with them. Each cell has the width ``result.grid.dx``, so
        ``szz.sum() * dx**2`` is the base's ``fz``."""
        res = self.result
        Xf, Yf = np.meshgrid(res.grid.x, res.grid.y)
        u = np.stack([res.szz, res.sxz, res.syz])
        if self.frame == 0.0:
            return Xf, Yf, u[0], u[1], u[2]
        X, Y = self.to_user(Xf, Yf)
        u = self._to_user(u)
        return X, Y, u[0], u[1], u[2]

    def to_user(self, Xf, Yf):
        """Plan points of the march's frame in the heap's frame (turned by :attr:`frame`)."""
        (a, c), (b, d) = self._m  # the transpose of user -> frame
        Xf, Yf = np.asarray(Xf, dtype=float), np.asarray(Yf, dtype=float)
        return a * Xf + b * Yf, c * Xf + d * Yf

    def fields(self, X, Y, Z):
        """``(szz, sxz, syz)`` at points inside the heap (a march that records them). The
        heap's own march runs first (once): a heap that cannot stand is refused and the
        warnings are given, as for the base."""
        self.result  # noqa: B018 (the refusal and the warnings)
        Xf, Yf = self._to_frame(X, Y)
        if self.frame != 0.0:
            Xf, Yf, Z = np.broadcast_arrays(Xf, Yf, Z)
        res = self._march(probes=(Xf, Yf, Z))
        return self._to_user(res.probes.reshape((3,) + np.shape(X)))

    def base_stress(self, X, Y):
        return self.base_fields(X, Y)[0]

    def stress(self, X, Y, Z):
        return self.fields(X, Y, Z)

    def base_force(self) -> Force3D:
        return self._force_to_user(self.result.base_force())

    def support_force(self, i) -> Force3D:
        return self._force_to_user(self.result.support_forces[i])

    @property
    def weight(self) -> float:
        """``rho g`` times the material on the march's grid (what the base and supports
        carry): the surface sampled at the sub-columns of each cell."""
        d = self.frame_domain()
        return self.body.rho_g * float(np.sum(d.weight_per_area())) * d.grid.dx**2
