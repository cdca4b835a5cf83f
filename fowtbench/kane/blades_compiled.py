"""Compiled (numba) path of the flexible blades' strip kinematics and generalised inertia.

The same quantities as :meth:`.blades.FlexibleBlades.kinematics` (strips as points moving in
the rotor frame, :func:`.kinematics.points_in_frame`) and :meth:`~.blades.FlexibleBlades.inertia`
/ :meth:`~.blades.FlexibleBlades.gravity` (Kane's F_r* and F_r of gravity, Wang & Jonkman,
DeepWind 2025, slide 6), in explicit loops: only three columns of a strip's shape matrix S are
nonzero (its blade's DOFs), which the numpy path multiplies in full. The numpy path stays
the reference; tests/test_kane_blades.py checks that both agree to round-off.
"""
from __future__ import annotations

import numpy as np

from .compiled import _cross, _njit


@_njit
def blade_strips(qb, ub, D, axred, s, hub_rad, Q, first_dof, R_om, w, al, hp, hV, hv, ha, m, g):
    """Strip points of every blade and their generalised inertia and gravity.

    qb, ub (B, 3) blade DOFs and rates; D (n, 2, 3) pitched twisted shapes; axred (3, 3, n);
    s (n,) spans from the root; Q (B, 3, 3) coned blade frame -> earth (rotor R @ R_k);
    first_dof; rotor frame partials R_om (3, N), omega w, alpha_rem al; hub position hp,
    partials hV (3, N), velocity hv, accel_rem ha; strip masses m (n,); g.
    Per strip (blade frame) r_b = ((D q)_x, (D q)_y, HubRad + s - 1/2 q A q), S_j = (D_xj,
    D_yj, -(A q)_j), (d/dt S) u = (0, 0, -u A u); with r = Q r_b: V = V_hub + Omega_c x r
    + Q S, v = v_hub + w x r + Q S u, a_rem = a_hub + al x r + w x (w x r) + 2 w x (Q S u)
    + Q (d/dt S) u. Returns (positions, partials, velocities, accel_rem) over all B n strips
    and (M, f*, F_g) = (sum m V^T V, -sum m V^T a_rem, -g sum m V_z).
    """
    B, n, N = qb.shape[0], s.shape[0], hV.shape[1]
    P = np.zeros((B * n, 3))
    V = np.zeros((B * n, 3, N))
    vel = np.zeros((B * n, 3))
    acc = np.zeros((B * n, 3))
    M = np.zeros((N, N))
    f = np.zeros(N)
    Fg = np.zeros(N)
    rb = np.zeros(3)
    Sb = np.zeros((3, 3))
    QS = np.zeros((3, 3))
    for k in range(B):
        d0 = first_dof + 3 * k
        for j in range(n):
            row = k * n + j
            Aq = np.zeros(3)
            uAu = 0.0
            for a in range(3):
                for b in range(3):
                    Aq[a] += axred[a, b, j] * qb[k, b]
                    uAu += ub[k, a] * axred[a, b, j] * ub[k, b]
            qAq = Aq[0] * qb[k, 0] + Aq[1] * qb[k, 1] + Aq[2] * qb[k, 2]
            for i in range(2):
                rb[i] = D[j, i, 0] * qb[k, 0] + D[j, i, 1] * qb[k, 1] + D[j, i, 2] * qb[k, 2]
            rb[2] = hub_rad + s[j] - 0.5 * qAq
            for c in range(3):
                Sb[0, c], Sb[1, c], Sb[2, c] = D[j, 0, c], D[j, 1, c], -Aq[c]
            r = np.zeros(3)
            rel = np.zeros(3)
            Sdu = np.zeros(3)
            for i in range(3):
                for c in range(3):
                    r[i] += Q[k, i, c] * rb[c]
                    QS[i, c] = Q[k, i, 0] * Sb[0, c] + Q[k, i, 1] * Sb[1, c] + Q[k, i, 2] * Sb[2, c]
                Sdu[i] = -Q[k, i, 2] * uAu
            for i in range(3):
                rel[i] = QS[i, 0] * ub[k, 0] + QS[i, 1] * ub[k, 1] + QS[i, 2] * ub[k, 2]
            for c in range(N):
                x, y, z = _cross(R_om[0, c], R_om[1, c], R_om[2, c], r[0], r[1], r[2])
                V[row, 0, c] = hV[0, c] + x
                V[row, 1, c] = hV[1, c] + y
                V[row, 2, c] = hV[2, c] + z
            for c in range(3):
                for i in range(3):
                    V[row, i, d0 + c] += QS[i, c]
            wr = _cross(w[0], w[1], w[2], r[0], r[1], r[2])
            ar = _cross(al[0], al[1], al[2], r[0], r[1], r[2])
            wwr = _cross(w[0], w[1], w[2], wr[0], wr[1], wr[2])
            wrel = _cross(w[0], w[1], w[2], rel[0], rel[1], rel[2])
            for i in range(3):
                P[row, i] = hp[i] + r[i]
                vel[row, i] = hv[i] + wr[i] + rel[i]
                acc[row, i] = ha[i] + ar[i] + wwr[i] + 2.0 * wrel[i] + Sdu[i]
            mj = m[j]
            for r_ in range(N):
                v0, v1, v2 = V[row, 0, r_], V[row, 1, r_], V[row, 2, r_]
                if v0 == 0.0 and v1 == 0.0 and v2 == 0.0:  # partials are sparse
                    continue
                f[r_] -= mj * (v0 * acc[row, 0] + v1 * acc[row, 1] + v2 * acc[row, 2])
                Fg[r_] -= mj * g * v2
                for c in range(N):
                    M[r_, c] += mj * (v0 * V[row, 0, c] + v1 * V[row, 1, c] + v2 * V[row, 2, c])
    return P, V, vel, acc, M, f, Fg
