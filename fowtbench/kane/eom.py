"""Kane's equations F_r + F_r* = 0, assembled numerically.

Wang & Jonkman, DeepWind 2025, slide 6: generalised active forces
F_r = sum_i ^E v_r^{X_i} . F^{X_i} + ^E omega_r^{N_i} . M^{N_i} and generalised inertia
forces F_r* = sum_i ^E v_r^{X_i} . (-m^{N_i} ^E a^{X_i}) + ^E omega_r^{N_i} . (-^E H_dot^{N_i}).
With a = V u_dot + a_rem and alpha = Omega u_dot + alpha_rem (see :mod:`.kinematics`),
F_r* = -M(q) u_dot + f*(q, u), and the EoM are M u_dot = f* + F.
"""
from __future__ import annotations

import numpy as np

from .. import jit
from ..frames import cross

from .kinematics import FrameKinematics, PointKinematics, point_fixed_in


def rigid_body_inertia(mass: float, inertia_body: np.ndarray, cm: PointKinematics,
                       frame: FrameKinematics) -> tuple[np.ndarray, np.ndarray]:
    """Contribution of one rigid body N with centre of mass X to the generalised mass
    matrix and to the velocity-dependent generalised inertia forces f*:
    M = m V^T V + Omega^T I Omega;  f* = -m V^T a_rem - Omega^T (I alpha_rem + omega x I omega),
    with I = R I_body R^T the earth-frame inertia about X (^E H_dot = I alpha + omega x I omega).
    """
    I = frame.R @ inertia_body @ frame.R.T
    V, Om = cm.partials, frame.partials
    M = mass * V.T @ V + Om.T @ I @ Om
    Iw = I @ frame.omega
    f = -mass * V.T @ cm.accel_rem - Om.T @ (I @ frame.alpha_rem + cross(frame.omega, Iw))
    return M, f


def rigid_body_with_gravity(mass: float, inertia_body: np.ndarray, cm_body: np.ndarray, g: float,
                            frame: FrameKinematics, origin: PointKinematics) -> tuple[np.ndarray, np.ndarray]:
    """(M, f) of one rigid body fixed in ``frame`` with its centre of mass at ``cm_body``
    (body coordinates from ``origin``) under gravity g along -z: the composition
    :func:`~.kinematics.point_fixed_in`, :func:`rigid_body_inertia` and
    :func:`generalized_active` of the weight (seed p. 6, F_r + F_r* = 0). Compiled (one
    kernel instead of ~25 small numpy calls) unless ``FOWTBENCH_NO_JIT=1``; the reference
    is that composition (tests/test_perf_kane.py compares them)."""
    if jit.available():
        N = frame.partials.shape[1]
        M, f = np.empty((N, N)), np.empty(N)
        _rigid_body_with_gravity(float(mass), inertia_body, cm_body, float(g), frame.R, frame.partials, frame.omega,
                                 frame.alpha_rem, origin.partials, origin.accel_rem, M, f)
        return M, f
    cm = point_fixed_in(frame, origin, cm_body)
    M, f = rigid_body_inertia(mass, inertia_body, cm, frame)
    return M, f + generalized_active(cm, frame, np.array([0.0, 0.0, -mass * g]), np.zeros(3))


@jit.njit
def _rigid_body_with_gravity(m, Ib, cb, g, R, Om, w, alrem, Vo, arem_o, M, f):
    """Kernel of :func:`rigid_body_with_gravity`, written out: r = R cb;
    V = V_o - r x Om; a_rem = a_rem,o + alpha_rem x r + w x (w x r); I = R Ib R^T;
    M = m V^T V + Om^T I Om; f = -m V^T a_rem - Om^T (I alpha_rem + w x I w) - m g V^T z."""
    N = Om.shape[1]
    r = np.zeros(3)
    for i in range(3):
        for k in range(3):
            r[i] += R[i, k] * cb[k]
    V = np.empty((3, N))
    for j in range(N):
        V[0, j] = Vo[0, j] - (r[1] * Om[2, j] - r[2] * Om[1, j])
        V[1, j] = Vo[1, j] - (r[2] * Om[0, j] - r[0] * Om[2, j])
        V[2, j] = Vo[2, j] - (r[0] * Om[1, j] - r[1] * Om[0, j])
    wr0, wr1, wr2 = w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2], w[0] * r[1] - w[1] * r[0]
    a = np.empty(3)
    a[0] = arem_o[0] + (alrem[1] * r[2] - alrem[2] * r[1]) + (w[1] * wr2 - w[2] * wr1)
    a[1] = arem_o[1] + (alrem[2] * r[0] - alrem[0] * r[2]) + (w[2] * wr0 - w[0] * wr2)
    a[2] = arem_o[2] + (alrem[0] * r[1] - alrem[1] * r[0]) + (w[0] * wr1 - w[1] * wr0)
    RI = np.zeros((3, 3))
    for i in range(3):
        for k in range(3):
            for l in range(3):
                RI[i, l] += R[i, k] * Ib[k, l]
    I = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            for l in range(3):
                I[i, j] += RI[i, l] * R[j, l]
    Iw = np.zeros(3)
    Ia = np.zeros(3)
    for i in range(3):
        for k in range(3):
            Iw[i] += I[i, k] * w[k]
            Ia[i] += I[i, k] * alrem[k]
    h = np.empty(3)  # I alpha_rem + w x I w
    h[0] = Ia[0] + (w[1] * Iw[2] - w[2] * Iw[1])
    h[1] = Ia[1] + (w[2] * Iw[0] - w[0] * Iw[2])
    h[2] = Ia[2] + (w[0] * Iw[1] - w[1] * Iw[0])
    IOm = np.zeros((3, N))
    for i in range(3):
        for j in range(N):
            for k in range(3):
                IOm[i, j] += I[i, k] * Om[k, j]
    for p in range(N):
        for q in range(N):
            s = 0.0
            for i in range(3):
                s += m * V[i, p] * V[i, q] + Om[i, p] * IOm[i, q]
            M[p, q] = s
        s = 0.0
        for i in range(3):
            s -= m * V[i, p] * a[i] + Om[i, p] * h[i]
        f[p] = s - m * g * V[2, p]


