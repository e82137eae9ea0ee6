"""Benchmark: the ray engine on fabric maps (issue 7).

Run by hand::

    python benchmarks/bench_fabric.py [--points 100000]

The six-pour windrow pile of ``gallery/plot_fabric_windrow.py`` (FPA, phi = 30 deg, 12
regions): time to build it (pours, admissibility, the interface check, the base table with
its linearity and force-balance checks), ``base_stress`` on 1e5 points after tabulation,
and ``stress`` on a 200 x 200 interior grid (from the interior tables).
"""

from __future__ import annotations

import argparse

import numpy as np
from bench_base_stress import best_of  # the same timing helper (scripts share a folder)

import raypile as rp


def windrow():
    fpa = rp.FPA(rp.Material(30))
    h = 0.45
    p = rp.Pile.normal(fpa, h, -1.6)
    for x, y in ((0.0, h), (1.6, h), (-0.8, 1.8 * h), (0.8, 1.8 * h), (0.0, 1.6)):
        p = p.pour(x, y)
    return p


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=100_000)
    ap.add_argument("--grid", type=int, default=200)
    args = ap.parse_args()
    t_build, pile = best_of(windrow, 3)
    print(
        f"windrow pile: {len(pile.regions)} regions, built and tabulated in {t_build * 1e3:.0f} ms"
    )
    minx, _, maxx, maxy = pile.polygon.bounds
    x = np.linspace(minx, maxx, args.points)
    t_base, st = best_of(lambda: pile.base_stress(x), 7)
    print(f"base_stress, {args.points} points: {t_base * 1e3:.2f} ms (after tabulation)")
    f = pile.base_force()
    print(f"base force / weight - 1 = {f.fz / pile.weight - 1:.1e}, net shear {f.fx:.1e}")
    gx, gy = np.meshgrid(np.linspace(minx, maxx, args.grid), np.linspace(0, maxy, args.grid))
    t_grid, _ = best_of(lambda: pile.stress(gx, gy), 2)
    print(f"stress on a {args.grid}x{args.grid} grid: {t_grid * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
