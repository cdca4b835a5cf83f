"""Running a sweep's runs on dask.distributed (or, for debugging, in this process).

Local by default: a ``LocalCluster`` of ``workers`` processes (default: one per core),
one thread each (the simulations are single-threaded Python/numba; Dask's nanny sets
OMP/MKL/OpenBLAS threads to 1 in its workers), its dashboard on a free port. With
``scheduler`` the client connects to an existing cluster (``dask scheduler`` and ``dask
worker`` processes, any deployment that gives a scheduler address). Each run is one task
(:func:`.worker.execute_run`, key ``run-<id>``); results are collected as they complete,
records are written as they arrive, the progress bar counts done / failed / remaining.
A worker lost during a run (killed, out of memory) fails that run with Dask's error; the
sweep goes on. Ctrl-C cancels the outstanding tasks and closes the cluster; the records
written so far stay, and the next run of the sweep does only the missing runs.
"""
from __future__ import annotations

import logging
import os
import traceback
from contextlib import contextmanager
from typing import Callable, Iterator, Sequence

from .spec import RunSpec
from .store import run_dir, write_record, write_returned
from .worker import base_record, execute_run

FILES = ("shared", "client")


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)


@contextmanager
def dask_client(scheduler: str | None = None, workers: int | None = None, quiet: bool = False) -> Iterator:
    """A ``distributed.Client``: on the scheduler at ``scheduler``, else on a new
    ``LocalCluster`` of ``workers`` single-threaded worker processes (closed on exit)."""
    from distributed import Client, LocalCluster

    if scheduler:
        client = Client(scheduler, timeout="20s")
        cluster = None
    else:
        cluster = LocalCluster(n_workers=workers or default_workers(), threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.CRITICAL)
        client = Client(cluster)
    try:
        if not quiet:
            nw = len(client.scheduler_info(n_workers=-1).get("workers", {}))
            print(f"Dask: scheduler {client.scheduler.address}, {nw} worker(s); dashboard {client.dashboard_link}",
                  flush=True)
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _lost_run(spec: RunSpec, exc: BaseException) -> dict:
    """The record of a run whose task itself failed (its worker died, the task was lost)."""
    rec = base_record(spec)
    rec.update(status="failed", error_type=type(exc).__name__, error=str(exc) or repr(exc),
               traceback="".join(traceback.format_exception(exc)[-3:]), worker=None)
    return rec


class _Progress:
    """tqdm bar over the runs of a sweep, with done / failed / remaining in its postfix;
    opened by :meth:`open` (after the cluster has printed its addresses)."""

    def __init__(self, total: int, enabled: bool, desc: str):
        self.done = self.failed = 0
        self.total, self.enabled, self.desc = total, enabled, desc
        self.bar = None

    def _postfix(self) -> str:
        return f"done {self.done}, failed {self.failed}, remaining {self.total - self.done - self.failed}"

    def open(self) -> None:
        from tqdm import tqdm

        if self.bar is None:
            self.bar = tqdm(total=self.total, desc=self.desc, unit="run", disable=not self.enabled,
                            dynamic_ncols=True, postfix=self._postfix())

    def add(self, record: dict) -> None:
        self.open()
        if record.get("status") == "done":
            self.done += 1
        else:
            self.failed += 1
        self.bar.set_postfix_str(self._postfix(), refresh=False)
        self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run_specs(specs: Sequence[RunSpec], out: str | None, *, scheduler: str | None = None, workers: int | None = None,
              files: str | None = None, in_process: bool = False, progress: bool = True, return_series: bool = False,
              on_record: Callable[[dict], None] | None = None, desc: str = "sweep", announce: bool = True) -> list[dict]:
    """Execute ``specs``; return their records in the order of ``specs``.

    ``out``: the sweep folder (records and time series go to ``out/runs/<id>/``; ``None``
    keeps nothing on disk). ``files``: ``"shared"`` (workers write into ``out``; default
    for a local cluster) or ``"client"`` (workers return the files, this process writes
    them; default with ``scheduler``). ``in_process`` runs them one after the other here,
    without Dask (debugging, one worker). ``announce`` prints the scheduler and dashboard
    addresses; ``on_record(record)`` is called as each run's record arrives."""
    files = files or ("client" if scheduler else "shared")
    unique = list({s.run_id: s for s in specs}.values())  # the same run asked twice runs once
    if files not in FILES:
        raise ValueError(f"files must be one of {', '.join(FILES)}; got {files!r}")
    records: dict[str, dict] = {}
    bar = _Progress(len(unique), progress, desc)

    def arrive(spec: RunSpec, rec: dict) -> None:
        # a worker with shared storage wrote its record itself; returned files and lost runs are written here
        if out is not None and "files" in rec:
            write_returned(out, rec)
        elif out is not None and rec.get("worker") is None:
            write_record(run_dir(out, spec.run_id), rec)
        rec.pop("files", None)
        records[spec.run_id] = rec
        bar.add(rec)
        if on_record is not None:
            on_record(rec)

    try:
        if in_process or not unique:
            for s in unique:
                arrive(s, execute_run(s, None if out is None else str(run_dir(out, s.run_id)), return_series,
                                      out is not None))
        else:
            _run_on_dask(unique, out, scheduler, workers, files, return_series, arrive, bar.open, quiet=not announce)
    finally:
        bar.close()
    return [records[s.run_id] for s in specs if s.run_id in records]


def _run_on_dask(specs, out, scheduler, workers, files, return_series, arrive, started, quiet) -> None:
    from distributed import as_completed

    with dask_client(scheduler, workers, quiet) as client:
        by_key = {}
        futures = []
        for s in specs:
            target = str(run_dir(out, s.run_id)) if (files == "shared" and out is not None) else None
            f = client.submit(execute_run, s, target, return_series, out is not None, key=f"run-{s.run_id}",
                              pure=False)
            by_key[f.key] = s
            futures.append(f)
        started()
        try:
            for fut in as_completed(futures):
                spec = by_key[fut.key]
                try:
                    rec = fut.result()
                except Exception as exc:  # the task itself was lost (worker died): record it, go on
                    rec = _lost_run(spec, exc)
                fut.release()
                arrive(spec, rec)
        except BaseException:
            client.cancel(futures)
            raise
