"""Beyond the paper (Vanel et al., PRE 60, R5040, 1999): localized pour vs raining.
================================================================================

The same final outline (a 30-degree pile of height 1), built three ways. Poured from a
point source: FPA fabric either side of the centreline, the paper's normal pile. A poured
core of height 0.6 with the rest rained on uniformly: the rained shell takes BCC-like
fabric (principal axes vertical), the core keeps FPA. Rained throughout: BCC fabric
everywhere, no centreline. Vanel et al. measured a dip under a localized source and a
central maximum under raining. The fabric maps give the dip; the rained shell keeps the
dip (the core still screens its centre) but moves and sharpens the maxima, which now jump
where the core's feet meet the shell; raining throughout gives BCC's flat plateau, not a
maximum (a hump would need an OSL fabric with mu > 0 in the rained grains). Dots: the
finite-volume march of the same fabric maps (no rays).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
fpa, bcc = rp.FPA(sand), rp.BCC(sand)
outline = rp.shapes.parent_triangle(0.0, 1.0, sand.c)
piles = {
    "poured (localized source)": rp.Pile.normal(fpa, 1.0),
    "poured core, rained shell": rp.Pile.normal(fpa, 0.6).add(outline, bcc.right_medium),
    "rained throughout": rp.Pile.from_regions(
        [(outline, bcc.right_medium)], material=sand, description="rained throughout"
    ),
}
fig, axes = plt.subplots(
    1, 2, figsize=(13, 4.4), constrained_layout=True, gridspec_kw={"width_ratios": [1, 1.4]}
)
x = np.linspace(-sand.c, sand.c, 1201)
for k, (name, pile) in enumerate(piles.items()):
    line = axes[1].plot(x, pile.base_stress(x).szz, lw=2, label=name)[0]
    res = rp.march(pile, nx=600)
    axes[1].plot(res.x[::30], res.szz[::30], ".", color=line.get_color(), ms=5)
    if k == 1:
        for poly, medium in pile.regions:
            xx, yy = poly.exterior.xy
            c = "#f3d2b3" if medium in (fpa.left_medium, fpa.right_medium) else "#cde3c7"
            axes[0].fill(xx, yy, facecolor=c, edgecolor="0.3", lw=0.8)
axes[0].plot([], [], "s", color="#f3d2b3", label="poured core (FPA)")
axes[0].plot([], [], "s", color="#cde3c7", label="rained shell (BCC)")
axes[0].axhline(0, color="k")
axes[0].set(aspect="equal", title="the middle history", xlabel="x", ylabel="y")
axes[0].legend(fontsize=8)
axes[1].set(
    xlabel="x",
    ylabel=r"base $\sigma_{zz}$ ($\rho g$ = 1)",
    title="same outline, three histories (dots: finite-volume march)",
)
axes[1].legend(fontsize=8)
plt.show()
