"""Compiled (numba) path of the Kane turbine model's kinematics and generalised inertia.

The same objects as :mod:`.kinematics` and :mod:`.eom` (frames with partial angular
velocities, points with partial velocities, Kane's F_r + F_r* = 0 of Wang & Jonkman,
DeepWind 2025, slide 6), assembled in arrays instead of one small numpy call per 3-vector:
the pure-Python chain costs about 900 numpy calls per right-hand side, which dominated
the model's cost. :meth:`fowtbench.kane.model.TurbineModel.bodies` uses this path when
numba is importable (and ``FOWTBENCH_NO_JIT`` is not set); the Python functions stay the
reference, and tests/test_perf_kane.py checks that both agree to round-off.

Array layout (N generalised speeds):
* frames  ``fR (nf,3,3)`` (body -> earth), ``fOm (nf,3,N)`` partial angular velocities,
  ``fw (nf,3)`` angular velocity, ``fal (nf,3)`` angular-acceleration remainder;
* points  ``pp (np,3)`` position, ``pV (np,3,N)`` partial velocities, ``pv (np,3)``
  velocity, ``pa (np,3)`` acceleration remainder;
* tower sections: the same four arrays as points.
Every quantity is in the earth frame, as in :mod:`.kinematics`.
"""
from __future__ import annotations

import numpy as np

from ..frames import cross_components as _cross
from ..jit import available, njit as _njit, numba  # noqa: F401 (available: used by the models)

#: frame rows of the turbine chain (see :meth:`TurbineModel.bodies`)
F_PLATFORM, F_T1, F_TOP, F_NACELLE, F_SHAFT, F_ROTOR, F_GENERATOR = range(7)
#: point rows
P_REF, P_PLATFORM_CM, P_BASE, P_TOP, P_NACELLE_CM, P_SHAFT_ORIGIN, P_HUB = range(7)


@_njit
def _mv(A, x):
    """A @ x for a 3x3 A and a 3-vector x (explicit loops: BLAS calls cost more than the
    arithmetic at this size)."""
    y = np.zeros(3)
    for i in range(3):
        y[i] = A[i, 0] * x[0] + A[i, 1] * x[1] + A[i, 2] * x[2]
    return y


@_njit
def _dot(a, b):
    """a . b for two vectors of the same length."""
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i] * b[i]
    return s


@_njit
def _mm(A, B):
    """A @ B for a 3x3 A and a 3xN B."""
    C = np.zeros((3, B.shape[1]))
    for i in range(3):
        for c in range(B.shape[1]):
            C[i, c] = A[i, 0] * B[0, c] + A[i, 1] * B[1, c] + A[i, 2] * B[2, c]
    return C


@_njit
def _add_gram(M, s, A, B):
    """M += s A^T B for 3xN A, B (the V^T V and Omega^T I Omega products of Kane's
    generalised mass matrix)."""
    N = A.shape[1]
    for r in range(N):
        a0, a1, a2 = A[0, r], A[1, r], A[2, r]
        if a0 == 0.0 and a1 == 0.0 and a2 == 0.0:  # partials are sparse: skip zero columns
            continue
        for c in range(N):
            M[r, c] += s * (a0 * B[0, c] + a1 * B[1, c] + a2 * B[2, c])


@_njit
def _sub_tdot(f, s, A, x):
    """f -= s A^T x for a 3xN A and a 3-vector x (projection on the partial velocities)."""
    for r in range(A.shape[1]):
        f[r] -= s * (A[0, r] * x[0] + A[1, r] * x[1] + A[2, r] * x[2])


@_njit
def _point_fixed_in(fR, fOm, fw, fal, k, pp, pV, pv, pa, o, j, r_body):
    """Point j fixed in frame k at body coordinates r_body from point o (the compiled
    :func:`.kinematics.point_fixed_in`): r = R r_body, V_r = V_O,r + Omega_r x r,
    v = v_O + omega x r, a_rem = a_O,rem + alpha_rem x r + omega x (omega x r)."""
    r = _mv(fR[k], r_body)
    N = pV.shape[2]
    for c in range(N):
        x, y, z = _cross(fOm[k, 0, c], fOm[k, 1, c], fOm[k, 2, c], r[0], r[1], r[2])
        pV[j, 0, c] = pV[o, 0, c] + x
        pV[j, 1, c] = pV[o, 1, c] + y
        pV[j, 2, c] = pV[o, 2, c] + z
    w0, w1, w2 = fw[k, 0], fw[k, 1], fw[k, 2]
    wr = _cross(w0, w1, w2, r[0], r[1], r[2])
    ar = _cross(fal[k, 0], fal[k, 1], fal[k, 2], r[0], r[1], r[2])
    wwr = _cross(w0, w1, w2, wr[0], wr[1], wr[2])
    for i in range(3):
        pp[j, i] = pp[o, i] + r[i]
        pv[j, i] = pv[o, i] + wr[i]
        pa[j, i] = pa[o, i] + ar[i] + wwr[i]


