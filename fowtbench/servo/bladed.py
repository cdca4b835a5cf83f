"""The Bladed-style DISCON interface as OpenFAST's ServoDyn drives it.

The call is ``DISCON(avrSWAP, aviFAIL, accINFILE, avcOUTNAME, avcMSG)`` (C binding: float32
array, int32 flag by reference, three NUL-terminated byte strings). The record numbers, units
and the values ServoDyn sends are those of ServoDyn's ``BladedInterface.f90`` (``Fill_avrSWAP``,
``Retrieve_avrSWAP``, ``CheckDLLReturnValues``; OpenFAST v3-v5, after the Bladed user manual,
appendix A), with the extended array of ``BladedInterface_EX.f90`` (size 3300, record 1000 the
version 1.0, 1001-1018 the platform motion), which ROSCO reads when its ``Ext_Interface`` = 1.

Status (record 1): 0 first call, 1 every later call, -1 final call. ``aviFAIL`` < 0 stops the
simulation with the library's message (:class:`ControllerFailed`), > 0 is a warning.
"""
from __future__ import annotations

import ctypes
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .measurements import Measurements

# ---- record numbers (1-based, as in the Bladed manual; the array index is record - 1) -------
STATUS, TIME, DT = 1, 2, 3
PITCH1, PITCH_SETPOINT, PITCH_MIN, PITCH_MAX, PITCH_RATE_MIN, PITCH_RATE_MAX = 4, 5, 6, 7, 8, 9
PITCH_ACTUATOR_TYPE, PITCH_DEMAND_NOW, PITCH_RATE_DEMAND_NOW = 10, 11, 12
POWER_DEMAND, SHAFT_POWER, ELEC_POWER = 13, 14, 15
OPTIMAL_GAIN, GEN_SPEED_MIN_OM, GEN_SPEED_MAX_OM, GEN_SPEED_DEMAND = 16, 17, 18, 19
GEN_SPEED, ROTOR_SPEED, GEN_TORQUE_DEMAND_ABOVE, GEN_TORQUE_MEAS, YAW_ERROR = 20, 21, 22, 23, 24
TABLE_START, TABLE_N, HUB_WIND, PITCH_CONTROL, YAW_CONTROL = 25, 26, 27, 28, 29
ROOT_MOOP = (30, 31, 32)
PITCH2, PITCH3, GEN_CONTACTOR, SHAFT_BRAKE, YAW_FROM_NORTH = 33, 34, 35, 36, 37
YAW_TORQUE_DEMAND = 41
PITCH_DEMAND_IND = (42, 43, 44)
PITCH_DEMAND, PITCH_RATE_DEMAND, GEN_TORQUE_DEMAND, YAW_RATE_DEMAND = 45, 46, 47, 48
MSG_LEN, INFILE_LEN, OUTNAME_LEN = 49, 50, 51
TOWER_FA_ACC, TOWER_SS_ACC = 53, 54
PITCH_OVERRIDE, TORQUE_OVERRIDE = 55, 56
AZIMUTH, N_BLADES, MAX_LOG, LOG_START, MAX_OUTNAME, N_LOG = 60, 61, 62, 63, 64, 65
ROOT_MIP = (69, 70, 71)
HUB_MY_ROT, HUB_MZ_ROT, HUB_MY_FIX, HUB_MZ_FIX, YAWBR_MY, YAWBR_MZ = 73, 74, 75, 76, 77, 78
NAC_ROLL_ACC, NAC_NOD_ACC, NAC_YAW_ACC = 82, 83, 84
AIR_DENSITY, MEAN_WIND = 95, 96
YAW_CONTROL_FLAG = 102
SHAFT_TORQUE, CONTROLLER_STATE = 109, 117
EX_VERSION, EX_PLATFORM = 1000, 1001  # 1001-1018: TDX TDY TDZ RDX RDY RDZ, TV.., RV.., TA.., RA..

TABLE_RECORD = 165            # R: start of the torque-speed table (Bladed 4.3 and later)
MAX_LOGGING_CHANNELS = 300    # ServoDyn's MaxLoggingChannels
CHANNEL_NAME_LEN = 20         # NWTC ChanLen
EX_SIZE = 3300                # BladedInterface_EX: EXavrSWAP_Size
MESSAGE_SIZE = 1024           # ServoDyn passes LEN(ErrMsg) + 1


class ControllerError(RuntimeError):
    """The controller library cannot be used (not found, not loadable, no such procedure,
    bad demands): names the library and the problem."""


