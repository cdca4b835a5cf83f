"""Cross-checks of the Exudyn reference model against the Kane model (issue 9).

The two models share only the case and the load modules: Exudyn integrates Euler
parameters with its own rigid-body inertia and generalised-alpha; the Kane model
integrates z-y-x angles with ABM4. Agreement is measured by the normalised RMS of each
platform DOF: RMS of the difference over the run divided by the reference's range
(max - min); a DOF that moves less than 1 cm / 0.01 deg is normalised by that floor
instead (it is not excited, and dividing by its range would amplify round-off).
"""
import numpy as np
import pytest

from fowtbench.case import parse_case
from fowtbench.exudyn_model import simulate as exudyn_simulate
from fowtbench.kane import simulate as kane_simulate

from test_exudyn_platform import energy_and_momentum, tumbling_case

DOFS = ("PtfmSurge", "PtfmSway", "PtfmHeave", "PtfmRoll", "PtfmPitch", "PtfmYaw")
FLOOR = {"PtfmSurge": 0.01, "PtfmSway": 0.01, "PtfmHeave": 0.01, "PtfmRoll": 0.01, "PtfmPitch": 0.01, "PtfmYaw": 0.01}


def nrms(ts, ref, name):
    t = ref.time
    a = np.interp(t, ts.time, ts[name])
    b = ref[name]
    return float(np.sqrt(np.mean((a - b) ** 2)) / max(np.ptp(b), FLOOR[name]))


@pytest.mark.slow
def test_free_tumbling_exudyn_equals_kane_exact():
    """Large-angle free tumbling (yaw through several turns, roll and pitch to 60/45 deg):
    both models conserve energy and angular momentum, and agree on every DOF to the
    integration error of Exudyn's second-order scheme. Measured (range-normalised RMS over
    40 s, Kane ABM4 at 0.01 s): Exudyn dt = 0.01 s: max 8e-6 (sway); 0.005 s: 2e-6; the
    difference falls by 4 per halving, so it is Exudyn's O(dt^2) error, not a modelling
    difference. Tolerance: 1e-5 at dt = 0.005 s (issue 9), and the order."""
    kane = kane_simulate(tumbling_case(dt=0.01, tmax=40.0), "exact", progress=False)
    errs = []
    for dt in (0.01, 0.005):
        exu = exudyn_simulate(tumbling_case(dt=dt, tmax=40.0), progress=False)
        errs.append(np.array([nrms(exu, kane, n) for n in DOFS]))
    assert np.max(errs[1]) < 1e-5, errs[1]
    ratio = errs[0] / errs[1]
    assert np.all((ratio > 3.2) & (ratio < 4.8)), ratio  # second order
    # both conserve energy and angular momentum (Kane's ABM4 to ~1e-9, Exudyn to its O(dt^2))
    for ts, tol_e, tol_h in ((kane, 1e-8, 1e-8), (exu, 2.5e-7, 1.4e-6)):
        E, H = energy_and_momentum(ts)
        assert np.max(np.abs(E / E[0] - 1)) < tol_e
        assert np.max(np.linalg.norm(H - H[0], axis=1)) / np.linalg.norm(H[0]) < tol_h


# The rigid OC4-DeepCwind system (numbers of cases/benchmarks/oc4semi_rigid.toml when this test was
# written: Robertson et al. 2014 mass, hydrostatics and A-infinity; linearised mooring), plus
# a linear radiation-like damping so the release decays over the 600 s.
_A = [[6.487393e6, 0, 0, 0, -8.510866e7, 0], [0, 6.487458e6, 0, 8.510814e7, 0, 0], [0, 0, 1.469877e7, 0, 0, 0],
      [0, 8.510814e7, 0, 7.211705e9, 0, 0], [-8.510866e7, 0, 0, 0, 7.211408e9, 0], [0, 0, 0, 0, 0, 4.869131e9]]
_C = np.zeros((6, 6))
_C[2, 2], _C[3, 3], _C[4, 4] = 3.836e6, -3.776e8, -3.776e8
_K = [[7.08e4, 0, 0, 0, -1.08e5, 0], [0, 7.08e4, 0, 1.08e5, 0, 0], [0, 0, 1.91e4, 0, 0, 0],
      [0, 1.08e5, 0, 8.73e7, 0, 0], [-1.08e5, 0, 0, 0, 8.73e7, 0], [0, 0, 0, 0, 0, 1.17e8]]
_B = np.diag([1e5, 1e5, 1.3e5, 5e7, 5e7, 1.3e7])


def oc4_rigid_case(initial, dt, tmax, exudyn_dt):
    return parse_case({
        "platform": {"mass": 1.407272e7, "cm": [-0.006829, 0.0, -9.888979],
                     "inertia": [[1.133318e10, 0, 9.895831e6], [0, 1.131744e10, 0], [9.895831e6, 0, 1.228562e10]]},
        "linear_hydro": {"displaced_volume": 13917.0, "cob": [0, 0, -13.15], "stiffness": _C.tolist(),
                         "added_mass": _A, "damping": _B.tolist(), "frame": "yaw"},
        "mooring": {"type": "linear", "stiffness": _K, "pretension": [0, 0, -1.8849e6, 0, 0, 0]},
        "initial": initial, "simulation": {"dt": dt, "tmax": tmax}, "exudyn": {"dt": exudyn_dt}})


@pytest.mark.parametrize("initial", [{"yaw": 60.0}, {"surge": 3.0, "roll": 8.0, "pitch": -6.0, "yaw": 45.0}],
                         ids=["yaw60", "roll-pitch-yaw"])
@pytest.mark.slow
def test_rigid_platform_release_kane_exact_equals_exudyn_and_small_does_not(initial):
    """Released from 60 deg yaw, and from a combined surge-roll-pitch-yaw offset, 600 s
    under hydrostatics (yaw frame), A-infinity, linear damping and linear mooring.
    Measured (Kane ABM4 at 0.1 s, Exudyn generalised-alpha at 0.05 s): Kane-exact vs
    Exudyn <= 4e-4 on every DOF (Exudyn's O(dt^2) error; heave is not excited at pure
    yaw); Kane-small vs Exudyn 0.26-0.59 (yaw 60) and 0.13-0.29 (combined) on the
    surge/sway/roll/pitch it excites through the centre-of-mass offset and the product of
    inertia, whose directions it gets wrong at large yaw. Here Kane runs at 0.2 s (ABM4,
    fourth order: its error stays far below Exudyn's) and Kane-small over the first 200 s
    only (enough to show it), to keep the test's cost down."""
    case = oc4_rigid_case(initial, dt=0.2, tmax=600.0, exudyn_dt=0.05)
    exu = exudyn_simulate(case, progress=False)
    exact = kane_simulate(case, "exact", progress=False)
    small = kane_simulate(case, "small", progress=False, tmax=200.0)
    assert exu.time[-1] == pytest.approx(600.0) and exact.time[-1] == pytest.approx(600.0)
    e_exact = {n: nrms(exact, exu, n) for n in DOFS}
    e_small = {n: nrms(exu, small, n) for n in DOFS}  # over the small run's 200 s
    assert max(e_exact.values()) < 1e-3, e_exact
    # the small-angle formulation is off by >100x the tolerance on the coupled DOFs
    assert e_small["PtfmRoll"] > 0.1 and e_small["PtfmPitch"] > 0.1, e_small
    assert e_small["PtfmSurge"] > 0.1 and e_small["PtfmSway"] > 0.1, e_small
    # the released yaw decays under the yaw stiffness: the run is not trivially at rest
    assert np.ptp(exu["PtfmYaw"]) > 60.0
