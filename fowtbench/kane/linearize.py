"""Linearisation of the Kane models about an operating point.

Numerical, central differences of the full nonlinear first-order system
x_dot = f(x), x = [q; u] over the enabled DOFs (the generator azimuth, a cyclic
coordinate, is excluded from the positions, its rate kept), with load-module states
frozen at the operating point. Eigenvalues lambda of the state matrix give the coupled
modes: frequency |lambda| / 2 pi [Hz] (undamped natural frequency), damping ratio
-Re(lambda) / |lambda|, dominant DOF by the modal kinetic-energy share M_ii |phi_i|^2.

Radiation memory. With frozen module states the hydrodynamics enter through A-infinity
only. ``radiation_states=True`` appends the states z of a state-space radiation model
(``RdtnMod = "state-space"``: z' = A_r z + B_r v_h, F_h = -C_r z in the heading frame,
Wang & Jonkman 2025, slide 16) to the state vector, as OpenFAST's linearisation appends HydroDyn's radiation
states: the coupling columns d f / d z come from the full model with z perturbed in the
module's state, the rows d z' / d x = B_r d v_h / d x from the platform twist resolved in
the heading frame. The structural modes of the augmented matrix are then found by the
modal assurance criterion against the modes without memory (the added eigenvalues are
the radiation model's own, heavily damped, and are not reported).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from ..case import Case


@dataclass(frozen=True)
class Mode:
    frequency_hz: float
    damping_ratio: float
    dof: str

    def as_dict(self) -> dict:
        return {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio, "dof": self.dof}


def _dofs(model) -> np.ndarray:
    en = getattr(model, "enabled", None)
    en = np.ones(model.ndof, bool) if en is None else en.copy()
    return en


def static_equilibrium(model, x0: np.ndarray, states: list, t: float = 0.0) -> np.ndarray:
    """Positions where the enabled DOFs' generalised forces vanish at zero rates (except
    the rates of disabled DOFs, e.g. a rotor held at constant speed)."""
    n = model.ndof
    en = _dofs(model)
    pos = np.where(en)[0]
    pos = pos[[model.dof_names[i] != "GeAz" for i in pos]]
    x = x0.copy()
    x[n:][en] = 0.0

    def resid(p):
        xx = x.copy()
        xx[pos] = p
        M, f, _ = model.mass_and_forcing(t, xx, states)
        scale = np.sqrt(np.abs(np.diag(M)))[pos]
        return (f[pos] / scale)

    sol = least_squares(resid, x[pos], xtol=1e-14, ftol=1e-14, gtol=1e-14)
    x[pos] = sol.x
    return x


def _reduced_index(model, x_op: np.ndarray) -> list[int]:
    """Positions of the enabled DOFs (without GeAz), their rates, then any appended states
    (e.g. substructure modal states and rates), as indices into the full state vector."""
    n = model.ndof
    en = _dofs(model)
    pos = [i for i in np.where(en)[0] if model.dof_names[i] != "GeAz"]
    rates = list(np.where(en)[0])
    return pos + [n + i for i in rates] + list(range(2 * n, len(x_op)))


def state_matrix(model, x_op: np.ndarray, states: list, t: float = 0.0, rel_step: float = 1e-6):
    """A = d f / d x over the reduced state (positions without GeAz, enabled rates)."""
    idx = _reduced_index(model, x_op)
    n = model.ndof
    en = _dofs(model)
    pos = [i for i in np.where(en)[0] if model.dof_names[i] != "GeAz"]
    rates = list(np.where(en)[0])
    m = len(idx)
    A = np.zeros((m, m))

    def f(x):
        xd = model.rhs(t, x, states)
        return xd[idx]

    for k, i in enumerate(idx):
        h = rel_step * max(1.0, abs(x_op[i]))
        xp, xm = x_op.copy(), x_op.copy()
        xp[i] += h
        xm[i] -= h
        A[:, k] = (f(xp) - f(xm)) / (2 * h)
    return A, pos, rates


def _radiation_modules(model) -> list[int]:
    """Indices of the load modules whose radiation memory is a state-space model."""
    from ..hydro.radiation import RadiationStateSpace

    return [k for k, mod in enumerate(model.modules) if isinstance(getattr(mod, "radiation", None), RadiationStateSpace)]


def radiation_coupling(model, x_op: np.ndarray, states: list, idx: list[int], t: float = 0.0,
                       rel_step: float = 1e-6) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A_r, F_z, Z_x) of every state-space radiation model of the model's load modules,
    stacked: z' = A_r z + Z_x x (x the reduced state ``idx``) and the structural state
    derivative's dependence F_z = d f / d z. Raises ValueError when a module's radiation
    is by convolution (a memory without states cannot enter a state matrix)."""
    import dataclasses

    from ..hydro.linear import block_rotation
    from ..frames import rot_z

    ks = _radiation_modules(model)
    conv = [mod.name for mod in model.modules
            if getattr(mod, "radiation", None) is not None and model.modules.index(mod) not in ks]
    if conv:
        raise ValueError(f"{', '.join(conv)}: the radiation memory is a convolution; linearising with radiation "
                         f"states needs RdtnMod = \"state-space\" (e.g. --set hydro.RdtnMod=state-space)")
    blocks_A, cols_F, rows_Z = [], [], []
    for k in ks:
        mod, st = model.modules[k], states[k]
        fit = mod.radiation.fit
        z0, v0 = st.rad
        if np.any(z0) or abs(t - st.t_rad) > 0:
            raise ValueError(f"{mod.name}: linearisation about a state with radiation memory is not supported")
        F = np.zeros((len(idx), fit.n_states))
        for j in range(fit.n_states):
            col = []
            for sgn in (1.0, -1.0):
                z = np.zeros(fit.n_states)
                z[j] = sgn
                ss = list(states)
                ss[k] = dataclasses.replace(st, rad=(z, v0))
                col.append(model.rhs(t, x_op, ss)[idx])
            F[:, j] = 0.5 * (col[0] - col[1])  # exactly linear in z: a unit step is exact
        T = block_rotation(rot_z(mod.heading(st)))
        Z = np.zeros((6, len(idx)))
        for c, i in enumerate(idx):
            h = rel_step * max(1.0, abs(x_op[i]))
            xp, xm = x_op.copy(), x_op.copy()
            xp[i] += h
            xm[i] -= h
            Z[:, c] = T.T @ (model.motion(t, xp).twist - model.motion(t, xm).twist) / (2 * h)
        blocks_A.append(fit.A)
        cols_F.append(F)
        rows_Z.append(fit.B @ Z)
    import scipy.linalg

    return scipy.linalg.block_diag(*blocks_A), np.hstack(cols_F), np.vstack(rows_Z)


