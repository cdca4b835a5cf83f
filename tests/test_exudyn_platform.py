"""The rigid platform of the Exudyn reference model: initial conditions, invariants of a
free tumbling body, added mass in the mass matrix (periods vs closed forms), gravity at
the centre of mass, the [exudyn] section."""
import numpy as np
import pytest
import scipy.linalg

from fowtbench.case import CaseError, parse_case
from fowtbench.exudyn_model import simulate
from fowtbench.frames import partial_angular_velocities, rot_zyx

D2R = np.pi / 180.0

#: a deliberately asymmetric body: off-diagonal inertia, centre of mass off the reference point
INERTIA = np.array([[3e7, 2e6, -1e6], [2e6, 5e7, 0.0], [-1e6, 0.0, 7e7]])
MASS = 1e6
CM = np.array([0.5, -0.3, 2.0])


def tumbling_case(dt=0.01, tmax=60.0, spectral_radius=0.9, **initial):
    init = {"roll": 10, "pitch": -20, "yaw": 150, "roll_rate": 3, "pitch_rate": -15, "yaw_rate": 20,
            "surge_rate": 0.3}
    init.update(initial)
    return parse_case({
        "platform": {"mass": MASS, "cm": CM.tolist(), "inertia": INERTIA.tolist(), "ref_height": 0.0},
        "initial": init, "environment": {"g": 0.0},
        "simulation": {"dt": dt, "tmax": tmax}, "exudyn": {"spectral_radius": spectral_radius}})


def energy_and_momentum(ts, mass=MASS, cm=CM, inertia=INERTIA):
    """Kinetic energy and angular momentum about the earth origin of a rigid body from
    its output channels (reference point motion, z-y-x angles, earth angular velocity)."""
    E, H = [], []
    for row in ts.data:
        R = rot_zyx(*(row[4:7] * D2R))
        w = row[10:13] * D2R
        rc = R @ cm
        vc = row[7:10] + np.cross(w, rc)
        Ie = R @ inertia @ R.T
        E.append(0.5 * mass * vc @ vc + 0.5 * w @ Ie @ w)
        H.append(mass * np.cross(row[1:4] + rc, vc) + Ie @ w)
    return np.array(E), np.array(H)


def test_initial_conditions_land_where_the_case_says():
    """Attitude, angular velocity (converted from the z-y-x Euler-angle rates with the
    exact partial angular velocities) and translation at t = 0 are Exudyn's node state;
    the Euler-angle rates over the first steps reproduce the case's rates."""
    init = {"surge": 1.5, "sway": -2.0, "heave": 0.7, "roll": 25, "pitch": -35, "yaw": 160,
            "roll_rate": 4, "pitch_rate": -6, "yaw_rate": 12, "surge_rate": 0.3, "sway_rate": -0.2, "heave_rate": 0.1}
    case = tumbling_case(dt=1e-4, tmax=2e-3, **init)
    ts = simulate(case, progress=False)
    row = ts.data[0]
    assert row[0] == 0.0
    assert np.allclose(row[1:4], [1.5, -2.0, 0.7], atol=1e-12)
    assert np.allclose(row[4:7], [25, -35, 160], atol=1e-10)
    assert np.allclose(row[7:10], [0.3, -0.2, 0.1], atol=1e-12)
    omega = partial_angular_velocities(25 * D2R, -35 * D2R, 160 * D2R, "exact") @ (np.array([4, -6, 12]) * D2R)
    assert np.allclose(row[10:13] * D2R, omega, rtol=0, atol=1e-12)
    # the angle rates by central difference over the first steps: O(dt^2) ~ 1e-8 deg/s
    rates = (ts.data[2, 4:7] - ts.data[0, 4:7]) / (ts.data[2, 0] - ts.data[0, 0])
    assert np.allclose(rates, [4, -6, 12], atol=2e-3), rates
    # a pure yaw rate on a rolled and pitched body is not a body-z spin: guard against
    # reading the rates as body-frame or earth-frame angular velocity
    assert not np.allclose(row[10:13], [4, -6, 12], atol=0.5)


