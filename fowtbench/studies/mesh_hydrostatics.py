"""Mesh hydrostatics against the case's linear hydrostatic matrix, over heel and yaw.

The hull mesh of the case's platform (:mod:`fowtbench.meshes`) is clipped at the
still-water plane at each pose (:mod:`fowtbench.hydro.mesh_hydrostatics`): displaced
volume, waterplane, WAMIT-convention stiffness and the exact pressure load. Checks:

1. upright: mesh volume, C33, C44, C55 against the case's ``[linear_hydro]`` numbers
   (published values). Tolerances 1 %, 1 %, 2 %, 2 %: the 48-gon columns lose 0.29 % of
   area, and the published WAMIT panel model joins braces and columns differently;
2. yaw: the stiffness at yaw psi (upright) turned into the yaw frame, ``T^T C(psi) T``,
   equals C(0) (the paper's premise for applying C in the yaw frame, Wang & Jonkman,
   DeepWind 2025, slide 16). Tolerance 1e-8 relative: the clipped mesh is the same mesh
   turned, so only round-off differs;
3. heel at any yaw: the restoring moment of the case's linear hydrostatics module
   (yaw frame, as the models use it) against the exact pressure moment of the mesh, for
   heel 0.5-10 deg about the yawed body axes at yaw 0, 45, 90 deg. Tolerance 3 % up to
   2 deg heel (the C44 mismatch of check 1 plus second-order terms). The pre-v4 earth-
   frame variant (``frame = "earth"``) is reported alongside: it applies the moment
   about the earth axes, off by 2 sin(psi/2) in direction once the platform has yawed.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .. import api
from ..frames import rot_z, rot_zyx
from ..hydro.linear import block_rotation
from ..modules import PlatformMotion
from .base import StudyContext, StudyResult, StudyUnavailable
from .plotting import plt, save

NAME = "mesh_hydrostatics"
TITLE = "Mesh hydrostatics against the case's linear hydrostatic matrix, over heel and yaw"
#: case file -> mesh generator in fowtbench.meshes
HULLS = {"benchmarks/oc4semi_rigid.toml": "oc4_deepcwind", "nrel5mw_oc3spar.toml": "oc3_hywind"}
TOL = {"volume": 0.01, "C33": 0.01, "C44": 0.02, "C55": 0.02, "yaw_frame_constancy": 1e-8,
       "moment_error_to_2deg": 0.03}
YAWS = (0.0, 45.0, 90.0)
HEELS = (0.5, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0)


def study(ctx: StudyContext) -> StudyResult:
    from .. import meshes
    from ..hydro.mesh_hydrostatics import exact_wrench, hydrostatics

    names = [c for c in HULLS if ctx.case_path(c).exists()]
    if ctx.quick:
        names = names[:1]
    if not names:
        raise StudyUnavailable(f"none of the case files {', '.join(HULLS)} is in {ctx.cases_dir}")
    metrics, figs, rows = {}, [], []
    passed = True
    pl = plt()
    for cname in names:
        case = api.load(ctx.case_path(cname))
        lh = case.section("linear_hydro")
        if lh is None:
            raise StudyUnavailable(f"{cname} has no [linear_hydro] section to compare with")
        rho, g = case.environment.rho, case.environment.g
        mesh = getattr(meshes, HULLS[cname])()
        h0 = hydrostatics(mesh, rho=rho, g=g)
        C0 = h0.stiffness
        up = {"volume": h0.volume / lh.displaced_volume - 1, "C33": C0[2, 2] / lh.stiffness[2, 2] - 1,
              "C44": C0[3, 3] / lh.stiffness[3, 3] - 1, "C55": C0[4, 4] / lh.stiffness[4, 4] - 1}
        # 2. yaw-frame constancy of C
        yaw_err = []
        for psi in np.radians(np.arange(0.0, 181.0, 30.0 if ctx.quick else 15.0)):
            T = block_rotation(rot_z(psi))
            C = hydrostatics(mesh, rpy=(0.0, 0.0, psi), rho=rho, g=g).stiffness
            yaw_err.append(np.max(np.abs(T.T @ C @ T - C0)) / np.max(np.abs(C0)))
        # 3. restoring moment under heel, linear (yaw frame / earth frame) vs exact
        mod_y = lh.load_modules(case)[0]
        mod_e = dataclasses.replace(lh, frame="earth").load_modules(case)[0]
        heels = HEELS[:4] if ctx.quick else HEELS
        err = {"yaw frame": {}, "earth frame": {}}
        for yaw in YAWS:
            for label, mod in (("yaw frame", mod_y), ("earth frame", mod_e)):
                e = []
                for heel in heels:
                    # heel about the yawed body axes, half roll half pitch: R = Rz(yaw) Ry Rx
                    a = np.radians(heel) / np.sqrt(2.0)
                    R = rot_zyx(a, a, np.radians(yaw))
                    m = PlatformMotion(0.0, np.zeros(3), R, np.zeros(3), np.zeros(3), angles=(a, a, np.radians(yaw)))
                    lin = mod.calc_output(None, m).wrench
                    ex = exact_wrench(mesh, np.zeros(3), R, rho=rho, g=g)
                    e.append(float(np.linalg.norm(lin[3:5] - ex[3:5]) / np.linalg.norm(ex[3:5])))
                err[label][yaw] = e
        to2 = [max(v for h, v in zip(heels, err["yaw frame"][y]) if h <= 2.0) for y in YAWS]
        ok = (all(abs(up[k]) < TOL[k] for k in up) and max(yaw_err) < TOL["yaw_frame_constancy"]
              and max(to2) < TOL["moment_error_to_2deg"])
        passed &= ok
        metrics[cname] = {"hull": HULLS[cname], "upright_rel_error": up, "mesh_volume": h0.volume,
                          "mesh_C33": C0[2, 2], "mesh_C44": C0[3, 3], "mesh_C55": C0[4, 4],
                          "yaw_frame_constancy": float(max(yaw_err)), "heel_deg": list(heels),
                          "moment_rel_error": {lab: {str(y): v for y, v in d.items()} for lab, d in err.items()},
                          "max_moment_error_to_2deg_yaw_frame": float(max(to2)), "passed": bool(ok)}
        rows.append([cname, HULLS[cname], *(f"{up[k]:+.2%}" for k in ("volume", "C33", "C44", "C55")),
                     f"{max(yaw_err):.1e}", f"{max(to2):.2%}", "yes" if ok else "NO"])
        fig, ax = pl.subplots(figsize=(8, 4.5))
        for k, y in enumerate(YAWS):
            ax.plot(heels, np.array(err["yaw frame"][y]) * 100, "o-", color=f"C{k}", label=f"yaw frame, yaw {y:g} deg")
            ax.plot(heels, np.array(err["earth frame"][y]) * 100, "s--", color=f"C{k}",
                    label=f"earth frame (pre-v4), yaw {y:g} deg")
        ax.axhline(TOL["moment_error_to_2deg"] * 100, color="k", lw=0.8, ls=":", label="tolerance (<= 2 deg)")
        ax.set_yscale("log")
        ax.set_xlabel("heel about the yawed body axes [deg]")
        ax.set_ylabel("|M_linear - M_mesh| / |M_mesh| [%]")
        ax.set_title(f"{cname} ({HULLS[cname]} mesh): restoring moment, linear vs exact")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, ncol=2)
        figs.append(save(fig, ctx.figure_path(NAME, cname.replace(".toml", ".png")), ctx.out_dir))
    first = metrics[names[0]]
    return StudyResult(
        NAME, TITLE, passed, TOL, metrics,
        checked="Hull meshes of " + ", ".join(f"{c} ({HULLS[c]})" for c in names) + ": upright properties; "
                "stiffness at yaw 0-180 deg turned into the yaw frame; restoring moment under heel 0.5-10 deg at "
                "yaw 0, 45, 90 deg.",
        against="The case's [linear_hydro] (published volume and C33/C44/C55), the upright mesh stiffness, and the "
                "exact pressure load on the clipped mesh.",
        result=f"{names[0]}: volume {first['upright_rel_error']['volume']:+.2%}, C33 "
               f"{first['upright_rel_error']['C33']:+.2%}, C44 {first['upright_rel_error']['C44']:+.2%}; yaw-frame "
               f"constancy {first['yaw_frame_constancy']:.1e}; linear (yaw frame) moment error up to 2 deg "
               f"{first['max_moment_error_to_2deg_yaw_frame']:.2%}, earth frame at yaw 90 deg "
               f"{first['moment_rel_error']['earth frame']['90.0'][0]:.0%}.",
        figures=figs,
        tables=[("Mesh against the case", ["case", "hull", "volume", "C33", "C44", "C55", "yaw-frame constancy",
                                           "moment error <= 2 deg", "pass"], rows)])
