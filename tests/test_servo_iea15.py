"""ROSCO (DISCON) running the IEA-15 on VolturnUS-S imported from the shared v5 deck, with the
table rotor (ROSCO's Cp_Ct_Cq.IEA15MW.txt; fowtbench.studies.discon_iea15), against OpenFAST
v5.0.0 with the same ROSCO library and against the steady-state tool (fowtbench.servo.schedule).
The element BEM (AeroDyn) is not used here: every comparison is the table rotor's."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fowtbench.case import load_case
from fowtbench.kane.simulate import simulate
from fowtbench.studies.discon_iea15 import make_case, nrmse, openfast_reference, reference_wave_phase

TURBINE_CASE = Path(__file__).resolve().parents[1] / "cases" / "nrel5mw_oc4semi_turbine.toml"


def test_baseline_controller_section_is_the_rotor_controller():
    """``[controller] type = "baseline"`` runs the same controller as ``[rotor.controller]``
    (the case's: preset oc3hywind), and it is the one used (another preset changes the run)."""
    case = load_case(TURBINE_CASE)
    same = load_case(TURBINE_CASE, ['controller.type="baseline"', 'controller.preset="oc3hywind"'])
    other = load_case(TURBINE_CASE, ['controller.type="baseline"', 'controller.preset="onshore"'])
    a, b, c_ = (simulate(c, "exact", tmax=1.0, progress=False) for c in (case, same, other))
    for c in ("GenTq", "BldPitch1", "PtfmPitch", "RotSpeed"):
        np.testing.assert_array_equal(a[c], b[c])
    assert np.max(np.abs(np.asarray(a["GenTq"]) - np.asarray(c_["GenTq"]))) > 0.1  # kN m: constant power vs torque


@pytest.mark.slow
def test_regular_waves_10_mps_means_against_openfast_v5(tmp_path):
    """10 m/s, H = 2 m, T = 10 s (OpenFAST's seeded wave phase): the means over 200-400 s of
    the channels the table rotor determines (surge, heave, platform pitch; rotor speed,
    power) within 2 % of OpenFAST v5.0.0 with ROSCO (measured 0.1-1.1 % at 36ae466). The blade pitch
    (0.89 deg mean) is ROSCO's minimum pitch PS_BldPitchMin at its estimated wind, which
    changes by 2.5 deg per m/s at 9.5-10.5 m/s: its mean is held to what 2 % of the wind gives
    through that slope, 0.49 deg (measured +0.010 deg at 36ae466, +0.021 deg = 2.4 % of the mean
    on the main of 03:07 UTC, with its changed mass model)."""
    from fowtbench.servo.schedule import discon_values
    from fowtbench.studies.discon_iea15 import discon_infile

    p = make_case(tmp_path, "w10_regwave", 10.0, waves=(2.0, 10.0), wave_phase=reference_wave_phase(), tmax=400.0)
    ts = simulate(load_case(p), "exact", progress=False)
    ref = openfast_reference()
    t = np.asarray(ts["Time"])
    for c in ("PtfmSurge", "PtfmHeave", "PtfmPitch", "RotSpeed", "GenPwr"):
        d = nrmse(ref["Time"], ref[c], t, np.asarray(ts[c]), 200.0, 400.0)
        assert abs(d["mean"] - d["mean_ref"]) <= 0.02 * abs(d["mean_ref"]), (c, d)
    v = discon_values(discon_infile(p.read_text(), p))
    U = 10.0
    slope = np.degrees(np.interp(U + 0.5, v["PS_WindSpeeds"], v["PS_BldPitchMin"])
                       - np.interp(U - 0.5, v["PS_WindSpeeds"], v["PS_BldPitchMin"]))  # deg per m/s
    d = nrmse(ref["Time"], ref["BldPitch1"], t, np.asarray(ts["BldPitch1"]), 200.0, 400.0)
    assert abs(d["mean"] - d["mean_ref"]) <= slope * 0.02 * U, (d, slope)


@pytest.mark.slow
def test_wind_step_closed_loop_returns_to_rated_with_floating_feedback(tmp_path):
    """A step 12 -> 16 m/s at 60 s above rated (the platform still settling from rest): ROSCO
    (floating feedback Fl_Mode = 2 in the deck's DISCON.IN) pitches at no more than its
    PC_MaxRat, the overspeed (measured 8.96 rpm, +18.6 %) decays, and the rotor returns to its
    rated 7.56 rpm (PC_RefSpd 0.79168 rad/s) with the power at 15 MW: a stable closed loop."""
    from fowtbench.servo.schedule import discon_values
    from fowtbench.studies.discon_iea15 import discon_infile

    p = make_case(tmp_path, "step", 12.0, tmax=240.0, start="steady", step=(60.0, 16.0))
    ts = simulate(load_case(p), "exact", progress=False)
    v = discon_values(discon_infile(p.read_text(), p))
    t, w = np.asarray(ts["Time"]), np.asarray(ts["RotSpeed"])
    rated = float(v["PC_RefSpd"][0]) * 30.0 / math.pi
    pitch = np.asarray(ts["BldPitch1"])
    rate = np.diff(np.radians(pitch)) / np.diff(t)
    assert np.max(np.abs(rate)) <= float(v["PC_MaxRat"][0]) * 1.001
    err = np.abs(w - rated)
    late = t > 200.0
    assert np.max(err[late]) < 0.25 * np.max(err[(t > 60.0) & (t < 100.0)])  # the excursion decays
    assert np.mean(w[late]) == pytest.approx(rated, rel=0.01)
    assert np.mean(np.asarray(ts["GenPwr"])[late]) == pytest.approx(15000.0, rel=0.02)
    assert np.mean(pitch[late]) > np.mean(pitch[(t > 40.0) & (t < 60.0)]) + 2.0  # pitched to feather
