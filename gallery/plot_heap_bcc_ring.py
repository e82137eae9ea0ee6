"""Beyond the paper: a point load on a BCC layer spreads as a ring, with tension inside.
======================================================================================

A weightless layer 1.5 thick of rained sand (BCC, phi = 30 degrees: mu = mu_t = kappa = 0,
eta = 0.6) on a rigid base, loaded on its top by a narrow Gaussian of unit total force
(width 0.1; ``rp.Heap.layer``). With no shear coupling the 3D closure makes the depth
march the 2+1 wave equation ``d2s/dzeta2 = eta (d2s/dx2 + d2s/dy2)``, depth zeta playing
the part of time, with speed c = sqrt(eta) = 0.77. The response to a point load is then
not a bump that widens but a ring of radius c zeta, and inside the ring szz is negative.
Left: the base pressure over the plan (red compression, blue tension), with the circle
r = c H dashed. Middle: szz in the vertical section y = 0 (``h.stress``, a second march
recording the points): the load travels down the cone ``|x| = c zeta``. Right: radial
profiles at three depths from the march (lines) against the exact solution of the wave
equation by Poisson's formula (dots),
``s = d/dzeta [(1 / 2 pi c) integral over |y| < c zeta of p(x - y) / sqrt(c^2 zeta^2 - |y|^2) dy]``.
The march keeps the weight exactly (the base carries 1.000) and finds the ring's peak
(1.62 against 1.69 at the base) and the tension inside it (-0.89 against -0.91) to a few
per cent.

A dry granular layer cannot carry tension: the contacts inside the ring would have to pull.
Taken literally, a hyperbolic BCC layer under a point load would open up inside the ring.
Experiments that apply a small local force to the top of a disordered layer measure a
single peak under the load that widens with depth (Reydellet and Clement, PRL 86, 3308, 2001;
Geng et al., PRL 87, 035506, 2001): no ring, and no tension. That argues against the
purely hyperbolic BCC closure for a rained layer under a local load. The paper's
closures are meant for the stress a pile's own weight builds up as it is poured, where
szz stays positive.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import TwoSlopeNorm
from scipy.special import i0e

import raypile as rp

bcc = rp.BCC(rp.Material(30))
c = np.sqrt(bcc.eta)  # the speed of the 2+1 wave equation (zeta is the time)
H, w = 1.5, 0.1


def load(x, y):
    """A Gaussian pressure of unit total force and width w."""
    return np.exp(-(x**2 + y**2) / (2 * w**2)) / (2 * np.pi * w**2)


# a weightless layer (rho_g = 0, the default of Heap.layer): only the load is carried
layer = rp.Heap.layer(bcc, thickness=H, extent=(-2, 2, -2, 2), load=load, cells=128)
print(f"load carried by the base: {layer.base_force().fz:.6f}")


def exact(r, zeta, n=2000, d=1e-4):
    """Poisson's formula for s(0) = load, ds/dzeta(0) = 0: the integral over the disc of
    radius c zeta, with y = c zeta sin(a) (its angular part a Bessel function)."""
    a = (np.arange(n) + 0.5) * (0.5 * np.pi / n)

    def mean(z):
        rho = c * z * np.sin(a)[:, None]
        f = np.exp(-((r - rho) ** 2) / (2 * w**2)) * i0e(r * rho / w**2) / (2 * np.pi * w**2)
        return z * np.sum(np.sin(a)[:, None] * f, axis=0) * (0.5 * np.pi / n)

    return (mean(zeta + d) - mean(zeta - d)) / (2 * d)


# %%
fig, (ax, bx, cx) = plt.subplots(
    1, 3, figsize=(15, 4.6), width_ratios=[1, 1.35, 1.1], constrained_layout=True
)
xs = np.linspace(-2, 2, 201)
X, Y = np.meshgrid(xs, xs)
base = layer.base_stress(X, Y).szz
norm = TwoSlopeNorm(vmin=float(np.nanmin(base)), vcenter=0.0, vmax=float(np.nanmax(base)))
im = ax.pcolormesh(X, Y, base, cmap="RdBu_r", norm=norm, shading="auto")
ax.contour(X, Y, base, levels=[0.0], colors="k", linewidths=0.8)
t = np.linspace(0, 2 * np.pi, 241)
ax.plot(c * H * np.cos(t), c * H * np.sin(t), "k--", lw=1.0, label=f"r = c H = {c * H:.2f}")
ax.set(aspect="equal", xlabel="x", ylabel="y", title=f"base pressure under a layer {H:g} thick")
ax.legend(loc="upper right", fontsize=8)
fig.colorbar(im, ax=ax, shrink=0.85, label=r"$\sigma_{zz}$ (unit total load)")

# the vertical section y = 0, recorded on the way down
zeta = np.linspace(0.0, H, 61)
XS, ZS = np.meshgrid(np.linspace(-1.7, 1.7, 137), H - zeta)
sec = layer.stress(XS, np.zeros_like(XS), ZS).szz
lim = float(np.nanmax(np.abs(sec[zeta >= 0.3])))
im2 = bx.pcolormesh(XS, H - ZS, sec, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
bx.plot(c * zeta, zeta, "k--", lw=0.9, label="|x| = c ζ")
bx.plot(-c * zeta, zeta, "k--", lw=0.9)
bx.set(xlabel="x", ylabel="depth ζ below the load", ylim=(H, 0), aspect="equal")
bx.set_title("section y = 0: the load travels down a cone")
bx.legend(loc="lower right", fontsize=8)
fig.colorbar(im2, ax=bx, shrink=0.85, label=r"$\sigma_{zz}$ (scale of ζ ≥ 0.3)", extend="both")

r = XS[0, XS[0] >= 0]
for k, z in enumerate((0.5, 1.0, H)):
    row = sec[np.argmin(np.abs(zeta - z)), XS[0] >= 0]
    cx.plot(r, row, f"C{k}-", lw=1.3, label=f"march, ζ = {z:g}")
    rr = r[::4]
    cx.plot(rr, exact(rr, z), f"C{k}o", ms=3.5, mfc="none")
    cx.axvline(c * z, color=f"C{k}", ls=":", lw=0.9)
cx.plot([], [], "ko", ms=3.5, mfc="none", label="exact (Poisson's formula)")
cx.plot([], [], "k:", lw=0.9, label="r = c ζ")
cx.axhline(0, color="k", lw=0.6)
cx.set(xlabel="r", ylabel=r"$\sigma_{zz}$ (unit total load)", xlim=(0, 1.8))
cx.set_title("radial profiles: a ring at r = c ζ, tension inside")
cx.legend(fontsize=8)
plt.show()
