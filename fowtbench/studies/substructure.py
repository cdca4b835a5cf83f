"""Craig-Bampton convergence and the floating-correction comparison (substructure).

Two studies on the OC4-DeepCwind semisubmersible frame model
(``cases/structures/oc4semi.toml``, :mod:`fowtbench.structure`):

``craig_bampton_convergence``: the elastic frequencies of the Craig-Bampton reduction
(Wang & Jonkman, DeepWind 2025, slide 10) with 1, 2, 4, 8, 16 (full: up to 32)
fixed-interface modes against the full FE model's free-free frequencies. Rayleigh-Ritz
on nested subspaces: every reduced frequency is an upper bound of the full one and none
rises as modes are added (tolerance: the eigenfrequency round-off floor of this stiff, heavy
frame, eps cond(K_LL) ~ 3e-7, :func:`fowtbench.structure.craig_bampton.roundoff_floor`); the first four elastic frequencies converge
to 1e-4 with the most modes.

``floating_correction``: the TP reaction load of the reduced semi with its TP on an
offset column (as for a turbine on an offset column, Wang & Jonkman 2025, slide 2), spinning rigidly about
the vertical at yaw psi in 0..180 deg and rate 0, 0.05, 0.2 rad/s under gravity, modal
state in quasi-static balance: the pre-v4 correction (Wang & Jonkman 2025, slide 11) and the updated one
(slide 12) against the Newton-Euler reaction of the rigid body about the TP point. The
updated correction must be exact to round-off (1e-9 relative); the pre-v4 error must be
the closed form the paper's derivation implies (centripetal m w^2 r_h, gyroscopic
w x J w, weight moment with the unrotated lever arm m ((I - R) r_PG) x g) to 1e-6.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .base import StudyContext, StudyResult, StudyUnavailable
from .plotting import plt, save

STRUCTURE = "structures/oc4semi.toml"
G = 9.80665
CONVERGED_TOL = 1e-4
V4_TOL = 1e-9
PRED_TOL = 1e-6


def _frame(ctx: StudyContext):
    from ..structure.config import load_structure_file

    p = ctx.case_path(STRUCTURE)
    if not p.exists():
        raise StudyUnavailable(f"structure file {p} is not there")
    return load_structure_file(p, "substructure").frame


def convergence(ctx: StudyContext) -> StudyResult:
    from ..structure.craig_bampton import reduce, roundoff_floor
    from ..structure.fem import assemble

    name, title = "craig_bampton_convergence", "Craig-Bampton convergence against the full FE model"
    fe = assemble(_frame(ctx))
    bound_tol = roundoff_floor(fe)
    counts = (1, 2, 4, 8, 16) if ctx.quick else (1, 2, 4, 8, 12, 16, 24, 32)
    nk = 6
    f_full, _ = fe.eigen(6 + nk, fixed=True)
    f_full = f_full[6:6 + nk]
    freqs, bound_ok, mono_ok, prev = {}, True, True, None
    for nm in counts:
        f = reduce(fe, nm).frequencies()[6:]
        freqs[nm] = f
        k = min(len(f), nk)
        bound_ok &= bool(np.all(f[:k] >= f_full[:k] * (1 - bound_tol)))
        if prev is not None:
            kk = min(k, len(prev))
            mono_ok &= bool(np.all(f[:kk] <= prev[:kk] * (1 + bound_tol)))
        prev = f
    err = {nm: [(f[i] / f_full[i] - 1.0) if i < len(f) else None for i in range(nk)] for nm, f in freqs.items()}
    last = err[counts[-1]][:4]
    conv_ok = all(e is not None and e < CONVERGED_TOL for e in last)
    passed = bound_ok and mono_ok and conv_ok
    pl = plt()
    fig, ax = pl.subplots(figsize=(8, 4.5))
    for i in range(nk):
        xs = [nm for nm in counts if err[nm][i] is not None]
        ax.semilogy(xs, [max(err[nm][i], 1e-16) for nm in xs], "o-", label=f"mode {i + 1}: {f_full[i]:.3f} Hz")
    ax.axhline(CONVERGED_TOL, color="k", ls="--", lw=0.8, label="tolerance (modes 1-4)")
    ax.set_xlabel("fixed-interface modes kept")
    ax.set_ylabel("f_CB / f_FE - 1")
    ax.set_title("OC4 semi (free-free): Craig-Bampton elastic frequencies")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    figs = [save(fig, ctx.figure_path(name, "convergence.png"), ctx.out_dir)]
    rows = [[nm, *(f"{e:.1e}" if e is not None else "-" for e in err[nm])] for nm in counts]
    return StudyResult(
        name, title, passed, {"upper_bound_and_monotone": bound_tol, "first_4_converged": CONVERGED_TOL},
        {"full_fe_hz": f_full.tolist(), "n_modes": list(counts), "rel_error": {str(k): v for k, v in err.items()},
         "upper_bounds": bound_ok, "monotone": mono_ok},
        checked=f"OC4-DeepCwind frame ({STRUCTURE}, {len(fe.free)} DOFs), Craig-Bampton with "
                f"{', '.join(map(str, counts))} fixed-interface modes; first {nk} elastic frequencies.",
        against="The full FE model's free-free eigenfrequencies (Rayleigh-Ritz: upper bounds, monotone in the "
                "number of modes).",
        result=f"upper bounds: {bound_ok}, monotone: {mono_ok}; with {counts[-1]} modes the first four elastic "
               f"frequencies are within {max(last):.1e} ({', '.join(f'{x:.3f}' for x in f_full[:4])} Hz).",
        figures=figs, tables=[("f_CB / f_FE - 1", ["modes", *(f"mode {i + 1}" for i in range(nk))], rows)])


def floating_correction(ctx: StudyContext) -> StudyResult:
    from ..frames import rot_z
    from ..structure.craig_bampton import reduce
    from ..structure.fem import assemble, rigid_body_properties
    from ..structure.reaction import TPMotion, modal_acceleration, reaction_load, rigid_body_reaction

    name, title = "floating_correction", "Floating correction of the substructure reaction: pre-v4 vs updated"
    frame = _frame(ctx)
    # TP on an offset column (the column at x = -28.87 m): r_PG gets a horizontal part
    frame = dataclasses.replace(frame, interface=(24,), tp_point=np.array([-28.8675, 0.0, 10.0]))
    m, c, J = rigid_body_properties(frame)
    r0 = c - frame.tp_point
    cb = reduce(assemble(frame), 8 if ctx.quick else 12)
    gv = np.array([0.0, 0.0, -G])
    yaws = np.arange(0.0, 181.0, 30.0 if ctx.quick else 10.0)
    rates = (0.0, 0.05, 0.2)

    def q_static(form, motion):
        f0, B = modal_acceleration(cb, form, motion, g=G)
        return np.linalg.solve(cb.K_mm, f0 - B @ motion.Udd)

    res = {r: {"pre_v4_dF": [], "pre_v4_dM": [], "v4_err": [], "pred_err": []} for r in rates}
    for rate in rates:
        for yaw in np.radians(yaws):
            R = rot_z(yaw)
            w = np.array([0.0, 0.0, rate])
            motion = TPMotion(R=R, omega=w)
            exact = rigid_body_reaction(m, r0, J, motion, g=G)
            scale = np.abs(exact).max()
            v4 = reaction_load(cb, "v4", motion, q=q_static("v4", motion), g=G).total(motion.Udd)
            old = reaction_load(cb, "pre_v4", motion, q=q_static("pre_v4", motion), g=G).total(motion.Udd)
            pred_F = m * rate ** 2 * np.linalg.norm((R @ r0)[:2])
            pred_M = np.cross(w, R @ J @ R.T @ w) + np.cross(m * (np.eye(3) - R) @ r0, gv)
            dF, dM = old[:3] - exact[:3], old[3:] - exact[3:]
            res[rate]["pre_v4_dF"].append(float(np.linalg.norm(dF)))
            res[rate]["pre_v4_dM"].append(float(np.linalg.norm(dM)))
            res[rate]["v4_err"].append(float(np.abs(v4 - exact).max() / scale))
            res[rate]["pred_err"].append(float(max(abs(np.linalg.norm(dF) - pred_F), np.abs(dM - pred_M).max())
                                               / scale))
    v4_max = max(max(v["v4_err"]) for v in res.values())
    pred_max = max(max(v["pred_err"]) for v in res.values())
    passed = v4_max < V4_TOL and pred_max < PRED_TOL
    pl = plt()
    fig, ax = pl.subplots(1, 2, figsize=(11, 4))
    for k, rate in enumerate(rates):
        ax[0].plot(yaws, np.array(res[rate]["pre_v4_dM"]) / 1e6, "o-", color=f"C{k}", label=f"pre-v4, {rate} rad/s")
        ax[1].plot(yaws, np.array(res[rate]["pre_v4_dF"]) / 1e3, "o-", color=f"C{k}", label=f"pre-v4, {rate} rad/s")
    ax[0].set_ylabel("|M_pre-v4 - M_exact| [MN m]")
    ax[1].set_ylabel("|F_pre-v4 - F_exact| [kN]")
    for a in ax:
        a.set_xlabel("yaw [deg]")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    ax[0].set_title(f"moment error (updated correction: <= {v4_max:.0e} relative)")
    ax[1].set_title("force error (centripetal m w^2 r_h)")
    figs = [save(fig, ctx.figure_path(name, "reaction_error.png"), ctx.out_dir)]
    rows = [[f"{y:g}", *(f"{res[r]['pre_v4_dF'][i]:.3e} / {res[r]['pre_v4_dM'][i]:.3e}" for r in rates)]
            for i, y in enumerate(yaws)]
    return StudyResult(
        name, title, passed, {"v4_vs_exact": V4_TOL, "pre_v4_vs_closed_form": PRED_TOL},
        {"yaw_deg": yaws.tolist(), "rates_rad_s": list(rates), "by_rate": {str(k): v for k, v in res.items()},
         "max_v4_rel_error": v4_max, "max_pre_v4_closed_form_rel_error": pred_max, "mass": m,
         "r_PG": r0.tolist(), "n_modes": cb.n_modes},
        checked=f"OC4 semi reduced ({cb.n_modes} modes) with its TP on an offset column; rigid spin about the "
                "vertical at yaw 0-180 deg, rates 0 / 0.05 / 0.2 rad/s, gravity, quasi-static modal state.",
        against="The Newton-Euler reaction of the rigid body about the TP point (exact); the closed form of the "
                "pre-v4 error.",
        result=f"updated correction: max relative error {v4_max:.1e} (tolerance {V4_TOL:g}); pre-v4 error up to "
               f"{max(max(v['pre_v4_dM']) for v in res.values()) / 1e6:.3g} MN m and "
               f"{max(max(v['pre_v4_dF']) for v in res.values()) / 1e3:.3g} kN, matching its closed form to "
               f"{pred_max:.1e}.",
        figures=figs, tables=[("pre-v4 error |dF| [N] / |dM| [N m]", ["yaw [deg]", *(f"{r} rad/s" for r in rates)],
                               rows)])
