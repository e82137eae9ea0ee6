"""Independent reference solver for the stresses in a three-dimensional heap (tests only).

It checks raypile's production 3D heap solver and shares nothing with it, neither code nor
scheme; it does not import raypile.

Model (the issue's). Plan coordinates ``(x, y)``, height ``z`` up, base ``z = 0``, depth
``zeta = H - z`` below the top ``H`` of the heap; compression positive. The unknowns,
marched in depth, are ``q = (s, tau_x, tau_y) = (s_zz, s_xz, s_yz)``::

    d_zeta s     + d_x tau_x + d_y tau_y = rho_g chi        (chi = 1 in the material)
    d_zeta tau_a + d_b sigma_ab          = 0                (a, b in {x, y})

closed by the fabric's horizontal unit vector ``n`` (pointing away from the source that
poured the grain) and ``t = z^ x n = (-n_y, n_x)``::

    sigma_h = eta s I + mu tau_n n n + mu_t tau_n t t + kappa tau_t (n t + t n)

with ``tau_n = n . tau``, ``tau_t = t . tau``. In conservation form
``q_zeta + F(q)_x + G(q)_y = S`` with ``F = (tau_x, s_xx, s_xy)``, ``G = (tau_y, s_xy, s_yy)``:
linear in ``q``, with coefficients that vary in space and jump (at a crest, between pours).
The sign of ``sxz`` is the model's: with ``n`` outward, ``sxz > 0`` on the ``x > 0`` flank of
a ridge (as ``raypile``'s 2D ``Stress.sxz``).

Scheme, deliberately unlike a dimensionally split f-wave / wave-propagation method:

* unsplit semi-discrete finite volumes on square cells, both directions' fluxes in one
  right-hand side;
* the central-upwind numerical flux of Kurganov, Noelle & Petrova (SIAM J. Sci. Comput. 23,
  2001), i.e. Kurganov-Tadmor with one-sided local speeds ``a+ >= 0 >= a-`` taken from the
  largest and smallest eigenvalues of the 3x3 flux Jacobians of the two cells of a face (no
  Riemann solver, no wave decomposition). Each side's flux uses its own cell's fabric, so the
  scheme stays conservative across a jump of ``n``;
* a limited piecewise-linear reconstruction of the conserved variables (MC by default, or
  minmod), beyond each side the mirror image;
* each cell's fabric is that at its centre (x, y, z): the grain there belongs to the first
  pour whose surface rises above z;
* SSP-RK2 (Heun) in ``zeta``;
* the weight source integrated exactly per cell and step on ``subsamples**2`` sub-points of
  the cell (the surface's height at each, the material length in the step's depth interval
  at each), the same increment in both Heun stages so that each step adds exactly the
  step's weight;
* the free surface: the fields are continued by zero above the surface and the whole plan
  grid is marched (the void has the fabric of the pour that built the surface there); the
  rough rigid base takes whatever arrives at ``z = 0``;
* the four sides of the plan grid are mirror planes (the field is reflected there): no
  normal flux of ``s`` crosses them, so the base plus the supports carry the discrete weight
  to rounding. The extent must hold the heap, or be a symmetry plane of it;
* rigid supports: the supports' tops and bottoms are levels of the march, so that each
  step lies wholly inside or outside a support's height range; every cell whose centre lies
  in a support's plan rectangle, in a step inside its height range, is emptied at the
  start of the step and after each stage; what it held (``(tau_x, tau_y, s) dx dy``; the
  first stage's with weight 1/2, as it enters the Heun average) is the support's force.
  At a face between a support's cell and a cell outside, the flux is not the central-upwind
  one but the outside cell's characteristic flux into the support (``A- q`` or ``A+ q`` of
  its face state, from the eigenvectors of its flux Jacobian): nothing comes out of a
  support, and the standing family along a support's side, which the central-upwind
  diffusion would carry into it, stays outside. No material inside the box: the weight
  skips the sub-points in its rectangle and height range.

Measured (tests/heaps/test_reference_solver.py): second order in L1 on smooth loaded slabs;
order 1.0 to 1.9 on heaps, whose stresses have kinks (a ridge: 6.9e-3 at dx = 1/16; a cone:
9.5e-4 at dx = 1/32). Near the axis of a point pour with mu_t = mu, kappa = mu/2 the grid's
cos(4 theta) error converges slowly (order 0.5 to 0.7, 1e-3 at dx = 1/128).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "FPA30",
    "RefResult",
    "closure_tensor",
    "poisson_bcc",
    "reference_heap",
    "reference_layer_load",
]

#: ``(eta, mu, mu_t, kappa)`` of FPA at phi = 30 deg with the default mu_t = mu, kappa = mu/2
FPA30 = (1.0, -2.0 / math.sqrt(3.0), -2.0 / math.sqrt(3.0), -1.0 / math.sqrt(3.0))


@dataclass(frozen=True)
class RefResult:
    """The stress on the base ``z = 0`` (cell averages; rows are ``y``, columns ``x``).

    Attributes
    ----------
    x, y : ndarray
        Cell centres, shapes ``(nx,)`` and ``(ny,)``.
    szz, sxz, syz : ndarray
        ``s``, ``tau_x``, ``tau_y`` on the base, shape ``(ny, nx)``.
    weight : float
        The discrete weight: ``rho_g dx dy`` times the sum over cells of the mean material
        column over the cell's sub-points (supports excluded). Equals the base's
        ``sum(szz) dx dy`` plus the supports' vertical forces to rounding.
    support_forces : tuple of (fx, fy, fz)
        One per support: ``(sum tau_x, sum tau_y, sum s) dx dy`` absorbed by it.
    steps : int
        Depth steps taken.
    cell : float
        The cells' side ``dx = dy``.
    """

    x: np.ndarray
    y: np.ndarray
    szz: np.ndarray
    sxz: np.ndarray
    syz: np.ndarray
    weight: float
    support_forces: tuple
    steps: int
    cell: float

    @property
    def base_force(self):
        """``(sum sxz, sum syz, sum szz) dx dy`` over the base."""
        a = self.cell**2
        return (float(self.sxz.sum() * a), float(self.syz.sum() * a), float(self.szz.sum() * a))


# ---------------------------------------------------------------------------- closure
def closure_tensor(eta, mu, mu_t, kappa, n):
    """``M[..., a, b, c]`` with ``sigma_ab = eta s delta_ab + M_abc tau_c`` for fabric ``n``.

    ``n`` has shape ``(..., 2)`` (unit, or zero: then ``sigma_h = eta s I``). ``eta`` is not
    in ``M``; it is taken so that the closure's four constants pass together.

    Examples
    --------
    >>> M = closure_tensor(*FPA30, [1.0, 0.0])  # n = x: s_xx = s + mu t_x, s_xy = kappa t_y
    >>> round(float(M[0, 0, 0]), 6), round(float(M[0, 1, 1]), 6), round(float(M[1, 1, 0]), 6)
    (-1.154701, -0.57735, -1.154701)
    """
    n = np.asarray(n, dtype=float)
    t = np.stack([-n[..., 1], n[..., 0]], axis=-1)
    nn = n[..., :, None] * n[..., None, :]
    tt = t[..., :, None] * t[..., None, :]
    nt = n[..., :, None] * t[..., None, :]
    A = mu * nn + mu_t * tt  # the coefficient of tau_n
    K = kappa * (nt + np.swapaxes(nt, -1, -2))  # the coefficient of tau_t
    return A[..., :, :, None] * n[..., None, None, :] + K[..., :, :, None] * t[..., None, None, :]


class _Coefficients:
    """The flux coefficients and local speeds of one fabric field on the grid.

    ``ce[e]``: shape ``(2, 2, ny, nx)``, ``ce[e][a, c] = M_aec`` (the flux in direction
    ``e`` has components ``(tau_e, sigma_xe, sigma_ye)``); ``lo[e]``, ``hi[e]``: smallest and
    largest eigenvalue of the direction-``e`` flux Jacobian in each cell.
    """

    def __init__(self, eta, mu, mu_t, kappa, n):
        M = closure_tensor(eta, mu, mu_t, kappa, n)  # (ny, nx, 2, 2, 2)
        self.ce, self.lo, self.hi, self.ap, self.am = [], [], [], [], []
        shape = M.shape[:-3]
        for e in (0, 1):
            self.ce.append(np.ascontiguousarray(np.moveaxis(M[..., :, e, :], (-2, -1), (0, 1))))
            J = np.zeros((*shape, 3, 3))
            J[..., 0, 1 + e] = 1.0
            J[..., 1 + e, 0] = eta
            J[..., 1:, 1:] = M[..., :, e, :]
            lam = np.linalg.eigvals(J.reshape(-1, 3, 3))
            scale = max(1.0, float(np.abs(lam).max()))
            if np.abs(lam.imag).max() > 1e-9 * scale:
                raise ValueError(
                    f"the closure (eta, mu, mu_t, kappa) = {(eta, mu, mu_t, kappa)} is not "
                    "hyperbolic for this fabric (complex flux-Jacobian eigenvalues); the depth "
                    "march needs real characteristic speeds"
                )
            lam = np.sort(lam.real, axis=-1).reshape(*shape, 3)
            self.lo.append(lam[..., 0])
            self.hi.append(lam[..., 2])
            # the parts of the Jacobian that go right (A+) and left (A-): at a face against
            # a support only the characteristics leaving the material cross it
            w, V = np.linalg.eig(J)
            w, V = w.real, V.real
            Vi = np.linalg.inv(V)
            Ap = np.einsum("...ij,...j,...jk->...ik", V, np.maximum(w, 0.0), Vi)
            Am = np.einsum("...ij,...j,...jk->...ik", V, np.minimum(w, 0.0), Vi)
            self.ap.append(np.ascontiguousarray(np.moveaxis(Ap, (-2, -1), (0, 1))))
            self.am.append(np.ascontiguousarray(np.moveaxis(Am, (-2, -1), (0, 1))))

    def speed_sum(self):
        """Largest ``max|lambda_x| + max|lambda_y|`` over the cells (for the step)."""
        ax = np.maximum(-self.lo[0], self.hi[0])
        ay = np.maximum(-self.lo[1], self.hi[1])
        return float(np.max(ax + ay))


class _Direction:
    """One direction's flux data, its axis moved last: the cells' coefficients and, per
    face, the central-upwind weights (one-sided speeds a+ >= 0 >= a- of the face's two
    cells)::

        H = (a+ F(q_L) - a- F(q_R) + a+ a- (q_R - q_L)) / (a+ - a-)
    """

    def __init__(self, ce, lo, hi, e, ap, am):
        ax = -1 if e == 0 else -2
        self.e, self.axis = e, ax
        self.ce = np.moveaxis(ce, ax, -1)
        self.ap = np.moveaxis(ap, ax, -1)  # (3, 3, ..., n): the rightward part
        self.am = np.moveaxis(am, ax, -1)
        lo, hi = np.moveaxis(lo, ax, -1), np.moveaxis(hi, ax, -1)
        ap = np.maximum(np.maximum(hi[..., :-1], hi[..., 1:]), 0.0)
        am = np.minimum(np.minimum(lo[..., :-1], lo[..., 1:]), 0.0)
        span = np.where(ap > am, ap - am, 1.0)  # eta > 0 gives speeds of both signs
        self.wl, self.wr, self.wd = ap / span, -am / span, ap * am / span
        # the walls: a cell against its mirror image sees the symmetric speed max|lambda|
        self.a0 = np.maximum(-lo[..., 0], hi[..., 0])
        self.a1 = np.maximum(-lo[..., -1], hi[..., -1])
        self.mirror = np.ones((3, 1, 1))
        self.mirror[1 + e] = -1.0


def _directions(ce, lo, hi, ap, am):
    return tuple(_Direction(ce[e], lo[e], hi[e], e, ap[e], am[e]) for e in (0, 1))


class _Fabric:
    """The fabric at each depth: the grain at height z in a cell belongs to the first pour
    whose surface (at the cell centre) rises above z; above the surface, to the pour that
    built it."""

    def __init__(self, coefficients, surfaces=None, top_owner=None):
        self.coefficients = coefficients  # one _Coefficients per pour
        self.surfaces = surfaces  # (K, ny, nx) surface after each pour, at the cell centres
        self.top_owner = top_owner
        self._stacks = {
            name: [np.stack([getattr(c, name)[e] for c in coefficients]) for e in (0, 1)]
            for name in ("ce", "lo", "hi", "ap", "am")
        }
        self._owner = None
        self._state = None
        if len(coefficients) == 1:
            c = coefficients[0]
            self._state = _directions(c.ce, c.lo, c.hi, c.ap, c.am)

    def at(self, z):
        """The two ``_Direction``s for the grains at height ``z``."""
        K = len(self.coefficients)
        if K == 1:
            return self._state
        owner = np.sum(self.surfaces <= z, axis=0)
        owner = np.where(owner == K, self.top_owner, owner)
        if self._owner is not None and np.array_equal(owner, self._owner):
            return self._state

        def pick(P):
            return np.take_along_axis(P, owner.reshape((1,) * (P.ndim - 2) + owner.shape), 0)[0]

        ce, lo, hi, ap, am = (
            [pick(P) for P in self._stacks[name]] for name in ("ce", "lo", "hi", "ap", "am")
        )
        self._owner, self._state = owner, _directions(ce, lo, hi, ap, am)
        return self._state


# ---------------------------------------------------------------------------- the scheme
def _minmod(a, b):
    return (0.5 * (np.sign(a) + np.sign(b))) * np.minimum(np.abs(a), np.abs(b))


def _mc(a, b):
    m = np.minimum(np.minimum(np.abs(a), np.abs(b)) * 2.0, np.abs(a + b) * 0.5)
    return (0.5 * (np.sign(a) + np.sign(b))) * m


_LIMITERS = {"minmod": _minmod, "mc": _mc}


def _flux(Q, ce, eta, e):
    """The direction-``e`` flux ``(tau_e, sigma_xe, sigma_ye)`` of states ``Q`` (3, ...)."""
    out = np.empty_like(Q)
    out[0] = Q[1 + e]
    for a in (0, 1):
        out[1 + a] = ce[a, 0] * Q[1] + ce[a, 1] * Q[2]
    out[1 + e] += eta * Q[0]
    return out


def _divergence(q, D, eta, d, limiter, boxed=None):
    """``-(H_{i+1/2} - H_{i-1/2}) / d`` along direction ``D.e``, mirror walls at both ends.
    ``boxed``: the cells inside a support at this step (or None); at a face between one of
    them and a cell outside, the flux is the outside cell's characteristic flux into the
    support (``A- q`` or ``A+ q`` of its reconstructed face state): nothing comes out of a
    support."""
    e = D.e
    qv = np.moveaxis(q, D.axis, -1)
    n = qv.shape[-1]
    # slopes; beyond each wall the cell's mirror image (tau_e reversed)
    diff = np.empty(qv.shape[:-1] + (n + 1,))
    diff[..., 1:-1] = qv[..., 1:] - qv[..., :-1]
    diff[..., 0] = (1.0 - D.mirror[..., 0]) * qv[..., 0]
    diff[..., -1] = (D.mirror[..., 0] - 1.0) * qv[..., -1]
    half = 0.5 * limiter(diff[..., :-1], diff[..., 1:])
    qp = qv + half  # each cell's state at its face on the + side
    qm = qv - half
    Fp = _flux(qp, D.ce, eta, e)
    Fm = _flux(qm, D.ce, eta, e)
    H = np.zeros(qv.shape[:-1] + (n + 1,))
    H[..., 1:-1] = D.wl * Fp[..., :-1] + D.wr * Fm[..., 1:] + D.wd * (qm[..., 1:] - qp[..., :-1])
    # a wall face (a cell against its image) carries no s and no tangential-shear flux
    H[1 + e, ..., 0] = Fm[1 + e, ..., 0] - D.a0 * qm[1 + e, ..., 0]
    H[1 + e, ..., -1] = Fp[1 + e, ..., -1] + D.a1 * qp[1 + e, ..., -1]
    if boxed is not None:
        b = np.moveaxis(boxed, D.axis, -1)  # (ny, nx): D.axis counts from the end
        left = b[..., :-1] & ~b[..., 1:]  # support on the left of the face, material right
        right = ~b[..., :-1] & b[..., 1:]
        inner = H[..., 1:-1]
        if left.any():
            qR = qm[..., 1:]
            am = D.am[..., 1:]
            out = np.einsum("ij...,j...->i...", am, qR)
            inner[:, left] = out[:, left]
        if right.any():
            qL = qp[..., :-1]
            ap = D.ap[..., :-1]
            out = np.einsum("ij...,j...->i...", ap, qL)
            inner[:, right] = out[:, right]
    return np.moveaxis((H[..., :-1] - H[..., 1:]) / d, -1, D.axis)


def _rhs(q, state, eta, d, limiter, boxed=None):
    return _divergence(q, state[0], eta, d, limiter, boxed) + _divergence(
        q, state[1], eta, d, limiter, boxed
    )


def _march(q, fabric, levels, d, limiter, eta, source=None, supports=()):
    """Heun steps from height ``levels[0]`` down to ``levels[-1]``. ``source(z0, z1)``: the
    weight per unit area in (z1, z0), per cell, added whole in both stages (so each step
    adds exactly it). ``supports``: ``(mask, zmin, zmax)`` per support. Returns q and the
    ``(tau_x, tau_y, s)`` sums each support absorbed."""
    absorbed = [np.zeros(3) for _ in supports]
    for z0, z1 in zip(levels[:-1], levels[1:]):
        dz = z0 - z1
        src = source(z0, z1) if source is not None else None
        hit = [k for k, (_, lo, hi) in enumerate(supports) if z1 < hi and z0 > lo]
        for k in hit:
            # the step lies inside the support's height range (its top and bottom are
            # levels): its cells are empty from the start, what reached its top is its load
            m = supports[k][0]
            absorbed[k] += q[(1, 2, 0), :][:, m].sum(axis=1)
            q[:, m] = 0.0
        boxed = None
        for k in hit:
            boxed = supports[k][0] if boxed is None else boxed | supports[k][0]
        q1 = q + dz * _rhs(q, fabric.at(z0), eta, d, limiter, boxed)
        if src is not None:
            q1[0] += src
        for k in hit:
            # emptied here, this stage's content enters the step's average with weight 1/2
            m = supports[k][0]
            absorbed[k] += 0.5 * q1[(1, 2, 0), :][:, m].sum(axis=1)
            q1[:, m] = 0.0
        q2 = q1 + dz * _rhs(q1, fabric.at(z1), eta, d, limiter, boxed)
        if src is not None:
            q2[0] += src
        q = 0.5 * (q + q2)
        for k in hit:
            m = supports[k][0]
            absorbed[k] += q[(1, 2, 0), :][:, m].sum(axis=1)
            q[:, m] = 0.0
    return q, absorbed


# ---------------------------------------------------------------------------- geometry
def _grid(extent, cells):
    xmin, xmax, ymin, ymax = (float(v) for v in extent)
    Lx, Ly = xmax - xmin, ymax - ymin
    if not (Lx > 0 and Ly > 0):
        raise ValueError(
            f"extent {extent} must be (xmin, xmax, ymin, ymax) with xmax > xmin, ymax > ymin"
        )
    d = max(Lx, Ly) / int(cells)
    nx, ny = round(Lx / d), round(Ly / d)
    if abs(nx * d - Lx) > 1e-9 * d or abs(ny * d - Ly) > 1e-9 * d:
        raise ValueError(
            f"extent {extent} with {cells} cells on its longer side: the shorter side "
            f"({min(Lx, Ly)}) is not a whole number of cells of side {d}; choose cells so "
            "that it is (square cells)"
        )
    x = xmin + d * (np.arange(nx) + 0.5)
    y = ymin + d * (np.arange(ny) + 0.5)
    return x, y, d


def _source_distance(source, X, Y):
    """Distance from (X, Y) to a point or polyline source and the unit vector away from its
    nearest point (zero where the distance is zero)."""
    S = np.asarray(source, dtype=float)
    if S.ndim == 1:
        S = S[None, :]
    if S.ndim != 2 or S.shape[1] != 2 or len(S) == 0:
        raise ValueError(f"a source must be (x, y) or a list of (x, y) vertices, not {source!r}")
    best = np.full(np.shape(X), np.inf)
    px = np.zeros(np.shape(X))
    py = np.zeros(np.shape(X))
    segs = [(S[0], S[0])] if len(S) == 1 else list(zip(S[:-1], S[1:]))
    for P, Q in segs:
        ex, ey = Q - P
        ll = ex * ex + ey * ey
        u = 0.0 if ll == 0 else np.clip(((X - P[0]) * ex + (Y - P[1]) * ey) / ll, 0.0, 1.0)
        cx, cy = P[0] + u * ex, P[1] + u * ey
        d2 = (X - cx) ** 2 + (Y - cy) ** 2
        closer = d2 < best
        best = np.where(closer, d2, best)
        px = np.where(closer, cx, px)
        py = np.where(closer, cy, py)
    dist = np.sqrt(best)
    with np.errstate(invalid="ignore", divide="ignore"):
        n = np.stack([(X - px) / dist, (Y - py) / dist], axis=-1)
    n[dist == 0] = 0.0
    return dist, n


def _check_options(eta, cells, cfl, limiter):
    if limiter not in _LIMITERS:
        raise ValueError(f"limiter must be one of {sorted(_LIMITERS)}, not {limiter!r}")
    if not eta > 0:
        raise ValueError(f"eta = {eta}: the depth march needs eta > 0 (speeds of both signs)")
    if int(cells) != cells or cells < 2:
        raise ValueError(f"cells must be a whole number >= 2, not {cells!r}")
    if not 0 < cfl <= 0.5:
        raise ValueError(f"cfl = {cfl}: take 0 < cfl <= 0.5 (0.4 is the tested default)")


def _check_supports(supports):
    boxes = [tuple(float(v) for v in b) for b in supports]
    for b in boxes:
        if len(b) != 6 or not (b[3] > b[0] and b[4] > b[1] and b[5] > b[2]):
            raise ValueError(
                f"a support is (xmin, ymin, zmin, xmax, ymax, zmax) with each max "
                f"above its min, not {b}"
            )
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            if all(min(a[k + 3], b[k + 3]) > max(a[k], b[k]) for k in range(3)):
                raise ValueError(f"supports {a} and {b} overlap; merge them into one")
    return boxes


# ---------------------------------------------------------------------------- public API
def reference_heap(
    eta,
    mu,
    mu_t,
    kappa,
    tan_phi,
    pours,
    *,
    extent,
    cells,
    top=None,
    supports=(),
    rho_g=1.0,
    cfl=0.4,
    limiter="mc",
    subsamples=4,
):
    """Stress on the base of a heap poured by a history of sources (see the module).

    Parameters
    ----------
    eta, mu, mu_t, kappa : float
        The 3D closure's constants (``FPA30`` for FPA at 30 deg).
    tan_phi : float
        Slope of the flanks.
    pours : sequence of (source, height)
        In pouring order; ``source`` is a point ``(x, y)`` or a polyline ``[(x, y), ...]``.
        Pour ``k`` builds ``h_k = height - dist(., source) tan_phi`` where it exceeds the
        surface; its grains' fabric points away from the source's nearest point.
    extent : (xmin, xmax, ymin, ymax)
        The plan grid; its sides are mirror planes (hold the heap, or be its symmetry planes).
    cells : int
        Cells along the longer side (square cells; the shorter side must be a whole number).
    top : float, optional
        Material above ``z = top`` removed (the fabric is kept).
    supports : sequence of (xmin, ymin, zmin, xmax, ymax, zmax)
        Rigid boxes without material (not overlapping); they absorb what flows in.
    rho_g : float
        Unit weight.
    cfl : float
        ``dzeta = cfl * dx / max(max|lambda_x| + max|lambda_y|)``.
    limiter : {'minmod', 'mc'}
        Slope limiter of the reconstruction.
    subsamples : int
        Sub-points per cell side for the weight (``subsamples**2`` per cell).

    Returns
    -------
    RefResult

    Examples
    --------
    >>> import math
    >>> r = reference_heap(*FPA30, math.tan(math.radians(30)), [((0.0, 0.0), 1.0)],
    ...                    extent=(-2, 2, -2, 2), cells=16)
    >>> abs(r.base_force[2] - r.weight) < 1e-12 * r.weight
    True
    """
    _check_options(eta, cells, cfl, limiter)
    pours = list(pours)
    if not pours:
        raise ValueError("pours is empty: give at least one (source, height)")
    x, y, d = _grid(extent, cells)
    X, Y = np.meshgrid(x, y)
    m = int(subsamples)
    off = d * ((np.arange(m) + 0.5) / m - 0.5)
    XS = np.broadcast_to(X[..., None, None] + off[None, :], (*X.shape, m, m)).reshape(*X.shape, -1)
    YS = np.broadcast_to(Y[..., None, None] + off[:, None], (*X.shape, m, m)).reshape(*X.shape, -1)

    coefficients, centre_h, sub_h = [], [], []
    for source, height in pours:
        dist, n = _source_distance(source, X, Y)
        coefficients.append(_Coefficients(eta, mu, mu_t, kappa, n))
        centre_h.append(float(height) - dist * tan_phi)
        sub_h.append(float(height) - _source_distance(source, XS, YS)[0] * tan_phi)
    centre_h = np.stack(centre_h)
    surfaces = np.maximum.accumulate(np.maximum(centre_h, 0.0), axis=0)
    top_owner = np.argmax(centre_h, axis=0)
    fabric = _Fabric(coefficients, surfaces, top_owner)

    hsub = np.maximum(np.max(np.stack(sub_h), axis=0), 0.0)  # (ny, nx, m*m)
    H = max(float(h) for _, h in pours)
    if top is not None:
        hsub = np.minimum(hsub, float(top))
        H = min(H, float(top))
    if H <= 0:
        raise ValueError("no material: every pour's height (and top) is at or below the base")

    boxes = _check_supports(supports)
    # per sub-point, the material length below z: clip(z, 0, h) minus the supports in it
    box_sub = [((XS >= b[0]) & (XS <= b[3]) & (YS >= b[1]) & (YS <= b[4])) for b in boxes]
    boxed = np.zeros(X.shape, bool)
    for s in box_sub:
        boxed |= s.any(axis=-1)

    def below(z, h, ins):
        out = np.clip(z, 0.0, h)
        for b, s in zip(boxes, ins):
            out = out - s * np.maximum(np.minimum(np.minimum(z, h), b[5]) - max(b[2], 0.0), 0.0)
        return out

    hmin, hmax = hsub.min(axis=-1), hsub.max(axis=-1)

    def source(z0, z1):
        inc = np.where(hmin >= z0, z0 - z1, 0.0)
        act = ((hmin < z0) & (hmax > z1)) | boxed
        if act.any():
            h, ins = hsub[act], [s[act] for s in box_sub]
            inc[act] = np.mean(below(z0, h, ins) - below(z1, h, ins), axis=-1)
        return rho_g * inc

    weight = rho_g * d * d * float(np.sum(np.mean(below(H, hsub, box_sub), axis=-1)))

    support_cells = [
        ((X >= b[0]) & (X <= b[3]) & (Y >= b[1]) & (Y <= b[4]), b[2], b[5]) for b in boxes
    ]
    speed = max(c.speed_sum() for c in coefficients)
    steps = max(1, math.ceil(H * speed / (cfl * d)))
    levels = H * (1.0 - np.arange(steps + 1) / steps)
    levels[-1] = 0.0
    # the supports' tops and bottoms are levels too: every step lies wholly inside or
    # wholly outside a support's height range
    cuts = [z for b in boxes for z in (b[2], b[5]) if 0.0 < z < H]
    levels = np.unique(np.concatenate([levels, cuts]))[::-1]
    q = np.zeros((3, *X.shape))
    q, absorbed = _march(
        q, fabric, levels, d, _LIMITERS[limiter], float(eta), source, support_cells
    )
    forces = tuple(tuple(float(v) * d * d for v in a) for a in absorbed)
    return RefResult(x, y, q[0], q[1], q[2], weight, forces, steps, d)


def reference_layer_load(
    eta,
    mu,
    mu_t,
    kappa,
    n_field,
    load,
    thickness,
    extent,
    cells,
    *,
    cfl=0.4,
    limiter="mc",
    subsamples=3,
):
    """Stress on the base of a weightless flat slab ``0 <= z <= thickness`` loaded on top.

    ``s = load(x, y)``, ``tau = 0`` at the top; the fabric ``n_field`` is a constant
    direction ``(nx, ny)`` or a callable ``(x, y) -> (nx, ny)`` (evaluated at the cell
    centres; normalised, zero allowed). The initial cell averages of the load use
    ``subsamples**2`` Gauss-Legendre points per cell. Sides: mirror planes.

    Returns
    -------
    RefResult
        ``weight`` is the load's total ``sum(p) dx dy``; no supports.

    Examples
    --------
    >>> import numpy as np
    >>> r = reference_layer_load(1.0, 0.0, 0.0, 0.0, (1.0, 0.0),
    ...                          lambda x, y: np.exp(-(x * x + y * y) / 0.09), 0.3,
    ...                          (-1, 1, -1, 1), 32)
    >>> abs(r.base_force[2] - r.weight) < 1e-13
    True
    """
    _check_options(eta, cells, cfl, limiter)
    if not callable(load):
        raise TypeError(f"load must be a callable (x, y) -> p, not {type(load).__name__}")
    x, y, d = _grid(extent, cells)
    X, Y = np.meshgrid(x, y)
    if callable(n_field):
        nxf, nyf = n_field(X, Y)
        n = np.stack(np.broadcast_arrays(np.asarray(nxf, float), np.asarray(nyf, float)), -1)
    else:
        n = np.broadcast_to(np.asarray(n_field, dtype=float), (*X.shape, 2)).copy()
    norm = np.hypot(n[..., 0], n[..., 1])
    n = np.where(norm[..., None] > 0, n / np.where(norm > 0, norm, 1.0)[..., None], 0.0)
    fabric = _Fabric([_Coefficients(eta, mu, mu_t, kappa, n)])
    g, w = np.polynomial.legendre.leggauss(int(subsamples))
    p = np.zeros(X.shape)
    for gi, wi in zip(g, w):
        for gj, wj in zip(g, w):
            p += 0.25 * wi * wj * np.asarray(load(X + 0.5 * d * gi, Y + 0.5 * d * gj), float)
    q = np.zeros((3, *X.shape))
    q[0] = p
    speed = fabric.coefficients[0].speed_sum()
    L = float(thickness)
    steps = max(1, math.ceil(L * speed / (cfl * d)))
    levels = L * (1.0 - np.arange(steps + 1) / steps)
    levels[-1] = 0.0
    q, _ = _march(q, fabric, levels, d, _LIMITERS[limiter], float(eta))
    return RefResult(x, y, q[0], q[1], q[2], float(p.sum() * d * d), (), steps, d)


def poisson_bcc(load_fn, load_grad_fn, c, depth, x, y, *, n_theta=48, n_omega=96, chunk=4096):
    """Exact BCC stress ``s`` at depth ``depth`` below a loaded half-space (Poisson's formula).

    Solves ``d_zeta^2 s = c^2 lap s``, ``s(0) = p``, ``d_zeta s(0) = 0`` (2+1 wave equation)::

        s(x, zeta) = d_zeta [ 1/(2 pi c) int_{|y| < c zeta} p(x - y) / sqrt(c^2 zeta^2 - |y|^2) dy ]

    With ``y = c zeta sin(theta) (cos w, sin w)`` the kernel's singularity goes and,
    differentiating under the integral,
    ``s = 1/(2 pi) int_0^{2 pi} int_0^{pi/2} [p(X) - c zeta sin(theta) w . grad p(X)]
    sin(theta) dtheta dw`` with ``X = x - c zeta sin(theta) w``: Gauss-Legendre in theta,
    the periodic trapezoidal rule in w.

    Parameters
    ----------
    load_fn, load_grad_fn : callable
        ``p(X, Y)`` and ``(p_x, p_y)(X, Y)``, vectorised.
    c : float
        Wave speed (``sqrt(eta)`` for BCC).
    depth : float
    x, y : array_like
        Points (broadcast together).

    Examples
    --------
    >>> import numpy as np
    >>> p = lambda X, Y: np.exp(-X * X)  # a plane load: d'Alembert
    >>> dp = lambda X, Y: (-2 * X * np.exp(-X * X), 0 * X)
    >>> s = poisson_bcc(p, dp, 1.0, 0.5, 0.3, 0.0)
    >>> bool(abs(s - 0.5 * (np.exp(-0.04) + np.exp(-0.64))) < 1e-12)
    True
    """
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    shape = x.shape
    x, y = x.ravel(), y.ravel()
    g, w = np.polynomial.legendre.leggauss(int(n_theta))
    th = 0.25 * math.pi * (g + 1.0)
    wth = 0.25 * math.pi * w
    om = 2.0 * math.pi * np.arange(int(n_omega)) / int(n_omega)
    rad = c * depth * np.sin(th)
    DX = (rad[:, None] * np.cos(om)[None, :]).ravel()
    DY = (rad[:, None] * np.sin(om)[None, :]).ravel()
    W = np.repeat(wth * np.sin(th), int(n_omega)) / int(n_omega)  # 1/(2 pi) * 2 pi / n_omega
    out = np.empty(x.size)
    for i in range(0, x.size, chunk):
        Xq = x[i : i + chunk, None] - DX[None, :]
        Yq = y[i : i + chunk, None] - DY[None, :]
        p = np.asarray(load_fn(Xq, Yq), float)
        gx, gy = load_grad_fn(Xq, Yq)
        f = p - (DX[None, :] * np.asarray(gx, float) + DY[None, :] * np.asarray(gy, float))
        out[i : i + chunk] = f @ W
    return out.reshape(shape)
