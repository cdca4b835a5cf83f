"""The Exudyn model's default Newton tolerance (relative 1e-8, fowtbench/exudyn_model/config.py)
is chosen by the solution error it leaves: its Newton error must be negligible next to the
time-discretisation error of generalised-alpha at the case's step.

Shipped operating case (aerodynamics, controller, drivetrain, flexible tower, HydroDyn-like
hydro with radiation memory, catenary mooring), 3 s at the case's dt = 0.0125 s. Newton
error: the default against a run converged to 1e-12; time-discretisation error: that run
against one at dt / 2 (same tolerance). Measured: the Newton error is 2e-7 to 2e-5 of the
discretisation error. The bound 1e-3 says "three orders below", the margin the tolerance
was chosen for; a default loosened to where it competes with the step (1e-4 and up) fails.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from fowtbench.case import load_case, with_sections
from fowtbench.exudyn_model import simulate as exudyn_simulate
from fowtbench.exudyn_model.config import ExudynSettings

from conftest import CASES

CHANNELS = ("PtfmSurge", "PtfmHeave", "PtfmPitch", "PtfmYaw", "RotSpeed", "GenPwr", "YawBrTDxp", "TwrBsMyt")


@pytest.mark.slow
def test_default_newton_error_is_negligible_next_to_the_step_error():
    case = load_case(CASES / "nrel5mw_oc4semi.toml")
    settings = case.section("exudyn") or ExudynSettings()
    assert settings.newton_relative_tolerance == 1e-8
    dt = case.simulation.dt
    tight = replace(settings, newton_relative_tolerance=1e-12, newton_absolute_tolerance=1e-12)
    default = exudyn_simulate(case, tmax=3.0, progress=False)
    ref = exudyn_simulate(with_sections(case, exudyn=tight), tmax=3.0, progress=False)
    half = exudyn_simulate(with_sections(case, exudyn=tight), tmax=3.0, dt=dt / 2, progress=False)
    for name in CHANNELS:
        newton = np.max(np.abs(default[name] - ref[name]))
        step = np.max(np.abs(ref[name] - half[name][::2]))
        assert step > 0.0
        assert newton < 1e-3 * step, (name, newton, step)
