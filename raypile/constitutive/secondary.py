"""Secondary closures of a cone (Sec. 3): ``s_cc / s_zz = D(U)``, the hoop stress.

The cone equations need a second relation among the stresses; the paper studies three:
D1 (``s_cc = s_rr``), D2 (Haar-von Karman, ``s_cc = P - R``) and D3 (linear,
``eta + mu~ U``). Both cone solvers, the RSF shooter of :mod:`raypile.rsf.cone` and the direct
march of :mod:`raypile.march`, take them from here.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import InputTypeError, InvalidInputError
from ..core.validation import real_scalar
from .closure import OSL

__all__ = ["check_axis_symmetry", "Secondary", "D1", "D2", "D3", "as_secondary"]


class Secondary:
    """Secondary closure ``s_cc / s_zz = D(U)`` for a cone.

    Subclass it and define ``D(U, primary)`` (and ``dD``, by default a central difference)
    for a hoop closure of your own. Axial symmetry needs ``D(0) = C(0)``: on the axis the
    hoop and radial stresses are the same.

    Examples
    --------
    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> pairs = (rp.D1(), rp.D2(), rp.D3(0.0))
    >>> [isinstance(d, rp.Secondary) for d in pairs]
    [True, True, True]
    >>> [round(float(d.D(0.0, fpa)), 6) for d in pairs]  # all equal C(0) = eta = 1
    [1.0, 1.0, 1.0]
    """

    name = "D"

    def D(self, U, primary):
        raise NotImplementedError

    def dD(self, U, primary):
        h = 1e-7
        return (self.D(U + h, primary) - self.D(U - h, primary)) / (2 * h)

    def __repr__(self):
        return self.name


class D1(Secondary):
    """``s_cc = s_rr``: ``D(U) = C(U)`` (eq. (Closure1)).

    Examples
    --------
    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> round(float(rp.D1().D(0.2, fpa)), 6), round(float(fpa.C(0.2)), 6)
    (0.76906, 0.76906)
    >>> rp.Cone.normal(fpa, secondary="D1").secondary  # a cone takes the name or the instance
    D1
    """

    name = "D1"

    def D(self, U, primary):
        return primary.C(U)

    def dD(self, U, primary):
        return primary.dC(U)


class D2(Secondary):
    """Haar-von Karman: ``s_cc = P - R``, the minor principal stress of the r-z plane
    (eq. (Closure2)).

    Examples
    --------
    The hoop stress is the minor principal stress of the r-z plane, here of
    ``(s_zz, s_zr, s_rr) = (1, 0.2, C(0.2))`` under FPA:

    >>> import raypile as rp
    >>> fpa = rp.FPA(rp.Material(30))
    >>> U = 0.2
    >>> st = rp.Stress(1.0, U, fpa.C(U))
    >>> round(float(rp.D2().D(U, fpa)), 6), round(float(st.P - st.R), 6)
    (0.65359, 0.65359)
    """

    name = "D2"

    def D(self, U, primary):
        C = primary.C(U)
        return (1.0 + C) / 2.0 - np.sqrt((1.0 - C) ** 2 / 4.0 + U * U)

    def dD(self, U, primary):
        # where the r-z stress is isotropic (FPA on the axis) D2 has a corner; U >= 0 in
        # the right half, so take the limit from above there
        U = np.asarray(U, dtype=float)
        C = primary.C(U)
        corner = np.sqrt((1.0 - C) ** 2 / 4.0 + U * U) == 0
        U = np.where(corner, 1e-9, U)
        C, Cp = primary.C(U), primary.dC(U)
        root = np.sqrt((1.0 - C) ** 2 / 4.0 + U * U)
        return Cp / 2.0 - (-(1.0 - C) * Cp / 2.0 + 2.0 * U) / (2.0 * root)


class D3(Secondary):
    """Linear: ``D(U) = eta + mu~ U`` with ``eta = C(0)`` (eq. (Closure3)).

    Parameters
    ----------
    mu_tilde : float
        Coefficient of ``U`` in the hoop closure.

    Examples
    --------
    >>> import raypile as rp
    >>> bcc = rp.BCC(rp.Material(30))
    >>> round(float(rp.D3(0.5).D(0.2, bcc)), 6)  # eta0 + 0.5 * 0.2 with eta0 = 0.6
    0.7
    >>> fpa = rp.FPA(rp.Material(30))  # with mu_tilde = mu, D3 is D1 for an OSL primary
    >>> round(float(rp.D3(fpa.mu).D(0.2, fpa)), 6), round(float(fpa.C(0.2)), 6)
    (0.76906, 0.76906)
    """

    name = "D3"

    def __init__(self, mu_tilde: float):
        self.mu_tilde = real_scalar(mu_tilde, "mu_tilde")

    def D(self, U, primary):
        return float(primary.C(0.0)) + self.mu_tilde * np.asarray(U, dtype=float)

    def dD(self, U, primary):
        return self.mu_tilde

    def __repr__(self):
        return f"D3(mu_tilde={self.mu_tilde:.12g})"


def as_secondary(secondary, primary, mu_tilde=None):
    """The secondary closure named by ``secondary`` ('D1', 'D2', 'D3' or an instance)."""
    if type(secondary) is Secondary:
        raise InputTypeError(
            "Secondary is the abstract base of the secondary closures; use 'D1', 'D2', 'D3' "
            "(or rp.D1(), rp.D2(), rp.D3(mu_tilde)), or subclass it and define D(U, primary)."
        )
    if mu_tilde is not None and not (secondary == "D3" and isinstance(secondary, str)):
        raise InvalidInputError(
            f"mu_tilde = {mu_tilde!r} only applies to secondary='D3', not {secondary!r}; "
            "leave it out (or pass rp.D3(mu_tilde) as the secondary)."
        )
    if isinstance(secondary, Secondary):
        return secondary
    if secondary == "D1":
        return D1()
    if secondary == "D2":
        return D2()
    if secondary == "D3":
        if mu_tilde is None:
            mu_tilde = primary.mu if isinstance(primary, OSL) else 0.0
        return D3(mu_tilde)
    raise InvalidInputError(f"secondary must be 'D1', 'D2' or 'D3', got {secondary!r}.")


def check_axis_symmetry(closure, secondary) -> None:
    """Refuse a closure pair whose hoop and radial stresses differ on the axis.

    On the axis of a cone ``s_cc = s_rr`` (eq. (eqcylindrical)): the secondary's
    ``D(0)`` must equal the primary's ``C(0)``. D2 with a passive centre (``eta > 1``)
    breaks it.
    """
    c0, d0 = float(closure.C(0.0)), float(secondary.D(0.0, closure))
    if abs(c0 - d0) > 1e-9 * max(1.0, abs(c0)):
        raise InvalidInputError(
            f"{secondary!r} gives s_cc/s_zz = {d0:.6g} on the axis but the primary closure "
            f"gives s_rr/s_zz = {c0:.6g}; axial symmetry needs them equal (eq. "
            "(eqcylindrical)). D2 cannot be used with a passive centre (eta > 1)."
        )
