"""``fowtbench sweep`` on Dask: 16 runs of the rigid OC4 benchmark case, 1 vs 2 workers,
and the same sweep on a scheduler and two workers started as separate processes.

    python verification/benchmarks/sweep_dask.py [--n 16] [--tmax 60] [--dt 0.0125] [--model kane-exact]

The sweep: ``initial.yaw`` = 0, 180/n, ... deg of ``cases/benchmarks/oc4semi_rigid.toml``.

1. LocalCluster with 1 and with 2 single-threaded workers. The cluster is started and
   each worker warmed (imports, numba cache: ``client.run`` of a one-step run on every
   worker) before the clock starts, so the figures are the sweep's own; the start-up is
   reported beside them. Speed-up = wall(1 worker) / wall(2 workers).
2. Scheduling overhead per run, two ways: (a) in the timed execution (plan and summary
   phases timed apart), the time a worker slot spends outside the run itself,
   (wall x workers - sum of the runs' wall) / n; (b) a
   sweep of n one-step runs on the warm cluster, wall x workers / n: the whole per-run
   cost of the machinery (task submission, the case rebuilt from its data on the worker,
   files and record written, result back to the client).
3. ``dask scheduler`` and two ``dask worker --nthreads 1`` processes started separately on
   this machine (the way a cluster is used), the sweep run by the command line with
   ``--scheduler ADDRESS`` (files returned to the client, its default there). Dask's own
   CPU is measured there independently of the load: the scheduler and worker process
   trees' CPU (psutil) during the sweep less the runs' CPU, and the command's CPU.
   ``--external-only`` repeats this part alone and updates its entry of the JSON.

Realtime ratios: simulated seconds per CPU second (the runs' process CPU time on the
workers, summed) and per wall second of the whole sweep. The machine is shared: the load
average before and after each part is recorded with the figures (suite_sweep_dask.json).
"""
from __future__ import annotations

import argparse
import json
import logging
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from suite_common import REPO_CASES, ROOT, Clock, write_json

from fowtbench.sweep import expand, read_sweep
from fowtbench.sweep.execute import run_specs
from fowtbench.sweep.store import sweep_plan, write_summary
from fowtbench.sweep.tables import plot_sweep


def load() -> list[float]:
    return [round(v, 2) for v in os.getloadavg()]


def sweep_file(folder: Path, name: str, n: int, tmax: float, dt: float, model: str) -> Path:
    yaws = [round(180.0 * k / n, 4) for k in range(n)]
    p = folder / f"{name}.toml"
    p.write_text(f'[sweep]\nname = "{name}"\ncase = "{REPO_CASES["default"]}"\nmodel = "{model}"\n'
                 f"tmax = {tmax}\ndt = {dt}\n[axes]\n\"initial.yaw\" = {yaws}\n")
    return p


def _warm() -> str:
    """One short run in a worker process: imports and numba cache loaded before timing."""
    from fowtbench import api

    api.run(str(REPO_CASES["default"]), "kane-exact", tmax=0.05)
    return "warm"


def phases(sweep_path: Path, out: Path, addr: str) -> tuple[dict, list[dict]]:
    """The sweep in its three phases, each timed: plan (read, validate, expand, skip what
    is done), execute (the runs on the cluster), summary (table and figure)."""
    t = {}
    with Clock() as c:
        sweep = read_sweep(sweep_path)
        runs = expand(sweep)
        sweep_plan(out, sweep, runs)
    t["plan_wall_s"] = c.wall
    with Clock() as c:
        recs = run_specs(runs, str(out), scheduler=addr, files="shared", progress=False, announce=False)
    t["wall_s"] = c.wall
    with Clock() as c:
        write_summary(out)
        plot_sweep(out, sweep.plots)
    t["summary_wall_s"] = c.wall
    return t, recs


