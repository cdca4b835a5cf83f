"""`fowtbench compare A B`: statistics, figure and report of two result files of any
supported format; clean one-line errors for bad input."""
import json
import subprocess
import sys

import numpy as np
import pytest

from fowtbench import api
from fowtbench.openfast.outputs import write_outb
from fowtbench.results import TimeSeries, write_csv

from conftest import CASES


def fowtbench(*args):
    return subprocess.run([sys.executable, "-m", "fowtbench.cli", *args], capture_output=True, text=True)


@pytest.mark.slow
def test_compare_csv_against_outb(tmp_path):
    case = CASES / "benchmarks/oc4semi_rigid.toml"
    exact = api.run(case, "kane-exact", tmax=5.0, dt=0.05).ts
    small = api.run(case, "kane-small", tmax=5.0, dt=0.05).ts
    a = write_csv(small, tmp_path / "small.csv")
    b = tmp_path / "exact.outb"
    write_outb(exact, b)
    r = fowtbench("compare", str(a), str(b), "--out", str(tmp_path / "cmp"))
    assert r.returncode == 0, r.stderr
    doc = json.loads((tmp_path / "cmp" / "compare.json").read_text())
    assert list(doc["channels"]) == list(api.DOF_CHANNELS)
    ref = api.difference(small, exact)
    for ch in ("PtfmSway", "PtfmRoll", "PtfmYaw"):  # the outb packing error is far below these differences
        assert np.isclose(doc["channels"][ch]["nrms"], ref[ch]["nrms"], rtol=0.02)
    html = (tmp_path / "cmp" / "compare.html").read_text()
    assert "data:image/png;base64," in html and "PtfmYaw" in html
    assert "PtfmRoll" in r.stdout


@pytest.mark.slow
def test_compare_selected_channels_and_errors(tmp_path):
    t = np.linspace(0, 1, 11)
    a = write_csv(TimeSeries(["Time", "RotThrust"], ["s", "kN"], np.column_stack([t, t])), tmp_path / "a.csv")
    b = write_csv(TimeSeries(["Time", "RotThrust"], ["s", "kN"], np.column_stack([t, 2 * t])), tmp_path / "b.csv")
    r = fowtbench("compare", str(a), str(b), "--channels", "RotThrust", "--out", str(tmp_path / "c"))
    assert r.returncode == 0, r.stderr
    assert json.loads((tmp_path / "c" / "compare.json").read_text())["channels"]["RotThrust"]["max_abs"] == 1.0
    r = fowtbench("compare", str(a), str(tmp_path / "missing.out"), "--out", str(tmp_path / "c"))
    assert r.returncode == 1 and "missing.out" in r.stderr and "not found" in r.stderr
    r = fowtbench("compare", str(a), str(b), "--channels", "PtfmYaw", "--out", str(tmp_path / "c"))
    assert r.returncode == 1 and "PtfmYaw" in r.stderr and "Traceback" not in r.stderr
    bad = tmp_path / "bad.csv"
    bad.write_text("Time,X\ns,m\n0,1\n1,oops\n")
    r = fowtbench("compare", str(bad), str(b), "--out", str(tmp_path / "c"))
    assert r.returncode == 1 and "bad.csv:4" in r.stderr
