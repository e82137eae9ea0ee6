"""Beyond the paper (Secs. 1.1, 2.10): Trollope and Edwards-Oakeshott beside the closures.
=======================================================================================

Base stress of a 2D pile (phi = 30 degrees) in five models:

* BCC and FPA (rays of the medium, reflection at the centreline);
* Trollope's "systematic arching" three-ray model for k = 1 (identical to BCC), 0.5 and 0
  (full arching: zero stress under the apex);
* Edwards-Oakeshott arches parallel to the free surface, which overpredict the dip and
  jump at the edge.

The right panel compares cones: FPA + D1 and the Edwards-Oakeshott nested cones.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

m = rp.Material(30)
S = np.linspace(0, 1.05, 1051)
fig, (ax, ax2) = plt.subplots(1, 2, figsize=(13, 4.4), constrained_layout=True)
ax.plot(S, rp.normal_profile(rp.BCC(m), S).szz, lw=2.5, alpha=0.5, label="BCC")
ax.plot(S, rp.normal_profile(rp.FPA(m), S).szz, lw=2, label="FPA")
for k, ls in ((1.0, ":"), (0.5, "--"), (0.0, "-.")):
    t = rp.trollope_profile(m, k, S)
    ax.plot(S, t.szz, "k", ls=ls, lw=1, label=t.label)
eo = rp.edwards_oakeshott_profile(S)
ax.plot(S, eo.szz, color="C3", label="Edwards-Oakeshott arches")
ax.set(xlabel="S = x / R", ylabel=r"$s_{zz}$ at the base", title=r"2D pile, $\phi$ = 30°")
ax.legend(fontsize=8)

S3 = np.linspace(0, 1.05, 1051)
ax2.plot(S3, rp.cone_profile(rp.FPA(rp.Material(30)), "D1", S3).normalised(), label="FPA + D1")
ax2.plot(
    S3,
    3 * rp.edwards_oakeshott_profile(S3, "cone").szz,
    color="C3",
    label="Edwards-Oakeshott nested cones",
)
ax2.set(xlabel="r / R", ylabel="pressure / mean pressure", title="cone")
ax2.legend(fontsize=8)
plt.show()
