"""The controllers as the models see them: a typed state, advanced once per accepted step.

Interface (every controller): ``init(m) -> state`` with the initial
:class:`~.measurements.Measurements`; ``update(state, m) -> state`` after each accepted step;
``output(state) -> Demands`` (held between updates: zero-order hold, as ServoDyn holds the DLL's
demands between its calls); ``end(state)`` once when the run stops (DISCON's final call).

:class:`DisconController` is ServoDyn with ``PCMode = 5``, ``VSContrl = 5`` (OpenFAST ServoDyn
``SrvD_CalcOutput`` / ``BladedInterface.f90``):

* the library is called at ``DLL_DT`` (a multiple of the step; "default" = the step) with the
  measurements of that step; between calls the demands are held;
* blade pitch: ServoDyn's low-pass filter on the DLL's pitch demand, ``alpha = exp(-2 pi dt
  BPCutoff)`` per step (no filter at BPCutoff = 9999.9 Hz, the deck's); before ``TPCOn`` the
  pitch stays at its initial value; from ``TPitManS`` (per blade) an override manoeuvre moves
  it at ``PitManRat`` [rad/s] to ``BlPitchF``. With ElastoDyn's ``PitchDOF`` off (this project's
  rotor has no pitch DOF) the blade pitch *is* this command: ServoDyn has no further pitch
  actuator; the actuator dynamics and rate limits are the controller's own (ROSCO: PA_Mode,
  PC_MaxRat);
* generator torque: the DLL's demand while the generator is on (``TimGenOn`` <= t <
  ``TimGenOf`` with GenTiStr/GenTiStp, or from ``SpdGenOn`` when GenTiStr is false) and the
  contactor (record 35) is 1, else zero; electrical power = torque x generator speed x GenEff;
* nacelle yaw control (YCMode) and the HSS brake are not modelled (the import says so).

:class:`BaselineServo` wraps the project's NREL 5-MW baseline (:mod:`fowtbench.aero.controller`)
in the same interface.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..aero import controller as ctl
from .bladed import (ControllerError, ControllerFailed, Demands, DisconLibrary, InterfaceParams, fill_swap,
                     read_demands, swap_size)
from .measurements import Measurements, backward_difference


@dataclass(frozen=True)
class ServoDynParams:
    """ServoDyn's inputs around the DLL (SI, rad): generator efficiency GenEff [-]; generator
    on/off (GenTiStr, GenTiStp, SpdGenOn [rad/s HSS], TimGenOn, TimGenOf [s]); pitch: TPCOn [s],
    BPCutoff [Hz], per blade TPitManS [s], PitManRat [rad/s], BlPitchF [rad]."""

    gen_efficiency: float = 1.0
    gen_timed_start: bool = True
    gen_timed_stop: bool = True
    gen_on_speed: float = 0.0
    gen_on_time: float = 0.0
    gen_off_time: float = 9999.9
    pitch_on_time: float = 0.0
    pitch_cutoff: float = 9999.9
    pitch_manoeuvre_start: tuple = (9999.9, 9999.9, 9999.9)
    pitch_manoeuvre_rate: tuple = (0.0349, 0.0349, 0.0349)
    pitch_manoeuvre_final: tuple = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class DisconState:
    """t [s]; next_call: time of the next DLL call [s]; demands: the DLL's last demands;
    pitch: (3,) the pitch command ServoDyn gives (filtered, manoeuvres); gen_torque: the
    generator torque applied [N m]; elec_power [W]; gen_on: generator state; last: the
    measurements of the last call (for the backward differences)."""

    t: float
    next_call: float
    demands: Demands
    pitch: np.ndarray
    gen_torque: float
    elec_power: float
    gen_on: bool
    last: Measurements | None = None


@dataclass
class DisconController:
    """ServoDyn + a Bladed-style DISCON library. ``library``: path of the shared library;
    ``infile``: DLL_InFile (passed as given, so relative paths are relative to the current
    directory: :mod:`.config` resolves it as ServoDyn does); ``root_name``: the simulation
    root name sent in avcOUTNAME (ROSCO writes its debug files beside it)."""

    library: Path
    infile: Path
    interface: InterfaceParams
    servo: ServoDynParams = field(default_factory=ServoDynParams)
    proc_name: str = "DISCON"
    root_name: str = "fowtbench"
    initial_pitch: float = 0.0
    name: str = "discon"

    def __post_init__(self):
        self._lib = DisconLibrary(self.library, self.proc_name)
        self._swap = np.zeros(swap_size(self.interface), dtype=np.float32)
        self._infile = str(self.infile).encode()
        # ROSCO takes the root name as a string of the *input file name's* length (record 50)
        # and trims trailing blanks: blank-padding to that length keeps the NUL out of it
        # (else its debug files ".RO.dbg", ".RO.dbg2" would all open the bare root name)
        self._outname = self.root_name.encode().ljust(len(self._infile), b" ")
        self._started = self._ended = False

    # -- the call -----------------------------------------------------------------------
    def _call(self, status: int, m: Measurements, s: DisconState | None) -> Demands:
        dt = m.t - s.last.t if s is not None and s.last is not None else 0.0
        last = s.last if s is not None else None
        accel = {
            "tower": backward_difference(m.nacelle_velocity, None if last is None else last.nacelle_velocity, dt),
            "nacelle": backward_difference(m.nacelle_omega, None if last is None else last.nacelle_omega, dt),
            "platform": backward_difference(m.platform_velocity, None if last is None else last.platform_velocity, dt),
            "platform_alpha": backward_difference(m.platform_omega, None if last is None else last.platform_omega, dt),
        }
        cmd = s.demands.pitch if s is not None else np.full(3, self.initial_pitch)
        tq = s.gen_torque if s is not None else 0.0
        pw = s.elec_power if s is not None else 0.0
        contactor = s.demands.gen_contactor if s is not None else 1
        fill_swap(self._swap, status, m, self.interface, accel, cmd, tq, pw, contactor,
                  len(self._infile) + 1, len(self.root_name.encode()) + 1)
        fail, msg = self._lib.call(self._swap, self._infile, self._outname)
        if fail < 0:
            raise ControllerFailed(str(self.library), m.t, msg)
        if status == -1:
            return s.demands
        return read_demands(self._swap, self.interface, str(self.library))

    # -- ServoDyn around the call ----------------------------------------------------------
    def _gen_on(self, t: float, gen_speed: float, was_on: bool) -> bool:
        sp = self.servo
        on = (t >= sp.gen_on_time) if sp.gen_timed_start else (was_on or gen_speed >= sp.gen_on_speed)
        if sp.gen_timed_stop and t >= sp.gen_off_time:
            on = False
        return on

    def _pitch(self, t: float, dt: float, dll_pitch: np.ndarray, prev: np.ndarray) -> np.ndarray:
        sp = self.servo
        if t < sp.pitch_on_time:
            return np.full(3, self.initial_pitch)
        alpha = math.exp(-2.0 * math.pi * dt * sp.pitch_cutoff) if dt > 0 else 0.0
        out = alpha * prev + (1.0 - alpha) * dll_pitch
        for k in range(3):  # override manoeuvre: towards BlPitchF at PitManRat
            if t >= sp.pitch_manoeuvre_start[k]:
                step = sp.pitch_manoeuvre_rate[k] * dt
                out[k] = prev[k] + float(np.clip(sp.pitch_manoeuvre_final[k] - prev[k], -step, step))
        return out

    def _apply(self, t: float, dt: float, m: Measurements, d: Demands, s: DisconState | None,
               next_call: float) -> DisconState:
        prev_pitch = s.pitch if s is not None else np.full(3, self.initial_pitch)
        gen_on = self._gen_on(t, m.gen_speed, s.gen_on if s is not None else False) and d.gen_contactor == 1
        tq = d.gen_torque if gen_on else 0.0
        pitch = self._pitch(t, dt, d.pitch, prev_pitch)
        return DisconState(t, next_call, d, pitch, tq, tq * m.gen_speed * self.servo.gen_efficiency, gen_on, m)

    # -- controller interface ----------------------------------------------------------
    def init(self, m: Measurements) -> DisconState:
        if self._started:  # a DISCON library initialises once per load: a fresh copy for a new run
            self._lib = DisconLibrary(self.library, self.proc_name)
        self._started, self._ended = True, False
        d = self._call(0, m, None)
        return self._apply(m.t, 0.0, m, d, None, m.t + self.interface.dll_dt)

    def update(self, s: DisconState, m: Measurements) -> DisconState:
        dt = m.t - s.t
        if dt <= 0.0:
            return s
        if m.t >= s.next_call - 1e-9 * max(1.0, self.interface.dll_dt):
            d = self._call(1, m, s)
            nxt = s.next_call + self.interface.dll_dt
            return self._apply(m.t, dt, m, d, s, nxt)
        held = self._apply(m.t, dt, m, s.demands, s, s.next_call)
        return replace(held, last=s.last)  # differences span DLL calls, not steps

    def output(self, s: DisconState) -> Demands:
        d = s.demands
        return Demands(s.pitch, s.gen_torque, d.yaw_rate, d.gen_contactor, d.brake)

    @property
    def gen_efficiency(self) -> float:
        return self.servo.gen_efficiency

    def end(self, s: DisconState | None) -> None:
        """DISCON's final call (status -1), once."""
        if self._ended or s is None or s.last is None:
            return
        self._ended = True
        try:
            self._call(-1, s.last, s)
        except (ControllerError, ControllerFailed):
            pass  # the run is over; an error of the final call must not hide the run's own


@dataclass
class BaselineServo:
    """The project's baseline controller (:mod:`fowtbench.aero.controller`) in the controller
    interface: collective pitch, generator torque, no yaw; generator efficiency from the
    drivetrain."""

    params: ctl.BaselineControllerParams
    gen_efficiency: float = 1.0
    initial_pitch: float = 0.0
    name: str = "baseline"

    def init(self, m: Measurements) -> ctl.ControllerState:
        return ctl.init(self.params, m.t, m.gen_speed, self.initial_pitch)

    def update(self, s: ctl.ControllerState, m: Measurements) -> ctl.ControllerState:
        return ctl.update(self.params, s, m.t, m.gen_speed)

    def output(self, s: ctl.ControllerState) -> Demands:
        tq, pitch = ctl.output(self.params, s)
        return Demands(np.full(3, pitch), tq)

    def end(self, s) -> None:
        return None
