"""Named sweep templates: the structure of a design-load-case set, built into axes.

IEC TS 61400-3-2 (floating turbines) adds the loss of a mooring line to the load cases of
IEC 61400-3-1: DLC 9.1 with the turbine in power production, DLC 10.1 parked (standing
still or idling); the transient drift after the failure is the large-heading-change case
Wang & Jonkman (EERA DeepWind 2025, p. 2) name first. A template fixes the *set*: every
line failing, at every failure time, for every wave seed (and every wind speed); the
environmental conditions of the load case (wind-speed bins, Hs/Tp of the sea state, the
turbulence) are the base case's and the sweep file's ``[set]``/``[axes]``, as the site
and the standard's tables give them. Extremes per condition are the mean over the seeds
of each seed's maximum (:func:`fowtbench.sweep.stats.dlc_extremes`), the characteristic
value IEC 61400-3-1 allows with at least six realisations; fewer seeds are allowed and
reported (``extremes.csv`` gives the seed count).

Each template function takes the ``[template]`` table and the base case's raw data and
returns ``(axes, fixed overrides)``.

* ``dlc9.1``: ``lines`` (1-based numbers or names; default every line of the case's
  mooring), ``times`` [s] (list or range), ``seeds`` (a count, 1..N, or a list; default
  6), ``wind_speeds`` [m/s] (optional axis ``wind.speed``), ``intact = true`` adds the
  intact system (line "none") as a reference.
* ``dlc10.1``: as ``dlc9.1``, and ``rotor_mode`` ("parked" default, or "idling") set on
  the case's ``[rotor]`` when it has one (a case without a rotor is parked already).
* ``yaw-offset``: ``offsets`` [deg] (list or range): axis ``yaw_offset``, the whole problem
  turned by psi0 (:func:`fowtbench.studies.rotate.rotate_case`), the set of the
  yaw-offset consistency study; ``models`` (optional axis ``model``).
"""
from __future__ import annotations

from typing import Any, Callable, Mapping

from ..case import Table
from .spec import Axis, SweepError, axis_values

#: the seeds IEC 61400-3-1 asks for before the mean of the seeds' maxima may be used
MIN_SEEDS = 6


def _values(t: Table, key: str, default: Any = None) -> tuple:
    v = t.raw(key, default)
    if v is None:
        raise t.error(key, "missing required key")
    if isinstance(v, int) and not isinstance(v, bool) and key == "seeds":
        v = {"count": v}
    return axis_values(t.file, t.key(key), v)


def _case_lines(case_data: Mapping[str, Any]) -> tuple:
    lines = case_data.get("mooring", {}).get("lines", [])
    return tuple(range(1, len(lines) + 1))


def _line_failure(t: Table, case_data: Mapping[str, Any]) -> list[Axis]:
    mooring = case_data.get("mooring", {})
    if mooring.get("type", "linear") not in ("catenary", "moordyn"):
        raise SweepError(t.file, "sweep.case", "a line-failure template needs a case with mooring lines "
                         '([mooring] type = "catenary" or "moordyn")')
    lines = _values(t, "lines", list(_case_lines(case_data)) or None)
    if t.bool("intact", False):
        lines = ("none",) + lines
    axes = [Axis("failure_line", lines), Axis("failure_time", _values(t, "times")), Axis("seed", _values(t, "seeds", 6))]
    if "wind_speeds" in t:
        axes.append(Axis("wind.speed", _values(t, "wind_speeds")))
    return axes


def dlc91(t: Table, case_data: Mapping[str, Any]) -> tuple[list[Axis], dict]:
    """DLC 9.1: power production, one mooring line failing (see the module docstring)."""
    axes = _line_failure(t, case_data)
    t.finish()
    return axes, {}


def dlc101(t: Table, case_data: Mapping[str, Any]) -> tuple[list[Axis], dict]:
    """DLC 10.1: parked or idling, one mooring line failing (see the module docstring)."""
    axes = _line_failure(t, case_data)
    mode = t.str("rotor_mode", "parked", choices=("parked", "idling"))
    t.finish()
    return axes, ({"rotor.mode": mode} if "rotor" in case_data else {})


def yaw_offset(t: Table, case_data: Mapping[str, Any]) -> tuple[list[Axis], dict]:
    """The yaw-offset set: the whole problem turned by each offset (see the module docstring)."""
    axes = [Axis("yaw_offset", _values(t, "offsets"))]
    if "models" in t:
        axes.append(Axis("model", _values(t, "models")))
    t.finish()
    return axes, {}


TEMPLATES: dict[str, Callable[[Table, Mapping[str, Any]], tuple[list[Axis], dict]]] = {
    "dlc9.1": dlc91, "dlc10.1": dlc101, "yaw-offset": yaw_offset}
