"""Fig. 9 (c, d): the repose angle of a flattened pile that is then tilted.
========================================================================

Reproduces Fig. 9 (d) of the paper. A normal FPA pile is flattened to slope alpha and tilted
symmetrically by t, so its flanks steepen to alpha + t while its fabric turns by t
(``rp.Pile.tilted``). For each t, the engine finds the largest alpha for which Upsilon
stays <= 1 everywhere (``rp.tilted_repose``) and plots alpha + t_max against phi. For small
tilts the result is hardly different from phi, as the paper says; the dotted line is
alpha + t = phi. The inset panel shows Upsilon in one marginal tilted pile.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

phis = np.linspace(15, 45, 13)
fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 4.6), constrained_layout=True)
for t in (2, 5, 10, 15):
    vals = []
    for phi in phis:
        try:
            vals.append(rp.tilted_repose(phi, t))
        except rp.ConvergenceError:
            vals.append(np.nan)  # no stable slope at all for this tilt
    ax.plot(phis, vals, "o-", ms=3, label=f"t = {t}°")
ax.plot(phis, phis, "k:", label=r"$\alpha + t = \phi$")
ax.set(
    xlabel=r"$\phi$ (degrees)",
    ylabel=r"$\alpha + t_{max}$ (degrees)",
    title="(d) final repose angle of the tilted pile",
)
ax.legend()

# %% the marginal pile for phi = 30, t = 10
t = 10.0
alpha = rp.tilted_repose(30, t) - t
pile = rp.Pile.tilted(rp.FPA(rp.Material(30)), alpha, t)
stab = pile.stability(160)
rp.plotting.draw_pile(ax2, pile, facecolor="none")
m = ax2.pcolormesh(stab.x, stab.y, stab.upsilon, vmin=0, vmax=1, shading="auto", cmap="viridis")
fig.colorbar(m, ax=ax2, label=r"$\Upsilon$")
ax2.set(title=f"(c) tilted pile at the threshold: α = {alpha:.2f}°, t = {t:g}°", xlabel="x")
plt.show()
