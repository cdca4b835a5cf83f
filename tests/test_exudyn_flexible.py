"""Flexible bodies of the Exudyn model (ObjectFFRFreducedOrder with Exudyn's own
Hurty/Craig-Bampton modes of the shared frame FE matrices): natural frequencies against
the full FE model, rigid-body properties of the reduced body."""
import exudyn as exu
import numpy as np
import pytest
from scipy.linalg import eigh

from fowtbench.exudyn_model.flexible import add_ffrf_body, craig_bampton_fem, mass_nodes, position_model
from fowtbench.structure.config import load_structure_file
from fowtbench.structure.fem import assemble, rigid_body_properties
from fowtbench.structure.tower import tower_frame

from conftest import CASES


@pytest.fixture(scope="module")
def tower_fe():
    ts = load_structure_file(CASES / "structures" / "nrel5mw_tower.toml", "tower")
    frame = tower_frame(ts.definition)
    return assemble(frame), frame


@pytest.fixture(scope="module")
def semi_fe():
    return load_structure_file(CASES / "structures" / "oc4semi.toml", "substructure").fe


def exudyn_clamped_frequencies(fem, n):
    """Eigenfrequencies [Hz] of Exudyn's FFRF body with its floating frame fixed (the
    first interface is the frame: fixing it clamps that interface)."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    add_ffrf_body(mbs, fem, np.zeros(3), np.eye(3), np.zeros(3), np.zeros(3), np.zeros(3))
    mbs.Assemble()
    f, _ = mbs.ComputeODE2Eigenvalues(constrainedCoordinates=list(range(7)), convert2Frequencies=True,
                                      ignoreAlgebraicEquations=True)
    return np.asarray(f)[:n]


@pytest.mark.slow
def test_tower_frequencies_match_full_fe_and_converge(tower_fe):
    """NREL 5-MW tower with its RNA as a rigid top body, clamped at the base, interfaces
    base and top (RBE2). Full FE (40 Euler-Bernoulli elements, 6-DOF nodes) against
    Exudyn's FFRF of the 3-DOF bridge: measured rel. errors 3e-7 (1st FA/SS) to 7e-5
    (7th mode) with 8 fixed-interface modes; the error falls as modes are added and
    the CB frequencies stay above the full model's (Rayleigh-Ritz)."""
    fe, frame = tower_fe
    base, top = fe.joint_node[min(frame.joints)], fe.joint_node[max(frame.joints)]
    f_full, _ = fe.eigen(7, fixed=True)
    assert 0.30 < f_full[0] < 0.34  # the published 1st fore-aft/side-side ~0.32 Hz
    pm = position_model(fe, [base, top], extra_spiders=mass_nodes(fe))
    errs = {}
    for n_modes in (2, 8):
        f = exudyn_clamped_frequencies(craig_bampton_fem(pm, n_modes, origin=fe.nodes[base]), 7)
        errs[n_modes] = f / f_full - 1
        assert np.all(errs[n_modes] > -1e-6), errs[n_modes]  # from above (to round-off)
    assert np.max(errs[8][:6]) < 1e-4 and np.max(errs[8]) < 5e-4, errs[8]
    assert np.max(np.abs(errs[8][:2])) < 1e-6  # first bending pair: exact to 1e-6
    assert np.all(errs[8][2:] <= errs[2][2:] + 1e-9) and np.max(errs[2]) > 10 * np.max(errs[8])