def generalized_active(point: PointKinematics, frame: FrameKinematics, force: np.ndarray,
                       moment: np.ndarray) -> np.ndarray:
    """F_r = v_r . F + omega_r . M for a force applied at ``point`` and a moment on ``frame``."""
    return point.partials.T @ force + frame.partials.T @ moment


def added_mass_terms(A: np.ndarray, point: PointKinematics, frame: FrameKinematics) -> tuple[np.ndarray, np.ndarray]:
    """An acceleration-proportional load -A [a_P; alpha] at point P (earth frame, 6x6 A
    about P) goes into the mass matrix: M += J^T A J, f += -J^T A [a_rem; alpha_rem],
    with J = [V_P; Omega] the 6 x N partial velocities of P and of the frame (never
    as a lagged acceleration)."""
    N = point.partials.shape[1]
    J = np.empty((6, N))
    J[:3], J[3:] = point.partials, frame.partials
    rem = np.empty(6)
    rem[:3], rem[3:] = point.accel_rem, frame.alpha_rem
    JA = J.T @ A
    return JA @ J, -(JA @ rem)


def platform_loads(M: np.ndarray, f: np.ndarray, wrench: np.ndarray, A: np.ndarray | None, point: PointKinematics,
                   frame: FrameKinematics) -> tuple[np.ndarray, np.ndarray]:
    """(M, f) with the load modules' platform loads added: the generalised active force
    of ``wrench`` [F; M] at ``point`` (:func:`generalized_active`) and the added mass ``A``
    (:func:`added_mass_terms`; skipped when None or zero). Compiled (one numba kernel
    instead of ~12 small numpy calls) unless ``FOWTBENCH_NO_JIT=1``; the reference is the
    composition of the two functions above (tests/test_perf_kane.py compares them)."""
    if jit.available():
        Mo, fo = np.empty_like(M), np.empty_like(f)
        _platform_loads(M, f, np.ascontiguousarray(wrench, dtype=float), _ZERO66 if A is None else A, point.partials,
                        frame.partials, point.accel_rem, frame.alpha_rem, Mo, fo)
        return Mo, fo
    f = f + generalized_active(point, frame, wrench[:3], wrench[3:])
    if A is not None and np.any(A):
        Ma, fa = added_mass_terms(A, point, frame)
        M, f = M + Ma, f + fa
    return M, f


_ZERO66 = np.zeros((6, 6))


@jit.njit
def _platform_loads(M, f, wrench, A, V, Om, arem, alrem, Mo, fo):
    """Kernel of :func:`platform_loads`: fo = f + J^T w - J^T A rem, Mo = M + J^T A J with
    J = [V; Om] (6 x N) and rem = [a_rem; alpha_rem]."""
    N = M.shape[0]
    J = np.empty((6, N))
    for i in range(3):
        for r in range(N):
            J[i, r] = V[i, r]
            J[3 + i, r] = Om[i, r]
    rem = np.empty(6)
    for i in range(3):
        rem[i] = arem[i]
        rem[3 + i] = alrem[i]
    JA = np.zeros((N, 6))  # J^T A
    for r in range(N):
        for k in range(6):
            s = 0.0
            for i in range(6):
                s += J[i, r] * A[i, k]
            JA[r, k] = s
    for r in range(N):
        s = 0.0
        for i in range(6):
            s += J[i, r] * wrench[i] - JA[r, i] * rem[i]
        fo[r] = f[r] + s
        for c in range(N):
            s = 0.0
            for k in range(6):
                s += JA[r, k] * J[k, c]
            Mo[r, c] = M[r, c] + s
