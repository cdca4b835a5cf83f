"""Hydrodynamics benchmarks: cost per time step of each part of the HydroDyn-like module
and how its precompute time and memory grow with the wave grid and NExctnHdg.

    python verification/benchmarks/hydro_cost.py [--quick]

Prints (VolturnUS-S WAMIT data, JONSWAP Hs 6 m, Tp 11 s, WvHiCOff 2.4 rad/s):
* microseconds per call of: excitation interpolation (t, x, y, gamma-bar), Newman drift
  interpolation, hydrostatics, Morison drag (per strip count), convolution and
  state-space radiation (output and state update), the whole facade's calc_output and
  update_states; and the realtime ratio of the module alone at dt = 0.0125 s with four
  calc_output calls per step (an RK4 integrator);
* the convolution's update cost against the memory window RdtnTMax and against the
  elapsed simulated time (the window keeps a run linear in time: the history has
  RdtnTMax / dt + 1 samples whatever the run length);
* precompute time and table memory against grid size and NExctnHdg, and the formula
  bytes = 8 * 6 * (WaveTMax / WaveDT) * (NExctnHdg + 1) * (2 NX - 1) * (2 NY - 1).
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from fowtbench.environment.waves import WaveGrid, irregular_wave, jonswap
from fowtbench.frames import rot_zyx
from fowtbench.hydro.excitation import first_order_table, heading_grid, newman_table
from fowtbench.hydro.hydrodyn import HydroDyn
from fowtbench.hydro.linear import hydrostatic_wrench
from fowtbench.hydro.morison import Member, MorisonDrag
from fowtbench.hydro.radiation import RadiationConvolution, RadiationStateSpace, fit_state_space
from fowtbench.hydro.wamit import read_wamit_set
from fowtbench.modules import PlatformMotion

ROOT = Path(__file__).resolve().parents[2]
DATA = (ROOT / ".." / "shared" / "data" / "iea15-volturnus-s" / "HydroData" / "IEA-15-240-RWT-UMaineSemi").resolve()
RHO, G = 1025.0, 9.80665


def motion(t: float) -> PlatformMotion:
    s, w = np.sin(2 * np.pi * t / 120.0), np.sin(2 * np.pi * t / 10.0)
    return PlatformMotion(t, np.array([5 * s + w, 2 * s, 0.3 * w]), rot_zyx(0.02 * w, 0.03 * w, np.radians(20) * s),
                          np.array([0.3 * w, 0.1, 0.2 * w]), np.array([0.01, 0.02 * w, 0.005]))


def per_call(fn, n: int) -> float:
    fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return 1e6 * (time.perf_counter() - t0) / n


def sea(tmax: float, grid: WaveGrid | None = None):
    return irregular_wave(lambda w: jonswap(w, 6.0, 11.0), np.radians(20.0), seed=1, omega_max=2.4, tmax=tmax, dt=0.25,
                          grid=grid)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="smaller scans")
    args = ap.parse_args()
    ws = read_wamit_set(DATA, RHO, G, 1.0, drift=12)
    ds = ws.radiation
    w, B, A, Ainf = ds["omega"].values, ds["damping"].values, ds["added_mass"].values, ds["added_mass_inf"].values
    dt = 0.0125

    print("== cost per call (microseconds) ==")
    waves = sea(3600.0, WaveGrid(np.linspace(-20, 20, 3), np.linspace(-20, 20, 3)))
    exc = first_order_table(waves, ws.excitation, heading_grid(36))
    print(f"excitation interpolation (t, x, y, gamma; 3x3 grid, 37 headings): {per_call(lambda: exc(1234.5, 0.3, 3.0, -4.0), 5000):7.1f}")
    drift = newman_table(sea(3600.0), ws.drift, np.array([np.radians(20.0)]))  # .12d: 0 deg only
    print(f"Newman drift interpolation (t, one heading):                     {per_call(lambda: drift(1234.5, np.radians(20.0)), 5000):7.1f}")
    C, F0 = ws.hydrostatics.values, np.array([0, 0, RHO * G * 20206.0, 0, 0, 0])
    print(f"hydrostatics (Wang & Jonkman 2025, slide 16, yaw frame):                            "
          f"{per_call(lambda: hydrostatic_wrench(C, F0, np.array([1.0, 2.0, 0.3]), (0.02, 0.03, 0.5)), 5000):7.1f}")
    m = motion(100.0)
    for L in (20, 100, 400):
        members = [Member(np.array([50 * np.cos(a), 50 * np.sin(a), -20.0]), np.array([50 * np.cos(a), 50 * np.sin(a), 0.0]),
                          12.0, 0.8) for a in np.radians([0, 120, 240])]
        drag = MorisonDrag.build(members, RHO, strip_length=60.0 / L)
        print(f"Morison drag, {len(drag.k):4d} strips, {len(waves.omega)} wave components:          "
              f"{per_call(lambda: drag.wrench(m, waves), 50):9.1f}")
        fast = drag.undisplaced(waves)
        print(f"  ... with WaveDisp = 0 (precomputed at undisplaced strips):        {per_call(lambda: fast.wrench(m, waves), 500):9.1f}")
    conv = RadiationConvolution.from_damping(w, B, dt, 60.0)
    st = conv.init()
    v = np.array([0.3, 0.1, 0.2, 0.01, 0.02, 0.005])
    print(f"convolution output (RdtnTMax 60 s, dt {dt} s, {conv.M + 1} samples):   {per_call(lambda: conv.force(st, v, 0.5), 5000):7.1f}")
    print(f"convolution update_states:                                       {per_call(lambda: conv.update(st, v), 2000):7.1f}")
    t0 = time.perf_counter()
    fit = fit_state_space(w, A, B, Ainf)
    tfit = time.perf_counter() - t0
    ss = RadiationStateSpace.discretise(fit, dt)
    sst = ss.init()
    print(f"state-space output ({fit.n_states} states, fitted in {tfit:.2f} s):            {per_call(lambda: ss.force(sst, v, 0.5), 5000):7.1f}")
    print(f"state-space update_states:                                       {per_call(lambda: ss.update(sst, v), 5000):7.1f}")

    for members, label in (((), "no members"), ((Member(np.array([0, 0, -20.0]), np.array([0, 0, 0.0]), 10.0, 0.8),), "20 strips")):
        if members and args.quick:
            continue
        hd = HydroDyn(waves, exc, drift, conv, Ainf, C, F0, yaw_mode=1, yaw_cutoff=0.01,
                      morison=MorisonDrag.build(members, RHO) if members else None)
        s = hd.init(motion(0.0))
        print(f"facade calc_output ({label}):                                 {per_call(lambda: hd.calc_output(s, m), 500):7.1f}")
        n = int(60.0 / dt)
        t0 = time.perf_counter()
        for k in tqdm(range(1, n + 1), desc=f"facade, 60 s, 4 outputs/step ({label})", leave=False):
            mk = motion(k * dt)
            for _ in range(4):
                hd.calc_output(s, mk)
            s = hd.update_states(s, mk)
        wall = time.perf_counter() - t0
        print(f"  -> realtime ratio of the module alone (dt {dt} s, RK4-like): {60.0 / wall:6.1f}x "
              f"({1e6 * wall / n:.0f} us per step)")

    print("\n== convolution: cost vs memory window and vs elapsed time ==")
    for tm in (20.0, 60.0, 120.0):
        cv = RadiationConvolution.from_damping(w, B, dt, tm)
        s0 = cv.init()
        print(f"RdtnTMax {tm:5.0f} s ({cv.M + 1:5d} samples): update {per_call(lambda: cv.update(s0, v), 1000):7.1f} us")
    s0 = conv.init()
    marks = {}
    t0 = time.perf_counter()
    nmax = 20000 if not args.quick else 5000
    for k in tqdm(range(1, nmax + 1), desc="convolution steps", leave=False):
        s0 = conv.update(s0, v * np.sin(0.6 * k * dt))
        if k in (1000, nmax):
            marks[k] = per_call(lambda: conv.update(s0, v), 500)
    print(f"update cost after 1000 steps: {marks[1000]:.1f} us; after {nmax} steps ({nmax * dt:.0f} s): "
          f"{marks[nmax]:.1f} us; history {s0.hist.shape[0]} samples at both (bounded by the window), so a "
          f"3-hour run costs (3 h / dt) updates of fixed size: linear in time")

    print("\n== precompute time and memory (WaveTMax 1200 s, WaveDT 0.25 s) ==")
    grids = [1, 2, 3] if args.quick else [1, 2, 3, 5]
    hdgs = [1, 12, 36] if args.quick else [1, 12, 36, 72]
    print(" grid   NExctnHdg  table MB   precompute s")
    for nx in grids:
        g = WaveGrid(np.linspace(-40, 40, 2 * nx - 1), np.linspace(-40, 40, 2 * nx - 1))
        wv = sea(1200.0, g)
        for nh in hdgs:
            est = 8 * 6 * wv.nt * (nh + 1 if nh > 1 else 1) * (2 * nx - 1) ** 2
            if est > 5e8:  # keep the benchmark's memory bounded: print the formula's value
                print(f" {2 * nx - 1:2d}x{2 * nx - 1:<2d}  {nh:5d}      {est / 1e6:8.1f}   (not built)")
                continue
            hh = heading_grid(nh) if nh > 1 else np.array([0.0])
            t0 = time.perf_counter()
            tab = first_order_table(wv, ws.excitation, hh)
            el = time.perf_counter() - t0
            print(f" {2 * nx - 1:2d}x{2 * nx - 1:<2d}  {nh:5d}      {tab.nbytes / 1e6:8.1f}   {el:8.2f}")
            del tab
    nt = int(3 * 3600 / 0.25)
    for nx, nh in ((1, 36), (3, 36), (5, 72)):
        b = 8 * 6 * nt * (nh + 1) * (2 * nx - 1) ** 2
        print(f"3-hour series (WaveTMax 10800 s, WaveDT 0.25 s), {2 * nx - 1}x{2 * nx - 1} grid, NExctnHdg {nh}: "
              f"{b / 1e9:.2f} GB")


if __name__ == "__main__":
    main()
