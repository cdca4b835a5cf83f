"""Full-field turbulent wind (the IEC Kaimal model) written as a TurbSim ``.bts`` file.

TurbSim's own default for the IEC turbines, built here because no maintained Python package
makes it: the normal turbulence model (NTM) of IEC 61400-1 (Ed. 3, 2005), the Kaimal spectra and
the exponential coherence of its Annex B, synthesised on a (y, z) grid by Veers' method (Veers
1988, SAND88-0152: per frequency, the cross-spectral matrix of the grid points, its Cholesky
factor times unit-modulus random phases, an inverse FFT). The field is periodic in time (it is
a finite Fourier series), written with TurbSim's periodic format id.

Conventions as :mod:`fowtbench.environment.wind`: wind frame (u along the mean wind, v to the
left, w up), heights from the still-water level, the grid centred on y = 0 with its hub height
``z_hub``; the mean wind follows the power law ``V(z) = V_hub (z / z_hub)^alpha``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .wind import BtsData

#: IEC 61400-1 Ed. 3, Table 1: reference turbulence intensity I_ref of the turbulence categories
I_REF = {"A": 0.16, "B": 0.14, "C": 0.12}


@dataclass(frozen=True)
class KaimalModel:
    """The IEC NTM with Kaimal spectra at hub height (IEC 61400-1 Ed. 3, 6.3.1.3 and Annex B).

    sigma: standard deviations (u, v, w) [m/s]; L: integral scale parameters L_k [m];
    Lc: the coherence scale parameter [m]; speed: hub-height mean wind V_hub [m/s]."""

    speed: float
    sigma: tuple[float, float, float]
    L: tuple[float, float, float]
    Lc: float

    def spectrum(self, f: np.ndarray) -> np.ndarray:
        """One-sided spectra S_k(f) [(m/s)^2/Hz], shape (3, len(f)) (IEC 61400-1 Ed. 3, eq. B.12):
        S_k(f) = 4 sigma_k^2 L_k / V_hub / (1 + 6 f L_k / V_hub)^(5/3)."""
        f = np.asarray(f, float)
        out = np.empty((3, f.size))
        for k in range(3):
            a = self.L[k] / self.speed
            out[k] = 4.0 * self.sigma[k] ** 2 * a / (1.0 + 6.0 * f * a) ** (5.0 / 3.0)
        return out

    def coherence(self, f: float, r: np.ndarray) -> np.ndarray:
        """Coherence of the u component between points a distance ``r`` [m] apart (IEC 61400-1
        Ed. 3, eq. B.13): exp(-12 sqrt((f r / V_hub)^2 + (0.12 r / L_c)^2)). The v and w
        components are incoherent between points, as TurbSim's IEC models take them."""
        return np.exp(-12.0 * np.sqrt((f * r / self.speed) ** 2 + (0.12 * r / self.Lc) ** 2))


def iec_kaimal(speed: float, z_hub: float, category: str = "B") -> KaimalModel:
    """The NTM of turbulence category ``category`` (A, B, C) at hub height: sigma_1 = I_ref
    (0.75 V_hub + 5.6 m/s) (IEC 61400-1 Ed. 3, eq. 11); sigma_2 = 0.8 sigma_1, sigma_3 = 0.5
    sigma_1, L_1 = 8.1 Lambda_1, L_2 = 2.7 Lambda_1, L_3 = 0.66 Lambda_1, L_c = 8.1 Lambda_1
    (Table B.1), with Lambda_1 = 0.7 z_hub below 60 m, else 42 m (eq. 5)."""
    if category not in I_REF:
        raise ValueError(f"turbulence category {category!r}: expected one of {', '.join(I_REF)}")
    if not (speed > 0 and z_hub > 0):
        raise ValueError(f"speed = {speed} and z_hub = {z_hub} must be positive")
    s1 = I_REF[category] * (0.75 * speed + 5.6)
    lam = 0.7 * z_hub if z_hub < 60.0 else 42.0
    return KaimalModel(speed, (s1, 0.8 * s1, 0.5 * s1), (8.1 * lam, 2.7 * lam, 0.66 * lam), 8.1 * lam)


