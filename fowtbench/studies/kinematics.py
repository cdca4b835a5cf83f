"""Rotation kinematics: exact versus small-angle, against finite differences.

Checks (Wang & Jonkman, DeepWind 2025, slide 3 R = Rz Ry Rx; slide 7 partial angular
velocities and their rates):

* the exact partial angular velocities W give the angular velocity of R(t):
  skew(omega) = R_dot R^T, with R_dot by central differences;
* the exact rates dW/dt equal the central difference of W along the trajectory;
* the small-angle orientation (OpenFAST's pre-v4 ``SmllRotTrans``) departs from the exact
  one at second order in the angle (its error against angle has slope 2 on log axes),
  and its partial angular velocities (the identity) err at first order.
"""
from __future__ import annotations

import numpy as np

from .. import frames
from .base import StudyContext, StudyResult
from .plotting import plt, save

NAME = "rotation_kinematics"
TITLE = "Rotation kinematics: exact vs small angle, against finite differences"
#: central differences with h = 1e-5 rad: truncation ~ h^2 |R'''| ~ 1e-10, round-off
#: ~ eps / h ~ 1e-11; 1e-8 leaves two orders of margin and catches any wrong term (O(1)).
FD_TOL = 1e-8
#: expected orders of the small-angle errors (orientation: 2, angular velocity: 1), +-0.15
ORDER_TOL = 0.15


def _fd_omega(angles, rates, h=1e-5):
    Rp = frames.rot_zyx(*(angles + h * rates))
    Rm = frames.rot_zyx(*(angles - h * rates))
    R = frames.rot_zyx(*angles)
    return frames.unskew((Rp - Rm) / (2 * h) @ R.T)


def _fd_wdot(angles, rates, h=1e-5):
    Wp = frames.partial_angular_velocities(*(angles + h * rates), "exact")
    Wm = frames.partial_angular_velocities(*(angles - h * rates), "exact")
    return (Wp - Wm) / (2 * h)


def study(ctx: StudyContext) -> StudyResult:
    rng = np.random.default_rng(1)
    n = 60 if ctx.quick else 400
    angles = rng.uniform([-1.2, -1.2, -np.pi], [1.2, 1.2, np.pi], size=(n, 3))
    rates = rng.normal(size=(n, 3))
    e_w, e_wdot = [], []
    for a, r in zip(angles, rates):
        W = frames.partial_angular_velocities(*a, "exact")
        e_w.append(np.linalg.norm(W @ r - _fd_omega(a, r)) / np.linalg.norm(r))
        Wd = frames.partial_angular_velocity_rates(a, r, "exact")
        e_wdot.append(np.linalg.norm(Wd - _fd_wdot(a, r)) / np.linalg.norm(r) ** 2)
    # small-angle errors against the rotation magnitude along a fixed direction
    mags = np.geomspace(1e-3, 0.5, 12)
    d = np.array([0.6, -0.5, 0.62])
    d /= np.linalg.norm(d)
    e_dcm, e_om = [], []
    for m in mags:
        a = m * d
        e_dcm.append(np.linalg.norm(frames.small_angle_dcm(*a) - frames.rot_zyx(*a), 2))
        Ws = frames.partial_angular_velocities(*a, "small")
        We = frames.partial_angular_velocities(*a, "exact")
        e_om.append(np.linalg.norm(Ws - We, 2))
    e_dcm, e_om = np.array(e_dcm), np.array(e_om)
    small = mags < 0.05  # the asymptotic range of the order estimate
    order_dcm = float(np.polyfit(np.log(mags[small]), np.log(e_dcm[small]), 1)[0])
    order_om = float(np.polyfit(np.log(mags[small]), np.log(e_om[small]), 1)[0])
    metrics = {"max_fd_error_W": float(np.max(e_w)), "max_fd_error_Wdot": float(np.max(e_wdot)),
               "order_small_dcm": order_dcm, "order_small_partials": order_om,
               "small_dcm_error_at_0.5rad": float(e_dcm[-1]), "samples": n}
    passed = (metrics["max_fd_error_W"] < FD_TOL and metrics["max_fd_error_Wdot"] < FD_TOL
              and abs(order_dcm - 2) < ORDER_TOL and abs(order_om - 1) < ORDER_TOL)

    pl = plt()
    fig, ax = pl.subplots(1, 2, figsize=(11, 4))
    ax[0].semilogy(np.degrees(np.linalg.norm(angles, axis=1)), e_w, "o", ms=3, label="W rates vs FD omega")
    ax[0].semilogy(np.degrees(np.linalg.norm(angles, axis=1)), e_wdot, "s", ms=3, label="dW/dt vs FD")
    ax[0].axhline(FD_TOL, color="k", ls="--", lw=0.8, label="tolerance")
    ax[0].set_xlabel("|angles| [deg]")
    ax[0].set_ylabel("relative error")
    ax[0].set_title("exact formulation vs finite differences")
    ax[0].legend(fontsize=8)
    ax[1].loglog(np.degrees(mags), e_dcm, "o-", label=f"small-angle DCM (order {order_dcm:.2f})")
    ax[1].loglog(np.degrees(mags), e_om, "s-", label=f"small-angle partials (order {order_om:.2f})")
    ax[1].set_xlabel("rotation magnitude [deg]")
    ax[1].set_ylabel("|small - exact| (2-norm)")
    ax[1].set_title("small-angle error against angle")
    ax[1].legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3, which="both")
    figs = [save(fig, ctx.figure_path(NAME, "kinematics.png"), ctx.out_dir)]
    return StudyResult(
        NAME, TITLE, passed, {"fd_error": FD_TOL, "order_small_dcm": [2 - ORDER_TOL, 2 + ORDER_TOL],
                              "order_small_partials": [1 - ORDER_TOL, 1 + ORDER_TOL]}, metrics,
        checked=f"Exact partial angular velocities W and their rates dW/dt (Wang & Jonkman 2025, slide 7) at {n} random poses "
                "(roll, pitch within +-69 deg, any yaw) and rates; the small-angle orientation and partials "
                "against the exact ones along one direction, 0.06-29 deg.",
        against="Central finite differences of R = Rz Ry Rx (omega from R_dot R^T) and of W; the exact "
                "rotation for the small-angle errors (expected orders 2 and 1).",
        result=f"W: max error {metrics['max_fd_error_W']:.1e}, dW/dt: {metrics['max_fd_error_Wdot']:.1e} "
               f"(tolerance {FD_TOL:g}); small-angle DCM error order {order_dcm:.2f}, partials order "
               f"{order_om:.2f}; DCM error {e_dcm[-1]:.3f} at 29 deg.",
        figures=figs)