@_njit
def _rotated_frame(fR, fOm, fw, fal, p, k, axis, angle, c, u, moving):
    """Frame k turned from frame p about ``axis`` (parent coordinates) by ``angle`` (the
    compiled :func:`.kinematics.rotated_frame`): R_k = R_p Rot(axis, angle) (Rodrigues);
    with a = R_p axis and rate = c . u: Omega_k = Omega_p + a (x) c,
    omega_k = omega_p + a rate, alpha_rem_k = alpha_rem_p + (omega_p x a) rate.
    ``moving`` False: a fixed angle (c ignored)."""
    K = np.zeros((3, 3))
    K[0, 1], K[0, 2], K[1, 2] = -axis[2], axis[1], -axis[0]
    K[1, 0], K[2, 0], K[2, 1] = axis[2], -axis[1], axis[0]
    KK = _mm(K, K)
    sn, cs = np.sin(angle), 1.0 - np.cos(angle)
    Rrel = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            Rrel[i, j] = sn * K[i, j] + cs * KK[i, j]
        Rrel[i, i] += 1.0
    Rk = _mm(fR[p], Rrel)
    N = c.shape[0]
    for i in range(3):
        fw[k, i] = fw[p, i]
        fal[k, i] = fal[p, i]
        for j in range(3):
            fR[k, i, j] = Rk[i, j]
        for r in range(N):
            fOm[k, i, r] = fOm[p, i, r]
    if moving:
        a = _mv(fR[p], axis)
        rate = _dot(c, u)
        for i in range(3):
            for r in range(N):
                fOm[k, i, r] += a[i] * c[r]
        wa = _cross(fw[p, 0], fw[p, 1], fw[p, 2], a[0], a[1], a[2])
        for i in range(3):
            fw[k, i] += a[i] * rate
            fal[k, i] += wa[i] * rate


@_njit
def _points_in_frame(fR, fOm, fw, fal, k, pp, pV, pv, pa, o, r_body, S_body, Sdu_body, u, xp, xV, xv, xa):
    """Points moving in frame k from point o (the compiled :func:`.kinematics.points_in_frame`),
    written to xp, xV, xv, xa: with r = R r_body and R S the earth-frame shape partials,
    V = V_O + Omega x r + R S, v = v_O + omega x r + R S u,
    a_rem = a_O,rem + alpha_rem x r + omega x (omega x r) + 2 omega x (R S u) + R Sdot u."""
    R = fR[k]
    N = u.shape[0]
    w0, w1, w2 = fw[k, 0], fw[k, 1], fw[k, 2]
    # scratch reused over the strips (an allocation per strip cost more than its arithmetic)
    r = np.empty(3)
    RS = np.empty((3, N))
    rel = np.empty(3)
    sd = np.empty(3)
    for n in range(r_body.shape[0]):
        rb, Sb, sdb = r_body[n], S_body[n], Sdu_body[n]
        for i in range(3):
            r[i] = R[i, 0] * rb[0] + R[i, 1] * rb[1] + R[i, 2] * rb[2]
            sd[i] = R[i, 0] * sdb[0] + R[i, 1] * sdb[1] + R[i, 2] * sdb[2]
            acc = 0.0
            for c in range(N):
                RS[i, c] = R[i, 0] * Sb[0, c] + R[i, 1] * Sb[1, c] + R[i, 2] * Sb[2, c]
                acc += RS[i, c] * u[c]
            rel[i] = acc
        for c in range(N):
            x, y, z = _cross(fOm[k, 0, c], fOm[k, 1, c], fOm[k, 2, c], r[0], r[1], r[2])
            xV[n, 0, c] = pV[o, 0, c] + x + RS[0, c]
            xV[n, 1, c] = pV[o, 1, c] + y + RS[1, c]
            xV[n, 2, c] = pV[o, 2, c] + z + RS[2, c]
        wr = _cross(w0, w1, w2, r[0], r[1], r[2])
        ar = _cross(fal[k, 0], fal[k, 1], fal[k, 2], r[0], r[1], r[2])
        wwr = _cross(w0, w1, w2, wr[0], wr[1], wr[2])
        wrel = _cross(w0, w1, w2, rel[0], rel[1], rel[2])
        for i in range(3):
            xp[n, i] = pp[o, i] + r[i]
            xv[n, i] = pv[o, i] + wr[i] + rel[i]
            xa[n, i] = pa[o, i] + ar[i] + wwr[i] + 2.0 * wrel[i] + sd[i]