def _mac(a: np.ndarray, b: np.ndarray) -> float:
    return float(abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real))


def modes(model, x_op: np.ndarray, states: list, t: float = 0.0, radiation_states: bool = False) -> list[Mode]:
    A, pos, rates = state_matrix(model, x_op, states, t)
    lam, vec = np.linalg.eig(A)
    if radiation_states:
        idx = _reduced_index(model, x_op)
        Ar, Fz, Zx = radiation_coupling(model, x_op, states, idx, t)
        Aug = np.block([[A, Fz], [Zx, Ar]])
        lam_a, vec_a = np.linalg.eig(Aug)
        m = A.shape[0]
        taken: set[int] = set()
        lam2, vec2 = lam.copy(), vec.copy()
        # each structural mode keeps the eigenvalue whose structural part it resembles most
        for k in np.argsort(np.abs(lam)):
            if lam[k].imag < -1e-12:
                continue
            macs = [(_mac(vec[:, k], vec_a[:m, j]) if (j not in taken and lam_a[j].imag >= -1e-12) else -1.0)
                    for j in range(len(lam_a))]
            j = int(np.argmax(macs))
            taken.add(j)
            lam2[k], vec2[:, k] = lam_a[j], vec_a[:m, j]
        lam, vec = lam2, vec2
    M, _, _ = model.mass_and_forcing(t, x_op, states)
    out = []
    npos = len(pos)
    nm = (len(x_op) - 2 * model.ndof) // 2
    names = list(model.dof_names) + [f"SSqm{k + 1:02d}" for k in range(nm)]
    for k in np.argsort(np.abs(lam)):
        l = lam[k]
        if l.imag < -1e-12:  # keep one of each complex pair
            continue
        w = abs(l)
        if w < 2 * np.pi * 1e-4:  # rigid-body (zero) eigenvalues, e.g. an unsprung yaw bearing
            continue
        # modal speeds of the rate states, weighted by the mass-matrix diagonal
        # modal speeds weighted by the mass-matrix diagonal (modal coordinates are mass-normalised)
        v = vec[npos:npos + len(rates), k]
        e = np.abs(v) ** 2 * np.diag(M)[rates]
        if nm:
            e = np.concatenate([e, np.abs(vec[npos + len(rates) + nm:, k]) ** 2])
        labels = [names[i] for i in rates] + names[model.ndof:]
        out.append(Mode(float(w / (2 * np.pi)), float(-l.real / w), labels[int(np.argmax(e))]))
    return out


def linearize(case: Case, formulation: str = "exact", equilibrium: bool = True,
              radiation_states: bool = False) -> list[Mode]:
    """Coupled modes of a case's Kane model about its (static-equilibrium) operating point;
    ``radiation_states``: with the state-space radiation memory (module docstring)."""
    from .simulate import build_model

    model = build_model(case, formulation)
    x0 = model.initial_state(case)
    t = 0.0
    states = model.init_states(t, x0)
    x_op = static_equilibrium(model, x0, states) if equilibrium else x0
    return modes(model, x_op, states, radiation_states=radiation_states)
