"""Craig-Bampton reduction exactly as on the paper's SubDyn page.

Wang & Jonkman, DeepWind 2025, slide 10:

    [U_R; U_L] = [[I, 0], [Phi_R, Phi_m]] [U_R; q_m]

with Guyan modes ``Phi_R = -K_LL^-1 K_LR`` and fixed-interface modes ``Phi_m`` (the
first ``n_modes`` mass-normalised eigenvectors of ``K_LL phi = w^2 M_LL phi``). The
boundary DOFs U_R (interface nodes) follow the TP rigidly, ``U_R = T_I U_TP``, which
gives the reduced EoM

    [[M_BB, M_Bm], [M_mB, I]] [U_TP''; q_m''] + [[C_BB, 0], [0, C_mm]] [...]'
        + [[K_BB, 0], [0, K_mm]] [U_TP; q_m] = [F_TP; F_m]

    M_BB = T_I^T (M_RR + M_RL Phi_R + Phi_R^T M_LR + Phi_R^T M_LL Phi_R) T_I
    M_Bm = T_I^T (M_RL + Phi_R^T M_LL) Phi_m          (M_mB = M_Bm^T)
    K_BB = T_I^T (K_RR + K_RL Phi_R) T_I              (= 0 if floating, as the paper notes)
    K_mm = diag(w_m^2),  C_mm modal (2 zeta w) or Rayleigh (alpha I + beta K_mm)
    C_BB = 0, Rayleigh (alpha M_BB + beta K_BB) or a given 6x6 matrix.

For a floating structure the Guyan modes are exactly the six rigid-body modes, so
``K_BB`` vanishes up to round-off; it is set to exactly zero (SubDyn does the same).
Fixed reaction DOFs are removed before partitioning. DOFs of U_TP: translations and
small rotations of the TP reference point, model axes.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Sequence

import numpy as np
from scipy.linalg import cho_factor, cho_solve, eigh

from ..frames import spatial_transform
from .fem import FEModel

GUYAN_DAMPING = ("none", "rayleigh", "matrix")
MODAL_DAMPING = ("modal", "rayleigh")


@dataclass(frozen=True)
class Damping:
    """Damping of the reduced model.

    modal: ``"modal"`` (zeta: one ratio for all modes or one per mode) or
    ``"rayleigh"`` (alpha [1/s], beta [s]: C_mm = alpha I + beta K_mm).
    guyan: ``"none"``, ``"rayleigh"`` (guyan_alpha, guyan_beta: C_BB = a M_BB + b K_BB)
    or ``"matrix"`` (guyan_matrix, 6x6 [N s/m, N s, N m s]).
    """

    modal: str = "modal"
    zeta: float | Sequence[float] = 0.01
    alpha: float = 0.0
    beta: float = 0.0
    guyan: str = "none"
    guyan_alpha: float = 0.0
    guyan_beta: float = 0.0
    guyan_matrix: np.ndarray | None = None


@dataclass(frozen=True)
class CraigBampton:
    """Reduced substructure (see module docstring). Index arrays R, L refer to the
    FE model's constrained DOF vector; T_I (nR x 6); Phi_R (nL x nR); Phi_m (nL x nm);
    omega (nm,) [rad/s] fixed-interface circular frequencies; M_BB, K_BB, C_BB (6x6);
    M_Bm (6 x nm); K_mm, C_mm (nm x nm). ``freq_hz`` = omega / 2 pi."""

    fe: FEModel
    R: np.ndarray
    L: np.ndarray
    T_I: np.ndarray
    Phi_R: np.ndarray
    Phi_m: np.ndarray
    omega: np.ndarray
    M_BB: np.ndarray
    M_Bm: np.ndarray
    K_BB: np.ndarray
    K_mm: np.ndarray
    C_BB: np.ndarray
    C_mm: np.ndarray
    floating: bool

    @property
    def n_modes(self) -> int:
        return self.Phi_m.shape[1]

    @property
    def M_mB(self) -> np.ndarray:
        return self.M_Bm.T

    @property
    def freq_hz(self) -> np.ndarray:
        return self.omega / (2 * np.pi)

    # rigid-body properties read off the Guyan mass matrix (about the TP point)
    @property
    def mass(self) -> float:
        return float(np.trace(self.M_BB[:3, :3]) / 3.0)

    @property
    def r_PG(self) -> np.ndarray:
        """Centre of mass relative to the TP point [m] (model/body axes):
        M_BB[3:, :3] = m skew(r_PG)."""
        S = self.M_BB[3:, :3] / self.mass
        return 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]])

    @property
    def I_BB(self) -> np.ndarray:
        """3x3 inertia about the TP point [kg m^2] (lower-right block of M_BB)."""
        return self.M_BB[3:, 3:]

    # load projections, cached (the reaction load is evaluated many times per time step)
    @cached_property
    def P_TP(self) -> np.ndarray:
        """6 x n_dof matrix F -> T_I^T (F_R + Phi_R^T F_L) (TP wrench of nodal loads)."""
        P = np.zeros((6, self.fe.n_dof))
        P[:, self.R] = self.T_I.T
        P[:, self.L] = self.T_I.T @ self.Phi_R.T
        return P

    @cached_property
    def P_m(self) -> np.ndarray:
        """n_modes x n_dof matrix F -> Phi_m^T F_L (modal loads)."""
        P = np.zeros((self.n_modes, self.fe.n_dof))
        P[:, self.L] = self.Phi_m.T
        return P

    @cached_property
    def G_trans(self) -> np.ndarray:
        """n_dof x 3: consistent self-weight load per unit gravity vector, F = G_trans @ g."""
        fe = self.fe
        return np.column_stack([fe.gravity_load(np.eye(3)[k]) for k in range(3)])

    def system_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """(6+nm) square mass and stiffness of the reduced EoM, DOFs [U_TP; q_m]."""
        nm = self.n_modes
        M = np.block([[self.M_BB, self.M_Bm], [self.M_mB, np.eye(nm)]])
        K = np.block([[self.K_BB, np.zeros((6, nm))], [np.zeros((nm, 6)), self.K_mm]])
        return M, K

    def frequencies(self) -> np.ndarray:
        """Eigenfrequencies [Hz] of the reduced system (rigid-body zeros included for a
        floating structure)."""
        if self.floating:
            # free-free: the first row gives U_TP'' = -M_BB^-1 M_Bm q'' for the elastic modes, so
            # they solve K_mm q = w^2 (I - M_mB M_BB^-1 M_Bm) q; this avoids the six zero
            # eigenvalues, which cost the full problem ~1e-8 of relative accuracy
            Mc = np.eye(self.n_modes) - self.M_mB @ np.linalg.solve(self.M_BB, self.M_Bm)
            w2 = eigh(self.K_mm, 0.5 * (Mc + Mc.T), eigvals_only=True) if self.n_modes else np.zeros(0)
            w2 = np.concatenate([np.zeros(6), w2])
        else:
            M, K = self.system_matrices()
            w2 = eigh(K, M, eigvals_only=True)
        return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)

    def basis(self) -> np.ndarray:
        """Constrained-DOF vectors (n_dof x (6+nm)) of the reduced coordinates
        [U_TP; q_m]: U_R = T_I U_TP, U_L = Phi_R T_I U_TP + Phi_m q_m; fixed DOFs zero."""
        nc = self.fe.n_dof
        B = np.zeros((nc, 6 + self.n_modes))
        B[self.R, :6] = self.T_I
        B[self.L, :6] = self.Phi_R @ self.T_I
        B[self.L, 6:] = self.Phi_m
        return B

    def split(self, F_c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(F_R, F_L) partitions of a constrained-DOF load vector."""
        return F_c[self.R], F_c[self.L]