@_njit
def turbine_kinematics(q, u, R0, W, Wdot, ref_height, cm, base_height, fa_idx, ss_idx,
                       fa_h, fa_phi, ss_phi, fa_axred, ss_axred, fa_top_phi, ss_top_phi,
                       fa_top_axred, ss_top_axred, fa_top_dphi, ss_top_dphi, L,
                       nac_cm, twr2shft, overhang, tilt, gbratio, yaw, geaz, drtr):
    """Kinematics of every body of the turbine chain (the compiled
    :meth:`TurbineModel.bodies`): platform frame X (R0, W, dW/dt from :mod:`fowtbench.frames`,
    Wang & Jonkman 2025, slide 7) and reference point; platform CM and tower base fixed in X; tower sections
    and tower top moving in X with the modes (r = [phi_FA q, phi_SS q, h - 1/2 q AxRed q]);
    tower-top frame turned by the FA then SS top slopes; nacelle (yaw); shaft (tilt); rotor
    (GeAz + DrTr) and generator (GBRatio GeAz) about the shaft axis. Returns the frame,
    point and section arrays of the module docstring."""
    N = q.shape[0]
    nf, npnt = 7, 7
    fR = np.zeros((nf, 3, 3))
    fOm = np.zeros((nf, 3, N))
    fw = np.zeros((nf, 3))
    fal = np.zeros((nf, 3))
    pp = np.zeros((npnt, 3))
    pV = np.zeros((npnt, 3, N))
    pv = np.zeros((npnt, 3))
    pa = np.zeros((npnt, 3))
    # platform frame and reference point (DOFs 0..2 translation, 3..5 rotation)
    for i in range(3):
        for j in range(3):
            fR[F_PLATFORM, i, j] = R0[i, j]
            fOm[F_PLATFORM, i, 3 + j] = W[i, j]
            fw[F_PLATFORM, i] += W[i, j] * u[3 + j]
            fal[F_PLATFORM, i] += Wdot[i, j] * u[3 + j]
    for i in range(3):
        pp[P_REF, i] = q[i]
        pV[P_REF, i, i] = 1.0
        pv[P_REF, i] = u[i]
    pp[P_REF, 2] += ref_height
    _point_fixed_in(fR, fOm, fw, fal, F_PLATFORM, pp, pV, pv, pa, P_REF, P_PLATFORM_CM, cm)
    r0 = np.zeros(3)
    r0[2] = base_height - ref_height
    _point_fixed_in(fR, fOm, fw, fal, F_PLATFORM, pp, pV, pv, pa, P_REF, P_BASE, r0)
    # tower sections: r_body, S = d r_body / dq and (dS/dt) u in the platform frame
    nm = fa_idx.shape[0]
    ns = fa_h.shape[0]
    qa, qs, ua, us = np.zeros(nm), np.zeros(nm), np.zeros(nm), np.zeros(nm)
    for i in range(nm):
        qa[i], qs[i], ua[i], us[i] = q[fa_idx[i]], q[ss_idx[i]], u[fa_idx[i]], u[ss_idx[i]]
    r = np.zeros((ns, 3))
    S = np.zeros((ns, 3, N))
    Sdu = np.zeros((ns, 3))
    for n in range(ns):
        r[n, 2] = fa_h[n]
        for i in range(nm):
            r[n, 0] += qa[i] * fa_phi[i, n]
            r[n, 1] += qs[i] * ss_phi[i, n]
            S[n, 0, fa_idx[i]] = fa_phi[i, n]
            S[n, 1, ss_idx[i]] = ss_phi[i, n]
            for j in range(nm):
                r[n, 2] -= 0.5 * (qa[i] * fa_axred[i, j, n] * qa[j] + qs[i] * ss_axred[i, j, n] * qs[j])
                S[n, 2, fa_idx[i]] -= fa_axred[i, j, n] * qa[j]
                S[n, 2, ss_idx[i]] -= ss_axred[i, j, n] * qs[j]
                Sdu[n, 2] -= ua[i] * fa_axred[i, j, n] * ua[j] + us[i] * ss_axred[i, j, n] * us[j]
    sp = np.empty((ns, 3))
    sV = np.empty((ns, 3, N))
    sv = np.empty((ns, 3))
    sa = np.empty((ns, 3))
    _points_in_frame(fR, fOm, fw, fal, F_PLATFORM, pp, pV, pv, pa, P_BASE, r, S, Sdu, u, sp, sV, sv, sa)
    # tower top point (same shape functions at the top)
    rt = np.zeros((1, 3))
    St = np.zeros((1, 3, N))
    Stdu = np.zeros((1, 3))
    rt[0, 2] = L
    for i in range(nm):
        rt[0, 0] += qa[i] * fa_top_phi[i]
        rt[0, 1] += qs[i] * ss_top_phi[i]
        St[0, 0, fa_idx[i]] = fa_top_phi[i]
        St[0, 1, ss_idx[i]] = ss_top_phi[i]
        for j in range(nm):
            rt[0, 2] -= 0.5 * (qa[i] * fa_top_axred[i, j] * qa[j] + qs[i] * ss_top_axred[i, j] * qs[j])
            St[0, 2, fa_idx[i]] -= fa_top_axred[i, j] * qa[j]
            St[0, 2, ss_idx[i]] -= ss_top_axred[i, j] * qs[j]
            Stdu[0, 2] -= ua[i] * fa_top_axred[i, j] * ua[j] + us[i] * ss_top_axred[i, j] * us[j]
    tp = np.empty((1, 3))
    tV = np.empty((1, 3, N))
    tv = np.empty((1, 3))
    ta = np.empty((1, 3))
    _points_in_frame(fR, fOm, fw, fal, F_PLATFORM, pp, pV, pv, pa, P_BASE, rt, St, Stdu, u, tp, tV, tv, ta)
    for i in range(3):
        pp[P_TOP, i], pv[P_TOP, i], pa[P_TOP, i] = tp[0, i], tv[0, i], ta[0, i]
        for r in range(N):
            pV[P_TOP, i, r] = tV[0, i, r]
    # tower-top frame: FA slope about body y, then SS slope (negative) about body x
    E = np.eye(3)
    ex, ey, ez = E[0], E[1], E[2]
    c = np.zeros(N)
    for i in range(nm):
        c[fa_idx[i]] = fa_top_dphi[i]
    _rotated_frame(fR, fOm, fw, fal, F_PLATFORM, F_T1, ey, _dot(c, q), c, u, True)
    c = np.zeros(N)
    for i in range(nm):
        c[ss_idx[i]] = -ss_top_dphi[i]
    _rotated_frame(fR, fOm, fw, fal, F_T1, F_TOP, ex, _dot(c, q), c, u, True)
    c = np.zeros(N)
    c[yaw] = 1.0
    _rotated_frame(fR, fOm, fw, fal, F_TOP, F_NACELLE, ez, q[yaw], c, u, True)
    _point_fixed_in(fR, fOm, fw, fal, F_NACELLE, pp, pV, pv, pa, P_TOP, P_NACELLE_CM, nac_cm)
    _rotated_frame(fR, fOm, fw, fal, F_NACELLE, F_SHAFT, ey, tilt, c, u, False)
    r0 = np.zeros(3)
    r0[2] = twr2shft
    _point_fixed_in(fR, fOm, fw, fal, F_NACELLE, pp, pV, pv, pa, P_TOP, P_SHAFT_ORIGIN, r0)
    r0 = np.zeros(3)
    r0[0] = overhang
    _point_fixed_in(fR, fOm, fw, fal, F_SHAFT, pp, pV, pv, pa, P_SHAFT_ORIGIN, P_HUB, r0)
    c = np.zeros(N)
    c[geaz] = 1.0
    c[drtr] = 1.0
    _rotated_frame(fR, fOm, fw, fal, F_SHAFT, F_ROTOR, ex, q[geaz] + q[drtr], c, u, True)
    c = np.zeros(N)
    c[geaz] = gbratio
    _rotated_frame(fR, fOm, fw, fal, F_SHAFT, F_GENERATOR, ex, gbratio * q[geaz], c, u, True)
    return fR, fOm, fw, fal, pp, pV, pv, pa, sp, sV, sv, sa


