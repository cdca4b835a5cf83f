"""Second-order mean drift and Newman's slow drift per heading (Wang & Jonkman 2025, slide 15)."""
import numpy as np
import pytest
import xarray as xr

from fowtbench.environment.waves import irregular_wave, jonswap, regular_wave
from fowtbench.hydro.analytic import THREE_COLUMNS, column_mean_drift
from fowtbench.hydro.excitation import (HeadingCoverageError, heading_grid, interp_heading_frequency,
                                        mean_drift_table, newman_table)
from fowtbench.hydro.wamit import read_mean_drift

RHO, G = 1025.0, 9.80665


@pytest.fixture(scope="module")
def qtf_diag(volturnus):
    return read_mean_drift(volturnus / "HydroData/IEA-15-240-RWT-UMaineSemi.12d", RHO, G)


def test_newman_reduces_to_the_mean_drift_for_one_component(qtf_diag):
    """A single regular wave: |A sqrt(X+) e^{iwt}|^2 - |A sqrt(-X-) e^{iwt}|^2 = |A|^2 X_d at
    every instant, for the positive and the negative entries of the real VolturnUS-S
    diagonal QTF (sway, roll, yaw are negative at this frequency)."""
    w0 = float(qtf_diag["omega"][20])
    wave = regular_wave(3.0, 2 * np.pi / w0, 0.0, 0.7, tmax=2 * np.pi / w0 * 40, dt=0.1)
    Xd = interp_heading_frequency(qtf_diag, wave.omega, np.zeros((1, 1)), what="mean-drift")[0, 0]
    assert np.any(Xd < 0) and np.any(Xd > 0)
    h = np.array([0.0])
    mean = mean_drift_table(wave, qtf_diag, h)
    slow = newman_table(wave, qtf_diag, h)
    expected = 1.5**2 * Xd
    np.testing.assert_allclose(mean(0.0, 0.0), expected, rtol=1e-12)
    for t in (0.0, 1.3, 47.9, 300.0):
        np.testing.assert_allclose(slow(t, 0.0), expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


def test_newman_mean_over_the_repeat_period_is_the_mean_drift(qtf_diag):
    """Long-crested irregular sea: the cross terms of Newman's product average to zero over
    the repeat period, leaving sum |A_n|^2 X_d(omega_n) (the mean drift) exactly; the slow
    drift varies at difference frequencies (its spread is a sizeable part of the mean)."""
    sea = irregular_wave(lambda w: jonswap(w, 6.0, 10.0), 0.0, seed=4, omega_min=0.25, omega_max=2.4,
                         tmax=1200.0, dt=0.5)
    h = np.array([0.0])
    mean = mean_drift_table(sea, qtf_diag, h).values[0, 0, 0, 0]
    series = newman_table(sea, qtf_diag, h).values[:, 0, 0, 0]
    np.testing.assert_allclose(series.mean(axis=0), mean, rtol=1e-9, atol=1e-9 * np.abs(mean).max())
    assert series[:, 0].std() > 0.3 * abs(mean[0])


def test_drift_per_heading_matches_the_direct_sum_and_interpolates():
    """Heading-dependent (analytic) drift: at grid headings the table is the direct sum
    F_d(gamma_l) = sum |A_n|^2 X_d(omega_n, beta_n - gamma_l); in between it interpolates
    linearly, periodic through +-180 deg."""
    Xd = column_mean_drift(np.linspace(0.05, 2.1, 60), np.arange(-180.0, 180.01, 5.0), THREE_COLUMNS)
    sea = irregular_wave(lambda w: jonswap(w, 5.0, 9.0), np.radians(35.0), seed=2, omega_max=2.0, tmax=400.0,
                         dt=0.5, spreading=3.0, n_dir=5)
    hd = heading_grid(24)
    tab = mean_drift_table(sea, Xd, hd)
    for l in (0, 5, 13, 24):
        Xn = interp_heading_frequency(Xd, sea.omega, (sea.direction - hd[l])[:, None], what="mean-drift")[:, 0]
        np.testing.assert_allclose(tab(0.0, hd[l]), np.abs(sea.amplitude) ** 2 @ Xn, rtol=1e-12, atol=1e-6)
    mid = 0.5 * (hd[3] + hd[4])
    np.testing.assert_allclose(tab(0.0, mid), 0.5 * (tab(0.0, hd[3]) + tab(0.0, hd[4])), rtol=1e-12)
    np.testing.assert_allclose(tab(0.0, np.pi - 1e-12), tab(0.0, -np.pi + 1e-12), rtol=1e-9)
    # the surge drift points along the waves relative to the hull: largest when gamma = beta
    fx = np.array([tab(0.0, g)[0] for g in hd])
    assert abs(hd[np.argmax(fx)] - np.radians(35.0)) <= np.radians(15.0) + 1e-9


def test_drift_data_with_one_heading_cannot_serve_other_headings(qtf_diag):
    sea = irregular_wave(lambda w: jonswap(w, 5.0, 9.0), np.radians(30.0), seed=2, omega_min=0.3, omega_max=2.0,
                         tmax=200.0, dt=0.5)
    with pytest.raises(HeadingCoverageError, match=r"IEA-15-240-RWT-UMaineSemi\.12d.*0\.\.0 deg"):
        mean_drift_table(sea, qtf_diag, np.array([0.0]))
    sea0 = irregular_wave(lambda w: jonswap(w, 5.0, 9.0), 0.0, seed=2, omega_min=0.3, omega_max=2.0, tmax=200.0, dt=0.5)
    with pytest.raises(HeadingCoverageError):
        newman_table(sea0, qtf_diag, heading_grid(12))
    assert isinstance(qtf_diag, xr.DataArray)
