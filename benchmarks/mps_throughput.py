"""Throughput of the MPS flow core on the dam break (DESIGN.md §6).

Dam break (0.25 m × 0.5 m water column, 1.0 m tank) at l0 = 12.5, 5 and 2.5 mm; after
``--warmup`` steps (numba load, initial transient) a fixed number of steps at a fixed
Δt (the Courant step of the l0 = 5 mm case scaled with l0) is timed. One line per size:

    l0_m=<float> particles=<int> steps=<int> particle_steps_per_s=<float> ppe_rtol=<float>

followed by the milliseconds per step in neighbour search / PPE assembly / PPE solve /
rest, the mean PCG iterations, the preconditioner, the CPU time per step of this thread
(``time.thread_time``: on a machine shared with other jobs it excludes the time the
process waits for a core, so it is the figure to compare across runs there) with the
throughput it implies, and a cost exponent (wall ms per step ~ N^k between sizes).
``particles`` counts every particle the step processes (fluid + wall + dummy).
Runs on one core: NUMBA_NUM_THREADS=1 is set before numba is imported.

Then, for each thread count of ``--threads`` above 1 (default 2) and each size of
``--thread-sizes`` (default 0.0025), the same line with `` threads=<int>`` appended, from a
child process started with NUMBA_NUM_THREADS=<int>, and its second line with the CPU time
of the whole process per step (``process_cpu_ms_per_step``: all threads) and
``speedup_vs_1_thread`` (wall throughput against the one-thread line of that size, if
printed above). ``--threads 1`` prints no such line.

    python benchmarks/mps_throughput.py [--steps 100] [--sizes 0.0125 0.005 0.0025]
                                        [--preconditioner mdilu|milu|milu_sparse|jacobi]
                                        [--threads 2] [--thread-sizes 0.0025]
"""
from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from pool.numerics.projection import FlowParams, FlowWorkspace, flow_step  # noqa: E402
from pool.validation.setups import dam_break, domain_box  # noqa: E402


def bench(l0, steps, warmup, preconditioner=None):
    st = dam_break(l0)
    kw = {} if preconditioner is None else {"ppe_preconditioner": preconditioner}
    p = FlowParams(l0=l0, domain=domain_box(1.0, 0.6, l0), **kw)
    ws = FlowWorkspace(p)
    dt = 4e-4 * l0 / 0.005  # ~Courant 0.2 at 2.5 m/s
    for _ in range(warmup):
        flow_step(st, p, dt, ws, nu=1e-6)
    ws.reset_timers()
    its = 0
    c0 = time.thread_time()
    pc0 = time.process_time()
    t0 = time.perf_counter()
    for _ in range(steps):
        info = flow_step(st, p, dt, ws, nu=1e-6)
        its += info.ppe_iterations
    wall = time.perf_counter() - t0
    cpu = time.thread_time() - c0
    pcpu = time.process_time() - pc0
    n = st.n
    ms = {k: v / steps * 1e3 for k, v in ws.timers.items()}
    return n, wall, cpu, ms, its / steps, p.ppe_rtol, p.ppe_preconditioner, pcpu


def detail_line(n, steps, wall, cpu, ms, it, pc):
    per = wall / steps * 1e3
    return (f"  ms_per_step={per:.3f} neighbors={ms['neighbors']:.3f} "
            f"ppe_assembly={ms['ppe_assembly']:.3f} ppe_solve={ms['ppe_solve']:.3f} "
            f"rest={ms['rest']:.3f} mean_pcg_iterations={it:.1f} preconditioner={pc} "
            f"cpu_ms_per_step={cpu / steps * 1e3:.3f} "
            f"cpu_particle_steps_per_s={n * steps / cpu:.4g}")


def threaded(l0, threads, a):
    """The line pair of ``l0`` from a child process with NUMBA_NUM_THREADS=threads."""
    cmd = [sys.executable, os.path.abspath(__file__), "--child", "--sizes", str(l0),
           "--steps", str(a.steps), "--warmup", str(a.warmup)]
    if a.preconditioner is not None:
        cmd += ["--preconditioner", a.preconditioner]
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
    out = subprocess.run(cmd, env=env, check=True, capture_output=True, text=True).stdout
    return out.strip().splitlines()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--warmup", type=int, default=20)
    ap.add_argument("--sizes", type=float, nargs="+", default=[0.0125, 0.005, 0.0025])
    ap.add_argument("--preconditioner", default=None,
                    help="FlowParams.ppe_preconditioner (default: the FlowParams default)")
    ap.add_argument("--threads", type=int, nargs="+", default=[2],
                    help="thread counts > 1 of the extra lines (1: none)")
    ap.add_argument("--thread-sizes", type=float, nargs="+", default=[0.0025])
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.child:                                  # one size, NUMBA_NUM_THREADS from the parent
        import numba
        n, wall, cpu, ms, it, rtol, pc, pcpu = bench(a.sizes[0], a.steps, a.warmup,
                                                     a.preconditioner)
        print(f"l0_m={a.sizes[0]} particles={n} steps={a.steps} "
              f"particle_steps_per_s={n * a.steps / wall:.4g} ppe_rtol={rtol:g} "
              f"threads={numba.get_num_threads()}")
        print(detail_line(n, a.steps, wall, cpu, ms, it, pc)
              + f" process_cpu_ms_per_step={pcpu / a.steps * 1e3:.3f}")
        return
    prev = None
    one_thread = {}
    for l0 in a.sizes:
        n, wall, cpu, ms, it, rtol, pc, _ = bench(l0, a.steps, a.warmup, a.preconditioner)
        print(f"l0_m={l0} particles={n} steps={a.steps} "
              f"particle_steps_per_s={n * a.steps / wall:.4g} ppe_rtol={rtol:g}")
        one_thread[l0] = n * a.steps / wall
        per = wall / a.steps * 1e3
        line = detail_line(n, a.steps, wall, cpu, ms, it, pc)
        cpu_per = cpu / a.steps * 1e3
        if prev is not None:
            k = math.log(per / prev[1]) / math.log(n / prev[0])
            kc = math.log(cpu_per / prev[2]) / math.log(n / prev[0])
            line += f" cost_exponent_vs_previous={k:.2f} cpu_cost_exponent_vs_previous={kc:.2f}"
        print(line, flush=True)
        prev = (n, per, cpu_per)
    for threads in a.threads:
        if threads <= 1:
            continue
        for l0 in a.thread_sizes:
            head, detail = threaded(l0, threads, a)
            if l0 in one_thread:
                rate = float(head.split("particle_steps_per_s=")[1].split()[0])
                detail += f" speedup_vs_1_thread={rate / one_thread[l0]:.2f}"
            print(head)
            print(detail, flush=True)


if __name__ == "__main__":
    main()
