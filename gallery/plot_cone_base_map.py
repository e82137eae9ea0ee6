"""Beyond the paper (Sec. 3): the base pressure of a heap over the plane, and its ring.
====================================================================================

What a load-cell mat under a conical heap would show. The base pressure of a normal FPA cone
(phi = 33 degrees, D1) and of the same heap truncated at half its height, mapped over the
plane (x, y); the dashed white circle is the ring of maximum pressure. The normal cone has
its dip in the centre and its maximum on a ring at about 0.55 R (``rp.Cone.base_map``);
truncation removes the load that produced the dip, so the centre becomes nearly flat and the
ring moves in. Under BCC (right) there is no dip: the maximum is on the axis (a white cross).
"""

# %%
import matplotlib.pyplot as plt

import raypile as rp

sand = rp.Material(33)
fpa = rp.Cone.normal(rp.FPA(sand), secondary="D1")
cases = {
    "FPA + D1, normal": fpa,
    "FPA + D1, truncated at 0.5": fpa.truncate(0.5),
    "BCC + D1, normal": rp.Cone.normal(rp.BCC(sand), secondary="D1"),
}
fig, axes = plt.subplots(1, 3, figsize=(13, 4.3), constrained_layout=True)
vmax = max(
    float(c.base_stress([c.polygon.bounds[2] * t / 200 for t in range(201)]).szz.max())
    for c in cases.values()
)
for ax, (name, c) in zip(axes, cases.items()):
    im = rp.plotting.plot_base_map(ax, c, 201, vmin=0.0, vmax=vmax)
    ax.set_title(name)
    ax.legend(loc="upper right", fontsize=8)
fig.colorbar(im, ax=axes, label=r"base pressure $\sigma_{zz}$ / ($\rho g H$)", shrink=0.85)
fig.suptitle("base pressure maps of conical heaps (φ = 33°, height H = 1)")
plt.show()
