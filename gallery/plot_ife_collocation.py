"""Beyond the paper: IFE radial stress fields in milliseconds, by collocation.
===========================================================================

The IFE free surface is a characteristic, so the radial stress field cannot be integrated
in from it; raypile used to shoot for it from the centreline (some 40 bisected
integrations, 2-3 s). It now solves the ODEs as a boundary-value problem
(``raypile.bvp``: Hermite-Simpson collocation in ``x = (1 - S)^(1/2)`` on mean stress and
principal angle, Newton's method), about 10 ms for the plane pile or the IFE + D1 cone.

Left: the base pressure of the plane pile and of the cone at three angles of repose, with
the direct finite-volume marches (``rp.march``, ``rp.march_cone``, which never use the RSF
ODE) as dots. Right: ``s_zz`` under the apex against the angle of repose, and what each
solve cost; below 20 degrees the solver continues from 20 degrees in steps of 2.5
(halved where Newton's method fails).
"""

# %%
import time

import matplotlib.pyplot as plt
import numpy as np

import raypile as rp
from raypile import profile

S = np.linspace(0.0, 1.0, 401)
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6), constrained_layout=True)
for phi, colour in ((15, "C0"), (33, "C1"), (60, "C2")):
    ife = rp.IFE(rp.Material(phi))
    plane = rp.normal_profile(ife, S)
    cone = rp.cone_profile(ife, "D1", S)
    ax.plot(S, plane.szz, color=colour, label=f"plane, φ = {phi}°")
    ax.plot(S, cone.szz, color=colour, ls="--", label=f"cone + D1, φ = {phi}°")
    if phi != 15:  # the marches near 15 degrees need finer grids than a gallery can afford
        r = rp.march(rp.Pile.normal(ife), nx=120)
        right = r.x > 0
        ax.plot(r.x[right] / ife.material.c, r.szz[right], ".", color=colour, ms=3)
        rc = rp.march_cone(ife, "D1", nr=60)
        ax.plot(rc.r / ife.material.c, rc.szz, "o", mfc="none", color=colour, ms=3)
ax.set(
    xlabel="S = r / (c z)  (base: r / R)",
    ylabel=r"$s_{zz} = \sigma_{zz} / \rho g z$",
    title="collocation (lines) and direct marches (dots: plane, rings: cone)",
)
ax.legend(fontsize=8)

angles = np.arange(8.0, 80.1, 2.0)
for kappa, name, style in ((0, "plane", "-"), (1, "cone + D1", "--")):
    b0, cost = [], []
    for phi in angles:
        profile._CACHE.clear()
        ife = rp.IFE(rp.Material(phi))
        t = time.perf_counter()
        prof = rp.normal_profile(ife, [0.0]) if kappa == 0 else rp.cone_profile(ife, "D1", [0.0])
        cost.append(1e3 * (time.perf_counter() - t))
        b0.append(prof.b0)
    bx.plot(angles, b0, "k" + style, label=f"{name}: median {np.median(cost):.0f} ms per solve")
bx.set(
    xlabel="angle of repose φ (degrees)",
    ylabel=r"$s_{zz}(0)$: pressure under the apex / $\rho g h$",
    title="IFE, solved cold at every angle",
)
bx.legend()
plt.show()
