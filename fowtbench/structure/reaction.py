"""Reaction load of a Craig-Bampton substructure at the transition piece (TP).

Three forms, selectable by name (:data:`REACTION_FORMS`), all from Wang & Jonkman,
DeepWind 2025:

``"original"`` (slide 11, "Re-arranging gives the following expression"):
    -F_React = -[M_Bm K_mm] q - [M_Bm C_mm] q' - [M_Bm M_mB] U'' + [M_Bm Phi_m^T] F_L
               + C_BB U' + M_BB U'' - [T_I^T Phi_R^T] F_L - T_I^T F_R   (+ K_BB U_TP)
    (K_BB U_TP is zero for a floating structure; kept for bottom-fixed ones.)

``"pre_v4"`` (slide 11, "Existing floating correction implementation", SubDyn's
``GuyanLoadCorrection`` before OpenFAST v4): the q_m terms rotated with R_b2g,
    -F_React = -R M_Bm K_mm q - R M_Bm C_mm q' - R M_Bm M_mB R^T U'' + R M_Bm Phi_m^T R^T F_L
               + C_BB U' + M_BB U'' - T_I^T Phi_R^T F_L - T_I^T F_R
    the rigid-body part still linear (small rotation only).

``"v4"`` (slide 12, "Updated floating correction for unrestricted rigid-body motion"):
    -F_React = -R M_Bm K_mm q - R M_Bm C_mm q' - R M_Bm M_mB R^T [V'; w'] + R M_Bm Phi_m^T R^T F_L
               + R C_BB R^T [V; w] + R M_BB R^T [V'; w']
               + [m_BB w x (w x R r_PG); w x (R I_BB R^T) w]
               - R T_I^T Phi_R^T R^T F_L - R T_I^T R^T F_R
    no K_BB term (floating), and the self-weight recomputed at the instantaneous
    Guyan orientation R (as OpenFAST v4 does): F_L, F_R include the consistent weight
    of the structure for the gravity vector R^T g seen in the body frame.

Here R = R_b2g is the 6x6 block-diagonal rotation (body -> earth) applied to wrenches
and twists, and per node to nodal load vectors; R_g2b = R^T.

Sign convention: ``F_React`` is the wrench the substructure exerts on the structure
above the TP (the platform / ElastoDyn), about the TP reference point, earth frame
[N, N m]. A substructure hanging still under gravity pulls the TP down: F_React =
weight. Every form is returned split into an acceleration-independent wrench and a
6x6 mass matrix, as the load-module interface wants (modules.Loads):
``F_React = wrench - mass @ [V'; w']``.

External loads ``F_ext`` are a constrained-DOF nodal load vector of the FE model
(``FEModel.nodal_load``) in the earth frame; gravity is added here per form:
"original"/"pre_v4" use the weight computed once in the reference configuration
(the pre-v4 behaviour), "v4" recomputes it at the instantaneous orientation.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from ..frames import spatial_transform
from .craig_bampton import CraigBampton

REACTION_FORMS = ("original", "pre_v4", "v4")


@dataclass(frozen=True)
class TPMotion:
    """Rigid (Guyan) motion of the TP reference point, earth frame.

    R: body -> earth rotation (R_b2g); velocity V_TP [m/s], omega [rad/s],
    acceleration V_TP' [m/s^2], alpha = omega' [rad/s^2]; displacement [m] from the
    reference position (enters only the K_BB term of bottom-fixed structures)."""

    R: np.ndarray = field(default_factory=lambda: np.eye(3))
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    omega: np.ndarray = field(default_factory=lambda: np.zeros(3))
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(3))
    alpha: np.ndarray = field(default_factory=lambda: np.zeros(3))
    displacement: np.ndarray = field(default_factory=lambda: np.zeros(3))

    @property
    def U(self) -> np.ndarray:
        """U_TP: displacement and rotation vector (small-rotation angles) [m, rad]."""
        return np.concatenate([self.displacement, Rotation.from_matrix(self.R).as_rotvec()])

    @property
    def Ud(self) -> np.ndarray:
        return np.concatenate([self.velocity, self.omega])

    @property
    def Udd(self) -> np.ndarray:
        return np.concatenate([self.acceleration, self.alpha])


@dataclass(frozen=True)
class ReactionLoad:
    """F_React = wrench - mass @ [V'; w'] (earth frame, about the TP point)."""

    wrench: np.ndarray
    mass: np.ndarray

    def total(self, acc6: np.ndarray) -> np.ndarray:
        return self.wrench - self.mass @ np.asarray(acc6, float)


def rot6(R: np.ndarray) -> np.ndarray:
    """6x6 block-diagonal rotation blockdiag(R, R) for wrenches and twists."""
    out = np.zeros((6, 6))
    out[:3, :3] = R
    out[3:, 3:] = R
    return out


def rotate_nodal(v: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Rotate every node's force and moment triplet of a constrained-DOF vector by R
    (constrained vectors are node-major with 6 DOFs per independent node)."""
    return (np.asarray(v, float).reshape(-1, 2, 3) @ R.T).reshape(-1)