@_njit
def generalized_inertia(fR, fOm, fw, fal, pp, pV, pv, pa, sV, sa, sm, bm, bI, bp, bf, g):
    """Generalised mass matrix M, velocity-dependent inertia forces f* and gravity F_g of
    rigid bodies and point masses (the compiled :func:`.eom.rigid_body_inertia` summed over
    bodies, plus the tower sections):
    M = sum_b (m V^T V + Omega^T I Omega) + sum_n m_n V_n^T V_n,
    f* = -sum_b (m V^T a_rem + Omega^T (I alpha_rem + omega x I omega)) - sum_n m_n V_n^T a_n,
    F_g = sum_b V^T (m g) + sum_n V_n^T (m_n g), g = (0, 0, -g)
    (Wang & Jonkman 2025, slide 6: F_r* and F_r of gravity). Body b: mass bm[b], body-frame inertia bI[b]
    about its CM, CM point row bp[b], frame row bf[b]; sections: masses sm."""
    N = pV.shape[2]
    M = np.zeros((N, N))
    f = np.zeros(N)
    Fg = np.zeros(N)
    for b in range(bm.shape[0]):
        m, j, k = bm[b], bp[b], bf[b]
        V, Om, R = pV[j], fOm[k], fR[k]
        I = _mm(R, _mm(bI[b], R.T.copy()))
        _add_gram(M, m, V, V)
        _add_gram(M, 1.0, Om, _mm(I, Om))
        Iw = _mv(I, fw[k])
        wIw = _cross(fw[k, 0], fw[k, 1], fw[k, 2], Iw[0], Iw[1], Iw[2])
        h = _mv(I, fal[k])
        for i in range(3):
            h[i] += wIw[i]
        _sub_tdot(f, m, V, pa[j])
        _sub_tdot(f, 1.0, Om, h)
        for r in range(N):
            Fg[r] -= m * g * V[2, r]
    for n in range(sm.shape[0]):
        V = sV[n]
        _add_gram(M, sm[n], V, V)
        _sub_tdot(f, sm[n], V, sa[n])
        for r in range(N):
            Fg[r] -= sm[n] * g * V[2, r]
    return M, f, Fg


