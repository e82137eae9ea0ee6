"""Beyond the paper: the experiment that would decide between the two forms of FPA (Sec. 4).
=========================================================================================

The paper writes fixed principal axes as ``s_xx/s_zz = 1 - 2 sign(x) tan(phi) U``, with
``x`` measured from the centreline of the pile as it was built, and notes that the compact
form ``1 - 2 tan(phi) |U|`` is equivalent for a symmetric pile only. On asymmetric piles
they differ: the fixed-axes form remembers the history (the exact ray engine solves it),
the ``|U|`` form lets the sign of the shear choose the medium (a non-linear closure, solved by
the finite-volume march). Top: the one-sided pile of Fig. 10 (beta = 15 degrees). Bottom:
the apex-fixed asymmetric pile of Fig. 11 (slopes 30 and 12 degrees). Left: base stress
under both forms; middle and right: the yield function Upsilon under each. "Experiments on
asymmetric piles would be a strong test of the theory."
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
forms = {
    "fixed axes (rays)": rp.FPA(sand),
    "|U| form (march)": rp.FPA(sand, form="abs"),
}
shapes = {
    "Fig. 10: one-sided, β = 15°": lambda p: p.one_sided(15),
    "Fig. 11: slopes 30° and 12°": lambda p: p.asymmetric(30, 12),
}

fig, axes = plt.subplots(2, 3, figsize=(16, 7.5), constrained_layout=True)
for row, (title, carve) in zip(axes, shapes.items()):
    piles = {name: carve(rp.Pile.normal(cl, height=1.0)) for name, cl in forms.items()}
    first = next(iter(piles.values()))
    minx, _, maxx, maxy = first.polygon.bounds
    x = np.linspace(minx - 0.05, maxx + 0.05, 1201)
    ax = row[0]
    for (name, pile), style in zip(piles.items(), ("-", "--")):
        b = pile.base_stress(x)
        ax.plot(x, b.szz, style, label=rf"$\sigma_{{zz}}$, {name}")
        if b.error is not None:
            ax.fill_between(x, b.szz - b.error, b.szz + b.error, color="0.7", alpha=0.5)
    ax.axvline(0.0, color="0.5", ls="-.", lw=0.8)
    ax.set(title=title, xlabel="x", ylabel=r"base $\sigma_{zz}$ / $\rho g H$")
    ax.legend(fontsize=8)
    X, Y = np.meshgrid(np.linspace(minx, maxx, 181), np.linspace(0.0, maxy, 91))
    for ax, (name, pile) in zip(row[1:], piles.items()):
        st = pile.stability(80)
        ups = pile.upsilon(X, Y)
        im = ax.pcolormesh(X, Y, ups, vmin=0.0, vmax=1.3, cmap="magma", shading="auto")
        ax.contour(X, Y, ups, levels=[1.0 + 1e-3], colors="c", linewidths=1.2)
        rp.plotting.draw_pile(ax, pile, facecolor="none")
        rp.plotting.draw_centreline(ax, pile)
        ax.set_aspect("auto")
        verdict = "stable" if st.stable else f"yields (Υ up to {st.max_upsilon:.2f})"
        ax.set(
            title=f"Υ, {name}: {verdict}",
            xlabel="x",
            ylabel="y (stretched)",
            xlim=(minx, maxx),
            ylim=(0.0, 1.05 * maxy),
        )
    fig.colorbar(im, ax=row[1:], label=r"$\Upsilon$ (cyan: $\Upsilon = 1$)", shrink=0.8)
plt.show()