class ControllerFailed(RuntimeError):
    """The library returned ``aviFAIL`` < 0 at time ``t``: the run stops with its message."""

    def __init__(self, library: str, t: float, message: str):
        self.library, self.t, self.message = library, t, message
        super().__init__(f"controller {library} failed at t = {t:.4f} s (aviFAIL < 0): {message or '(no message)'}")


@dataclass(frozen=True)
class InterfaceParams:
    """ServoDyn's Bladed-interface inputs (its input file's BLADED INTERFACE section, SI/rad):
    the records it sends unchanged (5-9, 13, 16-19, 22, 26 and the torque-speed table),
    Ptch_Cntrl (record 28: 0 collective, 1 individual), NacYaw_North [rad]."""

    dll_dt: float
    pitch_control: int = 0
    pitch_setpoint: float = 0.0
    pitch_min: float = 0.0
    pitch_max: float = 0.0
    pitch_rate_min: float = 0.0
    pitch_rate_max: float = 0.0
    gain_om: float = 0.0
    gen_speed_min_om: float = 0.0
    gen_speed_max_om: float = 0.0
    gen_speed_demand: float = 0.0
    gen_torque_demand: float = 0.0
    gen_power_demand: float = 0.0
    torque_table: tuple = ()       # ((gen speed [rad/s], torque [N m]), ...)
    nacyaw_north: float = 0.0
    air_density: float = 1.225
    mean_wind: float = 0.0
    n_blades: int = 3


@dataclass(frozen=True)
class Demands:
    """What the controller asks for: blade pitch (3,) [rad], generator torque [N m, HSS],
    nacelle yaw rate [rad/s], generator contactor (1 on, 0 off), shaft brake flag (0 off)."""

    pitch: np.ndarray
    gen_torque: float
    yaw_rate: float = 0.0
    gen_contactor: int = 1
    brake: int = 0

    @property
    def collective_pitch(self) -> float:
        return float(np.mean(self.pitch))


def swap_size(p: InterfaceParams) -> int:
    """The extended array (ServoDyn allocates it for controllers with the extended interface;
    it also holds the legacy layout's R + 2 N_table - 1 + MaxLoggingChannels records)."""
    return max(EX_SIZE, TABLE_RECORD + 2 * len(p.torque_table) - 1 + MAX_LOGGING_CHANNELS)


def _set(swap: np.ndarray, record: int, value: float) -> None:
    swap[record - 1] = value


