"""Fig. 7: cones with different primary closures, all with secondary closure D1.
=============================================================================

Reproduces Fig. 7 of the paper: IFE and BCC give no dip, FPA (eta = 1) a clear one, and OSL
with eta = 0.8 and 1.2 brackets FPA. Normalised as in Fig. 6 (pressure over mean base
pressure).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

m = rp.Material(33)
S = np.linspace(0, 1, 801)
closures = [rp.IFE(m), rp.BCC(m), rp.FPA(m), rp.OSL(m, eta=0.8), rp.OSL(m, eta=1.2)]
fig, ax = plt.subplots(figsize=(8, 4.8), constrained_layout=True)
for cl in closures:
    prof = rp.cone_profile(cl, "D1", S)
    name = cl.name if cl.name != "OSL" else f"OSL η = {cl.eta:g}"
    ax.plot(S, prof.normalised(), label=name)
ax.set(
    xlabel="r / R",
    ylabel="base pressure / mean base pressure",
    title=r"primary closures with $D_1$, $\phi$ = 33°",
)
ax.legend()
plt.show()
