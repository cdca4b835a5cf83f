"""Craig-Bampton reduction (Wang & Jonkman, DeepWind 2025, slide 10) against the full FE model."""
from pathlib import Path

import numpy as np
import pytest

from fowtbench.modules import rigid_body_mass
from fowtbench.structure.config import load_structure_file
from fowtbench.structure.craig_bampton import Damping, reduce, roundoff_floor
from fowtbench.structure.fem import Frame, Member, PointMass, Reaction, Section, assemble, rigid_body_properties

CASES = Path(__file__).resolve().parents[1] / "cases"
E, G, RHO = 210e9, 80.8e9, 7850.0


@pytest.fixture(scope="module")
def oc4():
    return load_structure_file(CASES / "structures" / "oc4semi.toml", "substructure")


def jacket_like(floating: bool):
    """A small tripod frame with a rigid link to the TP, an offset point mass, mixed
    element types; bottom-fixed (three clamped legs) or floating."""
    leg = Section.circular("leg", 1.5, 0.04, E, G, RHO)
    br = Section.circular("br", 0.8, 0.02, E, G, RHO)
    joints = {1: np.array([0.0, 0.0, 20.0]), 9: np.array([0.0, 0.0, 24.0])}
    mem = [Member(99, 1, 9, "rigid", rigid_mass_per_length=800.0)]
    reactions = []
    for k, a in enumerate(np.radians([0.0, 120.0, 240.0])):
        b = 10 * (k + 2)
        joints[b] = np.array([12 * np.cos(a), 12 * np.sin(a), -30.0])
        joints[b + 1] = np.array([6 * np.cos(a), 6 * np.sin(a), 0.0])
        mem += [Member(b, b, b + 1, "beam", leg, leg, "timoshenko", 4),
                Member(b + 1, b + 1, 1, "beam", leg, leg, "euler_bernoulli", 3)]
        reactions.append(Reaction(b))
    for k in range(3):
        b, c = 10 * (k + 2), 10 * ((k + 1) % 3 + 2)
        mem.append(Member(100 + k, b + 1, c + 1, "beam", br, br, "euler_bernoulli", 3))
        mem.append(Member(200 + k, b, c + 1, "beam", br, br, "euler_bernoulli", 4))
    masses = (PointMass(9, 5.0e4, np.array([0.3, -0.2, 1.0]), np.diag([2e5, 3e5, 1e5])),)
    return Frame(joints, tuple(mem), (9,), joints[9].copy(), masses, () if floating else tuple(reactions))


@pytest.mark.slow
@pytest.mark.parametrize("which", ["oc4", "tripod_floating"])
def test_guyan_mass_is_the_rigid_body_mass(which, oc4):
    """M_BB equals the 6x6 rigid-body mass matrix about the TP point of the whole
    structure (mass, CM and inertia computed directly from the geometry, independently
    of the FE matrices) to round-off: Guyan modes of a floating structure are exactly
    its rigid-body modes, and consistent mass integrates rigid motion exactly."""
    frame = oc4.frame if which == "oc4" else jacket_like(True)
    cb = reduce(assemble(frame), 8)
    m, c, J = rigid_body_properties(frame)
    r = c - frame.tp_point
    I_cm = J - m * (r @ r * np.eye(3) - np.outer(r, r))
    M_rb = rigid_body_mass(m, r, I_cm)
    assert np.abs(cb.M_BB - M_rb).max() < 1e-11 * np.abs(M_rb).max()
    assert cb.mass == pytest.approx(m, rel=1e-12)
    assert np.allclose(cb.r_PG, r, atol=1e-9 * max(1.0, np.linalg.norm(r)))
    assert np.abs(cb.I_BB - J).max() < 1e-11 * np.abs(J).max()
    assert cb.floating and np.all(cb.K_BB == 0.0)


