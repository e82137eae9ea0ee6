"""Beyond the paper: stress fields inside a carved pile (the Fig. 11 pile).
========================================================================

``Pile.stress`` evaluates the exact strip integral at any interior point. Here are
sigma_zz, sigma_xz, the yield function Upsilon and the principal angle Psi inside the
apex-fixed asymmetric FPA pile of Fig. 11 (slopes 30 and 12 degrees), on a 400 x 400
grid. The fields are piecewise linear across fans of characteristics. sigma_zz jumps
across the centreline below the apex, while sigma_xz is continuous. The 30-degree flank
is at yield (Upsilon = 1); the 12-degree flank is well inside the Coulomb cone.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

part = rp.Pile.normal(rp.FPA(rp.Material(30)), height=1.0).asymmetric(30, 12)
minx, _, maxx, maxy = part.polygon.bounds
gx, gy = np.meshgrid(np.linspace(minx, maxx, 400), np.linspace(0, maxy, 400))
st = part.stress(gx, gy)
fields = {
    r"$\sigma_{zz}$": (st.szz, "viridis", None),
    r"$\sigma_{xz}$": (st.sxz, "RdBu_r", "sym"),
    r"$\Upsilon$": (st.upsilon(30), "magma", (0, 1)),
    r"$\Psi$ (degrees)": (st.psi, "twilight_shifted", (-90, 90)),
}
fig, axes = plt.subplots(2, 2, figsize=(12, 5.5), constrained_layout=True)
for ax, (name, (val, cmap, lim)) in zip(axes.ravel(), fields.items()):
    kw = {}
    if lim == "sym":
        v = np.nanmax(np.abs(val))
        kw = {"vmin": -v, "vmax": v}
    elif lim is not None:
        kw = {"vmin": lim[0], "vmax": lim[1]}
    m = ax.pcolormesh(gx, gy, val, cmap=cmap, shading="auto", **kw)
    rp.plotting.draw_pile(ax, part, facecolor="none")
    rp.plotting.draw_centreline(ax, part)
    fig.colorbar(m, ax=ax, shrink=0.8)
    ax.set(title=name, xlim=(minx - 0.05, maxx + 0.05), ylim=(-0.02, maxy * 1.1))
fig.suptitle("inside the apex-fixed asymmetric FPA pile (Fig. 11)")
plt.show()
