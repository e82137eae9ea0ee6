"""Beyond the paper: a carved pile that cannot hold, with the yielding region shaded.
==================================================================================

The right half of a normal FPA pile (phi = 30 degrees) is carved into a face at 24 degrees,
steeper than beta_max = 19.1 degrees. The face is admissible (no ray leaves through it) but
not stable: near the new face the yield function exceeds 1 (shaded). The pile would slip
there and change its own history. On the left the same pile at 17 degrees stands.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

parent = rp.Pile.normal(rp.FPA(rp.Material(30)), height=1.0)
fig, axes = plt.subplots(1, 2, figsize=(12, 3.8), constrained_layout=True)
for ax, beta in zip(axes, (17.0, 24.0)):
    part = parent.one_sided(beta, side="left", foot=0.2)
    stab = part.stability(240)
    rp.plotting.draw_pile(ax, part, facecolor="#f3ead0")
    over = np.where(stab.upsilon > 1 + 1e-6, 1.0, np.nan)
    ax.pcolormesh(stab.x, stab.y, over, cmap="Reds", vmin=0, vmax=1.5, shading="auto")
    cs = ax.contour(
        stab.x, stab.y, stab.upsilon, levels=[0.6, 0.8, 0.95], colors="0.4", linewidths=0.7
    )
    ax.clabel(cs, fontsize=7)
    ax.set(
        title=f"face at {beta:g}°: {stab.verdict.split(':')[0]} (max Υ = {stab.max_upsilon:.3f})",
        xlabel="x",
        ylabel="y",
        xlim=(-1.8, 0.0),
    )
fig.suptitle("one-sided piles: shaded where Υ > 1")
plt.show()
