"""A heap in three dimensions: a stockpile of any plan, built by a sequence of pours.

Plan coordinates ``(x, y)``, height ``z`` up from the rigid, rough base ``z = 0``;
compression positive. A :class:`Heap` holds the 3D closure (:class:`~raypile.Medium3D`),
the history of pours and carvings (:class:`~raypile.fabric.pours.PourHistory`), ``rho g``
and its rigid supports (:class:`~raypile.Support3D`), and hands the work to a solver on
the :class:`~raypile.solvers.Solver` interface (the 3D depth march,
:class:`~raypile.solvers.HeapMarchSolver`). See ``docs/heaps.rst`` for the model.
"""

from __future__ import annotations

import copy
import math

import numpy as np

from ..constitutive.medium3d import Medium3D, medium3d_of
from ..core.errors import (
    InputTypeError,
    InvalidInputError,
    NonFiniteInputError,
    SupportedRangeError,
)
from ..core.results import Force3D
from ..core.stress import HeapStress
from ..core.validation import integer, real_array, real_scalar
from ..fabric.pours import PourHistory
from ..geometry.plan import Source, plan_point, rotation
from ..geometry.supports import Support3D
from ..march.heap import HeapGrid
from ..solvers.base import resolve

__all__ = ["Heap"]

#: default number of cells across the shorter side of the heap's plan: the ridge's
#: section and the cone's base profile to L1 < 1e-3 of the exact 2D and axisymmetric
#: answers (docs/heaps.rst)
DEFAULT_CELLS = 256
#: the largest plan grid (cells) a heap is marched on: 16 sub-columns each take ~2 GB there
MAX_CELLS = 4_200_000


def _positive(value, name):
    v = real_scalar(value, name)
    if not v > 0:
        raise InvalidInputError(f"{name} = {v!r} must be positive.")
    return v


def _point(value, name):
    """``value`` as a finite plan point, a pair of floats (:func:`plan_point` checks it)."""
    x, y = plan_point(value, name)
    return float(x), float(y)


class _CheckedLoad:
    """A layer's surface load ``p(x, y)`` that refuses what the march cannot use: a result
    that is not numbers, not of (or broadcastable to) the shape of ``x``, or not finite."""

    def __init__(self, load):
        self.load = load

    def __call__(self, x, y):
        raw = self.load(x, y)
        try:
            p = np.asarray(raw, dtype=float)
        except (TypeError, ValueError):
            raise InputTypeError(
                f"load(x, y) must return real numbers (the pressure on the layer's top), got "
                f"{type(raw).__name__} ({raw!r:.40})."
            ) from None
        try:
            p = np.broadcast_to(p, np.shape(x))
        except ValueError:
            raise InvalidInputError(
                f"load(x, y) must return an array of the shape of x {np.shape(x)} (or a "
                f"number), got shape {p.shape}: write it with numpy operations on x and y."
            ) from None
        if not np.all(np.isfinite(p)):
            bad = ~np.isfinite(p)
            k = np.unravel_index(np.argmax(bad), bad.shape)
            raise NonFiniteInputError(
                f"load(x, y) must be a finite pressure everywhere on the layer's grid; it is "
                f"{float(p[k])} at {np.count_nonzero(bad)} sub-column(s), e.g. (x, y) = "
                f"({float(np.asarray(x)[k]):.4g}, {float(np.asarray(y)[k]):.4g}). Give a load "
                "that is finite over the whole extent (0 where nothing presses)."
            )
        return p


