"""Beyond the paper: the steepest stable face of a one-sided pile under the two forms of FPA.
==========================================================================================

Sec. 4 of the paper: a pile built from the left half of a normal pile (Fig. 10) can keep a
right-hand face no steeper than beta_max = 19.1 degrees (at phi = 30) if the principal
axes are fixed at burial. Written as ``s_xx/s_zz = 1 - 2 tan(phi) |U|`` instead, FPA
allows beta = phi: the one-sided pile is then just a normal pile about its own apex. The
largest yield function in the pile against the face angle beta, from the exact ray engine
(fixed axes) and the finite-volume march (``|U|`` form, shaded: its error estimate). Beyond
about 31.5 degrees the fixed-axes pile cannot stand at all (a ray leaves through the face).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
betas = np.arange(12.0, 37.0, 1.5)
fixed, absf = [], []
for beta in betas:
    try:
        st = rp.Pile.normal(rp.FPA(sand), 1.0).one_sided(beta).stability(60)
        fixed.append(st.max_upsilon)
    except rp.InadmissibleShapeError:
        fixed.append(np.nan)  # a characteristic leaves through the face: cannot stand
    try:
        st = rp.Pile.normal(rp.FPA(sand, form="abs"), 1.0).one_sided(beta).stability(60)
        absf.append(st.max_upsilon)
    except rp.InadmissibleShapeError:
        absf.append(np.nan)

fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
ax.plot(betas, fixed, "o-", label="fixed principal axes (rays)")
ax.plot(betas, absf, "s--", label=r"$s_{xx}/s_{zz} = 1 - 2\tan\phi\,|U|$ (march)")
ax.fill_between(betas, 1.0, 1.0 + 0.03, color="0.85", label="march's resolution of Υ")
ax.axhline(1.0, color="k", lw=0.8)
ax.axvline(rp.beta_max(30), color="C0", ls=":", label=rf"$\beta_{{max}}$ = {rp.beta_max(30):.1f}°")
ax.axvline(30.0, color="C1", ls=":", label=r"$\beta = \phi$ = 30°")
ax.set(
    xlabel=r"face angle $\beta$ (degrees)",
    ylabel=r"largest $\Upsilon$ in the pile",
    title="one-sided pile (Fig. 10): which face angle stands?",
    ylim=(0.9, 2.1),
)
ax.legend(fontsize=9)
plt.show()
