"""Beyond the paper: the base pressure under a kidney-shaped 3D stockpile.
=======================================================================

A stacker that slews about a pivot at the origin pours along an arc of radius 3 through
180 degrees (``rp.Heap.stockpile(fpa, path=rp.arc(...))``): a curved ridge 1 high with
a half cone at each end, of FPA sand with a repose angle of 25 degrees (hoop closure D1).
Left: the base pressure szz over the plan from the 3D depth march, with the stacker's
path dashed and two sections marked. The dip under the ridge line follows the curve. The
flanks are not alike. On the inner flank the fabric (pointing away from the path)
converges towards the pivot, and the line of maximum pressure carries 0.84, a little more
than the 0.83 of a straight ridge. On the outer flank the fabric fans out as on a cone,
and the maximum is lower, 0.77 (a cone of this sand has 0.63 on its ring). Right: the
sections across the ridge at mid-arc and at 45 degrees against the exact 2D pile of the
same height (``rp.Pile.normal``), with the inner flank on the left. The shading is the
march's error estimate (0.03 to 0.06 at the maxima). It is largest on the ridge line, where
the fabric flips from one side to the other across a staircase of cells, and at the ends
of the path, where the curved ridge line meets the conical ends obliquely to the grid. No
grid lies along a curved ridge line, so the march takes the Lax-Friedrichs flux at the
faces along it, first order there, and says so (an AccuracyWarning; see the heaps guide,
"Ridge lines and the line of shear").
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

fpa = rp.FPA(rp.Material(25))
radius = 3.0
# a polyline: each kink fans the fabric (a small cone outside it, a crease inside), so
# the pieces are kept under two cells long
path = rp.arc((0.0, 0.0), radius, -90, 90, segments=96)
heap = rp.Heap.stockpile(fpa, path=path, height=1.0, cells=128)
res = heap.solver().result
g = res.grid
szz = np.where(heap.surface(*np.meshgrid(g.x, g.y)) > 0, res.szz, np.nan)

fig, (ax, bx) = plt.subplots(
    1, 2, figsize=(13, 6.2), width_ratios=[1, 1.15], constrained_layout=True
)
im = ax.pcolormesh(g.xe, g.ye, szz, cmap="viridis", vmin=0.0)
ax.contour(g.x, g.y, szz, levels=np.arange(0.1, 0.85, 0.1), colors="w", linewidths=0.6)
ax.plot(*np.asarray(path).T, "w--", lw=1.1, label="the stacker's path")
ax.plot(0, 0, "k+", ms=10, label="pivot")
half = 1.0 / np.tan(np.radians(25))  # the half-width of the ridge's foot
sections = {0: "C1", 45: "C3"}
for deg, colour in sections.items():
    a = np.radians(deg)
    r = np.array([radius - half, radius + half])
    ax.plot(r * np.cos(a), r * np.sin(a), color=colour, lw=1.6, label=f"section at {deg}°")
ax.set(aspect="equal", xlabel="x", ylabel="y", title="kidney stockpile, φ = 25°: base pressure")
ax.legend(loc="lower left", fontsize=8, facecolor="0.3", labelcolor="w", framealpha=0.8)
fig.colorbar(im, ax=ax, shrink=0.8, label=r"$\sigma_{zz}$ / ($\rho g H$)")

# %%
# Sections across the ridge, from the inner foot to the outer one.
u = np.linspace(-half, half, 401)
bx.plot(
    u,
    rp.Pile.normal(fpa, 1.0).base_stress(u).szz,
    "k-",
    lw=2.2,
    alpha=0.4,
    label="straight ridge: exact 2D pile",
)
for deg, colour in sections.items():
    a = np.radians(deg)
    b = heap.base_stress((radius + u) * np.cos(a), (radius + u) * np.sin(a))
    ls = "-" if deg == 0 else "--"
    bx.plot(u, b.szz, color=colour, ls=ls, lw=1.3, label=f"kidney, section at {deg}°")
    bx.fill_between(u, b.szz - b.error, b.szz + b.error, color=colour, alpha=0.2, lw=0)
bx.axvline(0, color="0.5", lw=0.7)
bx.text(-half + 0.05, 0.9, "inner flank\n(towards the pivot)", fontsize=9, va="top")
bx.text(half - 0.05, 0.9, "outer flank", fontsize=9, va="top", ha="right")
bx.set(xlabel="distance from the ridge line (outwards from the pivot)", ylim=(0, 0.95))
bx.set(ylabel=r"$\sigma_{zz}$ / ($\rho g H$)", title="sections across the curved ridge")
bx.legend(fontsize=8, loc="lower center")
plt.show()