def test_ffrf_rigid_body_properties_are_the_fe_models(tower_fe, semi_fe):
    """Mass, centre of mass and inertia (about the frame origin) that Exudyn's FFRF object
    gets from the bridged model equal the FE model's (static condensation and the spider
    preserve rigid-body fields exactly)."""
    for fe, origin, ifaces in ((tower_fe[0], tower_fe[0].nodes[0], [0, tower_fe[0].n_nodes - 1]),
                               (semi_fe, semi_fe.tp_point, list(semi_fe.interface_nodes))):
        m, c, I = rigid_body_properties(fe.frame, origin)
        fem = craig_bampton_fem(position_model(fe, ifaces, extra_spiders=mass_nodes(fe)), 4, origin=origin)
        SC = exu.SystemContainer()
        it = add_ffrf_body(SC.AddSystem(), fem, np.zeros(3), np.eye(3), np.zeros(3), np.zeros(3), np.zeros(3))
        cms = it.cms
        assert cms.totalMass == pytest.approx(m, rel=1e-12)
        assert np.allclose(cms.chiU, c - np.asarray(origin), atol=1e-9 * np.abs(c).max() + 1e-12)
        # inertia about the frame origin: Exudyn's inertiaLocal is sum m (x~^T x~)
        assert np.allclose(cms.inertiaLocal, I, rtol=0, atol=1e-10 * np.abs(I).max())


@pytest.mark.slow
def test_semisubmersible_frequencies_match_full_fe(semi_fe):
    """OC4-DeepCwind frame (floating, TP interface), interface clamped: full FE vs
    Exudyn FFRF with 12 fixed-interface modes. Measured: max rel. error 8e-6 with
    spiders at the ballast-mass nodes; with their rotations condensed instead, modes 4-7
    are off by 6-21 %, which is why :func:`mass_nodes` keeps them."""
    fe = semi_fe
    fix = np.concatenate([fe.cdof_map[n] for n in fe.interface_nodes])
    free = np.setdiff1d(np.arange(fe.n_dof), fix)
    w2 = eigh(fe.K[np.ix_(free, free)], fe.M[np.ix_(free, free)], eigvals_only=True, subset_by_index=[0, 11])
    f_full = np.sqrt(w2) / (2 * np.pi)
    iface = list(fe.interface_nodes)
    f = exudyn_clamped_frequencies(craig_bampton_fem(position_model(fe, iface, extra_spiders=mass_nodes(fe)), 12,
                                                     origin=fe.tp_point), 12)
    assert np.max(np.abs(f / f_full - 1)) < 5e-5, f / f_full - 1
    f_condensed = exudyn_clamped_frequencies(craig_bampton_fem(position_model(fe, iface), 12, origin=fe.tp_point), 12)
    assert np.max(np.abs(f_condensed / f_full - 1)) > 0.05


def exudyn_spinning_reaction(ss, fe, tilt_deg, w, t_end=40.0, dt=0.05):
    """Exudyn: the FFRF substructure hanging from its TP, tilted by ``tilt_deg`` about x
    and spinning at ``w`` [rad/s] about the earth vertical through the TP (driven by a
    rigid body 1e4 times heavier, joined rigidly to the TP interface); no gravity, 5 %
    modal damping so the elastic start-up transient dies out. Returns the mean over the
    last 15 s of the TP reaction (the wrench the substructure exerts on the driver)
    in the substructure's body axes (steady there), and the initial orientation."""
    import exudyn.itemInterface as eii
    from exudyn.FEM import ObjectFFRFreducedOrderInterface

    from fowtbench.exudyn_model.flexible import interface_marker, modal_damping_matrix
    from fowtbench.exudyn_model.kinematics import ep_from_rotation, ep_rate_from_omega
    from fowtbench.frames import rot_x

    tp = fe.tp_point
    pm = position_model(fe, list(fe.interface_nodes), extra_spiders=mass_nodes(fe))
    fem = craig_bampton_fem(pm, 12, origin=tp)
    cms = ObjectFFRFreducedOrderInterface(fem)
    C = modal_damping_matrix(cms.massMatrixReduced, cms.stiffnessMatrixReduced, 0.05)
    R0 = rot_x(np.radians(tilt_deg))
    om = np.array([0.0, 0.0, w])
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    it = add_ffrf_body(mbs, fem, tp, R0, np.zeros(3), om, np.zeros(3), damping=C)
    p0 = ep_from_rotation(R0)
    nd = mbs.AddNode(eii.NodeRigidBodyEP(referenceCoordinates=list(tp) + list(p0),
                                         initialVelocities=[0.0] * 3 + list(ep_rate_from_omega(p0, om))))
    bd = mbs.AddObject(eii.ObjectRigidBody(mass=1e4 * cms.totalMass, inertia=[1e15, 1e15, 1e15, 0, 0, 0], nodeNumber=nd))
    j = mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=bd)),
                                                            interface_marker(mbs, it, pm, 0)], constrainedAxes=[1] * 6))
    mbs.Assemble()
    OV = exu.OutputVariableType
    rows = []

    def post(mbs, t):
        if t > t_end - 15.0:
            # dynamic solver: ForceLocal = force on the marker-0 body (the driver),
            # TorqueLocal = diag(1, -1, -1) x its torque, marker-0 axes (exudyn 1.13.6)
            F = np.asarray(mbs.GetObjectOutput(j, OV.ForceLocal))
            T = np.asarray(mbs.GetObjectOutput(j, OV.TorqueLocal)) * np.array([1.0, -1.0, -1.0])
            Rd = np.asarray(mbs.GetNodeOutput(nd, OV.RotationMatrix)).reshape(3, 3)
            Rs = np.asarray(mbs.GetNodeOutput(it.node, OV.RotationMatrix)).reshape(3, 3)
            rows.append(np.concatenate([Rs.T @ Rd @ F, Rs.T @ Rd @ T]))
        return True

    mbs.SetPostStepUserFunction(post)
    sset = exu.SimulationSettings()
    ti = sset.timeIntegration
    ti.endTime, ti.numberOfSteps, ti.adaptiveStep, ti.verboseMode = t_end, int(round(t_end / dt)), False, 0
    ti.generalizedAlpha.spectralRadius = 0.8
    sset.solution.file.write = False
    sset.solution.sensors.active = False
    sset.show.globalTimers = False
    exu.SolveDynamic(mbs, sset)
    return np.mean(rows, axis=0), R0