def figures(recs: list[dict], t: dict, workers: int, n: int, tmax: float) -> dict:
    wall = t["wall_s"]
    cpu = sum(r["cpu_s"] for r in recs)
    run_wall = sum(r["wall_s"] for r in recs)
    return {**t, "runs": len(recs), "failed": sum(r["status"] != "done" for r in recs), "sum_run_cpu_s": cpu,
            "sum_run_wall_s": run_wall, "realtime_per_cpu_s": n * tmax / cpu, "realtime_per_wall_s": n * tmax / wall,
            "overhead_per_run_s": (wall * workers - run_wall) / n, "workers_used": len({r["worker"] for r in recs})}


def local(folder: Path, workers: int, main_file: Path, noop_file: Path, n: int, tmax: float) -> dict:
    from distributed import Client, LocalCluster

    res = {"load_before": load()}
    with Clock() as start:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=logging.CRITICAL)
        client = Client(cluster)
        client.run(_warm)
    res["cluster_start_and_warm_wall_s"] = start.wall
    try:
        addr = cluster.scheduler_address
        t, recs = phases(main_file, folder / f"local{workers}", addr)
        res.update(figures(recs, t, workers, n, tmax))
        t, noop = phases(noop_file, folder / f"noop{workers}", addr)
        res["noop_wall_s"] = t["wall_s"]
        res["noop_cost_per_run_s"] = t["wall_s"] * workers / len(noop)
        res["noop_mean_run_wall_s"] = sum(r["wall_s"] for r in noop) / len(noop)
    finally:
        client.close()
        cluster.close()
    res["load_after"] = load()
    print(f"LocalCluster, {workers} worker(s): {res['wall_s']:.2f} s wall for {n} runs "
          f"(not included: cluster start + warm-up {res['cluster_start_and_warm_wall_s']:.1f} s, plan "
          f"{res['plan_wall_s']:.2f} s, summary + figure {res['summary_wall_s']:.2f} s); realtime "
          f"{res['realtime_per_cpu_s']:.1f} per CPU s, {res['realtime_per_wall_s']:.1f} per wall s; "
          f"overhead per run {res['overhead_per_run_s']:.3f} s; one-step runs cost {res['noop_cost_per_run_s']:.3f} s "
          f"each; load {res['load_before']} -> {res['load_after']}", flush=True)
    return res


def tree_cpu(pids: list[int]) -> float:
    """CPU seconds (user + system) spent so far by processes and all their descendants."""
    import psutil

    total = 0.0
    for pid in pids:
        try:
            root = psutil.Process(pid)
            for p in [root, *root.children(recursive=True)]:
                t = p.cpu_times()
                total += t.user + t.system
        except psutil.NoSuchProcess:
            pass
    return total


