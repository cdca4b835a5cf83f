"""Aero benchmarks: cost of the rotor functions and the realtime ratio of the rotor module, plus the
NREL 5-MW steady operating curve against Jonkman et al. (2009) Table 7-1.

    python verification/benchmarks/aero_rotor.py [--tmax 600]

Prints: microseconds per ``rotor_loads`` call, per module ``calc_output`` / ``update_states``,
the realtime ratio of a fixed-platform rotor simulation at dt = 0.0125 s (module alone), the time
to regenerate the BEM table, and the steady rotor speed / pitch / thrust / power from 5 to 25 m/s.
"""
from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from fowtbench.aero.blade_element import load_blade, rotor_performance
from fowtbench.aero.controller import BaselineControllerParams
from fowtbench.aero.module import RotorModule
from fowtbench.aero.rotor import NREL5MW_DRIVETRAIN, nrel5mw_rotor, rotor_loads, shaft_axis_body
from fowtbench.environment.wind import SteadyWind
from fowtbench.modules import PlatformMotion

RPM = 2 * math.pi / 60
HUB = np.array([-5.0191, 0.0, 90.0])
#: Jonkman 2009, Table 7-1: region-3 pitch [deg] at 12.1 rpm
PUB_PITCH = {12: 3.83, 13: 6.60, 14: 8.70, 15: 10.45, 16: 12.06, 17: 13.54, 18: 14.92, 19: 16.23, 20: 17.47,
             21: 18.70, 22: 19.94, 23: 21.18, 24: 22.35, 25: 23.47}


def still(t: float) -> PlatformMotion:
    return PlatformMotion(t, np.zeros(3), np.eye(3), np.zeros(3), np.zeros(3))


def module(U: float, om_rpm: float, pitch_deg: float) -> RotorModule:
    return RotorModule(nrel5mw_rotor(), NREL5MW_DRIVETRAIN, BaselineControllerParams(), SteadyWind(U, 90.0, 0.14),
                       HUB, shaft_axis_body(math.radians(5.0)), om_rpm * RPM, math.radians(pitch_deg))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tmax", type=float, default=600.0)
    args = ap.parse_args()
    rot = nrel5mw_rotor()
    n = 20000
    t0 = time.perf_counter()
    for i in range(n):
        rotor_loads(rot, np.array([11.0, 0.3, 0.1]), np.array([0.2, 0.0, 0.0]), np.array([0.996, 0.0, -0.087]),
                    1.2, 0.01)
    print(f"rotor_loads: {1e6 * (time.perf_counter() - t0) / n:.1f} us/call")

    m = module(14.0, 12.1, 8.7)
    s = m.init(still(0.0))
    t0 = time.perf_counter()
    for i in range(n):
        m.calc_output(s, still(0.0))
    print(f"RotorModule.calc_output: {1e6 * (time.perf_counter() - t0) / n:.1f} us/call")
    dt = 0.0125
    steps = int(args.tmax / dt)
    t0 = time.perf_counter()
    for k in tqdm(range(1, steps + 1), desc="rotor module", leave=False):
        s = m.update_states(s, still(k * dt))
    wall = time.perf_counter() - t0
    print(f"RotorModule.update_states: {1e6 * wall / steps:.1f} us/step; fixed-platform run of {args.tmax:.0f} s "
          f"at dt = {dt} s: realtime ratio {args.tmax / wall:.0f}x")

    blade = load_blade(Path(__file__).resolve().parents[2] / "cases/rotors/nrel5mw/blade.toml")
    t0 = time.perf_counter()
    for _ in range(50):
        rotor_performance(blade, 7.55, 0.0)
    print(f"BEM rotor solve: {1e3 * (time.perf_counter() - t0) / 50:.2f} ms per (TSR, pitch) point")

    print("\nsteady operating curve (shear 0.14, tilt 5 deg), 300 s runs from published initial points")
    print(" U[m/s]  RotSpeed[rpm]  BldPitch[deg] (Jonkman T7-1)  RotThrust[kN]  GenPwr[kW]")
    for U in range(5, 26):
        om0 = min(12.1, 7.55 * U / 63 / RPM)
        p0 = PUB_PITCH.get(U, 0.0)
        mm = module(float(U), om0, p0)
        st = mm.init(still(0.0))
        for k in range(1, int(300 / 0.05) + 1):
            st = mm.update_states(st, still(k * 0.05))
        ch = mm.calc_output(st, still(300.0)).channels
        pub = f"({PUB_PITCH[U]:6.2f})" if U in PUB_PITCH else "        "
        print(f" {U:5d}  {ch['RotSpeed']:12.3f}  {ch['BldPitch1']:12.2f} {pub}      {ch['RotThrust']:10.1f}  "
              f"{ch['GenPwr']:10.1f}")


if __name__ == "__main__":
    main()
