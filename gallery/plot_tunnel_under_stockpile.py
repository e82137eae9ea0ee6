"""Beyond the paper: a reclaim tunnel under a stockpile, and the load on its roof.
===============================================================================

A box culvert 0.5 wide and 0.2 tall on the base under the apex of a 2D stockpile (height 1,
repose 30 degrees). The tunnel is a rigid, perfectly rough support: the rays that reach it
end there, so the material it hides from a point does not load that point. Left: szz in
the pile poured from a point (FPA) around the tunnel, with the stress shadow beside and
below the roof. Right: the vertical load on the tunnel against the depth of its roof below
the apex, for the pile poured from a point (FPA), rained (BCC) and the OSL fabrics across
the Coulomb range (``rp.tunnel_load``), against the naive overburden: the weight of the
column of material above the roof. A shallow tunnel under the apex carries more than that
column (the rays bring it weight from the flanks); a deep one carries far less, whatever
the history (the load arches onto the material beside it). Every pile's base
and tunnel carry exactly its weight (checked to 1e-9).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from shapely.geometry import box

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
width = 0.5
tunnel = rp.Support(box(-0.5 * width, 0.0, 0.5 * width, 0.2))
pile = rp.Pile.normal(fpa, 1.0).with_supports(tunnel)

fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 4.4), constrained_layout=True)
minx, _, maxx, maxy = pile.polygon.bounds
X, Y = np.meshgrid(np.linspace(minx, maxx, 500), np.linspace(0.0, maxy, 200))
szz = pile.stress(X, Y).szz
cs = ax.pcolormesh(X, Y, szz, cmap="viridis", shading="auto")
ax.fill(*tunnel.geometry.exterior.xy, color="0.35", label="tunnel (rigid, rough)")
ax.plot(*rp.Pile.normal(fpa, 1.0).polygon.exterior.xy, color="k", lw=0.8)
ax.set(aspect="equal", xlabel="x", ylabel="y", title="FPA pile over a tunnel: $\\sigma_{zz}$")
ax.legend(loc="upper right", fontsize=8)
fig.colorbar(cs, ax=ax, shrink=0.8, label=r"$\sigma_{zz}$ ($\rho g H$)")

roofs = np.linspace(0.05, 0.6, 12)
# one call per roof height: the load under every construction history (rp.tunnel_load)
runs = [rp.tunnel_load(sand, box(-0.5 * width, 0, 0.5 * width, r), n_eta=7) for r in roofs]
depth = 1.0 - roofs
for name in ("FPA (poured from a point)", "BCC (rained)"):
    bx.plot(depth, [run.by_history[name][1] for run in runs], "o-", ms=3, label=name)
bx.fill_between(
    depth,
    [run.vertical[0] for run in runs],
    [run.vertical[1] for run in runs],
    color="C2",
    alpha=0.25,
    label="envelope: FPA, BCC and OSL across the Coulomb range",
)
bx.plot(depth, [run.overburden for run in runs], "k--", label="overburden (column above the roof)")
bx.set(
    xlabel="depth of the roof below the apex (H = 1)",
    ylabel="vertical load on the tunnel ($\\rho g H^2$)",
    title="tunnel load: construction history decides",
)
bx.legend(fontsize=8)
plt.show()
