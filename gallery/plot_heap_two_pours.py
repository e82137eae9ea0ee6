"""Beyond the paper: two overlapping pours in 3D, their base pressure and their fabric.
=====================================================================================

A conical FPA heap (phi = 30 degrees, D1, height 1, apex at the origin) gets a second pour
from a point at (1.1, 0.3), up to a new apex 0.7 high on its flank
(``rp.Heap.cone(...).pour(...)``). The new grains lie on the old flank with a fabric of
their own, radial from the second source; the old grains keep theirs, radial from the
first. Top left: the base pressure szz over the plan from the 3D depth march, with both
sources (stars) and the first cone's foot (dashed). Top right: which pour laid the grains
on the base (``h.fabric``), with the fabric vector n every few cells. Bottom: the vertical
section through both sources: the grains of each pour, and the base pressure along that
line against the first cone alone (exact, ``rp.Cone.normal``).

The second pour adds 0.44 to the weight (14% of the first cone's). The base under its
source has a dip of its own (0.38). The first cone's ring of maximum pressure rises from
0.60 to about 0.68 in two places, about 45 degrees either side of the line to the second
source. Straight towards it, and on the whole far side, the ring is unchanged to 0.002.
In FPA stress travels along characteristics, and the second pour's load reaches only the
part of the base they lead to.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap

import raypile as rp

fpa = rp.FPA(rp.Material(30))
first = (0.0, 0.0)
second, h2 = (1.1, 0.3), 0.7
heap = rp.Heap.cone(fpa, height=1.0, at=first, cells=112).pour(second, height=h2)
res = heap.solver().result
g = res.grid
X, Y = np.meshgrid(g.x, g.y)
on = heap.surface(X, Y) > 0
szz = np.where(on, res.szz, np.nan)
R = np.sqrt(3.0)  # the first cone's radius (height / tan 30 degrees)
t = np.linspace(0, 2 * np.pi, 241)

fig = plt.figure(figsize=(12.5, 9.5), constrained_layout=True)
top, bottom = fig.subfigures(2, 1, height_ratios=[1.25, 1])
ax, fx = top.subplots(1, 2)
sx, px = bottom.subplots(2, 1, sharex=True, height_ratios=[1, 1.3])

# %%
# The base pressure, and the pour whose grains lie on the base.
im = ax.pcolormesh(g.xe, g.ye, szz, cmap="viridis", vmin=0.0)
ax.contour(g.x, g.y, szz, levels=np.arange(0.1, 0.8, 0.1), colors="w", linewidths=0.6)
ax.plot(R * np.cos(t), R * np.sin(t), "w--", lw=0.9)
for k, (p, mark) in enumerate(((first, "*"), (second, "*"))):
    ax.plot(*p, mark, color="C3" if k else "C1", ms=13, mec="k", label=f"source of pour {k}")
ax.set(aspect="equal", xlabel="x", ylabel="y", title="base pressure from the 3D march")
ax.legend(loc="lower left", fontsize=8)
fig.colorbar(im, ax=ax, shrink=0.8, label=r"$\sigma_{zz}$ / ($\rho g H$)")

own, nx, ny = heap.fabric(X, Y, np.zeros_like(X))
colours = ListedColormap(["#f0e6c8", "#c9d9f0", "#f3c6b3"])  # none, pour 0, pour 1
fx.pcolormesh(g.xe, g.ye, own, cmap=colours, vmin=-1.5, vmax=1.5)
s = (slice(3, None, 7), slice(3, None, 7))
fx.quiver(X[s], Y[s], nx[s], ny[s], color="0.25", scale=28, width=0.003)
for k, p in enumerate((first, second)):
    fx.plot(*p, "*", color="C3" if k else "C1", ms=13, mec="k")
fx.plot([], [], "s", color="#c9d9f0", ms=9, label="grains of pour 0")
fx.plot([], [], "s", color="#f3c6b3", ms=9, label="grains of pour 1")
fx.plot([], [], marker=r"$\rightarrow$", ls="", color="0.25", ms=12, label="fabric vector n")
fx.set(aspect="equal", xlabel="x", ylabel="y", title="who laid the grains on the base")
fx.legend(loc="lower left", fontsize=8)

# %%
# The vertical section through both sources.
d = np.subtract(second, first)
d = d / np.hypot(*d)
u = np.linspace(-2.0, 3.0, 501)
xs, ys = first[0] + u * d[0], first[1] + u * d[1]
z = np.linspace(0.0, 1.0, 201)
U, Z = np.meshgrid(u, z)
owner = heap.fabric(first[0] + U * d[0], first[1] + U * d[1], Z)[0]
sx.pcolormesh(U, Z, np.where(owner >= 0, owner, np.nan), cmap=colours, vmin=-1.5, vmax=1.5)
sx.plot(u, heap.surface(xs, ys), "k-", lw=1.0)
sx.plot(u, np.clip(1.0 - np.abs(u) / R, 0, None), "k:", lw=0.8, label="the first cone's flank")
sx.set(ylabel="z", ylim=(0, 1.05))
sx.set_title("section through both sources: the second pour rests on the first cone's flank")
sx.legend(loc="upper left", fontsize=8)

b = heap.base_stress(xs, ys)
alone = rp.Cone.normal(fpa, secondary="D1").base_stress(np.abs(u)).szz
px.plot(u, alone, "k--", lw=1.0, label="first cone alone (exact)")
px.plot(u, b.szz, "C0-", lw=1.4, label="two pours (3D march)")
px.fill_between(u, b.szz - b.error, b.szz + b.error, color="C0", alpha=0.25, lw=0)
px.axvline(0.0, color="C1", lw=0.8)
px.axvline(np.hypot(*np.subtract(second, first)), color="C3", lw=0.8)
px.set(xlabel="distance from the first source along the line through both", xlim=(-2, 3))
px.set(ylabel=r"$\sigma_{zz}$ / ($\rho g H$)")
px.legend(fontsize=8, loc="upper left")
plt.show()