@pytest.mark.slow
@pytest.mark.parametrize("floating", [True, False])
def test_cb_frequencies_converge_from_above(floating, oc4):
    """Reduced-model frequencies are upper bounds of the full FE model's (Rayleigh-Ritz on
    a subspace), decrease monotonically as fixed-interface modes are added (nested
    subspaces) and equal them when all interior modes are kept. Measured: the error of
    the first elastic frequency falls by orders of magnitude over the first few modes.
    Tolerance: the eigenvalue round-off floor of these stiff/heavy frames, eps cond(K_LL)
    (cond ~ 1e9 for the semi: 24 m columns, 1.6 m braces; the frequencies' relative round-off
    is half the eigenvalues'), and no looser than 1e-9. Measured: 5e-9 on one machine,
    1.4e-7 on another (the BLAS kernels' summation order), against a floor of ~2e-7."""
    frame = oc4.frame if floating else jacket_like(False)
    fe = assemble(frame)
    tol = roundoff_floor(fe)
    # the full model with the interface rigidly following the TP is the reference; with one
    # interface node this is the full FE model itself
    n_rb = 6 if floating else 0
    f_full, _ = fe.eigen(n_rb + 10, fixed=True)
    f_full = f_full[n_rb:n_rb + 8]
    prev = None
    errs = []
    counts = (1, 2, 4, 8, 16) if floating else (1, 2, 4, 8, 16, 32, 64)
    for nm in counts:
        cb = reduce(fe, nm)
        f = cb.frequencies()[n_rb:]
        k = min(len(f), 8)
        assert np.all(f[:k] >= f_full[:k] * (1 - tol)), "CB frequencies must be upper bounds"
        if prev is not None:
            kk = min(k, len(prev))
            assert np.all(f[:kk] <= prev[:kk] * (1 + tol)), "must not increase as modes are added"
        prev = f
        errs.append((f[0] - f_full[0]) / f_full[0])
    print("first elastic frequency", f_full[0], "Hz; CB relative errors vs n_modes", dict(zip(counts, errs)))
    # measured: floating semi ~1e-9 (round-off) from 8 modes on; the bottom-fixed tripod, whose
    # first mode mixes many leg modes, converges algebraically, error ~ n_modes^-2.4
    assert errs[0] > 1e-3
    if floating:
        assert abs(errs[3]) < 1e-7
    else:
        slope = -np.polyfit(np.log(counts[3:]), np.log(errs[3:]), 1)[0]
        print("tripod convergence order in n_modes:", slope)
        assert slope > 1.5 and errs[-1] < 1e-4
    if not floating:  # keeping every interior mode reproduces the full model (cheap for the tripod)
        cb_all = reduce(fe, len(np.setdiff1d(fe.free, reduce(fe, 0).R)))
        f_all = cb_all.frequencies()
        assert np.allclose(f_all[:8], f_full[:8], rtol=tol)


@pytest.mark.slow
def test_cb_matrices_are_the_projection_of_the_full_model(oc4):
    """The reduced matrices are B^T M B and B^T K B with the CB basis B (columns T_I and
    Phi_R T_I for U_TP, Phi_m for q_m): Phi_m mass-normalised, M_mm = I, K_mm diagonal,
    the modal-Guyan stiffness coupling zero (the defining properties of the reduction)."""
    cb = oc4.cb
    B = cb.basis()
    Mr, Kr = cb.system_matrices()
    fe = cb.fe
    assert np.allclose(B.T @ fe.M @ B, Mr, rtol=1e-10, atol=1e-9 * np.abs(Mr).max())
    KBB = B.T @ fe.K @ B
    # floating: the Guyan (rigid) columns carry no strain energy; the round-off of K @ rigid field
    # scales with |K| |B|^2 eps
    assert np.abs(KBB[:6, :]).max() < 1e-12 * np.abs(fe.K).max() * np.abs(B).max() ** 2
    assert np.allclose(KBB[6:, 6:], cb.K_mm, rtol=1e-9, atol=1e-9 * np.abs(cb.K_mm).max())


