"""The shipped case cases/offset_column_semi.toml does what its name promises: the rotor
thrust, acting on the turbine column 25 m to the side of the hull's centre, yaws the
platform by the static offset thrust x lever arm / mooring yaw stiffness, the stiffness
computed here independently by finite differences of the mooring load module; and the
small-angle formulation settles somewhere else than the exact one.

The runs use the case's own step (dt = 0.025 s, every DOF of the turbine) for 360 s: about
six yaw periods (58 s), the last two of which are averaged (about 12 s of CPU per run).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fowtbench import api
from fowtbench.frames import rot_z
from fowtbench.modules import PlatformMotion
from fowtbench.mooring.quasi_static import QuasiStaticMooring

from trim_checks import assert_trimmed_in_still_air

CASE = Path(__file__).parents[1] / "cases" / "offset_column_semi.toml"
TMAX = 360.0
WINDOW = 116.0  # two yaw periods (58.1 s about the hull centre, cases/derive_offset_column_semi.py)


@pytest.fixture(scope="module")
def case():
    return api.load(CASE)


@pytest.fixture(scope="module")
def runs(case):
    return {m: api.run(case, m, tmax=TMAX) for m in ("kane-exact", "kane-small")}


def window_mean(run, channel: str) -> float:
    m = run.time >= TMAX - WINDOW
    return float(np.mean(run[channel][m]))


def hull_centre(case) -> np.ndarray:
    """The hull centre in body coordinates: the centroid of the fairleads (one radial line
    per column, symmetric about the centre), at the SWL."""
    c = np.mean([ln.fairlead for ln in case.section("mooring").layout.lines], axis=0)
    return np.array([c[0], c[1], 0.0])


def mooring_yaw_stiffness(case, centre_earth: np.ndarray, h: float = 1e-4) -> float:
    """-dMz/dpsi [N m/rad] of the mooring about the hull centre, by central differences of
    the quasi-static mooring module: the hull turned by +-h about its centre, the centre
    held at ``centre_earth``, level, heading 0."""
    mod = QuasiStaticMooring(case.section("mooring").layout)
    c = hull_centre(case)

    def mz(a):
        R = rot_z(a)
        pos = centre_earth - R @ c
        mo = PlatformMotion(0.0, pos, R, np.zeros(3), np.zeros(3))
        w = mod.calc_output(mod.init(mo), mo).wrench
        return w[5] + np.cross(pos - centre_earth, w[:3])[2]  # moment moved to the centre

    return -(mz(h) - mz(-h)) / (2 * h)


def test_reference_point_is_on_the_turbine_column(case):
    """Offset-column geometry: the tower stands on the reference point's axis, the hull
    centre (and with it the centre of buoyancy and the whole system's CM) is off it."""
    c = hull_centre(case)
    lh = case.section("linear_hydro")
    assert np.hypot(c[0], c[1]) == pytest.approx(50.0 / math.sqrt(3.0), rel=1e-6)
    np.testing.assert_allclose(lh.cob[:2], c[:2], atol=1e-3)
    # level static trim: platform + turbine CM over the CoB
    tb = case.section("turbine")
    p = case.platform
    parts = [(p.mass, p.cm), (249718.0, np.array([0.0, 0.0, tb.TowerBsHt + 33.4])),
             (tb.NacMass, np.array([tb.NacCMxn, 0.0, tb.TowerHt + tb.NacCMzn])),
             (tb.rotor_mass, np.array([tb.OverHang * math.cos(tb.ShftTilt), 0.0, tb.TowerHt + 2.4]))]
    cm = sum(m * r for m, r in parts) / sum(m for m, _ in parts)
    np.testing.assert_allclose(cm[:2], lh.cob[:2], atol=0.01)


@pytest.mark.slow
def test_thrust_off_the_hull_centre_yaws_the_platform_by_thrust_times_lever_over_stiffness(case, runs):
    r = runs["kane-exact"]
    m = r.time >= TMAX - WINDOW
    yaw = np.radians(r["PtfmYaw"][m])
    c = hull_centre(case)
    # mean position of the hull centre (from the simulated reference-point motion)
    cx = r["PtfmSurge"][m] + np.cos(yaw) * c[0] - np.sin(yaw) * c[1]
    cy = r["PtfmSway"][m] + np.sin(yaw) * c[0] + np.cos(yaw) * c[1]
    centre = np.array([cx.mean(), cy.mean(), 0.0])
    K = mooring_yaw_stiffness(case, centre)
    thrust = window_mean(r, "RotThrust") * 1e3  # [N] along the shaft
    tilt = case.section("rotor").shaft_axis
    lever = c[1] - 0.0  # the shaft line runs along body x through y = 0 (the column axis)
    psi_pred = thrust * tilt[0] * lever / K
    psi = float(np.mean(yaw))
    # Tolerance 5 %: what the formula leaves out: the tilted shaft's torque reaction
    # (-Q sin 5 deg, -1.8 % of the thrust moment), the mooring's nonlinearity over 8 deg
    # of yaw (-2 %), the thrust line tilting with the 6 deg mean pitch (-1.5 %), the
    # remaining yaw oscillation in the two averaged periods (< 0.5 %). Measured: 1.3 %.
    assert psi > 0.05, "the thrust does not yaw the platform"
    assert psi == pytest.approx(psi_pred, rel=0.05), (math.degrees(psi), math.degrees(psi_pred), K)
    # the stiffness of the undisplaced layout would mispredict it by 8 %: the displaced
    # centre matters (the check is sensitive at that level)
    K0 = mooring_yaw_stiffness(case, c)
    assert abs(thrust * tilt[0] * lever / K0 / psi - 1.0) > 0.05


@pytest.mark.slow
def test_small_angle_formulation_ends_elsewhere(runs):
    """Same case, same start: the small-angle platform rotation ends with a different
    attitude (measured at 360 s: yaw 8.20 vs 7.98 deg, pitch 6.00 vs 5.82, roll 0.60 vs
    0.73), a second-order effect of the 8 deg yaw and 6 deg pitch."""
    ex, sm = runs["kane-exact"], runs["kane-small"]
    d_end = {ch: abs(sm[ch][-1] - ex[ch][-1]) for ch in ("PtfmRoll", "PtfmPitch", "PtfmYaw")}
    assert max(d_end.values()) > 0.1, d_end
    d_mean = {ch: abs(window_mean(sm, ch) - window_mean(ex, ch)) for ch in ("PtfmRoll", "PtfmPitch")}
    assert max(d_mean.values()) > 0.05, d_mean
    # both stay physical (the difference is not a blow-up)
    for r in (ex, sm):
        assert np.max(np.abs(r["PtfmPitch"])) < 10.0 and np.max(np.abs(r["PtfmYaw"])) < 20.0


def test_floats_level_at_its_design_draft_in_still_air():
    assert_trimmed_in_still_air(CASE)