@pytest.mark.slow
def test_free_tumbling_conserves_energy_and_angular_momentum():
    """Large-angle tumbling (yaw through > 1400 deg, roll/pitch to +-60/45 deg), no loads.
    Generalised-alpha (rho_inf = 0.9) is not exactly conservative: the drift is its
    O(dt^2) error. Measured over 60 s: dt = 0.01 s: dE 4.2e-7, dH 2.2e-6; dt = 0.005 s:
    1.1e-7, 5.5e-7 (ratio 4: second order). Tolerances 2.5x the measured drift."""
    drifts = []
    for dt in (0.01, 0.005):
        ts = simulate(tumbling_case(dt=dt), progress=False)
        assert ts["PtfmYaw"][-1] - ts["PtfmYaw"][0] > 1400  # unwrapped yaw, many turns
        assert np.max(np.abs(ts["PtfmRoll"])) > 55 and np.max(np.abs(ts["PtfmPitch"])) > 45
        E, H = energy_and_momentum(ts)
        drifts.append((np.max(np.abs(E / E[0] - 1)), np.max(np.linalg.norm(H - H[0], axis=1)) / np.linalg.norm(H[0])))
    (e1, h1), (e2, h2) = drifts
    assert e1 < 1e-6 and h1 < 5e-6
    assert e2 < 2.5e-7 and h2 < 1.4e-6
    assert 3.0 < e1 / e2 < 5.0 and 3.0 < h1 / h2 < 5.0  # second-order convergence of the drift
    # linear momentum of a free body: the reference point moves with the centre of mass
    ts = simulate(tumbling_case(dt=0.01, tmax=10.0), progress=False)
    xc = [row[1:4] + rot_zyx(*(row[4:7] * D2R)) @ CM for row in ts.data]
    vc = np.diff(np.array(xc), axis=0) / 0.01
    assert np.allclose(vc, vc[0], atol=1e-5)


def _floating_case(m, inertia_cm, cm, A, C, K_moor, initial, dt, tmax, rho=1025.0, g=9.80665):
    """A rigid floating body: gravity exactly at the CM, balanced by a constant buoyancy
    (displaced volume m / rho at the reference point), linear hydrostatics C, added mass A
    (about the reference point), linear mooring K."""
    return parse_case({
        "platform": {"mass": m, "cm": list(cm), "inertia": np.asarray(inertia_cm).tolist(), "ref_height": 0.0},
        "environment": {"rho": rho, "g": g},
        "linear_hydro": {"displaced_volume": m / rho, "stiffness": np.asarray(C).tolist(),
                         "added_mass": np.asarray(A).tolist()},
        "mooring": {"type": "linear", "stiffness": np.asarray(K_moor).tolist()},
        "initial": initial, "simulation": {"dt": dt, "tmax": tmax}})


def _period(t, x):
    """Mean period from the upward and downward zero crossings (linear interpolation)."""
    s = np.sign(x)
    i = np.where(s[:-1] * s[1:] < 0)[0]
    tc = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    return 2.0 * np.mean(np.diff(tc)), len(tc)


def test_heave_period_of_added_mass_dominated_body():
    """Heave with A33 = 100 m: T = 2 pi sqrt((m + A33) / C33). A lagged or missing added
    mass would give a period 10x shorter (or an unstable run); generalised-alpha's
    period error at 200 steps per period is ~ (2 pi / 200)^2 / 12 = 8e-5."""
    m, A33, C33 = 1e5, 1e7, 1e6
    T_exact = 2 * np.pi * np.sqrt((m + A33) / C33)
    A = np.zeros((6, 6)); A[2, 2] = A33
    C = np.zeros((6, 6)); C[2, 2] = C33
    case = _floating_case(m, np.diag([1e6, 1e6, 1e6]), [0, 0, 0], A, C, np.zeros((6, 6)),
                          {"heave": 0.5}, dt=T_exact / 200, tmax=5 * T_exact)
    ts = simulate(case, progress=False)
    T, n = _period(ts.time, ts["PtfmHeave"])
    assert n >= 9
    assert abs(T / T_exact - 1) < 5e-4, (T, T_exact)
    assert np.max(np.abs(ts["PtfmHeave"])) == pytest.approx(0.5, rel=1e-3)  # undamped


