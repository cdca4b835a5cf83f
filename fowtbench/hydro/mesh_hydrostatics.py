"""Mesh-based hydrostatics of a rigid hull at any pose.

The hull is a closed triangle mesh in its body frame (``fowtbench.meshes`` conventions:
metres, origin at the platform reference point on the still-water plane of the
undisplaced platform, z up). A pose is the earth position of the body origin and the
rotation ``R = rot_zyx(roll, pitch, yaw)`` (body -> earth, ``fowtbench.frames``), so a
body point ``p`` sits at ``position + R p``. The still-water plane is z = 0 of the earth
frame, the fluid is below it.

At the pose the mesh is clipped at z = 0 and capped (trimesh ``slice_mesh_plane`` with
``cap=True``; needs shapely and mapbox-earcut). From the closed wetted volume come the
displaced volume and the centre of buoyancy; from the cap (the waterplane) its area,
centroid and second moments; from the clipped wetted surface (without cap) the exact
hydrostatic force and moment by integrating the gauge pressure p = -rho g z over it.

Linear hydrostatic stiffness: WAMIT's convention (WAMIT v7 User Manual, hydrostatic restoring
coefficients of the ``.hst`` output file), about the reference point, in earth axes at the pose:

    C33 = rho g Awp                 C34 = C43 = rho g Int(y)      C35 = C53 = -rho g Int(x)
    C44 = rho g Int(y^2) + rho g V zb - m g zg                    C45 = C54 = -rho g Int(xy)
    C55 = rho g Int(x^2) + rho g V zb - m g zg
    C46 = -rho g V xb + m g xg      C56 = -rho g V yb + m g yg    (C64 = C65 = 0)

with waterplane integrals Int(.) over the cap and (xb, yb, zb), (xg, yg, zg) the centres
of buoyancy and gravity, all relative to the reference point. The load is F = -C dq for
a small displacement dq = (translation of the reference point, small rotation vector
about it, both in earth axes). This form is the exact linearisation at *any* pose, not
only at the upright one: the waterplane terms are the vertical shift of the cap under
the rotation, and the 4-6 / 5-6 terms (non-symmetric, as WAMIT writes them) come from
the lever arm of the vertical buoyancy and weight turning with the body. The gravity
terms are included only when a mass is given (WAMIT's .hst has them only when VCG is
set; OpenFAST decks put gravity in ElastoDyn and use .hst without them).

The paper's use of this matrix (Wang & Jonkman, DeepWind 2025, slide 16, "Hydrostatic
loads": C in the yaw frame, F_0 = rho g V) is in ``fowtbench.hydro.linear``.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import trimesh

from ..frames import rot_zyx

RHO_SEAWATER = 1025.0
G_STANDARD = 9.80665
#: vertices closer than this [m] to the still-water plane count as on it (cap detection).
PLANE_TOL = 1e-7


class MeshError(ValueError):
    """A mesh that cannot be used: names the file (or mesh) and the problem."""

    def __init__(self, source: str, problem: str):
        self.source = str(source)
        self.problem = problem
        super().__init__(f"{self.source}: {problem}")


# ---------------------------------------------------------------------------------
# Mesh input and checks
# ---------------------------------------------------------------------------------


def check_mesh(mesh: trimesh.Trimesh, source: str = "<mesh>") -> None:
    """Raise :class:`MeshError` unless ``mesh`` is a closed surface with consistent,
    outward normals (positive enclosed volume)."""
    if len(mesh.faces) == 0:
        raise MeshError(source, "the mesh has no faces")
    if not mesh.is_watertight:
        raise MeshError(source, "the mesh is not watertight (it has open edges); hydrostatics needs a closed hull surface")
    if not mesh.is_winding_consistent:
        raise MeshError(source, "the mesh's face winding is inconsistent (some normals point inward)")
    if mesh.volume <= 0.0:
        raise MeshError(source, f"the mesh encloses a negative volume ({mesh.volume:.6g} m^3): its normals point inward")


def load_mesh(path: str | Path) -> trimesh.Trimesh:
    """Read a hull mesh in any format trimesh reads and check it (:func:`check_mesh`).

    Vertices are not merged with a tolerance (that can collapse the slivers of boolean
    unions); files whose triangles do not share vertices (STL) are merged exactly.
    """
    path = Path(path)
    if not path.is_file():
        raise MeshError(path, "no such mesh file")
    try:
        loaded = trimesh.load(path, process=False, force="mesh")
    except Exception as exc:  # trimesh raises many types for unreadable files (even ImportError)
        raise MeshError(path, f"cannot read the mesh: not a valid {path.suffix.lstrip('.').upper() or 'mesh'} file "
                              f"({type(exc).__name__}: {exc})") from None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise MeshError(path, "the file holds no triangle mesh")
    v = np.asarray(loaded.vertices)
    if not np.all(np.isfinite(v)):
        raise MeshError(path, f"vertex {int(np.argwhere(~np.isfinite(v))[0, 0])} is not finite ({v[np.argwhere(~np.isfinite(v))[0, 0]]})")
    mesh = loaded
    if not mesh.is_watertight:
        merged = mesh.copy()
        merged.merge_vertices(digits_vertex=9)
        if merged.is_watertight:
            mesh = merged
    check_mesh(mesh, str(path))
    return mesh


def place(mesh: trimesh.Trimesh, position: Sequence[float], R: np.ndarray) -> trimesh.Trimesh:
    """Copy of ``mesh`` with vertices mapped to the earth frame: ``x = position + R p``."""
    v = np.asarray(mesh.vertices) @ np.asarray(R, float).T + np.asarray(position, float)
    return trimesh.Trimesh(v, np.asarray(mesh.faces), process=False)


# ---------------------------------------------------------------------------------
# Exact integrals over triangles
# ---------------------------------------------------------------------------------


def _tri(mesh: trimesh.Trimesh) -> np.ndarray:
    return np.asarray(mesh.vertices)[np.asarray(mesh.faces)]  # (n, 3 vertices, 3)


def closed_volume_and_centroid(tris: np.ndarray, origin: np.ndarray) -> tuple[float, np.ndarray]:
    """Volume [m^3] and centroid (earth) of the solid bounded by closed, outward-wound
    triangles ``tris`` (n, 3, 3), by summing signed tetrahedra with apex ``origin``
    (chosen near the body to limit round-off)."""
    a, b, c = (tris[:, k] - origin for k in range(3))
    vol6 = np.einsum("ij,ij->i", a, np.cross(b, c))
    V = vol6.sum() / 6.0
    if V <= 0.0:
        return 0.0, origin.copy()
    centroid = origin + (vol6[:, None] * (a + b + c)).sum(axis=0) / (24.0 * V)
    return float(V), centroid


def _edge_midpoints(tris: np.ndarray) -> np.ndarray:
    """(n, 3, 3) midpoints of the three edges: the 3-point rule on them integrates any
    quadratic polynomial over a triangle exactly."""
    return 0.5 * (tris + np.roll(tris, -1, axis=1))


def waterplane_moments(cap: np.ndarray, x0: float, y0: float) -> dict[str, float]:
    """Area and moments of the waterplane triangles ``cap`` (n, 3, 3) with coordinates
    relative to (x0, y0): Int 1, x, y, x^2, y^2, xy dA, exact for polygons."""
    e1 = cap[:, 1, :2] - cap[:, 0, :2]
    e2 = cap[:, 2, :2] - cap[:, 0, :2]
    area = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])  # signed, + for upward normal
    m = _edge_midpoints(cap)
    x = m[..., 0] - x0
    y = m[..., 1] - y0
    w = area[:, None] / 3.0
    return {"A": float(area.sum()), "x": float((w * x).sum()), "y": float((w * y).sum()),
            "xx": float((w * x * x).sum()), "yy": float((w * y * y).sum()), "xy": float((w * x * y).sum())}


def pressure_wrench(wet: np.ndarray, ref: np.ndarray, rho: float, g: float) -> np.ndarray:
    """Exact hydrostatic wrench [N, N m] on the wetted triangles ``wet`` (n, 3, 3; earth
    frame, z <= 0, outward normals), about ``ref``, earth axes: F = -Int p n dS,
    M = -Int (r - ref) x p n dS with gauge pressure p = -rho g z. The pressure is linear
    and (r - ref) p quadratic on a flat triangle, so the 3-point edge-midpoint rule is
    exact."""
    n_area = 0.5 * np.cross(wet[:, 1] - wet[:, 0], wet[:, 2] - wet[:, 0])  # normal * area
    m = _edge_midpoints(wet)
    p = -rho * g * m[..., 2]  # (n, 3)
    p_mean = p.mean(axis=1)
    F = -(p_mean[:, None] * n_area).sum(axis=0)
    rp = ((m - ref) * p[..., None]).mean(axis=1)  # Int (r - ref) p dA / area
    M = -np.cross(rp, n_area).sum(axis=0)
    return np.concatenate([F, M])


# ---------------------------------------------------------------------------------
# Hydrostatics at a pose
# ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Hydrostatics:
    """Hydrostatic properties at a pose. Positions in the earth frame [m]; the matrix
    and the wrench are about the reference point (earth position ``reference_point``),
    earth axes. ``stiffness`` follows WAMIT's convention (module docstring) and includes
    the gravity terms only if ``mass`` was given. ``force`` is the exact hydrostatic
    (pressure) load; ``weight_wrench`` the load of gravity if a mass was given."""

    volume: float
    center_of_buoyancy: np.ndarray
    waterplane_area: float
    waterplane_centroid: np.ndarray
    waterplane_inertia: np.ndarray  # [Ixx, Iyy, Ixy] about the waterplane centroid [m^4]
    stiffness: np.ndarray
    force: np.ndarray
    reference_point: np.ndarray
    rho: float
    g: float
    mass: float | None = None
    center_of_gravity: np.ndarray | None = None
    weight_wrench: np.ndarray | None = None

    def to_json_dict(self) -> dict:
        """Plain-JSON form (keys as the ``fowtbench hydrostatics`` command writes)."""
        out = {
            "volume": self.volume,
            "center_of_buoyancy": self.center_of_buoyancy.tolist(),
            "waterplane_area": self.waterplane_area,
            "waterplane_centroid": self.waterplane_centroid.tolist(),
            "waterplane_inertia": self.waterplane_inertia.tolist(),
            "stiffness": self.stiffness.tolist(),
            "force": self.force.tolist(),
            "reference_point": self.reference_point.tolist(),
            "rho": self.rho,
            "g": self.g,
            "frame": "earth axes at the pose; stiffness and force about reference_point; WAMIT stiffness convention",
        }
        if self.mass is not None:
            out["mass"] = self.mass
            out["center_of_gravity"] = self.center_of_gravity.tolist()
            out["weight_wrench"] = self.weight_wrench.tolist()
        return out


def _slice_below_plane(mesh_e: trimesh.Trimesh, cap: bool) -> trimesh.Trimesh | None:
    out = trimesh.intersections.slice_mesh_plane(mesh_e, plane_normal=[0.0, 0.0, -1.0], plane_origin=[0.0, 0.0, 0.0], cap=cap)
    if out is None or len(out.faces) == 0:
        return None
    return out


def wetted_surface(mesh: trimesh.Trimesh, position=(0.0, 0.0, 0.0), R: np.ndarray | None = None) -> np.ndarray:
    """Triangles (n, 3, 3) of the hull surface below the still-water plane at the pose,
    earth frame (clipped, without cap)."""
    mesh_e = place(mesh, position, np.eye(3) if R is None else R)
    zmin, zmax = mesh_e.bounds[:, 2]
    if zmin >= 0.0:
        return np.zeros((0, 3, 3))
    if zmax <= 0.0:
        return _tri(mesh_e)
    wet = _slice_below_plane(mesh_e, cap=False)
    return np.zeros((0, 3, 3)) if wet is None else _tri(wet)


def hydrostatics(mesh: trimesh.Trimesh, position: Sequence[float] = (0.0, 0.0, 0.0), rpy: Sequence[float] = (0.0, 0.0, 0.0),
                 ref: Sequence[float] = (0.0, 0.0, 0.0), mass: float | None = None, cog: Sequence[float] | None = None,
                 rho: float = RHO_SEAWATER, g: float = G_STANDARD, R: np.ndarray | None = None,
                 source: str = "<mesh>") -> Hydrostatics:
    """Hydrostatics of a closed hull ``mesh`` (body frame) at the pose.

    ``position``: earth position of the body origin [m]; ``rpy``: (roll, pitch, yaw)
    [rad] of ``R = rot_zyx`` (or pass ``R`` directly); ``ref``: reference point in body
    coordinates [m] (moves with the body); ``mass`` [kg] and ``cog`` (body coordinates
    [m]) add WAMIT's gravity terms to the stiffness; ``rho`` [kg/m^3], ``g`` [m/s^2].

    Raises :class:`MeshError` if the hull is entirely above or entirely below the
    still-water plane (no waterplane: the stiffness would be meaningless) or if the mesh
    is not closed.
    """
    check_mesh(mesh, source)
    if (mass is None) != (cog is None):
        raise ValueError("hydrostatics: give both mass and cog (centre of gravity), or neither")
    R = rot_zyx(*rpy) if R is None else np.asarray(R, float)
    position = np.asarray(position, float)
    mesh_e = place(mesh, position, R)
    zmin, zmax = mesh_e.bounds[:, 2]
    if zmin >= -PLANE_TOL:
        raise MeshError(source, f"the hull is entirely above the still-water plane at this pose (lowest point z = {zmin:.6g} m)")
    if zmax <= PLANE_TOL:
        raise MeshError(source, f"the hull is entirely below the still-water plane at this pose (highest point z = {zmax:.6g} m): "
                                "no waterplane")
    ref_e = position + R @ np.asarray(ref, float)

    closed = _slice_below_plane(mesh_e, cap=True)
    wet = _slice_below_plane(mesh_e, cap=False)
    if closed is None or wet is None:
        raise MeshError(source, "clipping at the still-water plane left no wetted surface")
    tris = _tri(closed)
    on_plane = np.all(np.abs(tris[..., 2]) < PLANE_TOL, axis=1)
    cap_normal_up = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])[:, 2] > 0.0
    cap = tris[on_plane & cap_normal_up]
    V, cob = closed_volume_and_centroid(tris, ref_e)
    wp = waterplane_moments(cap, ref_e[0], ref_e[1])
    A = wp["A"]
    if A <= 0.0:
        raise MeshError(source, "the hull has no waterplane at this pose")
    cx, cy = wp["x"] / A, wp["y"] / A  # relative to the reference point
    inertia = np.array([wp["yy"] - A * cy * cy, wp["xx"] - A * cx * cx, wp["xy"] - A * cx * cy])

    rg = rho * g
    xb, yb, zb = cob - ref_e
    C = np.zeros((6, 6))
    C[2, 2] = rg * A
    C[2, 3] = C[3, 2] = rg * wp["y"]
    C[2, 4] = C[4, 2] = -rg * wp["x"]
    C[3, 3] = rg * wp["yy"] + rg * V * zb
    C[3, 4] = C[4, 3] = -rg * wp["xy"]
    C[4, 4] = rg * wp["xx"] + rg * V * zb
    C[3, 5] = -rg * V * xb
    C[4, 5] = -rg * V * yb

    cog_e = weight = None
    if mass is not None:
        cog_e = position + R @ np.asarray(cog, float)
        xg, yg, zg = cog_e - ref_e
        mg = mass * g
        C[3, 3] -= mg * zg
        C[4, 4] -= mg * zg
        C[3, 5] += mg * xg
        C[4, 5] += mg * yg
        Fw = np.array([0.0, 0.0, -mg])
        weight = np.concatenate([Fw, np.cross(cog_e - ref_e, Fw)])

    force = pressure_wrench(_tri(wet), ref_e, rho, g)
    return Hydrostatics(volume=V, center_of_buoyancy=cob, waterplane_area=A,
                        waterplane_centroid=np.array([ref_e[0] + cx, ref_e[1] + cy]), waterplane_inertia=inertia,
                        stiffness=C, force=force, reference_point=ref_e, rho=rho, g=g, mass=mass,
                        center_of_gravity=cog_e, weight_wrench=weight)


def exact_wrench(mesh: trimesh.Trimesh, position: Sequence[float], R: np.ndarray, ref: Sequence[float] = (0.0, 0.0, 0.0),
                 rho: float = RHO_SEAWATER, g: float = G_STANDARD) -> np.ndarray:
    """Exact (nonlinear) hydrostatic wrench [N, N m] at the pose, about the reference
    point ``ref`` (body coordinates), earth axes: pressure integrated over the wetted
    surface. Zero if the hull is out of the water."""
    ref_e = np.asarray(position, float) + np.asarray(R, float) @ np.asarray(ref, float)
    wet = wetted_surface(mesh, position, R)
    if len(wet) == 0:
        return np.zeros(6)
    return pressure_wrench(wet, ref_e, rho, g)


def hydrostatics_file(path: str | Path, pose: Sequence[float] = (0, 0, 0, 0, 0, 0), ref: Sequence[float] = (0, 0, 0),
                      mass: float | None = None, cog: Sequence[float] | None = None, rho: float = RHO_SEAWATER,
                      g: float = G_STANDARD, json_path: str | Path | None = None) -> Hydrostatics:
    """The ``fowtbench hydrostatics MESH`` command's function.

    ``pose`` = (x, y, z [m], roll, pitch, yaw [deg]) of the body origin; ``ref`` and
    ``cog`` in body coordinates [m]; writes the JSON (keys of
    :meth:`Hydrostatics.to_json_dict`) to ``json_path`` if given.
    """
    pose = [float(v) for v in pose]
    if len(pose) != 6:
        raise ValueError(f"--pose needs 6 numbers x,y,z,roll,pitch,yaw, got {len(pose)}")
    if len(ref) != 3 or (cog is not None and len(cog) != 3):
        raise ValueError("--ref and --cog need 3 numbers x,y,z")
    for name, v in (("--rho", rho), ("--g", g)) + ((("--mass", mass),) if mass is not None else ()):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a positive finite number, got {v!r}")
    mesh = load_mesh(path)
    hs = hydrostatics(mesh, pose[:3], np.radians(pose[3:]), ref, mass, cog, rho, g, source=str(path))
    if json_path is not None:
        doc = hs.to_json_dict()
        try:
            text = json.dumps(doc, indent=2, allow_nan=False)  # bare NaN is not JSON
        except ValueError:
            raise ValueError(f"{path}: the hydrostatics are not finite (is the mesh closed and in the water?); "
                             f"{json_path} not written") from None
        Path(json_path).parent.mkdir(parents=True, exist_ok=True)
        Path(json_path).write_text(text)
    return hs


def format_report(hs: Hydrostatics) -> str:
    """Human-readable summary of :class:`Hydrostatics` (what the command prints)."""
    lines = [
        f"displaced volume      {hs.volume:.6g} m^3  (mass of water {hs.rho * hs.volume:.6g} kg)",
        "centre of buoyancy    " + " ".join(f"{v:.6g}" for v in hs.center_of_buoyancy) + " m (earth)",
        f"waterplane area       {hs.waterplane_area:.6g} m^2",
        "waterplane centroid   " + " ".join(f"{v:.6g}" for v in hs.waterplane_centroid) + " m (earth x, y)",
        "waterplane inertia    Ixx Iyy Ixy = " + " ".join(f"{v:.6g}" for v in hs.waterplane_inertia) + " m^4 (about centroid)",
        "reference point       " + " ".join(f"{v:.6g}" for v in hs.reference_point) + " m (earth)",
        "stiffness (WAMIT convention, about the reference point, earth axes"
        + (", with gravity terms)" if hs.mass is not None else ", no gravity terms)"),
    ]
    lines += ["  " + " ".join(f"{v:13.5e}" for v in row) for row in hs.stiffness]
    lines.append("exact hydrostatic load  " + " ".join(f"{v:.6e}" for v in hs.force) + "  (N, N m)")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------
# Command line (wired into ``fowtbench`` by fowtbench.cli)
# ---------------------------------------------------------------------------------


def parse_numbers(text: str, n: int, option: str) -> list[float]:
    """``"1,2,3"`` -> [1.0, 2.0, 3.0]; a clear ValueError naming ``option`` otherwise."""
    parts = [p for p in str(text).replace(" ", "").split(",") if p != ""]
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise ValueError(f"{option}: expected {n} comma-separated numbers, got {text!r}") from None
    if len(vals) != n or not all(np.isfinite(vals)):
        raise ValueError(f"{option}: expected {n} comma-separated finite numbers, got {text!r}")
    return vals


def add_arguments(parser) -> None:
    """Arguments of ``fowtbench hydrostatics MESH [--pose ...] [--ref ...] [--mass M --cog ...]
    [--rho RHO] [--g G] [--json FILE]`` on an argparse (sub)parser."""
    parser.add_argument("mesh", help="closed hull mesh (any format trimesh reads), body frame, metres")
    parser.add_argument("--pose", default="0,0,0,0,0,0", help="x,y,z [m],roll,pitch,yaw [deg] of the body origin (default 0)")
    parser.add_argument("--ref", default="0,0,0", help="reference point x,y,z in body coordinates [m] (default 0,0,0)")
    parser.add_argument("--mass", type=float, default=None, help="body mass [kg]: adds WAMIT's gravity terms to the stiffness")
    parser.add_argument("--cog", default=None, help="centre of gravity x,y,z in body coordinates [m] (with --mass)")
    parser.add_argument("--rho", type=float, default=RHO_SEAWATER, help="water density [kg/m^3] (default 1025)")
    parser.add_argument("--g", type=float, default=G_STANDARD, help="gravity [m/s^2] (default 9.80665)")
    parser.add_argument("--json", default=None, help="write the results as JSON to this file")


def run_command(args) -> int:
    """Run the parsed ``fowtbench hydrostatics`` command: print the report, write JSON.
    Raises ValueError (MeshError) with a clear message on bad input."""
    pose = parse_numbers(args.pose, 6, "--pose")
    ref = parse_numbers(args.ref, 3, "--ref")
    if (args.mass is None) != (args.cog is None):
        raise ValueError("--mass and --cog go together")
    cog = None if args.cog is None else parse_numbers(args.cog, 3, "--cog")
    hs = hydrostatics_file(args.mesh, pose, ref, args.mass, cog, args.rho, args.g, args.json)
    print(format_report(hs))
    return 0


def add_command(parser) -> None:
    """Register ``fowtbench hydrostatics`` on its subparser (fowtbench.cli COMMANDS entry
    ``"hydrostatics": "fowtbench.hydro.mesh_hydrostatics:add_command"``)."""
    add_arguments(parser)
    parser.set_defaults(func=run_command)
