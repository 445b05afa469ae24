"""Free-surface detectors on disordered particle sets (pool.numerics.free_surface).

1. The samples of tests/test_free_surface_disordered.py (slab, disc, wavy slab on the
   square and hexagonal lattices, a wavy surface in a walled tank), every FLUID particle
   jittered by up to a l0, against their geometric truth (surface: d < l0/√2 from the
   exact boundary; deep: d > 2 l0). One line per sample, amplitude and detector:

       <lattice> <sample> a=<a> <detector> surface=<n> deep=<n> FP=<total> (max <per seed>)
           miss=<total> (max <per seed>, compressed <n>) worst_flagged_uncompressed=<fraction>

   (detectors "asymmetry", "sector" and "geometric", the sector test without the density
   gate; compressed: surface particles with n_i >= 0.97 n0, which both detectors keep in
   the pressure solve).

2. Calibration of the sector opening on interior-only blocks (a 60 l0 × 60 l0 block, the
   particles more than 3 l0 inside, seeds apart from the tests'): the largest empty
   sector [deg] and how many particles reach 80-100°.
3. Cost of one call of each detector on the 5 mm dam break's start state.

    python benchmarks/free_surface_study.py [--seeds 8] [--calibration-seeds 100]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from test_free_surface_disordered import (AMPLITUDES, DEEP_D, L0, RE, SAMPLES,  # noqa: E402
                                          SURFACE_D, detect, jitter, lattice_points, sample)

from pool.numerics.free_surface import (MIN_SECTOR, SURFACE_DETECTORS,  # noqa: E402
                                        detect_free_surface, largest_empty_sector)
from pool.numerics.mps import number_density_serial  # noqa: E402
from pool.numerics.neighbors import neighbor_list_serial  # noqa: E402
from pool.numerics.particles import FLUID  # noqa: E402
from pool.numerics.projection import FlowParams  # noqa: E402
from pool.validation.setups import dam_break  # noqa: E402


def samples_table(seeds):
    """Per sample, amplitude and detector ("geometric": the sector test alone, without the
    density gate): deep particles flagged, surface particles missed (of them compressed,
    n_i >= 0.97 n0), the worst per-seed fraction flagged of the uncompressed surface."""
    for name, lattice in SAMPLES:
        pos, kind, d = sample(name, lattice)
        fl = kind == FLUID
        surf = fl & (d < SURFACE_D)
        deep = fl & (d > DEEP_D)
        for a in (0.0,) + AMPLITUDES:
            for method in SURFACE_DETECTORS + ("geometric",):
                fp, miss, comp, frac = [], [], [], []
                for seed in (seeds if a > 0 else [0]):
                    q = jitter(pos, kind, a, seed) if a > 0 else pos
                    f, nd_rel, gap = detect(q, kind, lattice,
                                            "sector" if method == "geometric" else method)
                    if method == "geometric":
                        f = gap >= MIN_SECTOR
                    free = surf & (nd_rel < 0.97)
                    fp.append(int(f[deep].sum()))
                    miss.append(int((surf & ~f).sum()))
                    comp.append(int((surf & ~f & ~free).sum()))
                    frac.append(float(f[free].mean()))
                print(f"{lattice:9s} {name:5s} a={a:.1f} {method:9s} surface={surf.sum()} "
                      f"deep={deep.sum()} FP={sum(fp)} (max {max(fp)}) miss={sum(miss)} "
                      f"(max {max(miss)}, compressed {sum(comp)}) "
                      f"worst_flagged_uncompressed={min(frac):.3f}", flush=True)


def calibration(n_seeds):
    for lattice in ("square", "hexagonal"):
        p = lattice_points(lattice, 40)
        d = np.minimum.reduce([p[:, 0] + 30 * L0, 30 * L0 - p[:, 0], p[:, 1] + 30 * L0,
                               30 * L0 - p[:, 1]])
        keep = d > 1e-9 * L0
        pos, d = p[keep], d[keep]
        kind = np.full(len(pos), FLUID, dtype=np.int8)
        inner = d > 3 * L0
        for a in AMPLITUDES + (0.25,):
            gaps = []
            for s in range(n_seeds):
                q = jitter(pos, kind, a, 10**6 + s)
                ip, ix = neighbor_list_serial(q, RE)
                gaps.append(np.degrees(largest_empty_sector(q, ip, ix, RE))[inner])
            g = np.concatenate(gaps)
            counts = " ".join(f">={t}:{int((g >= t).sum())}" for t in (80, 85, 90, 95, 100))
            print(f"calibration {lattice:9s} a={a:.2f} particles={g.size} "
                  f"max_sector={g.max():.1f} deg {counts}", flush=True)


def cost():
    st = dam_break(0.005)
    p = FlowParams(l0=0.005)
    ip, ix = neighbor_list_serial(st.pos, p.re_n)
    nd = number_density_serial(st.pos, ip, ix, p.re_n)
    args = (st.pos, st.kind, nd, ip, ix, p.re_n, p.n0_n, p.beta, p.beta_low, p.f_min, 1)
    for method in SURFACE_DETECTORS:
        detect_free_surface(*args, method=method)                     # compile / load
        t0 = time.perf_counter()
        for _ in range(20):
            detect_free_surface(*args, method=method)
        ms = (time.perf_counter() - t0) / 20 * 1e3
        print(f"cost {method:9s} particles={st.n} ms_per_call={ms:.2f}", flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--calibration-seeds", type=int, default=100)
    a = ap.parse_args(argv)
    samples_table(list(range(a.seeds)))
    calibration(a.calibration_seeds)
    cost()


if __name__ == "__main__":
    main()
