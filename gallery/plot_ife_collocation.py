"""Beyond the paper: IFE radial stress fields in milliseconds, by collocation.
===========================================================================

The IFE free surface is a characteristic, so the radial stress field cannot be integrated
in from it; raypile used to shoot for it from the centreline (some 40 bisected
integrations, 2-3 s). It now solves the ODEs as a boundary-value problem
(``raypile.rsf.bvp``: Hermite-Simpson collocation in ``x = (1 - S)^(1/2)`` on mean stress and
principal angle, Newton's method), about 10 ms for the plane pile or the IFE + D1 cone.
With the hoop closures D2 and D3 the stress field crosses a characteristic through the
apex at ``S*`` (``det A`` changes sign), and is solved in two regions matched there, as
OSL cones are (about 20 ms).

Left: the base pressure of the plane pile and of the cone at three angles of repose, with
the direct finite-volume marches (``rp.march``, ``rp.march_cone``, which never use the RSF
ODE) as dots. Middle: the cone at 33 degrees with D1, D2 and D3, ``S*`` marked. Right:
``s_zz`` under the apex against the angle of repose, and what each solve cost; below 20
degrees the solver continues from 20 degrees in steps of 2.5 (halved where Newton's method
fails).
"""

# %%
import time

import matplotlib.pyplot as plt
import numpy as np

import raypile as rp
from raypile.rsf import profile

S = np.linspace(0.0, 1.0, 401)
fig, (ax, mx, bx) = plt.subplots(1, 3, figsize=(15, 4.6), constrained_layout=True)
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

ife = rp.IFE(rp.Material(33))
for sec, colour in (("D1", "C0"), ("D2", "C1"), ("D3", "C3")):
    prof = rp.cone_profile(ife, sec, S)
    mx.plot(S, prof.szz, color=colour, label=f"{prof.label}")
    rc = rp.march_cone(ife, sec, nr=60)
    mx.plot(rc.r / ife.material.c, rc.szz, "o", mfc="none", color=colour, ms=3)
    if prof.S0 is not None:
        mx.axvline(prof.S0, color=colour, ls=":", lw=1)
        mx.annotate(f"S* = {prof.S0:.3f}", (prof.S0, 0.05), color=colour, rotation=90, fontsize=8)
mx.set(
    xlabel="S = r / (c z)",
    ylabel=r"$s_{zz}$",
    title="IFE cone, φ = 33°: one region (D1), two (D2, D3)",
)
mx.legend(fontsize=8)

angles = np.arange(8.0, 80.1, 2.0)
for sec, name, style in (
    (None, "plane", "k-"),
    ("D1", "cone + D1", "C0--"),
    ("D2", "cone + D2", "C1--"),
    ("D3", "cone + D3", "C3:"),
):
    b0, cost = [], []
    # below about 11 degrees IFE + D2 is marched (its inner collocation does not converge)
    todo = angles[angles >= 12.0] if sec == "D2" else angles
    for phi in todo:
        profile.clear_cache()
        ife = rp.IFE(rp.Material(phi))
        t = time.perf_counter()
        if sec is None:
            prof = rp.normal_profile(ife, [0.0])
        else:
            prof = rp.cone_profile(ife, sec, [0.0])
        cost.append(1e3 * (time.perf_counter() - t))
        b0.append(prof.b0)
    bx.plot(todo, b0, style, label=f"{name}: median {np.median(cost):.0f} ms per solve")
bx.set(
    xlabel="angle of repose φ (degrees)",
    ylabel=r"$s_{zz}(0)$: pressure under the apex / $\rho g h$",
    title="IFE, solved cold at every angle",
)
bx.legend()
plt.show()