def gravity_loads(cb: CraigBampton, form: str, R: np.ndarray, g: float) -> np.ndarray:
    """Self-weight as a constrained-DOF load vector in the earth frame for each form:
    fixed reference-configuration weight ("original", "pre_v4") or the weight at the
    instantaneous orientation ("v4": computed in the body frame for R^T g, rotated)."""
    g_vec = np.array([0.0, 0.0, -g])
    if form == "v4":
        return rotate_nodal(cb.G_trans @ (R.T @ g_vec), R)
    return cb.G_trans @ g_vec


def _check(cb: CraigBampton, form: str) -> None:
    if form not in REACTION_FORMS:
        raise ValueError(f"unknown reaction form {form!r}; expected one of {REACTION_FORMS}")
    if form != "original" and not cb.floating:
        raise ValueError(f"the {form!r} floating correction applies to floating substructures only "
                         "(this one has reaction joints); use 'original'")


def _projected_loads(cb: CraigBampton, form: str, R: np.ndarray, F_ext, g: float):
    """(TP wrench T_I^T (F_R + Phi_R^T F_L), modal loads Phi_m^T F_L) of gravity plus the
    external loads: in the earth frame for "original" (both) and for the TP part of
    "pre_v4"; in the body frame (loads rotated by R^T first) for the modal part of
    "pre_v4" and everything of "v4". Returns (tp_earth, m_earth, tp_body, m_body); the
    entries a form does not use are None."""
    g_vec = np.array([0.0, 0.0, -g])
    tp_e = m_e = tp_b = m_b = None
    if form in ("original", "pre_v4"):
        tp_e = cb.P_TP @ (cb.G_trans @ g_vec)  # weight fixed in the reference configuration
        m_e = cb.P_m @ (cb.G_trans @ g_vec)
        if F_ext is not None:
            tp_e = tp_e + cb.P_TP @ F_ext
            m_e = m_e + cb.P_m @ F_ext
    if form in ("pre_v4", "v4"):
        g_b = R.T @ g_vec
        if form == "v4":  # self-weight at the instantaneous orientation
            tp_b = cb.P_TP @ (cb.G_trans @ g_b)
            m_b = cb.P_m @ (cb.G_trans @ g_b)
        else:  # the reference weight seen in the body frame: rotate the earth-frame loads
            Fg_b = rotate_nodal(cb.G_trans @ g_vec, R.T)
            tp_b, m_b = cb.P_TP @ Fg_b, cb.P_m @ Fg_b
        if F_ext is not None:
            Fb = rotate_nodal(F_ext, R.T)
            tp_b = tp_b + cb.P_TP @ Fb
            m_b = m_b + cb.P_m @ Fb
    return tp_e, m_e, tp_b, m_b


def _inputs(cb: CraigBampton, form: str, motion: TPMotion, q, qd, F_ext):
    """The reaction functions' arguments checked and as arrays: modal states (zero by
    default), external nodal loads (or None) and the TP rotation matrix."""
    _check(cb, form)
    nm = cb.n_modes
    q = np.zeros(nm) if q is None else np.asarray(q, float)
    qd = np.zeros(nm) if qd is None else np.asarray(qd, float)
    F_ext = None if F_ext is None else np.asarray(F_ext, float)
    return q, qd, F_ext, np.asarray(motion.R, float)


def reaction_load(cb: CraigBampton, form: str, motion: TPMotion, q=None, qd=None, F_ext=None,
                  g: float = 9.80665) -> ReactionLoad:
    """TP reaction load of the reduced substructure (module docstring; Wang & Jonkman,
    DeepWind 2025, slides 11-12). q, qd: modal states [-], [1/s] (default zero); F_ext:
    external nodal loads (constrained DOFs, earth frame) or None; g [m/s^2]."""
    q, qd, F_ext, Rm = _inputs(cb, form, motion, q, qd, F_ext)
    R6 = rot6(Rm)
    tp_e, m_e, tp_b, m_b = _projected_loads(cb, form, Rm, F_ext, g)
    if form == "original":
        mass = cb.M_BB - cb.M_Bm @ cb.M_mB
        rest = (-cb.M_Bm @ (cb.K_mm @ q) - cb.M_Bm @ (cb.C_mm @ qd) + cb.M_Bm @ m_e
                + cb.C_BB @ motion.Ud + cb.K_BB @ motion.U - tp_e)
        return ReactionLoad(-rest, mass)
    elastic = R6 @ (-cb.M_Bm @ (cb.K_mm @ q) - cb.M_Bm @ (cb.C_mm @ qd) + cb.M_Bm @ m_b)
    if form == "pre_v4":
        mass = cb.M_BB - R6 @ cb.M_Bm @ cb.M_mB @ R6.T
        rest = elastic + cb.C_BB @ motion.Ud - tp_e
        return ReactionLoad(-rest, mass)
    # v4
    w = np.asarray(motion.omega, float)
    mass = R6 @ (cb.M_BB - cb.M_Bm @ cb.M_mB) @ R6.T
    r = Rm @ cb.r_PG
    I_g = Rm @ cb.I_BB @ Rm.T
    gyro = np.concatenate([cb.mass * np.cross(w, np.cross(w, r)), np.cross(w, I_g @ w)])
    rest = elastic + R6 @ cb.C_BB @ R6.T @ motion.Ud + gyro - R6 @ tp_b
    return ReactionLoad(-rest, mass)


