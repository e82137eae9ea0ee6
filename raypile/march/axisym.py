"""Direct numerical solution of the axisymmetric stress equations of a carved cone.

A conical pile carved grain by grain (truncated, cratered, terraced, any solid of
revolution) has no radial scaling, so the RSF ODE of :mod:`raypile.rsf.cone` no longer
applies. This module marches the axisymmetric equations (paper eq. (pdeD3); ERRATA item
3) downwards in depth ``z`` over the meridional half-plane ``r >= 0``::

    d_z (r s_zz) + d_r (r s_rz) = r chi(r, z)       (chi = 1 in the material)
    d_z s_rz + d_r s_rr = (s_cc - s_rr) / r

with the primary closure ``s_rr = s_zz C(U)`` and the secondary ``s_cc = s_zz D(U)``,
``U = s_rz / s_zz``. The first equation is marched in its r-weighted (conservative) form,
so that ``2 pi int r s_zz dr`` over each level is the weight above it to rounding; the
second in the plain form, whose source vanishes on the axis (``s_cc = s_rr`` there) and,
for D1, everywhere.

Scheme: second-order MUSCL reconstruction (MC limiter) of the stresses, the f-wave
Godunov flux of the tangent medium at each face (the characteristics of the principal
part are those of the plane problem), and Heun's (SSP-RK2) method in depth. The axis is a
mirror (``s_zz`` even, ``s_rz`` odd). Nothing here uses the RSF ansatz, so agreement with
:func:`~raypile.cone_profile` on a normal cone checks both.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely

from ..constitutive.closure import OSL, Closure, check_closure, is_plain_osl
from ..constitutive.secondary import D1, D3, as_secondary, check_axis_symmetry
from ..core.errors import (
    AxisFocusingError,
    InadmissibleShapeError,
    InputTypeError,
    InvalidInputError,
    SupportedRangeError,
)
from ..core.results import LegacyConeForce
from ..core.validation import integer, real_array, real_scalar
from ..geometry.polygons import rings_of
from .plane import (
    INNER_CELLS,
    LEAK_CELLS,
    MARCH_WEIGHT_RTOL,
    MAX_CELL_STEPS,
    Checker,
    ClosureLaw,
    column_material,
    limiter,
)

__all__ = [
    "AxisymMarch",
    "AxisymDomain",
    "march_axisym",
    "ConeMarchResult",
    "march_cone",
    "CONE_NR",
]

#: default cells across the base radius (the error estimate comes from half as many)
CONE_NR = 400
#: interior fields are stored at most at this many levels
_MAX_LEVELS = 1200
# Gauss-Legendre points on [0, 1]: r chi is piecewise quadratic in r, so two per sub-cell
# integrate the weight exactly between the outline's vertices
_GL = (0.5 - 0.5 / np.sqrt(3.0), 0.5 + 0.5 / np.sqrt(3.0))


@dataclass(frozen=True)
class AxisymMarch:
    """Cell averages of an axisymmetric march: on the base, and at stored depth levels.

    Stresses are per unit ``rho g`` times the cone's ``rho_g`` (the same units as
    :class:`~raypile.Pile`); ``r`` and the heights ``y`` in the units of the outline.

    Attributes
    ----------
    r : ndarray
        Cell centres (``r >= 0``; the axis is the face ``r = 0``).
    edges : ndarray
        Cell faces.
    szz, srz : ndarray
        Base stresses (cell averages at ``y = 0``).
    levels : ndarray
        Heights (descending) of the stored interior fields.
    field_szz, field_srz : ndarray
        ``(len(levels), len(r))``.
    nz : int
        Depth steps.
    leaked : float
        Fraction of the vertical stress found in cells with no material at their level.
    law : str
        The closure pair marched (e.g. ``"FPA + D1"``).

    Examples
    --------
    >>> import raypile as rp
    >>> cone = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D1")
    >>> res = rp.march_axisym(cone, nr=50)
    >>> res.law, len(res.r), len(res.edges), float(res.edges[0])
    ('FPA + D1', 50, 51, 0.0)
    >>> res.field_szz.shape == (len(res.levels), len(res.r))
    True
    >>> bool(res.leaked < 1e-4)  # numerical diffusion only: the faces stand
    True
    """

    r: np.ndarray
    edges: np.ndarray
    szz: np.ndarray
    srz: np.ndarray
    levels: np.ndarray
    field_szz: np.ndarray
    field_srz: np.ndarray
    nz: int
    leaked: float
    law: str
    closures: object = field(default=None, repr=False, compare=False)

    @property
    def dr(self) -> float:
        return float(self.edges[1] - self.edges[0])

    def force(self) -> LegacyConeForce:
        """The vertical force ``fz = 2 pi int r s_zz dr`` on the base cells (the march
        conserves it exactly): a :class:`~raypile.LegacyConeForce`, read ``.fz``; using it
        as raypile 0.2's float still works through this release, with a
        ``DeprecationWarning``."""
        return LegacyConeForce(float(2.0 * np.pi * np.sum(self.r * self.szz) * self.dr))

    @property
    def zz_nodes(self):
        """Where the cell values of ``s_zz`` sit: they are r-weighted averages
        ``int r s dr / int r dr``, exact for a linear stress at ``r + dr^2 / (12 r)``
        (``2 dr / 3`` in the first cell), not at the cell centre."""
        return self.r + self.dr**2 / (12.0 * self.r)

    def axis_value(self, f):
        """Value on the axis of the ``s_zz`` cell values ``f`` (last axis: cells): linear
        extrapolation from the first two (the stress may have a corner there, the dip)."""
        a, b = self.zz_nodes[:2]
        return f[..., 0] - a * (f[..., 1] - f[..., 0]) / (b - a)

    def _columns(self):
        """Nodes and padded values: ``s_zz`` with its axis value, ``s_rz`` with 0 there;
        both zero at the outer edge of the grid."""
        end = self.edges[-1]
        zn = np.concatenate([[0.0], self.zz_nodes, [end]])
        rn = np.concatenate([[0.0], self.r, [end]])
        return zn, rn

    def base(self, r):
        """``(s_zz, s_rz)`` on the base at ``r``, linear between the cells' nodes."""
        r = np.abs(real_array(r, "r"))
        zn, rn = self._columns()
        zz = np.interp(r, zn, np.concatenate([[self.axis_value(self.szz)], self.szz, [0.0]]))
        rz = np.interp(r, rn, np.concatenate([[0.0], self.srz, [0.0]]))
        zz = np.where(r > self.edges[-1], 0.0, zz)
        rz = np.where(r > self.edges[-1], 0.0, rz)
        return zz, rz

    def at(self, r, y):
        """``(s_zz, s_rz)`` at points ``(r, y)``, bilinear between the cells' nodes and the
        stored levels."""
        r, y = np.broadcast_arrays(np.abs(real_array(r, "r")), real_array(y, "y"))
        lv = self.levels[::-1]
        zn, rn = self._columns()
        fz = self.field_szz[::-1]
        fr = self.field_srz[::-1]
        pad = np.zeros((fz.shape[0], 1))
        fz = np.concatenate([self.axis_value(fz)[:, None], fz, pad], axis=1)
        fr = np.concatenate([pad, fr, pad], axis=1)
        j = np.clip(np.searchsorted(lv, y, side="right") - 1, 0, lv.size - 2)
        ty = np.clip((y - lv[j]) / (lv[j + 1] - lv[j]), 0.0, 1.0)

        def bil(f, nodes):
            i = np.clip(np.searchsorted(nodes, r, side="right") - 1, 0, nodes.size - 2)
            tx = np.clip((r - nodes[i]) / (nodes[i + 1] - nodes[i]), 0.0, 1.0)
            return (1 - ty) * ((1 - tx) * f[j, i] + tx * f[j, i + 1]) + ty * (
                (1 - tx) * f[j + 1, i] + tx * f[j + 1, i + 1]
            )

        return bil(fz, zn), bil(fr, rn)