def fill_swap(swap: np.ndarray, status: int, m: Measurements, p: InterfaceParams, accel: dict,
              pitch_command: np.ndarray, gen_torque_prev: float, elec_power_prev: float, gen_contactor: int,
              infile_len: int, outname_len: int) -> None:
    """Fill the records ServoDyn sends (its ``Fill_avrSWAP`` and ``Fill_EXavrSWAP``).

    ``accel``: backward-difference accelerations ``tower`` (3,) [m/s^2, tower-top axes],
    ``nacelle`` (3,) [rad/s^2, shaft axes], ``platform`` (3,) and ``platform_alpha`` (3,);
    ``pitch_command``: the previous demand (record 11); ``gen_torque_prev`` and
    ``elec_power_prev``: ServoDyn's previous-step torque and electrical power (records 23, 15).
    """
    s = swap
    _set(s, STATUS, status)
    _set(s, TIME, m.t)
    _set(s, DT, p.dll_dt)
    _set(s, PITCH1, m.pitch[0])
    _set(s, PITCH_SETPOINT, p.pitch_setpoint)
    _set(s, PITCH_MIN, p.pitch_min)
    _set(s, PITCH_MAX, p.pitch_max)
    _set(s, PITCH_RATE_MIN, p.pitch_rate_min)
    _set(s, PITCH_RATE_MAX, p.pitch_rate_max)
    _set(s, PITCH_ACTUATOR_TYPE, 0.0)      # position actuator (ServoDyn's only kind)
    _set(s, PITCH_DEMAND_NOW, pitch_command[0])
    _set(s, PITCH_RATE_DEMAND_NOW, 0.0)
    _set(s, POWER_DEMAND, p.gen_power_demand)
    _set(s, SHAFT_POWER, m.aero_torque * m.rotor_speed)
    _set(s, ELEC_POWER, elec_power_prev)
    _set(s, OPTIMAL_GAIN, 0.0 if p.torque_table else p.gain_om)
    _set(s, GEN_SPEED_MIN_OM, p.gen_speed_min_om)
    _set(s, GEN_SPEED_MAX_OM, p.gen_speed_max_om)
    _set(s, GEN_SPEED_DEMAND, p.gen_speed_demand)
    _set(s, GEN_SPEED, m.gen_speed)
    _set(s, ROTOR_SPEED, m.rotor_speed)
    _set(s, GEN_TORQUE_DEMAND_ABOVE, p.gen_torque_demand)
    _set(s, GEN_TORQUE_MEAS, gen_torque_prev)
    _set(s, YAW_ERROR, m.yaw_error)
    _set(s, TABLE_START, TABLE_RECORD if p.torque_table else 0.0)
    _set(s, TABLE_N, len(p.torque_table))
    _set(s, HUB_WIND, m.horizontal_wind)
    _set(s, PITCH_CONTROL, p.pitch_control)
    _set(s, YAW_CONTROL, 0.0)               # yaw-rate control (ServoDyn's only kind)
    for k, r in enumerate(ROOT_MOOP):
        _set(s, r, m.root_moop[k])
    _set(s, PITCH2, m.pitch[1])
    _set(s, PITCH3, m.pitch[2])
    _set(s, GEN_CONTACTOR, gen_contactor)
    _set(s, YAW_FROM_NORTH, m.yaw - p.nacyaw_north)
    _set(s, MSG_LEN, MESSAGE_SIZE)
    _set(s, INFILE_LEN, infile_len)
    _set(s, OUTNAME_LEN, outname_len)
    _set(s, TOWER_FA_ACC, accel["tower"][0])
    _set(s, TOWER_SS_ACC, accel["tower"][1])
    _set(s, AZIMUTH, m.azimuth)
    _set(s, N_BLADES, p.n_blades)
    _set(s, MAX_LOG, MAX_LOGGING_CHANNELS)
    _set(s, LOG_START, TABLE_RECORD + 2 * len(p.torque_table))
    _set(s, MAX_OUTNAME, outname_buffer_size())
    for k, r in enumerate(ROOT_MIP):
        _set(s, r, m.root_mip[k])
    # hub and yaw-bearing moments: not measured by the models (zero), as a rotor without blade loads
    for r in (HUB_MY_ROT, HUB_MZ_ROT, HUB_MY_FIX, HUB_MZ_FIX, YAWBR_MY, YAWBR_MZ):
        _set(s, r, 0.0)
    _set(s, NAC_ROLL_ACC, accel["nacelle"][0])
    _set(s, NAC_NOD_ACC, accel["nacelle"][1])
    _set(s, NAC_YAW_ACC, accel["nacelle"][2])
    _set(s, AIR_DENSITY, p.air_density)
    _set(s, MEAN_WIND, p.mean_wind)
    _set(s, 98, 0.0)
    _set(s, SHAFT_TORQUE, m.aero_torque)
    _set(s, CONTROLLER_STATE, 0.0)
    for i, (w, q) in enumerate(p.torque_table):
        _set(s, TABLE_RECORD + 2 * i, w)
        _set(s, TABLE_RECORD + 2 * i + 1, q)
    # extended array: version, platform displacement, velocity, acceleration (earth frame)
    _set(s, EX_VERSION, 1.0)
    ptfm = np.concatenate([m.platform_position, m.platform_angles, m.platform_velocity, m.platform_omega,
                           accel["platform"], accel["platform_alpha"]])
    s[EX_PLATFORM - 1:EX_PLATFORM - 1 + 18] = ptfm