def modal_acceleration(cb: CraigBampton, form: str, motion: TPMotion, q=None, qd=None, F_ext=None,
                       g: float = 9.80665) -> tuple[np.ndarray, np.ndarray]:
    """The modal EoM solved for q_m'' (second row of the reduced EoM, slides 10-12):
    ``q'' = f - B @ [V'; w']``; returns (f, B).

    original: f = Phi_m^T F_L - C_mm q' - K_mm q, B = M_mB; floating corrections: the
    same in the frame following the Guyan motion, f = Phi_m^T R^T F_L - ..., B = M_mB R^T.
    Consistent with :func:`reaction_load`, which eliminates q'' with this equation.
    """
    q, qd, F_ext, Rm = _inputs(cb, form, motion, q, qd, F_ext)
    _, m_e, _, m_b = _projected_loads(cb, form, Rm, F_ext, g)
    if form == "original":
        return m_e - cb.C_mm @ qd - cb.K_mm @ q, cb.M_mB
    return m_b - cb.C_mm @ qd - cb.K_mm @ q, cb.M_mB @ rot6(Rm).T


def shift_to_reference(rl: ReactionLoad, r: np.ndarray, omega: np.ndarray) -> ReactionLoad:
    """The reaction about another point O of the platform, as a function of O's
    acceleration: r is the vector from O to the TP point (earth frame) [m], omega the
    angular velocity [rad/s]. With a_TP = a_O + alpha x r + w x (w x r), i.e.
    acc_TP = T acc_O + [w x (w x r); 0] (T = frames.spatial_transform(r)), and wrenches
    moved back by T^T: wrench_O = T^T (wrench - mass @ [w x (w x r); 0]), mass_O = T^T mass T.
    (For load modules, which report loads at the platform reference point.)"""
    T = spatial_transform(np.asarray(r, float))
    w = np.asarray(omega, float)
    cen = np.concatenate([np.cross(w, np.cross(w, r)), np.zeros(3)])
    return ReactionLoad(T.T @ (rl.wrench - rl.mass @ cen), T.T @ rl.mass @ T)


def shift_modal_to_reference(f: np.ndarray, B: np.ndarray, r: np.ndarray, omega: np.ndarray):
    """The modal equation q'' = f - B acc_TP rewritten for the acceleration of a point O
    (r from O to the TP, earth frame): q'' = f' - B' acc_O (see :func:`shift_to_reference`)."""
    T = spatial_transform(np.asarray(r, float))
    w = np.asarray(omega, float)
    cen = np.concatenate([np.cross(w, np.cross(w, r)), np.zeros(3)])
    return f - B @ cen, B @ T


def rigid_body_reaction(mass: float, r_PG: np.ndarray, I_P: np.ndarray, motion: TPMotion, g: float = 9.80665,
                        F_ext_wrench: np.ndarray | None = None) -> np.ndarray:
    """Newton-Euler reaction at the TP of a rigid body (independent reference).

    mass [kg]; r_PG: centre of mass from the TP point P, body axes [m]; I_P: inertia about
    P, body axes [kg m^2]; F_ext_wrench: external wrench about P, earth frame. With
    r = R r_PG, J = R I_P R^T, the wrench the platform applies to the body is
    F_P = m (a_P + alpha x r + w x (w x r)) - m g - F_ext,
    M_P = J alpha + w x J w + m r x (a_P - g) - M_ext; F_React = -[F_P; M_P].
    (About a moving point P: M_P = J alpha + w x J w + m r x a_P, the form whose
    gyroscopic term equals the paper's w x (R I_BB R^T) w with I_BB about P.)
    """
    R = np.asarray(motion.R, float)
    r = R @ np.asarray(r_PG, float)
    J = R @ np.asarray(I_P, float) @ R.T
    w, a, al = (np.asarray(x, float) for x in (motion.omega, motion.acceleration, motion.alpha))
    gv = np.array([0.0, 0.0, -g])
    F = mass * (a + np.cross(al, r) + np.cross(w, np.cross(w, r))) - mass * gv
    M = J @ al + np.cross(w, J @ w) + mass * np.cross(r, a - gv)
    out = np.concatenate([F, M])
    if F_ext_wrench is not None:
        out = out - np.asarray(F_ext_wrench, float)
    return -out
