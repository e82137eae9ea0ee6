"""Beyond the paper (Sec. 4, one-sided pile): a surface layer that slipped.
========================================================================

Carving the right half off a normal FPA pile (phi = 30 degrees) leaves a face that stands
up to beta_max = 19.1 degrees (Fig. 10b), if the grains that remain keep their fabric. The
paper notes that an avalanche may instead leave a region whose grains "slipped down to the
right", whose constitutive relation "may revert to that of the right hand part of a normal
pile", so that the repose angle "could again approach phi". Here a layer of thickness d
under the new face is given the right-hand FPA medium (``pile.refabric``) and the largest
Upsilon in the pile (on a 100 x 100 grid and along every free surface) is mapped against
the face angle and d (right). With no slip the face stands up to beta_max. A thin slipped
layer makes matters worse: its interface with the unslipped grains beneath concentrates
stress (left), and the pile yields even under gentle faces. A deep slip lets a face at
phi itself stand, as the paper anticipated (the slipped grains then form the right half of
a normal pile); at intermediate angles the boundary of the slipped region meets the face
near the apex and puts grains there in tension (middle), so the steepest face that stands
does not simply rise with d. (The base stresses of these fabric maps agree with the
finite-volume march to 1e-2 and converge with the grid.)
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from shapely.geometry import LineString

import raypile as rp

sand = rp.Material(30)
fpa = rp.FPA(sand)
parent = rp.Pile.normal(fpa, 1.0)
GRID = 100  # Upsilon is checked on a GRID x GRID mesh and along every free surface


def slipped(beta, d):
    """The one-sided pile with its face at ``beta`` and a slipped layer ``d`` thick."""
    pile = parent.one_sided(beta)
    if d <= 0:
        return pile
    xs, ys = pile.polygon.exterior.xy
    top = int(np.argmax(ys))
    face = LineString([(xs[top], ys[top]), (0.0, 0.0)])  # from the new apex to the foot
    return pile.refabric(face.buffer(d, cap_style="flat"), fpa.right_medium)


b_max = rp.beta_max(30)
betas = np.array([10.0, 15.0, b_max, 22.0, 25.0, 28.0, 29.9])
depths = np.array([0.0, 0.03, 0.1, 0.2, 0.3])
ups = np.array([[slipped(b, d).stability(GRID).max_upsilon for b in betas] for d in depths])

fig, axes = plt.subplots(1, 3, figsize=(15, 4.0), constrained_layout=True)
for ax, d in zip(axes[:2], (0.03, 0.3)):
    pile = slipped(28.0, d)
    st = pile.stability(GRID)
    m = ax.pcolormesh(st.x, st.y, st.upsilon, vmin=0, vmax=1.2, shading="auto", cmap="magma")
    for poly, medium in pile.regions:
        ax.plot(*poly.exterior.xy, color="w" if medium == fpa.right_medium else "0.6", lw=1)
    ax.set(
        aspect="equal",
        xlabel="x",
        ylabel="y",
        title=f"face at 28°, slipped layer {d:g} thick: max Υ = {st.max_upsilon:.2f}",
    )
fig.colorbar(m, ax=axes[:2], label=r"$\Upsilon$", shrink=0.8)
bx = axes[2]
im = bx.imshow(
    np.minimum(ups, 3.0), origin="lower", cmap="RdYlGn_r", vmin=0.5, vmax=1.5, aspect="auto"
)
for i in range(len(depths)):
    for j in range(len(betas)):
        label = f"{ups[i, j]:.2f}" if np.isfinite(ups[i, j]) else "tension"
        bx.text(j, i, label, ha="center", va="center", fontsize=7)
bx.set_xticks(range(len(betas)), [f"{b:.1f}" for b in betas])
bx.set_yticks(range(len(depths)), [f"{d:g}" for d in depths])
bx.set(
    xlabel="face angle β (degrees; 19.1 = β_max)",
    ylabel="slipped layer thickness d",
    title="max Υ (stands where ≤ 1)",
)
plt.show()
