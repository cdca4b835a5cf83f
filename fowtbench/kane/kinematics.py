"""Kinematics for Kane's method: reference frames and points with partial velocities.

Everything is expressed in the earth frame E (x-y-z, :mod:`fowtbench.frames`). For N generalised
speeds u (ElastoDyn: the time derivatives of the DOFs), a frame N carries its
orientation R, its partial angular velocities Omega (3 x N, columns ^E omega_r^N), its
angular velocity omega = Omega u and the velocity-dependent remainder of its angular
acceleration alpha_rem = (d/dt Omega) u, so that ^E alpha^N = Omega u_dot + alpha_rem
(Wang & Jonkman, DeepWind 2025, slide 7, "Angular acceleration of the platform"). A point X
carries partial velocities V (3 x N, columns ^E v_r^X), velocity v = V u and
acceleration remainder a_rem, with ^E a^X = V u_dot + a_rem.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..frames import cross

from .. import frames


# Not frozen (a frozen dataclass's __init__ costs ~1.5 us per object, and the turbine
# builds 14 of them per right-hand side); treat them as immutable values all the same.
@dataclass(slots=True)
class FrameKinematics:
    R: np.ndarray          # body -> earth
    partials: np.ndarray   # 3 x N partial angular velocities
    omega: np.ndarray      # angular velocity, earth frame
    alpha_rem: np.ndarray  # angular acceleration minus partials @ u_dot


@dataclass(slots=True)
class PointKinematics:
    position: np.ndarray
    partials: np.ndarray   # 3 x N partial velocities
    velocity: np.ndarray
    accel_rem: np.ndarray  # acceleration minus partials @ u_dot


PLATFORM_TRANSLATION = slice(0, 3)
PLATFORM_ROTATION = slice(3, 6)


def platform_frame(q: np.ndarray, u: np.ndarray, formulation: str, ndof: int = 6) -> FrameKinematics:
    """Platform frame X: orientation, partial angular velocities and angular acceleration
    remainder for the named formulation (Wang & Jonkman 2025, slide 7: small {z1, -z3, z2}, d/dt = 0;
    exact {beta1, -alpha3, z2} with the d/dt terms). DOFs 3..5 are roll, pitch, yaw."""
    ang, rates = q[PLATFORM_ROTATION], u[PLATFORM_ROTATION]
    W = frames.partial_angular_velocities(*ang, formulation)
    Wdot = frames.partial_angular_velocity_rates(ang, rates, formulation)
    Om = np.zeros((3, ndof))
    Om[:, PLATFORM_ROTATION] = W
    return FrameKinematics(frames.orientation(*ang, formulation), Om, W @ rates, Wdot @ rates)


def platform_reference_point(q: np.ndarray, u: np.ndarray, ref_height: float, ndof: int = 6) -> PointKinematics:
    """Platform reference point: translational DOFs 0..2 are its earth-frame displacement
    from the undisplaced position (0, 0, ref_height)."""
    V = np.zeros((3, ndof))
    V[:, PLATFORM_TRANSLATION] = np.eye(3)
    return PointKinematics(q[PLATFORM_TRANSLATION] + np.array([0.0, 0.0, ref_height]), V,
                           u[PLATFORM_TRANSLATION].copy(), np.zeros(3))


def point_fixed_in(frame: FrameKinematics, origin: PointKinematics, r_body: np.ndarray) -> PointKinematics:
    """A point fixed in ``frame`` at body coordinates ``r_body`` from ``origin``:
    v = v_O + omega x r, V_r = V_O,r + Omega_r x r, a_rem = a_O,rem + alpha_rem x r
    + omega x (omega x r)."""
    r = frame.R @ r_body
    Sr = frames.skew(r)
    return PointKinematics(
        origin.position + r,
        origin.partials - Sr @ frame.partials,
        origin.velocity + cross(frame.omega, r),
        origin.accel_rem + cross(frame.alpha_rem, r) + cross(frame.omega, cross(frame.omega, r)),
    )


def rotated_frame(parent: FrameKinematics, axis_body: np.ndarray, angle: float, angle_partials: np.ndarray | None,
                  u: np.ndarray) -> FrameKinematics:
    """Child frame turned from ``parent`` about ``axis_body`` (parent coordinates) by
    ``angle``, where the angle's rate is ``angle_partials @ u`` (constant coefficients;
    ``None`` for a fixed angle such as the shaft tilt).

    R_c = R_p Rot(axis, angle); with a = R_p axis (earth):
    omega_c = omega_p + a theta_dot, Omega_c = Omega_p + a (x) c,
    alpha_rem_c = alpha_rem_p + (omega_p x a) theta_dot  (d/dt of a is omega_p x a;
    the same mechanism as the paper's d/dt terms of the platform, slide 7).
    """
    axis_body = np.asarray(axis_body, float)
    K = frames.skew(axis_body)
    Rrel = np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)  # Rodrigues
    R = parent.R @ Rrel
    if angle_partials is None:
        return FrameKinematics(R, parent.partials, parent.omega, parent.alpha_rem)
    a = parent.R @ axis_body
    rate = float(angle_partials @ u)
    return FrameKinematics(
        R,
        parent.partials + np.outer(a, angle_partials),
        parent.omega + a * rate,
        parent.alpha_rem + cross(parent.omega, a) * rate,
    )


def points_in_frame(frame: FrameKinematics, origin: PointKinematics, r_body: np.ndarray, S_body: np.ndarray,
                    Sdot_u_body: np.ndarray, u: np.ndarray):
    """Points moving in ``frame`` (e.g. a flexible tower's sections), vectorised over n points.

    r_body (n, 3): positions from ``origin`` in frame coordinates, functions of q with
    S_body (n, 3, N) = d r_body / d q and Sdot_u_body (n, 3) = (d/dt S_body) u. Then with
    r = R r_body: v = v_O + omega x r + R S u, V = V_O - [r x] Omega + R S and
    a_rem = a_O,rem + alpha_rem x r + omega x (omega x r) + 2 omega x (R S u) + R Sdot u.
    Returns (positions (n,3), partials (n,3,N), velocities (n,3), accel_rem (n,3)).
    """
    R = frame.R
    r = r_body @ R.T
    RS = np.einsum("ij,njk->nik", R, S_body)
    rel_v = RS @ u
    w = frame.omega
    # -[r x] Omega: cross product of each column of Omega with r, negated -> Omega_col x r
    cross_part = cross(frame.partials.T[None, :, :], r[:, None, :]).transpose(0, 2, 1)
    partials = origin.partials[None] + cross_part + RS
    vel = origin.velocity + cross(w, r) + rel_v
    acc = (origin.accel_rem + cross(frame.alpha_rem, r) + cross(w, cross(w, r))
           + 2.0 * cross(w, rel_v) + Sdot_u_body @ R.T)
    return origin.position + r, partials, vel, acc


def point_in_frame(frame: FrameKinematics, origin: PointKinematics, r_body, S_body, Sdot_u_body, u) -> PointKinematics:
    """Single-point version of :func:`points_in_frame`."""
    p, V, v, a = points_in_frame(frame, origin, np.atleast_2d(r_body), S_body[None], np.atleast_2d(Sdot_u_body), u)
    return PointKinematics(p[0], V[0], v[0], a[0])