class Heap:
    """A 3D heap: the closure, the history that built it, ``rho g`` and its supports.

    Build one with :meth:`cone`, :meth:`stockpile` or :meth:`layer`, then :meth:`pour`
    more, :meth:`carve` it (:meth:`truncate`, :meth:`cut`, :meth:`excavate`) and bury
    supports (:meth:`with_supports`). Every method returns a new heap.

    Parameters
    ----------
    closure : Closure or Medium3D
        A linear closure (``rp.FPA(sand)``, ``rp.BCC(sand)``, ``rp.OSL(sand, ...)``) or a
        :class:`~raypile.Medium3D`.
    history : PourHistory
    secondary : {'D1', 'D3'} or Secondary, optional
        Maps to the hoop coupling: D1 gives ``mu_t = mu``, ``D3(mu~)`` gives
        ``mu_t = mu~`` (with a closure only).
    mu_tilde, kappa : float, optional
        ``mu_t`` (with ``secondary='D3'``) and the cross coupling (default ``mu/2``).
    rho_g : float
        Unit weight (default 1: stresses in units of the weight of a unit column).
    supports : tuple of Support3D
    cells : int
        Cells of the march's plan grid across the shorter side of the heap's plan
        (default 256; the grid is square-celled and padded).
    extent : (xmin, xmax, ymin, ymax), optional
        A fixed plan window for the grid instead of one around the pours; every pour's
        footprint must lie inside it.
    align_grid : bool
        Whether the march may turn its plan grid along the ridges (default True). With
        ``kappa != 0`` the along-ridge shear gathers on a ridge line, which the march
        resolves only on a line along a grid axis; so a heap whose ridge segments all run
        in one direction (modulo 90 degrees) more than 1 degree off the axes, without
        supports or layers, is marched turned so that they run along ``x``, on cells no
        wider than its own grid's, and its results turned back
        (:attr:`HeapMarchSolver.frame <raypile.solvers.HeapMarchSolver>` is the angle).
        ``False`` marches it on its own grid as given (``docs/heaps.rst``, "Ridge lines
        and the line of shear"), with an :class:`~raypile.AccuracyWarning` for oblique
        ridges.

    Examples
    --------
    A conical pour, and its base pressure against the axisymmetric RSF solution:

    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> heap = rp.Heap.cone(fpa, height=1.0, cells=96)
    >>> round(heap.weight / (3.141592653589793 * 3 / 3), 6)  # pi R^2 H / 3, R = sqrt(3)
    1.0
    >>> f = heap.base_force()
    >>> round(f.fz / heap.weight, 9), abs(f.fx) < 1e-12, abs(f.fy) < 1e-12
    (1.0, True, True)
    >>> b = heap.base_stress([0.5], [0.0])
    >>> bool(abs(b.szz[0] - rp.Cone.normal(fpa).base_stress([0.5]).szz[0]) < 5e-3)
    True
    """

    def __init__(
        self,
        closure,
        history: PourHistory,
        *,
        secondary=None,
        mu_tilde=None,
        kappa=None,
        phi_deg=None,
        rho_g: float = 1.0,
        supports=(),
        cells: int = DEFAULT_CELLS,
        extent=None,
        subsamples: int = 4,
        align_grid: bool = True,
    ):
        medium = medium3d_of(closure, secondary, mu_tilde=mu_tilde, kappa=kappa)
        if phi_deg is not None:
            medium = Medium3D(medium.eta, medium.mu, medium.mu_t, medium.kappa, phi_deg)
        if not isinstance(history, PourHistory):
            raise InputTypeError(
                f"history must be a raypile.fabric.pours.PourHistory, got "
                f"{type(history).__name__}; build heaps with rp.Heap.cone or rp.Heap.stockpile."
            )
        if not history.pours:
            raise InvalidInputError("the history has no pour: there is no heap.")
        self.closure = closure
        self.medium = medium
        self.history = history
        self.rho_g = _positive(rho_g, "rho_g") if rho_g != 0 else 0.0
        self.cells = integer(cells, "cells (across the heap's plan)", 16, 4096)
        self.subsamples = integer(subsamples, "subsamples", 1, 16)
        self.extent = None if extent is None else self._extent(extent)
        if not isinstance(align_grid, (bool, np.bool_)):
            raise InputTypeError(
                f"align_grid must be True or False, got {type(align_grid).__name__} "
                f"({align_grid!r:.40})."
            )
        self.align_grid = bool(align_grid)
        self.progress = None
        self.supports = ()
        self._solvers = {}
        for s in supports:
            self._add_support(s)

    # ---- construction ---------------------------------------------------------------------
    @staticmethod
    def _medium(closure, secondary, kwargs):
        """The Medium3D of a constructor's closure (taking mu_tilde and kappa out of
        ``kwargs``), with the angle of repose ``phi_deg`` if given."""
        medium = medium3d_of(
            closure,
            None if isinstance(closure, Medium3D) else secondary,
            mu_tilde=kwargs.pop("mu_tilde", None),
            kappa=kwargs.pop("kappa", None),
        )
        if kwargs.get("phi_deg") is not None:
            medium = Medium3D(medium.eta, medium.mu, medium.mu_t, medium.kappa, kwargs["phi_deg"])
        return medium

    @classmethod
    def cone(cls, closure, height, at=(0.0, 0.0), secondary="D1", **kwargs) -> Heap:
        """A conical heap poured from the point ``at`` to ``height`` (apex at ``at``)."""
        medium = cls._medium(closure, secondary, kwargs)
        hist = PourHistory().pour(
            _point(at, "at"), _positive(height, "height"), tan_phi=medium.tan_phi
        )
        return cls(medium, hist, **kwargs)._with_closure(closure)

    @classmethod
    def stockpile(cls, closure, path, height, secondary="D1", **kwargs) -> Heap:
        """An elongated stockpile poured along ``path`` (a polyline ``[(x, y), ...]`` the
        stacker follows; :func:`raypile.arc` for a kidney pile) to ``height``: a ridge
        with conical ends."""
        src = Source(path)
        if src.is_point:
            raise InvalidInputError(
                "a stockpile's path needs at least two distinct points; for a point pour use "
                "rp.Heap.cone(closure, height, at=(x, y))."
            )
        medium = cls._medium(closure, secondary, kwargs)
        hist = PourHistory().pour(src, _positive(height, "height"), tan_phi=medium.tan_phi)
        return cls(medium, hist, **kwargs)._with_closure(closure)

    @classmethod
    def layer(
        cls,
        closure,
        thickness,
        extent,
        *,
        load=None,
        direction=(1.0, 0.0),
        centre=None,
        rho_g=0.0,
        secondary="D1",
        **kwargs,
    ) -> Heap:
        """A flat layer of ``thickness`` on the base over the plan rectangle ``extent =
        (xmin, xmax, ymin, ymax)``, weightless by default, loaded on its top by the
        pressure ``load(x, y)`` (a callable of arrays): the response of a layer to a
        surface load. The fabric is the unit vector ``direction``, or radial from
        ``centre``. Its vertical sides are free: keep the load well inside."""
        medium = medium3d_of(
            closure,
            None if isinstance(closure, Medium3D) else secondary,
            mu_tilde=kwargs.pop("mu_tilde", None),
            kappa=kwargs.pop("kappa", None),
        )
        t = _positive(thickness, "thickness")
        ext = cls._extent(extent)
        if centre is not None:
            direction = None
            centre = _point(centre, "centre")
        else:
            d = _point(direction, "direction")
            ln = math.hypot(*d)
            if not ln > 0:
                raise InvalidInputError("direction must be a non-zero horizontal vector.")
            direction, centre = (d[0] / ln, d[1] / ln), (0.0, 0.0)
        if load is not None:
            if not callable(load):
                raise InputTypeError("load must be a callable p(x, y) of arrays (the pressure).")
            load = _CheckedLoad(load)
        hist = PourHistory().layer(t, ext, direction, centre)
        heap = cls(medium, hist, rho_g=rho_g, **kwargs)._with_closure(closure)
        heap.load = load
        return heap

    load = None

    def _with_closure(self, closure):
        self.closure = closure
        return self

    @staticmethod
    def _extent(extent):
        try:
            e = tuple(float(v) for v in extent)
        except (TypeError, ValueError):
            raise InvalidInputError(
                f"extent is (xmin, xmax, ymin, ymax), got {extent!r:.60}."
            ) from None
        if len(e) == 4 and not all(math.isfinite(v) for v in e):
            raise NonFiniteInputError(
                f"extent is four finite numbers (xmin, xmax, ymin, ymax), got {extent!r:.60}."
            )
        if len(e) != 4 or not (e[0] < e[1] and e[2] < e[3]):
            raise InvalidInputError(
                f"extent is four finite numbers (xmin, xmax, ymin, ymax) with xmin < xmax and "
                f"ymin < ymax, got {extent!r:.60}."
            )
        return e

    def _replace(self, **changes) -> Heap:
        new = copy.copy(self)
        new.__dict__.update(changes)
        new._solvers = {}
        return new

    def pour(self, source, height) -> Heap:
        """Pour more grains from ``source`` (a point ``(x, y)`` or a path) up to ``height``:
        new material where the pour's surface rises above the heap's, with its fabric
        pointing away from the source."""
        return self._replace(
            history=self.history.pour(
                Source(source), _positive(height, "height"), tan_phi=self.medium.tan_phi
            )
        )

    def truncate(self, top: float) -> Heap:
        """Remove everything above the height ``top`` (a flat top)."""
        return self._replace(history=self.history.truncate(top))

    def cut(self, point, normal, face_deg: float = 90.0) -> Heap:
        """Remove what lies beyond the vertical plane through ``point`` on the side the
        horizontal ``normal`` points to, leaving a face rising at ``face_deg`` degrees from
        the line (90: vertical; a face steeper than the grains can hold is refused when
        the heap is solved)."""
        return self._replace(history=self.history.cut(point, normal, face_deg))

    def excavate(self, polygon, depth=None, *, floor=None, wall_deg: float = 90.0) -> Heap:
        """Remove the material inside the plan ``polygon`` (shapely or vertices) down to
        ``depth`` below the heap's top (or to the height ``floor``), with walls rising
        outwards at ``wall_deg`` degrees."""
        if (depth is None) == (floor is None):
            raise InvalidInputError("excavate takes one of depth= (below the top) or floor=.")
        if floor is None:
            d = _positive(depth, "depth")
            floor = self.top - d
            if floor < 0:
                raise InvalidInputError(
                    f"depth = {d:g} reaches below the base (the heap's top is {self.top:g})."
                )
        return self._replace(history=self.history.excavate(polygon, floor, wall_deg))

    def carve(
        self,
        *,
        top=None,
        plane=None,
        face_deg=90.0,
        polygon=None,
        depth=None,
        floor=None,
        wall_deg=90.0,
    ) -> Heap:
        """Carve in one call: ``top=`` truncates, ``plane=(point, normal)`` cuts (with
        ``face_deg``), ``polygon=`` with ``depth=`` or ``floor=`` excavates (with
        ``wall_deg``). Several at once apply in that order."""
        if top is None and plane is None and polygon is None:
            raise InvalidInputError("carve needs top=, plane=(point, normal) or polygon=.")
        heap = self
        if top is not None:
            heap = heap.truncate(top)
        if plane is not None:
            try:
                point, normal = plane
            except (TypeError, ValueError):
                raise InvalidInputError("plane is a pair (point, normal).") from None
            heap = heap.cut(point, normal, face_deg)
        if polygon is not None:
            heap = heap.excavate(polygon, depth, floor=floor, wall_deg=wall_deg)
        return heap

    def with_supports(self, *supports) -> Heap:
        """The heap with rigid boxes buried in it (a reclaim tunnel): the material inside
        them removed, whatever reaches them absorbed."""
        new = self._replace(supports=())
        for s in supports:
            new._add_support(s)
        return new

    def _add_support(self, s):
        if not isinstance(s, Support3D):
            raise InputTypeError(
                f"supports of a heap are rp.Support3D boxes, got {type(s).__name__}."
            )
        for k, other in enumerate(self.supports):
            if s.overlaps(other):
                raise InvalidInputError(
                    f"support {len(self.supports)} {s.box} overlaps support {k} {other.box}: "
                    "merge them into one box or separate them."
                )
        # it must meet the material
        x0, y0, z0, x1, y1, z1 = s.box
        xs = np.linspace(x0, x1, 41)
        ys = np.linspace(y0, y1, 41)
        X, Y = np.meshgrid(xs, ys)
        if not np.any(self.history.surface(X, Y) > z0):
            raise InvalidInputError(
                f"the support {s.box} lies outside the heap (no material above z = {z0:g} "
                "over its plan): a support must meet the heap."
            )
        self.supports = self.supports + (s,)

    def with_resolution(self, cells: int) -> Heap:
        """The heap marched on ``cells`` cells across the shorter side of its plan."""
        return self._replace(cells=integer(cells, "cells (across the heap's plan)", 16, 4096))

    def rotated(self, angle_deg: float, about=(0.0, 0.0)) -> Heap:
        """The heap rotated in plan by ``angle_deg`` degrees (counter-clockwise) about
        ``about``; supports only by multiples of 90 degrees. A fixed ``extent=`` turns
        with it (the bounding box of the turned window)."""
        a = real_scalar(angle_deg, "angle_deg")
        c = np.asarray(_point(about, "about"))
        quarter = abs(a / 90.0 - round(a / 90.0)) < 1e-12
        m = rotation(a)
        if quarter:  # exactly: boxes that touch keep touching, not overlapping by an ulp
            m = np.rint(m)
        return self._transformed(m, c - m @ c, quarter=quarter)

    def mirrored(self, axis: str = "x") -> Heap:
        """The heap mirrored in the plane ``x = 0`` (``axis='x'``: x -> -x) or ``y = 0``
        (a fixed ``extent=`` mirrored with it)."""
        if axis not in ("x", "y"):
            raise InvalidInputError(f"axis must be 'x' or 'y', got {axis!r}.")
        m = np.diag([-1.0, 1.0]) if axis == "x" else np.diag([1.0, -1.0])
        return self._transformed(m, np.zeros(2), quarter=True)

    def _transformed(self, m, offset, quarter):
        if self.supports and not quarter:
            raise InvalidInputError(
                "a heap with supports turns only by multiples of 90 degrees (its boxes are "
                "axis-aligned)."
            )
        sup = []
        for s in self.supports:
            x0, y0, z0, x1, y1, z1 = s.box
            c = np.array([[x0, y0], [x1, y1]]) @ m.T + offset
            lo, hi = c.min(axis=0), c.max(axis=0)
            sup.append(Support3D((lo[0], lo[1], z0, hi[0], hi[1], z1)))
        extent = self.extent
        if extent is not None:
            # the fixed window turns with the heap: its corners' bounding box holds the
            # turned window, hence the turned pours
            x0, x1, y0, y1 = extent
            c = np.array([[x0, y0], [x1, y0], [x0, y1], [x1, y1]]) @ m.T + offset
            lo, hi = c.min(axis=0), c.max(axis=0)
            extent = (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]))
        new = self._replace(history=self.history.transformed(m, offset), supports=(), extent=extent)
        for s in sup:
            new._add_support(s)
        return new

    # ---- geometry -------------------------------------------------------------------------
    @property
    def top(self) -> float:
        """An upper bound of the heap's height (the highest pour, or its truncation)."""
        return self.history.top

    @property
    def bounds(self):
        """``(xmin, ymin, xmax, ymax)`` of the plan the grid covers."""
        if self.extent is not None:
            x0, x1, y0, y1 = self.extent
            return x0, y0, x1, y1
        return self.history.bounds()

    @property
    def grid(self) -> HeapGrid:
        """The march's plan grid."""
        if self.extent is not None:
            x0, x1, y0, y1 = self.extent
            b = self.history.bounds()
            if b[0] < x0 or b[1] < y0 or b[2] > x1 or b[3] > y1:
                raise InvalidInputError(
                    f"a pour reaches outside the grid's extent {self.extent}: its footprint "
                    f"spans x in [{b[0]:.4g}, {b[2]:.4g}], y in [{b[1]:.4g}, {b[3]:.4g}]. "
                    "Enlarge the extent or move the source."
                )
            w = min(x1 - x0, y1 - y0) / self.cells
            ridge = self.ridge_vertex
            if ridge is not None:
                # the window's corner moved down by less than two cells, so that the first
                # ridge line runs on cell faces (of the coarse grid too)
                return self._checked(HeapGrid.placed((x0, y0), (x1, y1), w, ridge))
            return self._checked(
                HeapGrid(
                    x0 + w * np.arange(int(round((x1 - x0) / w)) + 1),
                    y0 + w * np.arange(int(round((y1 - y0) / w)) + 1),
                )
            )
        align = self.ridge_vertex
        if align is None:
            first = self.history.pours[0]
            align = first.source.vertices[0] if hasattr(first, "source") else None
        return self._checked(HeapGrid.around(self.history.bounds(), self.cells, align=align))

    @property
    def ridge_vertex(self):
        """The first vertex of the first pour poured along a path (None if every pour is
        a point or a layer): the grid has a cell corner there, so that a ridge line along
        x or y through it runs on cell faces."""
        for p in self.history.pours:
            source = getattr(p, "source", None)
            if source is not None and len(source.vertices) > 1:
                return tuple(float(v) for v in source.vertices[0])
        return None

    @staticmethod
    def _checked(grid):
        ny, nx = grid.shape
        if nx * ny > MAX_CELLS:
            raise SupportedRangeError(
                f"the heap's plan grid would have {nx} x {ny} = {nx * ny:.3g} cells, more than "
                f"{MAX_CELLS:.0e} (about 2 GB of sub-sampled surface): give fewer cells "
                "(cells= counts those across the shorter side of the plan)."
            )
        return grid

    def surface(self, x, y):
        """The heap's surface height ``h(x, y)`` (0 off the footprint)."""
        x, y = self._points(x, y)
        return self.history.surface(x, y)

    def fabric(self, x, y, z):
        """``(pour, nx, ny)`` of the grain at ``(x, y, z)``: the index of the pour that laid
        it (``-1`` outside the material) and its fabric vector."""
        x, y, z = self._points(x, y, z)
        own = self.history.owner(x, y, z)
        n = self.history.directions(x, y)
        k = np.maximum(own, 0)
        nx = np.take_along_axis(n[:, 0], k[None], 0)[0]
        ny = np.take_along_axis(n[:, 1], k[None], 0)[0]
        return own, np.where(own >= 0, nx, np.nan), np.where(own >= 0, ny, np.nan)

    @staticmethod
    def _points(*arrays):
        names = "xyz"
        arrs = [real_array(a, names[i]) for i, a in enumerate(arrays)]
        try:
            return np.broadcast_arrays(*arrs)
        except ValueError:
            raise InvalidInputError(
                f"the coordinates have shapes {[a.shape for a in arrs]} that do not broadcast."
            ) from None

    # ---- solution -------------------------------------------------------------------------
    def solver(self, method="auto"):
        """The solver ``method`` means for this heap: ``"march"`` (the 3D depth march),
        ``"auto"`` (the same) or a Solver subclass of geometry ``"3d"``."""
        cls = resolve(method, self, "3d")
        if cls not in self._solvers:
            self._solvers[cls] = cls(self)
        return self._solvers[cls]

    @property
    def weight(self) -> float:
        """``rho g`` times the heap's volume, integrated on the march's grid (each cell's
        surface sampled on sub-columns; the error is below 1e-6 of it at the default
        resolution). The base and the supports carry exactly this."""
        return self.solver().weight

    def _horizontal(self, x, y, z, u):
        own = self.history.owner(x, y, z)
        n = self.history.directions(x, y)
        k = np.maximum(own, 0)
        nx = np.take_along_axis(n[:, 0], k[None], 0)[0]
        ny = np.take_along_axis(n[:, 1], k[None], 0)[0]
        return self.medium.horizontal(u[0], u[1], u[2], nx, ny)

    def _inside(self, x, y, z):
        h = self.history.surface(x, y)
        inside = (z >= 0) & (z <= h) & (h > 0)
        for s in self.supports:
            x0, y0, z0, x1, y1, z1 = s.box
            inside &= ~((x >= x0) & (x <= x1) & (y >= y0) & (y <= y1) & (z >= z0) & (z <= z1))
        return inside

    def base_stress(self, x, y, *, method="auto") -> HeapStress:
        """Stress on the base at plan points ``(x, y)`` (arrays of any shapes that
        broadcast): ``.szz .sxz .syz`` and the horizontal stresses, with the march's error
        estimate of ``szz``; NaN off the footprint and under supports."""
        x, y = self._points(x, y)
        z = np.zeros_like(x)
        solver = self.solver(method)
        u, err = solver.base_fields(x, y)
        return self._stress(x, y, z, u, err)

    def stress(self, x, y, z, *, method="auto") -> HeapStress:
        """Stress at points ``(x, y, z)`` inside the heap (NaN outside the material); a
        march that records the field at these points on its way down."""
        x, y, z = self._points(x, y, z)
        u = self.solver(method).fields(x, y, z)
        return self._stress(x, y, z, u, None)

    def _stress(self, x, y, z, u, err):
        inside = self._inside(x, y, z)
        sxx, syy, sxy = self._horizontal(x, y, z, u)
        nan = lambda a: np.where(inside, a, np.nan)  # noqa: E731
        return HeapStress(
            nan(u[0]),
            nan(u[1]),
            nan(u[2]),
            nan(sxx),
            nan(syy),
            nan(sxy),
            "march",
            None if err is None else nan(err),
        )

    def upsilon(self, x, y, z=None):
        """The Coulomb yield function (:meth:`HeapStress.upsilon`) at ``(x, y, z)`` (on the
        base if ``z`` is omitted), with the grains' angle of repose."""
        st = self.base_stress(x, y) if z is None else self.stress(x, y, z)
        return st.upsilon(self.medium.phi_deg)

    def base_force(self, *, method="auto") -> Force3D:
        """``(fx, fy, fz)`` the base carries (``fz`` down). With the supports' forces it
        balances the weight: ``fz + sum of supports' fz = weight`` to rounding."""
        return self.solver(method).base_force()

    def support_force(self, i: int, *, method="auto") -> Force3D:
        """``(fx, fy, fz)`` absorbed by support ``i`` (``fz > 0`` pushes it down)."""
        if not isinstance(i, (int, np.integer)) or isinstance(i, bool):
            raise InputTypeError(f"support index must be an integer, got {type(i).__name__}.")
        if not 0 <= i < len(self.supports):
            raise InvalidInputError(
                f"support index {i} out of range: this heap has {len(self.supports)} supports."
            )
        return self.solver(method).support_force(int(i))

    def __repr__(self):
        return (
            f"Heap({self.medium!r}, {len(self.history.pours)} pours, "
            f"{len(self.history.ops) - len(self.history.pours)} carvings, "
            f"{len(self.supports)} supports, cells={self.cells})"
        )
