"""A sweep from file to summary: expand, skip what is done, execute, summarise, plot."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .execute import run_specs
from .spec import RunSpec, Sweep, expand, read_sweep
from .store import pending, sweep_plan, write_summary
from .tables import plot_sweep


@dataclass
class SweepOutcome:
    """What one invocation of a sweep did: the plan's runs, the ids it executed (the rest
    were done before), their records, and the files written."""

    runs: list[RunSpec]
    executed: list[str]
    records: list[dict]
    summary: dict[str, Path] = field(default_factory=dict)
    figures: list[Path] = field(default_factory=list)

    @property
    def failed(self) -> list[dict]:
        return [r for r in self.records if r.get("status") != "done"]


def run_sweep(sweep: Sweep | str | Path, out: str | Path, *, scheduler: str | None = None, workers: int | None = None,
              files: str | None = None, retry_failed: bool = False, in_process: bool = False,
              progress: bool = True, verbose: bool = True) -> SweepOutcome:
    """Run the sweep (a :class:`Sweep` or a sweep file) into ``out``: write the plan, run
    the runs without a record (and the failed ones with ``retry_failed``) on Dask (see
    :func:`fowtbench.sweep.execute.run_specs` for ``scheduler``, ``workers``, ``files``,
    ``in_process``), then write the summary table(s) and figures."""
    sweep = sweep if isinstance(sweep, Sweep) else read_sweep(sweep)
    out = Path(out)
    runs = expand(sweep)
    sweep_plan(out, sweep, runs)
    todo = pending(out, runs, retry_failed)
    if verbose:
        print(f"sweep {sweep.name!r}: {len(runs)} runs, {len(runs) - len(todo)} done before, {len(todo)} to run "
              f"-> {out}", flush=True)
    records = run_specs(todo, str(out), scheduler=scheduler, workers=workers, files=files, in_process=in_process,
                        progress=progress, desc=sweep.name, announce=verbose)
    outcome = SweepOutcome(runs, [r.run_id for r in todo], records)
    outcome.summary = write_summary(out)
    outcome.figures = plot_sweep(out, sweep.plots)
    if verbose:
        for r in outcome.failed:
            print(f"failed {r['run_id']} ({r['label']}): {r['error_type']}: {r['error']}", flush=True)
        for p in [*outcome.summary.values(), *outcome.figures]:
            print(f"wrote {p}")
    return outcome
