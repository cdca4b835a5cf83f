"""TP reaction load forms (Wang & Jonkman, DeepWind 2025, slides 11-12) against rigid-body
Newton-Euler mechanics."""
from pathlib import Path

import numpy as np
import pytest

from fowtbench.frames import rot_z, rot_zyx
from fowtbench.structure.config import load_structure_file
from fowtbench.structure.fem import rigid_body_properties
from fowtbench.structure.reaction import (REACTION_FORMS, TPMotion, gravity_loads, modal_acceleration,
                                          reaction_load, rigid_body_reaction, rot6, rotate_nodal)

CASES = Path(__file__).resolve().parents[1] / "cases"
G = 9.80665


@pytest.fixture(scope="module")
def offset_semi():
    """The semi with its TP point moved off the centre column (as for a turbine on an
    offset column, a case of the Wang & Jonkman 2025, slide 2): r_PG then has a horizontal part."""
    import dataclasses

    from fowtbench.structure.craig_bampton import reduce
    from fowtbench.structure.fem import assemble

    sec = load_structure_file(CASES / "structures" / "oc4semi.toml", "substructure")
    frame = dataclasses.replace(sec.frame, interface=(24,), tp_point=np.array([-28.8675, 0.0, 10.0]))
    m, c, J = rigid_body_properties(frame)
    return reduce(assemble(frame), 12), (m, c - frame.tp_point, J)


def quasi_static_q(cb, form, motion, g):
    """Modal state in quasi-static balance with the loads (q' = q'' = 0): the substructure
    then moves rigidly (no elastic vibration), and the reaction must be the rigid body's."""
    f0, B = modal_acceleration(cb, form, motion, g=g)  # q = 0
    return np.linalg.solve(cb.K_mm, f0 - B @ motion.Udd)


@pytest.mark.parametrize("rate", [0.05, 0.2, 0.5])
@pytest.mark.parametrize("yaw", [0.0, 0.7, 2.5])
def test_v4_spinning_rigidly_about_vertical_is_exact(offset_semi, rate, yaw):
    """Rigid spin about the vertical at constant rate, q_m = 0, no gravity (so q_m = 0 is
    an exact solution of the modal equation): the updated correction gives the exact
    centripetal force -m w x (w x r) and gyroscopic moment -w x J w, computed
    independently from the geometry; the pre-v4 correction gives zero reaction, i.e.
    misses exactly m w^2 r_h and w x J w."""
    cb, (m, r0, J) = offset_semi
    R = rot_z(yaw)
    w = np.array([0.0, 0.0, rate])
    motion = TPMotion(R=R, omega=w, velocity=np.array([1.0, -0.5, 0.0]))
    exact = rigid_body_reaction(m, r0, J, motion, g=0.0)
    # independent closed forms
    r = R @ r0
    r_h = np.array([r[0], r[1], 0.0])
    assert np.allclose(exact[:3], m * rate**2 * r_h, rtol=1e-12)
    f0, B = modal_acceleration(cb, "v4", motion, g=0.0)
    assert np.abs(f0).max() == 0.0  # q_m = 0 stays a solution
    v4 = reaction_load(cb, "v4", motion, g=0.0).total(motion.Udd)
    assert np.allclose(v4, exact, rtol=1e-9, atol=1e-9 * np.abs(exact).max())
    old = reaction_load(cb, "pre_v4", motion, g=0.0).total(motion.Udd)
    assert np.allclose(old, 0.0, atol=1e-6 * np.abs(exact).max())
    err_F = np.linalg.norm(old[:3] - exact[:3])
    assert err_F == pytest.approx(m * rate**2 * np.linalg.norm(r_h), rel=1e-9)
    J_g = R @ J @ R.T
    assert np.allclose(old[3:] - exact[3:], np.cross(w, J_g @ w), rtol=1e-8, atol=1e-9 * np.abs(exact).max())


