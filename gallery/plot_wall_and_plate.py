"""Beyond the paper: a pile against a push wall, and a pile on a sloping plate (Sec. 4).

Left: a normal FPA pile (phi = 30 deg) whose right flank is held by a vertical push wall
at x = 0.8, for a smooth wall, wall friction mu_w = 0.3 and 1.0, and a perfectly rough
wall. Shown: the normal and shear traction the grains put on the wall against height. At a
frictional wall |shear| = mu_w normal holds all along it (the reflection law fixes the
amplitude of the ray leaving the wall). A rough wall mobilises |shear|/normal = cot psi'
of the ray that arrives (1.73 here); it is the same as mu_w = 1.73. Right: the paper's
statement that a pile poured onto a sloping base plate presses on it exactly as the stress
on the inclined plane inscribed through a normal pile. Lines: the traction on a plate at
10 deg through (0, 0.2). Dots: the traction across the same plane cut through the normal
pile without any plate. They are identical.
"""

# %%
import math

import matplotlib.pyplot as plt
import numpy as np
from shapely.geometry import LineString, Polygon, box

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
pile = rp.Pile.normal(fpa, 1.0)

fig, (ax, bx) = plt.subplots(1, 2, figsize=(12.5, 4.4), constrained_layout=True)
wall = box(0.8, 0.0, 3.0, 2.0)
for mu, col in ((0.0, "C0"), (0.3, "C1"), (1.0, "C2"), (None, "k")):
    p = pile.with_supports(rp.Support(wall, friction=mu))
    t = p.support_traction(0, n=300)
    name = "rough" if mu is None else f"$\\mu_w$ = {mu:g}"
    Fx, Fz = t.resultant
    ax.plot(t.normal, t.y, color=col, lw=2, label=f"normal, {name} (F = {Fx:.3f}, {Fz:.3f})")
    ax.plot(np.abs(t.shear), t.y, color=col, lw=1, ls="--")
ax.set(
    xlabel="traction on the wall ($\\rho g H$): normal (solid), |shear| (dashed)",
    ylabel="height y on the wall",
    title="push wall at x = 0.8 on an FPA pile",
)
ax.legend(fontsize=7)

slope = math.tan(math.radians(10.0))
y0 = 0.2
plate = Polygon([(-3, -1), (3, -1), (3, y0 + 3 * slope), (-3, y0 - 3 * slope)])
on_plate = pile.with_supports(rp.Support(plate))
t = on_plate.support_traction(0, n=400)
cut = LineString([(-1.6, y0 - 1.6 * slope), (1.6, y0 + 1.6 * slope)]).intersection(pile.polygon)
c = pile.traction(cut, n=40)
bx.plot(t.x, t.normal, "C3", lw=2, label="on the plate: normal")
bx.plot(t.x, t.shear, "C0", lw=2, label="on the plate: shear")
bx.plot(c.x, c.normal, "o", color="C3", ms=4, label="inscribed plane, no plate: normal")
bx.plot(c.x, c.shear, "o", color="C0", ms=4, label="inscribed plane, no plate: shear")
bx.axhline(0, color="0.7", lw=0.5)
diff = max(abs(a - b) for a, b in zip(t.resultant, c.resultant))  # exact resultants
bx.set(
    xlabel="x along the plate",
    ylabel="traction ($\\rho g H$)",
    title=f"sloping plate = inscribed plane (resultants differ by {diff:.0e})",
)
bx.legend(fontsize=7)
plt.show()
