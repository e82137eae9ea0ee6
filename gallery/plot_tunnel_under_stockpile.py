"""Beyond the paper: a reclaim tunnel under a stockpile, and the load on its roof.

A box culvert 0.5 wide and 0.2 tall on the base under the apex of a 2D stockpile (height 1,
repose 30 degrees). The tunnel is a rigid, perfectly rough support: the rays that reach it
end there, so the material it hides from a point does not load that point. Left: szz in
the pile poured from a point (FPA) around the tunnel, with the stress shadow beside and
below the roof. Right: the vertical load on the tunnel against the depth of its roof below
the apex, for the pile poured from a point (FPA), rained (BCC) and the OSL fabrics across
the Coulomb range, against the naive overburden rho g (H - y_roof) x width. Every pile's
base and tunnel carry exactly its weight (checked to 1e-9).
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
m = sand
fabrics = {"FPA (poured from a point)": fpa, "BCC (rained)": rp.BCC(m)}
etas = np.linspace(m.eta_min * 1.001, m.eta_max * 0.999, 7)
for name, cl in fabrics.items():
    loads = []
    for r in roofs:
        p = rp.Pile.normal(cl, 1.0).with_supports(rp.Support(box(-0.5 * width, 0, 0.5 * width, r)))
        loads.append(p.support_force(0)[1])
    bx.plot(1.0 - roofs, loads, "o-", ms=3, label=name)
env = []
for eta in etas:
    cl = rp.OSL(m, eta=eta)
    env.append(
        [
            rp.Pile.normal(cl, 1.0)
            .with_supports(rp.Support(box(-0.5 * width, 0, 0.5 * width, r)))
            .support_force(0)[1]
            for r in roofs
        ]
    )
env = np.array(env)
bx.fill_between(
    1.0 - roofs, env.min(0), env.max(0), color="C2", alpha=0.25, label="OSL, Coulomb range of eta"
)
bx.plot(1.0 - roofs, (1.0 - roofs) * width, "k--", label=r"overburden $\rho g (H - y_{roof})\,w$")
bx.set(
    xlabel="depth of the roof below the apex (H = 1)",
    ylabel="vertical load on the tunnel ($\\rho g H^2$)",
    title="tunnel load: construction history decides",
)
bx.legend(fontsize=8)
plt.show()
