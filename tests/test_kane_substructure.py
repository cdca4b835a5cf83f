"""Craig-Bampton substructure coupled to the Kane turbine model at the TP (SubDyn-like,
modal states integrated with the model's own states, implicit coupling)."""
import tomllib
from pathlib import Path

import numpy as np
import pytest

from fowtbench.case import parse_case
from fowtbench.kane import SimulationDiverged, simulate
from fowtbench.kane.linearize import linearize
from fowtbench.kane.simulate import build_model
from fowtbench.structure.fem import assemble

from turbine_cases import turbine_case

CASES = Path(__file__).parents[1] / "cases"


def substructure_only(form="v4", n_modes=8, tp_joint=None, **initial):
    """The OC4 frame of cases/structures/oc4semi.toml alone: the turbine above it is given
    negligible mass and no DOFs, the platform body a token mass, no gravity, no water."""
    d = turbine_case(g=0.0, rot_speed_rpm=0.0, **initial)
    tb = d["turbine"]
    for k in ("NacMass", "NacYIner", "HubMass", "HubIner", "BldMass", "BldIner", "GenIner", "YawSpr"):
        tb[k] = 0.0
    tb["NacCMxn"] = 0.0
    tb["tower"]["TMassDen"] = [1e-6] * len(tb["tower"]["TMassDen"])
    tb.update({k: False for k in ("TwFADOF1", "TwFADOF2", "TwSSDOF1", "TwSSDOF2", "YawDOF", "GenDOF", "DrTrDOF")})
    tb["TTDspFA"] = tb["TTDspSS"] = 0.0
    d["platform"] = {"mass": 1e-3, "cm": [0.0, 0.0, 0.0], "inertia": np.diag([1e-3] * 3).tolist()}
    sub = tomllib.loads((CASES / "structures" / "oc4semi.toml").read_text())["substructure"]
    sub.update({"n_modes": n_modes, "reaction_form": form})
    if tp_joint is not None:  # interface on an offset column's top (the offset-column design)
        xyz = next(j[1:] for j in sub["joints"] if j[0] == tp_joint)
        sub.update({"interface": [tp_joint], "tp_point": xyz})
    sub.pop("damping", None)
    d["substructure"] = sub
    return d


@pytest.mark.slow
def test_coupled_free_free_frequencies_equal_the_full_fe_model():
    """Linearising the coupled model (6 rigid DOFs + 8 CB modes, implicit TP coupling)
    gives the free-free elastic frequencies of the unreduced FE model: the Schur
    elimination of the modal accelerations and the mass-matrix coupling are right."""
    case = parse_case(substructure_only())
    modes = sorted(m.frequency_hz for m in linearize(case, "exact", equilibrium=False))
    fe = case.section("substructure").fe
    f_fe, _ = fe.eigen(12)
    f_fe = np.sort(f_fe[f_fe > 1e-3])[:3]
    np.testing.assert_allclose(modes[:3], f_fe, rtol=1e-3)


def _cm_drift(form):
    # 0.105 rad/s spin about the vertical through the centre column (and the CM), the TP
    # on the top of the offset column at (14.43, 25, 10): r_PG is 28.9 m horizontal
    case = parse_case(substructure_only(form, tp_joint=14, yaw_rate=6.0))
    # dt: the coupled system has modes up to 12 Hz (the eight CB modes carry most of the
    # ballast mass), beyond ABM4's stability limit at 0.0125 s (|h omega| < ~0.9)
    try:
        ts = simulate(case, "exact", tmax=30.0, dt=0.005, progress=False)
    except SimulationDiverged as exc:  # the pre-v4 form blows up: judge what it computed
        ts = exc.results
    cb = case.section("substructure").cb
    # CM: TP + R (r_PG + M_Bm[:3] q / m): the Guyan part plus the modal shift of the
    # mass centre (the translational rows of M_Bm are the modes' first mass moments)
    from fowtbench.frames import rot_zyx

    tp = np.array(case.section("substructure").frame.tp_point)
    cms = []
    for k in range(len(ts)):
        ang = np.radians([ts["PtfmRoll"][k], ts["PtfmPitch"][k], ts["PtfmYaw"][k]])
        R = rot_zyx(*ang)
        r = np.array([ts["PtfmSurge"][k], ts["PtfmSway"][k], ts["PtfmHeave"][k]])
        q = np.array([ts[f"SSqm{j + 1:02d}"][k] for j in range(cb.n_modes)])
        cms.append(r + R @ (tp + cb.r_PG + cb.M_Bm[:3] @ q / cb.mass))
    cms = np.array(cms)
    return np.linalg.norm(cms - cms[0], axis=1).max(), ts


@pytest.mark.slow
def test_v4_correction_keeps_the_free_spinning_substructure_centre_of_mass_still():
    """A free body spinning about the vertical: its centre of mass does not move. The
    updated (v4) correction's centripetal term m w x (w x R r_PG) keeps it still (to the
    small elastic deflection of the spinning frame); the pre-v4 correction lacks the term
    and its unrotated Guyan mass feeds energy in: the platform wanders off by metres and
    the run diverges within seconds."""
    drift_v4, ts = _cm_drift("v4")
    drift_old, ts_old = _cm_drift("pre_v4")
    assert ts["PtfmYaw"][-1] > 170.0 and ts.time[-1] == 30.0
    # v4 still superposes the elastic motion linearly in the frame following the Guyan
    # motion (Wang & Jonkman 2025, slide 12): the Coriolis and centrifugal terms of the modal motion itself
    # are not in it, which moves the mass centre by a few cm over this 180 deg spin
    # (0.1 % of the 28.9 m TP offset); the pre-v4 error is four orders larger.
    assert drift_v4 < 0.05, drift_v4
    assert drift_old > 100 * drift_v4 and drift_old > 0.5, (drift_v4, drift_old)