@pytest.mark.slow
@pytest.mark.parametrize("w", [0.1, 0.2])
def test_spinning_substructure_tp_reaction_v4_vs_pre_v4(w):
    """OC4 semi frame tilted 10 deg and spinning about the vertical through its TP: the
    TP reaction is the centripetal force of its offset centre of mass and the gyroscopic
    moment of its tilted inertia, steady in the body axes. Exudyn (exact FFRF multibody
    dynamics, the structure elastic) against the substructure issue's corrections with
    q = 0: the updated ("v4") one agrees (measured relative errors: w = 0.1 rad/s force
    3.2e-4, moment 1.5e-3; w = 0.2 rad/s 1.7e-3, 8.1e-3: the elastic deflection under the
    spin, which the correction with q = 0 leaves out, grows the difference as w^2; the
    tolerance scales the same way), the pre-v4 one gives no reaction at all."""
    from fowtbench.structure.reaction import TPMotion

    ss = load_structure_file(CASES / "structures" / "oc4semi.toml", "substructure")
    W_exu, R0 = exudyn_spinning_reaction(ss, ss.fe, 10.0, w)
    motion = TPMotion(R=R0, omega=np.array([0.0, 0.0, w]))
    body = lambda W: np.concatenate([R0.T @ W[:3], R0.T @ W[3:]])  # noqa: E731
    W_v4 = body(ss.reaction(motion, g=0.0, form="v4").wrench)
    W_old = body(ss.reaction(motion, g=0.0, form="pre_v4").wrench)
    nF, nM = np.linalg.norm(W_v4[:3]), np.linalg.norm(W_v4[3:])
    assert nF > 1e5 * (w / 0.1) ** 2 and nM > 1e6 * (w / 0.1) ** 2  # a real load, ~ w^2
    tol = 2e-3 * (w / 0.1) ** 2
    assert np.linalg.norm(W_exu[:3] - W_v4[:3]) < tol * nF, (W_exu, W_v4)
    assert np.linalg.norm(W_exu[3:] - W_v4[3:]) < 2.5 * tol * nM, (W_exu, W_v4)
    assert np.linalg.norm(W_exu[:3] - W_old[:3]) > 0.9 * nF
    assert np.linalg.norm(W_exu[3:] - W_old[3:]) > 0.9 * nM
