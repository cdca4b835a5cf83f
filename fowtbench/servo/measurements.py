"""What a model measures for its controller at an accepted step (ServoDyn's inputs ``u``).

Velocities, not accelerations: the controller object differentiates the accepted steps'
velocities itself (:func:`backward_difference`), so the models need no extra evaluation of
their equations of motion per step. The controllers that use accelerations filter them far
below the step rate (ROSCO's floating feedback: second-order low-pass at 0.21 rad/s, then
integrated back to a velocity), where the backward difference's half-step lag (0.006 s at
dt = 0.0125 s) is a phase error of 1e-3 rad.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

_Z3 = np.zeros(3)


@dataclass(frozen=True)
class Measurements:
    """Signals at time ``t`` [s] (SI, rad):

    gen_speed: generator (HSS) speed [rad/s]; rotor_speed [rad/s]; azimuth: rotor azimuth
    [rad]; pitch: (3,) blade pitch angles [rad]; hub_wind: (3,) undisturbed wind velocity at
    the hub, earth frame [m/s]; yaw: nacelle heading in the earth frame (platform yaw plus
    nacelle yaw) [rad]; aero_torque: aerodynamic torque on the rotor about the shaft [N m]
    (ServoDyn's shaft torque LSSTipMxa and, times rotor_speed, RotPwr);
    nacelle_velocity: (3,) tower-top velocity in tower-top (nacelle, untilted) axes [m/s];
    nacelle_omega: (3,) nacelle angular velocity in shaft (tilted) axes [rad/s] (ServoDyn's
    NcIMU, the IMU at the shaft axes); root_moop, root_mip: (3,) blade-root out-of-plane and
    in-plane bending moments [N m] (zero for a rotor model without blade loads);
    platform_position (roll, pitch, yaw angles and the reference point's position),
    platform_velocity (3,) and platform_omega (3,) earth frame.
    """

    t: float
    gen_speed: float
    rotor_speed: float
    azimuth: float
    pitch: np.ndarray
    hub_wind: np.ndarray
    yaw: float
    aero_torque: float = 0.0
    nacelle_velocity: np.ndarray = field(default_factory=lambda: _Z3.copy())
    nacelle_omega: np.ndarray = field(default_factory=lambda: _Z3.copy())
    root_moop: np.ndarray = field(default_factory=lambda: _Z3.copy())
    root_mip: np.ndarray = field(default_factory=lambda: _Z3.copy())
    platform_position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    platform_angles: np.ndarray = field(default_factory=lambda: np.zeros(3))
    platform_velocity: np.ndarray = field(default_factory=lambda: _Z3.copy())
    platform_omega: np.ndarray = field(default_factory=lambda: _Z3.copy())

    @property
    def horizontal_wind(self) -> float:
        """ServoDyn's HorWindV: hub-height horizontal wind speed [m/s]."""
        return float(np.hypot(self.hub_wind[0], self.hub_wind[1]))

    @property
    def yaw_error(self) -> float:
        """ServoDyn's YawErr = wind direction - nacelle heading [rad], wrapped to (-pi, pi]."""
        e = float(np.arctan2(self.hub_wind[1], self.hub_wind[0])) - self.yaw
        return float(np.arctan2(np.sin(e), np.cos(e)))


def backward_difference(now: np.ndarray, before: np.ndarray | None, dt: float) -> np.ndarray:
    """(now - before) / dt, zero at the first call (no history) or dt <= 0."""
    if before is None or dt <= 0.0:
        return np.zeros_like(np.asarray(now, float))
    return (np.asarray(now, float) - np.asarray(before, float)) / dt
