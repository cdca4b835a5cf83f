"""One run of a sweep, as a Dask worker (or this process) executes it.

:func:`execute_run` never raises for a run that fails: any exception of the simulation
(a diverged state, a bad value, a solver error; whatever its class) becomes a record with
``status = "failed"``, the exception's type and message and the time reached, so one bad
run never stops the sweep. Interrupts (KeyboardInterrupt, SystemExit) do propagate.
"""
from __future__ import annotations

import math
import os
import shutil
import socket
import tempfile
import time
import traceback
from pathlib import Path

from .spec import RunSpec
from .stats import channel_stats


def build_case(spec: RunSpec):
    """The validated case of a run: base data + overrides, the yaw offset, the transform."""
    import copy

    from ..case import apply_overrides, parse_case

    data = apply_overrides(copy.deepcopy(dict(spec.case_data)), spec.overrides, spec.case_path)
    case = parse_case(data, spec.case_path)
    if spec.yaw_offset is not None:
        from ..studies.rotate import rotate_case

        case = rotate_case(case, math.radians(spec.yaw_offset))
    if spec.transform is not None:
        case = spec.transform(case)
    return case


def base_record(spec: RunSpec) -> dict:
    return {"run_id": spec.run_id, "label": spec.label, "model": spec.model, "axes": dict(spec.axes),
            "overrides": list(spec.overrides), "tmax": spec.tmax, "dt": spec.dt, "failure_time": spec.failure_time,
            "yaw_offset": spec.yaw_offset, "status": "running", "error_type": None, "error": None, "t_end": None,
            "stats": {}}


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return f"{socket.gethostname()}:{os.getpid()}"


def execute_run(spec: RunSpec, run_dir: str | None = None, return_series: bool = False,
                return_files: bool = True) -> dict:
    """Simulate one run and return its record (see :mod:`fowtbench.sweep.store`).

    ``run_dir``: write the time series and ``record.json`` there (shared storage);
    ``None``: simulate into a temporary folder and return the files' bytes in
    ``record["files"]`` for the client to write. ``return_series`` also returns the
    :class:`~fowtbench.results.TimeSeries` (``record["series"]``, for :func:`fowtbench.api.sweep`);
    without ``return_files`` (and without ``run_dir``) no files are kept.
    """
    from ..api import simulate
    from .store import write_record

    wall0, cpu0 = time.perf_counter(), time.process_time()
    record = base_record(spec)
    target = Path(run_dir) if run_dir is not None else Path(tempfile.mkdtemp(prefix=f"fowtbench-{spec.run_id}-"))
    target.mkdir(parents=True, exist_ok=True)
    ts = None
    try:
        case = build_case(spec)
        ts = simulate(case, spec.model, tmax=spec.tmax, dt=spec.dt, out_dir=target, progress=False)
        record.update(status="done", t_end=float(ts.time[-1]) if len(ts) else None)
        record["stats"] = channel_stats(ts, spec.channels, spec.summary_start, spec.failure_time)
        record["units"] = {c: ts.unit(c) for c in ts.channels if spec.channels is None or c in spec.channels}
    except Exception as exc:  # every failure is recorded, none stops the sweep (whatever its class)
        partial = ts = getattr(exc, "results", None)  # a diverged run's output so far
        t_end = getattr(exc, "t", None)
        if t_end is None and partial is not None and len(partial):
            t_end = float(partial.time[-1])
        record.update(status="failed", error_type=type(exc).__name__, error=str(exc),
                      t_end=None if t_end is None else float(t_end),
                      traceback="".join(traceback.format_exception(exc)[-3:]))
    record.update(wall_s=time.perf_counter() - wall0, cpu_s=time.process_time() - cpu0, worker=_worker_name())
    if return_series:
        record["series"] = ts
    if run_dir is not None:
        write_record(target, record)
    else:
        if return_files:
            record["files"] = {p.name: p.read_bytes() for p in sorted(target.iterdir()) if p.is_file()}
        shutil.rmtree(target, ignore_errors=True)
    return record
