"""Spinning substructure: the floating correction in a simulation, pre-v4 against updated.

The OC4-DeepCwind frame (``cases/structures/oc4semi.toml``, Craig-Bampton, 8 modes)
coupled to the Kane model at a TP on the top of an offset column (joint 14, at
(14.43, 25, 10) m: the offset-column design the paper names on slide 2), with everything above
it of negligible mass and without DOFs, no gravity, no water: a free flexible body set
spinning about the vertical through its centre of mass at 6 deg/s (0.105 rad/s). Its
centre of mass must not move.

The centre of mass is computed from the output channels: TP + R (r_PG + M_Bm[:3] q / m)
(the Guyan part plus the modal shift of the mass centre; the translational rows of M_Bm
are the modes' first mass moments). Expected (Wang & Jonkman, DeepWind 2025, slides 11-12):
the updated correction's centripetal term m w x (w x R r_PG) keeps it still, to the
small elastic motion it superposes linearly in the frame following the Guyan motion
(tolerance 5 cm, 0.2 % of the 28.9 m TP offset: the Coriolis and centrifugal terms of
the modal motion itself are not in the formulation); the pre-v4 correction lacks the
term, its unrotated Guyan mass feeds energy in, and the platform wanders off (the study
requires 100 times the updated correction's drift, or a divergence).
"""
from __future__ import annotations

import tomllib

import numpy as np

from .. import api
from ..frames import rot_zyx
from .base import StudyContext, StudyResult, StudyUnavailable
from .plotting import plt, save

NAME = "spinning_substructure"
TITLE = "Spinning substructure: CM drift under the pre-v4 and the updated floating correction"
TURBINE = "nrel5mw_oc4semi_turbine.toml"
STRUCTURE = "structures/oc4semi.toml"
TP_JOINT = 14
YAW_RATE = 6.0  # deg/s
DRIFT_TOL = 0.05
RATIO_TOL = 100.0
# NREL 5-MW tower mode shapes of its ElastoDyn file (NRELOffshrBsline5MW_Onshore_ElastoDyn_Tower.dat):
# only needed to build the (massless, DOF-less) tower above the TP
FA_SHAPES = [[0.7004, 2.1963, -5.6202, 6.2275, -2.5040], [-70.5319, -63.7623, 289.7369, -176.5134, 22.0706]]
SS_SHAPES = [[1.3850, -1.7684, 3.0871, -2.2395, 0.5357], [-121.2103, 184.3112, 60.5326, -223.0995, 100.4661]]


def spinning_case(ctx: StudyContext, form: str, tmax: float, dt: float, n_modes: int = 8):
    turb, struct = ctx.case_path(TURBINE), ctx.case_path(STRUCTURE)
    for p in (turb, struct):
        if not p.exists():
            raise StudyUnavailable(f"{p} is not there")
    d = api.load_raw(turb)
    d = {k: v for k, v in d.items() if k in ("case", "environment", "turbine")}
    d["environment"]["g"] = 0.0
    tb = d["turbine"]
    for k in ("NacMass", "NacYIner", "HubMass", "HubIner", "BldMass", "BldIner", "GenIner", "YawSpr"):
        tb[k] = 0.0
    tb["NacCMxn"] = 0.0
    tb["RotSpeed"] = 0.0
    tb["tower"]["TMassDen"] = [1e-6] * len(tb["tower"]["TMassDen"])
    tb["tower"]["TwFAM1Sh"], tb["tower"]["TwSSM1Sh"] = FA_SHAPES, SS_SHAPES
    tb.update({k: False for k in ("TwFADOF1", "TwFADOF2", "TwSSDOF1", "TwSSDOF2", "YawDOF", "GenDOF", "DrTrDOF")})
    d["platform"] = {"mass": 1e-3, "cm": [0.0, 0.0, 0.0], "inertia": np.diag([1e-3] * 3).tolist()}
    sub = tomllib.loads(struct.read_text())["substructure"]
    xyz = next(j[1:] for j in sub["joints"] if j[0] == TP_JOINT)
    sub.update({"n_modes": n_modes, "reaction_form": form, "interface": [TP_JOINT], "tp_point": xyz})
    sub.pop("damping", None)
    d["substructure"] = sub
    d["initial"] = {"yaw_rate": YAW_RATE}
    d["simulation"] = {"dt": dt, "tmax": tmax}
    return api.from_raw(d, turb)


