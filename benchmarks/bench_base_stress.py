"""Benchmark: exact strip integration against per-point, per-ray shapely intersections.

Run by hand::

    python benchmarks/bench_base_stress.py [--points 100000] [--baseline-points 100000]

The pile is an FPA pile (phi = 30 deg) carved under a random admissible top surface with
about 200 vertices. The baseline is the obvious implementation of the same Green-function
sum: for every base point and every backward ray, build the ray as a shapely LineString,
intersect it with the pile (vectorised shapely), and add amplitude times vertical extent.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from shapely.geometry import Polygon

import raypile as rp
from raypile.rays.reference import base_szz_by_intersections as baseline_base_szz


def carved_pile(n_vertices=286, seed=0):
    sand = rp.Material(30)
    fpa = rp.FPA(sand)
    pile = rp.Pile.normal(fpa, 1.0)
    rng = np.random.default_rng(seed)
    c = sand.c
    xs = np.sort(np.concatenate([rng.uniform(-1.1 * c, 1.1 * c, n_vertices - 1), [0.0]]))
    xs = np.concatenate([[-1.1 * c], xs, [1.1 * c]])
    k = int(np.searchsorted(xs, 0.0))
    ys = np.empty_like(xs)
    ys[k] = 0.8
    for i in range(k + 1, xs.size):
        m = fpa.right_medium
        ys[i] = ys[i - 1] + rng.uniform(-0.97 / m.v_plus, 0.97 / -m.v_minus) * (xs[i] - xs[i - 1])
    for i in range(k - 1, -1, -1):
        m = fpa.left_medium
        ys[i] = ys[i + 1] - rng.uniform(-0.97 / m.v_plus, 0.97 / -m.v_minus) * (xs[i + 1] - xs[i])
    ys = np.clip(ys, -0.5, None)
    under = Polygon([(xs[0], -1), *zip(xs, ys), (xs[-1], -1)])
    return pile.carve(pile.polygon.intersection(under))


def best_of(fun, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        res = fun()
        times.append(time.perf_counter() - t)
    return min(times), res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=100_000)
    ap.add_argument("--baseline-points", type=int, default=100_000)
    ap.add_argument("--grid", type=int, default=500)
    args = ap.parse_args()

    t0 = time.perf_counter()
    part = carved_pile()
    t_build = time.perf_counter() - t0
    n_vert = (
        len(part.polygon.exterior.coords) - 1
        if part.polygon.geom_type == "Polygon"
        else sum(len(p.exterior.coords) - 1 for p in part.polygon.geoms)
    )
    minx, _, maxx, maxy = part.polygon.bounds
    x = np.random.default_rng(1).uniform(minx, maxx, args.points)

    t_cold, _ = best_of(lambda: part.base_stress(x), 1)  # builds the exact base table
    t_fast, st = best_of(lambda: part.base_stress(x), 7)
    nb = min(args.baseline_points, args.points)
    t_slow, slow = best_of(lambda: baseline_base_szz(part, x[:nb]), 1)
    diff = float(np.max(np.abs(slow - st.szz[:nb])))
    t_slow_scaled = t_slow * args.points / nb

    gx, gy = np.meshgrid(np.linspace(minx, maxx, args.grid), np.linspace(0, maxy, args.grid))
    t_grid, _ = best_of(lambda: part.stress(gx, gy), 3)
    print(f"pile: {n_vert} vertices, carve + tabulate {1e3 * t_build:.1f} ms")
    print(
        f"base_stress, {args.points} points: {1e3 * t_fast:.2f} ms "
        f"(first call, building the table: {1e3 * t_cold:.2f} ms)"
    )
    print(
        f"shapely baseline, {nb} points: {t_slow:.2f} s "
        f"(-> {t_slow_scaled:.2f} s for {args.points}); speed-up {t_slow_scaled / t_fast:.0f}x"
    )
    print(f"max |szz difference| (baseline vs exact): {diff:.2e} (pile height {part.height:.3g})")
    print(f"stress on a {args.grid}x{args.grid} grid: {1e3 * t_grid:.1f} ms")


if __name__ == "__main__":
    main()
