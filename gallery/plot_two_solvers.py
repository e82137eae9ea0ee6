"""Beyond the paper: two independent solvers behind one interface, checking each other.
=====================================================================================

Every body answers through a solver (``body.solver(method)``, :mod:`raypile.solvers`), and
each geometry has two that share no code. Left: the base of the truncated asymmetric FPA
pile of Fig. 11 (slopes 30 and 12 degrees, cut at 0.6) from the exact ray engine
(``method="rays"``, the Green-function sum of Sec. 2.9) and from the finite-volume march of
the stress equations (``method="march"``, no rays). Right: the normal FPA + D1 cone
(Sec. 3, Fig. 7) from the radial stress field (``"rsf"``) and from the axisymmetric march.
Below each: the march minus the exact solver, inside the march's own error estimate (twice
its change from a grid half as fine). The difference is largest where the exact stress is
not smooth: the jump of sigma_zz under the centreline (one cell wide, Fig. 11) and the kink
of the cone at the characteristic through the apex. Each solver's ``base_force()`` is a
``Force`` (fx, fz); the legends say how well each carries the weight.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

fpa = rp.FPA(rp.Material(30))
part = rp.Pile.normal(fpa, height=1.0).asymmetric(30, 12).truncate(0.6)
minx, _, maxx, _ = part.polygon.bounds
x = np.linspace(minx - 0.05, maxx + 0.05, 801)

cone = rp.Cone.normal(fpa, 1.0, secondary="D1")
cone.march_nr = 200
r = np.linspace(0.0, cone.polygon.bounds[2] * 1.02, 401)

fig, axes = plt.subplots(
    2, 2, figsize=(12, 6.4), constrained_layout=True, sharex="col", height_ratios=[2, 1]
)
panels = (
    (axes[:, 0], part, x, ("rays", "march"), "x"),
    (axes[:, 1], cone, r, ("rsf", "march"), "r"),
)
for (top, low), body, pts, methods, coord in panels:
    results = {}
    for k, method in enumerate(methods):
        solver = body.solver(method)
        results[method] = st = body.base_stress(pts, method=method)
        force = solver.base_force()
        top.plot(
            pts,
            st.szz,
            color=f"C{k}",
            lw=2.0 if k == 0 else 1.0,
            ls="-" if k == 0 else "--",
            label=f"{type(solver).__name__} ('{solver.name}'): the base carries "
            f"{force.fz / body.weight:.9f} of the weight",
        )
    exact, marched = (results[m] for m in methods)
    low.fill_between(
        pts,
        -marched.error,
        marched.error,
        color="C1",
        alpha=0.3,
        lw=0,
        label="the march's error estimate (twice its change from half the cells)",
    )
    low.plot(pts, marched.szz - exact.szz, color="C1", lw=1.0, label=f"march minus {methods[0]}")
    low.axhline(0.0, color="0.5", lw=0.6)
    top.set(ylabel=r"$\sigma_{zz}$ / ($\rho g$)")
    low.set(xlabel=f"{coord} on the base", ylabel="difference")
    top.legend(fontsize=8, loc="lower center")
    low.legend(fontsize=8, loc="lower center")
axes[0, 0].set_title("truncated asymmetric FPA pile (Fig. 11, cut at 0.6)")
axes[0, 1].set_title("normal FPA + D1 cone (Fig. 7)")
plt.show()