def test_old_correction_error_table(offset_semi, capsys):
    """How wrong the pre-v4 correction is for a rigidly spinning substructure under
    gravity (quasi-static modal state), vs yaw angle and rate. Force error = centripetal
    m w^2 r_h, independent of yaw; moment error = gyroscopic w x J w plus the weight moment
    taken with the unrotated lever arm, m ((I - R) r_PG) x g, which grows as 2 sin(yaw/2).
    The updated correction is exact (to round-off) everywhere in the table."""
    cb, (m, r0, J) = offset_semi
    gv = np.array([0.0, 0.0, -G])
    rows = []
    for yaw in np.radians([0.0, 10.0, 45.0, 90.0, 180.0]):
        for rate in (0.0, 0.05, 0.2):
            motion = TPMotion(R=rot_z(yaw), omega=np.array([0.0, 0.0, rate]))
            exact = rigid_body_reaction(m, r0, J, motion, g=G)
            v4 = reaction_load(cb, "v4", motion, q=quasi_static_q(cb, "v4", motion, G), g=G).total(motion.Udd)
            old = reaction_load(cb, "pre_v4", motion, q=quasi_static_q(cb, "pre_v4", motion, G), g=G).total(motion.Udd)
            R = rot_z(yaw)
            w = np.array([0.0, 0.0, rate])
            pred_F = m * rate**2 * np.linalg.norm((R @ r0)[:2])
            pred_M = np.cross(w, R @ J @ R.T @ w) + np.cross(m * (np.eye(3) - R) @ r0, gv)
            scale = np.abs(exact).max()
            assert np.allclose(v4, exact, rtol=1e-9, atol=1e-9 * scale)
            assert np.linalg.norm(old[:3] - exact[:3]) == pytest.approx(pred_F, rel=1e-6, abs=1e-9 * scale)
            assert np.allclose(old[3:] - exact[3:], pred_M, rtol=1e-6, atol=1e-8 * scale)
            rows.append((np.degrees(yaw), rate, np.linalg.norm(old[:3] - exact[:3]), np.linalg.norm(old[3:] - exact[3:]),
                         np.linalg.norm(v4 - exact)))
    with capsys.disabled():
        print("\npre-v4 floating correction error, offset-column TP (m = %.4g kg, |r_h| = %.2f m)" % (m, np.hypot(*r0[:2])))
        print("  yaw[deg] rate[rad/s]  |dF| [N]      |dM| [N m]     |v4 - exact|")
        for r in rows:
            print("  %7.1f  %6.2f      %11.4e  %11.4e  %9.2e" % r)
    # the error does depend on both yaw (moment) and rate (force): it is not a constant offset
    assert rows[-1][3] > 10 * rows[1][3] and rows[2][2] > rows[1][2] > 0


def test_v4_equals_newton_euler_for_arbitrary_rigid_motion(offset_semi):
    """Arbitrary large rotation, angular velocity, translational and angular
    acceleration, gravity: with the modal state in quasi-static balance (the structure
    moves rigidly) the updated correction equals the Newton-Euler reaction of the rigid
    body about the moving TP point."""
    cb, (m, r0, J) = offset_semi
    rng = np.random.default_rng(5)
    for _ in range(6):
        R = rot_zyx(*rng.uniform(-np.pi, np.pi, 3) * np.array([1.0, 0.45, 1.0]))
        motion = TPMotion(R=R, velocity=rng.normal(size=3), omega=rng.normal(size=3) * 0.3,
                          acceleration=rng.normal(size=3) * 2.0, alpha=rng.normal(size=3) * 0.1)
        q = quasi_static_q(cb, "v4", motion, G)
        f, B = modal_acceleration(cb, "v4", motion, q=q, g=G)
        assert np.abs(f - B @ motion.Udd).max() < 1e-9 * np.abs(f).max()
        got = reaction_load(cb, "v4", motion, q=q, g=G).total(motion.Udd)
        exact = rigid_body_reaction(m, r0, J, motion, g=G)
        assert np.allclose(got, exact, rtol=1e-9, atol=1e-9 * np.abs(exact).max())


