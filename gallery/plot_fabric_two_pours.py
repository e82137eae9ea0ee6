"""Beyond the paper (Sec. 4): a second pour onto an existing pile, as a fabric map.
================================================================================

A normal FPA pile (phi = 30 degrees, height 1) gets a second pour from a point source at
x = 0.9 up to a new apex at height 0.8. The new grains rest on the old flank with the
left and right media of a normal pile about the new source; the old grains keep theirs.
Left: the regions coloured by their medium, the interfaces between them, and the ray
tree of a unit point weight, which splits wherever it meets an interface (line width
proportional to the amplitude carried). Right: the exact base stress of the two-pour pile
against the first pile alone and against the independent finite-volume march (no rays).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
first = rp.Pile.normal(fpa, height=1.0)
two = first.pour(0.9, height=0.8)

fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 4.6), constrained_layout=True)
colours = {fpa.left_medium: "#c9d9f0", fpa.right_medium: "#f3d2b3"}
for poly, medium in two.regions:
    x, y = poly.exterior.xy
    ax.fill(x, y, facecolor=colours.get(medium, "#dddddd"), edgecolor="0.35", lw=0.8)
ax.plot([], [], "s", color="#c9d9f0", label="left medium of a pour")
ax.plot([], [], "s", color="#f3d2b3", label="right medium of a pour")
rays = two.green(0.35, 0.62)
for k in range(len(rays)):
    ax.plot(
        [rays.x_start[k], rays.x_end[k]],
        [rays.y_start[k], rays.y_end[k]],
        color="C3" if rays.amplitude[k] > 0 else "C0",
        lw=0.5 + 3 * abs(rays.amplitude[k]),
    )
ax.plot(0.35, 0.62, "k*", ms=10, label="unit point weight")
ax.axhline(0, color="k", lw=1.2)
ax.set(aspect="equal", xlabel="x", ylabel="y", title="two pours: regions and a ray tree")
ax.legend(fontsize=8, loc="upper right")

x = np.linspace(-1.9, 2.5, 1200)
bx.plot(x, two.base_stress(x).szz, color="C3", label="two pours (exact)")
bx.plot(x, first.base_stress(x).szz, color="0.5", ls="--", label="first pile alone")
res = rp.march(two, nx=800)
bx.plot(res.x[::25], res.szz[::25], "k.", ms=4, label="finite-volume march (no rays)")
fz = two.base_force().fz
bx.set(
    xlabel="x",
    ylabel=r"base $\sigma_{zz}$ ($\rho g$ = 1)",
    title=f"base stress; base force / weight = {fz / two.weight:.12f}",
)
bx.legend(fontsize=8)
plt.show()
