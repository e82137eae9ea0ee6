"""Fig. 8: the yield function Upsilon(S) in a conical pile for FPA, IFE and BCC (D1).
==================================================================================

Reproduces Fig. 8 of the paper. IFE is at yield everywhere by definition. For FPA and BCC
in 3D, Upsilon reaches 1 only at the free surface. The paper's caption calls the cusps on
its FPA and BCC curves shooting artefacts; raypile integrates up to the characteristic
through the apex (dotted) and matches there, so only the genuine kink of the solution
remains.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

m = rp.Material(33)
S = np.linspace(0, 1, 1601)
fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
for cl in (rp.FPA(m), rp.IFE(m), rp.BCC(m)):
    prof = rp.cone_profile(cl, "D1", S)
    (line,) = ax.plot(S, prof.upsilon, label=cl.name)
    if prof.S0:
        ax.axvline(prof.S0, color=line.get_color(), ls=":", lw=0.8)
ax.axhline(1.0, color="0.6", lw=0.8)
ax.set(
    xlabel="S = r/(c z)",
    ylabel=r"$\Upsilon$",
    ylim=(0, 1.08),
    title=r"yield function in a cone ($D_1$, $\phi$ = 33°)",
)
ax.legend()
plt.show()
