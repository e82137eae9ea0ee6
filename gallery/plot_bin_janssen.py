"""Beyond the paper: a tall 2D bin with its walls in place, against Janssen.
=========================================================================

Sand (phi = 30 deg) filled uniformly into a bin 1 wide, walls with friction mu_w = 0.3
left in place (``Pile.bin(..., walls=0.3)``). Filling leaves the BCC fabric: principal
axes vertical and horizontal, and ``sxx = eta0 szz`` everywhere, with ``eta0 = 0.6`` at
phi = 30 deg (the incipient-failure value at a free surface at repose). That is exactly
Janssen's assumption of a constant stress ratio, so the comparison is with Janssen's
K = eta0. Rankine's active K (1/3) or Jaky's 1 - sin phi (1/2) would belong to other
assumptions about how the grains were placed. Left: the mean base pressure against
fill height, with Janssen's formula ``(B / 2 K mu_w)(1 - exp(-2 K mu_w H / B))`` and its
saturation value. They agree within
2% at every height and saturate together. Right: the pressure across the base. Janssen
assumes it uniform. The light rays, reflected at the frictional walls, give a pressure
peaked in the middle for a shallow fill (a few per cent above Janssen there, below it at
the walls). The profile flattens onto Janssen's uniform value once the fill saturates.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from shapely.geometry import box

import raypile as rp

sand = rp.Material(30)
mu_w, B = 0.3, 1.0
K = rp.BCC(sand).right_medium.eta

heights = np.linspace(0.25, 10.0, 40)
mean = []
for H in heights:
    b = rp.Pile.bin(sand, box(-0.5 * B, 0, 0.5 * B, H), walls=mu_w)
    mean.append(b.base_force().fz / B)
janssen = B / (2 * K * mu_w) * (1 - np.exp(-2 * K * mu_w * heights / B))

fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.4), constrained_layout=True)
ax.plot(heights, mean, "o", ms=4, label="rays: BCC fill, walls with $\\mu_w$ = 0.3")
ax.plot(heights, janssen, "k-", lw=1.2, label=f"Janssen, K = $\\eta_0$ = {K:.3f}")
ax.axhline(B / (2 * K * mu_w), color="k", ls=":", label="Janssen saturation $B/(2K\\mu_w)$")
ax.plot(heights, heights, color="0.6", ls="--", label="hydrostatic $\\rho g H$")
ax.set(
    xlabel="fill height H (bin width B = 1)",
    ylabel="mean base pressure ($\\rho g B$)",
    ylim=(0, 1.3 * B / (2 * K * mu_w)),
    title="mean base pressure: the rays follow Janssen",
)
ax.legend(fontsize=8)
x = np.linspace(-0.5 * B, 0.5 * B, 801)[1:-1]
for H in (0.5, 2.0, 8.0):
    b = rp.Pile.bin(sand, box(-0.5 * B, 0, 0.5 * B, H), walls=mu_w)
    line = bx.plot(x, b.base_stress(x).szz, lw=2, label=f"H = {H:g}")[0]
    jan = B / (2 * K * mu_w) * (1 - np.exp(-2 * K * mu_w * H / B))
    bx.axhline(jan, color=line.get_color(), ls=":", lw=1)
bx.set(
    xlabel="x",
    ylabel=r"base $\sigma_{zz}$ ($\rho g B$)",
    title="across the base (dotted: Janssen's uniform value)",
)
bx.legend(fontsize=8)
plt.show()