@pytest.mark.slow
def test_surge_pitch_periods_with_coupled_added_mass_and_cm_offset():
    """Surge-pitch of a body whose added mass dominates (A11 = 50 m, A55 = 50 Iyy) with a
    coupling A15 and the centre of mass below the reference point. Closed form: the
    generalised eigenvalues of K v = w^2 M v with
    M = [[m + A11, m zc + A15], [m zc + A15, Iyy + m zc^2 + A55]] and
    K = [[K11, 0], [0, C55 - m g zc]] (gravity at the CM). Each mode is started on its
    eigenvector, so it oscillates alone; pitch amplitude 0.2 deg keeps the geometric
    nonlinearity below 1e-5 of the period."""
    m, Iyy, zc, g = 1e5, 1e7, -5.0, 9.80665
    A11, A55, A15 = 5e6, 5e8, 2e7
    K11, C55 = 1e5, 2e8
    A = np.zeros((6, 6)); A[0, 0], A[4, 4], A[0, 4], A[4, 0] = A11, A55, A15, A15
    A[1, 1], A[3, 3], A[2, 2], A[5, 5] = A11, A55, A11, A55  # other DOFs stay at rest anyway
    C = np.zeros((6, 6)); C[4, 4] = C55; C[3, 3] = C55; C[2, 2] = 1e6
    Km = np.zeros((6, 6)); Km[0, 0] = K11; Km[1, 1] = K11; Km[5, 5] = 1e7
    M2 = np.array([[m + A11, m * zc + A15], [m * zc + A15, Iyy + m * zc ** 2 + A55]])
    K2 = np.diag([K11, C55 - m * g * zc])
    w2, V = scipy.linalg.eigh(K2, M2)
    periods = 2 * np.pi / np.sqrt(w2)
    assert periods[1] < 0.5 * periods[0]  # distinct modes
    for k in range(2):
        v = V[:, k] / V[1, k] * (0.2 * D2R)  # pitch amplitude 0.2 deg
        T_exact = periods[k]
        case = _floating_case(m, np.diag([1e7, Iyy, 1e7]), [0, 0, zc], A, C, Km,
                              {"surge": float(v[0]), "pitch": float(v[1] / D2R)},
                              dt=T_exact / 200, tmax=4 * T_exact)
        ts = simulate(case, progress=False)
        for ch in ("PtfmSurge", "PtfmPitch"):
            T, n = _period(ts.time, ts[ch])
            assert n >= 7
            assert abs(T / T_exact - 1) < 5e-4, (k, ch, T, T_exact)
        # the mode shape is kept: surge / pitch ratio stays the eigenvector's
        ratio = ts["PtfmSurge"] / np.where(np.abs(ts["PtfmPitch"]) > 0.05, ts["PtfmPitch"] * D2R, np.nan)
        assert np.nanmax(np.abs(ratio / (v[0] / v[1]) - 1)) < 2e-3


def test_exudyn_section_validation():
    base = {"platform": {"mass": 1.0, "cm": [0, 0, 0], "inertia": np.eye(3).tolist()}}
    with pytest.raises(CaseError, match=r"\[exudyn.spectral_radius\].*<= 1"):
        parse_case({**base, "exudyn": {"spectral_radius": 1.5}})
    with pytest.raises(CaseError, match=r"\[exudyn.dt\].*positive"):
        parse_case({**base, "exudyn": {"dt": -0.1}})
    with pytest.raises(CaseError, match=r"\[exudyn.solver\].*unknown key"):
        parse_case({**base, "exudyn": {"solver": "rk4"}})
    s = parse_case({**base, "exudyn": {"spectral_radius": 0.8, "dt": 0.005}}).section("exudyn")
    assert s.spectral_radius == 0.8 and s.dt == 0.005


class _SpyModule:
    """A linear heave spring as a load module that records every call: evaluations
    (t, heave) and state updates (t, heave). Its state counts the updates."""

    name = "spy"

    def __init__(self, k):
        self.k = k
        self.evals, self.updates = [], []

    def init(self, motion):
        return 0

    def calc_output(self, state, motion):
        from fowtbench.modules import Loads

        self.evals.append((motion.t, motion.position[2], state))
        return Loads(np.array([0.0, 0.0, -self.k * motion.position[2], 0, 0, 0]))

    def update_states(self, state, motion):
        self.updates.append((motion.t, motion.position[2]))
        return state + 1

    def channel_units(self):
        return {}


def test_loads_at_the_newton_iterate_and_states_once_per_step():
    """Each accepted state is one at which the loads were evaluated in that step (the
    loads are implicit, not lagged), the module states advance exactly once per accepted
    step with the accepted motion, and every evaluation inside a step sees the states of
    the previous accepted step. The step is large (omega dt = 1.5) so that a lagged load
    would be visibly off the accepted state."""
    spy = _SpyModule(k=4e6)
    m = 1e6
    w = np.sqrt(spy.k / m)
    dt = 1.5 / w
    case = parse_case({"platform": {"mass": m, "cm": [0, 0, 0], "inertia": np.diag([1e6] * 3).tolist()},
                       "environment": {"g": 0.0}, "initial": {"heave": 1.0},
                       "simulation": {"dt": dt, "tmax": 40 * dt}})
    ts = simulate(case, progress=False, modules=[spy])
    steps = ts.time[1:]
    assert [u[0] for u in spy.updates] == pytest.approx(list(steps))  # once per step, in order
    assert np.allclose([u[1] for u in spy.updates], ts["PtfmHeave"][1:], atol=1e-12)
    ev = np.array(spy.evals)
    for n, (t, z) in enumerate(zip(steps, ts["PtfmHeave"][1:])):
        at_t = ev[np.isclose(ev[:, 0], t, rtol=0, atol=1e-9 * dt)]
        assert len(at_t) >= 1
        assert np.all(at_t[:, 2] == n)  # states of the previous accepted step
        assert np.min(np.abs(at_t[:, 1] - z)) < 1e-9  # loads evaluated at the accepted state
    assert np.max(np.abs(ts["PtfmHeave"])) <= 1.0 + 1e-9  # generalised-alpha: stable, dissipative