def test_free_fall_and_small_motion_limit(offset_semi):
    """Free fall (TP acceleration = g, no rotation): every form gives zero reaction. At
    the reference orientation and at rest all three forms agree (they differ only by the
    large-rotation terms)."""
    cb, _ = offset_semi
    fall = TPMotion(acceleration=np.array([0.0, 0.0, -G]))
    for form in REACTION_FORMS:
        rl = reaction_load(cb, form, fall)
        # relative to the weight wrench that the inertia cancels
        assert np.abs(rl.total(fall.Udd)).max() < 1e-12 * np.abs(rl.wrench).max()
    rng = np.random.default_rng(1)
    q, qd = rng.normal(size=cb.n_modes) * 1e-3, rng.normal(size=cb.n_modes) * 1e-3
    F_ext = cb.fe.nodal_load({int(cb.fe.joint_node[11]): rng.normal(size=6) * 1e5})
    rest = TPMotion(acceleration=np.array([0.1, 0.0, 0.2]), alpha=np.array([0.0, 0.01, 0.0]))
    out = [reaction_load(cb, f, rest, q, qd, F_ext).total(rest.Udd) for f in REACTION_FORMS]
    assert np.allclose(out[0], out[1], rtol=1e-12) and np.allclose(out[0], out[2], rtol=1e-10)


def test_v4_body_frame_loads_invariant_under_rigid_rotation(offset_semi):
    """Rotating the whole problem (orientation, velocities, accelerations, external nodal
    loads) by R0: with the updated correction the body-frame reaction R^T F_React does not
    change (for any R0 without gravity, for a yaw R0 with gravity, which it leaves
    invariant). The pre-v4 correction is not invariant: its change is printed."""
    cb, (m, r0, J) = offset_semi
    rng = np.random.default_rng(7)
    R = rot_zyx(0.05, -0.08, 0.3)
    mo = TPMotion(R=R, velocity=np.array([0.5, 0.1, 0.0]), omega=np.array([0.01, -0.02, 0.15]),
                  acceleration=np.array([0.2, -0.1, 0.05]), alpha=np.array([0.001, 0.002, -0.01]))
    q, qd = rng.normal(size=cb.n_modes) * 1e-3, rng.normal(size=cb.n_modes) * 1e-2
    F_ext = cb.fe.nodal_load({int(cb.fe.joint_node[j]): rng.normal(size=6) * 1e5 for j in (11, 21, 31)})

    def body_reaction(form, R0, g):
        mr = TPMotion(R=R0 @ mo.R, velocity=R0 @ mo.velocity, omega=R0 @ mo.omega,
                      acceleration=R0 @ mo.acceleration, alpha=R0 @ mo.alpha)
        F = reaction_load(cb, form, mr, q, qd, rotate_nodal(F_ext, R0), g).total(mr.Udd)
        return rot6(mr.R).T @ F

    for R0, g in ((rot_zyx(0.9, -0.4, 2.0), 0.0), (rot_z(2.2), G), (rot_z(-0.8), G)):
        ref = body_reaction("v4", np.eye(3), g)
        assert np.allclose(body_reaction("v4", R0, g), ref, rtol=1e-10, atol=1e-10 * np.abs(ref).max())
        old_ref = body_reaction("pre_v4", np.eye(3), g)
        change = np.abs(body_reaction("pre_v4", R0, g) - old_ref).max() / np.abs(old_ref).max()
        print(f"pre-v4 body-frame reaction change under the rotation: {change:.3e} (relative)")
        assert change > 1e-3