def cm_track(case, ts) -> np.ndarray:
    sec = case.section("substructure")
    cb, tp = sec.cb, np.array(sec.frame.tp_point)
    q = np.column_stack([ts[f"SSqm{j + 1:02d}"] for j in range(cb.n_modes)])
    out = []
    for k in range(len(ts)):
        R = rot_zyx(*np.radians([ts["PtfmRoll"][k], ts["PtfmPitch"][k], ts["PtfmYaw"][k]]))
        r = np.array([ts["PtfmSurge"][k], ts["PtfmSway"][k], ts["PtfmHeave"][k]])
        out.append(r + R @ (tp + cb.r_PG + cb.M_Bm[:3] @ q[k] / cb.mass))
    return np.array(out)


def study(ctx: StudyContext) -> StudyResult:
    from ..kane import SimulationDiverged

    # dt: the coupled system has modes up to 12 Hz (the CB modes carry the ballast mass),
    # beyond ABM4's stability limit at 0.0125 s (|h omega| < ~0.9)
    tmax, dt = (4.0, 0.005) if ctx.quick else (30.0, 0.005)
    res = {}
    for form in ("v4", "pre_v4"):
        case = spinning_case(ctx, form, tmax, dt)
        diverged = None
        try:
            ts = api.run(case, "kane-exact").ts
        except SimulationDiverged as exc:  # the pre-v4 form may blow up: judge what it computed
            ts, diverged = exc.results, float(exc.t)
        cm = cm_track(case, ts)
        drift = np.linalg.norm(cm - cm[0], axis=1)
        res[form] = {"ts": ts, "drift": drift, "diverged_at_s": diverged}
    d4, d_old = float(res["v4"]["drift"].max()), float(res["pre_v4"]["drift"].max())
    passed = (res["v4"]["diverged_at_s"] is None and d4 < DRIFT_TOL
              and (res["pre_v4"]["diverged_at_s"] is not None or d_old > RATIO_TOL * d4))
    metrics = {"v4_max_cm_drift_m": d4, "pre_v4_max_cm_drift_m": d_old,
               "pre_v4_diverged_at_s": res["pre_v4"]["diverged_at_s"], "v4_final_yaw_deg": float(res["v4"]["ts"]["PtfmYaw"][-1]),
               "tmax": tmax, "dt": dt}
    pl = plt()
    fig, ax = pl.subplots(1, 2, figsize=(11, 4))
    for k, form in enumerate(("v4", "pre_v4")):
        t = res[form]["ts"].time
        ax[0].semilogy(t, np.maximum(res[form]["drift"], 1e-12), color=f"C{k}",
                       label=f"{form}" + (f" (diverged at {res[form]['diverged_at_s']:.2f} s)" if res[form]["diverged_at_s"] else ""))
        ax[1].plot(t, res[form]["ts"]["PtfmYaw"], color=f"C{k}", label=form)
    ax[0].axhline(DRIFT_TOL, color="k", ls="--", lw=0.8, label="tolerance (v4)")
    ax[0].set_ylabel("centre-of-mass drift [m]")
    ax[1].set_ylabel("PtfmYaw [deg]")
    for a in ax:
        a.set_xlabel("Time [s]")
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=8)
    ax[0].set_title("free spinning flexible substructure, TP on an offset column")
    figs = [save(fig, ctx.figure_path(NAME, "cm_drift.png"), ctx.out_dir)]
    div = res["pre_v4"]["diverged_at_s"]
    return StudyResult(
        NAME, TITLE, passed, {"v4_cm_drift_m": DRIFT_TOL, "pre_v4_over_v4": RATIO_TOL}, metrics,
        checked=f"OC4 frame, 8 Craig-Bampton modes, TP on the offset column's top (joint {TP_JOINT}), coupled to the "
                f"Kane model (exact platform rotation), spinning freely at {YAW_RATE:g} deg/s, no gravity or water; "
                f"{tmax:g} s at dt = {dt:g} s, reaction form v4 and pre_v4.",
        against="Conservation of linear momentum: the centre of mass of a free body stays where it is.",
        result=f"updated (v4): CM drift {d4 * 100:.2f} cm (tolerance {DRIFT_TOL * 100:g} cm); pre-v4: {d_old:.3g} m"
               + (f", diverged at {div:.2f} s" if div else "") + ".",
        figures=figs)
