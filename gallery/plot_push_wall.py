"""Beyond the paper: a stockpile against a push wall, with the wall's traction.
============================================================================

A normal FPA pile (phi = 30 deg) whose right flank is held by a vertical push wall at
x = 0.8: a smooth wall, wall friction mu_w = 0.3 and 1.0, and a perfectly rough wall. The
curves are the normal (solid) and shear (dashed) traction the grains put on the wall,
against height; the legend gives the resultant (Fx, Fz). At a frictional wall
``|shear| = mu_w normal`` holds all along it: the reflection law fixes the amplitude of the
ray that leaves the wall. A rough wall mobilises ``|shear|/normal = 1.73``, the slope of the
ray that arrives, and is the same as mu_w = 1.73. The smooth wall takes the largest thrust
and no weight; more friction hangs more of the weight on the wall and lowers the thrust.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from shapely.geometry import box

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
pile = rp.Pile.normal(fpa, 1.0)

fig, ax = plt.subplots(figsize=(6.5, 4.4), constrained_layout=True)
wall = box(0.8, 0.0, 3.0, 2.0)
for mu, col in ((0.0, "C0"), (0.3, "C1"), (1.0, "C2"), (None, "k")):
    p = pile.with_supports(rp.Support(wall, friction=mu))
    t = p.support_traction(0, n=300)
    name = "rough" if mu is None else f"$\\mu_w$ = {mu:g}"
    Fx, Fz = t.resultant
    ax.plot(t.normal, t.y, color=col, lw=2, label=f"normal, {name} (F = {Fx:.3f}, {Fz:.3f})")
    ax.plot(np.abs(t.shear), t.y, color=col, lw=1, ls="--")
ax.set(
    xlabel="traction on the wall ($\\rho g H$): normal (solid), |shear| (dashed)",
    ylabel="height y on the wall",
    title="push wall at x = 0.8 on an FPA pile",
)
ax.legend(fontsize=7)
plt.show()