@_njit
def resultant_about(o, fR, fOm, fw, fal, pp, pV, pa, sp, sV, sa, sm, pm, pj, bI, bk, udot, g):
    """Resultant force F and moment M about the point o (earth frame) of gravity and the
    inertia (d'Alembert) loads of the parts above a cut (the compiled core of
    :meth:`TurbineModel.tower_base_loads`): with accelerations a = V u_dot + a_rem and
    alpha = Omega u_dot + alpha_rem,
    F = sum m (g - a),  M = sum (r - o) x m (g - a) - sum (I alpha + omega x I omega),
    over the tower sections (masses sm), the point masses pm at point rows pj and the
    rotational inertias bI (body frame) of frame rows bk."""
    N = udot.shape[0]
    F = np.zeros(3)
    M = np.zeros(3)

    def add_mass(m, p, V, arem):  # an inner function: numba inlines it
        d = np.zeros(3)
        for i in range(3):
            a = arem[i]
            for r in range(N):
                a += V[i, r] * udot[r]
            d[i] = -m * a
        d[2] -= m * g
        x, y, z = _cross(p[0] - o[0], p[1] - o[1], p[2] - o[2], d[0], d[1], d[2])
        for i in range(3):
            F[i] += d[i]
        M[0] += x
        M[1] += y
        M[2] += z

    for n in range(sm.shape[0]):
        add_mass(sm[n], sp[n], sV[n], sa[n])
    for b in range(pm.shape[0]):
        add_mass(pm[b], pp[pj[b]], pV[pj[b]], pa[pj[b]])
    for b in range(bk.shape[0]):
        k = bk[b]
        R = fR[k]
        I = _mm(R, _mm(bI[b], R.T.copy()))
        al = np.zeros(3)
        for i in range(3):
            al[i] = fal[k, i]
            for r in range(N):
                al[i] += fOm[k, i, r] * udot[r]
        Ia = _mv(I, al)
        Iw = _mv(I, fw[k])
        wIw = _cross(fw[k, 0], fw[k, 1], fw[k, 2], Iw[0], Iw[1], Iw[2])
        for i in range(3):
            M[i] -= Ia[i] + wIw[i]
    return F, M