def test_modal_elimination_is_consistent(offset_semi):
    """Each form's reaction equals the first row of the reduced EoM with q_m'' from its
    own modal equation: -F_React = M_BB' U'' + M_Bm' q'' + (rest), i.e. the paper's
    rearrangement was done without algebra slips (checked numerically for all forms)."""
    cb, _ = offset_semi
    rng = np.random.default_rng(3)
    R = rot_zyx(0.1, 0.05, 1.2)
    mo = TPMotion(R=R, velocity=rng.normal(size=3), omega=rng.normal(size=3) * 0.1,
                  acceleration=rng.normal(size=3), alpha=rng.normal(size=3) * 0.05)
    q, qd = rng.normal(size=cb.n_modes) * 1e-2, rng.normal(size=cb.n_modes) * 1e-2
    for form in REACTION_FORMS:
        rl = reaction_load(cb, form, mo, q, qd, g=G)
        f, B = modal_acceleration(cb, form, mo, q, qd, g=G)
        qdd = f - B @ mo.Udd
        # un-eliminated first row, written independently per form
        F = gravity_loads(cb, form, R, G)
        R6 = rot6(R)
        if form == "original":
            F_R, F_L = cb.split(F)
            lhs = cb.M_BB @ mo.Udd + cb.M_Bm @ qdd + cb.C_BB @ mo.Ud - cb.T_I.T @ (F_R + cb.Phi_R.T @ F_L)
        elif form == "pre_v4":
            F_R, F_L = cb.split(F)
            lhs = cb.M_BB @ mo.Udd + R6 @ cb.M_Bm @ qdd + cb.C_BB @ mo.Ud - cb.T_I.T @ (F_R + cb.Phi_R.T @ F_L)
        else:
            F_Rb, F_Lb = cb.split(rotate_nodal(F, R.T))
            w = mo.omega
            gyro = np.concatenate([cb.mass * np.cross(w, np.cross(w, R @ cb.r_PG)), np.cross(w, R @ cb.I_BB @ R.T @ w)])
            lhs = (R6 @ cb.M_BB @ R6.T @ mo.Udd + R6 @ cb.M_Bm @ qdd + R6 @ cb.C_BB @ R6.T @ mo.Ud + gyro
                   - R6 @ cb.T_I.T @ (F_Rb + cb.Phi_R.T @ F_Lb))
        assert np.allclose(-rl.total(mo.Udd), lhs, rtol=1e-10, atol=1e-10 * np.abs(lhs).max())


def test_floating_corrections_reject_bottom_fixed_and_unknown_form(offset_semi):
    """The floating corrections are for floating structures only; unknown names fail."""
    from fowtbench.structure.craig_bampton import reduce
    from fowtbench.structure.fem import Frame, Member, Reaction, Section, assemble

    sec = Section.circular("s", 2.0, 0.05, 210e9, 80.8e9, 7850.0)
    joints = {1: np.zeros(3), 2: np.array([0.0, 0.0, 20.0])}
    cb_fixed = reduce(assemble(Frame(joints, (Member(1, 1, 2, "beam", sec, sec, "euler_bernoulli", 4),), (2,),
                                     joints[2].copy(), reactions=(Reaction(1),))), 3)
    # bottom-fixed, original form: a static TP displacement U gives the stiffness reaction -K_BB U
    # on top of the weight
    U = TPMotion(displacement=np.array([0.01, 0.0, 0.0]))
    F = reaction_load(cb_fixed, "original", U, g=0.0).total(U.Udd)
    assert np.allclose(F, -cb_fixed.K_BB @ U.U, rtol=1e-12)
    for form in ("pre_v4", "v4"):
        with pytest.raises(ValueError, match="floating substructures only"):
            reaction_load(cb_fixed, form, TPMotion())
    with pytest.raises(ValueError, match="unknown reaction form"):
        reaction_load(offset_semi[0], "v5", TPMotion())