#: a stress beyond this many times the lithostatic ``rho_g * height`` is no static state
_BOUND = 50.0
#: nor is a tension ``-s_zz`` beyond this fraction of it
_TENSION = 0.05
#: cells next to the axis in which a blow-up counts as focusing onto it
_AXIS_CELLS = 8


def _hoop_stiffness(law, primary, sec):
    """The largest ``|d(D - C)/dU|`` over the range of states the march supports."""
    lo, hi = law.bounds
    U = np.linspace(lo, hi, 2001)
    with np.errstate(all="ignore"):
        f = np.asarray(sec.D(U, primary), dtype=float) - np.asarray(primary.C(U), dtype=float)
    d = np.abs(np.diff(f) / np.diff(U))
    d = d[np.isfinite(d)]
    return float(np.max(d)) if d.size else 0.0


def _hoop_rate(primary, sec, sign):
    """``(s_cc - s_rr)/s_rz`` as ``U -> 0`` with ``sign``: the rate (times ``1/r``) at which
    the hoop source amplifies shear of that sign next to the axis."""
    u = sign * 1e-7
    return float((sec.D(u, primary) - primary.C(u)) / u)


def hoop_gain(law, primary, sec, sign):
    """The largest ``K(U) = (D(U) - C(U)) / U`` over states with shear of ``sign`` (within the
    march's range), and the ``U`` where it is reached: the hoop source amplifies shear there
    at ``K / r`` (it damps it where ``K < 0``)."""
    lo, hi = law.bounds
    U = sign * np.linspace(1e-6, hi if sign > 0 else -lo, 2000)
    with np.errstate(all="ignore"):
        K = (np.asarray(sec.D(U, primary), float) - np.asarray(primary.C(U), float)) / U
    K = np.where(np.isfinite(K), K, -np.inf)
    k = int(np.argmax(K))
    return float(K[k]), float(U[k])


