"""Fig. 3: the FPA pile -- fixed principal axes and the characteristics that carry stress.
=======================================================================================

Reproduces Fig. 3 of the paper for phi = 30 degrees. Stress ellipses (axes = principal
stresses, computed by the ray engine) are inclined at the fixed angle psi to the vertical:
isotropic on the centreline, most elongated in the outer region. Short dashes: outward
characteristics (slope c1, along the major axis: the "arches"); long dashes: inward ones
(slope c2, at right angles).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Ellipse

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
pile = rp.Pile.normal(fpa, height=1.0)

# %%
fig, ax = plt.subplots(figsize=(9, 4.6), constrained_layout=True)
rp.plotting.draw_pile(ax, pile, facecolor="#f3ead0")
# characteristics: lines through points on the free surface, followed down to the base
for t in np.linspace(0.08, 0.92, 8):
    for side in (-1, 1):
        x_top, y_top = side * sand.c * (1 - t), t
        for v, ls in ((side * fpa.c1, (0, (2, 2))), (side * fpa.c2, (0, (7, 3)))):
            depth = y_top if v * side > 0 else min(y_top, abs(x_top) / abs(v))
            ax.plot([x_top, x_top + v * depth], [y_top, y_top - depth], color="0.45", lw=0.7, ls=ls)
gx, gy = np.meshgrid(np.linspace(-1.45, 1.45, 15), np.linspace(0.06, 0.86, 6))
st = pile.stress(gx, gy)
ok = ~np.isnan(st.szz)
scale = 0.11 / np.nanmax(st.P + st.R)
for x, y, P, R, ang in zip(gx[ok], gy[ok], st.P[ok], st.R[ok], st.psi[ok]):
    # psi is measured from the downward vertical towards +x
    e = Ellipse(
        (x, y),
        width=2 * scale * (P - R),
        height=2 * scale * (P + R),
        angle=ang,
        facecolor="C3",
        alpha=0.55,
        edgecolor="C3",
    )
    ax.add_patch(e)
ax.plot([], [], color="0.45", ls=(0, (2, 2)), label="outward characteristic $c_1$ (major axis)")
ax.plot([], [], color="0.45", ls=(0, (7, 3)), label="inward characteristic $c_2$")
ax.legend(loc="upper right", fontsize=8)
ax.set(
    xlim=(-1.9, 1.9),
    ylim=(-0.05, 1.1),
    xlabel="x",
    ylabel="y",
    title=f"FPA, $\\phi$ = 30°: principal axes fixed at "
    f"$\\psi$ = {sand.psi_deg:.0f}° to the vertical",
)
plt.show()
