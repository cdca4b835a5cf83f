"""The IEC Kaimal full field (fowtbench.environment.turbulence): spectra, variances, coherence
with distance, and the TurbSim file round trip the wind module reads."""
import numpy as np
import pytest

from fowtbench.environment.turbulence import grid_points, iec_kaimal, kaimal_field, synthesise
from fowtbench.environment.wind import load_turbsim, read_bts, write_bts


def test_ntm_parameters_are_iec_61400_1():
    """sigma_1 = I_ref (0.75 V + 5.6) (eq. 11), the Table B.1 ratios, Lambda_1 = 42 m above 60 m."""
    m = iec_kaimal(10.0, 150.0, "B")
    assert m.sigma[0] == pytest.approx(0.14 * (7.5 + 5.6)) and m.sigma[1:] == pytest.approx((0.8 * m.sigma[0], 0.5 * m.sigma[0]))
    assert m.L == pytest.approx((8.1 * 42, 2.7 * 42, 0.66 * 42)) and iec_kaimal(10.0, 50.0).L[0] == pytest.approx(8.1 * 35)
    f = np.logspace(-5, 3, 20001)
    var = np.trapezoid(m.spectrum(f), f, axis=1)  # the Kaimal spectra integrate to sigma^2
    assert var == pytest.approx(np.square(m.sigma), rel=2e-3)
    with pytest.raises(ValueError, match="category"):
        iec_kaimal(10.0, 150.0, "D")


def test_variances_and_coherence_with_distance():
    """v, w: each point's variance is the discrete spectrum's sum exactly (independent phases);
    u: on average over seeds (the coherent combination makes it random per seed); the u
    correlation of neighbours exceeds that of points three spacings apart, as the coherence
    decays with distance, and v, w are uncorrelated between points."""
    m = iec_kaimal(10.0, 150.0, "B")
    y, z = grid_points(4, 4, 240.0, 240.0, 150.0)
    T, dt = 400.0, 0.5
    f = np.arange(1, int(T / dt) // 2) / T
    expect = m.spectrum(f).sum(axis=1) / T
    vu, near, far, vw = [], [], [], []
    for seed in range(12):
        g = synthesise(m, y, z, T, dt, seed)
        var = g.var(axis=0)
        assert var[..., 1:] == pytest.approx(np.broadcast_to(expect[1:], var[..., 1:].shape), rel=1e-9)
        vu.append(var[..., 0].mean())
        near.append(np.corrcoef(g[:, 1, 1, 0], g[:, 1, 2, 0])[0, 1])
        far.append(np.corrcoef(g[:, 0, 0, 0], g[:, 3, 3, 0])[0, 1])
        vw.append(np.corrcoef(g[:, 1, 1, 2], g[:, 1, 2, 2])[0, 1])
    assert np.mean(vu) == pytest.approx(expect[0], rel=0.1)
    C = m.coherence(f, 80.0)
    rho_near = (m.spectrum(f)[0] * C).sum() / m.spectrum(f)[0].sum()
    assert abs(np.mean(near) - rho_near) < 0.12 and np.mean(near) > np.mean(far) + 0.1
    assert abs(np.mean(vw)) < 0.1


def test_field_round_trips_through_a_turbsim_file(tmp_path):
    d = kaimal_field(10.0, 150.0, shear_exponent=0.12, ny=5, nz=5, diameter=240.0, duration=60.0, dt=0.5, seed=3)
    assert d.z[len(d.z) // 2] == pytest.approx(150.0) and d.periodic
    mean = d.grid[..., 0].mean(axis=(0, 2))
    assert mean[2] == pytest.approx(10.0, abs=0.6)  # hub: V_hub plus a finite record's mean fluctuation
    p = tmp_path / "w.bts"
    write_bts(p, d)
    back = read_bts(p)
    span = d.grid.max(axis=(0, 1, 2)) - d.grid.min(axis=(0, 1, 2))
    assert np.all(np.abs(back.grid - d.grid) <= span / 65535 * 0.51 + 1e-9)
    w = load_turbsim(p)
    v = w.velocity(10.0, np.array([[0.0, 0.0, 150.0]]))
    assert np.isfinite(v).all() and 3.0 < v[0, 0] < 17.0
