"""Beyond the paper (Sec. 3 and 4 in 3D): truncated, cratered and terraced cones.
==============================================================================

A conical FPA heap (phi = 33 degrees, secondary closure D1) is carved grain by grain after it
was built, keeping its fabric, as Sec. 4 does in 2D. Carved cones have no radial scaling, so
raypile marches the axisymmetric stress equations over the carved meridional section
(``rp.Cone``; the normal cone's march agrees with the RSF ODE to 2e-5). Left: the sections
(mirrored about the axis). Right: the base pressure, each curve carrying exactly its own
weight, ``2 pi int r s_zz dr`` (printed in the legend against the volume). Truncating the
top removes the load above the dip and flattens it; a crater deepens it; a terrace cut into
the flank only changes the pressure outside the ring its characteristics reach.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

cone = rp.Cone.normal(rp.FPA(rp.Material(33)), secondary="D1", height=1.0)
parts = {
    "normal cone (RSF)": cone,
    "truncated at 0.6": cone.truncate(0.6),
    "crater 0.4 deep, walls 15°": cone.crater(depth=0.4, wall_deg=15),
    "terrace at 0.35, bench 0.25": cone.terraced([0.35], 0.25),
}
fig = plt.figure(figsize=(13, 5.2), constrained_layout=True)
left, right = fig.subfigures(1, 2, width_ratios=[1, 1.25])
axes = left.subplots(len(parts), 1, sharex=True)
ax = right.subplots()
r = np.linspace(0.0, cone.polygon.bounds[2], 801)
for a, (name, part) in zip(axes, parts.items()):
    rp.plotting.draw_cone(a, part)
    a.set_title(name, fontsize=9)
    a.set_ylim(-0.05, 1.05)
    b = part.base_stress(r)
    ratio = part.base_force().fz / part.weight
    ax.plot(r, b.szz, label=f"{name}: base force / weight = {ratio:.9f} ({b.method})")
axes[-1].set_xlabel("x")
ax.set(
    xlabel="r",
    ylabel=r"$\sigma_{zz}$ on the base ($\rho g$ = 1, height 1)",
    title="FPA + D1 cone, φ = 33°: base pressure of carved heaps",
)
ax.legend(fontsize=8)
plt.show()
