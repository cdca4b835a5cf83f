"""The shipped case cases/spm_weathervane.toml does what its name promises: the
turret-moored barge, starting at yaw 0 with the wind blowing toward 120 deg, weathervanes
through more than 90 deg and swings about a heading near the wind direction; the turret
carries no yaw moment; the small-angle formulation ends somewhere else.

Step: the case runs at dt = 0.025 s; the tests use dt = 0.05 s (ABM4; the shortest natural
period of the case is 9.3 s, and over 1,200 s the platform yaw of the two steps agrees to
0.008 deg, measured), so that the 1,100 s weathervaning run costs about 25 s of CPU.
"""
from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fowtbench import api
from fowtbench.frames import rot_z, rot_zyx
from fowtbench.kane.simulate import build_model
from fowtbench.modules import PlatformMotion
from fowtbench.mooring.quasi_static import QuasiStaticMooring

from trim_checks import assert_trimmed_in_still_air

CASE = Path(__file__).parents[1] / "cases" / "spm_weathervane.toml"
DT = 0.05
TMAX = 1100.0  # first overshoot at ~580 s, first return swing at ~1040 s
WIND_DIRECTION = 120.0


@pytest.fixture(scope="module")
def case():
    return api.load(CASE)


@pytest.fixture(scope="module")
def exact(case):
    return api.run(case, "kane-exact", tmax=TMAX, dt=DT)


def static_equilibrium(case, yaw0_deg: float = WIND_DIRECTION) -> np.ndarray:
    """Static equilibrium pose q = (surge, sway, heave, roll, pitch, yaw) [m, rad] of the
    exact model at rest: Newton's method on the generalised active forces of gravity and
    every load module (module states as at start: above rated the generator torque is the
    constant region-3 torque), Jacobian by central differences. Independent of the time
    integration; converges to 1e-13 in 4 iterations."""
    model = build_model(case, "exact")

    def forces(q):
        x = np.concatenate([q, np.zeros(6)])
        return model.mass_and_forcing(0.0, x, model.init_states(0.0, x))[1]

    q = np.zeros(6)
    q[5] = math.radians(yaw0_deg)
    h = np.array([1e-3, 1e-3, 1e-3, 1e-5, 1e-5, 1e-5])
    for _ in range(10):
        J = np.column_stack([(forces(q + h[j] * e) - forces(q - h[j] * e)) / (2 * h[j]) for j, e in enumerate(np.eye(6))])
        dq = np.linalg.solve(J, -forces(q))
        q = q + dq
        if np.max(np.abs(dq)) < 1e-10:
            return q
    raise AssertionError("static equilibrium did not converge")


@pytest.mark.slow
def test_platform_weathervanes_beyond_90_deg_and_swings_about_the_wind_direction(case, exact):
    """Static equilibrium 115.74 deg (surge -2.01 m, sway 4.33 m at the turret, roll 0.22
    deg); a 4,000 s run (not part of the suite) settles there: mean yaw after 2,000 s
    116.03 deg, extremes 141.2, 101.4, 125.4, 109.1, 120.9, 112.0, 118.8, 113.5 deg."""
    t, yaw = exact.time, exact["PtfmYaw"]
    psi_eq = math.degrees(static_equilibrium(case)[5])
    # The equilibrium is near the wind direction: tower and nacelle drag (stiffness 3.1
    # MN m/rad) align the hull; the tilted shaft's torque reaction (-Q sin 5 deg =
    # -0.37 MN m), less the thrust's moment on the hull rolled 0.22 deg by that torque
    # (hub 0.34 m to the side of the turret axis: +0.13 MN m), leaves about 4.3 deg.
    assert WIND_DIRECTION - 6.0 < psi_eq < WIND_DIRECTION - 2.0, psi_eq
    # through more than 90 deg, within the first weathervane half-swing
    t90 = t[np.argmax(yaw > 90.0)]
    assert yaw.max() > 90.0 and t90 < 450.0, (yaw.max(), t90)
    # first overshoot past the equilibrium, then a return swing: the fishtailing
    # oscillation is centred on the equilibrium and decays. The damping is at least the
    # case's linear 5 % of critical (plus the quadratic hull cross-flow drag), so each
    # half-swing about the equilibrium is at most exp(-pi 0.05 / sqrt(1 - 0.05^2)) =
    # 0.855 of the one before (measured: 0.22, then 0.57; an undamped swing: 1).
    ratio = math.exp(-math.pi * 0.05 / math.sqrt(1 - 0.05**2))
    ip = int(np.argmax(yaw))
    after = yaw[ip:]
    it = int(after.argmin())
    assert t[ip] < TMAX - 300.0 and it > 0 and after[-1] > after[it], "no return swing inside the run"
    peak, trough = yaw[ip] - psi_eq, psi_eq - after[it]
    assert peak > 0.0 and trough > 0.0, (yaw[ip], after[it], psi_eq)
    assert peak < ratio * psi_eq and trough < ratio * peak, (psi_eq, peak, trough)
    assert np.all(np.abs(after - psi_eq) <= peak + 1e-9)
    # the hull stays on station: the turret drifts less than 25 m
    assert np.max(np.hypot(exact["PtfmSurge"], exact["PtfmSway"])) < 25.0


