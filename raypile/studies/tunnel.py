"""The load on a tunnel or culvert under a 2D stockpile, over the construction histories.

What an engineer asks in one call: the vertical and horizontal force on a box culvert (or
any rigid body) under a stockpile, for every construction history the engine has: poured
from a point (FPA), rained (BCC) and the linear OSL fabrics across the Coulomb range. The
history is what the grains remember and what the designer rarely knows, so the answer is
an envelope, next to the naive overburden (the weight of the column of material above the
roof).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from ..constitutive.closure import BCC, FPA, OSL
from ..constitutive.material import Material
from ..core.errors import InputTypeError, InvalidInputError
from ..core.validation import integer, length, positive_scalar, real_scalar
from ..geometry.supports import Support

__all__ = ["TunnelLoad", "tunnel_load"]


@dataclass(frozen=True)
class TunnelLoad:
    """Forces on a tunnel under a stockpile, per construction history.

    Attributes
    ----------
    by_history : dict
        ``name -> (Fx, Fz)``: the force of the material on the tunnel (``Fz > 0`` down).
    vertical, horizontal : tuple
        ``(min, max)`` of ``Fz`` and ``Fx`` over the histories: the envelope.
    overburden : float
        The weight of the material above the roof (``rho_g`` times the area of the pile
        over the tunnel's width, above its top): the naive design load.
    weight : float
        The weight of the pile.

    Examples
    --------
    >>> import raypile as rp
    >>> import shapely
    >>> pile = rp.Pile.normal(rp.FPA(rp.Material(30)))
    >>> load = rp.tunnel_load(pile, shapely.box(-0.25, 0, 0.25, 0.2))  # one history
    >>> list(load.by_history)
    ['normal pile, FPA(Material(phi_deg=30.0)), poured at x = 0']
    >>> round(load.vertical[0], 6), round(load.overburden, 6)  # arching: below overburden
    (0.301527, 0.363916)
    """

    by_history: dict
    vertical: tuple
    horizontal: tuple
    overburden: float
    weight: float


def tunnel_load(pile_or_material, tunnel, *, height=1.0, apex_x=0.0, n_eta=7, rho_g=1.0):
    """Load on ``tunnel`` under a stockpile, as an envelope over construction histories.

    Parameters
    ----------
    pile_or_material : Pile or Material
        A :class:`~raypile.Pile` (its own history only), or a
        :class:`~raypile.Material`: then the normal pile of ``height`` poured at
        ``apex_x`` under every history: FPA, BCC and ``n_eta`` OSL fabrics spanning the
        Coulomb range of ``eta`` (the ends excluded by 0.1%).
    tunnel : shapely Polygon or Support
        The rigid, rough body (for example ``shapely.box(-0.25, 0, 0.25, 0.2)``).
    height : float
        Height of the normal piles built for a ``Material``.
    apex_x : float
        Position of their apex (the centreline they were poured along).
    n_eta : int
        Number of OSL fabrics, from 2 to 1000.
    rho_g : float
        Weight per unit volume of the material.

    Returns
    -------
    TunnelLoad

    Examples
    --------
    A culvert of width 0.5 and height 0.2 under the centre of a pile of height 1 at
    ``phi = 30`` degrees. The vertical load ranges over the histories on both sides of
    the naive overburden; the symmetric culvert takes no net horizontal force.

    >>> import raypile as rp
    >>> import shapely
    >>> culvert = shapely.box(-0.25, 0, 0.25, 0.2)
    >>> load = rp.tunnel_load(rp.Material(30), culvert, n_eta=3)
    >>> for name, (fx, fz) in load.by_history.items():
    ...     print(f"{name}: {fz:.4f}")
    FPA (poured from a point): 0.3015
    BCC (rained): 0.3573
    OSL eta = 0.3337: 0.3792
    OSL eta = 1.665: 0.2500
    OSL eta = 2.997: 0.2156
    >>> [round(f, 6) for f in load.vertical], round(load.overburden, 6)
    ([0.215563, 0.379201], 0.363916)
    >>> max(abs(f) for f in load.horizontal) < 1e-12
    True
    """
    from ..bodies.pile import Pile

    if isinstance(tunnel, Support):
        tunnel = tunnel.geometry
    support = Support(tunnel)
    if isinstance(pile_or_material, Pile):
        piles = {pile_or_material.history.description: pile_or_material}
    elif isinstance(pile_or_material, Material):
        m = pile_or_material
        height = length(height, "height")
        apex_x = real_scalar(apex_x, "apex_x")
        rho_g = positive_scalar(rho_g, "rho_g")
        n_eta = integer(n_eta, "n_eta", 2, 1000)
        closures = {"FPA (poured from a point)": FPA(m), "BCC (rained)": BCC(m)}
        for eta in np.linspace(m.eta_min * 1.001, m.eta_max * 0.999, n_eta):
            closures[f"OSL eta = {eta:.4g}"] = OSL(m, eta=float(eta))
        piles = {
            name: Pile.normal(cl, height, apex_x, rho_g=rho_g) for name, cl in closures.items()
        }
    else:
        raise InputTypeError(
            "tunnel_load needs a raypile.Pile or a raypile.Material, got "
            f"{type(pile_or_material).__name__}."
        )
    first = next(iter(piles.values()))
    if not tunnel.intersects(first.polygon):
        raise InvalidInputError(
            "the tunnel does not reach into the pile: it carries nothing. Put it under the "
            "stockpile."
        )
    # the tunnel comes after any supports the pile already has
    forces = {
        name: p.with_supports(support).support_force(len(p.supports)) for name, p in piles.items()
    }
    fz = [f[1] for f in forces.values()]
    fx = [f[0] for f in forces.values()]
    minx, _, maxx, top = tunnel.bounds
    column = first.polygon.intersection(shapely.box(minx, top, maxx, first.height + 1.0))
    return TunnelLoad(
        by_history=forces,
        vertical=(min(fz), max(fz)),
        horizontal=(min(fx), max(fx)),
        overburden=first.rho_g * column.area,
        weight=first.weight,
    )
