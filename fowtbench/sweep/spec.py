"""The sweep file (TOML) and its expansion into runs with stable ids.

::

    [sweep]
    name = "rigid OC4, yaw offsets"         # optional (default: the file's stem)
    case = "../cases/benchmarks/oc4semi_rigid.toml"   # the base case, relative to this file
    model = "kane-exact"                    # the model when there is no model axis
    tmax = 20.0                             # [s] optional (default: the case's)
    dt = 0.0125                             # [s] optional (default: the case's)
    combine = "product"                     # "product" (default) or "zip" (all axes together)
    zip = [["wind.speed", "waves.WaveHs"]]  # optional: axes that vary together inside the product
    channels = ["PtfmYaw", "PtfmSurge"]     # optional: channels summarised (default: all)
    summary_start = 0.0                     # [s] statistics from this time on (drop a start-up transient)
    failure_end = "fairlead"                # the end a failing line lets go at
    template = "dlc9.1"                     # optional: "dlc9.1", "dlc10.1" or "yaw-offset" (see [template])

    [set]                                   # fixed overrides of every run (as --set)
    "simulation.integrator" = "rk4"

    [axes]                                  # one axis per key
    "initial.yaw" = [0, 30, 60]             # any --set key: a list ...
    "wind.speed" = {start = 8, stop = 16, step = 4}   # ... or a range (stop included), or {start, stop, num}
    model = ["kane-exact", "kane-small"]
    seed = {count = 6}                      # waves.WaveSeed = 1..6 (or a list, or {start, count})
    failure_line = [1, 2, 3]                # 1-based line number or name; "none" = intact
    failure_time = [60.0, 120.0]            # [s]; a failure axis needs both
    yaw_offset = [0, 90]                    # [deg]: the whole problem turned (studies.rotate.rotate_case)

    [[plot]]                                # optional figures of the summary (see .tables.plot_statistic)
    y = "PtfmYaw_max"
    x = "failure_time"
    lines = "model"
    panels = "failure_line"

Dotted keys may be written quoted (``"initial.yaw" = [...]``) or as nested tables
(``[axes.initial] yaw = [...]``). Every problem raises :class:`SweepError` naming the
sweep file, the key and the problem; override keys are checked against the case (each
axis value is applied to the base case once and the case validated) before anything runs.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

from ..api import MODELS
from ..case import CaseError

#: axis names with a meaning of their own; every other axis is a ``section.key`` override
SPECIAL_AXES = ("model", "seed", "failure_line", "failure_time", "yaw_offset")
SEED_KEY = "waves.WaveSeed"
_RANGE_KEYS = {"start", "stop", "step", "num", "count"}
#: version of the id recipe: bump it if what a run computes from the same inputs changes
ID_VERSION = 1


class SweepError(CaseError):
    """Bad sweep input: names the sweep file, the key and the problem."""


@dataclass(frozen=True)
class Axis:
    """One axis of a sweep: its name (a summary column) and its values."""

    name: str
    values: tuple


@dataclass(frozen=True, eq=False)
class RunSpec:
    """One run of a sweep, everything a worker needs (picklable).

    ``case_data`` is the base case's raw TOML (includes resolved) so a worker needs no copy
    of the case file; ``overrides`` are ``section.key=value`` strings applied to it;
    ``yaw_offset`` [deg] turns the whole problem; ``transform`` (a module-level function,
    :func:`fowtbench.api.sweep`) may change the loaded case. ``axes`` holds the run's value
    on each axis (the summary's columns); ``failure_time`` [s] selects the post-event peak
    statistics."""

    run_id: str
    case_path: str
    case_data: Mapping[str, Any]
    overrides: tuple[str, ...]
    model: str
    tmax: float | None = None
    dt: float | None = None
    axes: Mapping[str, Any] = field(default_factory=dict)
    failure_time: float | None = None
    yaw_offset: float | None = None
    transform: Callable | None = None
    channels: tuple[str, ...] | None = None
    summary_start: float = 0.0
    label: str = ""


@dataclass(frozen=True)
class Sweep:
    """A parsed sweep file (see the module docstring)."""

    path: Path
    name: str
    case_path: Path
    case_data: Mapping[str, Any]
    fixed: Mapping[str, Any]
    axes: tuple[Axis, ...]
    groups: tuple[tuple[str, ...], ...]
    model: str = "kane-exact"
    tmax: float | None = None
    dt: float | None = None
    channels: tuple[str, ...] | None = None
    summary_start: float = 0.0
    failure_end: str = "fairlead"
    template: str | None = None
    plots: tuple[Mapping[str, Any], ...] = ()

    @property
    def axis_names(self) -> list[str]:
        return [a.name for a in self.axes]


# ----------------------------------------------------------------------------- ids
def _transform_name(fn: Callable | None) -> str | None:
    return None if fn is None else f"{fn.__module__}.{getattr(fn, '__qualname__', repr(fn))}"


def run_id(case_data: Mapping[str, Any], overrides: Sequence[str], model: str, tmax: float | None = None,
           dt: float | None = None, yaw_offset: float | None = None, transform: Callable | None = None) -> str:
    """The stable id of a run: the first 16 hex digits of SHA-256 over the case's data,
    its overrides (sorted: their order does not matter, each key is set once), the model,
    the length, the step, the yaw offset and the case transform's name. The same run gets
    the same id on any machine and in any sweep file that asks for it."""
    doc = {"v": ID_VERSION, "case": case_data, "overrides": sorted(overrides), "model": model,
           "tmax": None if tmax is None else float(tmax), "dt": None if dt is None else float(dt),
           "yaw_offset": None if yaw_offset is None else float(yaw_offset), "transform": _transform_name(transform)}
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"), default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


# ----------------------------------------------------------------------------- runs
def override_string(key: str, value: Any) -> str:
    """``section.key=<TOML literal>`` (the API's one override writer)."""
    from ..api import _override_strings

    return _override_strings({key: value})[0]


def failure_override(line: Any, time: float | None, end: str = "fairlead") -> str:
    """The override that makes ``line`` (1-based number or name; ``"none"``: intact) let
    go at ``end`` at ``time`` [s]: the case's ``[[mooring.failures]]`` replaced by one event."""
    if isinstance(line, str) and line.lower() == "none":
        return override_string("mooring.failures", [])
    return override_string("mooring.failures", [{"line": line, "end": end, "time": float(time)}])


def make_run(case_path: str | Path, case_data: Mapping[str, Any], assignment: Mapping[str, Any], *,
             fixed: Mapping[str, Any] | None = None, model: str = "kane-exact", tmax: float | None = None,
             dt: float | None = None, failure_end: str = "fairlead", transform: Callable | None = None,
             channels: Sequence[str] | None = None, summary_start: float = 0.0, label: str = "") -> RunSpec:
    """The :class:`RunSpec` of one point of a sweep: ``assignment`` maps axis names to
    values (special axes: :data:`SPECIAL_AXES`; others are ``section.key`` overrides),
    ``fixed`` the overrides every run shares (an axis of the same key wins)."""
    over = dict(fixed or {})
    axes = dict(assignment)
    model = axes.get("model", model)
    yaw = axes.get("yaw_offset")
    if "seed" in axes:
        over[SEED_KEY] = axes["seed"]
    for k, v in axes.items():
        if k not in SPECIAL_AXES:
            over[k] = v
    strings = [override_string(k, v) for k, v in over.items()]
    t_fail = None
    if "failure_line" in axes:
        line = axes["failure_line"]
        intact = isinstance(line, str) and line.lower() == "none"
        t_fail = None if intact else float(axes["failure_time"])
        if intact:
            axes["failure_time"] = None  # the intact run is one run, whatever the time axis says
        strings.append(failure_override(line, t_fail, failure_end))
    strings.sort()
    rid = run_id(case_data, strings, model, tmax, dt, yaw, transform)
    return RunSpec(rid, str(case_path), case_data, tuple(strings), model, tmax, dt, axes, t_fail,
                   None if yaw is None else float(yaw), transform, None if channels is None else tuple(channels),
                   float(summary_start), label or " ".join(f"{k}={v}" for k, v in axes.items()) or model)


def assignments(axes: Sequence[Axis], groups: Sequence[Sequence[str]] = ()) -> list[dict[str, Any]]:
    """Every point of the sweep: the product over blocks, a block being one axis or a zip
    group (axes that vary together), blocks in the order of their first axis; the last
    axis varies fastest."""
    by_name = {a.name: a for a in axes}
    group_of = {n: tuple(g) for g in groups for n in g}
    blocks, seen = [], set()
    for a in axes:
        if a.name in seen:
            continue
        names = group_of.get(a.name, (a.name,))
        seen.update(names)
        cols = [by_name[n].values for n in names]
        blocks.append([dict(zip(names, vals)) for vals in zip(*cols)])
    points = []
    for combo in itertools.product(*blocks):
        point: dict[str, Any] = {}
        for part in combo:
            point.update(part)
        points.append(point)
    return points


def expand(sweep: Sweep) -> list[RunSpec]:
    """The runs of a sweep in order, duplicates (same id, e.g. an intact run crossed with
    a failure-time axis) dropped."""
    runs, ids = [], set()
    for point in assignments(sweep.axes, sweep.groups):
        r = make_run(sweep.case_path, sweep.case_data, point, fixed=sweep.fixed, model=sweep.model,
                     tmax=sweep.tmax, dt=sweep.dt, failure_end=sweep.failure_end, channels=sweep.channels,
                     summary_start=sweep.summary_start)
        if r.run_id not in ids:
            ids.add(r.run_id)
            runs.append(r)
    return runs


# ----------------------------------------------------------------------------- parsing
def _flatten(data: Mapping[str, Any], prefix: str = "", keep_ranges: bool = False) -> dict[str, Any]:
    """Nested tables -> dotted keys (``{"initial": {"yaw": x}}`` -> ``{"initial.yaw": x}``);
    with ``keep_ranges`` a table of range keys (start, stop, ...) is a value, not a level."""
    out: dict[str, Any] = {}
    for k, v in data.items():
        key = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, Mapping) and not (keep_ranges and v and set(v) <= _RANGE_KEYS):
            out.update(_flatten(v, key, keep_ranges))
        else:
            out[key] = v
    return out


def axis_values(file: Path, key: str, spec: Any) -> tuple:
    """An axis's values from a list, ``{start, stop, step}`` (stop included when it lies on
    the grid), ``{start, stop, num}`` (evenly spaced) or, for seeds, ``{count, start = 1}``."""
    if isinstance(spec, list):
        if not spec:
            raise SweepError(file, key, "an axis needs at least one value")
        return tuple(spec)
    if not isinstance(spec, Mapping):
        raise SweepError(file, key, f"must be a list or a range table {{start, stop, step|num}}, got {spec!r}")
    unknown = set(spec) - _RANGE_KEYS
    if unknown:
        raise SweepError(file, key, f"unknown range key {sorted(unknown)[0]!r} (known: {', '.join(sorted(_RANGE_KEYS))})")

    def num(k: str, integer: bool = False):
        v = spec[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
            raise SweepError(file, f"{key}.{k}", f"must be {'an integer' if integer else 'a number'}, got {v!r}")
        if not math.isfinite(v):
            raise SweepError(file, f"{key}.{k}", f"must be finite, got {v}")
        return v

    if "count" in spec:
        n, first = num("count", True), (num("start", True) if "start" in spec else 1)
        if n < 1:
            raise SweepError(file, f"{key}.count", f"must be >= 1, got {n}")
        return tuple(range(first, first + n))
    for k in ("start", "stop"):
        if k not in spec:
            raise SweepError(file, f"{key}.{k}", "a range needs start and stop (and step or num)")
    a, b = num("start"), num("stop")
    if ("step" in spec) == ("num" in spec):
        raise SweepError(file, key, "a range needs exactly one of step and num")
    if "num" in spec:
        n = num("num", True)
        if n < 1:
            raise SweepError(file, f"{key}.num", f"must be >= 1, got {n}")
        vals = [a + (b - a) * i / (n - 1) for i in range(n)] if n > 1 else [a]
    else:
        h = num("step")
        if h == 0 or (b - a) * h < 0:
            raise SweepError(file, f"{key}.step", f"must be non-zero and go from start {a} towards stop {b}, got {h}")
        n = int(math.floor((b - a) / h + 1e-9)) + 1
        vals = [a + i * h for i in range(n)]
    integer = all(isinstance(spec[k], int) for k in spec)
    return tuple(int(round(v)) if integer else float(v) for v in vals)


def _check_axis_name(file: Path, name: str) -> None:
    if name not in SPECIAL_AXES and "." not in name:
        raise SweepError(file, f"axes.{name}", f"unknown axis (a case key section.key, or one of {', '.join(SPECIAL_AXES)})")


def read_sweep(path: str | Path) -> Sweep:
    """Read, expand templates of, and validate a sweep file."""
    from ..case import Table, read_case_data, read_toml
    from .templates import TEMPLATES

    path = Path(path)
    root = Table(path, read_toml(path, "sweep file"))
    t = root.sub("sweep")
    case_path = t.path_("case")
    try:
        case_data = read_case_data(case_path)
    except CaseError as exc:
        raise SweepError(path, "sweep.case", f"the base case cannot be read: {exc}") from None
    name = t.str("name", path.stem)
    model = t.str("model", "kane-exact", choices=MODELS)
    tmax = t.float("tmax", None, positive=True)
    dt = t.float("dt", None, positive=True)
    combine = t.str("combine", "product", choices=("product", "zip"))
    zips = t.raw("zip", [])
    channels = t.raw("channels", None)
    if channels is not None and (not isinstance(channels, list) or not all(isinstance(c, str) for c in channels)):
        raise SweepError(path, "sweep.channels", f"must be a list of channel names, got {channels!r}")
    summary_start = t.float("summary_start", 0.0, nonnegative=True)
    failure_end = t.str("failure_end", "fairlead", choices=("fairlead", "anchor"))
    template = t.str("template", None, choices=tuple(TEMPLATES))
    t.finish()
    for k in ("set", "axes"):
        if not isinstance(root.data.get(k, {}), Mapping):
            raise SweepError(path, k, f"must be a table of section.key = value(s), got {root.data[k]!r}")
    fixed = _flatten(root.raw("set", {}))
    axes_raw = _flatten(root.raw("axes", {}), keep_ranges=True)
    axes = []
    for k, v in axes_raw.items():
        _check_axis_name(path, k)
        axes.append(Axis(k, axis_values(path, f"axes.{k}", v)))
    tmpl = root.raw("template", None)
    if template is None and tmpl is not None:
        raise SweepError(path, "template", "a [template] table needs sweep.template naming the template")
    if template is not None:
        extra_axes, extra_fixed = TEMPLATES[template](Table(path, tmpl or {}, "template"), case_data)
        for a in extra_axes:
            if a.name in axes_raw:
                raise SweepError(path, f"axes.{a.name}", f"is already an axis of template {template!r}")
        axes.extend(extra_axes)
        fixed = {**extra_fixed, **fixed}
    names = [a.name for a in axes]
    plots = tuple(_check_plot(p, names) for p in root.subs("plot"))
    root.finish()
    groups = _groups(path, combine, zips, names, axes)
    if ("failure_line" in names) != ("failure_time" in names):
        raise SweepError(path, "axes.failure_line", "failure_line and failure_time are axes together (both or neither)")
    for a in axes:
        if a.name == "model":
            bad = [m for m in a.values if m not in MODELS]
            if bad:
                raise SweepError(path, "axes.model", f"unknown model {bad[0]!r} (known: {', '.join(MODELS)})")
    sweep = Sweep(path, name, case_path, case_data, fixed, tuple(axes), groups, model, tmax, dt,
                  None if channels is None else tuple(channels), summary_start, failure_end, template, plots)
    validate(sweep)
    return sweep


def _check_plot(p, names: list[str]) -> dict:
    """A ``[[plot]]`` entry: ``y`` (a summary column, e.g. "PtfmYaw_max"), ``x`` and the
    optional ``lines``, ``panels`` (axis names), ``title``."""
    doc = {"y": p.str("y"), "x": p.str("x", choices=names)}
    for k in ("lines", "panels"):
        v = p.str(k, None, choices=names)
        if v is not None:
            doc[k] = v
    doc["title"] = p.str("title", "")
    p.finish()
    return doc


def _groups(path: Path, combine: str, zips: Any, names: list[str], axes: list[Axis]) -> tuple[tuple[str, ...], ...]:
    if combine == "zip":
        zips = [names] if names else []
    if not isinstance(zips, list) or not all(isinstance(g, list) for g in zips):
        raise SweepError(path, "sweep.zip", f"must be a list of lists of axis names, got {zips!r}")
    used: set[str] = set()
    lengths = {a.name: len(a.values) for a in axes}
    for g in zips:
        for n in g:
            if n not in lengths:
                raise SweepError(path, "sweep.zip", f"{n!r} is not an axis (axes: {', '.join(names)})")
            if n in used:
                raise SweepError(path, "sweep.zip", f"axis {n!r} is in two zip groups")
            used.add(n)
        if len({lengths[n] for n in g}) > 1:
            sizes = ", ".join(f"{n}: {lengths[n]}" for n in g)
            raise SweepError(path, "sweep.zip", f"zipped axes need the same number of values ({sizes})")
    return tuple(tuple(g) for g in zips)


def validate(sweep: Sweep) -> None:
    """Apply each axis value once to the base case (with the fixed overrides) and validate
    the case, so a bad key or value is reported before any run starts."""
    from .worker import build_case

    first = {a.name: a.values[0] for a in sweep.axes}
    for a in sweep.axes or (Axis("", ()),):
        for v in a.values or (None,):
            point = dict(first)
            if a.name:
                point[a.name] = v
            spec = make_run(sweep.case_path, sweep.case_data, point, fixed=sweep.fixed, model=sweep.model,
                            failure_end=sweep.failure_end)
            try:
                build_case(spec)
            except Exception as exc:  # any problem of the input: name the axis value that causes it
                where = f"axes.{a.name}" if a.name else "set"
                raise SweepError(sweep.path, where, f"value {v!r}: {exc}") from None
            if not a.name:
                break
