"""Constitutive closures among stresses: IFE, BCC, FPA and the OSL family (paper Sec. 2).

A closure gives ``s_rr/s_zz = C(U)`` with ``U = s_zr/s_zz`` in the polar coordinates of a
normal pile (eq. (eqmemory)); ``r`` is the distance from the centreline. The linear ones
(OSL, with BCC and FPA as special cases) make the stress equations hyperbolic with
straight characteristics; they expose their :class:`~raypile.Medium` on each side.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.errors import (
    AngleRangeError,
    CoulombBoundsError,
    InputTypeError,
    InvalidInputError,
    SupportedRangeError,
)
from ..core.validation import real_scalar
from .material import Material
from .medium import Interface, Medium

__all__ = ["Closure", "IFE", "OSL", "BCC", "FPA", "check_closure", "is_plain_osl"]


def _material(material):
    if not isinstance(material, Material):
        raise InputTypeError(
            f"material must be a raypile.Material, got {type(material).__name__}; "
            "use e.g. rp.Material(30) for an angle of repose of 30 degrees."
        )
    return material


def _reduced_shear(U):
    """``U = s_zr/s_zz`` as a float array (NaN passes: the solvers propagate it)."""
    if isinstance(U, (float, int, np.floating)) and not isinstance(U, bool):
        return np.asarray(U, dtype=float)
    arr = np.asarray(U) if not isinstance(U, (str, bytes)) else np.asarray(None)
    if arr.dtype.kind not in "fiu":
        raise InputTypeError(f"U must be real numbers, got {U!r:.60}.")
    return arr.astype(float, copy=False)


class Closure:
    """Base class: a primary constitutive relation ``s_rr/s_zz = C(U)``.

    Subclass it and define ``C(U)`` and ``dC(U)`` (and ``U_max`` if ``C`` is defined only
    for ``|U| <= U_max``) for a closure of your own; its piles are solved by the march.

    Parameters
    ----------
    material : Material

    Examples
    --------
    Every closure of raypile is one; on the centreline (``U = 0``) ``C`` is ``eta``, and
    FPA's stress there is isotropic, far from yield:

    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> isinstance(fpa, rp.Closure), fpa.linear
    (True, True)
    >>> round(float(fpa.C(0.0)), 6), round(float(fpa.upsilon(0.0)), 6)
    (1.0, 0.0)
    """

    name = "closure"
    linear = False

    def __init__(self, material: Material):
        if type(self) is Closure:
            raise InputTypeError(
                "Closure is the abstract base of the closures; use rp.IFE, rp.OSL, rp.BCC or "
                "rp.FPA, or subclass it and define C(U) and dC(U)."
            )
        self.material = _material(material)

    def C(self, U):
        raise NotImplementedError

    def dC(self, U):
        raise NotImplementedError

    def upsilon(self, U):
        """Coulomb yield function as a function of U (eq. (eqCoulomb3))."""
        U = _reduced_shear(U)
        c = self.C(U)
        return np.sqrt((1.0 - c) ** 2 + 4.0 * U**2) / ((1.0 + c) * self.material.sin_phi)

    def __repr__(self):
        return f"{type(self).__name__}({self.material!r})"


class IFE(Closure):
    """Incipient failure everywhere: ``Upsilon = 1`` throughout (eq. (eqgrrIFE)).

    ``C(U) = (1 + sin^2 phi - 2 sin phi sqrt(1 - (U cot phi)^2)) / cos^2 phi``, the root
    corresponding to downward incipient slip. Defined for ``|U| <= tan phi``; beyond it
    ``C`` is held at its boundary value (the square root clipped at 0) so that solvers
    stepping just past the edge stay finite, and ``dC`` is infinite.

    Parameters
    ----------
    material : Material
        Its angle of repose must lie in :attr:`PHI_RANGE` (6 to 80 degrees).

    Examples
    --------
    On the centreline IFE is Rankine's active state, ``(1 - sin phi)/(1 + sin phi)``, and
    the yield function is 1 for every admissible ``U``:

    >>> import raypile as rp
    >>> ife = rp.IFE(rp.Material(30))
    >>> round(float(ife.C(0.0)), 6)
    0.333333
    >>> [round(float(u), 6) for u in ife.upsilon([0.0, 0.2, 0.5])]
    [1.0, 1.0, 1.0]
    """

    name = "IFE"
    #: angles of repose (degrees) for which the IFE radial stress fields (2D and cones) are
    #: solved and checked; the centre shooting loses its bracket outside them
    PHI_RANGE = (6.0, 80.0)

    def __init__(self, material: Material):
        super().__init__(material)
        lo, hi = self.PHI_RANGE
        if not lo <= self.material.phi_deg <= hi:
            raise AngleRangeError(
                f"IFE is supported for angles of repose from {lo:g} to {hi:g} degrees, got "
                f"phi = {self.material.phi_deg:g}: outside that range its radial stress "
                "field cannot be found reliably. The linear closures (OSL, BCC, FPA) work "
                "for any phi from 1 to 89 degrees."
            )

    def _root(self, U):
        U = _reduced_shear(U)
        return np.sqrt(np.clip(1.0 - (self.material.c * U) ** 2, 0.0, None))

    def C(self, U):
        m = self.material
        return (1.0 + m.sin_phi**2 - 2.0 * m.sin_phi * self._root(U)) / math.cos(m.phi_rad) ** 2

    def dC(self, U):
        m = self.material
        U = _reduced_shear(U)
        return 2.0 * U / (m.sin_phi * self._root(U))


class OSL(Closure):
    """Oriented stress linearity: ``C(U) = eta + mu U`` (eqs. (eqlinclosure), (eqstabline)).

    A normal pile needs the IFS boundary condition, which puts ``(mu, eta)`` on the IFS
    line ``eta = eta0 (1 - mu tan phi)``; give either ``eta`` or ``mu`` and the other is
    derived. Parameters outside the Coulomb-admissible segment
    ``eta_min <= eta <= eta_max`` (Rankine bounds, eq. (limits)) are refused.

    Parameters
    ----------
    material : Material
    eta : float, optional
        ``s_rr/s_zz`` on the centreline.
    mu : float, optional
        Coefficient of ``U``; ``mu < 0`` gives a dip, ``mu > 0`` a hump.

    Attributes
    ----------
    c1, c2 : float
        Characteristic slopes ``dx/dz`` on the right of the pile (eq. (eqvelocities)).
    A1, A2 : float
        Amplitudes of the outward and inward rays.
    R, T : float
        Reflection and transmission coefficients at the centreline (eq. (reftrans)).

    Examples
    --------
    Give ``eta``; ``mu`` follows from the IFS line, and force balance holds at the
    centreline (``R + T = 1``) and for each point weight (``A1 + A2 = 1``):

    >>> import raypile as rp
    >>> osl = rp.OSL(rp.Material(30), eta=0.8)
    >>> round(osl.mu, 6)  # -(eta/eta0 - 1) cot(phi) with eta0 = 0.6: a dip
    -0.57735
    >>> round(osl.R + osl.T, 12), round(osl.A1 + osl.A2, 12)
    (1.0, 1.0)
    >>> round(osl.c1, 6), round(osl.c2, 6)
    (0.651183, -1.228533)
    """

    name = "OSL"
    linear = True

    def __init__(self, material: Material, eta: float | None = None, mu: float | None = None):
        super().__init__(material)
        m = self.material
        if (eta is None) == (mu is None):
            raise InvalidInputError(
                "OSL needs exactly one of eta or mu; the other follows from the IFS line "
                "eta = eta0 (1 - mu tan phi)."
            )
        if eta is not None:
            eta = real_scalar(eta, "eta")
            mu = (1.0 - eta / m.eta0) / m.tan_phi
        else:
            mu = real_scalar(mu, "mu")
            eta = m.eta0 * (1.0 - mu * m.tan_phi)
        tol = 1e-12
        if not (m.eta_min * (1 - tol) <= eta <= m.eta_max * (1 + tol)):
            raise CoulombBoundsError(
                f"OSL eta = {eta:.6g} (mu = {mu:.6g}) violates the Coulomb bounds for "
                f"phi = {m.phi_deg:g} deg: need {m.eta_min:.6g} <= eta <= {m.eta_max:.6g} "
                "(Rankine's coefficients); outside them the centre of the pile yields."
            )
        self.eta = float(eta)
        self.mu = float(mu)
        try:  # refuse now, not at first use, slopes the engine cannot carry
            _ = self.right_medium
        except SupportedRangeError as exc:
            raise SupportedRangeError(
                f"OSL eta = {eta:.6g} (mu = {mu:.6g}) at phi = {m.phi_deg:g} deg: {exc}"
            ) from None

    def C(self, U):
        return self.eta + self.mu * _reduced_shear(U)

    def dC(self, U):
        return np.full_like(_reduced_shear(U), self.mu)

    @property
    def right_medium(self) -> Medium:
        return Medium(self.eta, self.mu)

    @property
    def left_medium(self) -> Medium:
        return Medium(self.eta, -self.mu)

    def interface(self, x: float = 0.0) -> Interface:
        return Interface(x, self.left_medium, self.right_medium)

    @property
    def c1(self) -> float:
        return self.right_medium.v_plus

    @property
    def c2(self) -> float:
        return self.right_medium.v_minus

    @property
    def A1(self) -> float:
        return self.right_medium.a_plus

    @property
    def A2(self) -> float:
        return self.right_medium.a_minus

    @property
    def R(self) -> float:
        return self.interface().coefficients("right")[0]

    @property
    def T(self) -> float:
        return self.interface().coefficients("right")[1]

    @property
    def S0(self) -> float:
        """Scaling variable ``c1/c`` of the characteristic through the apex."""
        return self.c1 / self.material.c

    def __repr__(self):
        return f"{type(self).__name__}({self.material!r}, eta={self.eta:.6g}, mu={self.mu:.6g})"


class BCC(OSL):
    """Bouchaud-Cates-Claudin: ``s_rr = eta0 s_zz`` (eq. (bccclos)); ``mu = 0``.

    Parameters
    ----------
    material : Material

    Examples
    --------
    The two characteristics are symmetric, ``c1 = -c2 = sqrt(eta0)``, so the centreline
    transmits every ray (``R = 0``):

    >>> import raypile as rp
    >>> bcc = rp.BCC(rp.Material(30))
    >>> round(bcc.eta, 6), bcc.mu  # eta0 = 1/(1 + 2 tan^2 phi) = 0.6
    (0.6, 0.0)
    >>> round(bcc.c1, 6), round(bcc.c2, 6), round(bcc.R, 6), round(bcc.T, 6)
    (0.774597, -0.774597, 0.0, 1.0)
    """

    name = "BCC"

    def __init__(self, material: Material):
        super().__init__(_material(material), mu=0.0)

    def __repr__(self):
        return f"BCC({self.material!r})"


class FPA(OSL):
    """Fixed principal axes: ``Psi = psi`` everywhere (eq. (fixedpa)); ``eta = 1``,
    ``mu = -2 tan phi``, ``c1 = tan psi``, ``c2 = -cot psi``.

    Parameters
    ----------
    material : Material
    form : {"fixed-axes", "abs"}
        ``"fixed-axes"`` (default): the principal axes are fixed when a grain is buried,
        ``s_xx/s_zz = 1 - 2 sign(x) tan(phi) U`` with ``x`` measured from the centreline
        of the pile as it was built (eq. (fixedpaxz)); linear, so the ray engine solves
        it. ``"abs"``: the paper's alternative ``s_xx/s_zz = 1 - 2 tan(phi) |U|`` (Sec. 4),
        which knows nothing of the history: the medium follows the sign of the shear. The
        two agree on every symmetric pile; on asymmetric ones they differ, and the |U| form
        is non-linear, so its piles are solved by the march (:func:`raypile.march`).

    Examples
    --------
    The characteristics are the principal axes, at ``psi = 30`` degrees for
    ``phi = 30``; the base of the normal pile carries its weight with no net shear:

    >>> import math
    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> fpa.eta, round(fpa.mu, 6)
    (1.0, -1.154701)
    >>> round(fpa.c1, 6), round(math.tan(math.radians(30)), 6), round(fpa.c2, 6)
    (0.57735, 0.57735, -1.732051)
    >>> pile = rp.Pile.normal(fpa)
    >>> f = pile.base_force()
    >>> round(f.fz / pile.weight, 9), abs(f.fx) < 1e-9
    (1.0, True)
    """

    name = "FPA"
    FORMS = ("fixed-axes", "abs")

    def __init__(self, material: Material, form: str = "fixed-axes"):
        super().__init__(_material(material), eta=1.0)
        if not isinstance(form, str) or form not in self.FORMS:
            raise InvalidInputError(
                f"FPA form must be 'fixed-axes' (principal axes fixed at burial, the default) "
                f"or 'abs' (s_xx/s_zz = 1 - 2 tan(phi) |U|), got {form!r}."
            )
        self.form = form
        if form == "abs":
            self.linear = False
            self.name = "FPA |U|"

    def C(self, U):
        if self.form == "fixed-axes":
            return super().C(U)
        return 1.0 + self.mu * np.abs(_reduced_shear(U))

    def dC(self, U):
        if self.form == "fixed-axes":
            return super().dC(U)
        U = _reduced_shear(U)
        # at U = 0 the one-sided derivative of the side's own medium (r >= 0: U >= 0)
        return np.where(U >= 0.0, self.mu, -self.mu)

    def __repr__(self):
        extra = "" if self.form == "fixed-axes" else ", form='abs'"
        return f"FPA({self.material!r}{extra})"


IFE.U_max = property(lambda self: self.material.tan_phi)
IFE.U_max.__doc__ = "Largest |U| for which the IFE closure is defined (tan phi)."


def check_closure(closure):
    """Check a closure before a march uses it: ``C`` and ``dC`` give finite real arrays of
    the shape of ``U``, ``dC`` is the derivative of ``C`` (one-sided at kinks), ``C(0)``
    lies within the Rankine bounds, and ``U_max`` (if any) is a positive number.

    Raises
    ------
    InputTypeError, InvalidInputError, CoulombBoundsError
        Naming what is wrong with the closure and how to fix it.
    """
    name = getattr(closure, "name", type(closure).__name__)
    if not isinstance(closure, Closure):
        raise InputTypeError(
            f"closure must be a raypile closure (a subclass of rp.Closure), got "
            f"{type(closure).__name__}."
        )
    if not isinstance(getattr(closure, "material", None), Material):
        raise InputTypeError(
            f"the closure {type(closure).__name__} has no material: call "
            "super().__init__(material) in its __init__."
        )
    m = closure.material
    umax = getattr(closure, "U_max", math.inf)
    if isinstance(umax, bool) or not isinstance(umax, (int, float, np.floating, np.integer)):
        raise InputTypeError(f"{name}: U_max must be a number (or absent), got {umax!r:.40}.")
    umax = float(umax)
    if math.isnan(umax) or umax <= 0.0:
        raise InvalidInputError(
            f"{name}: U_max = {umax!r} must be positive (the closure is defined for "
            "|U| <= U_max); leave it out if C(U) is defined for every U."
        )
    cap = 0.9 * umax if math.isfinite(umax) else 2.0 * m.tan_phi
    U = np.linspace(-cap, cap, 41)

    def call(f, what, u):
        try:
            with np.errstate(all="ignore"):
                out = f(u)
        except NotImplementedError:
            raise InputTypeError(
                f"{name} does not define {what}(U); a closure needs both C(U) and dC(U)."
            ) from None
        except Exception as exc:  # a user's closure may fail in any way: say where
            raise InvalidInputError(
                f"{name}.{what}(U) failed on an array of U ({type(exc).__name__}: {exc}); "
                f"{what} must accept a numpy array and work element by element."
            ) from None
        arr = np.asarray(out)
        if arr.dtype.kind not in "fiu":
            raise InvalidInputError(
                f"{name}.{what}(U) must return real numbers, got dtype {arr.dtype}."
            )
        if arr.shape != np.shape(u):
            raise InvalidInputError(
                f"{name}.{what}(U) returned shape {arr.shape} for U of shape {np.shape(u)}; it "
                "must work element by element."
            )
        arr = arr.astype(float)
        if not np.all(np.isfinite(arr)):
            k = int(np.flatnonzero(~np.isfinite(arr))[0])
            raise InvalidInputError(
                f"{name}.{what}(U) is not finite at U = {float(np.ravel(u)[k]):.4g} "
                f"({float(arr.ravel()[k])!r}), inside the range |U| <= {cap:.4g} a pile needs."
            )
        return arr

    C = call(closure.C, "C", U)
    dC = call(closure.dC, "dC", U)
    c0 = float(call(closure.C, "C", np.zeros(1))[0])
    if not (m.eta_min * (1 - 1e-9) <= c0 <= m.eta_max * (1 + 1e-9)):
        raise CoulombBoundsError(
            f"{name}: C(0) = {c0:.6g} (s_xx/s_zz where there is no shear) violates the Coulomb "
            f"bounds for phi = {m.phi_deg:g} deg: need {m.eta_min:.6g} <= C(0) <= "
            f"{m.eta_max:.6g} (Rankine's coefficients)."
        )
    h = 1e-6 * max(cap, m.tan_phi)
    right = (call(closure.C, "C", U + h) - C) / h
    left = (C - call(closure.C, "C", U - h)) / h
    tol = 1e-3 * (1.0 + np.abs(dC))
    # at a kink any value between the one-sided slopes is a derivative (np.sign gives 0)
    lo, hi = np.minimum(left, right) - tol, np.maximum(left, right) + tol
    bad = (dC < lo) | (dC > hi)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        slope = (
            f"{left[k]:.6g}"
            if abs(left[k] - right[k]) <= tol[k]
            else f"{left[k]:.6g} on the left and {right[k]:.6g} on the right"
        )
        raise InvalidInputError(
            f"{name}.dC(U) is not the derivative of C(U): at U = {U[k]:.4g}, dC = {dC[k]:.6g} "
            f"but the slope of C is {slope}. Fix dC."
        )
    return closure


def is_plain_osl(closure) -> bool:
    """A built-in linear OSL closure (OSL, BCC, FPA with fixed axes): ``C = eta + mu U``
    (a user's subclass, which may override ``C``, is not)."""
    return type(closure) in (OSL, BCC) or (type(closure) is FPA and closure.linear)
