"""Fig. 4: the (mu, eta) plane of OSL closures, with IFS lines and Coulomb bounds.
===============================================================================

Reproduces Fig. 4 of the paper. A normal pile must satisfy incipient failure at its surface,
which puts the OSL parameters on the IFS line eta = eta0 (1 - mu tan phi) (full line for
phi = 30 degrees, dashed for 10 degrees). Only the segment between Rankine's coefficients
(dash-dotted: R_P passive failure at the centre, R_A active) is Coulomb-admissible. BCC
(open symbols) sits on mu = 0, FPA (filled) on eta = 1; mu < 0 gives a dip, mu > 0 a hump.
raypile refuses parameters off the admissible segment with CoulombBoundsError.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

fig, ax = plt.subplots(figsize=(7, 5.5), constrained_layout=True)
for phi, ls, col in ((30, "-", "C0"), (10, "--", "C1")):
    m = rp.Material(phi)
    mu_lo = (1 - m.eta_max / m.eta0) / m.tan_phi
    mu_hi = (1 - m.eta_min / m.eta0) / m.tan_phi
    mu = np.linspace(-7.5, 2.5, 400)
    ax.plot(
        mu, m.eta0 * (1 - mu * m.tan_phi), ls=ls, color=col, label=f"IFS line, $\\phi$ = {phi}°"
    )
    for mu_b, name in ((mu_lo, "$R_P$"), (mu_hi, "$R_A$")):
        eta_b = m.eta0 * (1 - mu_b * m.tan_phi)
        ax.plot([mu_b, mu_b], [eta_b - 0.35, eta_b + 0.35], ls="-.", color=col, lw=1)
        ax.annotate(name, (mu_b, eta_b + 0.37), ha="center", color=col, fontsize=9)
    bcc, fpa = rp.BCC(m), rp.FPA(m)
    ax.plot(bcc.mu, bcc.eta, "o", mfc="white", mec=col, ms=8)
    ax.plot(fpa.mu, fpa.eta, "o", color=col, ms=8)
ax.plot([], [], "o", mfc="white", mec="k", label="BCC")
ax.plot([], [], "o", color="k", label="FPA")
ax.axvline(0, color="0.7", lw=0.8)
ax.axhline(1, color="0.7", lw=0.8)
ax.text(-6.5, 0.12, "dip ($\\mu$ < 0)", fontsize=9)
ax.text(0.5, 0.12, "hump ($\\mu$ > 0)", fontsize=9)
ax.set(
    xlabel=r"$\mu$",
    ylabel=r"$\eta$",
    xlim=(-7.5, 2.5),
    ylim=(0, 4.6),
    title="OSL parameters of a normal pile",
)
ax.legend(loc="upper right")
plt.show()
