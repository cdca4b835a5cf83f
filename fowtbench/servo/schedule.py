"""Steady operating point of a rotor under ROSCO's control law: the steady-state tool the
DISCON simulations are checked against.

ROSCO's steady state (Abbas et al. 2022, "A reference open-source controller for fixed and
floating offshore wind turbines", Wind Energ. Sci. 7, 53-73, sec. 2: TSR tracking below rated,
constant torque above rated, minimum-pitch saturation ("peak shaving", sec. 2.4)) with the
parameters of its ``DISCON.IN``:

* below rated: generator speed ``omega = clip(N TSR_opt U / R, VS_MinOMSpd, VS_RefSpd)``
  (VS_TSRopt, the generator-speed limits; N = WE_GearboxRatio), blade pitch at its minimum
  ``max(PC_FinePit, PS_BldPitchMin(U))``; the torque in equilibrium with the rotor,
  ``T_g = Q_aero / N`` with ``Q_aero = 1/2 rho pi R^3 Cq(lambda, theta) U^2``;
* above rated (when that torque would exceed VS_RtTq): ``omega = PC_RefSpd``, ``T_g = VS_RtTq``
  (VS_ConstPower = 0) and the pitch that balances it, ``Q_aero(lambda_rated, theta) = N VS_RtTq``
  (bisection on the table, theta >= the minimum pitch);
* electrical power ``T_g omega VS_GenEff``.

``U`` is the wind speed the rotor sees along its shaft (the table rotor's inflow, channel
RtVAvgxh), which ROSCO's wind-speed estimator recovers from the same Cp table.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..aero.tables import PerformanceTable


@dataclass(frozen=True)
class RoscoSchedule:
    """The DISCON.IN parameters of the steady schedule (SI: rad/s on the HSS, rad, N m, W)."""

    tsr_opt: float
    gen_speed_min: float
    gen_speed_rated: float
    rated_torque: float
    rated_power: float
    gen_efficiency: float
    fine_pitch: float
    ps_wind: np.ndarray
    ps_pitch: np.ndarray
    gearbox_ratio: float = 1.0
    radius: float = 0.0
    rho: float = 1.225

    def min_pitch(self, U: float) -> float:
        if len(self.ps_wind) == 0:
            return self.fine_pitch
        return max(self.fine_pitch, float(np.interp(U, self.ps_wind, self.ps_pitch)))


def discon_values(path: str | Path) -> dict[str, np.ndarray]:
    """Every ``value(s)  ! Key`` line of a DISCON.IN as arrays (numbers only)."""
    out: dict[str, np.ndarray] = {}
    for line in Path(path).read_text(errors="replace").splitlines():
        m = re.match(r"^\s*([^!]+?)\s*!\s*(\w+)", line)
        if not m:
            continue
        try:
            out[m.group(2)] = np.array([float(v) for v in m.group(1).split()])
        except ValueError:
            continue
    return out


def read_schedule(path: str | Path) -> RoscoSchedule:
    v = discon_values(path)
    one = lambda k: float(v[k][0])  # noqa: E731
    ps_on = one("PS_Mode") > 0 if "PS_Mode" in v else False
    return RoscoSchedule(
        tsr_opt=one("VS_TSRopt"), gen_speed_min=one("VS_MinOMSpd"), gen_speed_rated=one("PC_RefSpd"),
        rated_torque=one("VS_RtTq"), rated_power=one("VS_RtPwr"), gen_efficiency=one("VS_GenEff") / 100.0,
        fine_pitch=one("PC_FinePit"), ps_wind=v["PS_WindSpeeds"] if ps_on else np.zeros(0),
        ps_pitch=v["PS_BldPitchMin"] if ps_on else np.zeros(0), gearbox_ratio=one("WE_GearboxRatio"),
        radius=one("WE_BladeRadius"), rho=one("WE_RhoAir"))


def aero_torque(table: PerformanceTable, s: RoscoSchedule, U: float, rotor_speed: float, pitch: float) -> float:
    """Q = 1/2 rho pi R^3 Cq(lambda, pitch) U^2 [N m]."""
    cq = table.coefficients(rotor_speed * s.radius / U, pitch)[2]
    return 0.5 * s.rho * math.pi * s.radius ** 3 * cq * U * U


def steady_point(table: PerformanceTable, s: RoscoSchedule, U: float) -> dict[str, float]:
    """The steady operating point at inflow ``U`` [m/s] (module docstring): rotor speed
    [rad/s], pitch [rad], generator torque [N m], electrical power [W], thrust [N], region."""
    N = s.gearbox_ratio
    wg = min(max(N * s.tsr_opt * U / s.radius, s.gen_speed_min), s.gen_speed_rated)
    pmin = s.min_pitch(U)
    om = wg / N
    Q = aero_torque(table, s, U, om, pmin)
    pitch, region = pmin, "below rated"
    if Q / N > s.rated_torque:
        wg, om = s.gen_speed_rated, s.gen_speed_rated / N
        target = N * s.rated_torque
        lo, hi = pmin, float(table.pitch[-1])
        for _ in range(80):  # Q decreases with pitch above rated
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if aero_torque(table, s, U, om, mid) > target else (lo, mid)
        pitch, Q, region = 0.5 * (lo + hi), target, "above rated"
    ct = table.coefficients(om * s.radius / U, pitch)[1]
    tg = Q / N
    return {"RotSpeed": om, "BldPitch": pitch, "GenTq": tg, "GenPwr": tg * wg * s.gen_efficiency,
            "RotThrust": 0.5 * s.rho * math.pi * s.radius ** 2 * ct * U * U, "region": region}
