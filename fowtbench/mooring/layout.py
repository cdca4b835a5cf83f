"""Mooring layout shared by the quasi-static and MoorDyn load modules: line data,
fairlead and anchor geometry, failure events, turret and the OC3 delta-line yaw spring.

Conventions
-----------
* ``fairlead``: body coordinates [m] relative to the platform reference point (the point
  whose motion the load modules receive), or, when a turret is defined, relative to the
  turret centre in the turret frame.
* ``anchor``: earth coordinates [m] in the *layout* frame; the whole layout (anchors,
  turret heading, yaw-spring neutral heading) is rotated about the earth z axis by
  ``heading`` [rad], so that a case rotated by psi0 needs only ``heading = psi0``.
* Loads are earth-frame wrenches about the reference point, as every load module returns.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..frames import cross, euler_zyx, rot_z, wrap_angle
from ..modules import PlatformMotion
from .catenary import LineProperties, SegmentedLine

FAIRLEAD, ANCHOR = "fairlead", "anchor"


@dataclass(frozen=True)
class Section:
    """One homogeneous piece of a line: length [m], EA [N], mass per length in air [kg/m],
    diameter [m], weight in water per length [N/m]; MoorDyn coefficients and segments."""

    length: float
    EA: float
    mass: float
    diameter: float
    weight: float
    cdn: float = 1.2
    cdt: float = 0.008
    can: float = 1.0
    cat: float = 0.0
    segments: int = 40
    ba: float = -1.0


@dataclass(frozen=True)
class Line:
    """One line. For a homogeneous line: length: unstretched [m]; EA [N]; mass: mass per
    unit length in air [kg/m]; diameter: volume-equivalent diameter [m] (buoyancy and
    MoorDyn drag); weight: apparent weight in water per unit length [N/m] =
    (mass - rho pi d^2/4) g; cb: seabed friction coefficient [-] (quasi-static model
    only); contact: the anchor is on the seabed. cdn, cdt, can, cat, segments: MoorDyn's
    drag/added-mass coefficients and discretisation, ba: MoorDyn's internal damping
    BA/-zeta (negative: fraction of critical damping) (dynamic model only).

    A multi-segment line has ``sections`` (anchor -> fairlead) and ``junction_loads``
    [N] between them (net downward: clump weight in water > 0, buoy < 0); its own
    length is then the total and its other properties those of the anchor section."""

    name: str
    fairlead: np.ndarray
    anchor: np.ndarray
    length: float
    EA: float
    mass: float
    diameter: float
    weight: float
    cb: float = 0.0
    contact: bool = True
    cdn: float = 1.2
    cdt: float = 0.008
    can: float = 1.0
    cat: float = 0.0
    segments: int = 40
    ba: float = -1.0
    sections: tuple[Section, ...] = ()
    junction_loads: tuple[float, ...] = ()

    @property
    def is_segmented(self) -> bool:
        return len(self.sections) > 1 or any(self.junction_loads)

    @property
    def pieces(self) -> tuple[Section, ...]:
        if self.sections:
            return self.sections
        return (Section(self.length, self.EA, self.mass, self.diameter, self.weight, self.cdn, self.cdt,
                        self.can, self.cat, self.segments, self.ba),)

    @property
    def props(self) -> LineProperties:
        if self.is_segmented:
            raise ValueError(f"line {self.name!r} has several sections: use .segmented")
        return LineProperties(self.length, self.EA, self.weight, self.cb, self.contact)

    @property
    def segmented(self) -> SegmentedLine:
        return SegmentedLine(tuple((s.length, s.EA, s.weight) for s in self.pieces), tuple(self.junction_loads),
                             self.cb, self.contact)


@dataclass(frozen=True)
class Failure:
    """A line-failure event (MoorDyn's FAILURE table in OpenFAST): line index (0-based),
    which end lets go, and the trigger: at ``time`` [s] or when the line's tension at that
    end first reaches ``tension`` [N], whichever comes first (inf: no such trigger)."""

    line: int
    end: str = FAIRLEAD
    time: float = math.inf
    tension: float = math.inf


@dataclass(frozen=True)
class Turret:
    """Lines attached to a turret whose centre is at body coordinates ``center`` [m].
    With ``bearing`` the turret turns freely about the hull's z axis (a frictionless
    bearing carries no moment about its axis), so the hull can weathervane about it; the
    turret keeps the layout heading."""

    center: np.ndarray
    bearing: bool = True


@dataclass(frozen=True)
class Layout:
    """The whole mooring system. yaw_stiffness [N m/rad]: an additional linear yaw spring
    about the earth z axis acting on (yaw - heading), as the OC3-Hywind definition adds for
    its delta (crowfoot) connection (Jonkman 2010, NREL/TP-500-47535, Table 5-1:
    98,340,000 N m/rad). depth: water depth [m]; rho [kg/m^3], g [m/s^2]."""

    lines: tuple[Line, ...]
    depth: float
    rho: float = 1025.0
    g: float = 9.80665
    heading: float = 0.0
    failures: tuple[Failure, ...] = ()
    turret: Turret | None = None
    yaw_stiffness: float = 0.0
    anchors_earth: tuple[np.ndarray, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        Rh = rot_z(self.heading)
        object.__setattr__(self, "anchors_earth", tuple(Rh @ ln.anchor for ln in self.lines))

    @property
    def n(self) -> int:
        return len(self.lines)

    def failure_of(self, i: int) -> Failure | None:
        for f in self.failures:
            if f.line == i:
                return f
        return None

    # -- kinematics ----------------------------------------------------------------
    def attachment_frame(self, motion: PlatformMotion) -> tuple[np.ndarray, np.ndarray]:
        """(origin, rotation) of the frame the fairlead coordinates are given in: the body
        frame at the reference point, or the turret frame at the turret centre. The turret
        frame is R Rz(heading - yaw): it tilts with the hull but keeps the layout heading
        (yaw from R's z-y-x angles, frames.euler_zyx)."""
        R = motion.R
        if self.turret is None:
            return motion.position, R
        origin = motion.position + R @ self.turret.center
        if not self.turret.bearing:
            return origin, R
        yaw = euler_zyx(R)[2]
        return origin, R @ rot_z(self.heading - yaw)

    def fairleads_earth(self, motion: PlatformMotion) -> list[np.ndarray]:
        o, Ra = self.attachment_frame(motion)
        return [o + Ra @ ln.fairlead for ln in self.lines]

    def yaw_spring_moment(self, motion: PlatformMotion) -> float:
        """Mz [N m] of the additional yaw spring: -k wrap(yaw - heading), yaw the
        formulation's platform yaw (motion.rpy), the difference wrapped to [-pi, pi) so the
        spring is the same for any layout heading. Linear, as ElastoDyn's PtfmYawStiff /
        HydroDyn's AddCLin apply it in the OC3 model."""
        if self.yaw_stiffness == 0.0:
            return 0.0
        return -self.yaw_stiffness * float(wrap_angle(motion.rpy[2] - self.heading))

    def assemble(self, motion: PlatformMotion, fairleads: list[np.ndarray], forces: list[np.ndarray]) -> np.ndarray:
        """Wrench [F; M] (earth frame, about the reference point) of fairlead forces.

        With a turret bearing, the moment of the line forces about the turret axis (the
        hull z axis through the turret centre) is not transmitted to the hull and is removed.
        """
        F = np.zeros(3)
        if self.turret is not None and self.turret.bearing:
            o, _ = self.attachment_frame(motion)
            M = np.zeros(3)
            for p, f in zip(fairleads, forces):
                F += f
                M += cross(p - o, f)
            axis = motion.R[:, 2]
            M = M - (M @ axis) * axis
            M = M + cross(o - motion.position, F)
        else:
            M = np.zeros(3)
            for p, f in zip(fairleads, forces):
                F += f
                M += cross(p - motion.position, f)
        M[2] += self.yaw_spring_moment(motion)
        return np.concatenate([F, M])

    def channel_units(self) -> dict[str, str]:
        u = {}
        for i in range(self.n):
            u[f"FAIRTEN{i + 1}"] = "N"
        for i in range(self.n):
            u[f"ANCHTEN{i + 1}"] = "N"
        return u
