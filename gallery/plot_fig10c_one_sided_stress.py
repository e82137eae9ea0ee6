"""Fig. 10 (c): base stress and yield function of the one-sided pile (beta = 15 degrees).
======================================================================================

Reproduces Fig. 10 (c) of the paper. The pile carved from the left half of a normal FPA pile
(phi = 30 degrees) with a right face at 15 degrees has no dip but a lopsided hump. Its
maximum lies left of the new apex (arrow), where the outgoing ray from the apex meets the
base (dotted line).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
part = rp.Pile.normal(rp.FPA(sand), height=1.0).one_sided(15.0)
apex = max(part.polygon.exterior.coords, key=lambda p: p[1])
x = np.linspace(-sand.c, 0.0, 2001)
st = part.base_stress(x)

fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, constrained_layout=True)
rp.plotting.draw_pile(ax0, part)
foot = apex[0] - rp.FPA(sand).c1 * apex[1]
ax0.plot([apex[0], foot], [apex[1], 0], "k:", lw=1)
ax0.set(title="one-sided pile, right face 15°", ylabel="y")
ax1.plot(x, st.szz, label=r"$\sigma_{zz}$")
ax1.plot(x, st.upsilon(30) * st.szz.max(), label=r"$\Upsilon$ (scaled to the max of $\sigma_{zz}$)")
ax1.annotate(
    "apex", (apex[0], 0), xytext=(apex[0], -0.12), ha="center", arrowprops={"arrowstyle": "->"}
)
ax1.axvline(foot, color="k", ls=":", lw=1)
ax1.set(xlabel="x", ylabel="base stress", ylim=(-0.15, None))
ax1.legend()
plt.show()
