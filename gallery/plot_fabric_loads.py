"""Beyond the paper: a surface load on a windrow stockpile, inside the pile and on its base.
=========================================================================================

A uniform strip load (a stacker's track, a parked loader: q = 1 per unit length over
0.6 wide) on the upper left flank of the six-pour windrow pile. The ray engine carries it
exactly like the self-weight: a backward ray that leaves through the loaded face picks up
``A q / |1 + m v|``, and at every interface the rays split. Left: the fabric map and the
extra vertical stress the load causes inside the pile. It runs down the two ray families
of each region and splits wherever it crosses an interface. FPA's reflections (R = -1)
leave regions of slight relief (negative values) beside the bundles. Right: the base
stress with and without the load. Dots: the same load as extra density in a surface
layer 0.01 thick, summed along the rays by the code path of the self-weight, which
converges on it. The base carries the weight plus the load exactly, with no net shear.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
import shapely

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
h = 0.45
pile = rp.Pile.normal(fpa, h, -1.6)
for x, y in ((0.0, h), (1.6, h), (-0.8, 1.8 * h), (0.8, 1.8 * h), (0.0, 2.6 * h)):
    pile = pile.pour(x, y)
load = rp.SurfaceLoad(-1.0, -0.4, q=1.0)

minx, _, maxx, maxy = pile.polygon.bounds
X, Y = np.meshgrid(np.linspace(minx, maxx, 400), np.linspace(0.0, maxy, 160))
extra = pile.stress(X, Y, loads=load).szz - pile.stress(X, Y).szz

fig, (ax, bx) = plt.subplots(1, 2, figsize=(14, 4.4), constrained_layout=True)
lim = 1.5
cs = ax.pcolormesh(X, Y, extra, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
for poly, _ in pile.regions:
    ax.plot(*poly.exterior.xy, color="0.3", lw=0.6)
top = [
    pile.polygon.intersection(shapely.LineString([(a, -1), (a, 3)])).bounds[3] for a in (-1.0, -0.4)
]
ax.plot([-1.0, -0.4], top, color="k", lw=5, solid_capstyle="butt", label="load q = 1")
ax.axhline(0, color="k")
ax.set(aspect="equal", xlabel="x", ylabel="y", title="extra $\\sigma_{zz}$ from the load")
ax.legend(loc="upper right", fontsize=8)
fig.colorbar(cs, ax=ax, shrink=0.8, label=r"$\Delta\sigma_{zz}$ (units of q)")

x = np.linspace(minx, maxx, 2401)
own = pile.base_stress(x).szz
with_load = pile.base_stress(x, loads=load).szz
bx.plot(x, own, color="0.5", lw=1.5, label="self-weight")
bx.plot(x, with_load, color="C3", lw=2, label="self-weight + load")
below = shapely.affinity.translate(pile.polygon, 0.0, -0.01)
layer = pile.polygon.difference(below).intersection(shapely.box(-1.0, -1, -0.4, 3))
thin = rp.AreaLoad(layer, load.weight / layer.area)
xs = np.linspace(minx, maxx, 80)
bx.plot(
    xs,
    pile.base_stress(xs, loads=thin).szz,
    ".",
    color="C0",
    ms=4,
    label="load as a layer 0.01 thick",
)
net = pile.load_response(load).net_force()
bx.set(
    xlabel="x",
    ylabel=r"base $\sigma_{zz}$ ($\rho g$ = 1)",
    title=(
        f"base: the load arrives whole (force {net.fz:.6f} of {load.weight:.6f}, "
        f"shear {net.fx:.0e})"
    ),
)
bx.legend(fontsize=8)
plt.show()
