"""Benchmark: the finite-volume march for non-linear closures (issue 11).

Run by hand::

    python benchmarks/bench_march.py [--cells 1000]

A unit pile (phi = 30 deg) marched on ``--cells`` cells across the base, interior fields
stored, for IFE, the |U| form of FPA and fixed-axes FPA (target: under 1 s); then a
truncated IFE pile through the Pile API (``base_stress`` runs the march on 800 and 400
cells for the error estimate), cold and cached, with its accuracy against the IFE shooting
solution where it applies (the normal pile).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from bench_base_stress import best_of  # the same timing helper (scripts share a folder)

import raypile as rp


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", type=int, default=1000)
    args = ap.parse_args()
    sand = rp.Material(30)
    for closure in (rp.IFE(sand), rp.FPA(sand, form="abs"), rp.FPA(sand)):
        pile = rp.Pile.normal(closure, height=1.0)
        t, r = best_of(lambda pile=pile: rp.march(pile, nx=args.cells), 3)
        f = r.force()
        print(
            f"{closure!r:45s} {args.cells} cells, {r.nz} steps: {t * 1e3:.0f} ms; "
            f"weight {f.fz / pile.weight - 1:+.1e}, net shear {f.fx:.1e}"
        )
    ife = rp.IFE(sand)
    prof = rp.normal_profile(ife, np.linspace(0, 1, 4001))
    r = rp.march(rp.Pile.normal(ife), nx=args.cells)
    exact = np.interp(np.abs(r.x) / sand.c, prof.S, prof.szz, right=0.0)
    print(f"IFE normal pile vs shooting (L1): {np.sum(np.abs(r.szz - exact)) / np.sum(exact):.1e}")
    x = np.linspace(-1.8, 1.8, 100_000)
    part = rp.Pile.normal(ife, height=1.0).truncate(0.6)
    t0 = time.perf_counter()
    b = part.base_stress(x)
    cold = time.perf_counter() - t0
    warm, _ = best_of(lambda: part.base_stress(x), 5)
    print(
        f"truncated IFE pile, base_stress on {x.size} points: {cold * 1e3:.0f} ms cold "
        f"(marches on 800 and 400 cells), {warm * 1e3:.1f} ms cached; "
        f"max error estimate {np.max(b.error):.1e}"
    )


if __name__ == "__main__":
    main()
