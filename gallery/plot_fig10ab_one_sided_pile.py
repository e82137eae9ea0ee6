"""Fig. 10 (a, b): a pile carved from one half of a normal pile, and its steepest face.
====================================================================================

Reproduces Fig. 10 (a, b) of the paper. All the material of the new pile comes from the left
half of a normal FPA pile, so the fabric is the same throughout and the parent's
centreline (dash-dotted) lies outside the pile. (b) The steepest stable right-hand slope
beta_max against phi: the closed form tan(psi - beta) = tan^3 psi (line) against the
ray engine's own search for Upsilon <= 1 (dots). At phi = 30 degrees, beta_max = 19.1
degrees.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
parent = rp.Pile.normal(rp.FPA(sand), height=1.0)
part = parent.one_sided(rp.beta_max(30))

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 4.3), constrained_layout=True)
rp.plotting.draw_pile(ax1, part)
rp.plotting.draw_centreline(ax1, part)
psi = np.radians(sand.psi_deg)
for x0 in np.linspace(-1.5, -0.3, 6):
    d = 0.1
    ax1.plot(
        [x0 + d * np.sin(psi), x0 - d * np.sin(psi)],
        [0.12 + d * np.cos(psi), 0.12 - d * np.cos(psi)],
        "k--",
        lw=0.8,
    )
ax1.set(
    title=f"(a) left half only, right face at β_max = {rp.beta_max(30):.2f}°",
    xlabel="x",
    ylabel="y",
    xlim=(-1.9, 0.5),
)

phis = np.linspace(10, 50, 41)
ax2.plot(phis, [rp.beta_max(p) for p in phis], label=r"closed form $\tan(\psi-\beta)=\tan^3\psi$")
phis_e = phis[::4]
ax2.plot(phis_e, [rp.beta_max(p, method="rays") for p in phis_e], "o", label="ray engine")
ax2.plot(phis, phis, "k:", label=r"$\beta = \phi$")
ax2.set(
    xlabel=r"$\phi$ (degrees)", ylabel=r"$\beta_{max}$ (degrees)", title="(b) steepest stable face"
)
ax2.legend()
plt.show()
