"""What a study receives (:class:`StudyContext`) and returns (:class:`StudyResult`)."""
from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

#: Settings (environment variables) naming the case files' folder and the shared
#: reference data; ``fowtbench verify --cases / --shared-data`` set them per run.
CASES_ENV, SHARED_DATA_ENV = "FOWTBENCH_CASES", "FOWTBENCH_SHARED_DATA"


def default_cases_dir() -> Path:
    """The case files' folder: ``$FOWTBENCH_CASES``, else ``cases/`` in the current
    directory (the repository's root, where ``fowtbench verify`` is run from). Found by a
    setting, not by where the package is installed."""
    env = os.environ.get(CASES_ENV)
    return Path(env) if env else Path.cwd() / "cases"


def default_shared_data(cases_dir: Path | None = None) -> Path:
    """Where the project's reference data lives: ``$FOWTBENCH_SHARED_DATA``, else
    ``../shared/data`` beside the repository that holds ``cases_dir`` (as the README
    and the tests place it)."""
    env = os.environ.get(SHARED_DATA_ENV)
    if env:
        return Path(env)
    cases = Path(cases_dir) if cases_dir is not None else default_cases_dir()
    return cases.resolve().parent.parent / "shared" / "data"


@dataclass(frozen=True)
class StudyContext:
    """quick: the CI variant (seconds per study: short runs, larger steps where the scheme
    allows); out_dir: where the study writes its figures (``<out>/<study>/``)."""

    quick: bool
    out_dir: Path
    cases_dir: Path = field(default_factory=default_cases_dir)
    shared_data: Path | None = None  # None: default_shared_data(cases_dir)

    def __post_init__(self):
        if self.shared_data is None:
            object.__setattr__(self, "shared_data", default_shared_data(self.cases_dir))

    def case_path(self, name: str) -> Path:
        return self.cases_dir / name

    def figure_path(self, study: str, name: str) -> Path:
        p = Path(self.out_dir) / study / name
        p.parent.mkdir(parents=True, exist_ok=True)
        return p


class StudyUnavailable(RuntimeError):
    """A study's inputs (a case file, a package, the shared data) are not there; the
    message says which. The study is reported as not run, never as passed."""


@dataclass
class StudyResult:
    """One study's outcome.

    passed: True/False against ``tolerance`` (None: not run, see ``skipped``);
    tolerance: the limits, by metric name, with their justification in ``checked``;
    metrics: every number the study computed (JSON-serialisable);
    checked / against / result: what was checked, against what reference, and the result,
    in plain words for the report; figures: PNG paths (relative to the output folder);
    tables: (caption, header, rows) for the report.
    """

    name: str
    title: str
    passed: bool | None
    tolerance: dict = field(default_factory=dict)
    metrics: dict = field(default_factory=dict)
    checked: str = ""
    against: str = ""
    result: str = ""
    figures: list = field(default_factory=list)
    tables: list = field(default_factory=list)
    skipped: str | None = None
    error: str | None = None
    runtime: float = float("nan")

    def as_json(self) -> dict:
        d = {"passed": self.passed, "tolerance": jsonable(self.tolerance), "metrics": jsonable(self.metrics)}
        if self.skipped:
            d["skipped"] = self.skipped
        if self.error:
            d["error"] = self.error
        d["runtime_s"] = None if math.isnan(self.runtime) else round(self.runtime, 2)
        return d

    #: the fields that only the report needs, kept in metrics.json under "report" so that a
    #: later ``verify --only`` can rebuild the whole report from it
    REPORT_FIELDS = ("title", "checked", "against", "result", "figures", "tables")

    def record(self) -> dict:
        """:meth:`as_json` plus the report's fields (what metrics.json stores per study)."""
        d = self.as_json()
        d["report"] = jsonable({k: getattr(self, k) for k in self.REPORT_FIELDS})
        return d

    @classmethod
    def from_record(cls, name: str, d: dict) -> "StudyResult":
        """The result a metrics.json entry (:meth:`record`) describes."""
        rep = d.get("report") or {}
        rt = d.get("runtime_s")
        return cls(name, rep.get("title", name), d.get("passed"), d.get("tolerance") or {}, d.get("metrics") or {},
                   rep.get("checked", ""), rep.get("against", ""), rep.get("result", ""), list(rep.get("figures", [])),
                   [tuple(t) for t in rep.get("tables", [])], d.get("skipped"), d.get("error"),
                   float("nan") if rt is None else float(rt))

    def to_dict(self) -> dict:
        d = asdict(self)
        d["metrics"], d["tolerance"] = jsonable(self.metrics), jsonable(self.tolerance)
        return d


def jsonable(x: Any) -> Any:
    """Numbers, arrays and nested containers -> plain JSON types (NaN/inf -> None)."""
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return x if math.isfinite(x) else None
    return x
