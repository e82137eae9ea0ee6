"""Benchmark: the 3D depth march of an elongated stockpile (issue 21, item 3).

Run by hand (one core)::

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_heap.py [--sizes 128 256 512] [--reference 1024]

The heap is an FPA stockpile (phi = 30 deg) poured along ``[(-2, 0), (2, 0)]`` to height 1,
on a square plan ``[-4, 4]^2`` of ``n x n`` cells. For each size: the time of the march
(setup and depth steps), its depth steps, the peak memory of the process, the weight
balance, and the L1 difference of the base ``szz`` from the march on the reference grid
(relative to its L1 norm), interpolated at the reference's cell centres.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

import raypile as rp
from raypile.march.heap import march_heap


def stockpile(n):
    fpa = rp.FPA(rp.Material(30))
    return rp.Heap.stockpile(
        fpa, path=[(-2, 0), (2, 0)], height=1.0, cells=n, extent=(-4, 4, -4, 4)
    )


def run(n):
    heap = stockpile(n)
    t0 = time.perf_counter()
    domain = heap.solver().domain()
    t1 = time.perf_counter()
    res = march_heap(domain)
    t2 = time.perf_counter()
    return heap, res, t1 - t0, t2 - t1


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[128, 256, 512])
    p.add_argument("--reference", type=int, default=1024)
    a = p.parse_args(argv)
    _, ref, _, tref = run(a.reference)
    X, Y = np.meshgrid(ref.grid.x, ref.grid.y)
    norm = np.sum(np.abs(ref.szz))
    print(f"reference: {a.reference}^2 cells, {ref.nz} steps, {tref:.1f} s")
    print(
        f"{'n':>6} {'steps':>6} {'setup s':>8} {'march s':>8} {'L1 vs ref':>10} "
        f"{'fz/W - 1':>10} {'peak MB':>8}"
    )
    for n in a.sizes:
        heap, res, ts, tm = run(n)
        s = res.interpolate(X, Y)[0]
        l1 = np.sum(np.abs(s - ref.szz)) / norm
        f = res.base_force()
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(
            f"{n:>6} {res.nz:>6} {ts:>8.2f} {tm:>8.2f} {l1:>10.2e} "
            f"{f.fz / res.weight - 1:>10.1e} {peak:>8.0f}"
        )


if __name__ == "__main__":
    main()
