"""Beyond the paper: a pile whose centreline leans (the source drifted as the pile rose).
======================================================================================

When the point source drifts sideways while the pile grows, the boundary between grains
that rolled left and grains that rolled right is no longer vertical: it runs from where
the pour started on the base to the final apex. The fabric map holds the left and right
FPA media either side of that leaning interface, and the one split kernel carries the rays
across it (for a vertical interface it reproduces the paper's R and T). The dip under the
apex moves and tilts with the centreline. A centreline that leans further than the
outward characteristic of the right-hand medium (here a drift beyond tan(psi) = 0.577 of the
height) leaves only one ray leaving the interface downwards: the history no longer fixes the
stress, and raypile refuses it (``IllPosedInterfaceError``). Dots: the finite-volume march.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from shapely.geometry import Polygon

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
tri = rp.shapes.parent_triangle(0.0, 1.0, sand.c)
fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 4.2), constrained_layout=True)
x = np.linspace(-sand.c, sand.c, 1201)
for drift in (0.0, 0.25, 0.5):
    left = tri.intersection(Polygon([(-5, 0), (drift, 0), (0, 1), (-5, 1)]))
    pile = rp.Pile.from_regions(
        [(left, fpa.left_medium), (tri.difference(left), fpa.right_medium)], material=sand
    )
    line = bx.plot(x, pile.base_stress(x).szz, lw=2, label=f"source drifted by {drift:g}")[0]
    res = rp.march(pile, nx=700)
    bx.plot(res.x[::30], res.szz[::30], ".", color=line.get_color(), ms=5)
    ax.plot([drift, 0], [0, 1], color=line.get_color(), lw=2)
rp.plotting.draw_pile(ax, rp.Pile.normal(fpa, 1.0))
ax.set(title="leaning centrelines (interfaces of the fabric maps)", xlabel="x", ylabel="y")
bx.set(
    xlabel="x",
    ylabel=r"base $\sigma_{zz}$ ($\rho g$ = 1)",
    title="base stress (dots: finite-volume march)",
)
bx.legend(fontsize=8)
plt.show()