def _focusing_message(law, primary, sec, sign, y, what, nr):
    K, U = hoop_gain(law, primary, sec, sign)
    way = "inwards" if sign < 0 else "outwards"
    corner = _unstable_sign(primary, sec) is not None
    why = (
        f"{sec!r}'s hoop source has a corner there (one rate for each sign of the shear: "
        "for D2, s_cc = P - R has a corner where the axis stress is isotropic, as FPA's is)"
        if corner
        else f"the hoop source (s_cc - s_rr)/r = K(U) s_rz / r reaches K = {K:.3g} for shear "
        f"pointing {way} (at U = {U:.3g})"
    )
    return K, (
        f"{law.name} has no regular stress field in this cone: next to the axis, at y = "
        f"{y:.4g}, {what} ({nr} cells). Shear pointing {way} reaches the axis there, and "
        f"{why}; the hoop source amplifies such shear at a rate K / r that transport along "
        "the characteristics cannot match, so the weight focuses onto the axis as a line "
        "load. This is a property of the closure pair and the shape, not of the grid. Use a "
        "secondary closure whose hoop source damps that shear (D1 has none), or a shape that "
        "keeps the shear at the axis pointing outwards (the normal cone)."
    )


def _unstable_axis(law, primary, sec, sign, rc, y, u0, nr):
    k = int(np.argmax(sign * u0))
    K, msg = _focusing_message(
        law,
        primary,
        sec,
        sign,
        y,
        f"shear of U = {u0[k]:.3g} is found in the axis cells (from a characteristic that "
        "brings it, or grown from rounding by more than 1e3 where the axis state sits at the "
        "corner), and it only grows",
        nr,
    )
    raise AxisFocusingError(
        msg, where=(float(rc[k]), float(y)), K=K, amplification=float(abs(u0[k])), nr=nr
    )


