"""Benchmark: the axisymmetric march of carved cones (``rp.Cone``), run by hand.

``python benchmarks/bench_cone_march.py`` times one march of a cratered cone on 200 and 400
cells for several closure pairs, then a carved cone's ``base_stress`` on 1e5 radii cold
(the marches on 400 and 200 cells behind ``.error``) and cached, and prints the weight each
march carries and, for the normal cone, the L1 distance to the RSF solution.
"""

from __future__ import annotations

import time
import warnings

import numpy as np

import raypile as rp


def l1(a, b, r):
    return float(np.sum(np.abs(a - b) * r) / np.sum(np.abs(b) * r))


def main():
    m = rp.Material(33)
    pairs = [
        (rp.FPA(m), "D1"),
        (rp.FPA(m), "D2"),
        (rp.BCC(m), "D2"),
        (rp.OSL(m, eta=0.8), "D3"),
        (rp.IFE(m), "D1"),
        (rp.IFE(m), "D2"),
    ]
    for cl, sec in pairs:
        cone = rp.Cone.normal(cl, secondary=sec)
        part = (
            cone.crater(0.4, 15) if not (cl.name == "FPA" and sec == "D2") else cone.truncate(0.6)
        )
        for nr in (200, 400):
            t = time.perf_counter()
            res = rp.march_axisym(part, nr=nr)
            dt = time.perf_counter() - t
            w = res.force().fz / part.weight - 1
            print(
                f"{cl.name:4s} + {sec} carved, {nr} cells: {1e3 * dt:7.1f} ms "
                f"({res.nz} steps), weight error {w:.1e}"
            )
        if cl.name != "IFE" or sec == "D1":
            r = np.linspace(0, cone.polygon.bounds[2], 2001)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                ref = cone.base_stress(r, method="rsf").szz
            got = cone.base_stress(r, method="march").szz
            print(f"     normal cone: march (400 cells) vs RSF, L1 = {l1(got, ref, r):.2e}")
    part = rp.Cone.normal(rp.FPA(m), secondary="D1").truncate(0.6).crater(0.3, 15)
    r = np.linspace(0, part.polygon.bounds[2], 100_000)
    t = time.perf_counter()
    part.base_stress(r)
    cold = time.perf_counter() - t
    t = time.perf_counter()
    part.base_stress(r)
    warm = time.perf_counter() - t
    print(
        f"carved FPA + D1 cone, base_stress on 1e5 radii: {1e3 * cold:.0f} ms cold, "
        f"{1e3 * warm:.1f} ms cached"
    )


if __name__ == "__main__":
    main()
