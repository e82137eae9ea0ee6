"""Beyond the paper: carved IFE piles next to FPA (non-linear closure on the march).
=================================================================================

Incipient failure everywhere (IFE, Sec. 2.5) is non-linear, so stress does not run along
straight rays; raypile solves IFE piles of any shape by the finite-volume march. A normal,
a truncated and a cratered pile (inner walls at 20 degrees) at phi = 30 degrees: base
pressure under IFE (march; the normal pile against its RSF solution, dots) and FPA
(exact rays), and the vertical stress inside the cratered IFE pile.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
carvings = {
    "normal": lambda p: p,
    "truncated at 0.6": lambda p: p.truncate(0.6),
    "crater 0.4 deep, walls 20°": lambda p: p.crater(0.4, 20.0),
}
x = np.linspace(-1.8, 1.8, 721)
fig, axes = plt.subplots(2, 2, figsize=(13, 8), constrained_layout=True)
for (name, carve), ax in zip(carvings.items(), axes.ravel()):
    ife = carve(rp.Pile.normal(rp.IFE(sand), 1.0))
    fpa = carve(rp.Pile.normal(rp.FPA(sand), 1.0))
    b = ife.base_stress(x)
    ax.plot(x, b.szz, label=f"IFE ({b.method}, error ≤ {np.max(b.error):.1e})")
    ax.plot(x, fpa.base_stress(x).szz, "--", label="FPA (rays)")
    if name == "normal":
        prof = rp.normal_profile(rp.IFE(sand), np.linspace(0, 1, 15))
        S = prof.S * sand.c
        ax.plot(
            np.concatenate([-S[::-1], S]),
            np.concatenate([prof.szz[::-1], prof.szz]),
            "k.",
            label="IFE radial stress field",
        )
    ax.set(title=name, xlabel="x", ylabel=r"base $\sigma_{zz}$ / $\rho g H$")
    ax.legend(fontsize=8)
ax = axes[1, 1]
crater = carvings["crater 0.4 deep, walls 20°"](rp.Pile.normal(rp.IFE(sand), 1.0))
X, Y = np.meshgrid(np.linspace(-1.8, 1.8, 241), np.linspace(0, 1, 81))
im = ax.pcolormesh(X, Y, crater.stress(X, Y).szz, cmap="viridis", shading="auto")
rp.plotting.draw_pile(ax, crater, facecolor="none")
fig.colorbar(im, ax=ax, label=r"$\sigma_{zz}$ / $\rho g H$")
ax.set(title="σzz inside the cratered IFE pile (march)", xlabel="x", ylabel="y", aspect="equal")
plt.show()