def test_shift_to_platform_reference_point(offset_semi):
    """The v4 reaction moved to another platform point O (e.g. the platform reference point
    at the SWL) equals the Newton-Euler reaction of the rigid body written about O directly,
    as a function of O's acceleration (quasi-static modal state, arbitrary motion)."""
    from fowtbench.structure.reaction import shift_modal_to_reference, shift_to_reference

    cb, (m, r0, J) = offset_semi
    rng = np.random.default_rng(11)
    o_body = np.array([3.0, -2.0, -10.0]) - np.array([-28.8675, 0.0, 10.0])  # O relative to the TP, body axes
    for _ in range(4):
        R = rot_zyx(*rng.uniform(-1, 1, 3))
        w, al, aO = rng.normal(size=3) * 0.2, rng.normal(size=3) * 0.05, rng.normal(size=3)
        r = R @ (-o_body)  # from O to the TP
        a_tp = aO + np.cross(al, r) + np.cross(w, np.cross(w, r))
        mo = TPMotion(R=R, omega=w, acceleration=a_tp, alpha=al)
        q = quasi_static_q(cb, "v4", mo, G)
        rl = shift_to_reference(reaction_load(cb, "v4", mo, q=q, g=G), r, w)
        got = rl.total(np.concatenate([aO, al]))
        # rigid body about O: CM offset r0 - o_body, inertia about O by the parallel-axis theorem
        rO = r0 - o_body
        J_O = J - m * (r0 @ r0 * np.eye(3) - np.outer(r0, r0))  # about the CM
        J_O = J_O + m * (rO @ rO * np.eye(3) - np.outer(rO, rO))
        exact = rigid_body_reaction(m, rO, J_O, TPMotion(R=R, omega=w, acceleration=aO, alpha=al), g=G)
        assert np.allclose(got, exact, rtol=1e-9, atol=1e-9 * np.abs(exact).max())
        f, B = modal_acceleration(cb, "v4", mo, q=q, g=G)
        f2, B2 = shift_modal_to_reference(f, B, r, w)
        assert np.allclose(f2 - B2 @ np.concatenate([aO, al]), f - B @ mo.Udd, atol=1e-9 * np.abs(f).max())


@pytest.mark.slow
def test_original_form_reaction_converges_to_full_fe_dynamic_stiffness():
    """Bottom-fixed tripod, harmonic TP motion U = U0 cos(W t) below the first frequency,
    undamped: at t = 0 (U = U0, U'' = -W^2 U0, q = q0, q' = 0 with q0 the steady modal
    response) the paper's original reaction expression must equal the full FE model's TP
    load T_I^T [(K_RR - W^2 M_RR) U_R + (K_RL - W^2 M_RL) U_L] with U_L from the full
    interior equations. The difference falls as modes are added and vanishes with all."""
    import sys
    from pathlib import Path as _P

    from scipy.spatial.transform import Rotation

    from fowtbench.structure.craig_bampton import reduce
    from fowtbench.structure.fem import assemble

    sys.path.insert(0, str(_P(__file__).parent))
    from test_craig_bampton import jacket_like

    fe = assemble(jacket_like(False))
    U0 = np.array([0.02, -0.01, 0.005, 0.001, -0.002, 0.0015])
    f1 = fe.eigen(1)[0][0]
    Wf = 2 * np.pi * 0.6 * f1
    cb0 = reduce(fe, 0)
    R_, L_ = cb0.R, cb0.L
    K, M = fe.K, fe.M
    D = lambda a, b: K[np.ix_(a, b)] - Wf**2 * M[np.ix_(a, b)]  # noqa: E731
    U_R = cb0.T_I @ U0
    U_L = np.linalg.solve(D(L_, L_), -D(L_, R_) @ U_R)
    F_full = cb0.T_I.T @ (D(R_, R_) @ U_R + D(R_, L_) @ U_L)
    errs = []
    n_all = len(L_)
    for nm in (2, 8, 32, n_all):
        cb = reduce(fe, nm)
        Udd = -Wf**2 * U0
        # steady modal response: (K_mm - W^2) q0 = -M_mB U'' (modal equation, no loads)
        q0 = np.linalg.solve(cb.K_mm - Wf**2 * np.eye(nm), -cb.M_mB @ Udd)
        mo = TPMotion(R=Rotation.from_rotvec(U0[3:]).as_matrix(), displacement=U0[:3], acceleration=Udd[:3],
                      alpha=Udd[3:])
        F = reaction_load(cb, "original", mo, q=q0, g=0.0).total(Udd)
        errs.append(np.abs(-F - F_full).max() / np.abs(F_full).max())
    print("original-form reaction vs full FE dynamic stiffness, rel. error vs modes:", errs)
    assert errs[-1] < 1e-8 and errs[0] > errs[1] > errs[2] > errs[-1]
