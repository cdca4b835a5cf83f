"""The sweep's output directory: the plan, one folder per run, the summary table.

::

    DIR/plan.json            the sweep (name, axes, base case) and every run: id, axes values, overrides
    DIR/runs/<id>/record.json  status ("done" | "failed"), error type and message, time reached,
                               statistics, CPU and wall time, worker; written last, atomically
    DIR/runs/<id>/<case>.<model>.csv, .out   the time series (partial for a failed run)
    DIR/summary.parquet, summary.csv   one row per run of the plan that has a record
    DIR/extremes.csv         DLC extremes (mean over seeds of the maxima), when there is a seed axis

A run folder without ``record.json`` is a run that was interrupted: it is run again.
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Iterable, Sequence

from .spec import RunSpec, Sweep

RECORD = "record.json"
PLAN = "plan.json"
#: record keys that are not written to record.json (payloads travelling to the client)
_PAYLOAD = ("files", "series")


def run_dir(out: str | Path, rid: str) -> Path:
    return Path(out) / "runs" / rid


def _json_safe(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_json_safe(v) for v in x]
    return x


def write_record(folder: str | Path, record: dict) -> Path:
    """Write ``record.json`` atomically (temporary file + rename), so a run interrupted
    while writing it is not taken for done."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    doc = _json_safe({k: v for k, v in record.items() if k not in _PAYLOAD})
    tmp = folder / f".{RECORD}.{os.getpid()}.tmp"
    tmp.write_text(json.dumps(doc, indent=1, default=repr))
    os.replace(tmp, folder / RECORD)
    return folder / RECORD


def write_returned(out: str | Path, record: dict) -> None:
    """Client side of ``files = "client"``: write the files a worker returned, then the record."""
    folder = run_dir(out, record["run_id"])
    folder.mkdir(parents=True, exist_ok=True)
    for name, blob in (record.get("files") or {}).items():
        (folder / name).write_bytes(blob)
    write_record(folder, record)


def read_record(out: str | Path, rid: str) -> dict | None:
    p = run_dir(out, rid) / RECORD
    if not p.exists():
        return None
    return json.loads(p.read_text())


def pending(out: str | Path, runs: Sequence[RunSpec], retry_failed: bool = False) -> list[RunSpec]:
    """The runs still to do: no record (never started or interrupted), or failed when
    ``retry_failed``."""
    todo = []
    for r in runs:
        rec = read_record(out, r.run_id)
        if rec is None or (retry_failed and rec.get("status") == "failed"):
            todo.append(r)
    return todo


def write_plan(out: str | Path, runs: Sequence[RunSpec], axes: Sequence[str], name: str = "",
               case: str = "", source: str = "") -> Path:
    """``plan.json``: the sweep's axes and every run (id, axes values, model, overrides)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    doc = {"name": name, "case": case, "sweep_file": source, "axes": list(axes),
           "runs": [{"run_id": r.run_id, "label": r.label, "model": r.model, "axes": dict(r.axes),
                     "overrides": list(r.overrides), "tmax": r.tmax, "dt": r.dt, "yaw_offset": r.yaw_offset}
                    for r in runs]}
    p = out / PLAN
    p.write_text(json.dumps(_json_safe(doc), indent=1, default=repr))
    return p


def read_plan(out: str | Path) -> dict:
    p = Path(out) / PLAN
    if not p.exists():
        raise FileNotFoundError(f"{p}: no sweep plan here (is {out} the --out folder of a sweep?)")
    return json.loads(p.read_text())


def summary_frame(out: str | Path, plan: dict | None = None):
    """The summary DataFrame of a sweep folder: one row per planned run with a record,
    in plan order; columns ``run_id``, the axes, ``model``, ``status``, ``error_type``,
    ``error``, ``t_end``, ``cpu_s``, ``wall_s``, ``worker``, then the statistics."""
    import pandas as pd

    plan = plan or read_plan(out)
    axes = plan["axes"]
    rows = []
    for entry in plan["runs"]:
        rec = read_record(out, entry["run_id"])
        if rec is None:
            continue
        row = {"run_id": rec["run_id"]}
        row.update({a: rec["axes"].get(a) for a in axes})
        row.update({k: rec.get(k) for k in ("model", "status", "error_type", "error", "t_end", "cpu_s", "wall_s",
                                             "worker")})
        row.update({k: (math.nan if v is None else v) for k, v in rec.get("stats", {}).items()})
        rows.append(row)
    frame = pd.DataFrame(rows)
    for a in axes:  # mixed-type axes (a line number or "none") are written as text
        if a in frame and frame[a].map(type).nunique() > 1:
            frame[a] = frame[a].map(lambda v: None if v is None else str(v))
    return frame


def channel_units(out: str | Path, plan: dict | None = None) -> dict[str, str]:
    """Channel -> unit, from the records of the sweep's done runs."""
    units: dict[str, str] = {}
    for entry in (plan or read_plan(out))["runs"]:
        rec = read_record(out, entry["run_id"]) or {}
        units.update(rec.get("units") or {})
    return units


def write_summary(out: str | Path, plan: dict | None = None) -> dict[str, Path]:
    """Write ``summary.parquet``, ``summary.csv`` and (with a seed axis) ``extremes.csv``."""
    from .stats import dlc_extremes

    out = Path(out)
    plan = plan or read_plan(out)
    frame = summary_frame(out, plan)
    paths = {"parquet": out / "summary.parquet", "csv": out / "summary.csv"}
    frame.to_parquet(paths["parquet"], index=False)
    frame.to_csv(paths["csv"], index=False)
    if "seed" in plan["axes"] and len(frame) and (frame["status"] == "done").any():
        paths["extremes"] = out / "extremes.csv"
        dlc_extremes(frame, plan["axes"]).to_csv(paths["extremes"], index=False)
    return paths


def sweep_plan(out: str | Path, sweep: Sweep, runs: Iterable[RunSpec]) -> Path:
    return write_plan(out, list(runs), sweep.axis_names, sweep.name, str(sweep.case_path), str(sweep.path))
