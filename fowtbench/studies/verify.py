"""``fowtbench verify [--quick] [--out DIR] [--only NAME ...] [--workers N]``: run the
verification studies in parallel over processes, write ``DIR/metrics.json``
(``{"studies": {name: {"passed": true|false|null, "tolerance": ..., "metrics": ...}}}``;
null = not run, with the reason in ``"skipped"``) and the self-contained HTML report
``DIR/report.html``. Exit status 0 when every study that ran passed, 1 otherwise."""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from tqdm import tqdm

from ..console import stdout_to
from .base import CASES_ENV, SHARED_DATA_ENV, StudyContext, StudyResult, StudyUnavailable, default_cases_dir, jsonable
from .registry import STUDIES, get


def run_one(name: str, ctx: StudyContext, log: bool = False) -> StudyResult:
    """Run one study; a missing input gives a not-run result, an exception a failed one
    (with the traceback in ``error``), so one broken study never hides the others. With
    ``log`` its console output goes to ``<out>/<name>/log.txt``."""
    if log:
        with stdout_to(Path(ctx.out_dir) / name / "log.txt"):
            return run_one(name, ctx)
    t0 = time.perf_counter()
    try:
        res = get(name)(ctx)
    except StudyUnavailable as exc:
        res = StudyResult(name, name, None, skipped=str(exc))
    except Exception as exc:  # a crash is a failure of that study, reported with its traceback
        res = StudyResult(name, name, False, error=f"{type(exc).__name__}: {exc}\n{traceback.format_exc()}",
                          result=f"the study raised {type(exc).__name__}: {exc}")
    res.runtime = time.perf_counter() - t0
    return res


def run_studies(names, ctx: StudyContext, workers: int = 1, progress: bool = True) -> list[StudyResult]:
    """Run the named studies, over ``workers`` processes; results in registry order."""
    names = list(names)
    for n in names:  # import every study before the workers fork: a run uses one version of the code
        get(n)
    results: dict[str, StudyResult] = {}
    bar = tqdm(total=len(names), desc="verify", unit="study", disable=not progress)
    if workers <= 1 or len(names) == 1:
        for n in names:
            bar.set_postfix_str(n)
            results[n] = run_one(n, ctx, log=True)
            bar.update()
    else:
        with ProcessPoolExecutor(max_workers=min(workers, len(names))) as ex:
            futs = {ex.submit(run_one, n, ctx, True): n for n in names}
            for f in as_completed(futs):
                results[futs[f]] = f.result()
                bar.set_postfix_str(futs[f])
                bar.update()
    bar.close()
    return [results[n] for n in names]


def write_metrics(results: list[StudyResult], path: Path, meta: dict) -> Path:
    """metrics.json, written to a temporary name and renamed (never half written)."""
    doc = {"studies": {r.name: r.record() for r in results}, "meta": jsonable(meta)}
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(doc, indent=2, default=str))  # a Path among the figures: its text
    os.replace(tmp, path)
    return path


def merge_previous(results: list[StudyResult], path: Path, meta: dict) -> tuple[list[StudyResult], dict]:
    """The studies of an earlier metrics.json at ``path`` that this run did not redo, with
    this run's results, in registry order (``verify --only X`` updates X in an existing
    report instead of replacing it). ``meta`` gains ``updated`` (the studies rerun) and
    ``previous_date``; a mix of quick and full results is marked ``quick = "mixed"``."""
    if not path.is_file():
        return results, meta
    try:
        old = json.loads(path.read_text())
        studies = old["studies"]
        old_meta = old.get("meta", {})
    except (ValueError, KeyError, TypeError) as exc:
        raise ValueError(f"{path}: cannot merge into this metrics.json ({exc}); remove it or use another --out") from None
    merged = {n: StudyResult.from_record(n, d) for n, d in studies.items()}
    merged.update({r.name: r for r in results})
    order = [n for n in STUDIES if n in merged] + [n for n in merged if n not in STUDIES]
    meta = dict(meta, updated=[r.name for r in results], previous_date=old_meta.get("date"))
    if len(merged) > len(results) and old_meta.get("quick") is not None and old_meta.get("quick") != meta.get("quick"):
        meta["quick"] = "mixed"
    return [merged[n] for n in order], meta


def verify(out: str | Path, quick: bool = False, only=None, workers: int | None = None, progress: bool = True,
           cases_dir: str | Path | None = None, shared_data: str | Path | None = None) -> list[StudyResult]:
    """Run the studies (all, or ``only``) and write metrics.json and report.html to ``out``.
    ``cases_dir`` / ``shared_data``: the case files and the reference data (default
    :func:`~fowtbench.studies.base.default_cases_dir`, ``default_shared_data``: a
    setting or the current directory, not the package's location)."""
    from ..api import default_workers
    from ..report import write_report

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    names = list(only) if only else list(STUDIES)
    for n in names:
        if n not in STUDIES:
            raise ValueError(f"unknown study {n!r}; known: {', '.join(STUDIES)}")
    ctx = StudyContext(quick, out, Path(cases_dir) if cases_dir else default_cases_dir(),
                       Path(shared_data) if shared_data else None)
    if not ctx.cases_dir.is_dir():
        raise FileNotFoundError(f"case folder {ctx.cases_dir} not found: run from the repository's root, pass "
                                f"--cases DIR or set {CASES_ENV}")
    t0 = time.perf_counter()
    results = run_studies(names, ctx, default_workers() if workers is None else workers, progress)
    meta = {"quick": quick, "wall_time_s": round(time.perf_counter() - t0, 1),
            "date": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())}
    report = results
    if only:  # a partial run updates an existing report rather than replacing it
        report, meta = merge_previous(results, out / "metrics.json", meta)
    write_metrics(report, out / "metrics.json", meta)
    write_report(report, out / "report.html", meta)
    return results


def _cmd_verify(args) -> int:
    results = verify(args.out, args.quick, args.only, args.workers, not args.quiet, args.cases, args.shared_data)
    out = Path(args.out)
    for r in results:
        status = {True: "pass", False: "FAIL", None: "not run"}[r.passed]
        print(f"{status:8s} {r.name:24s} {r.runtime:7.1f} s  {r.result or r.skipped or ''}"[:200])
    print(f"wrote {out / 'metrics.json'}")
    print(f"wrote {out / 'report.html'}")
    return 0 if all(r.passed is not False for r in results) else 1


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1 (``--workers 0`` or ``-1`` is an error, not a default)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {v}")
    return v


def add_verify(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick", action="store_true", help="the CI variant: a few minutes on 2 cores")
    p.add_argument("--out", default="results/verification", help="output folder")
    p.add_argument("--only", action="append", metavar="STUDY", choices=list(STUDIES),
                   help="run only this study (repeatable)")
    p.add_argument("--workers", type=positive_int, default=None, help="processes (default: the CPU count, at most 8)")
    p.add_argument("--cases", default=None,
                   help=f"folder of the case files (default: ${CASES_ENV}, else ./cases)")
    p.add_argument("--shared-data", default=None,
                   help=f"the reference data folder (default: ${SHARED_DATA_ENV}, else ../shared/data beside the cases' "
                        "repository)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_verify)
