"""Difference-frequency QTF tables (DiffQTF = 12) per heading: precompute CPU time, memory
and interpolation cost against NExctnHdg, beside the first-order table and Newman's.

    python verification/benchmarks/qtf_cost.py [--quick]

Data: the VolturnUS-S deck's .12d (0 deg only) made full-circle by giving every heading
the 0-deg QTF times a smooth factor (the cost does not depend on the values); long-crested
JONSWAP Hs 6 m, Tp 11 s, WvHiCOff 1.6 rad/s, WaveDT 0.25 s. Precompute is O(NExctnHdg N^2)
for N wave components (every ordered pair of components per heading), the tables'
memory 8 * 6 * (WaveTMax / WaveDT) * (NExctnHdg + 1) bytes (as the Newman table), the
interpolation per call independent of NExctnHdg.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import xarray as xr

from fowtbench.environment.waves import irregular_wave, jonswap
from fowtbench.hydro.excitation import heading_grid, newman_table
from fowtbench.hydro.qtf import diff_qtf_table, read_qtf
from fowtbench.hydro.wamit import read_mean_drift

ROOT = Path(__file__).resolve().parents[2]
DATA = (ROOT / ".." / "shared" / "data" / "iea15-volturnus-s" / "HydroData" / "IEA-15-240-RWT-UMaineSemi.12d").resolve()
RHO, G = 1025.0, 9.80665


def full_circle(Q: xr.DataArray, step: float = 10.0) -> xr.DataArray:
    heads = np.arange(-180.0, 180.1, step)
    v = np.asarray(Q)[:, :, :1, :1]  # (K, K, 1, 1, 6)
    fac = 1.0 + 0.3 * np.cos(np.radians(heads))
    out = np.full(v.shape[:2] + (len(heads), len(heads), 6), np.nan, complex)
    for i, f in enumerate(fac):
        out[:, :, i, i] = v[:, :, 0, 0] * f
    return xr.DataArray(out, dims=Q.dims, coords={**{k: Q[k].values for k in ("omega1", "omega2", "dof")},
                                                  "heading1": heads, "heading2": heads},
                        attrs={"file": "<full-circle benchmark QTF>", "bidirectional": 0})


def cpu(fn, *a):
    c0 = time.process_time()
    out = fn(*a)
    return out, time.process_time() - c0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    Q = full_circle(read_qtf(DATA, RHO, G))
    Xd = read_mean_drift(DATA, RHO, G)
    Xd = xr.DataArray(np.repeat(Xd.values, 37, axis=1) * (1.0 + 0.3 * np.cos(np.radians(np.arange(-180.0, 180.1, 10.0))))[None, :, None],
                      dims=Xd.dims, coords={"omega": Xd.omega.values, "heading": np.arange(-180.0, 180.1, 10.0),
                                            "dof": Xd.dof.values}, attrs=Xd.attrs)
    tmax = 600.0 if args.quick else 1800.0
    waves = irregular_wave(lambda w: jonswap(w, 6.0, 11.0), 0.0, seed=1, omega_max=1.6, tmax=tmax, dt=0.25)
    print(f"{len(waves.omega)} wave components, WaveTMax {tmax:g} s, {waves.nt} samples")
    print("  NExctnHdg  QTF precompute s   per heading s   Newman precompute s   table MB   QTF call us")
    rng = np.random.default_rng(0)
    ts, gs = rng.uniform(0, tmax, 5000), rng.uniform(-np.pi, np.pi, 5000)
    for n in ((6, 12) if args.quick else (6, 12, 36, 72)):
        hd = heading_grid(n)
        tab, c_q = cpu(diff_qtf_table, waves, Q, hd, "periodic-spline")
        _, c_n = cpu(newman_table, waves, Xd, hd, "periodic-spline")
        tab(1.0, 0.1)
        c0 = time.process_time()
        for t, g in zip(ts, gs):
            tab(t, g)
        us = (time.process_time() - c0) / len(ts) * 1e6
        print(f"  {n:9d}  {c_q:16.2f}  {c_q / (n + 1):14.3f}  {c_n:20.2f}  {tab.nbytes / 1e6:9.2f}  {us:12.2f}")


if __name__ == "__main__":
    main()
