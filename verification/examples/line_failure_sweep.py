"""The paper's example and a sweep around it: the IEA-15 on VolturnUS-S loses a mooring line in
wind and waves (cases/iea15_volturnus_line_failure.toml), every line failing at 10 times over one
wave period, exact and small-angle Kane formulations, run over processes (Dask, fowtbench.sweep).

    python verification/examples/line_failure_sweep.py OUTDIR [--workers N] [--scheduler ADDRESS] [--tmax T]

Writes OUTDIR/sweep/ (the sweep's runs, summary.csv/.parquet) and OUTDIR/peak_yaw_tension.png: the
peak yaw after the failure and the peak tension of the remaining lines against the failure time,
one line per failing line, one panel per formulation. A re-run skips the runs already done.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from fowtbench import api

SWEEP = Path(__file__).resolve().parent / "sweeps" / "iea15_line_failure.toml"


def remaining_peak_tension(row) -> float:
    """The largest post-failure peak of the lines that did not fail [N]."""
    failed = int(row["failure_line"])
    return max(abs(row[f"FAIRTEN{i}_peak"]) for i in (1, 2, 3) if i != failed)


def plot(table, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    models = sorted(table["model"].unique())
    fig, axes = plt.subplots(2, len(models), figsize=(6 * len(models), 7.5), sharex=True, squeeze=False)
    for j, m in enumerate(models):
        sub = table[table["model"] == m]
        for line, g in sub.groupby("failure_line"):
            g = g.sort_values("failure_time")
            axes[0, j].plot(g["failure_time"], np.abs(g["PtfmYaw_peak"]), "o-", label=f"line {line} fails")
            axes[1, j].plot(g["failure_time"], g.apply(remaining_peak_tension, axis=1) / 1e3, "o-",
                            label=f"line {line} fails")
        axes[0, j].set_title(m)
        axes[0, j].set_ylabel("peak |PtfmYaw| after the failure [deg]")
        axes[1, j].set_ylabel("peak tension, remaining lines [kN]")
        axes[1, j].set_xlabel("failure time [s] (one wave period, T = 10 s)")
        for a in axes[:, j]:
            a.grid(alpha=0.3)
            a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    return path


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--scheduler", default=None, help="address of a running Dask scheduler (a cluster)")
    a = ap.parse_args(argv)
    out = Path(a.out)
    api.run_sweep(SWEEP, out / "sweep", workers=a.workers, scheduler=a.scheduler)
    table = api.load_sweep(out / "sweep", status="done").reset_index()
    print(f"wrote {plot(table, out / 'peak_yaw_tension.png')}")
    worst = table.loc[table["PtfmYaw_peak"].abs().idxmax()]
    print(f"largest yaw: {worst['PtfmYaw_peak']:.2f} deg ({worst['model']}, line {worst['failure_line']}, "
          f"failure at {worst['failure_time']:g} s)")


if __name__ == "__main__":
    main()
