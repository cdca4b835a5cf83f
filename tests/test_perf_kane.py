"""The optimised paths of the Kane turbine model agree with the pure-Python reference.

The compiled kernels (fowtbench/kane/compiled.py) assemble the same frames, points and
generalised inertia as fowtbench/kane/kinematics.py and eom.py; every quantity must agree
to round-off. Tolerance: 1e-12 relative to the largest entry of each array. The kernels
add the same terms in a different order (explicit loops instead of BLAS and einsum), so
they differ by a few ulps of the largest term (~1e-16 relative per operation, a few tens
of operations per entry); 1e-12 leaves a margin of ~1e3 and is still ~1e9 smaller than any
physical term (a wrong sign or a missing omega x (omega x r) changes entries at O(1)).
No timings here: speed is measured in verification/benchmarks/suite_realtime.py.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fowtbench.case import load_case
from fowtbench.kane.integrate import ABM4
from fowtbench.kane.simulate import build_model

ROOT = Path(__file__).resolve().parents[1]
TURBINE = ROOT / "cases" / "nrel5mw_oc4semi_turbine.toml"
RTOL = 1e-12
FRAMES = ("platform", "top_frame", "nacelle", "shaft", "rotor", "generator")
POINTS = ("ref", "platform_cm", "tower_base", "top", "nacelle_cm", "hub")

def close(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and np.max(np.abs(a - b)) <= RTOL * max(np.max(np.abs(b)), 1e-300)


def moving_state(model, case, seed: int) -> np.ndarray:
    """A state far from rest: large platform angles (yaw 60 deg), every speed nonzero,
    tower deflected (so the axial-reduction and shape-rate terms are exercised)."""
    rng = np.random.default_rng(seed)
    x = model.initial_state(case).copy()
    n = model.ndof
    x[:n] += rng.normal(0.0, 0.3, n)
    x[5] = np.radians(60.0)
    x[6:10] = rng.normal(0.0, 0.5, 4)  # tower modes [m]
    x[n:2 * n] += rng.normal(0.0, 0.2, n)
    return x


@pytest.fixture(scope="module")
def case():
    return load_case(TURBINE)


@pytest.mark.parametrize("formulation", ["exact", "small"])
def test_compiled_bodies_match_the_reference_chain(case, formulation):
    model = build_model(case, formulation)
    for seed in range(3):
        x = moving_state(model, case, seed)
        fast, ref = model._bodies_compiled(x), model.bodies_reference(x)
        for name in FRAMES:
            f, r = getattr(fast, name), getattr(ref, name)
            for attr in ("R", "partials", "omega", "alpha_rem"):
                assert close(getattr(f, attr), getattr(r, attr)), (name, attr)
        for name in POINTS:
            f, r = getattr(fast, name), getattr(ref, name)
            for attr in ("position", "partials", "velocity", "accel_rem"):
                assert close(getattr(f, attr), getattr(r, attr)), (name, attr)
        for f, r in zip(fast.sections, ref.sections):
            assert close(f, r)


@pytest.mark.parametrize("formulation", ["exact", "small"])
def test_compiled_generalised_inertia_and_gravity_match(case, formulation):
    model = build_model(case, formulation)
    x = moving_state(model, case, 7)
    fast, ref = model._bodies_compiled(x), model.bodies_reference(x)
    assert ref.inertia_gravity is None and fast.inertia_gravity is not None
    (Mf, ff), (Mr, fr) = model._inertia_terms(fast), model._inertia_terms(ref)
    assert close(Mf, Mr) and close(ff, fr)
    assert close(model._gravity(fast), model._gravity(ref))
    # the mass matrix is symmetric positive definite on the enabled DOFs
    e = model.enabled
    assert close(Mf, Mf.T)
    assert np.all(np.linalg.eigvalsh(Mf[np.ix_(e, e)]) > 0)


def test_memoised_bodies_follow_the_state(case):
    """The one-entry memo of TurbineModel.bodies returns the stored object only for the
    same state bytes; a changed state (also changed in place) gets new kinematics."""
    model = build_model(case, "exact")
    x = moving_state(model, case, 3)
    b1 = model.bodies(x)
    assert model.bodies(x.copy()) is b1
    x[5] += 0.1
    b2 = model.bodies(x)
    assert b2 is not b1
    assert close(b2.platform.R, model.bodies_reference(x).platform.R)


def test_compiled_and_reference_runs_agree(case, monkeypatch):
    """Two seconds of the operating turbine (rotor, controller, hydro, mooring) integrated
    with ABM4 on both paths: the trajectories agree to round-off amplified by the
    integration (1e-9 relative: 160 steps of a smooth, stable system)."""
    runs = []
    for jit in ("1", "0"):
        monkeypatch.setenv("FOWTBENCH_NO_JIT", "0" if jit == "1" else "1")
        model = build_model(case, "exact")
        x = model.initial_state(case)
        states = model.init_states(0.0, x)
        integ = ABM4(lambda t, y: model.rhs(t, y, states), 0.0125)
        t = 0.0
        for n in range(160):
            x = integ.step(t, x)
            t = (n + 1) * 0.0125
            states = model.update_states(states, t, x)
        runs.append(x)
    fast, ref = runs
    scale = np.maximum(np.abs(ref), 1e-3)
    assert np.max(np.abs(fast - ref) / scale) < 1e-9


def test_compiled_tower_base_loads_match(case):
    """TwrBs* from the compiled resultant (compiled bodies) = the Python sum (reference
    bodies), with the rotor thrust as an external load, at a moving state."""
    model = build_model(case, "exact")
    x = moving_state(model, case, 11)
    states = model.init_states(0.0, x)
    fast, ref = model._bodies_compiled(x), model.bodies_reference(x)
    M, f, _, above = model.forcing(0.0, x, states, fast)
    udot = model.accelerations(M, f)
    ext = above.external
    assert ext  # the rotor's thrust and torque are included
    assert close(model.tower_base_loads(fast, x, udot, ext), model.tower_base_loads(ref, x, udot, ext))


def test_compiled_platform_loads_match(case, monkeypatch):
    """eom.platform_loads (the modules' wrench and added mass into M u_dot = f): the
    compiled kernel = generalized_active + added_mass_terms, at a moving state with a
    full symmetric added mass and a 6-component wrench; and a zero added mass leaves M."""
    from fowtbench.kane import eom

    model = build_model(case, "exact")
    x = moving_state(model, case, 5)
    b = model.bodies_reference(x)
    rng = np.random.default_rng(2)
    A = rng.normal(0.0, 1e6, (6, 6))
    A = A @ A.T
    w = rng.normal(0.0, 1e6, 6)
    M0, f0 = model._inertia_terms(b)
    monkeypatch.setenv("FOWTBENCH_NO_JIT", "1")
    Mr, fr = eom.platform_loads(M0, f0, w, A, b.ref, b.platform)
    monkeypatch.setenv("FOWTBENCH_NO_JIT", "0")
    Mf, ff = eom.platform_loads(M0, f0, w, A, b.ref, b.platform)
    assert close(Mf, Mr) and close(ff, fr)
    assert not close(Mr, M0)  # the added mass is really there
    Mz, fz = eom.platform_loads(M0, f0, w, np.zeros((6, 6)), b.ref, b.platform)
    assert close(Mz, M0)


def test_compiled_rigid_body_with_gravity_matches(monkeypatch):
    """eom.rigid_body_with_gravity (the rigid platform's M and f*, weight included): the
    compiled kernel = point_fixed_in + rigid_body_inertia + generalized_active, at a
    moving state (every speed nonzero, yaw far from 0) with an off-diagonal inertia and an
    off-axis centre of mass; both formulations."""
    from fowtbench.kane import eom
    from fowtbench.kane.kinematics import platform_frame, platform_reference_point

    rng = np.random.default_rng(3)
    q, u = rng.normal(0.0, 0.3, 6), rng.normal(0.0, 0.2, 6)
    q[5] = 1.1
    I = rng.normal(0.0, 1e9, (3, 3))
    I = I @ I.T + 1e10 * np.eye(3)
    cm = np.array([0.4, -0.3, -12.0])
    for form in ("exact", "small"):
        frame, ref = platform_frame(q, u, form), platform_reference_point(q, u, 1.5)
        monkeypatch.setenv("FOWTBENCH_NO_JIT", "1")
        Mr, fr = eom.rigid_body_with_gravity(2e7, I, cm, 9.81, frame, ref)
        monkeypatch.setenv("FOWTBENCH_NO_JIT", "0")
        Mf, ff = eom.rigid_body_with_gravity(2e7, I, cm, 9.81, frame, ref)
        assert close(Mf, Mr) and close(ff, fr)
        # the weight is in f: without gravity f changes by m g along heave
        Mg, fg = eom.rigid_body_with_gravity(2e7, I, cm, 0.0, frame, ref)
        assert abs((fg - ff)[2] - 2e7 * 9.81) < 1e-6 * 2e7 * 9.81
