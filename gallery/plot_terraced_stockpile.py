"""Beyond the paper: a terraced stockpile, and what the terraces do to the base.
=============================================================================

A normal FPA pile (phi = 30 degrees) has two benches cut into each flank. The faces
between benches are parallel to the original flanks, so they stay at the repose angle. The
figure shows the carved pile with its principal stress ellipses, and the base stress
against the uncut pile. Each bench removes load from the outer part of the base along the
outward characteristics. The dip under the apex remains.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Ellipse

import raypile as rp

parent = rp.Pile.normal(rp.FPA(rp.Material(30)), height=1.0)
terr = parent.terraced([0.22, 0.5], bench=0.25)
fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(9, 7), sharex=True, constrained_layout=True)
rp.plotting.draw_pile(ax0, terr)
gx, gy = np.meshgrid(np.linspace(-1.5, 1.5, 17), np.linspace(0.05, 0.75, 6))
st = terr.stress(gx, gy)
ok = ~np.isnan(st.szz)
scale = 0.09 / np.nanmax(st.P + st.R)
for x, y, P, R, ang in zip(gx[ok], gy[ok], st.P[ok], st.R[ok], st.psi[ok]):
    ax0.add_patch(
        Ellipse(
            (x, y), 2 * scale * (P - R), 2 * scale * (P + R), angle=ang, facecolor="C3", alpha=0.5
        )
    )
ax0.set(title="terraced FPA stockpile (benches at 0.22 H and 0.5 H)", ylabel="y")
x = np.linspace(-1.8, 1.8, 1801)
ax1.plot(x, parent.base_stress(x).szz, "k--", label="uncut pile")
ax1.plot(x, terr.base_stress(x).szz, label="terraced")
ax1.set(xlabel="x", ylabel=r"$\sigma_{zz}$ on the base")
ax1.legend()
stab = terr.stability(120)
ax1.text(0.02, 0.9, stab.verdict, transform=ax1.transAxes, fontsize=8)
plt.show()
