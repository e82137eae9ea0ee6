"""Beyond the paper: the base pressure under an elongated 3D stockpile.
=====================================================================

A stacker pours sand (phi = 30 degrees, FPA, hoop closure D1) from a boom moving along the
line from (-2, 0) to (2, 0): a ridge 1 high with a half cone at each end
(``rp.Heap.stockpile``). Top: the base pressure szz over the plan, from the 3D depth march
(no rays), with the ridge line dashed. The dip of the 2D pile runs along the whole ridge
line: szz there is 0.51 (exact 2D: 0.50), against 0.83 on the two lines of maximum
pressure either side (the march rounds that cusp to 0.81). Bottom left: the section at
mid-length is the exact 2D solution of a normal pile poured from a point (``rp.Pile.normal``,
by rays) to within the march's error (mean difference 1e-3). Bottom right: along the ridge
line the 2D value holds to about x = 1.1; nearer the end the dip deepens towards the
cone's centre value (0.42 at x = 1.75; the exact cone has 0.38 on its axis): the conical
end is felt about 0.9 H back along the ridge. A half cone is not a whole one: where
the ridge meets its conical end the march finds a narrow spike (0.69), whose height grows
slowly as the cells shrink, and the shaded band, the march's own error estimate, is widest
there. Beyond x = 2.3 the profile is the exact cone (``rp.Cone.normal``, D1) on and outside
its ring of maximum pressure.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
ends = (-2.0, 2.0)
heap = rp.Heap.stockpile(fpa, path=[(ends[0], 0.0), (ends[1], 0.0)], height=1.0, cells=128)

# %%
# The base pressure over the plan: the march's cell averages on its grid.
res = heap.solver().result
g = res.grid
szz = np.where(heap.surface(*np.meshgrid(g.x, g.y)) > 0, res.szz, np.nan)

fig = plt.figure(figsize=(12, 8.2), constrained_layout=True)
top, bottom = fig.subfigures(2, 1, height_ratios=[1.05, 1])
ax = top.subplots()
im = ax.pcolormesh(g.xe, g.ye, szz, cmap="viridis", vmin=0.0, shading="flat")
ax.contour(g.x, g.y, szz, levels=np.arange(0.1, 0.81, 0.1), colors="w", linewidths=0.6)
ax.plot(ends, (0, 0), "w--", lw=1.2, label="ridge line (the stacker's path)")
ax.axvline(0.0, color="C1", lw=1.0, label="section at mid-length")
ax.set(aspect="equal", xlabel="x", ylabel="y", xlim=(-4, 4), ylim=(-2, 2))
ax.set_title("FPA stockpile, φ = 30°, H = 1: base pressure from the 3D march")
ax.legend(loc="upper right", fontsize=8, facecolor="0.3", labelcolor="w", framealpha=0.8)
top.colorbar(im, ax=ax, label=r"$\sigma_{zz}$ / ($\rho g H$)", shrink=0.9)

# %%
# Two sections: across the ridge at mid-length, and along the ridge line.
bx, cx = bottom.subplots(1, 2)
y = np.linspace(-1.8, 1.8, 361)
across = heap.base_stress(np.zeros_like(y), y)
exact = rp.Pile.normal(fpa, 1.0).base_stress(y).szz
bx.plot(y, exact, "k-", lw=2.2, alpha=0.45, label="exact 2D pile (rays)")
bx.plot(y, across.szz, "C1-", lw=1.2, label="3D march, x = 0")
bx.fill_between(
    y, across.szz - across.error, across.szz + across.error, color="C1", alpha=0.25, lw=0
)
bx.set(xlabel="y (across the ridge)", ylabel=r"$\sigma_{zz}$ / ($\rho g H$)")
bx.set_title("section at mid-length against the 2D pile")
bx.legend(fontsize=8, loc="lower center")

x = np.linspace(0.0, 3.8, 381)
along = heap.base_stress(x, np.zeros_like(x))
r = np.linspace(0.0, np.sqrt(3.0), 200)
cone = rp.Cone.normal(fpa, secondary="D1").base_stress(r).szz
cx.plot(x, along.szz, "C0-", lw=1.2, label="3D march, y = 0")
cx.fill_between(
    x,
    along.szz - along.error,
    along.szz + along.error,
    color="C0",
    alpha=0.25,
    lw=0,
    label="± the march's error estimate",
)
cx.axhline(exact[y.size // 2], color="k", ls=":", lw=1.0, label="2D ridge value (exact)")
cx.plot(ends[1] + r, cone, "k--", lw=1.0, label="exact cone (D1), from the path's end")
cx.axvline(ends[1], color="0.5", lw=0.8)
cx.text(ends[1] + 0.05, 0.05, "end of the path:\nconical end begins", fontsize=8, color="0.3")
cx.set(xlabel="x (along the ridge line)", ylabel=r"$\sigma_{zz}$ / ($\rho g H$)", ylim=(0, 0.9))
cx.set_title("along the ridge line: the dip, and where it fades")
cx.legend(fontsize=8, loc="lower left")
plt.show()
