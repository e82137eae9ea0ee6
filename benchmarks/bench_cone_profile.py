"""Benchmark: one cold ``cone_profile`` call on 1000 points for every closure pair.

Run by hand: ``python benchmarks/bench_cone_profile.py``. Each call clears the solution
cache, so the timing includes solving the RSF ODE (outer integration from the surface,
shooting and matching the inner region), not just interpolation. Target: under 20 ms per
pair and the weight carried to 1e-7 (``int_0^1 S s_zz dS = 1/6`` for a cone of unit height,
rho g = 1; evaluated by adaptive quadrature of the RSF solution, or of the returned profile
for the march fallback). Pairs refused or solved by the march fallback are reported as such.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
from scipy.integrate import quad

import raypile as rp
from raypile.constitutive.secondary import as_secondary
from raypile.rsf import profile


def cold(primary, secondary, S, repeat=5):
    best = np.inf
    for _ in range(repeat):
        profile.clear_cache()
        t = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", rp.FallbackWarning)
            prof = rp.cone_profile(primary, secondary, S, warn=False)
        best = min(best, time.perf_counter() - t)
    return best, prof


def weight_error(primary, secondary, prof):
    """``int_0^1 S s_zz dS - 1/6``."""
    if "march" in prof.label:  # no ODE solution: integrate the returned profile
        return np.trapezoid(prof.S * prof.szz, prof.S) - 1.0 / 6.0
    pieces, S0, _ = profile.ode_solution(primary, 1.0, as_secondary(secondary, primary))

    def f(s):
        return s * profile.evaluate_pieces(pieces, np.array([s]))[0][0]

    w = quad(f, 0.0, 1.0, points=[S0] if S0 else None, limit=400, epsabs=1e-13)[0]
    return w - 1.0 / 6.0


def main():
    S = np.linspace(0.0, 1.0, 1000)
    m = rp.Material(33)
    print(f"{'pair':58s} {'cold ms':>9s} {'weight err':>11s}")
    for cl in (rp.FPA(m), rp.BCC(m), rp.OSL(m, eta=0.8), rp.OSL(m, eta=1.2), rp.IFE(m)):
        for sec in ("D1", "D2", "D3"):
            try:
                t, prof = cold(cl, sec, S, repeat=1 if cl.name == "IFE" else 5)
            except (rp.RaypileError, ValueError) as exc:
                print(f"{cl!r:52s} {sec:5s} no solution ({type(exc).__name__})")
                continue
            how = "  (direct march fallback)" if "march" in prof.label else ""
            err = weight_error(cl, sec, prof)
            print(f"{cl!r:52s} {sec:5s} {1e3 * t:9.1f} {err:11.1e}{how}")
    profile.clear_cache()
    rp.cone_profile(rp.FPA(m), "D1", S)
    t = time.perf_counter()
    for _ in range(100):
        rp.cone_profile(rp.FPA(m), "D1", S)
    print(f"cached FPA + D1 call: {1e3 * (time.perf_counter() - t) / 100:.2f} ms")
    # IFE by collocation (raypile.bvp) over the angles, plane and cones: cold time and the
    # weight error (1/2 and 1/6), by adaptive quadrature of the dense solution
    print(f"\nIFE, cold: ms / weight error ({'plane':>17s} {'D1':>17s} {'D2':>17s} {'D3':>17s})")
    for phi in (10, 20, 33, 45, 60, 80):
        ife = rp.IFE(rp.Material(phi))
        row = []
        for kappa, sec in ((0.0, None), (1.0, "D1"), (1.0, "D2"), (1.0, "D3")):
            best = np.inf
            for _ in range(3):
                profile.clear_cache()
                t = time.perf_counter()
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", rp.FallbackWarning)
                    prof = (
                        rp.cone_profile(ife, sec, S, warn=False)
                        if kappa
                        else rp.normal_profile(ife, S)
                    )
                best = min(best, time.perf_counter() - t)
            if "march" in getattr(prof, "label", ""):
                row.append(f"{1e3 * best:6.0f} (march)     ")
                continue
            s_ = as_secondary(sec, ife) if kappa else None
            pieces, S0, _ = profile.ode_solution(ife, kappa, s_)

            def f(x, kappa=kappa, pieces=pieces):
                return x**kappa * profile.evaluate_pieces(pieces, np.array([x]))[0][0]

            pts = [S0] if S0 else None
            w = quad(f, 0.0, 1.0, points=pts, limit=400, epsabs=1e-14)[0]
            row.append(f"{1e3 * best:6.1f} {w - (1 / 6 if kappa else 1 / 2):9.1e}  ")
        print(f"phi = {phi:4.0f} deg          " + " ".join(row))


if __name__ == "__main__":
    main()