def _blown_up(law, primary, sec, rc, y, szz, srz, litho, nr, dr, u_axis):
    """Raise for a march whose stress left every static bound (naming where). ``u_axis``
    is the shear ratio next to the axis in the last state within bounds."""
    with np.errstate(invalid="ignore"):
        mag = np.nan_to_num(np.maximum(np.abs(szz), np.abs(srz)), nan=np.inf)
    k = int(np.argmax(mag))
    amp = float(mag[k] / litho)
    where = (float(rc[k]), float(y))
    if k < _AXIS_CELLS:
        sign = -1.0 if u_axis < 0 else 1.0
        K, _ = hoop_gain(law, primary, sec, sign)
        if K > 0:
            _, msg = _focusing_message(
                law,
                primary,
                sec,
                sign,
                y,
                f"the march's stress reaches {amp:.3g} times the lithostatic rho_g * height, "
                "and closer to the crater's tip on finer grids",
                nr,
            )
            raise AxisFocusingError(msg, where=where, K=K, amplification=amp, nr=nr)
        raise InadmissibleShapeError(
            f"{law.name}: the march became unstable next to the axis at y = {y:.4g} ({amp:.3g} "
            f"times the lithostatic stress), although the hoop source damps shear of the sign "
            f"found there (K = {K:.3g} <= 0). This is a failure of the march, not a property "
            "of the closures; please report this cone.",
            where=where,
        )
    raise InadmissibleShapeError(
        f"{law.name} cannot carry this cone: at (r, y) = ({where[0]:.4g}, {where[1]:.4g}) "
        f"the march's stress reaches {amp:.3g} times the lithostatic rho_g * height, or "
        "tension, which no static state of cohesionless grains holds.",
        where=where,
    )


#: for a pair whose hoop source has a corner at U = 0 (D2 on FPA's isotropic axis), shear
#: of the amplified sign beyond this |U| in the axis cells means the instability has grown
#: from rounding (about 1e-16) by more than 1e8: refused
_CORNER_U = 1e-8
#: and shear below this |U| is rounding (the isotropic column under a flat top has U = 0
#: exactly): the corner's hoop source ignores it
_CORNER_NOISE = 1e-11


def _unstable_sign(primary, sec):
    """The sign of shear the hoop source amplifies at the axis, if its rate has a corner
    there (one-sided rates differ and one is positive), else ``None``."""
    kp, km = _hoop_rate(primary, sec, 1.0), _hoop_rate(primary, sec, -1.0)
    if abs(kp - km) <= 1e-3 * max(1.0, abs(kp), abs(km)) or max(kp, km) <= 0:
        return None
    return 1.0 if kp > km else -1.0


#: inside the material (cells all material at their level) a tension -s_zz or -s_cc
#: beyond this fraction of the lithostatic rho_g * height is refused
_TENSION_INNER = 1e-3


def _check_tension(law, f_zz, f_rz, closures, full, stored, rc, levels, litho):
    """Cohesionless grains carry no tension: refuse a march whose vertical or hoop stress
    is tensile inside the material (beyond rounding and the scheme's overshoot)."""
    idx = np.asarray(stored[1:])
    inner = full[idx - 1].copy()
    # next to the axis a hoop source that amplifies shear leaves an overshoot that halves
    # with the grid (a discretisation artefact); blow-ups there are the focusing checks'
    inner[:, :_AXIS_CELLS] = False
    zz, rz = f_zz[1:], f_rz[1:]
    scc = closures(zz, rz)[1]
    for name, a in (("s_zz", zz), ("s_cc (the hoop stress)", scc)):
        bad = inner & (a < -_TENSION_INNER * litho)
        if bad.any():
            j, k = np.unravel_index(int(np.argmin(np.where(bad, a, np.inf))), a.shape)
            where = (float(rc[k]), float(levels[idx[j]]))
            raise InadmissibleShapeError(
                f"{law.name} puts this cone in tension: {name} = {a[j, k]:.3g} (rho_g * height "
                f"= {litho:.3g}) at (r, y) = ({where[0]:.4g}, {where[1]:.4g}); cohesionless "
                "grains cannot carry it, so the closure pair cannot describe this cone (for "
                "D3, keep mu_tilde nearer the primary's mu).",
                where=where,
            )


class _Meridian:
    """What :class:`~raypile.march.Checker` needs of the domain."""

    def __init__(self, polygon):
        self.polygon = polygon


