"""Fig. 6: base pressure under a conical FPA pile, secondary closures D1 and D2.
=============================================================================

Reproduces Fig. 6 of the paper: the vertical stress on the base of a cone, normalised by the
mean base pressure (the pile's weight over its base area), against r/R. FPA has no
adjustable parameter once phi and the secondary closure are fixed. Both closures give a
dip under the apex: about 41% below the maximum with D1, 20% with D2.

The experimental data of Smid & Novosad (quartz sand and NPK-1 fertiliser, piles 20-60 cm
high) are not shipped with raypile: the digitised points are not ours to redistribute. The
dashed line marks the published reference level instead: their largest pile has a central
minimum about 30% below the maximum. ``rp.load_measurements`` reads your own two-column CSV
of r/R and pressure for overlay.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

fpa = rp.FPA(rp.Material(33))
S = np.linspace(0, 1, 801)
fig, ax = plt.subplots(figsize=(8, 4.8), constrained_layout=True)
for sec, style in (("D1", "-"), ("D2", "--")):
    prof = rp.cone_profile(fpa, sec, S)
    p = prof.normalised()
    ax.plot(S, p, style, label=f"FPA + {sec}: dip {100 * (1 - p[0] / p.max()):.0f}%")
    peak = p.max()
ax.axhline(0.7 * peak, color="0.4", ls=":", lw=1)
ax.text(
    0.02,
    0.7 * peak + 0.02,
    "Smid & Novosad: centre ~30% below the maximum (reference level)",
    fontsize=8,
    color="0.3",
)
ax.set(
    xlabel="r / R",
    ylabel="base pressure / mean base pressure",
    title=r"conical FPA pile, $\phi$ = 33° (data not shipped; see docstring)",
)
ax.legend()
plt.show()
