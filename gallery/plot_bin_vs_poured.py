"""Beyond the paper (Sec. 4, last paragraphs): same shape, different history.
==========================================================================

Two piles of exactly the same triangular shape (phi = 30 degrees). One was poured from a
point source (FPA fabric, centreline). The other was filled into a bin whose walls were
then removed without slip (principal axes vertical: a uniform BCC medium,
``rp.Pile.bin``). The poured pile has the dip and the bin-filled one a plateau. Measuring
the base stress tells how a pile was made.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
poured = rp.Pile.normal(rp.FPA(sand), 1.0)
binned = rp.Pile.bin(sand, poured.polygon)
x = np.linspace(-1.9, 1.9, 1901)
fig, ax = plt.subplots(figsize=(8, 4.2), constrained_layout=True)
for pile, label in (
    (poured, "poured from a point source (FPA)"),
    (binned, "bin-filled, walls removed"),
):
    st = pile.base_stress(x)
    ax.plot(x, st.szz, label=label + r": $\sigma_{zz}$")
    ax.plot(x, st.sxz, ls="--", color=ax.lines[-1].get_color(), label=r"$\sigma_{xz}$")
ax.set(xlabel="x", ylabel="base stress", title="one shape, two histories")
ax.legend(fontsize=8)
plt.show()