def interface_transform(fe: FEModel) -> tuple[np.ndarray, np.ndarray]:
    """Boundary DOF indices R (constrained vector) and T_I (nR x 6) with U_R = T_I U_TP:
    each interface node moves rigidly with the TP point (frames.spatial_transform)."""
    R, blocks = [], []
    for n in fe.interface_nodes:
        R.extend(fe.cdof_map[n])
        blocks.append(spatial_transform(fe.nodes[n] - fe.tp_point))
    return np.array(R, int), np.vstack(blocks)


def roundoff_floor(fe: FEModel) -> float:
    """The relative round-off floor of the reduced eigenfrequencies of ``fe``: eps cond(K_LL)
    (the interior stiffness; ~1e9 for a semi with 24 m columns and 1.6 m braces), no less
    than 1e-9. Rayleigh-Ritz properties (upper bounds, monotone in the mode count) can only
    be checked to this level: the BLAS kernels' summation order moves the frequencies by it
    (measured 5e-9 on one machine, 1.4e-7 on another, for a floor of 2.8e-7)."""
    R, _ = interface_transform(fe)
    L = np.setdiff1d(fe.free, R)
    return max(1e-9, float(np.finfo(float).eps * np.linalg.cond(fe.K[np.ix_(L, L)])))


def reduce(fe: FEModel, n_modes: int, damping: Damping | None = None) -> CraigBampton:
    """Craig-Bampton reduction of ``fe`` keeping ``n_modes`` fixed-interface modes.

    Wang & Jonkman, DeepWind 2025, slide 10 (see module docstring for the matrices).
    """
    damping = damping or Damping()
    R, T_I = interface_transform(fe)
    L = np.setdiff1d(fe.free, R)
    if n_modes < 0 or n_modes > len(L):
        raise ValueError(f"n_modes must be between 0 and {len(L)} (interior DOFs), got {n_modes}")
    M, K = fe.M, fe.K
    MLL, MLR, MRR = M[np.ix_(L, L)], M[np.ix_(L, R)], M[np.ix_(R, R)]
    KLL, KLR, KRR = K[np.ix_(L, L)], K[np.ix_(L, R)], K[np.ix_(R, R)]
    try:
        cf = cho_factor(KLL)
    except np.linalg.LinAlgError:
        raise ValueError("K_LL is singular: part of the structure is not held by the interface and reaction "
                         "joints (mechanism)") from None
    Phi_R = -cho_solve(cf, KLR)
    floating = len(fe.fixed) == 0
    if floating and len(fe.interface_nodes) == 1:
        # Free-free structure, one interface node: the Guyan modes are exactly the rigid-body
        # modes (K times a rigid field is zero, so it solves K_LL Phi_R = -K_LR exactly).
        # Use them: the solve loses cond(K_LL) * eps (1e-8 for a semi with 24 m columns and
        # 1.6 m braces), the exact field keeps M_BB the rigid-body mass to round-off.
        rigid = np.column_stack([fe.rigid_field(np.eye(6)[k], fe.nodes[fe.interface_nodes[0]]) for k in range(6)])
        Phi_exact = rigid[L]
        scale = max(np.abs(Phi_exact).max(), 1.0)
        if np.abs(Phi_R - Phi_exact).max() > 1e-5 * scale:
            raise ValueError("Guyan modes of the floating structure are not rigid-body modes: the FE model has "
                             "a mechanism or is badly conditioned")
        Phi_R = Phi_exact
    if n_modes > 0:
        w2, Phi_m = eigh(KLL, MLL, subset_by_index=[0, n_modes - 1], driver="gvx")
    else:
        w2, Phi_m = np.zeros(0), np.zeros((len(L), 0))
    # a deterministic sign: the largest entry of each mode positive (shared by consumers)
    for k in range(Phi_m.shape[1]):
        i = np.argmax(np.abs(Phi_m[:, k]))
        if Phi_m[i, k] < 0:
            Phi_m[:, k] = -Phi_m[:, k]
    omega = np.sqrt(np.clip(w2, 0.0, None))
    Mt_RR = MRR + MLR.T @ Phi_R + Phi_R.T @ MLR + Phi_R.T @ MLL @ Phi_R
    M_BB = T_I.T @ Mt_RR @ T_I
    M_BB = 0.5 * (M_BB + M_BB.T)  # symmetric to round-off; the Guyan damping is built from the same matrix
    M_Bm = T_I.T @ (MLR.T + Phi_R.T @ MLL) @ Phi_m
    K_BB = np.zeros((6, 6)) if floating else T_I.T @ (KRR + KLR.T @ Phi_R) @ T_I
    K_BB = 0.5 * (K_BB + K_BB.T)
    K_mm = np.diag(w2)
    nm = len(w2)
    if damping.modal == "modal":
        zeta = np.broadcast_to(np.asarray(damping.zeta, float), (nm,)) if nm else np.zeros(0)
        C_mm = np.diag(2.0 * zeta * omega)
    elif damping.modal == "rayleigh":
        C_mm = damping.alpha * np.eye(nm) + damping.beta * K_mm
    else:
        raise ValueError(f"unknown modal damping {damping.modal!r}; expected one of {MODAL_DAMPING}")
    if damping.guyan == "none":
        C_BB = np.zeros((6, 6))
    elif damping.guyan == "rayleigh":
        C_BB = damping.guyan_alpha * M_BB + damping.guyan_beta * K_BB
    elif damping.guyan == "matrix":
        C_BB = np.asarray(damping.guyan_matrix, float)
    else:
        raise ValueError(f"unknown Guyan damping {damping.guyan!r}; expected one of {GUYAN_DAMPING}")
    return CraigBampton(fe, R, L, T_I, Phi_R, Phi_m, omega, M_BB, M_Bm, K_BB, K_mm, C_BB, C_mm, floating)
