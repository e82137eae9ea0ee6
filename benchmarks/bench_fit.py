"""Benchmark: ``rp.fit_profile`` and ``rp.compare_models`` on synthetic profiles.

Run by hand: ``python benchmarks/bench_fit.py``. Each case fits a noisy synthetic profile
(3% noise, 25 points) and reports the wall time (best of 3; the cone solution cache is
cleared before every run, so each trial solves its RSF ODEs afresh), the number of model
evaluations lmfit made and the recovered ``eta`` against the truth.
"""

from __future__ import annotations

import time
import warnings

import numpy as np

import raypile as rp
from raypile.fit import fitting
from raypile.rsf import profile


def data(geometry, sec, eta=0.85, phi=33.0, n=25, seed=0):
    r = np.linspace(0.0, 0.96, n)
    cl = rp.OSL(rp.Material(phi), eta=eta)
    s = rp.closed_form(cl, r).szz if geometry == "plane" else rp.cone_profile(cl, sec, r).szz
    sigma = 0.03 * s.max()
    return r, s + np.random.default_rng(seed).normal(0, sigma, n), sigma


def timed(fun, repeat=3):
    best, out = np.inf, None
    for _ in range(repeat):
        profile.clear_cache()
        fitting.clear_cache()
        t = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", rp.FitWarning)
            out = fun()
        best = min(best, time.perf_counter() - t)
    return best, out


CASES = [
    ("plane OSL, phi fixed", "plane", None, dict(phi=33.0)),
    ("plane OSL, phi free", "plane", None, dict()),
    ("plane OSL, profile intervals", "plane", None, dict(phi=33.0, intervals="profile")),
    ("plane OSL, emcee 600 steps", "plane", None, dict(phi=33.0, intervals="emcee")),
    ("cone OSL + D1, phi fixed", "cone", "D1", dict(phi=33.0)),
    ("cone OSL + D2, phi fixed", "cone", "D2", dict(phi=33.0)),
    ("cone OSL + D1, phi free", "cone", "D1", dict()),
    ("cone OSL + D1, profile intervals", "cone", "D1", dict(phi=33.0, intervals="profile")),
]

if __name__ == "__main__":
    print(f"{'case':36s} {'ms':>9s} {'nfev':>6s}  eta (true 0.85)")
    for label, geometry, sec, kw in CASES:
        x, p, sigma = data(geometry, sec)
        t, res = timed(
            lambda x=x, p=p, g=geometry, sec=sec, s=sigma, kw=kw: rp.fit_profile(
                x, p, geometry=g, family="OSL", secondary=sec, sigma=s, **kw
            ),
            repeat=1 if "emcee" in label or "intervals" in label else 3,
        )
        nfev = res.lmfit_result.nfev if res.lmfit_result is not None else 0
        print(
            f"{label:36s} {1e3 * t:9.1f} {nfev:6d}  "
            f"{res.params['eta']:.4f} +/- {res.stderr['eta']:.4f}"
        )
    for geometry in ("plane", "cone"):
        x, p, sigma = data(geometry, "D1")
        t, cmp = timed(
            lambda x=x, p=p, g=geometry, s=sigma: rp.compare_models(
                x, p, geometry=g, phi=33.0, sigma=s
            ),
            repeat=1,
        )
        print(
            f"compare_models ({geometry}, {len(cmp.results)} models){'':12s} {1e3 * t:9.1f}"
            f"        best: {cmp.best.label}"
        )
