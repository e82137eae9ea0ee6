"""Beyond the paper, testing Sec. 4: a pile on a sloping plate feels the inscribed plane.
======================================================================================

The paper notes that a pile poured onto a sloping base plate presses on it exactly as the
stress on the inclined plane inscribed through a normal pile. Here an FPA pile
(phi = 30 deg) sits on a rigid plate at 10 deg through (0, 0.2). The lines are the normal
and shear traction on the plate (``support_traction``). The dots are the traction across
the same plane cut through the normal pile with no plate (``traction``). They coincide:
only the material above a point loads it.
"""

# %%
import math

import matplotlib.pyplot as plt
from shapely.geometry import LineString, Polygon

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
pile = rp.Pile.normal(fpa, 1.0)

fig, bx = plt.subplots(figsize=(6.5, 4.4), constrained_layout=True)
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