def read_demands(swap: np.ndarray, p: InterfaceParams, library: str) -> Demands:
    """The demands ServoDyn reads back (``Retrieve_avrSWAP``, ``CheckDLLReturnValues``):
    pitch (record 45 collective, 42-44 individual with Ptch_Cntrl = 1), generator torque (47),
    yaw rate (48), contactor (35, 0 or 1) and brake (36, 0/1/16); a pitch or torque override
    (55, 56) or more logging channels than allowed (65) is an error, as in ServoDyn."""
    r = lambda k: float(swap[k - 1])  # noqa: E731
    if p.pitch_control == 1:
        pitch = np.array([r(k) for k in PITCH_DEMAND_IND[:p.n_blades]] + [0.0] * (3 - p.n_blades))
    else:
        pitch = np.full(3, r(PITCH_DEMAND))
    contactor, brake = int(round(r(GEN_CONTACTOR))), int(round(r(SHAFT_BRAKE)))
    problems = []
    if round(r(PITCH_OVERRIDE)) != 0:
        problems.append("built-in pitch override (record 55) is not supported")
    if round(r(TORQUE_OVERRIDE)) != 0:
        problems.append("built-in torque override (record 56) is not supported")
    if contactor not in (0, 1):
        problems.append(f"generator contactor (record 35) = {contactor}: only 0 (off) and 1 (main) are supported")
    if brake not in (0, 1, 16):
        problems.append(f"shaft brake status (record 36) = {brake}: must be 0, 1 or 16")
    if round(r(N_LOG)) > MAX_LOGGING_CHANNELS:
        problems.append(f"logging channels (record 65) = {r(N_LOG):g} > {MAX_LOGGING_CHANNELS}")
    if problems:
        raise ControllerError(f"{library}: " + "; ".join(problems))
    if not (np.all(np.isfinite(pitch)) and math.isfinite(r(GEN_TORQUE_DEMAND))):
        raise ControllerError(f"{library}: non-finite demand at t = {r(TIME):g} s (pitch {pitch}, torque "
                              f"{r(GEN_TORQUE_DEMAND)})")
    return Demands(pitch, r(GEN_TORQUE_DEMAND), r(YAW_RATE_DEMAND), contactor, brake)


def outname_buffer_size() -> int:
    """ServoDyn's avcOUTNAME_LEN: room for MaxLoggingChannels 'name:unit;' pairs, + NUL."""
    return MAX_LOGGING_CHANNELS * 2 * (1 + CHANNEL_NAME_LEN) + 1


# ---------------------------------------------------------------------------------------------
# the library
# ---------------------------------------------------------------------------------------------
_ORIGINALS: dict[str, ctypes.CDLL] = {}   # resolved path -> the library loaded once from where it is


def _load_private_copy(path: Path) -> ctypes.CDLL:
    """A private copy of the library (its own static data: one controller's state), loaded
    from a temporary copy that is removed once mapped. The original is loaded first, once per
    process, so that the copy's dependencies (found through the original's RPATH, e.g. ROSCO's
    bundled gfortran runtime) are already loaded by their sonames. (A DISCON library keeps its
    state in static data, and ROSCO refuses a second first call in one process; OpenFAST's
    FAST.Farm copies the library per turbine for the same reason.)"""
    import os
    import shutil
    import tempfile

    key = str(path.resolve())
    if key not in _ORIGINALS:
        _ORIGINALS[key] = ctypes.CDLL(key)
    fd, tmp = tempfile.mkstemp(prefix="fowtbench-discon-", suffix=path.suffix or ".so")
    os.close(fd)
    try:
        shutil.copyfile(key, tmp)
        return ctypes.CDLL(tmp, mode=getattr(os, "RTLD_LOCAL", 0) | getattr(os, "RTLD_NOW", 2))
    finally:
        os.unlink(tmp)


class DisconLibrary:
    """A loaded DISCON library and its procedure, in a private copy per instance
    (:func:`_load_private_copy`), so that several controllers (two models of one run, tests)
    in one process do not share the library's state."""

    def __init__(self, path: str | Path, proc_name: str = "DISCON"):
        self.path = Path(path)
        self.proc_name = proc_name
        if not self.path.is_file():
            raise ControllerError(f"DISCON library {self.path}: no such file")
        try:
            self._lib = _load_private_copy(self.path)
        except OSError as exc:
            raise ControllerError(f"DISCON library {self.path} cannot be loaded: {exc}") from None
        try:
            fn = getattr(self._lib, proc_name)
        except AttributeError:
            raise ControllerError(f"DISCON library {self.path} has no procedure {proc_name!r} (DLL_ProcName)") from None
        fn.restype = None
        fn.argtypes = [ctypes.POINTER(ctypes.c_float), ctypes.POINTER(ctypes.c_int), ctypes.c_char_p,
                       ctypes.c_char_p, ctypes.c_char_p]
        self._fn = fn

    def call(self, swap: np.ndarray, infile: bytes, outname: bytes) -> tuple[int, str]:
        """One call; ``swap`` (float32, C-contiguous) is updated in place. Returns (aviFAIL, message)."""
        fail = ctypes.c_int(0)
        msg = ctypes.create_string_buffer(MESSAGE_SIZE)
        out = ctypes.create_string_buffer(outname, outname_buffer_size())
        self._fn(swap.ctypes.data_as(ctypes.POINTER(ctypes.c_float)), ctypes.byref(fail), infile, out, msg)
        return int(fail.value), msg.value.decode("latin-1", "replace").strip()