def grid_points(ny: int, nz: int, width: float, height: float, z_hub: float) -> tuple[np.ndarray, np.ndarray]:
    """(y, z) of the grid, centred on (0, z_hub); TurbSim's GridWidth x GridHeight."""
    y = np.linspace(-0.5 * width, 0.5 * width, ny)
    z = z_hub + np.linspace(-0.5 * height, 0.5 * height, nz)
    if z[0] <= 0:
        raise ValueError(f"the grid reaches down to z = {z[0]:.2f} m: it must stay above the water")
    return y, z


def synthesise(model: KaimalModel, y: np.ndarray, z: np.ndarray, duration: float, dt: float,
               seed: int) -> np.ndarray:
    """Fluctuations (u', v', w') [m/s] on the grid, shape (nt, nz, ny, 3), by Veers' method:
    at each frequency f_k = k / T (k = 1 .. nt/2 - 1, T = nt dt) the points' Fourier
    coefficients are H(f_k) e^{i theta}, H H^T = S(f_k) Coh(f_k) (Cholesky), theta uniform
    random per point and frequency, scaled by sqrt(2 S(f_k) df). The expected variance of each
    point is sum_k S(f_k) df (exactly that for v and w, whose phases are independent)."""
    nt = int(round(duration / dt))
    if nt % 2:
        nt += 1
    if nt < 4:
        raise ValueError(f"duration {duration} s with dt {dt} s gives too few samples")
    df = 1.0 / (nt * dt)
    f = np.arange(1, nt // 2) * df
    S = model.spectrum(f)
    Y, Z = np.meshgrid(y, z)
    pts = np.column_stack([Z.ravel(), Y.ravel()])
    r = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2)
    npts = len(pts)
    rng = np.random.default_rng(seed)
    coef = np.zeros((3, nt // 2 + 1, npts), complex)
    for k, fk in enumerate(f):
        phases = np.exp(2j * np.pi * rng.random((3, npts)))
        C = model.coherence(fk, r)
        C[np.diag_indices(npts)] = 1.0
        H = np.linalg.cholesky(C + 1e-12 * np.eye(npts))  # the jitter keeps coincident-point C PD
        coef[0, k + 1] = math.sqrt(2.0 * S[0, k] * df) * (H @ phases[0])
        coef[1, k + 1] = math.sqrt(2.0 * S[1, k] * df) * phases[1]
        coef[2, k + 1] = math.sqrt(2.0 * S[2, k] * df) * phases[2]
    # numpy's irfft: x_n = (1/nt) sum_k c_k e^{2 pi i k n / nt} over the Hermitian extension, so
    # a cosine of amplitude A needs c_k = A nt / 2
    x = np.fft.irfft(coef * (nt / 2.0), n=nt, axis=1)  # (3, nt, npts)
    return np.moveaxis(x, 0, -1).reshape(nt, len(z), len(y), 3)


def kaimal_field(speed: float, z_hub: float, *, category: str = "B", shear_exponent: float = 0.2,
                 ny: int = 13, nz: int = 13, width: float | None = None, height: float | None = None,
                 diameter: float = 240.0, duration: float = 600.0, dt: float = 0.25, seed: int = 1) -> BtsData:
    """A TurbSim-like full field: the IEC NTM Kaimal fluctuations of :func:`synthesise` on the
    mean power-law profile. The grid defaults to 1.1 rotor diameters square (TurbSim's usual
    choice), ``ny`` x ``nz`` points; ``duration`` [s] at ``dt`` [s]."""
    width = 1.1 * diameter if width is None else width
    height = 1.1 * diameter if height is None else height
    model = iec_kaimal(speed, z_hub, category)
    y, z = grid_points(ny, nz, width, height, z_hub)
    g = synthesise(model, y, z, duration, dt, seed)
    g[..., 0] += speed * (z / z_hub)[None, :, None] ** shear_exponent
    desc = (f"fowtbench IEC 61400-1 NTM category {category}, Kaimal, V_hub {speed:g} m/s at {z_hub:g} m, "
            f"shear {shear_exponent:g}, seed {seed} (Veers 1988)")
    return BtsData(g, float(z[1] - z[0]) if nz > 1 else 0.0, float(y[1] - y[0]) if ny > 1 else 0.0, dt, speed,
                   z_hub, float(z[0]), periodic=True, description=desc)
