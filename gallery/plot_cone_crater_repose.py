"""Beyond the paper (Sec. 4 in 3D): the volcano crater's inner repose angle.
=========================================================================

The paper proposes a crater under the apex of a conical heap as the 3D test of its one-sided
result: the inner walls may stand at an angle different from the outer one. Left: the
largest Upsilon the axisymmetric march resolves in a cratered cone (phi = 30 degrees)
against the wall angle, for two crater depths. Two limits set the inner repose angle
(``rp.crater_repose``): the state beside the wall (there the hoop stress is negligible, so
the wall yields as the plane face of Fig. 10: ``beta_max``, exact), and the interior next to
the axis. For FPA + D1 the wall limit decides: 19.1 degrees, the plane ``beta_max``, at
every depth. For BCC + D2 the interior near the crater's tip yields first, at about 26
degrees, a 3D effect; its depth dependence is below a degree. For steep walls the yielding
wedge beside the wall is thinner than the four cells the march leaves out, so its resolved
Upsilon falls back: that is why the wall limit is taken from the exact plane state. FPA + D2
has no answer at all (right): Haar-von Karman's ``s_cc = P - R`` has a corner where FPA's
axis stress is isotropic, so the hoop source amplifies inward shear at the axis at the rate
``(tan phi + sec phi)/r`` and damps outward shear. Under the crater inward shear reaches the
axis at its tip and grows without bound: weight focuses onto the axis as a line load.
raypile refuses it (``rp.AxisFocusingError``) rather than smooth it away. Smooth hoop
sources (D1, D2 on a BCC axis, D3) have one rate for both signs and stay regular.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

sand = rp.Material(30)
b2d = rp.beta_max(30)
pairs = {"FPA + D1": (rp.FPA(sand), "D1"), "BCC + D2": (rp.BCC(sand), "D2")}
walls = np.arange(12.0, 30.0, 1.5)
fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 4.8), constrained_layout=True)
for k, (name, (cl, sec)) in enumerate(pairs.items()):
    for depth, ls in ((0.3, "-"), (0.6, "--")):
        cone = rp.Cone.normal(cl, secondary=sec)
        cone.march_nr = 200
        top = [cone.crater(depth, w).stability().max_upsilon for w in walls]
        ax.plot(walls, top, ls, color=f"C{k}", label=f"{name}, crater depth {depth}")
    res = rp.crater_repose(cl, sec, depth=0.3, nr=200, full=True)
    ax.axvline(res.angle, color=f"C{k}", lw=0.8, ls=":")
    ax.annotate(
        f"{name}: {res.angle:.1f}°" + (" (the wall)" if res.interior is None else " (the axis)"),
        (res.angle, 1.25 - 0.05 * k),
        color=f"C{k}",
        fontsize=8,
        xytext=(3, 0),
        textcoords="offset points",
    )
ax.axvline(b2d, color="k", lw=1.0, label=f"plane β_max = {b2d:.2f}° (Fig. 10b)")
ax.axhline(1.0, color="0.6", lw=0.8)
ax.set(
    xlabel="crater wall angle (degrees)",
    ylabel="largest resolved Υ",
    title="cratered cones, φ = 30°: where the inner walls yield",
    ylim=(0.9, 1.35),
)
ax.legend(fontsize=8, loc="upper left")

# right: the rate at which the hoop source (s_cc - s_rr)/r = K s_rz / r amplifies shear of
# each sign at the axis; only a corner with K > 0 on one side (FPA + D2) focuses
cases = {
    "FPA + D1": (rp.FPA(sand), rp.D1()),
    "FPA + D2": (rp.FPA(sand), rp.D2()),
    "BCC + D2": (rp.BCC(sand), rp.D2()),
    "FPA + D3 (μ̃ = μ + 0.3)": (rp.FPA(sand), rp.D3(rp.FPA(sand).mu + 0.3)),
}
u = 1e-7
names = list(cases)
for k, sgn in enumerate((-1.0, 1.0)):
    K = [float((sec.D(sgn * u, cl) - cl.C(sgn * u)) / (sgn * u)) for cl, sec in cases.values()]
    bx.bar(
        np.arange(len(names)) + (k - 0.5) * 0.38,
        K,
        0.36,
        label="inward shear (U < 0)" if sgn < 0 else "outward shear (U > 0)",
    )
bx.axhline(0.0, color="k", lw=0.8)
bx.set_xticks(range(len(names)), names, fontsize=8)
try:
    rp.Cone.normal(rp.FPA(sand), secondary="D2").crater(0.3, 15).base_force()
    note = "FPA + D2 under a crater: regular?"
except rp.AxisFocusingError as exc:
    note = (
        f"FPA + D2 under a crater: AxisFocusingError at the tip\n(r, y) = "
        f"({exc.where[0]:.3f}, {exc.where[1]:.3f}), U = {exc.amplification:.2g}"
    )
bx.text(0.45, 0.97, note, transform=bx.transAxes, va="top", fontsize=8, color="C3")
bx.set(
    ylabel="K: hoop source / (s_rz / r) as U → 0",
    title="why only FPA + D2 focuses weight onto the axis",
)
bx.legend(fontsize=8, loc="lower right")
plt.show()
