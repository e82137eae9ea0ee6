"""Beyond the paper: fitting a measured cone profile and ranking the closures
============================================================================

The paper's comparison in Sec. 3 asks which closure pair explains a measured base profile:
FPA with D1 or D2, BCC, OSL with its free ``eta``. ``rp.fit_profile`` fits one pair with
lmfit (``eta``, the scale, and ``phi`` if it is not fixed) and ``rp.compare_models`` fits them
all and ranks them by AIC.

raypile ships no measured points (see ``rp.reference_data``), so the "measurement" here is
synthetic and labelled so: an OSL + D1 cone with ``eta = 0.85`` at ``phi = 33`` deg sampled at
22 radii with 3% noise. The fit recovers ``eta`` within its error bar and its 68%
profile-likelihood interval; the ranking puts the generating pair first, and the Akaike
weights say how decisively. Replace ``r, p`` by your own data (``rp.load_measurements``) or
run ``raypile fit data.csv --geometry cone --secondary D1 --figure fit.png``.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import raypile as rp

rng = np.random.default_rng(1981)
r = np.linspace(0.0, 0.97, 22)
truth = 100.0 * rp.cone_profile(rp.OSL(rp.Material(33), eta=0.85), "D1", r).szz
sigma = 0.03 * truth.max()
p = truth + rng.normal(0.0, sigma, r.size)

res = rp.fit_profile(
    r,
    p,
    geometry="cone",
    family="OSL",
    secondary="D1",
    phi=33.0,
    sigma=sigma,
    intervals="profile",
)
print(res)
cmp = rp.compare_models(r, p, geometry="cone", phi=33.0, sigma=sigma)
print(cmp)

fig = plt.figure(figsize=(11, 5.6), constrained_layout=True)
gs = fig.add_gridspec(2, 2, height_ratios=(3, 1), width_ratios=(1.15, 1))
ax, axr = fig.add_subplot(gs[0, 0]), None
axr = fig.add_subplot(gs[1, 0], sharex=ax)
rp.plotting.plot_fit(res, (ax, axr), title="synthetic data (OSL + D1, eta = 0.85, 3% noise)")
lo, hi = res.intervals["eta"]
ax.text(
    0.98,
    0.94,
    f"68% profile interval of eta: [{lo:.3f}, {hi:.3f}]\n(true eta = 0.85)",
    transform=ax.transAxes,
    fontsize=8,
    ha="right",
    va="top",
)

bx = fig.add_subplot(gs[:, 1])
aic = np.array([f.aic for f in cmp.results])
w = np.exp(-0.5 * (aic - aic.min()))
w /= w.sum()
labels = [f.label for f in cmp.results]
y = np.arange(len(labels))[::-1]
bx.barh(y, aic - aic.min(), color=["C3"] + ["0.6"] * (len(labels) - 1))
for yi, d, wi in zip(y, aic - aic.min(), w):
    bx.text(d + 1, yi, f"ΔAIC {d:.1f}, weight {wi:.2f}", va="center", fontsize=8)
bx.set_yticks(y, labels)
bx.set_xlabel("AIC - best AIC  (chi² + 2k; lower is better)")
bx.set_xlim(0, 1.35 * max(aic - aic.min()) + 5)
bx.set_title("rp.compare_models: every family and secondary closure", fontsize=10)
plt.show()