def _weight_sources(rings, edges, levels, subsamples):
    """Per cell and step, the increment of ``s_zz`` from the weight: ``(1/(r_i dr))``
    times ``int r chi dr dz`` over the cell and the step, exact to rounding (two Gauss
    points per sub-cell; the cells holding a vertex of the outline on a 64 times finer
    sub-grid)."""
    nr = edges.size - 1
    dr = edges[1] - edges[0]
    lo = edges[0]
    rc = 0.5 * (edges[1:] + edges[:-1])

    def per_cell(cells, k):
        u = (np.arange(k)[:, None] + np.asarray(_GL)[None, :]).ravel() / k  # (2k,)
        rs = lo + dr * (cells[:, None] + u[None, :])  # (m, 2k)
        below = column_material(rings, rs.ravel(), levels).reshape(levels.size, *rs.shape)
        inc = (below[:-1] - below[1:]) * rs[None]  # r times the material per step
        return inc.mean(axis=2) / rc[cells][None, :]

    src = per_cell(np.arange(nr), subsamples)
    verts = np.concatenate([r[:, 0] for r in rings])
    kinked = np.unique(np.clip(((verts - lo) / dr).astype(int), 0, nr - 1))
    src[:, kinked] = per_cell(kinked, 64 * subsamples)
    return src


