"""``fowtbench sweep SWEEP.toml --out DIR [--scheduler ADDRESS] [--workers N] [--files shared|client]
[--retry-failed] [--in-process] [--quiet]``"""
from __future__ import annotations

import argparse


def _cmd_sweep(args) -> int:
    from .run import run_sweep

    if args.workers is not None and args.workers < 1:
        raise SystemExit(f"fowtbench sweep: --workers must be >= 1, got {args.workers}")
    if args.scheduler and args.workers is not None:
        raise SystemExit("fowtbench sweep: --workers sizes the local cluster; with --scheduler the cluster's "
                         "workers are used (start more `dask worker` processes instead)")
    outcome = run_sweep(args.sweep, args.out, scheduler=args.scheduler, workers=args.workers, files=args.files,
                        retry_failed=args.retry_failed, in_process=args.in_process, progress=not args.quiet)
    done = sum(r.get("status") == "done" for r in outcome.records)
    print(f"{len(outcome.executed)} run(s) executed: {done} done, {len(outcome.failed)} failed; "
          f"{len(outcome.runs) - len(outcome.executed)} done before")
    return 0


def add_command(p: argparse.ArgumentParser) -> None:
    p.add_argument("sweep", help="sweep file (TOML): base case, axes, template (see fowtbench.sweep.spec)")
    p.add_argument("--out", required=True, help="output folder (re-running skips the runs done there)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="address of an existing Dask scheduler (tcp://host:8786); default: a local cluster")
    p.add_argument("--workers", type=int, default=None, help="local cluster worker processes (default: one per core)")
    p.add_argument("--files", choices=("shared", "client"), default=None,
                   help="shared: workers write into --out (same path on every worker); client: workers return "
                        "the files and this process writes them (default: shared locally, client with --scheduler)")
    p.add_argument("--retry-failed", action="store_true", help="run failed runs again (default: keep their record)")
    p.add_argument("--in-process", action="store_true", help="run here one after the other, without Dask (debugging)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_sweep)
