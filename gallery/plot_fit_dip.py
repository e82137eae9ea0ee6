"""Beyond the paper: the eta that makes Smid & Novosad's 30% dip
=================================================================

Sec. 3 of the paper fits nothing: FPA has no adjustable parameter, and its dip under a cone
of repose angle 33 deg is 41% with D1 and 20% with D2, bracketing the data. Here the one
measured number raypile ships for those piles, ``rp.reference_data["smid_novosad_1981"]``
(a central pressure about 30% below the maximum for the largest pile, repose angle
33 +/- 1 deg), is used to fit the OSL parameter ``eta``: the dip is a smooth function of
``eta`` and a root finder solves ``dip(eta) = 0.30``. The band is the spread from the
+/- 1 deg of the repose angle.

With D1 the answer is ``eta`` = 0.82, 0.79-0.85 over the angle's range (a little below
FPA's 1: the axis slightly less passive). With D2 no admissible ``eta`` reaches 30%: its
dip is largest at the D2 axis bound ``eta = 1`` (FPA, 20%), so the 30% dip argues for D1,
as the paper found for the sand.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from scipy.optimize import brentq

import raypile as rp

ref = rp.reference_data["smid_novosad_1981"]
target = ref.facts["central_dip"].value
phi0 = ref.facts["repose_deg"].value
dphi = ref.facts["repose_deg"].uncertainty
S = np.linspace(0.0, 1.0, 1001)


def dip(eta, phi, sec):
    p = rp.cone_profile(rp.OSL(rp.Material(phi), eta=eta), sec, S, method="rsf").szz
    return 1.0 - p[0] / p.max()


fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6), constrained_layout=True)
fits = {}
for sec, color, (lo, hi) in (("D1", "C0", (0.6, 1.6)), ("D2", "C1", (0.47, 1.0))):
    etas = np.linspace(lo, hi, 31)
    curves = {phi: [dip(e, phi, sec) for e in etas] for phi in (phi0 - dphi, phi0, phi0 + dphi)}
    ax.fill_between(etas, curves[phi0 - dphi], curves[phi0 + dphi], color=color, alpha=0.25)
    ax.plot(etas, curves[phi0], color=color, label=f"OSL + {sec}, phi = {phi0:g} ± {dphi:g}°")
    if max(curves[phi0]) > target:
        fits[sec] = [
            brentq(lambda e, f=phi, d=sec: dip(e, f, d) - target, lo, hi, xtol=1e-10)
            for phi in (phi0 - dphi, phi0, phi0 + dphi)
        ]
ax.axhline(target, color="0.3", ls=":", lw=1)
ax.text(0.62, target + 0.01, "Smid & Novosad: about 30% (largest pile)", fontsize=8, color="0.3")
lo_e, best, hi_e = sorted(fits["D1"])[0], fits["D1"][1], sorted(fits["D1"])[-1]
ax.plot([best], [target], "o", color="C0")
ax.axvline(1.0, color="0.6", ls="--", lw=0.8)
ax.text(1.01, 0.02, "FPA (eta = 1)\nD2 axis bound", fontsize=8, color="0.4")
ax.set_xlabel("eta  (s_rr / s_zz on the axis)")
ax.set_ylabel("dip = 1 - p(0) / p_max")
ax.set_title(
    f"fitted: eta = {best:.3f} (range {lo_e:.3f}-{hi_e:.3f} from phi ± {dphi:g}°)", fontsize=10
)
ax.legend(fontsize=8, loc="upper left")

m = rp.Material(phi0)
for cl, sec, style, label in (
    (rp.OSL(m, eta=best), "D1", "-", f"OSL + D1, eta = {best:.3f} (fitted)"),
    (rp.FPA(m), "D1", "--", "FPA + D1 (paper, no parameter)"),
    (rp.FPA(m), "D2", ":", "FPA + D2 (paper, no parameter)"),
):
    prof = rp.cone_profile(cl, sec, S)
    p = prof.normalised()
    bx.plot(S, p, style, label=f"{label}: dip {100 * (1 - p[0] / p.max()):.0f}%")
bx.set_xlabel("r / R")
bx.set_ylabel("base pressure / mean base pressure")
bx.set_title("the fitted cone against FPA (cf. Fig. 6)", fontsize=10)
bx.set_ylim(bottom=0)
bx.legend(fontsize=8, loc="lower center")
plt.show()
