"""Linear (Airy) waves: regular and irregular sea states, kinematics, the wave grid.

Conventions (:mod:`fowtbench.frames`): wave heading beta = direction of propagation, from +x toward +y;
z up, still-water level z = 0, finite depth h. A sea state is a sum of components
``eta(x, y, t) = Re{ sum_n A_n exp(i (omega_n t - k_n (x cos beta_n + y sin beta_n))) }``
with complex amplitudes A_n (magnitude and phase at the origin, t = 0): WAMIT's and the
paper's e^{+i omega t} convention (Wang & Jonkman, DeepWind 2025, slide 14), so a WAMIT
transfer function X gives the force Re{sum A_n X_n e^{i omega_n t}} directly.

As OpenFAST's SeaState does, the component frequencies are multiples of
``domega = 2 pi / WaveTMax``: every series is periodic with period WaveTMax and the sum
over components at the times ``m WaveDT`` is exactly an inverse FFT. Irregular seas use
random phases from a seeded generator (reproducible) and deterministic amplitudes
``|A_n| = sqrt(2 S(omega_n) domega)``; directional spreading splits each frequency
over ``WaveNDir`` directions weighted by a discretised cos^2s function.

Kinematics are evaluated up to the still-water level (no stretching); above z = 0 they
are zero. Units: m, s, rad (degrees only in the case file).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..case import _MISSING as _REQ
from ..case import Environment, Table


# -----------------------------------------------------------------------------
# dispersion and spectra
# -----------------------------------------------------------------------------
def wave_number(omega, depth: float, g: float = 9.80665) -> np.ndarray:
    """Wave number k [rad/m] solving omega^2 = g k tanh(k h) (Newton, vectorised)."""
    w = np.atleast_1d(np.asarray(omega, float))
    k = np.where(w > 0, w * w / g, 0.0)  # deep-water start
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        # shallow start where deep water would be poor: omega/sqrt(g h)
        k = np.maximum(k, w / np.sqrt(g * depth))
        for _ in range(50):
            th = np.tanh(k * depth)
            f = g * k * th - w * w
            df = g * th + g * k * depth * (1.0 - th * th)
            dk = np.where(w > 0, f / df, 0.0)
            k = k - dk
            if np.all(np.abs(dk) <= 1e-14 * np.maximum(k, 1e-300)):
                break
    return np.where(w > 0, k, 0.0) if np.ndim(omega) else float(np.where(w > 0, k, 0.0)[0])


def jonswap(omega, hs: float, tp: float, gamma: float | None = None) -> np.ndarray:
    """JONSWAP one-sided spectrum S(omega) [m^2 s/rad] as IEC 61400-3 (and OpenFAST) define
    it: S = (5/16) Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4) (1 - 0.287 ln gamma)
    gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)), sigma = 0.07 (w <= wp) / 0.09.
    ``gamma=None``: the IEC default from Tp/sqrt(Hs); gamma = 1 is Pierson-Moskowitz."""
    w = np.asarray(omega, float)
    if gamma is None:
        gamma = default_peak_shape(hs, tp)
    wp = 2.0 * np.pi / tp
    out = np.zeros_like(w)
    pos = w > 0
    wn = w[pos]
    sigma = np.where(wn <= wp, 0.07, 0.09)
    out[pos] = (5.0 / 16.0 * hs**2 * wp**4 * wn**-5 * np.exp(-1.25 * (wp / wn) ** 4)
                * (1.0 - 0.287 * np.log(gamma)) * gamma ** np.exp(-0.5 * ((wn - wp) / (sigma * wp)) ** 2))
    return out


def pierson_moskowitz(omega, hs: float, tp: float) -> np.ndarray:
    """Pierson-Moskowitz spectrum (JONSWAP with gamma = 1) [m^2 s/rad]."""
    return jonswap(omega, hs, tp, 1.0)


def default_peak_shape(hs: float, tp: float) -> float:
    """IEC 61400-3 Annex B peak-shape parameter from Tp / sqrt(Hs) (OpenFAST's WavePkShp DEFAULT)."""
    r = tp / math.sqrt(hs)
    if r <= 3.6:
        return 5.0
    if r >= 5.0:
        return 1.0
    return math.exp(5.75 - 1.15 * r)


def cos2s_weights(directions, mean: float, s: float) -> np.ndarray:
    """Discrete weights (summing to 1) of the cos^2s spreading function
    D(theta) = Gamma(1+s) / (sqrt(pi) Gamma(1/2+s)) cos^{2s}(theta - mean), |theta - mean| <= pi/2,
    at equally spaced ``directions`` [rad] (OpenFAST SeaState's WaveDirMod = 1)."""
    d = np.asarray(directions, float) - mean
    d = (d + np.pi) % (2 * np.pi) - np.pi
    D = np.where(np.abs(d) <= np.pi / 2, np.cos(d) ** (2 * s), 0.0)
    if D.sum() <= 0:
        raise ValueError("spreading directions carry no energy")
    return D / D.sum()


# -----------------------------------------------------------------------------
# the sea state
# -----------------------------------------------------------------------------
@dataclass(frozen=True)
class WaveGrid:
    """OpenFAST 4's wave grid: points (x_j, y_k) at which excitation is precomputed [m]."""

    x: np.ndarray
    y: np.ndarray

    @staticmethod
    def single() -> "WaveGrid":
        return WaveGrid(np.zeros(1), np.zeros(1))

    @property
    def shape(self) -> tuple[int, int]:
        return len(self.x), len(self.y)


@dataclass(frozen=True)
class WaveField:
    """A linear sea state: components on the frequency grid ``index * domega``.

    index: (N,) integer frequency indices (omega_n = index_n * domega); amplitude: (N,)
    complex A_n [m]; direction: (N,) beta_n [rad]. Several components may share a
    frequency (directional spreading). ``tmax``: repeat period WaveTMax [s]; ``dt``: the
    WaveDT of precomputed series [s]; depth [m]; g [m/s^2].
    """

    index: np.ndarray
    amplitude: np.ndarray
    direction: np.ndarray
    tmax: float
    dt: float
    depth: float
    g: float = 9.80665
    grid: WaveGrid = field(default_factory=WaveGrid.single)

    @property
    def domega(self) -> float:
        return 2.0 * np.pi / self.tmax

    @cached_property
    def omega(self) -> np.ndarray:
        return self.index * self.domega

    @cached_property
    def k(self) -> np.ndarray:
        return wave_number(self.omega, self.depth, self.g) if len(self.omega) else np.zeros(0)

    @property
    def nt(self) -> int:
        """Number of samples of a precomputed series over one repeat period."""
        return int(round(self.tmax / self.dt))

    @property
    def times(self) -> np.ndarray:
        return np.arange(self.nt) * self.dt

    def amplitudes_at(self, x, y) -> np.ndarray:
        """Component amplitudes referred to the point(s) (x, y): A_n exp(-i k_n (x cos b + y sin b)).
        Broadcasts: returns shape np.broadcast(x, y).shape + (N,)."""
        x = np.asarray(x, float)[..., None]
        y = np.asarray(y, float)[..., None]
        ph = self.k * (x * np.cos(self.direction) + y * np.sin(self.direction))
        return self.amplitude * np.exp(-1j * ph)

    def elevation(self, t, x=0.0, y=0.0) -> np.ndarray:
        """Wave elevation eta [m] at time(s) t and one point (x, y) (direct sum over components)."""
        a = self.amplitudes_at(float(x), float(y))
        wt = np.multiply.outer(np.asarray(t, float), self.omega)
        return np.cos(wt) @ a.real - np.sin(wt) @ a.imag  # Re{e^{i w t} a}, in real arithmetic

    @cached_property
    def _kin_consts(self):
        """Per-component constants of the kinematics: k cos b, k sin b, Re A, Im A, cos b, sin b."""
        cb, sb = np.cos(self.direction), np.sin(self.direction)
        return self.k * cb, self.k * sb, self.amplitude.real.copy(), self.amplitude.imag.copy(), cb, sb

    def kinematics(self, t: float, points: np.ndarray, acceleration: bool = True):
        """Water particle velocity and acceleration [m/s, m/s^2], shape (M, 3), at earth
        points (M, 3) and time t (Airy theory, finite depth; zero above z = 0). With
        ``acceleration=False`` only the velocity is computed (returned with None)."""
        p = np.atleast_2d(np.asarray(points, float))
        if len(self.omega) == 0:
            z = np.zeros_like(p)
            return z, (z.copy() if acceleration else None)
        zc = np.minimum(p[:, 2:3], 0.0)
        k, h, w = self.k, self.depth, self.omega
        kx, ky, Ar, Ai, cb, sb = self._kin_consts
        # cosh(k(z+h))/sinh(kh) and sinh(k(z+h))/sinh(kh) without overflow in deep water
        e2 = np.exp(-2.0 * k * h)
        ez = np.exp(k * zc)
        ezz = np.exp(-k * (zc + 2.0 * h))
        fc = (ez + ezz) / (1.0 - e2)
        fs = (ez - ezz) / (1.0 - e2)
        # phase at the points: A e^{i(w t - k.x)}, in real arithmetic (trig is cheaper than
        # complex exp, and complex matrix products are slow in BLAS)
        th = w * t - (p[:, 0:1] * kx + p[:, 1:2] * ky)
        c, s = np.cos(th), np.sin(th)
        ar = (Ar * c - Ai * s) * w  # Re{w a}
        ai = (Ar * s + Ai * c) * w  # Im{w a}
        ur = ar * fc
        vel = np.stack([ur @ cb, ur @ sb, -(ai * fs).sum(axis=1)], axis=1)
        acc = None
        if acceleration:
            aur = -(ai * fc) * w
            acc = np.stack([aur @ cb, aur @ sb, -(ar * fs * w).sum(axis=1)], axis=1)
        dry = p[:, 2] > 0.0
        vel[dry] = 0.0
        if acc is not None:
            acc[dry] = 0.0
        return vel, acc


def still_water(tmax: float = 3600.0, dt: float = 0.25, depth: float = 200.0, g: float = 9.80665,
                grid: WaveGrid | None = None) -> WaveField:
    e = np.zeros(0)
    return WaveField(e.astype(int), e.astype(complex), e, tmax, dt, depth, g, grid or WaveGrid.single())


def regular_wave(height: float, period: float, direction: float = 0.0, phase: float = 0.0, *, tmax: float = 3600.0,
                 dt: float = 0.25, depth: float = 200.0, g: float = 9.80665, grid: WaveGrid | None = None) -> WaveField:
    """Regular Airy wave of height H = 2|A| [m], period [s] (rounded, as SeaState does, to the
    nearest multiple of domega = 2 pi / tmax), direction [rad], phase [rad] at the origin."""
    dw = 2 * np.pi / tmax
    n = max(1, int(round(2 * np.pi / period / dw)))
    _check_nyquist(n * dw, dt)
    return WaveField(np.array([n]), np.array([0.5 * height * np.exp(1j * phase)]), np.array([float(direction)]),
                     tmax, dt, depth, g, grid or WaveGrid.single())


def irregular_wave(spectrum, direction: float = 0.0, *, seed: int = 0, omega_min: float = 0.0, omega_max: float = 3.0,
                   tmax: float = 3600.0, dt: float = 0.25, depth: float = 200.0, g: float = 9.80665,
                   spreading: float | None = None, n_dir: int = 1, dir_range: float = np.pi,
                   grid: WaveGrid | None = None, rng: str = "numpy", nd_amp: bool = False) -> WaveField:
    """Irregular long- or short-crested sea from a one-sided spectrum ``spectrum(omega)``
    [m^2 s/rad]: components at multiples of domega within [omega_min, omega_max] [rad/s],
    |A| = sqrt(2 S domega w_d), phases uniform from ``np.random.default_rng(seed)``.
    ``spreading``: cos^2s exponent s (None: long-crested); ``n_dir`` directions equally
    spaced over ``dir_range`` [rad] centred on ``direction``. ``rng = "seastate"``: the
    amplitudes and phases OpenFAST's SeaState draws from ``seed`` with RANLUX (long-crested
    seas only; ``nd_amp``: its normally distributed amplitudes, WaveNDAmp;
    :func:`fowtbench.openfast.seastate.seastate_draws`)."""
    dw = 2 * np.pi / tmax
    n0 = max(1, int(math.ceil(omega_min / dw - 1e-9)))
    n1 = int(math.floor(omega_max / dw + 1e-9))
    _check_nyquist(n1 * dw, dt)
    idx = np.arange(n0, n1 + 1)
    S = np.asarray(spectrum(idx * dw), float)
    if spreading is None or n_dir == 1:
        dirs, wts = np.array([float(direction)]), np.array([1.0])
    else:
        if n_dir % 2 == 0:
            raise ValueError("WaveNDir must be odd so that the mean direction is one of the directions")
        dirs = direction + np.linspace(-0.5, 0.5, n_dir) * dir_range
        wts = cos2s_weights(dirs, direction, spreading)
    if rng == "seastate":
        from ..openfast.seastate import seastate_draws

        if len(dirs) != 1:
            raise ValueError("SeaState's random draws are reproduced for long-crested seas only (WaveDirMod = 0)")
        fac, ph = seastate_draws(seed, int(idx[-1]), nd_amp)
        amp = (np.sqrt(2.0 * S * dw) * fac[idx - 1] * np.exp(1j * ph[idx - 1]))[:, None]
    else:
        phase = np.random.default_rng(seed).uniform(0.0, 2 * np.pi, size=(len(idx), len(dirs)))
        amp = np.sqrt(2.0 * S[:, None] * dw * wts[None, :]) * np.exp(1j * phase)
    keep = np.abs(amp) > 0
    ii = np.broadcast_to(idx[:, None], amp.shape)[keep]
    dd = np.broadcast_to(dirs[None, :], amp.shape)[keep]
    return WaveField(ii, amp[keep], dd, tmax, dt, depth, g, grid or WaveGrid.single())


def _check_nyquist(omega_max: float, dt: float) -> None:
    if omega_max >= np.pi / dt:
        raise ValueError(f"highest wave frequency {omega_max:.4g} rad/s is not below the Nyquist frequency "
                         f"pi/WaveDT = {np.pi / dt:.4g} rad/s; reduce WvHiCOff or WaveDT")


# -----------------------------------------------------------------------------
# [waves] section
# -----------------------------------------------------------------------------
@dataclass(frozen=True)
class WavesSection:
    """Parsed ``[waves]``; :meth:`field` builds the (cached) :class:`WaveField`."""

    kind: int
    hs: float
    tp: float
    gamma: float | None
    direction: float
    phase: float
    seed: int
    omega_min: float
    omega_max: float
    tmax: float
    dt: float
    spreading: float | None
    n_dir: int
    dir_range: float
    grid: WaveGrid
    depth: float
    g: float
    rng: str = "numpy"
    nd_amp: bool = False

    @cached_property
    def wave_field(self) -> WaveField:
        common = dict(tmax=self.tmax, dt=self.dt, depth=self.depth, g=self.g, grid=self.grid)
        if self.kind == 0:
            return still_water(**common)
        if self.kind == 1:
            return regular_wave(self.hs, self.tp, self.direction, self.phase, **common)
        spec = lambda w: jonswap(w, self.hs, self.tp, self.gamma)  # noqa: E731
        return irregular_wave(spec, self.direction, seed=self.seed, omega_min=self.omega_min, omega_max=self.omega_max,
                              spreading=self.spreading, n_dir=self.n_dir, dir_range=self.dir_range, rng=self.rng,
                              nd_amp=self.nd_amp, **common)

    def field(self) -> WaveField:
        return self.wave_field


def parse_waves(t: Table, env: Environment) -> WavesSection:
    """``[waves]`` with SeaState's input names: WaveMod (0 still water, 1 regular, 2
    JONSWAP/Pierson-Moskowitz), WaveHs [m] (regular: height), WaveTp [s], WavePkShp
    (gamma; 1 = PM; omitted = IEC default), WaveDir [deg], WavePhase [deg, regular only],
    WaveSeed, WaveRNG ("numpy", default, or "seastate": SeaState's RANLUX draws, long-crested),
    WaveNDAmp (with "seastate": normally distributed amplitudes), WvLowCOff / WvHiCOff [rad/s], WaveTMax [s], WaveDT [s], WaveDirMod (0 none,
    1 cos^2s), WaveDirSpread (s), WaveNDir (odd), WaveDirRange [deg], and the wave grid
    NX, NY (points from the centre line, grid of 2N-1 points) with X_HalfWidth,
    Y_HalfWidth [m]. Depth and g come from ``[environment]``."""
    kind = t.int("WaveMod", 0, minimum=0)
    if kind not in (0, 1, 2):
        raise t.error("WaveMod", f"must be 0 (still water), 1 (regular) or 2 (JONSWAP/PM); got {kind}")
    need = kind > 0
    # the largest measured sea states have Hs ~ 20 m: beyond 40 m the value is a typo
    hs = (t.float("WaveHs", _REQ, positive=True, maximum=40.0) if need
          else t.float("WaveHs", 0.0, nonnegative=True, maximum=40.0))
    tp = t.float("WaveTp", _REQ, positive=True) if need else t.float("WaveTp", 10.0, positive=True)
    gamma = t.float("WavePkShp", None, minimum=1.0, maximum=7.0)
    direction = math.radians(t.float("WaveDir", 0.0, minimum=-180.0, maximum=180.0))
    phase = math.radians(t.float("WavePhase", 0.0))
    seed = t.int("WaveSeed", 0)
    rng = t.str("WaveRNG", "numpy", choices=("numpy", "seastate"))
    nd_amp = t.bool("WaveNDAmp", False)
    wlo = t.float("WvLowCOff", 0.0, nonnegative=True)
    whi = t.float("WvHiCOff", 3.0, positive=True)
    if whi <= wlo:
        raise t.error("WvHiCOff", f"must exceed WvLowCOff ({wlo}); got {whi}")
    tmax = t.float("WaveTMax", 3600.0, positive=True)
    dt = t.float("WaveDT", 0.25, positive=True)
    nt = tmax / dt
    if abs(nt - round(nt)) > 1e-6 * nt:
        raise t.error("WaveDT", f"WaveTMax / WaveDT = {nt:g} must be an integer")
    if need and whi >= math.pi / dt:
        raise t.error("WvHiCOff", f"{whi} rad/s is not below the Nyquist frequency pi/WaveDT = {math.pi / dt:.4g} rad/s")
    dirmod = t.int("WaveDirMod", 0, minimum=0)
    if dirmod not in (0, 1):
        raise t.error("WaveDirMod", f"must be 0 (long-crested) or 1 (cos^2s spreading); got {dirmod}")
    s = t.float("WaveDirSpread", 1.0, positive=True)
    ndir = t.int("WaveNDir", 1, minimum=1)
    if rng == "seastate" and dirmod == 1:
        raise t.error("WaveRNG", '"seastate" reproduces SeaState\'s draws for long-crested seas only (WaveDirMod = 0)')
    if dirmod == 1 and ndir % 2 == 0:
        raise t.error("WaveNDir", f"must be odd (the mean direction is one of the directions); got {ndir}")
    drange = math.radians(t.float("WaveDirRange", 180.0, positive=True, maximum=360.0))
    nx, ny = t.int("NX", 1, minimum=1), t.int("NY", 1, minimum=1)
    xhw = t.float("X_HalfWidth", 0.0, nonnegative=True)
    yhw = t.float("Y_HalfWidth", 0.0, nonnegative=True)
    for n, hw, kx, kh in ((nx, xhw, "NX", "X_HalfWidth"), (ny, yhw, "NY", "Y_HalfWidth")):
        if n > 1 and hw <= 0:
            raise t.error(kh, f"must be positive when {kx} > 1")
    grid = WaveGrid(np.linspace(-xhw, xhw, 2 * nx - 1), np.linspace(-yhw, yhw, 2 * ny - 1))
    t.finish()
    return WavesSection(kind, hs, tp, gamma, direction, phase, seed, wlo, whi, tmax, dt,
                        s if dirmod == 1 else None, ndir if dirmod == 1 else 1, drange, grid, env.water_depth, env.g,
                        rng, nd_amp)