def test_cantilever_kbb_is_the_exact_tip_stiffness():
    """Bottom-fixed: K_BB is the static condensation of the structure on the TP DOFs; for
    a uniform cantilever with the TP at the tip it is the exact Euler-Bernoulli tip
    stiffness [[12EI/L^3, -6EI/L^2], [-6EI/L^2, 4EI/L]] (plus EA/L, GJ/L)."""
    L = 25.0
    sec = Section.circular("s", 2.0, 0.05, E, G, RHO)
    p = sec.props
    joints = {1: np.zeros(3), 2: np.array([0.0, 0.0, L])}
    frame = Frame(joints, (Member(1, 1, 2, "beam", sec, sec, "euler_bernoulli", 5),), (2,), joints[2].copy(),
                  reactions=(Reaction(1),))
    cb = reduce(assemble(frame), 4)
    K = cb.K_BB
    EI = p.EIy
    assert K[0, 0] == pytest.approx(12 * EI / L**3, rel=1e-9)
    # a tip force +Fx bends the tip toward +x with a positive slope ry (ry turns z into x), so
    # the coupling of ux and ry in the stiffness (inverse of the compliance) is negative
    assert K[0, 4] == pytest.approx(-6 * EI / L**2, rel=1e-9)
    assert K[4, 4] == pytest.approx(4 * EI / L, rel=1e-9)
    assert K[2, 2] == pytest.approx(p.EA / L, rel=1e-9)
    assert K[5, 5] == pytest.approx(p.GJ / L, rel=1e-9)
    assert not cb.floating


@pytest.mark.slow
def test_damping_options(oc4):
    """Modal damping C_mm = diag(2 zeta w); Rayleigh C_mm = alpha I + beta K_mm; Guyan
    Rayleigh C_BB = alpha M_BB (K_BB = 0 floating) or a given matrix."""
    fe = oc4.fe
    cb = reduce(fe, 5, Damping("modal", [0.01, 0.02, 0.03, 0.04, 0.05]))
    assert np.allclose(np.diag(cb.C_mm), 2 * np.array([0.01, 0.02, 0.03, 0.04, 0.05]) * cb.omega)
    cb = reduce(fe, 5, Damping("rayleigh", alpha=0.1, beta=0.002, guyan="rayleigh", guyan_alpha=0.05))
    assert np.allclose(cb.C_mm, 0.1 * np.eye(5) + 0.002 * cb.K_mm)
    assert np.allclose(cb.C_BB, 0.05 * cb.M_BB)
    C6 = np.diag([1e5, 1e5, 2e5, 1e7, 1e7, 2e7])
    assert np.array_equal(reduce(fe, 2, Damping(guyan="matrix", guyan_matrix=C6)).C_BB, C6)
    with pytest.raises(ValueError, match="n_modes"):
        reduce(fe, 10**6)


def test_several_interface_joints_follow_the_tp_rigidly():
    """Three interface joints (the tripod's leg tops) rigidly attached to a TP point off all
    of them: U_R = T_I U_TP, and M_BB is again the rigid-body mass of the whole structure
    (Phi_R T_I is a rigid-body field) up to the K_LL solve's round-off."""
    import dataclasses

    fr = dataclasses.replace(jacket_like(True), interface=(21, 31, 41), tp_point=np.array([0.5, 0.2, 5.0]))
    fe = assemble(fr)
    cb = reduce(fe, 6)
    assert cb.T_I.shape == (18, 6)
    m, c, J = rigid_body_properties(fr)
    r = c - fr.tp_point
    M_rb = rigid_body_mass(m, r, J - m * (r @ r * np.eye(3) - np.outer(r, r)))
    assert np.abs(cb.M_BB - M_rb).max() < 1e-9 * np.abs(M_rb).max()
    rigid = np.column_stack([fe.rigid_field(np.eye(6)[k]) for k in range(6)])
    assert np.abs(cb.Phi_R @ cb.T_I - rigid[cb.L]).max() < 1e-9 * np.abs(rigid).max()