def march_axisym(cone, nr: int = CONE_NR, cfl: float = 0.45, subsamples: int = 4):
    """March the axisymmetric stress equations of ``cone`` (a :class:`~raypile.Cone`).

    Parameters
    ----------
    cone : Cone
    nr : int
        Cells across the cone's largest radius (plus a 2% margin).
    cfl : float
        Courant number ``dz max|v| / dr`` in ``(0, 0.5]``.
    subsamples : int
        Sub-cells per cell for the weight source.

    Returns
    -------
    AxisymMarch

    Raises
    ------
    InadmissibleShapeError
        If the march meets a state beyond the closure's domain or its waves, or stress
        leaves the material through a free face (the base must carry the weight to 1e-6).

    Examples
    --------
    The base of the normal FPA + D1 cone of height 1 (``phi = 30`` degrees) carries its
    weight ``pi cot^2(phi) / 3 = pi``, and on 50 cells the axis is already near the RSF
    value ``s_zz = 0.384378``:

    >>> import raypile as rp
    >>> cone = rp.Cone.normal(rp.FPA(rp.Material(30)), secondary="D1")
    >>> res = rp.march_axisym(cone, nr=50)
    >>> round(res.force().fz / cone.weight, 9)
    1.0
    >>> round(float(res.axis_value(res.szz)), 2)
    0.39
    """
    if not (hasattr(cone, "polygon") and hasattr(cone, "secondary")):
        raise InputTypeError(f"march_axisym needs a raypile.Cone, got {type(cone).__name__}.")
    nr = integer(nr, "nr (cells across the base radius)", 16, 100_000)
    cfl = real_scalar(cfl, "cfl")
    if not 0.0 < cfl <= 0.5:
        raise InvalidInputError(
            f"cfl = {cfl:g} must lie in (0, 0.5]: the MUSCL scheme with Heun's method and the "
            "MC limiter is stable only for Courant numbers up to 0.5 (0.45 is the default)."
        )
    subsamples = integer(subsamples, "subsamples", 1, 64)
    primary, sec = cone.closure, cone.secondary
    _, _, rmax, ymax = cone.polygon.bounds
    R = rmax * 1.02
    dr = R / nr
    edges = dr * np.arange(nr + 1)
    rc = 0.5 * (edges[1:] + edges[:-1])
    side = np.ones(nr)
    law = ClosureLaw(primary, side, 0.0)
    law.name = f"{getattr(primary, 'label', primary.name)} + {sec!r}"
    side_f = np.ones(nr + 1)
    vmax = law.max_speed()
    # the hoop source (s_cc - s_rr)/r = s_zz (D - C)/r acts on the shear at the rate
    # (D' - C')/r: next to the axis (r = dr/2) the explicit step must resolve it
    K = _hoop_stiffness(law, primary, sec)
    step = min(cfl * dr / vmax, 0.5 * dr / K) if K > 0 else cfl * dr / vmax
    steps = ymax / step
    if steps * nr * 2 > MAX_CELL_STEPS:
        raise SupportedRangeError(
            f"the cone march would take {steps:.3g} depth steps of {nr} cells (more than "
            f"{MAX_CELL_STEPS:.0e} cell updates); march on fewer cells (cone.march_nr)."
        )
    nz = int(np.ceil(steps))
    dz = ymax / nz
    levels = ymax - dz * np.arange(nz + 1)
    rings = rings_of(cone.polygon)
    source = _weight_sources(rings, edges, levels, subsamples) * cone.rho_g
    # material fraction per cell and step, for the checks (r-weighted like the source)
    full_r = _weight_sources(rings, edges, levels, 1)
    full = full_r >= dz * (1.0 - 1e-9)  # all material at that step
    # the closure's domain is checked only well inside the material: INNER_CELLS cells from
    # a free surface sideways (the checker's rule) and as far below one (a bench, or the
    # face above a bench meeting it in a corner), where partly resolved states are noise
    below = int(np.ceil(INNER_CELLS * dr / dz))
    deep = full.copy()
    for k in range(1, below + 1):
        deep[k:] &= full[:-k]
    void = source <= 0.0
    nonlinear = not getattr(primary, "linear", True)
    sec_D = sec.D
    cap_lo, cap_hi = law.bounds
    # a built-in linear primary (OSL) has fixed waves; with the built-in D1 or D3 the hoop
    # source is linear too (a user's subclass overriding C or D is called as it is)
    linear = is_plain_osl(primary)
    if linear:
        eta, mu = float(primary.eta), float(primary.mu)
        vm, vp = float(primary.right_medium.v_minus), float(primary.right_medium.v_plus)
        hoop_lin = None
        if type(sec) is D1:
            hoop_lin = 0.0
        elif type(sec) is D3:
            hoop_lin = float(sec.mu_tilde) - mu

    corner = _unstable_sign(primary, sec)

    def closures(szz, srz):
        U = law.reduced(szz, srz)
        Uc = np.clip(U, cap_lo, cap_hi)
        srr = law.flux(szz, srz, 1.0)[0]
        scc = szz * np.asarray(sec_D(Uc, primary), dtype=float)
        return srr, scc

    rf0, rf1 = edges[:-1], edges[1:]  # face radii
    ext = np.zeros((2, nr + 4))

    def rhs(szz, srz):
        # ghosts: two mirrored cells at the axis, two empty ones beyond the grid
        ext[0, 2:-2] = szz
        ext[1, 2:-2] = srz
        ext[0, 1], ext[0, 0] = szz[0], szz[1]
        ext[1, 1], ext[1, 0] = -srz[0], -srz[1]
        d = ext[:, 1:] - ext[:, :-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            th = d[:, :-1] / d[:, 1:]
        th[~np.isfinite(th)] = 0.0
        slope = limiter(th) * d[:, 1:]  # limited slopes of extended cells 1..n+2
        left = ext[:, 1:-2] + 0.5 * slope[:, :-1]  # faces 0..n (r = 0 .. R)
        right = ext[:, 2:-1] - 0.5 * slope[:, 1:]
        zL, rL = left
        zR, rR = right
        if linear:
            d1 = rR - rL
            d2 = eta * (zR - zL) + mu * d1
            b2 = (d2 - vm * d1) / (vp - vm)
            b1 = d1 - b2
            # one wave goes each way: the face flux is the left state's plus the
            # left-going wave
            F1 = rL + b1
            F2 = eta * zL + mu * rL + b1 * vm
        else:
            fL2 = law.flux(zL, rL, 1.0)[0]
            fR2 = law.flux(zR, rR, 1.0)[0]
            Uf = law.reduced(zL + zR, rL + rR)
            s1, s2, _ = law.speeds(Uf, side_f)
            d1 = rR - rL
            d2 = fR2 - fL2
            with np.errstate(divide="ignore", invalid="ignore"):
                b2 = np.where(s2 != s1, (d2 - s1 * d1) / (s2 - s1), 0.0)
            b1 = d1 - b2
            F1 = rL.copy()
            F2 = fL2.copy()
            for b, s in ((b1, s1), (b2, s2)):
                neg = s < 0.0
                F1 += np.where(neg, b, 0.0)
                F2 += np.where(neg, b * s, 0.0)
        F1[0] = 0.0  # nothing crosses the axis
        dzz = -(rf1 * F1[1:] - rf0 * F1[:-1]) / (rc * dr)
        drz = -(F2[1:] - F2[:-1]) / dr
        if linear and hoop_lin is not None:
            if hoop_lin:
                drz += hoop_lin * srz / rc
        else:
            srr, scc = closures(szz, srz)
            hoop = scc - srr
            if corner is not None:
                # at a corner of the hoop source (D2 on FPA's isotropic axis) shear of
                # rounding size is not physics but would seed the instability there
                hoop = np.where(np.abs(law.reduced(szz, srz)) < _CORNER_NOISE, 0.0, hoop)
            drz += hoop / rc
        return dzz, drz

    every = max(1, int(np.ceil(nz / _MAX_LEVELS)))
    stored = sorted(set([0] + list(range(every, nz, every)) + [nz]))
    slot = {n: k for k, n in enumerate(stored)}
    f_zz = np.zeros((len(stored), nr))
    f_rz = np.zeros((len(stored), nr))
    szz = np.zeros(nr)
    srz = np.zeros(nr)
    check = Checker(law, _Meridian(cone.polygon), rc, levels) if nonlinear else None
    if check is not None:
        check.width = float(rmax)
    total = lost = 0.0
    leak_at = None
    wr = rc * dr
    litho = cone.rho_g * ymax
    u_axis = 0.0
    with np.errstate(over="ignore", invalid="ignore"):
        for n in range(nz):
            w = source[n]
            if check is not None:
                check(n, szz, srz, deep[n])
            a1, a2 = rhs(szz, srz)
            z1 = szz + dz * a1 + w
            r1 = srz + dz * a2
            b1_, b2_ = rhs(z1, r1)
            szz = 0.5 * (szz + z1 + dz * b1_ + w)
            srz = 0.5 * (srz + r1 + dz * b2_)
            if corner is not None and szz[0] > 0:
                u0 = srz[:3] / np.where(szz[:3] > 0, szz[:3], np.inf)
                if np.any(corner * u0 > _CORNER_U):
                    _unstable_axis(law, primary, sec, corner, rc, levels[n + 1], u0, nr)
            big = max(float(np.max(np.abs(szz))), float(np.max(np.abs(srz))))
            tense = float(-np.min(szz))
            if not big <= _BOUND * litho or tense > _TENSION * litho:
                _blown_up(law, primary, sec, rc, levels[n + 1], szz, srz, litho, nr, dr, u_axis)
            if szz[0] > 0:
                u_axis = float(np.sum(srz[:_AXIS_CELLS]) / np.sum(np.abs(szz[:_AXIS_CELLS])))
            out = np.abs(np.where(void[n], szz, 0.0)) * wr
            total += np.sum(np.abs(szz) * wr)
            lost += np.sum(out)
            if (
                leak_at is None
                and np.count_nonzero(~void[n]) >= 16
                and np.max(out) > 0.05 * np.max(np.abs(szz) * wr)
            ):
                k = int(np.argmax(out))
                leak_at = (float(rc[k]), float(levels[n + 1]))
            if (n + 1) in slot:
                f_zz[slot[n + 1]] = szz
                f_rz[slot[n + 1]] = srz
    leaked = float(lost / total) if total > 0 else 0.0
    _check_tension(law, f_zz, f_rz, closures, full, stored, rc, levels, litho)
    weight = cone.weight
    fz = float(2.0 * np.pi * np.sum(rc * szz) * dr)
    if check is not None:
        check.leak(leaked, leak_at, dr)
    if abs(fz - weight) > MARCH_WEIGHT_RTOL * weight or (
        check is None and leaked > LEAK_CELLS * dr / rmax
    ):
        near = (
            f" (it first left near r = {leak_at[0]:.4g}, y = {leak_at[1]:.4g})" if leak_at else ""
        )
        raise InadmissibleShapeError(
            f"{law.name} cannot carry this cone: the march's base carries {fz / weight:.9g} of "
            f"the weight ({100 * leaked:.3g}% of the vertical stress left the material{near}), "
            "so a face is steeper than the closure's characteristics and cannot stand, or the "
            f"grid ({nr} cells) is too coarse for the shape (raise cone.march_nr).",
            where=leak_at,
        )
    return AxisymMarch(
        rc, edges, szz, srz, levels[stored], f_zz, f_rz, nz, leaked, law.name, closures
    )


@dataclass(frozen=True)
class AxisymDomain:
    """What :func:`march_axisym` marches: a meridional polygon (``r >= 0``, ``y`` up, base
    on ``y = 0``) of a solid of revolution, its closures and ``rho g``. A
    :class:`~raypile.Cone` is one; :func:`march_cone` builds the normal cone's directly.
    """

    polygon: object
    closure: object
    secondary: object
    rho_g: float = 1.0
    march_nr: int = 400

    @property
    def weight(self) -> float:
        """``rho g`` times the volume of revolution (Pappus: ``2 pi r_centroid area``)."""
        return float(2.0 * np.pi * self.polygon.centroid.x * self.polygon.area * self.rho_g)


@dataclass(frozen=True)
class ConeMarchResult:
    """Base stresses of a cone from :func:`march_cone` (cell averages).

    Attributes
    ----------
    r : ndarray
        Cell centres (cone of unit height: base radius ``c = cot phi``).
    szz, srz : ndarray
        Base stresses per unit ``rho g`` (``sigma_zz``, ``sigma_rz`` at ``z = 1``).
    nz : int
        Number of steps in z.

    Examples
    --------
    The base of the FPA + D1 cone at ``phi = 30`` degrees (base radius ``sqrt(3)``)
    carries its weight ``pi c^2 / 3 = pi``:

    >>> import numpy as np
    >>> import raypile as rp
    >>> res = rp.march_cone(rp.FPA(rp.Material(30)), "D1", nr=50)
    >>> dr = res.r[1] - res.r[0]
    >>> round(float(2 * np.pi * np.sum(res.r * res.szz) * dr), 6), round(np.pi, 6)
    (3.141593, 3.141593)
    """

    r: np.ndarray
    szz: np.ndarray
    srz: np.ndarray
    nz: int


def march_cone(primary, secondary="D1", nr: int = 400, *, mu_tilde=None, cfl: float = 0.45):
    """Direct solution of the axisymmetric stress equations of a normal cone of unit height,
    without the RSF ODE: the march of :func:`raypile.march.axisym.march_axisym` on
    ``rp.Cone.normal(primary, secondary=secondary)`` (second order where the stress is smooth; about
    2e-5 (L1) on 400 cells for FPA + D1).

    Parameters
    ----------
    primary : Closure
        IFE, BCC, FPA or OSL.
    secondary : {'D1', 'D2', 'D3'} or Secondary
        The hoop closure (:mod:`raypile.constitutive.secondary`).
    nr : int
        Cells across the base.
    mu_tilde : float, optional
        For ``D3``; defaults to the primary's ``mu`` (OSL) or 0 (IFE).
    cfl : float
        Courant number ``dz max|v| / dr`` in ``(0, 0.5]``.

    Returns
    -------
    ConeMarchResult
        Base cell averages; ``r`` in units of the height (base radius ``c = cot phi``).

    Examples
    --------
    On a coarse grid the march is already within 0.005 of the RSF solution of the
    FPA + D1 cone, dip included (the peak of ``s_zz`` is off the axis, Fig. 7):

    >>> import numpy as np
    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> res = rp.march_cone(fpa, "D1", nr=50)
    >>> rsf = rp.cone_profile(fpa, "D1", S=res.r / fpa.material.c)
    >>> bool(np.max(np.abs(res.szz - rsf.szz)) < 0.005)
    True
    >>> bool(res.szz[0] < res.szz.max()), bool(rsf.szz[0] < rsf.szz.max())
    (True, True)
    """
    if not isinstance(primary, Closure):
        raise InputTypeError(
            f"primary must be a raypile closure (IFE, BCC, FPA, OSL), got {type(primary).__name__}."
        )
    if not isinstance(primary, OSL):
        check_closure(primary)
    nr = integer(nr, "nr (cells across the base)", 16, 100_000)
    sec = as_secondary(secondary, primary, mu_tilde)
    check_axis_symmetry(primary, sec)
    c = primary.material.c
    triangle = shapely.Polygon([(0.0, 0.0), (c, 0.0), (0.0, 1.0)])
    res = march_axisym(AxisymDomain(triangle, primary, sec), nr=nr, cfl=cfl)
    return ConeMarchResult(res.r, res.szz, res.srz, res.nz)
