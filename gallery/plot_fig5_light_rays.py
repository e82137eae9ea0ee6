"""Fig. 5: light rays of a point weight, and the strip construction of the base stress.
====================================================================================

Reproduces Fig. 5 of the paper for an FPA pile at phi = 30 degrees (R = -1, T = 2).
(a) A unit weight sends A1 = 3/4 down the outward ray and A2 = 1/4 down the inward one;
at the centreline the inward ray is reflected (A2 R = -1/4, dashed: negative) and
transmitted (A2 T = 1/2). (b) The stress on a base interval collects every source whose
rays end there: two strips along the backward rays from the interval, and two more behind
the point where the backward outward ray meets the centreline (weighted by A1 R and A1 T;
ERRATA item 2). The strip sum equals the ray engine's exact base stress.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from shapely.geometry import Polygon

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
pile = rp.Pile.normal(fpa, height=1.0)
c = sand.c

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 3.8), constrained_layout=True)

# %% (a) the Green function of a point weight
rp.plotting.draw_pile(ax1, pile, facecolor="#f3ead0")
rp.plotting.draw_centreline(ax1, pile)
rays = pile.green(0.45, 0.55)
rp.plotting.draw_rays(ax1, rays)
ax1.plot(0.45, 0.55, "ko", ms=6)
ax1.legend(fontsize=8, loc="upper right")
ax1.set(
    title=f"(a) point weight: R = {fpa.R:.3g}, T = {fpa.T:.3g}",
    xlabel="x",
    ylabel="y",
    xlim=(-1.9, 1.9),
    ylim=(-0.05, 1.05),
)

# %% (b) strips of material whose rays end in [x, x + dx] on the base
x, dx = 0.3, 0.06
rp.plotting.draw_pile(ax2, pile, facecolor="#f7f2e2")
rp.plotting.draw_centreline(ax2, pile)
c1, c2 = fpa.c1, fpa.c2


def strip(x0, x1, v, y_top):
    """Quadrilateral between the backward rays of slope v from (x0, 0) and (x1, 0)."""
    return Polygon([(x0, 0), (x1, 0), (x1 - v * y_top[1], y_top[1]), (x0 - v * y_top[0], y_top[0])])


H = 1.0
strips = {}
# outward (c1) strip up to the centreline
strips["$A_1$ strip"] = strip(x, x + dx, c1, (x / c1, (x + dx) / c1)).intersection(pile.polygon)
# inward (c2) strip up to the free surface
strips["$A_2$ strip"] = strip(x, x + dx, c2, (H, H)).intersection(pile.polygon)
yq0, yq1 = x / c1, (x + dx) / c1
for sgn, name in ((1, "$A_1 R$ strip (same side)"), (-1, "$A_1 T$ strip (other side)")):
    v = sgn * c2
    quad = Polygon([(0, yq0), (0, yq1), (-v * (H - yq1), H), (-v * (H - yq0), H)])
    strips[name] = quad.intersection(pile.polygon)
colors = ["C3", "C0", "C2", "C1"]
for (name, poly), col in zip(strips.items(), colors):
    if not poly.is_empty:
        xs, ys = poly.exterior.xy
        ax2.fill(xs, ys, color=col, alpha=0.5, label=name, zorder=2)
ax2.plot([x, x + dx], [0, 0], color="k", lw=4, zorder=5)
# the strip sum (vertical extents times amplitudes) against the engine
area = {k: p.area for k, p in strips.items()}
by_strips = (
    fpa.A1 * area["$A_1$ strip"]
    + fpa.A2 * area["$A_2$ strip"]
    + fpa.A1 * fpa.R * area["$A_1 R$ strip (same side)"] / (abs(c2) / c1)
    + fpa.A1 * fpa.T * area["$A_1 T$ strip (other side)"] / (abs(c2) / c1)
)
xx = np.linspace(x, x + dx, 201)
exact = np.trapezoid(pile.base_stress(xx).szz, xx)
ax2.legend(fontsize=8, loc="upper right")
ax2.set(
    title=f"(b) strip construction: force on [x, x+dx] = {by_strips:.5f} (engine {exact:.5f})",
    xlabel="x",
    ylabel="y",
    xlim=(-1.9, 1.9),
    ylim=(-0.05, 1.05),
)
plt.show()