def external(folder: Path, main_file: Path, n: int, tmax: float) -> dict:
    """A scheduler and two workers as separate processes, the sweep by the command line.
    Besides wall time, the CPU that Dask itself spends is measured in a way the load does
    not change: the CPU of the scheduler and worker process trees during the sweep, less
    the runs' own CPU, and the command's (client's) CPU."""
    import resource

    from distributed import Client

    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    sched_file = folder / "scheduler.json"
    procs = []
    res = {"load_before": load()}
    try:
        procs.append(subprocess.Popen(["dask", "scheduler", "--host", "127.0.0.1", "--port", "0",
                                       "--dashboard-address", "127.0.0.1:0", "--scheduler-file", str(sched_file)],
                                      env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                      start_new_session=True))
        t0 = time.perf_counter()
        while not sched_file.exists() and time.perf_counter() - t0 < 60:
            time.sleep(0.1)
        addr = json.loads(sched_file.read_text())["address"]
        for k in range(2):
            procs.append(subprocess.Popen(["dask", "worker", addr, "--nthreads", "1", "--name", f"w{k}",
                                           "--local-directory", str(folder / f"w{k}")],
                                          env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                          start_new_session=True))
        with Client(addr) as c:
            c.wait_for_workers(2, timeout=120)
            c.run(_warm)
        cmd = [sys.executable, "-m", "fowtbench.cli", "sweep", str(main_file), "--out", str(folder / "external"),
               "--scheduler", addr, "--quiet"]
        pids = [p.pid for p in procs]
        cpu0 = tree_cpu(pids)
        ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        with Clock() as clock:
            cp = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=3600)
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cluster_cpu = tree_cpu(pids) - cpu0
        client_cpu = (ru1.ru_utime + ru1.ru_stime) - (ru0.ru_utime + ru0.ru_stime)
        if cp.returncode != 0:
            raise RuntimeError(f"fowtbench sweep --scheduler failed: {cp.stderr}")
        import pandas as pd

        table = pd.read_csv(folder / "external" / "summary.csv")
        run_wall = float(table["wall_s"].sum())
        res.update({"scheduler": addr, "command": " ".join(cmd[1:]), "cli_wall_s": clock.wall,
                    "runs": len(table), "failed": int((table["status"] != "done").sum()),
                    "sum_run_cpu_s": float(table["cpu_s"].sum()), "sum_run_wall_s": run_wall,
                    "realtime_per_cpu_s": n * tmax / float(table["cpu_s"].sum()),
                    "realtime_per_wall_s": n * tmax / clock.wall,
                    "overhead_per_run_s_incl_cli_start": (clock.wall * 2 - run_wall) / n,
                    "workers_used": int(table["worker"].nunique()), "stdout_head": cp.stdout.splitlines()[:2],
                    "cluster_cpu_s": cluster_cpu, "client_cpu_s": client_cpu,
                    "dask_cpu_per_run_s": (cluster_cpu - float(table["cpu_s"].sum())) / n,
                    "client_cpu_per_run_s": client_cpu / n})
    finally:
        for p in reversed(procs):  # the processes this benchmark started, by their handles
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
    res["load_after"] = load()
    print(f"dask scheduler + 2 dask worker processes, `fowtbench sweep --scheduler`: {res['cli_wall_s']:.2f} s wall "
          f"for {n} runs (command start, plan, summary included); realtime {res['realtime_per_cpu_s']:.1f} per CPU s, "
          f"{res['realtime_per_wall_s']:.1f} per wall s; CPU of scheduler + workers beyond the runs' own "
          f"{res['dask_cpu_per_run_s']:.3f} s per run, of the command (client, plan, summary, figure) "
          f"{res['client_cpu_s']:.1f} s; load {res['load_before']} -> {res['load_after']}", flush=True)
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=16)
    ap.add_argument("--tmax", type=float, default=60.0)
    ap.add_argument("--dt", type=float, default=0.0125)
    ap.add_argument("--model", default="kane-exact")
    ap.add_argument("--json", default=None)
    ap.add_argument("--keep", action="store_true", help="keep the sweep folders (printed)")
    ap.add_argument("--external-only", action="store_true",
                    help="only the separately started scheduler + workers (updates that part of the JSON)")
    args = ap.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="fowtbench-sweep-bench-"))
    try:
        main_file = sweep_file(folder, "rigid16", args.n, args.tmax, args.dt, args.model)
        noop_file = sweep_file(folder, "noop16", args.n, args.dt, args.dt, args.model)
        if args.external_only:
            path = Path(args.json) if args.json else Path(__file__).with_name("suite_sweep_dask.json")
            doc = json.loads(path.read_text())
            doc["external"] = external(folder, main_file, args.n, args.tmax)
            path.write_text(json.dumps(doc, indent=1, default=float))
            print(f"wrote {path}")
            return
        res = {w: local(folder, w, main_file, noop_file, args.n, args.tmax) for w in (1, 2)}
        ext = external(folder, main_file, args.n, args.tmax)
        speedup = res[1]["wall_s"] / res[2]["wall_s"]
        print(f"speed-up 1 -> 2 workers: {speedup:.2f}x (ideal 2x on 2 free cores); external cluster vs local "
              f"2 workers: {ext['cli_wall_s'] / res[2]['wall_s']:.2f}x the wall time")
        write_json("sweep_dask", {"case": str(REPO_CASES["default"]), "model": args.model, "n_runs": args.n,
                                  "tmax": args.tmax, "dt": args.dt, "local": {str(k): v for k, v in res.items()},
                                  "speedup_2_workers": speedup, "external": ext}, args.json)
    finally:
        if args.keep:
            print(f"sweep folders kept in {folder}")
        else:
            shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
