"""Beyond the paper: faces parallel to a characteristic carry the weight exactly.
==============================================================================

A free surface parallel to one of the light rays (Sec. 2.9) is the limit of what can stand:
no ray leaves through it, but the ray along it carries stress right up to the face. Three
such shapes carved from a normal FPA pile (phi = 30 degrees): a crater whose inner walls
lie at psi = 30 degrees, parallel to the inward rays; a small copy of the pile moved
sideways, whose left face is parallel to the inward ray of the right-hand medium; and the
one-sided pile of Fig. 10 with its new face at psi. Top: the shape, with the ray family the
face is parallel to. Bottom: the exact base stress (line) against an independent per-ray
shapely intersection (dots), and the base force against the weight. Each face makes the
base stress jump at its foot, and the base still carries the weight to rounding.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from shapely import affinity

import raypile as rp
from raypile.rays.reference import base_szz_by_intersections

fpa = rp.FPA(rp.Material(30))
parent = rp.Pile.normal(fpa, height=1.0)
shapes = {
    "crater, inner walls at ψ": parent.crater(0.3, 30),
    "small copy moved sideways": parent.carve(
        affinity.translate(affinity.scale(parent.polygon, 0.4, 0.4, origin=(0, 0)), 0.7)
    ),
    "one-sided, face at ψ": parent.one_sided(30),
}
# the ray family each shape's special face is parallel to: (medium, slope dx/dz)
family = {
    "crater, inner walls at ψ": fpa.right_medium.v_minus,
    "small copy moved sideways": fpa.right_medium.v_minus,
    "one-sided, face at ψ": fpa.left_medium.v_plus,
}

fig, axes = plt.subplots(2, 3, figsize=(14, 6.5), constrained_layout=True)
for k, (name, pile) in enumerate(shapes.items()):
    top, bottom = axes[:, k]
    rp.plotting.draw_pile(top, pile)
    rp.plotting.draw_centreline(top, pile)
    v = family[name]
    minx, _, maxx, maxy = parent.polygon.bounds
    for x0 in np.linspace(minx, maxx, 15):  # the ray family, drawn faintly
        top.plot([x0, x0 + v * maxy], [maxy, 0.0], color="C0", lw=0.5, alpha=0.35)
    top.set(title=name, xlim=(minx - 0.1, maxx + 0.1), ylim=(-0.05, 1.05))

    b = pile.base_breakpoints()
    x = np.linspace(b[0], b[-1], 1201)
    bottom.plot(x, pile.base_stress(x).szz, color="C3", label=r"exact $\sigma_{zz}$")
    xs = np.linspace(b[0], b[-1], 23)[1:-1]
    bottom.plot(xs, base_szz_by_intersections(pile, xs), "k.", label="per-ray shapely check")
    f = pile.base_force()
    bottom.set(
        title=f"base force / weight − 1 = {f.fz / pile.weight - 1:.1e}, net shear {f.fx:.0e}",
        xlabel="x",
        ylabel=r"base $\sigma_{zz}$ ($\rho g$ = 1)",
        xlim=(minx - 0.1, maxx + 0.1),
    )
    bottom.legend(fontsize=8)
fig.suptitle("faces parallel to a light ray: admissible, exact, and the base carries the weight")
plt.show()
