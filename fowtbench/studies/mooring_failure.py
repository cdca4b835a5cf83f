"""Mooring-failure transient: platform yaw, drift and line tensions under each formulation.

Two systems (IEC 61400-3-2 DLC 9.1-like: a line lets go during operation):

1. the shipped case ``cases/nrel5mw_oc4semi_line_failure.toml`` (NREL 5-MW turbine with
   flexible tower, rotor and controller in steady 12 m/s wind, quasi-static catenary
   lines, line 1 failing at its fairlead) under Kane exact and Kane small angle: the
   drift and yaw the loss of the line causes and what the small-angle formulation makes
   of them. (The Exudyn model has a parked rigid RNA only, so it cannot run this case.)
2. its rigid equivalent for the cross-model check: the default rigid case
   (``benchmarks/oc4semi_rigid.toml``) with the same catenary lines and failure and the rotor's
   rated thrust as a constant wrench at hub height (800 kN at 90 m, Jonkman et al. 2009
   rated thrust ~ 800 kN), under Kane exact, Kane small angle and Exudyn.

Checks: the failed line's fairlead tension is zero from the failure time on in every
run (the event happens, and only once); the failure produces a drift (> 1 m) in every
run; Kane exact against Exudyn on system 2 within the cross-model tolerance of
:mod:`fowtbench.studies.cross_model` (normalised RMS 5e-3) on the platform DOFs and the
fairlead tensions. The small-angle formulation's differences are reported.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .. import api
from .base import StudyContext, StudyResult, StudyUnavailable
from .cross_model import NRMS_TOL
from .plotting import plt, save

NAME = "mooring_failure"
TITLE = "Mooring-failure transient: yaw, drift and line tensions under each formulation"
CASE = "nrel5mw_oc4semi_line_failure.toml"
RIGID = "benchmarks/oc4semi_rigid.toml"
MOORING = "moorings/oc4_deepcwind.toml"
THRUST, HUB = 8.0e5, 90.0
DRIFT_MIN = 1.0


@dataclasses.dataclass(frozen=True)
class _Job:
    system: str
    path: str
    model: str
    t_fail: float
    tmax: float
    dt: float
    mooring: str = ""  # the rigid system's mooring snippet (absolute path)


def rigid_equivalent(path: str, t_fail: float, mooring: str):
    """The default rigid case with the OC4 catenary lines (the snippet file ``mooring``,
    absolute: the case may sit in a sub-folder), line 1 failing at ``t_fail`` and a
    constant thrust wrench at hub height (platform at rest initially)."""
    data = api.load_raw(path)
    data["mooring"] = {"include": str(mooring), "failures": [{"line": "line1", "end": "fairlead", "time": t_fail}]}
    data["external"] = {"wrench": [THRUST, 0.0, 0.0, 0.0, THRUST * HUB, 0.0]}
    data["initial"] = {}
    return api.from_raw(data, path)


def _run(job: _Job):
    if job.system == "turbine":
        case = api.load(job.path, {"mooring.failures.0.time": job.t_fail})
    else:
        case = rigid_equivalent(job.path, job.t_fail, job.mooring)
    return api.run(case, job.model, tmax=job.tmax, dt=job.dt)


def _transient(r: api.Run, t_fail: float) -> dict:
    t = r.time
    k = int(np.searchsorted(t, t_fail))
    x, y = r["PtfmSurge"], r["PtfmSway"]
    yaw = np.unwrap(r["PtfmYaw"], period=360.0)
    drift = np.hypot(x - x[k], y - y[k])
    after = t > t_fail + 1e-9
    return {"max_drift_m": float(drift.max()), "final_offset_m": [float(x[-1]), float(y[-1])],
            "max_yaw_change_deg": float(np.max(np.abs(yaw - yaw[k]))), "yaw_final_deg": float(yaw[-1]),
            "failed_line_max_tension_after_N": float(np.max(np.abs(r["FAIRTEN1"][after]))) if after.any() else None,
            "failed_line_tension_before_N": float(r["FAIRTEN1"][max(k - 1, 0)]),
            "max_tension_remaining_N": float(max(r["FAIRTEN2"].max(), r["FAIRTEN3"].max()))}


def study(ctx: StudyContext, workers: int = 1) -> StudyResult:
    turbine = ctx.case_path(CASE)
    if not turbine.exists():
        raise StudyUnavailable(f"case file {turbine} is not there")
    if ctx.quick:
        tf_t, tmax_t, dt_t = 2.0, 12.0, 0.025
        tf_r, tmax_r, dts_r = 5.0, 30.0, {"kane-exact": 0.05, "kane-small": 0.05, "exudyn": 0.025}
    else:
        tf_t, tmax_t, dt_t = 60.0, None, None
        tf_r, tmax_r, dts_r = 60.0, 300.0, {"kane-exact": 0.025, "kane-small": 0.025, "exudyn": 0.0125}
    jobs = [_Job("turbine", str(turbine), m, tf_t, tmax_t, dt_t) for m in ("kane-exact", "kane-small")]
    jobs += [_Job("rigid", str(ctx.case_path(RIGID)), m, tf_r, tmax_r, dts_r[m], str(ctx.case_path(MOORING).resolve()))
             for m in ("kane-exact", "kane-small", "exudyn")]
    runs = dict(zip([(j.system, j.model) for j in jobs], api.run_parallel(jobs, _run, workers)))
    metrics = {"turbine": {}, "rigid": {}}
    ok = True
    for (system, model), r in runs.items():
        tf = tf_t if system == "turbine" else tf_r
        tr = _transient(r, tf)
        metrics[system][model] = tr
        ok &= tr["failed_line_max_tension_after_N"] == 0.0 and tr["failed_line_tension_before_N"] > 0.0
        ok &= tr["max_drift_m"] > DRIFT_MIN
    chans = list(api.DOF_CHANNELS) + ["FAIRTEN2", "FAIRTEN3"]
    d = api.difference(runs[("rigid", "kane-exact")].ts, runs[("rigid", "exudyn")].ts, chans)
    d_small = api.difference(runs[("rigid", "kane-small")].ts, runs[("rigid", "exudyn")].ts, chans)
    d_turb = api.difference(runs[("turbine", "kane-small")].ts, runs[("turbine", "kane-exact")].ts)
    cross = max(v["nrms"] for v in d.values())
    ok &= cross < NRMS_TOL
    metrics["rigid"]["kane_exact_vs_exudyn"] = d
    metrics["rigid"]["kane_small_vs_exudyn"] = d_small
    metrics["turbine"]["kane_small_vs_kane_exact"] = d_turb
    metrics["max_nrms_kane_exact_vs_exudyn"] = cross

    pl = plt()
    figs = []
    for system, tf in (("turbine", tf_t), ("rigid", tf_r)):
        models = [m for (s, m) in runs if s == system]
        fig, axes = pl.subplots(2, 2, figsize=(11, 6.5))
        for k, m in enumerate(models):
            r = runs[(system, m)]
            ls = "--" if m == "kane-small" else "-"
            axes[0, 0].plot(r["PtfmSurge"], r["PtfmSway"], ls, color=f"C{k}", label=m)
            axes[0, 1].plot(r.time, np.unwrap(r["PtfmYaw"], period=360.0), ls, color=f"C{k}", label=m)
            for j, ch in enumerate(("FAIRTEN1", "FAIRTEN2", "FAIRTEN3")):
                axes[1, 0].plot(r.time, r[ch] / 1e3, ls, color=f"C{k}", lw=1.0, alpha=1.0 - 0.25 * j,
                                label=f"{m} {ch}" if k == 0 or j == 0 else None)
            axes[1, 1].plot(r.time, r["PtfmPitch"], ls, color=f"C{k}", label=m)
        axes[0, 0].set_xlabel("PtfmSurge [m]")
        axes[0, 0].set_ylabel("PtfmSway [m]")
        axes[0, 0].set_title("track of the platform")
        axes[0, 1].set_ylabel("PtfmYaw [deg]")
        axes[1, 0].set_ylabel("fairlead tension [kN]")
        axes[1, 1].set_ylabel("PtfmPitch [deg]")
        for a in axes.ravel()[1:]:
            a.axvline(tf, color="k", lw=0.8, ls=":")
        for a in axes.ravel():
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
        for a in axes[1]:
            a.set_xlabel("Time [s]")
        fig.suptitle(f"{CASE if system == 'turbine' else 'rigid equivalent (default case + catenary lines + thrust)'}: "
                     f"line 1 fails at {tf:g} s")
        figs.append(save(fig, ctx.figure_path(NAME, f"{system}.png"), ctx.out_dir))
    te, ts_ = metrics["turbine"]["kane-exact"], metrics["turbine"]["kane-small"]
    rows = [[s, m, f"{v['max_drift_m']:.2f}", f"{v['max_yaw_change_deg']:.2f}", f"{v['failed_line_tension_before_N'] / 1e3:.0f}",
             f"{v['max_tension_remaining_N'] / 1e3:.0f}"]
            for s in ("turbine", "rigid") for m, v in metrics[s].items() if isinstance(v, dict) and "max_drift_m" in v]
    return StudyResult(
        NAME, TITLE, bool(ok), {"kane_exact_vs_exudyn_nrms": NRMS_TOL, "failed_line_tension_after": 0.0,
                                "min_drift_m": DRIFT_MIN}, metrics,
        checked=f"{CASE} (turbine, line 1 fails at {tf_t:g} s, {tmax_t or 'the case tmax'} s) under Kane exact/small; "
                f"the rigid equivalent (line 1 fails at {tf_r:g} s, {tmax_r:g} s) under Kane exact/small and Exudyn.",
        against="Zero tension in the failed line after the event; Exudyn (independent model) for Kane exact on the "
                "rigid equivalent; the small-angle formulation reported against Kane exact.",
        result=f"turbine case, Kane exact: drift {te['max_drift_m']:.2f} m, yaw change {te['max_yaw_change_deg']:.2f} deg "
               f"(small angle: {ts_['max_drift_m']:.2f} m, {ts_['max_yaw_change_deg']:.2f} deg); rigid equivalent: Kane "
               f"exact vs Exudyn max nRMS {cross:.1e}, Kane small vs Exudyn "
               f"{max(v['nrms'] for v in d_small.values()):.1e}.",
        figures=figs, tables=[("Transient after the failure", ["system", "model", "max drift [m]", "max yaw change [deg]",
                                                                "line 1 tension before [kN]", "max tension lines 2-3 [kN]"],
                               rows)])
