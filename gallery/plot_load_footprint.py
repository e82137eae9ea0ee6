"""Beyond the paper: the footprint of a small surface load in FPA, BCC and OSL piles.
==================================================================================

A narrow strip load is placed on the right flank of a normal pile (phi = 30 degrees). Its
base response is the Green function of Sec. 2.9 spread over the load. BCC (no centreline
interface) gives two boxes, along its two symmetric rays. FPA sends most of the load
outward (A1 = 3/4) and reflects the inward part at the centreline with R = -1. That
negative box is a relief of the base beneath the other flank. OSL eta = 0.8 and 1.2 lie in
between. Every footprint carries exactly the applied load (checked in the panel titles).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
load = rp.SurfaceLoad(0.45, 0.55, q=1.0)
x = np.linspace(-2.0, 2.0, 4001)
closures = [rp.FPA(sand), rp.BCC(sand), rp.OSL(sand, eta=0.8), rp.OSL(sand, eta=1.2)]
fig, axes = plt.subplots(len(closures), 1, figsize=(8, 8), sharex=True, constrained_layout=True)
for ax, cl in zip(axes, closures):
    pile = rp.Pile.normal(cl, 1.0)
    r = pile.load_response(load)
    ax.fill_between(x, r.base_stress(x).szz, step="mid", alpha=0.6)
    ax.axvline(0, color="0.5", ls="-.", lw=0.8)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_ylabel(r"$\Delta\sigma_{zz}$")
    name = cl.name if cl.name != "OSL" else f"OSL η = {cl.eta:g}"
    ax.set_title(
        f"{name}: R = {cl.R:.2f}, T = {cl.T:.2f}; base force {r.force():.4f} "
        f"= load {load.weight:.4f}",
        fontsize=9,
    )
axes[-1].set_xlabel("x (load on the surface between x = 0.45 and 0.55)")
plt.show()
