"""Per-run statistics of the summary table, and the DLC extremes over seeds.

Column names are ``<channel>_<stat>``: ``mean``, ``std`` (population, ddof = 0), ``min``,
``max`` over the samples at or after ``start``; for a run with a line failure at t_f
also ``peak`` (the sample of largest magnitude at or after t_f, with its sign) and
``tpeak`` (its time [s]).
"""
from __future__ import annotations

from typing import Iterable, Sequence

import numpy as np

from ..results import TimeSeries

STATS = ("mean", "std", "min", "max")
FAILURE_STATS = ("peak", "tpeak")


def column(channel: str, stat: str) -> str:
    return f"{channel}_{stat}"


def split_column(name: str) -> tuple[str, str]:
    """``"PtfmYaw_max"`` -> ``("PtfmYaw", "max")``."""
    channel, _, stat = name.rpartition("_")
    return channel, stat


def channel_stats(ts: TimeSeries, channels: Sequence[str] | None = None, start: float = 0.0,
                  failure_time: float | None = None) -> dict[str, float]:
    """The statistics of each channel (default: all but Time; names missing from the run
    give NaN, so sweeps over models with different channel sets line up)."""
    t = ts.time
    names = [c for c in ts.channels if c != "Time"] if channels is None else list(channels)
    keep = t >= start - 1e-9
    after = None if failure_time is None else t >= failure_time - 1e-9
    out: dict[str, float] = {}
    for c in names:
        y = ts[c] if c in ts else np.full_like(t, np.nan)
        w = y[keep]
        vals = (np.mean(w), np.std(w), np.min(w), np.max(w)) if w.size else (np.nan,) * 4
        out.update({column(c, s): float(v) for s, v in zip(STATS, vals)})
        if after is not None:
            ya, ta = y[after], t[after]
            if ya.size and np.any(np.isfinite(ya)):
                k = int(np.nanargmax(np.abs(ya)))
                out[column(c, "peak")], out[column(c, "tpeak")] = float(ya[k]), float(ta[k])
            else:
                out[column(c, "peak")] = out[column(c, "tpeak")] = float("nan")
    return out


def dlc_extremes(table, axes: Iterable[str], seed_axis: str = "seed"):
    """Extremes per load-case condition as IEC 61400-3-1 asks with several seeds: group
    the done runs by every axis but the seed and take the mean over seeds of each seed's
    maximum (``<ch>_max``, ``<ch>_peak`` of the magnitude) and minimum (``<ch>_min``).
    Columns: the grouping axes, ``n_seeds``, ``<ch>_max_mean``, ``<ch>_min_mean``,
    ``<ch>_abspeak_mean``. ``table`` is the summary DataFrame."""
    import pandas as pd

    done = table[table["status"] == "done"]
    keys = [a for a in axes if a != seed_axis]
    cols = {}
    for name in done.columns:
        channel, stat = split_column(name)
        if stat in ("max", "min"):
            cols[f"{name}_mean"] = done[name]
        elif stat == "peak":
            cols[f"{channel}_abspeak_mean"] = done[name].abs()
    frame = pd.DataFrame(cols, index=done.index)
    for k in keys:
        frame[k] = done[k].astype(object).where(done[k].notna(), "none")  # group NaN (intact) too
    frame["n_seeds"] = 1
    if not keys:
        out = frame.drop(columns="n_seeds").mean().to_frame().T
        out.insert(0, "n_seeds", len(frame))
        return out
    g = frame.groupby(keys, sort=False)
    out = g[[c for c in frame.columns if c not in keys and c != "n_seeds"]].mean()
    out.insert(0, "n_seeds", g["n_seeds"].sum())
    return out.reset_index()
