"""SeaState's sea, reproduced: the random numbers SeaState draws and the regular wave's
phase it takes from them; the phase of a regular wave measured in an OpenFAST output's
``Wave1Elev``.

SeaState (OpenFAST v4, ``Waves.f90``, ``VariousWaves_Init``) loops over the positive
frequencies ``I = 1 ... NStepWave2 - 1`` of its inverse FFT and draws for each one a
Box-Muller pair from two uniform numbers (U1, U2): the component's complex white-noise
amplitude is ``C1 exp(i 2 pi U2)`` with ``C1 = sqrt(-2 ln U1)`` (``WaveNDAmp``) or
``sqrt(2)``. A regular wave (``WaveMod = 1``) keeps only the component at
``I_WaveTp = nint((2 pi / WaveTp) / WaveDOmega)`` and rescales its magnitude, so its phase
at the origin is ``2 pi U2`` of the ``I_WaveTp``-th draw: the elevation there is
``(H / 2) cos(omega t + 2 pi U2)`` -- fowtbench's ``WavePhase`` (``[waves]``, the
``e^{+i omega t}`` convention of :mod:`fowtbench.environment.waves`).

The uniform numbers come from the NWTC library's generators: with ``WaveSeed(2) = RANLUX``
Luescher's RANLUX at luxury level 3 (p = 223), seeded by ``|WaveSeed(1)|`` (NWTC
``RandNum_Init`` -> ``RLuxGo``). RANLUX is defined bit for bit (M. Luescher, Comput.
Phys. Commun. 79 (1994) 100; F. James, Comput. Phys. Commun. 79 (1994) 111: the
subtract-with-borrow generator x_n = x_{n-10} - x_{n-24} - c_{n-1} mod 1 on 24-bit
fractions, seeded by the multiplicative congruential generator 40014 j mod 2147483563,
delivering 24 numbers and skipping p - 24), so the phase is the one SeaState draws on
any machine. With an integer ``WaveSeed(2)`` SeaState uses the Fortran compiler's
intrinsic generator, which differs between compilers: not reproduced here.
"""
from __future__ import annotations

import math

import numpy as np

RANLUX_SKIP = (0, 24, 73, 199, 365)  # luxury levels 0-4: numbers skipped after every 24 delivered
_TWO_M24 = 2.0 ** -24
_TWO_M12 = 2.0 ** -12


class Ranlux:
    """RANLUX uniform numbers in (0, 1) (module docstring), each call of :meth:`next`
    one number as the NWTC library's ``RanLux`` called with a one-element vector."""

    def __init__(self, seed: int, luxury: int = 3):
        if not 0 <= luxury < len(RANLUX_SKIP):
            raise ValueError(f"RANLUX luxury level must be 0-4, got {luxury}")
        self.skip = RANLUX_SKIP[luxury]
        j = int(seed) if seed > 0 else 314159265
        s = []
        for _ in range(24):  # James's seeding: 40014 j mod (2^31 - 85), Schrage's factorisation
            k = j // 53668
            j = 40014 * (j - k * 53668) - k * 12211
            if j < 0:
                j += 2147483563
            s.append((j % 2 ** 24) * _TWO_M24)
        self.seeds = [0.0] + s          # 1-based as in the lagged recurrence's description
        self.i24, self.j24, self.in24 = 24, 10, 0
        self.carry = _TWO_M24 if self.seeds[24] == 0.0 else 0.0

    def _carry(self, n: int) -> float:
        uni = 0.0
        for _ in range(n):
            uni = self.seeds[self.j24] - self.seeds[self.i24] - self.carry
            if uni < 0.0:
                uni += 1.0
                self.carry = _TWO_M24
            else:
                self.carry = 0.0
            self.seeds[self.i24] = uni
            self.i24 = 24 if self.i24 == 1 else self.i24 - 1
            self.j24 = 24 if self.j24 == 1 else self.j24 - 1
        return uni

    def next(self) -> float:
        pad = _TWO_M24 * self.seeds[self.j24]  # small numbers are padded (never 0: a log is taken)
        r = self._carry(1)
        self.in24 += 1
        if self.in24 == 24:
            self.in24 = 0
            self._carry(self.skip)
        if r < _TWO_M12:
            r += pad
        if r == 0.0:
            r = _TWO_M24 * _TWO_M24
        return r


def frequency_steps(wave_tmax: float, wave_dt: float) -> tuple[int, float]:
    """(NStepWave2, WaveDOmega) of SeaState's inverse FFT: NStepWave = ceil(WaveTMax /
    WaveDT) made even, WaveDOmega = 2 pi / (NStepWave WaveDT)."""
    n = int(math.ceil(wave_tmax / wave_dt - 1e-9))
    n += n % 2
    return n // 2, 2 * math.pi / (n * wave_dt)


def regular_wave_phase(seed1: int, seed2: str | int, wave_tp: float, wave_tmax: float, wave_dt: float) -> float | None:
    """SeaState's phase [deg, 0-360] of a ``WaveMod = 1`` regular wave at the origin
    (module docstring), or None when ``seed2`` selects the compiler's intrinsic generator."""
    if str(seed2).strip().strip('"').upper() != "RANLUX":
        return None
    _, dw = frequency_steps(wave_tmax, wave_dt)
    i_tp = int(round(2 * math.pi / wave_tp / dw))
    rng = Ranlux(abs(int(seed1)))
    u2 = 0.0
    for _ in range(i_tp):  # one (U1, U2) pair per frequency I = 1 ... I_WaveTp
        rng.next()
        u2 = rng.next()
    return math.degrees(2 * math.pi * u2) % 360.0


def seastate_draws(seed1: int, n: int, nd_amp: bool) -> tuple[np.ndarray, np.ndarray]:
    """(amplitude factors C1 / sqrt 2, phases 2 pi U2 [rad]) of SeaState's frequencies
    I = 1 ... n, drawn with RANLUX from ``|seed1|`` as SeaState draws them (module
    docstring): a component of one-sided spectrum S has the complex amplitude
    ``sqrt(2 S domega) (C1 / sqrt 2) exp(i 2 pi U2)``, so its variance is S domega on average
    (E C1^2 = 2); C1 = sqrt(-2 ln U1) with ``nd_amp`` (WaveNDAmp), else sqrt(2)."""
    rng = Ranlux(abs(int(seed1)))
    u = np.array([rng.next() for _ in range(2 * n)]).reshape(n, 2)
    c1 = np.sqrt(-2.0 * np.log(u[:, 0])) if nd_amp else np.full(n, math.sqrt(2.0))
    return c1 / math.sqrt(2.0), 2 * math.pi * u[:, 1]


def harmonic(t: np.ndarray, y: np.ndarray, period: float) -> tuple[float, float]:
    """(amplitude, phase [deg, 0-360]) of ``y(t) = a cos(2 pi t / period + phase) + c``
    fitted by least squares, e.g. to a wave record at the origin (OpenFAST's ``Wave1Elev``
    at WaveElevxi = WaveElevyi = 0) or to a response at the wave frequency."""
    w = 2 * math.pi / period
    t = np.asarray(t, float)
    A = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    c, s, _ = np.linalg.lstsq(A, np.asarray(y, float), rcond=None)[0]
    # a cos(wt + p) = a cos p cos wt - a sin p sin wt
    return float(math.hypot(c, s)), math.degrees(math.atan2(-s, c)) % 360.0
