"""The 3D closure of a heap: a linear medium oriented by the fabric's horizontal vector.

At each point of a heap the fabric has a horizontal unit vector ``n`` (outward: away from
the source that poured the grain) and ``t = z x n``. With ``tau = (sxz, syz)``,
``tau_n = n . tau`` and ``tau_t = t . tau``, the horizontal stresses are::

    sigma_h = eta s I + mu tau_n n(x)n + mu_t tau_n t(x)t + kappa tau_t (n(x)t + t(x)n)

with ``s = szz``. ``(eta, mu)`` are the 2D closure's values on the right of a normal pile
(:class:`~raypile.Medium`: ``sxx = eta szz + mu sxz``), ``mu_t`` the hoop coupling and
``kappa`` the cross coupling. The exact reductions:

* a ridge (``n = +-x``, nothing depends on ``y``) is the 2D medium of each side;
* a cone (``n`` radial, ``tau_t = 0``): ``srr = eta s + mu srz`` and
  ``scc = eta s + mu_t srz``, the secondary closure D3 with ``mu~ = mu_t`` (D1 when
  ``mu_t = mu``);
* BCC (``mu = mu_t = kappa = 0``): ``d2 s/d zeta2 = eta lap s``, the 2+1 wave equation.

Marched in depth ``zeta`` (down), ``u = (s, tau_x, tau_y)`` obeys
``d_zeta u + A_x d_x u + A_y d_y u = (rho g, 0, 0)`` for a fixed ``n``. The march needs real
characteristic speeds for every horizontal direction ``k``; with ``k`` at angle ``theta``
to ``n`` (``k_n = cos theta``, ``k_t = sin theta``) the flux matrix on ``(s, tau_n,
tau_t)`` is::

    [[0,          k_n,        k_t      ],
     [eta k_n,    mu k_n,     kappa k_t],
     [eta k_t,    mu_t k_t,   kappa k_n]]

:class:`Medium3D` refuses parameters for which some direction has complex speeds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.errors import InputTypeError, InvalidInputError
from ..core.validation import real_scalar
from .closure import Closure, is_plain_osl
from .secondary import D1, D2, D3, Secondary

__all__ = ["Medium3D", "flux_matrix", "medium3d_of"]

#: directions sampled (over half a turn: ``A(-k) = -A(k)``) to check hyperbolicity
_DIRECTIONS = 2881
#: two speeds closer than this (relative to the largest) count as one: the medium is then
#: checked for a complete set of eigenvectors
_DEGENERATE = 1e-9


def flux_matrix(eta, mu, mu_t, kappa, theta):
    """The flux matrix ``A(k)`` on ``(s, tau_n, tau_t)`` for directions at ``theta`` (radians)
    to ``n``, shape ``theta.shape + (3, 3)``."""
    kn, kt = np.cos(theta), np.sin(theta)
    z = np.zeros_like(kn)
    return np.stack(
        [
            np.stack([z, kn, kt], -1),
            np.stack([eta * kn, mu * kn, kappa * kt], -1),
            np.stack([eta * kt, mu_t * kt, kappa * kn], -1),
        ],
        -2,
    )


@dataclass(frozen=True)
class Medium3D:
    """A linear 3D closure ``sigma_h(s, tau; n)`` (see the module docstring).

    Parameters
    ----------
    eta : float
        ``sxx/szz`` where there is no shear (> 0).
    mu : float
        Coupling of the normal stress along ``n`` to the shear along ``n`` (the 2D
        closure's ``mu`` on the right of a normal pile; FPA at 30 degrees: ``-2/sqrt(3)``).
    mu_t : float, optional
        Hoop coupling: the normal stress along ``t`` per unit shear along ``n``. Default
        ``mu`` (a cone then has the secondary closure D1).
    kappa : float, optional
        Cross coupling: the ``n``-``t`` shear per unit shear along ``t``. Default ``mu/2``.
    phi_deg : float, optional
        Angle of repose (degrees) of the grains, the slope of every pour. Default: the
        angle for which ``(eta, mu)`` lies on the incipient-failure line of the paper,
        ``eta = (1 - mu tan phi) / (1 + 2 tan^2 phi)`` (the free surface of a pile at repose
        is at incipient failure), as :class:`~raypile.OSL` requires of a normal pile.

    Attributes
    ----------
    speeds : tuple of float
        ``(smallest, largest)`` characteristic speed ``d x_k / d zeta`` over all
        horizontal directions (the march's Courant number uses the largest magnitude).

    Raises
    ------
    InvalidInputError
        ``eta <= 0``, non-finite parameters, no angle of repose, or parameters for which
        the depth march is not hyperbolic (complex characteristic speeds for some
        horizontal direction; the message names the direction and the speeds).

    Examples
    --------
    FPA at 30 degrees with the default couplings, and the same medium from the closure:

    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> m = rp.Medium3D(fpa.eta, fpa.mu)
    >>> round(m.mu_t, 6), round(m.kappa, 6), round(m.phi_deg, 9)
    (-1.154701, -0.57735, 30.0)
    >>> [round(v, 4) for v in m.speeds]  # over all horizontal directions
    [-1.7982, 1.7982]
    >>> rp.Medium3D.of(fpa, secondary="D1")
    Medium3D(eta=1, mu=-1.1547, mu_t=-1.1547, kappa=-0.57735, phi_deg=30)

    A cross coupling too strong for the march is refused:

    >>> rp.Medium3D(1.0, -1.1547, kappa=3.0)
    Traceback (most recent call last):
    ...
    raypile.core.errors.InvalidInputError: Medium3D(eta=1, ..., kappa=3, ...) is not hyperbolic: ...
    """

    eta: float
    mu: float
    mu_t: float | None = None
    kappa: float | None = None
    phi_deg: float | None = None

    def __post_init__(self):
        eta = real_scalar(self.eta, "eta")
        mu = real_scalar(self.mu, "mu")
        mu_t = mu if self.mu_t is None else real_scalar(self.mu_t, "mu_t")
        kappa = 0.5 * mu if self.kappa is None else real_scalar(self.kappa, "kappa")
        if not eta > 0:
            raise InvalidInputError(
                f"eta = {eta!r} must be positive: with eta <= 0 the characteristics of an "
                "unsheared state lean the same way and stress cannot be marched down."
            )
        for name, v in (("eta", eta), ("mu", mu), ("mu_t", mu_t), ("kappa", kappa)):
            object.__setattr__(self, name, float(v))
        if self.phi_deg is None:
            object.__setattr__(self, "phi_deg", self._repose_deg())
        else:
            phi = real_scalar(self.phi_deg, "phi_deg")
            if not 0.0 < phi < 90.0:
                raise InvalidInputError(
                    f"phi_deg = {phi!r} must lie strictly between 0 and 90 degrees."
                )
            object.__setattr__(self, "phi_deg", float(phi))
        object.__setattr__(self, "speeds", self._check_hyperbolic())

    def __repr__(self):
        return (
            f"Medium3D(eta={self.eta:.6g}, mu={self.mu:.6g}, mu_t={self.mu_t:.6g}, "
            f"kappa={self.kappa:.6g}, phi_deg={self.phi_deg:.6g})"
        )

    @classmethod
    def of(cls, closure, secondary=None, *, mu_tilde=None, kappa=None) -> Medium3D:
        """The medium of a linear closure (see :func:`medium3d_of`)."""
        return medium3d_of(closure, secondary, mu_tilde=mu_tilde, kappa=kappa)

    @property
    def tan_phi(self) -> float:
        return math.tan(math.radians(self.phi_deg))

    def _repose_deg(self) -> float:
        # eta (1 + 2 t^2) = 1 - mu t: the larger positive root
        a, b, c = 2.0 * self.eta, self.mu, self.eta - 1.0
        disc = b * b - 4.0 * a * c
        roots = [] if disc < 0 else [(-b + s * math.sqrt(disc)) / (2.0 * a) for s in (1, -1)]
        roots = [t for t in roots if t > 0.0]
        if not roots:
            raise InvalidInputError(
                f"Medium3D(eta={self.eta:.6g}, mu={self.mu:.6g}) lies on the incipient-failure "
                "line eta = (1 - mu tan phi)/(1 + 2 tan^2 phi) for no angle of repose phi: "
                "give phi_deg= (the slope of the pours) explicitly."
            )
        return math.degrees(math.atan(max(roots)))

    def _check_hyperbolic(self):
        th = np.linspace(0.0, np.pi, _DIRECTIONS)
        A = flux_matrix(self.eta, self.mu, self.mu_t, self.kappa, th)
        lam = np.linalg.eigvals(A)
        scale = max(1.0, float(np.max(np.abs(lam))))
        imag = np.max(np.abs(lam.imag), axis=1)
        bad = np.flatnonzero(imag > 1e-10 * scale)
        if bad.size:
            k = int(bad[np.argmax(imag[bad])])
            lk = np.sort_complex(lam[k])
            raise InvalidInputError(
                f"{self!r} is not hyperbolic: for the horizontal direction at "
                f"{math.degrees(th[k]):.3g} degrees to the fabric vector n the characteristic "
                f"speeds are complex ({', '.join(f'{v.real:.4g}{v.imag:+.4g}i' for v in lk)}), "
                "so the depth march cannot carry it (a stress perturbation would grow without "
                "bound with depth). Reduce |kappa| or |mu_t - mu|, or use the defaults "
                "(mu_t = mu, kappa = mu/2)."
            )
        lam = np.sort(lam.real, axis=1)
        if not (np.all(lam[:, 0] < 0.0) and np.all(lam[:, 2] > 0.0)):
            k = int(np.flatnonzero(~((lam[:, 0] < 0) & (lam[:, 2] > 0)))[0])
            raise InvalidInputError(
                f"{self!r}: for the horizontal direction at {math.degrees(th[k]):.3g} degrees "
                "to n all characteristic speeds lean the same way "
                f"({', '.join(f'{v:.4g}' for v in lam[k])}), so a point weight cannot be "
                "carried down without net shear."
            )
        # repeated speeds need a complete set of eigenvectors
        gaps = np.diff(lam, axis=1)
        close = np.flatnonzero(np.min(gaps, axis=1) < _DEGENERATE * scale)
        for k in close:
            _, vec = np.linalg.eig(A[k])
            if abs(np.linalg.det(vec)) < 1e-8:
                raise InvalidInputError(
                    f"{self!r} is not strictly hyperbolic: for the horizontal direction at "
                    f"{math.degrees(th[k]):.3g} degrees to n two characteristic speeds meet "
                    "without a full set of characteristic directions. Change kappa or mu_t "
                    "slightly."
                )
        return float(lam[:, 0].min()), float(lam[:, 2].max())

    @property
    def cross_coupled(self) -> bool:
        """Whether ``kappa`` is not 0 (beyond ``1e-12`` of ``|mu|``, or of 1): then shear
        gathers on lines where the fabric turns over (docs/heaps.rst, "Ridge lines and the
        line of shear")."""
        return abs(float(self.kappa)) > 1e-12 * max(abs(float(self.mu)), 1.0)

    @property
    def max_speed(self) -> float:
        """The largest ``|d x_k / d zeta|`` over all horizontal directions."""
        return max(-self.speeds[0], self.speeds[1])

    def horizontal(self, s, tx, ty, nx, ny):
        """``(sxx, syy, sxy)`` of the closure at ``s``, ``tau = (tx, ty)`` and fabric
        ``n = (nx, ny)`` (arrays that broadcast; ``n = 0`` gives ``eta s I``)."""
        t_x, t_y = -ny, nx
        tn = nx * tx + ny * ty
        tt = t_x * tx + t_y * ty
        es = self.eta * s
        sxx = (
            es
            + self.mu * tn * nx * nx
            + self.mu_t * tn * t_x * t_x
            + 2 * self.kappa * tt * nx * t_x
        )
        syy = (
            es
            + self.mu * tn * ny * ny
            + self.mu_t * tn * t_y * t_y
            + 2 * self.kappa * tt * ny * t_y
        )
        sxy = (
            self.mu * tn * nx * ny
            + self.mu_t * tn * t_x * t_y
            + self.kappa * tt * (nx * t_y + t_x * ny)
        )
        return sxx, syy, sxy

    def jacobians(self, nx, ny):
        """Flux matrices ``(A_x, A_y)`` on ``(s, tau_x, tau_y)`` at fabric ``n = (nx, ny)``,
        each of shape ``nx.shape + (3, 3)``: ``F_x = A_x u = (tau_x, sxx, sxy)`` and
        ``F_y = A_y u = (tau_y, sxy, syy)``."""
        nx, ny = np.broadcast_arrays(np.asarray(nx, float), np.asarray(ny, float))
        one, zero = np.ones_like(nx), np.zeros_like(nx)
        cols = []
        for tx, ty in ((one, zero), (zero, one)):  # d sigma_h / d tau_a
            cols.append(self.horizontal(zero, tx, ty, nx, ny))
        (xx_x, yy_x, xy_x), (xx_y, yy_y, xy_y) = cols
        e = self.eta * one
        Ax = np.stack(
            [
                np.stack([zero, one, zero], -1),
                np.stack([e, xx_x, xx_y], -1),
                np.stack([zero, xy_x, xy_y], -1),
            ],
            -2,
        )
        Ay = np.stack(
            [
                np.stack([zero, zero, one], -1),
                np.stack([zero, xy_x, xy_y], -1),
                np.stack([e, yy_x, yy_y], -1),
            ],
            -2,
        )
        return Ax, Ay


def medium3d_of(closure, secondary=None, *, mu_tilde=None, kappa=None) -> Medium3D:
    """The :class:`Medium3D` of a closure: a :class:`Medium3D` as it is, or a linear OSL
    closure (OSL, BCC, FPA) with ``mu_t`` from the secondary closure (``None`` or D1:
    ``mu_t = mu``; D3: ``mu_t = mu~``) and ``kappa`` (default ``mu/2``)."""
    if isinstance(closure, Medium3D):
        if secondary is not None or mu_tilde is not None or kappa is not None:
            raise InvalidInputError(
                "a Medium3D already fixes mu_t and kappa: give secondary=, mu_tilde= and "
                "kappa= only with a closure (rp.FPA, rp.BCC, rp.OSL)."
            )
        return closure
    if not isinstance(closure, Closure):
        raise InputTypeError(
            f"a heap takes a closure (rp.FPA(sand), rp.BCC(sand), rp.OSL(sand, ...)) or an "
            f"rp.Medium3D, got {type(closure).__name__}."
        )
    if not is_plain_osl(closure):
        raise InvalidInputError(
            f"{getattr(closure, 'name', type(closure).__name__)} is not a linear closure: "
            "the 3D march of a heap takes linear closures (OSL, BCC, FPA with fixed axes) or "
            "an rp.Medium3D. Use Pile or Cone for non-linear closures."
        )
    m = closure.right_medium
    if isinstance(secondary, str):
        key = secondary.strip().upper()
        if key == "D1":
            secondary = D1()
        elif key == "D2":
            secondary = D2()
        elif key == "D3":
            if mu_tilde is None:
                raise InvalidInputError(
                    "secondary='D3' needs mu_tilde= (the hoop coupling mu_t of the heap)."
                )
            secondary = D3(mu_tilde)
        else:
            raise InvalidInputError(
                f"secondary = {secondary!r}: a heap takes 'D1' (mu_t = mu) or 'D3' with "
                "mu_tilde= (mu_t = mu~), or rp.D1() / rp.D3(mu_tilde)."
            )
    elif mu_tilde is not None and secondary is None:
        secondary = D3(mu_tilde)
    if secondary is None or isinstance(secondary, D1):
        mu_t = m.mu
    elif isinstance(secondary, D3):
        mu_t = secondary.mu_tilde
    elif isinstance(secondary, D2):
        raise InvalidInputError(
            "D2 (Haar-von Karman) is not linear in the shear: the heap's 3D closure is "
            "linear. Use 'D1' (mu_t = mu) or D3(mu_tilde) (mu_t = mu~)."
        )
    elif isinstance(secondary, Secondary):
        raise InvalidInputError(
            f"{secondary!r}: a heap takes D1 or D3(mu_tilde), whose hoop stress is linear."
        )
    else:
        raise InputTypeError(
            f"secondary must be 'D1', 'D3' (with mu_tilde=) or rp.D1()/rp.D3(mu_tilde), got "
            f"{type(secondary).__name__}."
        )
    return Medium3D(m.eta, m.mu, mu_t, kappa, phi_deg=closure.material.phi_deg)
