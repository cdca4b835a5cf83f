"""``fowtbench compare A B [--channels C ...] [--out DIR]``: overlay and difference
statistics of two result files (fowtbench CSV, OpenFAST ``.out`` or ``.outb``), B being
the reference. Prints per channel the normalised RMS and peak difference (by the range of
B, floored for unexcited channels, see :func:`fowtbench.api.channel_difference`) and
writes ``DIR/compare.png``, ``DIR/compare.json`` and a self-contained ``DIR/compare.html``."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from .. import api
from .base import jsonable


def compare_files(a: str | Path, b: str | Path, channels=None, out: str | Path = "results/compare",
                  max_plot: int = 12) -> dict:
    """Difference statistics of file ``a`` against reference ``b`` and the figure; returns
    ``{"a": ..., "b": ..., "channels": {name: stats}, "figures": [...]}``."""
    from ..report import write_comparison_report

    ta, tb = api.read_results(a), api.read_results(b)
    # line the two up: B's units (OpenFAST writes kN, kN-m, ...), the common time span
    ta, unit_notes = api.align_units(ta, tb)
    if channels:
        missing = [c for c in channels if c not in ta or c not in tb]
        if missing:
            raise ValueError(f"channel(s) not in both files: {', '.join(missing)} "
                             f"(common: {', '.join(api.common_channels(ta, tb)) or 'none'})")
    else:
        common = api.common_channels(ta, tb)
        if not common:
            raise ValueError(f"{a} and {b} have no channel in common besides Time")
        channels = [c for c in api.DOF_CHANNELS if c in common] or common
    lo, hi = max(ta.time[0], tb.time[0]), min(ta.time[-1], tb.time[-1])
    if hi <= lo:
        raise ValueError(f"{a} ({ta.time[0]:g}-{ta.time[-1]:g} s) and {b} ({tb.time[0]:g}-{tb.time[-1]:g} s) "
                         "do not overlap in time")
    spans = {a: (ta.time[0], ta.time[-1]), b: (tb.time[0], tb.time[-1])}
    note = ""
    if any(abs(x0 - lo) > 1e-9 or abs(x1 - hi) > 1e-9 for x0, x1 in spans.values()):
        note = (f"the files cover different times (A {ta.time[0]:g}-{ta.time[-1]:g} s, B {tb.time[0]:g}-"
                f"{tb.time[-1]:g} s): compared over the common span {lo:g}-{hi:g} s only")
    stats = api.difference(ta, tb, channels)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    la, lb = f"A: {Path(a).name}", f"B: {Path(b).name}"
    png = api.plot_comparison({lb: tb, la: ta}, out / "compare.png", channels[:max_plot],
                              title=f"{Path(a).name} against {Path(b).name}")
    steps = {k: float(np.median(np.diff(t.time))) if len(t) > 1 else 0.0 for k, t in (("a", ta), ("b", tb))}
    doc = {"a": str(a), "b": str(b), "time_span": [lo, hi], "partial_overlap": note or None, "time_step": steps,
           "units_converted": unit_notes, "channels": stats, "figures": [str(png)]}
    (out / "compare.json").write_text(json.dumps(jsonable(doc), indent=2))
    rows = [[c, tb.unit(c), f"{s['nrms']:.3e}", f"{s['peak']:.3e}", f"{s['rms']:.4g}", f"{s['max_abs']:.4g}",
             f"{s['range']:.4g}"] for c, s in stats.items()]
    write_comparison_report(out / "compare.html", f"{Path(a).name} against {Path(b).name}", rows,
                            ["channel", "unit", "nRMS", "peak", "RMS", "max |A-B|", "range of B"], [png],
                            notes=f"A = {a}; B (reference) = {b}; common time span {lo:g}-{hi:g} s. nRMS = RMS(A-B)/range(B), "
                                  "peak = max|A-B|/range(B).")
    doc["html"] = str(out / "compare.html")
    return doc


def _cmd_compare(args) -> int:
    doc = compare_files(args.a, args.b, args.channels, args.out)
    if doc["partial_overlap"]:
        print(f"fowtbench: warning: {doc['partial_overlap']}", file=sys.stderr)
    st = doc["time_step"]
    print(f"time span {doc['time_span'][0]:g}-{doc['time_span'][1]:g} s; steps A {st['a']:g} s, B {st['b']:g} s "
          f"(A interpolated onto B's times)")
    for n in doc["units_converted"]:
        print(f"  {n}")
    print(f"{'channel':14s} {'nRMS':>10s} {'peak':>10s} {'max|A-B|':>12s}")
    for c, s in doc["channels"].items():
        print(f"{c:14s} {s['nrms']:10.3e} {s['peak']:10.3e} {s['max_abs']:12.4g}")
    for f in doc["figures"]:
        print(f"wrote {f}")
    print(f"wrote {doc['html']}")
    return 0


def add_compare(p: argparse.ArgumentParser) -> None:
    p.add_argument("a", help="results file A (.csv, .csv.gz, .out, .outb)")
    p.add_argument("b", help="reference results file B (.csv, .csv.gz, .out, .outb), e.g. OpenFAST's output of the "
                             "same deck")
    p.add_argument("--channels", nargs="+", default=None, help="channels to compare (default: platform DOFs, "
                   "else all common channels)")
    p.add_argument("--out", default="results/compare", help="output folder")
    p.set_defaults(func=_cmd_compare)
