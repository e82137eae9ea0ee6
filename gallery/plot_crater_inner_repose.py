"""Beyond the paper (Sec. 4, volcano crater): the inner repose angle of a crater.
==============================================================================

The paper suggests that opening a hole under the apex leaves a "volcano crater" whose inner
slope may stand at an angle different from the outer one. raypile carves V-shaped craters
out of a normal FPA pile (phi = 30 degrees) and maps Upsilon. Inner walls up to
beta_max = 19.1 degrees stand (left). Steeper walls yield near their foot (right: the red
contour is Upsilon = 1). The crater's inner repose angle is the beta_max of Fig. 10,
whatever its depth, and walls steeper than the inward characteristic (30 degrees) cannot
even be carved.
"""

# %%
import matplotlib.pyplot as plt

import raypile as rp

parent = rp.Pile.normal(rp.FPA(rp.Material(30)), height=1.0)
b = rp.beta_max(30)
fig, axes = plt.subplots(1, 2, figsize=(13, 4.0), constrained_layout=True)
for ax, angle in zip(axes, (b - 1.0, 25.0)):
    part = parent.crater(0.55, angle)
    stab = part.stability(220)
    rp.plotting.draw_pile(ax, part, facecolor="none")
    m = ax.pcolormesh(stab.x, stab.y, stab.upsilon, vmin=0, vmax=1.3, shading="auto", cmap="magma")
    ax.contour(stab.x, stab.y, stab.upsilon, levels=[1.0 + 1e-6], colors="red", linewidths=1.2)
    ax.set(
        title=f"inner walls {angle:.1f}°: {'stands' if stab.stable else 'yields'} "
        f"(max Υ = {stab.max_upsilon:.3f})",
        xlabel="x",
        ylabel="y",
    )
fig.colorbar(m, ax=axes, label=r"$\Upsilon$", shrink=0.8)
fig.suptitle(f"volcano crater in an FPA pile: inner repose angle = β_max = {b:.2f}°")
plt.show()
