"""Beyond the paper: the load on a reclaim tunnel that runs out under a stockpile's end.
=====================================================================================

A box culvert 0.5 wide and 0.2 tall runs along the base under the ridge line of a 3D FPA
stockpile (phi = 30 degrees, D1, height 1, stacker path from x = -2 to 2) and out through
its conical end (``rp.Support3D``). The tunnel is rigid and rough: what reaches it ends
there. To see how the load varies along it, the tunnel is cut into short boxes that
touch, and each box's force is read (``h.support_force``). Left: the base pressure
beside the tunnel. Right, top: the vertical load per unit length of the tunnel against
x. It is compared with the same tunnel under the 2D section of the ridge
(``rp.Pile.normal`` with an ``rp.Support``, by rays); with a 2D pile of the local height
of the ridge line, which is what one would use without a 3D model; and with the naive
overburden, the weight of the column of sand above the roof. Right, bottom: the load
over the overburden.

Under the ridge the 3D load is that of the 2D section: 0.304 per unit length, as by rays
(8e-5 apart). That is 83% of the overburden (0.37): the ridge arches over the tunnel.
Near the end of the path the load falls by 12% (to 0.27 at x = 1.75-2.0, where the base
pressure has its deeper dip) while the overburden has not changed. It rises again where
the ridge meets its conical end. In the conical end it falls off more slowly than the
column above the roof, and from x = 2.4 on the tunnel carries more than its overburden,
up to 1.5 times it near the toe: the end does not arch over the tunnel as the ridge does.
A 2D pile of the local height arches everywhere (0.8 of its overburden) and gives half
the 3D load at x = 3. The base and the tunnel carry the weight of the heap to rounding.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from shapely.geometry import box

import raypile as rp

fpa = rp.FPA(rp.Material(30))
heap = rp.Heap.stockpile(fpa, path=[(-2.0, 0.0), (2.0, 0.0)], height=1.0, cells=96)
# the march resolves a box to whole cells: the tunnel is given a whole number of them
# across (about 0.5), and the 2D section below the same width
half = heap.grid.dx * round(0.25 / heap.grid.dx)
roof = 0.2

# the tunnel: one box from the far toe to x = 0, then short boxes out through the end,
# with the faces between them on the march's cell faces (each cell belongs to one box)
xe = heap.grid.xe
faces = xe[np.searchsorted(xe, 0.0) : np.searchsorted(xe, 3.65) : 8]
boxes = [rp.Support3D((-3.8, -half, 0.0, faces[0], half, roof))]
boxes += [rp.Support3D((a, -half, 0.0, b, half, roof)) for a, b in zip(faces[:-1], faces[1:])]
buried = heap.with_supports(*boxes)
load = np.array([buried.support_force(i + 1).fz for i in range(len(faces) - 1)]) / np.diff(faces)
carried = buried.base_force().fz + sum(buried.support_force(i).fz for i in range(len(boxes)))
print(f"base + tunnel carry {carried / buried.weight:.12f} of the weight")

# %%
# The references: the 2D section, 2D piles of the local height, and the overburden.
tunnel2d = rp.Support(box(-half, 0.0, half, roof))
ridge2d = rp.Pile.normal(fpa, 1.0).with_supports(tunnel2d).support_force(0).fz
x = np.linspace(0.0, 3.65, 147)
Y = np.linspace(-half, half, 41)
column = np.clip(heap.surface(x[:, None], Y[None, :]) - roof, 0.0, None)
overburden = column.mean(axis=1) * 2 * half
xc = 0.5 * (faces[1:] + faces[:-1])
local_h = heap.surface(xc, np.zeros_like(xc))
local2d = [
    rp.Pile.normal(fpa, float(h)).with_supports(tunnel2d).support_force(0).fz
    if h > roof + 0.05
    else np.nan
    for h in local_h
]
seg_over = np.interp(xc, x, overburden)

fig = plt.figure(figsize=(13.5, 5.8), constrained_layout=True)
left, right = fig.subfigures(1, 2, width_ratios=[1.15, 1])
ax = left.subplots()
bx, cx = right.subplots(2, 1, sharex=True, height_ratios=[1.6, 1])

# the base pressure, NaN off the footprint and under the tunnel
g = buried.grid
szz = buried.base_stress(*np.meshgrid(g.x, g.y)).szz
im = ax.pcolormesh(g.xe, g.ye, szz, cmap="viridis", vmin=0.0)
ax.contour(g.x, g.y, szz, levels=np.arange(0.1, 0.81, 0.1), colors="w", linewidths=0.5)
for a, b in zip(faces[:-1], faces[1:]):
    ax.add_patch(plt.Rectangle((a, -half), b - a, 2 * half, fc="0.55", ec="0.2", lw=0.5))
ax.add_patch(
    plt.Rectangle(
        (-3.8, -half),
        3.8 + faces[0],
        2 * half,
        fc="0.55",
        ec="0.2",
        lw=0.5,
        label="tunnel (rigid, rough)",
    )
)
ax.plot((-2, 2), (0, 0), "w--", lw=0.9, zorder=3, label="ridge line")
ax.set(aspect="equal", xlabel="x", ylabel="y", xlim=(-3.8, 3.8), ylim=(-1.9, 1.9))
ax.set_title("base pressure beside a tunnel under the ridge")
ax.legend(loc="upper left", fontsize=8, facecolor="0.3", labelcolor="w", framealpha=0.8)
left.colorbar(
    im,
    ax=ax,
    orientation="horizontal",
    shrink=0.7,
    label=r"base pressure $\sigma_{zz}$ / ($\rho g H$)",
)

# %%
bx.stairs(load, faces, baseline=None, color="C0", lw=1.6, label="3D heap: load on each box")
bx.axhline(ridge2d, color="k", lw=1.0, ls="-.", label="2D section of the ridge (rays)")
bx.plot(xc, local2d, "C2s", ms=4, label="2D pile of the local height (rays)")
bx.plot(x, overburden, "k--", lw=1.0, label="overburden (column above the roof)")
bx.set(ylabel=r"load per unit length ($\rho g H^2$)", ylim=(0, 0.42))
bx.set_title("vertical load on the tunnel along its length")
bx.legend(fontsize=8, loc="lower left")
cx.stairs(load / seg_over, faces, baseline=None, color="C0", lw=1.6, label="3D heap")
cx.plot(xc, np.array(local2d) / seg_over, "C2s", ms=4, label="2D, local height")
cx.axhline(1.0, color="k", ls="--", lw=0.8)
cx.set(xlabel="x along the tunnel", ylabel="load / overburden", ylim=(0, 1.8))
cx.legend(fontsize=8, loc="upper left")
for axis in (bx, cx):
    axis.axvline(2.0, color="0.5", lw=0.8)
bx.text(2.03, 0.395, "conical end begins", fontsize=8, color="0.3")
plt.show()
