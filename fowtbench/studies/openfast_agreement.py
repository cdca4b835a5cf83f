"""Agreement with OpenFAST v4.2.1 on the shared IEA-15 VolturnUS-S deck variants.

The shared data ``openfast-v4.2.1-volturnus/`` hold OpenFAST's outputs (every channel,
decimated to 0.2 s) of variants of the shared deck and ``make_deck.py``, which recreates
each variant's deck. Each variant is recreated in the study's folder and imported as a
user would (``import-openfast`` defaults: rigid whole system, potential flow, MoorDyn),
run with kane-exact, kane-small and exudyn (exudyn where the case allows: it cannot hold
a platform DOF), and compared per platform DOF with OpenFAST: normalised RMS difference
over the whole run (by OpenFAST's range), the mean, and for the wave cases the amplitude
and phase at the wave frequency; for the decays the period (zero up-crossings) and the
logarithmic decrement of the peaks; for ``c_static`` the static equilibrium.
"""
from __future__ import annotations

import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np

from ..openfast.seastate import harmonic
from ..results import TimeSeries, read
from .base import StudyContext, StudyUnavailable

RUNS = "openfast-v4.2.1-volturnus"
DOFS = ("PtfmSurge", "PtfmSway", "PtfmHeave", "PtfmRoll", "PtfmPitch", "PtfmYaw")
WAVE_PERIOD = 10.0  # [s] the regular wave of the shared wave cases (make_deck.py's REGW)
#: the shared cases: kind, and for decays the DOF released
CASES = {
    "c_static": ("static", None),
    "a_regwave_yaw0": ("wave", None),
    "b_fixyaw45_YMod1": ("wave", None),
    "b_freeyaw45_YMod1": ("wave", None),
    "b_freeyaw45_YMod0_Ref0": ("wave", None),
    "c_decay_surge10": ("decay", "PtfmSurge"),
    "c_decay_heave2": ("decay", "PtfmHeave"),
    "c_decay_pitch5": ("decay", "PtfmPitch"),
    "c_decay_yaw10": ("decay", "PtfmYaw"),
}


def runs_dir(shared_data: Path) -> Path:
    """The shared OpenFAST runs, or StudyUnavailable saying what is missing."""
    d = Path(shared_data) / RUNS
    if not (d / "make_deck.py").is_file():
        raise StudyUnavailable(f"the OpenFAST v4.2.1 runs of the VolturnUS-S deck are not there ({d}); this study "
                               f"needs the shared reference data (FOWTBENCH_SHARED_DATA)")
    return d


def make_variant(runs: Path, name: str, work: Path) -> Path:
    """Recreate the deck of shared case ``name`` under ``work`` with the shared
    ``make_deck.py`` (as a user would); returns its ``.fst``."""
    work.mkdir(parents=True, exist_ok=True)
    r = subprocess.run([sys.executable, str(runs / "make_deck.py"), name, str(work)], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"make_deck.py {name}: {r.stderr.strip() or r.stdout.strip()}")
    return Path(r.stdout.strip().splitlines()[-1])


def import_variant(runs: Path, name: str, work: Path, **options) -> Path:
    """Recreate and import case ``name`` (``import_openfast`` options, default the
    command's defaults); returns the case file ``work/<name>.<structure>.toml``."""
    from ..openfast.importer import import_openfast

    fst = make_variant(runs, name, work)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the importer's list of what the case leaves out is in the case file
        return import_openfast(fst, work / f"{name}.{options.get('structure', 'rigid')}.toml", **options)


def reference(runs: Path, name: str) -> TimeSeries:
    """OpenFAST's output of case ``name``."""
    return read(runs / f"{name}.csv.gz")


def decaying_modes_fit(t: np.ndarray, y: np.ndarray, periods) -> tuple[float, float]:
    """(equilibrium, rms residual) of ``y(t) = c + sum_k exp(-s_k t) (a_k cos w_k t +
    b_k sin w_k t)``, the free decay of lightly damped modes about a static equilibrium c,
    fitted by variable projection (c, a, b linear; s_k, w_k nonlinear from the given
    periods): the equilibrium of a record that has not settled (OpenFAST's c_static)."""
    from scipy.optimize import least_squares

    t = np.asarray(t, float)
    y = np.asarray(y, float)

    def basis(p):
        cols = [np.ones_like(t)]
        for s, w in zip(p[0::2], p[1::2]):
            e = np.exp(-s * (t - t[0]))
            cols += [e * np.cos(w * t), e * np.sin(w * t)]
        return np.column_stack(cols)

    def resid(p):
        B = basis(p)
        return B @ np.linalg.lstsq(B, y, rcond=None)[0] - y

    p0 = np.ravel([(2e-3, 2 * np.pi / T) for T in periods])
    sol = least_squares(resid, p0)
    c = np.linalg.lstsq(basis(sol.x), y, rcond=None)[0]
    return float(c[0]), float(np.sqrt(np.mean(resid(sol.x) ** 2)))
