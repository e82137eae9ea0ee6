"""Fig. 9 (a, b): a pile flattened by carving keeps the fabric of the steeper pile.
================================================================================

Reproduces Fig. 9 (a, b) of the paper. A normal FPA pile with phi = 30 degrees is cut down
grain by grain to a symmetric pile of slope 20 degrees. Its principal axes stay at
psi = 30 degrees (dashed). Its base stress is compared with that of a pile poured from a
material whose repose angle is 20 degrees, with the same final shape: the carved pile has
the larger dip.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

parent = rp.Pile.normal(rp.FPA(rp.Material(30)), height=1.0)
carved = parent.flatten(20.0)
natural = rp.Pile.normal(rp.FPA(rp.Material(20)), height=carved.height)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 4.2), constrained_layout=True)
rp.plotting.draw_pile(ax1, carved)
psi = np.radians(parent.material.psi_deg)
for x0 in np.linspace(-1.4, 1.4, 11):
    s = np.sign(x0) or 1.0
    d = 0.12
    ax1.plot(
        [x0 - s * d * np.sin(psi), x0 + s * d * np.sin(psi)],
        [0.18 + d * np.cos(psi), 0.18 - d * np.cos(psi)],
        "k--",
        lw=0.8,
    )
ax1.set(
    title="(a) flattened to 20°, principal axes still at ψ = 30° (dashed)",
    xlabel="x",
    ylabel="y",
    xlim=(-1.9, 1.9),
)

x = np.linspace(-1.9, 1.9, 1901)
for pile, label in ((carved, "carved from a 30° pile (FPA)"), (natural, "poured at 20° (FPA)")):
    ax2.plot(x, pile.base_stress(x).szz, label=label)
ax2.set(
    title="(b) base stress: the carved pile has the larger dip",
    xlabel="x",
    ylabel=r"$\sigma_{zz}$ on the base",
)
ax2.legend()
plt.show()