def test_turret_bearing_carries_no_yaw_moment(case):
    """About the turret axis the mooring's yaw moment vanishes at any heading and turret
    offset (free bearing), while the line forces do not depend on the hull's heading (the
    turret keeps the layout heading). The same lines fixed to the hull (no bearing) give a
    yaw stiffness, so the check can fail."""
    sec = case.section("mooring")
    free = QuasiStaticMooring(sec.layout)
    fixed = QuasiStaticMooring(replace(sec.layout, turret=replace(sec.layout.turret, bearing=False)))

    def wrench(mod, yaw_deg, offset=(0.0, 0.0, 0.0), roll_deg=0.0):
        R = rot_zyx(math.radians(roll_deg), 0.0, math.radians(yaw_deg))
        mo = PlatformMotion(0.0, np.asarray(offset, float), R, np.zeros(3), np.zeros(3))
        return mod.calc_output(mod.init(mo), mo).wrench

    for off in ((0.0, 0.0, 0.0), (6.0, -4.0, 0.5)):
        ref = wrench(free, 0.0, off)
        scale = np.linalg.norm(ref[:3]) * 10.0  # line force x turret depth [N m]
        for yaw in (-150.0, -30.0, 45.0, 120.0, 200.0):
            w = wrench(free, yaw, off)
            assert abs(w[5]) < 1e-9 * scale, (off, yaw, w[5])
            np.testing.assert_allclose(w[:3], ref[:3], rtol=1e-9, atol=1e-6)
        # with the hull heeled the moment about the tilted turret axis vanishes
        R = rot_zyx(math.radians(3.0), 0.0, math.radians(70.0))
        w = wrench(free, 70.0, off, roll_deg=3.0)
        assert abs(w[3:] @ R[:, 2]) < 1e-9 * scale
    h = 1e-3
    k_fixed = -(wrench(fixed, math.degrees(h))[5] - wrench(fixed, -math.degrees(h))[5]) / (2 * h)
    k_free = -(wrench(free, math.degrees(h))[5] - wrench(free, -math.degrees(h))[5]) / (2 * h)
    assert k_fixed > 1e6 and abs(k_free) < 1e-9 * k_fixed, (k_fixed, k_free)


@pytest.mark.slow
def test_small_angle_formulation_ends_elsewhere(case, exact):
    """Same case, same start, the ElastoDyn small-angle platform rotation: it agrees while
    the yaw is small and departs once the hull has turned some 20 deg: it heels and then
    goes unstable in roll (measured: roll 8.1 deg at 120 s, 16 deg at 130 s, 57 deg at
    140 s, independent of the step from 0.05 to 0.0125 s; the hull leaves the mooring's
    reach at 153 s). Cause: the orthonormalised small-angle matrix turns the body by
    atan(psi) for a yaw DOF psi, while the yaw-frame hydrostatics turn the buoyancy's
    lever arm (x_b = 31.6 m from the turret) by psi; weight and buoyancy then leave the
    unbalanced heeling moment B x_b (sin psi - sin atan psi)."""
    from fowtbench.frames import small_angle_dcm

    T = 120.0
    small = api.run(case, "kane-small", tmax=T, dt=DT)

    def at(run, ch, tt):
        return float(np.interp(tt, run.time, run[ch]))

    # early, at yaw below 1 deg, the formulations agree
    assert abs(at(exact, "PtfmYaw", 20.0)) < 1.0
    assert abs(at(small, "PtfmYaw", 20.0) - at(exact, "PtfmYaw", 20.0)) < 0.01
    # at the end of the small run they differ measurably (measured: roll 8.1 vs 0.2 deg, yaw 21.1 vs 20.4 deg)
    d_roll = abs(at(small, "PtfmRoll", T) - at(exact, "PtfmRoll", T))
    d_yaw = abs(at(small, "PtfmYaw", T) - at(exact, "PtfmYaw", T))
    assert at(exact, "PtfmYaw", T) > 15.0
    assert d_roll > 2.0 and d_yaw > 0.3, (d_roll, d_yaw)
    # the heel is the one the heading mismatch explains: quasi-static estimate (7.1 deg at
    # the small run's 21.1 deg yaw) against the restoring with gravity; sign and size to a
    # factor 2 (the roll grows on the time scale of its own 17 s period: not quasi-static)
    psi = math.radians(at(small, "PtfmYaw", T))
    R = small_angle_dcm(0.0, 0.0, psi)
    heading = math.atan2(R[1, 0], R[0, 0])
    lh, p = case.section("linear_hydro"), case.platform
    B = lh.rho * lh.g * lh.displaced_volume
    c44 = lh.stiffness[3, 3] - p.mass * case.environment.g * p.cm[2]
    roll_est = math.degrees(B * lh.cob[0] * (math.sin(psi) - math.sin(heading)) / c44)
    roll = at(small, "PtfmRoll", T)
    assert 0.5 * roll_est < roll < 2.0 * roll_est, (roll, roll_est)


def test_floats_level_at_its_design_draft_in_still_air():
    assert_trimmed_in_still_air(CASE)
