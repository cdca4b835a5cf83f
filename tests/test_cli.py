"""The command line: `fowtbench run` end to end, and clean errors."""
import subprocess
import sys
from pathlib import Path

import pytest

from fowtbench.results import read

CASE = Path(__file__).parents[1] / "cases" / "benchmarks/oc4semi_rigid.toml"


def fowtbench(*args):
    return subprocess.run([sys.executable, "-m", "fowtbench.cli", *args], capture_output=True, text=True)


@pytest.mark.slow
def test_run_writes_csv_out_and_plot(tmp_path):
    r = fowtbench("run", str(CASE), "--model", "kane-small", "--tmax", "2", "--set", "initial.yaw=45.0",
                  "--out", str(tmp_path), "--quiet")
    assert r.returncode == 0, r.stderr
    for ext in ("csv", "out", "png"):
        assert (tmp_path / f"oc4semi_rigid.kane-small.{ext}").exists()
    ts = read(tmp_path / "oc4semi_rigid.kane-small.csv")
    assert ts["PtfmYaw"][0] == 45.0 and ts.time[-1] == 2.0


@pytest.mark.slow
def test_bad_override_exits_nonzero_with_message(tmp_path):
    r = fowtbench("run", str(CASE), "--set", "platform.mass=-5", "--out", str(tmp_path), "--quiet")
    assert r.returncode == 1
    assert "[platform.mass] must be positive" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.slow
def test_run_step_option_rebuilds_the_load_modules_for_that_step():
    """HydroDyn's RdtnDT defaults to the case's step; a run at another step (``--dt``,
    ``api.run(dt=...)``) must build the radiation memory for the step it runs at, exactly as
    if the case file said so (it used to stop with an RdtnDT error)."""
    import numpy as np

    from fowtbench import api

    path = Path(__file__).parents[1] / "cases" / "nrel5mw_oc4semi_free_decay.toml"
    a = api.run(api.load(path, {"initial.heave": 0.5}), "kane-exact", tmax=1.0, dt=0.025)
    b = api.run(api.load(path, {"initial.heave": 0.5, "simulation.dt": 0.025}), "kane-exact", tmax=1.0)
    assert len(a.time) == len(b.time) == 41
    np.testing.assert_array_equal(a["PtfmHeave"], b["PtfmHeave"])
