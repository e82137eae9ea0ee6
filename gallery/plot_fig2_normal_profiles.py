"""Fig. 2: stresses, yield function and principal angle of the normal 2D pile.
===========================================================================

Reproduces Fig. 2 (a-c) of Wittmer, Cates & Claudin for phi = 30 degrees: the reduced
stresses s_zz and s_zr against S = r/(c z) for IFE (solved numerically, by collocation), BCC
and FPA (radial-stress-field ODEs; they agree with the closed forms to 1e-9), then the
yield function Upsilon and the angle Psi of the major principal axis. FPA has a dip at the
centre, BCC a plateau, IFE a hump.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
S = np.linspace(0, 1, 801)
closures = {"IFE": rp.IFE(sand), "BCC": rp.BCC(sand), "FPA": rp.FPA(sand)}
styles = {"IFE": "C0", "BCC": "C2", "FPA": "C3"}
profiles = {name: rp.normal_profile(cl, S) for name, cl in closures.items()}

# %%
fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
ax = axes[0]
for name, p in profiles.items():
    ax.plot(S, p.szz, color=styles[name], label=f"{name} $s_{{zz}}$")
    ax.plot(S, p.sxz, color=styles[name], ls="--", label=f"{name} $s_{{zr}}$")
ax.set(xlabel="S = r/(c z)", ylabel="reduced stress", title="(a) stresses, $\\phi$ = 30°")
ax.legend(fontsize=8, ncol=2)

ax = axes[1]
for name, p in profiles.items():
    ax.plot(S, p.upsilon, color=styles[name], label=name)
ax.axhline(1, color="0.6", lw=0.8)
ax.set(xlabel="S", ylabel=r"$\Upsilon = R/(P\sin\phi)$", title="(b) yield function", ylim=(0, 1.1))
ax.legend()

ax = axes[2]
for name, p in profiles.items():
    ax.plot(S, p.psi, color=styles[name], label=name)
ax.axhline(sand.psi_deg, color="0.6", lw=0.8, ls=":")
ax.set(xlabel="S", ylabel=r"$\Psi$ (degrees)", title="(c) principal axis angle")
ax.legend()
fig.suptitle("Normal 2D pile: IFE (hump), BCC (plateau), FPA (dip)")
plt.show()
