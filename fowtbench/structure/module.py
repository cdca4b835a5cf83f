"""A SubDyn-like load module: the flexible substructure as seen from the platform.

OpenFAST module shape (modules.py): parameters (the Craig-Bampton model, the reaction
form, where the TP sits on the platform), states (modal amplitudes q_m, rates and the
modal forcing at the state's time), input (the platform motion), outputs (the TP
reaction moved to the platform reference point, with its acceleration-proportional part
as a mass matrix, and SubDyn's modal channels SSqmNN / SSqmdNN).

The platform DOFs are the Guyan (rigid-body) motion of the substructure: the reaction
contains the substructure's whole rigid-body inertia (R M_BB R^T in the v4 form), so a
formulation using this module must not count the substructure's mass again.

The modal equation (Wang & Jonkman, DeepWind 2025, slides 10-12, second row of the reduced
EoM): q'' + C_mm q' + K_mm q = g(t), with g = Phi_m^T F_L' - M_mB' [V'; w'] from
:func:`fowtbench.structure.reaction.modal_acceleration`. It is advanced once per
accepted step (never inside a solver's iterations), exactly for a forcing that varies
linearly over the step (matrix exponential of the augmented linear system), so it is
stable for any step and second-order accurate in the forcing's variation. The forcing
needs the platform acceleration at the end of the step (``motion.acceleration`` and
``motion.alpha``): the module is loosely coupled, as SubDyn is to ElastoDyn through the
glue code's input-output solve, lagging by one step in the q_m feedback.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm

from ..modules import Loads, PlatformMotion
from .craig_bampton import CraigBampton
from .reaction import (REACTION_FORMS, TPMotion, modal_acceleration, reaction_load, shift_to_reference)


@dataclass(frozen=True)
class SubstructureState:
    """t [s]; q, qd: modal amplitudes and rates; forcing: g(t) of the modal equation."""

    t: float
    q: np.ndarray
    qd: np.ndarray
    forcing: np.ndarray


@dataclass
class FlexibleSubstructure:
    """Load module of a floating Craig-Bampton substructure (module docstring).

    cb: the reduced model; form: reaction form (reaction.REACTION_FORMS); tp_offset: the TP
    point relative to the platform reference point, body axes [m]; g [m/s^2];
    external: optional ``f(motion) -> constrained-DOF nodal loads`` (earth frame)."""

    cb: CraigBampton
    form: str = "v4"
    tp_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    g: float = 9.80665
    external: object = None
    name: str = "substructure"

    def __post_init__(self):
        if self.form not in REACTION_FORMS:
            raise ValueError(f"unknown reaction form {self.form!r}; expected one of {REACTION_FORMS}")
        self.tp_offset = np.asarray(self.tp_offset, float)
        self._expm_cache: dict[float, np.ndarray] = {}

    # -- helpers --------------------------------------------------------------------
    def _tp(self, motion: PlatformMotion, need_acc: bool) -> tuple[TPMotion, np.ndarray]:
        R = np.asarray(motion.R, float)
        r = R @ self.tp_offset
        w = np.asarray(motion.omega, float)
        if motion.acceleration is None or motion.alpha is None:
            if need_acc:
                raise ValueError("FlexibleSubstructure.update_states needs the platform acceleration "
                                 "(PlatformMotion.acceleration and .alpha) to force the modal equation")
            a, al = np.zeros(3), np.zeros(3)
        else:
            a, al = np.asarray(motion.acceleration, float), np.asarray(motion.alpha, float)
        a_tp = a + np.cross(al, r) + np.cross(w, np.cross(w, r))
        tp = TPMotion(R=R, velocity=np.asarray(motion.velocity, float) + np.cross(w, r), omega=w,
                      acceleration=a_tp, alpha=al, displacement=np.asarray(motion.position, float) + r)
        return tp, r

    def _forcing(self, motion: PlatformMotion, need_acc: bool) -> np.ndarray:
        tp, _ = self._tp(motion, need_acc)
        F = self.external(motion) if self.external is not None else None
        f, B = modal_acceleration(self.cb, self.form, tp, None, None, F, self.g)  # q = qd = 0
        return f - B @ tp.Udd

    def _propagator(self, dt: float) -> np.ndarray:
        """exp(A dt) of z = [q, qd, g, g'] with q'' = g - C qd - K q, g' constant."""
        key = round(dt, 12)
        if key not in self._expm_cache:
            n = self.cb.n_modes
            I, Z = np.eye(n), np.zeros((n, n))
            A = np.block([[Z, I, Z, Z], [-self.cb.K_mm, -self.cb.C_mm, I, Z], [Z, Z, Z, I], [Z, Z, Z, Z]])
            self._expm_cache[key] = expm(A * dt)
        return self._expm_cache[key]

    # -- module interface -------------------------------------------------------------
    def init(self, motion: PlatformMotion) -> SubstructureState:
        """Initial modal state: at rest, in static balance with the initial loads
        (K_mm q = g), so a structure starting in equilibrium does not ring."""
        g0 = self._forcing(motion, need_acc=False)
        q0 = np.linalg.solve(self.cb.K_mm, g0) if self.cb.n_modes else np.zeros(0)
        return SubstructureState(float(motion.t), q0, np.zeros_like(q0), g0)

    def calc_output(self, state: SubstructureState, motion: PlatformMotion) -> Loads:
        tp, r = self._tp(motion, need_acc=False)
        F = self.external(motion) if self.external is not None else None
        rl = reaction_load(self.cb, self.form, tp, state.q, state.qd, F, self.g)
        rl = shift_to_reference(rl, r, tp.omega)
        ch = {f"SSqm{k + 1:02d}": float(v) for k, v in enumerate(state.q)}
        ch.update({f"SSqmd{k + 1:02d}": float(v) for k, v in enumerate(state.qd)})
        return Loads(rl.wrench, rl.mass, ch)

    def update_states(self, state: SubstructureState, motion: PlatformMotion) -> SubstructureState:
        dt = float(motion.t) - state.t
        if dt <= 0:
            raise ValueError(f"update_states must advance time (from {state.t} to {motion.t})")
        g1 = self._forcing(motion, need_acc=True)
        n = self.cb.n_modes
        if n == 0:
            return SubstructureState(float(motion.t), state.q, state.qd, g1)
        z = np.concatenate([state.q, state.qd, state.forcing, (g1 - state.forcing) / dt])
        z1 = self._propagator(dt) @ z
        return SubstructureState(float(motion.t), z1[:n], z1[n:2 * n], g1)

    def channel_units(self) -> dict[str, str]:
        n = self.cb.n_modes
        # mass-normalised modes: q in sqrt(kg) m
        out = {f"SSqm{k + 1:02d}": "(kg^0.5 m)" for k in range(n)}
        out.update({f"SSqmd{k + 1:02d}": "(kg^0.5 m/s)" for k in range(n)})
        return out
