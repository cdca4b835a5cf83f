"""A sweep of N simulations over processes (issue 11, fourth bullet): the yaw-offset sweep.

    python verification/benchmarks/suite_sweep.py [--n 8] [--tmax 20] [--model kane-exact]

Runs the default case for N initial yaw offsets psi0 = 0, 180/N, ... deg (``initial.yaw``
overrides, :func:`fowtbench.api.sweep`: one worker runs them in this process, more run on
a Dask LocalCluster, see :mod:`fowtbench.sweep`) with 1 worker and with one worker per core, and prints the wall times and the speed-up. On a
machine shared with other jobs the speed-up is bounded by the cores actually free: the
load average is recorded with the figures. Writes suite_sweep.json.
"""
from __future__ import annotations

import argparse
import os
import time

from suite_common import REPO_CASES, write_json

from fowtbench import api


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=8, help="number of simulations")
    ap.add_argument("--tmax", type=float, default=20.0)
    ap.add_argument("--model", default="kane-exact")
    ap.add_argument("--case", default=str(REPO_CASES["default"]))
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    values = [round(180.0 * k / args.n, 3) for k in range(args.n)]
    cores = os.cpu_count() or 1
    # warm the numba cache and imports once so neither timing pays them
    api.sweep(args.case, "initial.yaw", values[:1], args.model, tmax=0.1, workers=1, progress=False)
    walls = {}
    runs = {}
    for workers in sorted({1, cores}):
        t0 = time.perf_counter()
        rs = api.sweep(args.case, "initial.yaw", values, args.model, tmax=args.tmax, workers=workers, progress=False)
        walls[workers] = time.perf_counter() - t0
        runs[workers] = rs
        print(f"{args.n} runs x {args.tmax:g} s ({args.model}), {workers} worker(s): {walls[workers]:.2f} s wall "
              f"(per run {sum(r.wall_time for r in rs) / len(rs):.2f} s)")
    speedup = walls[1] / walls[cores] if cores > 1 else 1.0
    # one worker runs in this (warm) process; a pool pays per worker the interpreter,
    # imports, numba cache and case load: measured as a pool of `cores` workers each
    # running a one-step simulation, and reported apart from the speed-up proper
    t0 = time.perf_counter()
    api.sweep(args.case, "initial.yaw", values[:cores], args.model, tmax=0.0125, workers=cores, progress=False)
    startup = time.perf_counter() - t0
    speedup_net = walls[1] / max(walls[cores] - startup, 1e-9) if cores > 1 else 1.0
    try:
        load = os.getloadavg()[0]
    except OSError:  # pragma: no cover
        load = float("nan")
    print(f"speed-up on {cores} cores: {speedup:.2f}x (ideal {cores}x; 1-min load average {load:.1f}); "
          f"pool start-up {startup:.2f} s, speed-up without it {speedup_net:.2f}x")
    # the parallel runs are the same computations: their results must not depend on the worker count
    same = all(abs(a["PtfmYaw"][-1] - b["PtfmYaw"][-1]) < 1e-12 for a, b in zip(runs[1], runs[cores]))
    print(f"results identical across worker counts: {same}")
    write_json("sweep", {"n_runs": args.n, "tmax": args.tmax, "model": args.model, "case": args.case,
                         "psi0_deg": values, "wall_s_by_workers": {str(k): v for k, v in walls.items()},
                         "speedup": speedup, "pool_startup_wall_s": startup, "speedup_without_startup": speedup_net,
                         "loadavg_1min_after": load, "cores": cores, "identical_results": same}, args.json)


if __name__ == "__main__":
    main()
