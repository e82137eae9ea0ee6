"""Benchmark: one cold ``cone_profile`` call on 1000 points (target: under 50 ms).

Run by hand: ``python benchmarks/bench_cone_profile.py``. Each call clears the solution
cache, so the timing includes solving the RSF ODE (outer integration from the surface,
shooting and matching the inner region), not just interpolation.
"""

from __future__ import annotations

import time
import warnings

import numpy as np

import raypile as rp
from raypile import profile


def cold(primary, secondary, S, repeat=5):
    best = np.inf
    for _ in range(repeat):
        profile._CACHE.clear()
        t = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", rp.FallbackWarning)
            prof = rp.cone_profile(primary, secondary, S, warn=False)
        best = min(best, time.perf_counter() - t)
    return best, prof.label


def main():
    S = np.linspace(0.0, 1.0, 1000)
    m = rp.Material(33)
    for cl in (rp.FPA(m), rp.BCC(m), rp.OSL(m, eta=0.8), rp.OSL(m, eta=1.2), rp.IFE(m)):
        for sec in ("D1", "D2", "D3"):
            try:
                t, label = cold(cl, sec, S, repeat=1 if cl.name == "IFE" else 5)
            except (rp.RaypileError, ValueError) as exc:
                print(f"{cl.name:4s} {sec}: no solution ({type(exc).__name__})")
                continue
            how = "  (direct march fallback)" if "march" in label else ""
            print(f"{cl!r:55s} {sec}: {1e3 * t:8.1f} ms{how}")
    profile._CACHE.clear()
    rp.cone_profile(rp.FPA(m), "D1", S)
    t = time.perf_counter()
    for _ in range(100):
        rp.cone_profile(rp.FPA(m), "D1", S)
    print(f"cached FPA + D1 call: {1e3 * (time.perf_counter() - t) / 100:.2f} ms")


if __name__ == "__main__":
    main()
