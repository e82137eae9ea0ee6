"""Fig. 11: an asymmetric pile carved from both halves with the apex kept on the centreline.
=========================================================================================

Reproduces Fig. 11 of the paper: left slope 30 degrees (the repose angle), right slope 12
degrees. Reflection and transmission at the centreline make szz, and with it Upsilon,
jump under the apex, while sxz and sxx are continuous (force balance). The dip survives
on one side only. The finite-volume solution of the stress equations (no rays; crosses)
confirms the jump.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
part = rp.Pile.normal(rp.FPA(sand), height=1.0).asymmetric(30, 12)
x = np.sort(np.concatenate([np.linspace(-0.7, 1.8, 2001), [-1e-12, 1e-12]]))
st = part.base_stress(x)
fv = rp.march(part, nx=400)

fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, constrained_layout=True)
rp.plotting.draw_pile(ax0, part)
rp.plotting.draw_centreline(ax0, part)
ax0.set(title="apex-fixed asymmetric pile: slopes 30° and 12°", ylabel="y")
for comp, lab in (("szz", r"$\sigma_{zz}$"), ("sxz", r"$\sigma_{xz}$"), ("sxx", r"$\sigma_{xx}$")):
    (line,) = ax1.plot(x, getattr(st, comp), label=lab)
    ax1.plot(fv.x[::8], getattr(fv, comp)[::8], "x", color=line.get_color(), ms=4)
ups = st.upsilon(30)
ax1.plot(x, 0.3 * ups, color="0.4", ls="--", label=r"$0.3\,\Upsilon$")
ax1.set(xlabel="x", ylabel="base stress")
ax1.legend(ncol=2)
plt.show()
