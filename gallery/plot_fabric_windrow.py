"""Beyond the paper: windrow vs cone-shell stacking of the same final outline.
===========================================================================

Stockpiles are stacked in layers. Cone-shell (chevron) stacking pours again and again at
one point: every layer takes the same fabric as a single pour, so the pile is the normal
pile of the paper. Windrow stacking pours rows of small piles side by side, then pours in
the valleys between them, layer by layer: six pours here (three rows, two in the valleys,
one on top that brings the outline to the same 30-degree triangle). Its fabric map has
many interfaces, and with FPA's strong reflection at each (R = -1, T = 2) its base
stress has sharp maxima under the valleys, stretches where the first rows screen the base
almost completely, and even slight tension under a row's foot, where the cone-shell pile
has its single dip. Dots: the finite-volume march, which knows nothing of rays and agrees.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
h, H = 0.45, 1.6
cone = rp.Pile.normal(fpa, 0.5)
for y in (1.0, H):
    cone = cone.pour(0.0, y)  # cone-shell: every pour at the same point
row = rp.Pile.normal(fpa, h, -1.6)
for x, y in ((0.0, h), (1.6, h), (-0.8, 1.8 * h), (0.8, 1.8 * h), (0.0, H)):
    row = row.pour(x, y)  # windrow: rows, then valleys, then the top

fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), constrained_layout=True)
for ax, (name, pile) in zip(axes[:2], (("cone-shell", cone), ("windrow", row))):
    for poly, medium in pile.regions:
        xx, yy = poly.exterior.xy
        c = "#c9d9f0" if medium == fpa.left_medium else "#f3d2b3"
        ax.fill(xx, yy, facecolor=c, edgecolor="0.3", lw=0.6)
    ax.axhline(0, color="k")
    ax.set(aspect="equal", title=f"{name}: {len(pile.regions)} regions", xlabel="x")
x = np.linspace(-H * sand.c, H * sand.c, 1601)
for name, pile in (("cone-shell", cone), ("windrow", row)):
    line = axes[2].plot(x, pile.base_stress(x).szz, lw=2, label=name)[0]
    res = rp.march(pile, nx=800)
    axes[2].plot(res.x[::30], res.szz[::30], ".", color=line.get_color(), ms=4)
axes[2].set(
    xlabel="x",
    ylabel=r"base $\sigma_{zz}$ ($\rho g$ = 1)",
    title="base stress (dots: finite-volume march)",
)
axes[2].legend(fontsize=8)
plt.show()
