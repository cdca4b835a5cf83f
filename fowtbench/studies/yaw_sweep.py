"""Yaw-offset sweep: the small- versus large-yaw consistency study the project exists for.

The whole problem is turned by psi0 in {0, 15, ..., 180} deg about the earth z axis
(:func:`fowtbench.studies.rotate.rotate_case`: platform initial yaw, initial horizontal
motion, constant loads, mooring layout, wave and wind directions). Each variant's
body-frame response (surge/sway turned back by psi0, yaw minus psi0, heave, roll, pitch)
is compared with its own psi0 = 0 response. Error measure at each psi0: the largest RMS
difference over the six DOFs, translations normalised by the largest translational
range of the psi0 = 0 run and angles by the largest angular range (one scale per kind,
so an unexcited DOF does not turn round-off into a large relative number).

Variants (default rigid case: linear hydrostatics, A-infinity, linearised mooring):

* ``kane-exact``, ``exudyn``: equations invariant under the rotation; the discrete
  solutions must agree to round-off and Newton tolerance at every psi0;
* ``kane-small``: the pre-v4 small-angle platform rotation (Wang & Jonkman, DeepWind
  2025, slide 7); its error must grow with psi0;
* ``kane-exact, hydrostatics in earth frame``: the exact platform with the pre-v4
  linear hydrostatics ``F = F0 - C q`` in the earth frame (``[linear_hydro] frame =
  "earth"``, the linear-hydro analogue of PtfmYMod = 0 with PtfmRefY = 0): not invariant
  either; reported, not toleranced.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .. import api
from ..case import with_sections
from .base import StudyContext, StudyResult
from .plotting import body_frame_figure, error_vs_psi0_figure, save
from .rotate import body_frame_response, rotate_case

NAME = "yaw_offset_sweep"
TITLE = "Yaw-offset sweep: invariance of the exact formulations, error growth of the small-angle one"
PSI0_DEG = tuple(range(0, 181, 15))
CASE = "benchmarks/oc4semi_rigid.toml"
#: Kane's ABM4 steps are the same arithmetic in a rotated basis (measured max 5e-15);
#: Exudyn converges Newton to 1e-10 relative per step (measured 2e-12). 1e-8 bounds both
#: with margin and is 7 orders below the small-angle error at 15 deg (0.1).
INVARIANCE_TOL = 1e-8
#: the small-angle error must increase with psi0: Spearman rank correlation over
#: psi0 = 15..180 at least 0.9, and at 90 deg at least 3x the 15-deg error (measured 8.6)
GROWTH_RANK_TOL = 0.9
GROWTH_RATIO_TOL = 3.0
TRANS = ("PtfmSurge", "PtfmSway", "PtfmHeave")
ANGLES = ("PtfmRoll", "PtfmPitch", "PtfmYaw")


def response_error(b: dict, b0: dict) -> float:
    """Largest RMS difference over the DOFs, normalised per kind (see module docstring)."""
    st = max(max(np.ptp(b0[k]) for k in TRANS), 1e-3)
    sa = max(max(np.ptp(b0[k]) for k in ANGLES), 1e-3)
    return float(max(np.sqrt(np.mean((b[k] - b0[k]) ** 2)) / (st if k in TRANS else sa) for k in b0))


def earth_frame_hydrostatics(case):
    lh = case.section("linear_hydro")
    return with_sections(case, linear_hydro=dataclasses.replace(lh, frame="earth")) if lh is not None else case


def _spearman(x, y) -> float:
    rx, ry = np.argsort(np.argsort(x)), np.argsort(np.argsort(y))
    return float(np.corrcoef(rx, ry)[0, 1])


@dataclasses.dataclass(frozen=True)
class SweepJob:
    """One run of a yaw-offset sweep (picklable, for the process pool): the case file, the
    variant's name, the initial yaw offset psi0 [deg], length and step [s], and the model
    where the variant does not name it."""
    path: str
    variant: str
    psi0_deg: float
    tmax: float
    dt: float
    model: str = ""


VARIANTS = {"kane-exact": ("kane-exact", None), "exudyn": ("exudyn", None), "kane-small": ("kane-small", None),
            "kane-exact, hydrostatics in earth frame": ("kane-exact", "earth")}


def _run_job(job: SweepJob):
    """Body-frame response and times; a run that diverges (the small-angle formulation far
    from its validity) returns what it computed and the time it diverged."""
    from ..kane import SimulationDiverged

    case = api.load(job.path)
    if VARIANTS[job.variant][1] == "earth":
        case = earth_frame_hydrostatics(case)
    try:
        ts, diverged = api.run(rotate_case(case, np.radians(job.psi0_deg)), job.model, tmax=job.tmax, dt=job.dt).ts, None
    except SimulationDiverged as exc:
        ts, diverged = exc.results, float(exc.t)
    return body_frame_response(ts, np.radians(job.psi0_deg)), ts.time, diverged


def study(ctx: StudyContext, workers: int = 1) -> StudyResult:
    path = ctx.case_path(CASE)
    tmax, dt = (10.0, 0.1) if ctx.quick else (150.0, 0.05)
    jobs = [SweepJob(str(path), v, p, tmax, dt, m) for v, (m, _) in VARIANTS.items() for p in PSI0_DEG]
    out = api.run_parallel(jobs, _run_job, workers)
    resp = {(j.variant, j.psi0_deg): o for j, o in zip(jobs, out)}
    diverged = {v: {p: resp[(v, p)][2] for p in PSI0_DEG if resp[(v, p)][2] is not None} for v in VARIANTS}

    def err(v, p):
        # a diverged run has an unbounded error; otherwise compare over the common span
        if resp[(v, p)][2] is not None:
            return float("inf")
        return response_error(resp[(v, p)][0], resp[(v, 0)][0])

    errors = {v: [err(v, p) for p in PSI0_DEG] for v in VARIANTS}
    inv = {v: max(errors[v]) for v in ("kane-exact", "exudyn")}
    es = np.array(errors["kane-small"])
    rank = _spearman(np.array(PSI0_DEG[1:]), es[1:])
    ratio = float(es[PSI0_DEG.index(90)] / max(es[1], 1e-300))
    passed = (all(e < INVARIANCE_TOL for e in inv.values()) and rank >= GROWTH_RANK_TOL and ratio >= GROWTH_RATIO_TOL
              and not diverged["kane-exact"] and not diverged["exudyn"])
    metrics = {"psi0_deg": list(PSI0_DEG), "error": errors, "max_error_kane_exact": inv["kane-exact"],
               "max_error_exudyn": inv["exudyn"], "small_rank_correlation": rank, "diverged_at_s": diverged, "small_ratio_90_to_15": ratio,
               "tmax": tmax, "dt": dt}

    fig = error_vs_psi0_figure([(v, PSI0_DEG[1:], e[1:]) for v, e in errors.items()], INVARIANCE_TOL,
                               f"{CASE}: {tmax:g} s at dt = {dt:g} s", xticks=PSI0_DEG)
    figs = [save(fig, ctx.figure_path(NAME, "error_vs_psi0.png"), ctx.out_dir)]
    t = resp[("kane-exact", 0)][1]
    curves = [(resp[("kane-small", p)][1], resp[("kane-small", p)][0], f"kane-small, psi0 = {p}", {"color": f"C{k + 1}"})
              for k, p in enumerate((45, 90, 180))]
    curves.append((t, resp[("kane-small", 0)][0], "kane-small, psi0 = 0", {"ls": "--", "color": "C0"}))
    fig = body_frame_figure(TRANS + ANGLES, (t, resp[("kane-exact", 0)][0], "kane-exact, every psi0"), curves)
    figs.append(save(fig, ctx.figure_path(NAME, "body_frame_response.png"), ctx.out_dir))
    header = ["psi0 [deg]"] + list(VARIANTS)
    rows = [[p] + [f"{errors[v][i]:.2e}" for v in VARIANTS] for i, p in enumerate(PSI0_DEG)]
    return StudyResult(
        NAME, TITLE, passed,
        {"invariance": INVARIANCE_TOL, "small_rank_correlation": GROWTH_RANK_TOL,
         "small_ratio_90_to_15": GROWTH_RATIO_TOL}, metrics,
        checked=f"{CASE} turned as a whole by psi0 = 0, 15, ..., 180 deg (initial state, mooring layout, constant "
                f"loads); {tmax:g} s at dt = {dt:g} s per run, {len(jobs)} runs. Body-frame response of each "
                "variant against its own psi0 = 0 response.",
        against="Invariance under a rotation about the vertical (exact formulations: round-off); for the "
                "small-angle formulation, growth of the error with psi0.",
        result=("".join(f"{v} diverged at psi0 = {', '.join(f'{p:g} deg ({t:.0f} s)' for p, t in d.items())}; "
                        for v, d in diverged.items() if d))
               + f"max error: kane-exact {inv['kane-exact']:.1e}, exudyn {inv['exudyn']:.1e} (tolerance "
               f"{INVARIANCE_TOL:g}); kane-small {es[1]:.2g} at 15 deg rising to {es[-1]:.2g} at 180 deg "
               f"(rank correlation {rank:.2f}, 90/15 ratio {ratio:.1f}); exact platform with earth-frame "
               f"hydrostatics {errors['kane-exact, hydrostatics in earth frame'][-1]:.2g} at 180 deg.",
        figures=figs, tables=[("Body-frame response error against psi0 = 0", header, rows)])
