"""Fig. 12: cutting the top off a normal pile removes the dip.
===========================================================

Reproduces Fig. 12 of the paper: the base stress of a normal FPA pile (phi = 30 degrees,
height H) from which an upper pile of height z_c has been removed. The dip shrinks and
becomes a plateau once half the height is gone. Until then the stress at the centre
(szz = H/2) does not change at all.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

parent = rp.Pile.normal(rp.FPA(rp.Material(30)), height=1.0)
x = np.linspace(-1.8, 1.8, 1801)
fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
ax.plot(x, parent.base_stress(x).szz, color="k", label="$z_c = 0$ (normal pile)")
for zc in (0.1, 0.2, 0.3, 0.4, 0.5, 0.7):
    part = parent.truncate(1.0 - zc)
    ax.plot(x, part.base_stress(x).szz, label=f"$z_c$ = {zc:g} H")
ax.set(xlabel="x / H", ylabel=r"$\sigma_{zz}$ / ($\rho g H$)", title="truncated FPA piles")
ax.legend(fontsize=8)
plt.show()
