"""Benchmark: piles with supports (tunnels, walls, bins) and the tunnel-load envelope.

Run by hand::

    python benchmarks/bench_supports.py

Times building a supported pile (admissibility, the exact contact tables and the force
balance over base and supports), the base stress on 1e5 points after that, a 200 x 200
interior grid, and ``rp.tunnel_load`` over nine construction histories.
"""

from __future__ import annotations

import numpy as np
from bench_base_stress import best_of  # the same timing helper (scripts share a folder)
from shapely.geometry import box

import raypile as rp


def main():
    sand = rp.Material(30)
    fpa = rp.FPA(sand)
    pile = rp.Pile.normal(fpa, 1.0)
    cases = {
        "tunnel on the base": lambda: pile.with_supports(rp.Support(box(-0.25, 0, 0.25, 0.2))),
        "push wall, mu_w 0.3": lambda: pile.with_supports(rp.Support(box(0.8, 0, 3, 2), 0.3)),
        "bin H = 4, mu_w 0.3": lambda: rp.Pile.bin(sand, box(-0.5, 0, 0.5, 4.0), walls=0.3),
    }
    x = np.random.default_rng(0).uniform(-1.8, 1.8, 100_000)
    for name, make in cases.items():
        t_build, p = best_of(make, 3)
        t_base, _ = best_of(lambda p=p: p.base_stress(x), 5)
        minx, _, maxx, maxy = p.polygon.bounds
        gx, gy = np.meshgrid(np.linspace(minx, maxx, 200), np.linspace(0, maxy, 200))
        t_grid, _ = best_of(lambda p=p, gx=gx, gy=gy: p.stress(gx, gy), 2)
        fz = p.base_force().fz + sum(p.support_force(i).fz for i in range(len(p.supports)))
        print(
            f"{name}: build {t_build * 1e3:.0f} ms, base_stress 1e5 points "
            f"{t_base * 1e3:.1f} ms, 200x200 grid {t_grid * 1e3:.0f} ms, "
            f"(base + supports) / weight - 1 = {fz / p.weight - 1:.1e}"
        )
    t_env, r = best_of(lambda: rp.tunnel_load(sand, box(-0.25, 0, 0.25, 0.2)), 2)
    print(f"tunnel_load over {len(r.by_history)} histories: {t_env * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
