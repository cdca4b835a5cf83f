"""Linearised rigid-body natural periods of a (rigid whole-system) case about its
undisplaced position: ``det(K - omega^2 (M + A(omega))) = 0``.

* M: the rigid body's 6x6 mass matrix about the platform reference point,
  ``[[m I, -m S(c)], [m S(c), J_c - m S(c) S(c)]]`` with c the CM offset and S the skew
  matrix (:func:`fowtbench.modules.rigid_body_mass`).
* A(omega): the WAMIT added mass at each mode's own frequency (interpolated in omega,
  iterated to a fixed point), from ``[hydro]``; ``[linear_hydro]``'s constant matrix
  otherwise.
* K: hydrostatics (WAMIT ``.hst`` -- without the body's weight -- plus AddCLin), the
  weight's restoring term ``-m g c_z`` in roll and pitch (the CG-height part of the
  classical C44 = C55 = rho g (I_wp + V z_b) - m g z_g), and the mooring stiffness about
  the undisplaced position (analytic linearisation of the quasi-static catenary lines,
  :meth:`fowtbench.mooring.quasi_static.QuasiStaticMooring.stiffness`, for MoorDyn and
  catenary lines alike; the linear section's matrix otherwise).

Each mode is labelled by the DOF with the largest share of its kinetic energy.
"""
from __future__ import annotations

import numpy as np

from ..case import DOF_NAMES, Case
from ..modules import rigid_body_mass


def _hydro(case: Case):
    """(added-mass function of omega, hydrostatic stiffness incl. additional stiffness)."""
    h = case.section("hydro")
    if h is not None:
        ds = h.wamit.radiation
        w = ds["omega"].values
        A = ds["added_mass"].values
        A0 = ds["added_mass_zero"].values if "added_mass_zero" in ds else A[0]
        Ainf = ds["added_mass_inf"].values if "added_mass_inf" in ds else A[-1]
        ww = np.concatenate([[0.0], w, [np.inf]])
        AA = np.concatenate([A0[None], A, Ainf[None]])

        def added(om: float) -> np.ndarray:
            if om >= w[-1]:
                return Ainf
            k = int(np.clip(np.searchsorted(ww, om, side="right"), 1, len(ww) - 2))
            f = (om - ww[k - 1]) / (ww[k] - ww[k - 1])
            return (1 - f) * AA[k - 1] + f * AA[k]

        return added, np.asarray(h.wamit.hydrostatics.values) + h.add_C
    lh = case.section("linear_hydro")
    if lh is not None:
        return (lambda om: lh.added_mass), lh.stiffness
    return (lambda om: np.zeros((6, 6))), np.zeros((6, 6))


def _mooring(case: Case) -> np.ndarray:
    mo = case.section("mooring")
    if mo is None:
        return np.zeros((6, 6))
    if hasattr(mo, "stiffness"):
        return np.asarray(mo.stiffness)
    from ..modules import PlatformMotion
    from ..mooring.quasi_static import QuasiStaticMooring

    qs = QuasiStaticMooring(mo.layout)
    motion = PlatformMotion(0.0, np.array([0.0, 0.0, case.platform.ref_height]), np.eye(3), np.zeros(3), np.zeros(3))
    return qs.stiffness(qs.init(motion), motion)


def system_matrices(case: Case, added_mass: str = "frequency"):
    """(M, added-mass function, K) of the rigid case about the undisplaced position.
    ``added_mass``: "frequency" (A(omega) from the WAMIT data) or "infinite" (A(inf))."""
    if case.section("turbine") is not None:
        raise ValueError("natural periods here need the rigid whole-system case ([platform] without [turbine])")
    p = case.platform
    M = rigid_body_mass(p.mass, p.cm, p.inertia)
    added, C = _hydro(case)
    if added_mass == "infinite":
        A_inf = added(np.inf)
        added = lambda om: A_inf  # noqa: E731
    elif added_mass != "frequency":
        raise ValueError(f"added_mass must be 'frequency' or 'infinite', got {added_mass!r}")
    K = C + _mooring(case)
    K[3, 3] -= p.mass * case.environment.g * p.cm[2]
    K[4, 4] -= p.mass * case.environment.g * p.cm[2]
    return M, added, K


def natural_periods(case: Case, iterations: int = 30, added_mass: str = "frequency") -> dict[str, float]:
    """Natural period [s] of the mode dominated by each DOF (surge ... yaw), with the
    added mass evaluated at that mode's own frequency (or A(inf), see
    :func:`system_matrices`)."""
    M, added, K = system_matrices(case, added_mass)
    out: dict[str, float] = {}
    om = {d: 0.0 for d in range(6)}
    for _ in range(iterations):
        changed = 0.0
        for d in range(6):
            Mt = M + added(om[d])
            ev, vec = np.linalg.eig(np.linalg.solve(Mt, K))
            # kinetic-energy share of each DOF in each mode: v_i (Mt v)_i
            share = np.real(vec * (Mt @ vec))
            k = int(np.argmax([share[d, j] / np.sum(np.abs(share[:, j])) for j in range(6)]))
            new = float(np.sqrt(max(np.real(ev[k]), 0.0)))
            changed = max(changed, abs(new - om[d]))
            om[d] = new
        if changed < 1e-12:
            break
    for d in range(6):
        out[DOF_NAMES[d]] = 2 * np.pi / om[d] if om[d] > 0 else np.inf
    return out
