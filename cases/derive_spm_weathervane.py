"""Derive every number of cases/spm_weathervane.toml (NREL 5-MW on a turret-moored barge).

Run: ``python cases/derive_spm_weathervane.py`` (about a minute: the Capytaine solve of
A-infinity dominates). Prints the [platform], [linear_hydro] and [mooring] values of the
case, each with its source, and the checks that the hull floats level at its design draft.

Frames: the mesh meshes/spm_barge.ply (meshes/SOURCES.md; fowtbench.meshes.spm_barge:
90 x 30 m barge, draft 10 m, freeboard 8 m, rectangular from x = -30 m to +45 m with a
semicircular bow of radius 15 m centred on the turret axis at x = -30 m). The case's
platform reference point is ON THE TURRET AXIS at the still-water level, i.e. mesh point
(-30, 0, 0): every number below is relative to it (body x from the bow toward the stern,
which trails downwind; z up). With the reference point on the turret axis the hull's
weathervaning is a pure platform yaw, and the mooring's yaw moment about the reference
point is the moment about the turret (zero for a free bearing).

Parts of the whole rigid system (one rigid body: the rigid-platform Kane model):

* steel hull: a thin shell over the closed mesh surface (sides, bottom, deck) of uniform
  areal density SIGMA_STEEL = 200 kg/m^2 (about 25 mm of steel with its stiffeners smeared
  over the plating; workbench choice, a barge's light-ship steel of the order of 7 % of its
  displacement); mass, centroid and second moments integrated exactly over the triangles.
* turbine: NREL 5-MW tower and RNA, as cases/derive_rigid_properties.py (Robertson et al.
  2014, NREL/TP-5000-60601, Table 2-1: tower 249,718 kg, CM 43.4 m above SWL, 10 m to
  87.6 m; Jonkman et al. 2009, NREL/TP-500-38060, Tables 1-1, 4-1: nacelle 240,000 kg, CM
  1.9 m downwind of the yaw axis and 1.75 m above the tower top, yaw inertia 2,607,890 kg
  m^2; hub 56,780 kg + 3 blades x 17,740 kg at the hub, 5.0191 m upwind of the yaw axis,
  90 m above SWL; rotor inertia about the shaft 38,759,236 kg m^2, half of it about the
  transverse axes). Tower axis at mesh x = TOWER_X = +35 m (10 m from the stern, 65 m aft of
  the turret): the rotor sits downwind of the turret, so the hull trails downwind.
* seawater ballast: one full-beam tank block on the bottom, height BALLAST_H = 13 m (to 3 m
  above the SWL, inside the 18 m hull), its length and position solved so that (1) the
  hull floats at its design draft: buoyancy = weight + vertical mooring load, and (2) it
  floats level: the moment of weight, buoyancy and mooring load about the y axis vanishes.
  The ballast is homogeneous (no free surface: pressed-full tanks).

Mooring: three catenary chains from the turret (OC4-DeepCwind chain of Robertson et al.
2014: 835.5 m, EA 753.6 MN, 113.35 kg/m, d 0.0766 m; the same 796.7 m horizontal
fairlead-anchor span), fairleads on a 5 m turret radius at the keel (z = -10 m), lines at
60, 180, 300 deg, 200 m water depth; the turret turns freely in its bearing.

Hydrostatics (WAMIT convention, no gravity terms: the models apply gravity) from the mesh
(fowtbench.hydro.mesh_hydrostatics) about the reference point; A-infinity from Capytaine
on the mesh (fowtbench.hydro.panel_bem, omega = infinity, deep water) about the reference point.

Damping: [linear_hydro] has no radiation damping, so the case adds
* linear damping: 5 % of critical in heave, roll and pitch at their natural frequencies
  (mass + A-infinity against the hydrostatic restoring with gravity), 5 % of critical in
  surge and sway against the mooring's horizontal stiffness, and, in yaw about the turret,
  5 % of critical of the weathervane mode (yaw stiffness of the tower and nacelle drag in
  the case's wind: K = x_tower F_drag, about 3.1e6 N m/rad at 18 m/s);
* quadratic (viscous cross-flow) damping of the hull in yaw about the turret and in sway,
  by the cross-flow principle (Hoerner 1965, Fluid-Dynamic Drag, ch. 3): a strip dx at
  distance s from the turret moving sideways at s r (r the yaw rate) has drag
  1/2 rho Cd T |s r| s r dx, so Mz = -1/2 rho Cd T (int |s|^3 ds) |r| r; sway
  Fy = -1/2 rho Cd T L |v| v. Cd = 1.0 (sharp-bilged barge section; 2-D rectangular
  sections of this aspect have 1.2-2.0, rounded ship sections less: a middle value).
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

RHO, G = 1025.0, 9.80665
MESH = HERE.parent / "meshes" / "spm_barge.ply"
TURRET_X = -30.0            # mesh x of the turret axis (meshes/SOURCES.md)
REF = np.array([TURRET_X, 0.0, 0.0])  # platform reference point in mesh coordinates
L_RECT0, L_RECT1, BEAM, DRAFT, FREEBOARD = -30.0, 45.0, 30.0, 10.0, 8.0
SIGMA_STEEL = 200.0         # [kg/m^2] smeared hull steel (workbench choice, see docstring)
TOWER_X = 35.0              # [m] mesh x of the tower axis
BALLAST_H = 13.0            # [m] height of the ballast tank block above the keel
CD_HULL = 1.0               # cross-flow drag coefficient of the hull section
ZETA = 0.05                 # fraction of critical damping of the linear damping
WIND = 18.0                 # [m/s] hub-height wind speed of the case
CD_TOWER, A_NAC, CD_NAC = 0.7, 16.0, 1.0  # tower / nacelle drag of the case's [rotor.tower], [rotor.nacelle]

# mooring (see docstring)
FAIR_R, FAIR_Z, DEPTH = 5.0, -10.0, 200.0
SPAN = 837.6 - 40.868      # OC4 horizontal fairlead-anchor distance [m]
HEADINGS = (60.0, 180.0, 300.0)
CHAIN = dict(length=835.5, EA=753.6e6, mass_per_length=113.35, diameter=0.0766)


def shell_properties(mesh, sigma: float):
    """Mass [kg], centroid [m] and inertia about the centroid [kg m^2] of a thin shell of
    areal density sigma over the mesh triangles (exact for flat triangles: the second
    moment of a triangle is A/12 (sum v_i v_i^T + (sum v_i)(sum v_i)^T))."""
    tri = np.asarray(mesh.triangles, float)
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    m = sigma * area.sum()
    c = sigma * (area[:, None] * tri.mean(axis=1)).sum(axis=0) / m
    s = tri.sum(axis=1)
    second = sigma * (area[:, None, None] / 12.0 * (np.einsum("nki,nkj->nij", tri, tri) + np.einsum("ni,nj->nij", s, s))).sum(axis=0)
    d = second - m * np.outer(c, c)  # int r r^T about the centroid
    I = np.trace(d) * np.eye(3) - d
    return m, c, I


def box_properties(m: float, lo, hi):
    """Mass, centre and inertia about the centre of a homogeneous box [lo, hi]."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    a = hi - lo
    return m, 0.5 * (lo + hi), m / 12.0 * np.diag([a[1] ** 2 + a[2] ** 2, a[0] ** 2 + a[2] ** 2, a[0] ** 2 + a[1] ** 2])


def turbine_parts(x_tower: float):
    """NREL 5-MW tower and RNA as (name, mass, cm, inertia about own cm), mesh frame."""
    return [
        ("tower", 249718.0, (x_tower, 0.0, 43.4), np.diag([249718.0 * 77.6**2 / 12] * 2 + [0.0])),
        ("nacelle", 240000.0, (x_tower + 1.9, 0.0, 89.35), np.diag([0.0, 0.0, 2607890.0])),
        ("rotor", 56780.0 + 3 * 17740.0, (x_tower - 5.0191, 0.0, 90.0), np.diag([38759236.0, 38759236.0 / 2, 38759236.0 / 2])),
    ]


def combine(parts):
    """Total mass, centre of mass and inertia about it of (name, m, c, I) parts."""
    m = sum(p[1] for p in parts)
    c = sum(p[1] * np.asarray(p[2], float) for p in parts) / m
    I = np.zeros((3, 3))
    for _, mi, ci, Ii in parts:
        d = np.asarray(ci, float) - c
        I += Ii + mi * (d @ d * np.eye(3) - np.outer(d, d))
    return m, c, I


def mooring_layout():
    """The case's turret mooring as a fowtbench Layout (reference point on the turret axis)."""
    from fowtbench.mooring.layout import Layout, Line, Turret

    area = math.pi * CHAIN["diameter"] ** 2 / 4
    w = (CHAIN["mass_per_length"] - RHO * area) * G
    lines = []
    for k, h in enumerate(HEADINGS):
        c, s = math.cos(math.radians(h)), math.sin(math.radians(h))
        lines.append(Line(f"line{k + 1}", np.array([FAIR_R * c, FAIR_R * s, 0.0]),
                          np.array([(FAIR_R + SPAN) * c, (FAIR_R + SPAN) * s, -DEPTH]), CHAIN["length"], CHAIN["EA"],
                          CHAIN["mass_per_length"], CHAIN["diameter"], w))
    return Layout(tuple(lines), DEPTH, RHO, G, turret=Turret(np.array([0.0, 0.0, FAIR_Z]), True))


def mooring_wrench(layout, position=(0.0, 0.0, 0.0), yaw: float = 0.0):
    """Quasi-static mooring wrench about the reference point at a planar pose."""
    from fowtbench.frames import rot_z
    from fowtbench.modules import PlatformMotion
    from fowtbench.mooring.quasi_static import QuasiStaticMooring

    mod = QuasiStaticMooring(layout)
    mo = PlatformMotion(0.0, np.asarray(position, float), rot_z(yaw), np.zeros(3), np.zeros(3))
    return mod.calc_output(mod.init(mo), mo).wrench


def added_mass_infinity(mesh, ref):
    """6x6 A-infinity about ``ref`` (mesh coordinates) from Capytaine (deep water)."""
    from fowtbench.hydro.panel_bem import DOF_NAMES, _cpt, capytaine_body

    cpt = _cpt()
    body = capytaine_body(mesh, ref=tuple(ref), lid=False)
    solver = cpt.BEMSolver()
    res = [solver.solve(cpt.RadiationProblem(body=body, radiating_dof=d, omega=np.inf, rho=RHO, water_depth=np.inf))
           for d in DOF_NAMES]
    A = cpt.assemble_dataset(res)["added_mass"].squeeze().transpose("influenced_dof", "radiating_dof")
    A = np.array([[float(A.sel(influenced_dof=i, radiating_dof=j)) for j in DOF_NAMES] for i in DOF_NAMES])
    A = 0.5 * (A + A.T)  # reciprocity (fowtbench.hydro.panel_bem docstring)
    A[np.abs(A) < 1e-9 * np.abs(A).max()] = 0.0
    return A


def tower_drag_yaw_stiffness(speed: float, arm: float) -> float:
    """d(Mz)/d(beta) at beta = 0 of the tower + nacelle drag about the turret [N m/rad]:
    the drag force F (along the wind, power-law shear 0.14, tower 10 -> 87.6 m, D 6.5 ->
    3.87 m) at arm x from the turret gives Mz = -x F sin(beta)."""
    z = np.linspace(10.0, 87.6, 2001)
    D = 6.5 + (3.87 - 6.5) * (z - 10.0) / 77.6
    U = speed * (z / 90.0) ** 0.14
    F = 0.5 * 1.225 * CD_TOWER * np.trapezoid(D * U**2, z) + 0.5 * 1.225 * CD_NAC * A_NAC * (speed * (89.35 / 90) ** 0.14) ** 2
    return F * arm


def rotor_operating_point(hub_wind: float, rpm: float | None = None):
    """Steady operating point of the NREL 5-MW rotor in the project's Cp/Ct/Cq table with
    the case's controller (preset "oc3hywind": constant region-3 torque): returns (rotor
    speed [rpm], blade pitch [deg], thrust [N], aero torque [N m]). Above rated (rpm given,
    the rated 12.1 rpm) the pitch at which the aerodynamic torque equals the region-3
    torque N T_gen; below rated the speed at which it equals the region-2 law N k (N w)^2."""
    from dataclasses import replace

    from scipy.optimize import brentq

    from fowtbench.aero import controller as ctl
    from fowtbench.aero.rotor import NREL5MW_DRIVETRAIN, NREL5MW_TABLE, RotorParams
    from fowtbench.aero.tables import read_performance_table

    rotor = RotorParams(read_performance_table(NREL5MW_TABLE), 63.0, 1.225)
    c = replace(ctl.BaselineControllerParams(), **ctl.OC3HYWIND_GAINS)
    N = NREL5MW_DRIVETRAIN.gearbox_ratio
    qA = 0.5 * rotor.rho_air * math.pi * rotor.radius**2

    def loads(w, pitch):
        cp, ct, cq = rotor.table.coefficients(w * rotor.radius / hub_wind, math.radians(pitch))
        return qA * ct * hub_wind**2, qA * rotor.radius * cq * hub_wind**2

    if rpm is not None:
        w = rpm * math.pi / 30
        q3 = N * c.vs_rated_power / c.vs_rated_speed
        pitch = brentq(lambda b: loads(w, b)[1] - q3, 0.5, 30.0)
    else:
        pitch = 0.0
        w = brentq(lambda w: loads(w, 0.0)[1] - N * ctl.torque_law(c, N * w, 0.0), 0.5, 1.25)
    T, Q = loads(w, pitch)
    return w * 30 / math.pi, pitch, T, Q


def fmt_matrix(A, f="{:.6e}"):
    return "[\n" + "".join("  [" + ", ".join(f.format(x) for x in row) + "],\n" for row in A) + "]"


def main():
    from fowtbench.hydro.mesh_hydrostatics import hydrostatics, load_mesh

    mesh = load_mesh(MESH)
    hs = hydrostatics(mesh, ref=tuple(REF), rho=RHO, g=G)
    V, cob = hs.volume, hs.center_of_buoyancy - REF
    B = RHO * G * V
    lay = mooring_layout()
    w0 = mooring_wrench(lay)
    Vm = -w0[2]  # downward vertical mooring load [N]
    m_tot = (B - Vm) / G
    # trim: moment about y at the reference point of weight W at x_G, buoyancy at x_b and
    # the mooring's (at the turret, on the reference axis: its My is w0[4]) vanishes:
    # W x_G - B x_b + My_moor = 0
    x_G = (B * cob[0] - w0[4]) / (m_tot * G)
    steel = shell_properties(mesh, SIGMA_STEEL)
    parts = [("steel hull", steel[0], steel[1] - REF, steel[2])]
    parts += [(n, m, np.asarray(c) - REF, I) for n, m, c, I in turbine_parts(TOWER_X)]
    m_fixed = sum(p[1] for p in parts)
    mx_fixed = sum(p[1] * p[2][0] for p in parts)
    m_b = m_tot - m_fixed
    xc_b = (m_tot * x_G - mx_fixed) / m_b
    length = m_b / (RHO * BEAM * BALLAST_H)
    lo = np.array([xc_b - length / 2, -BEAM / 2, -DRAFT])
    hi = np.array([xc_b + length / 2, BEAM / 2, -DRAFT + BALLAST_H])
    if lo[0] + REF[0] < L_RECT0 - 1e-9 or hi[0] + REF[0] > L_RECT1 + 1e-9:
        raise SystemExit(f"ballast block {lo[0] + REF[0]:.1f}..{hi[0] + REF[0]:.1f} m does not fit in the rectangular hull")
    parts.append(("ballast (seawater)", *box_properties(m_b, lo, hi)))
    m, c, I = combine(parts)

    print("# --- parts (reference point = turret axis at the SWL; mesh x = x_ref - 30) ---")
    for n, mi, ci, _ in parts:
        print(f"#   {n:20s} {mi:12.1f} kg  cm = [{ci[0]:8.3f}, {ci[1]:6.3f}, {ci[2]:8.3f}] m")
    print(f"#   ballast block x {lo[0]:.3f} .. {hi[0]:.3f} m (mesh {lo[0] + REF[0]:.3f} .. {hi[0] + REF[0]:.3f}), "
          f"full beam, z {lo[2]:.1f} .. {hi[2]:.1f} m")
    print(f"# displaced volume {V:.2f} m^3, buoyancy {B:.6e} N, vertical mooring load {Vm:.6e} N")
    print(f"# check: buoyancy - weight - mooring = {B - m * G - Vm:.3e} N; "
          f"pitch moment = {m * G * c[0] - B * cob[0] + w0[4]:.3e} N m")
    print("[platform]")
    print(f"mass = {m:.6e}\ncm = [{c[0]:.6f}, {c[1]:.6f}, {c[2]:.6f}]")
    print("inertia = [" + ", ".join("[" + ", ".join(f"{x:.6e}" for x in row) + "]" for row in I) + "]")
    print("ref_height = 0.0")

    C = np.zeros((6, 6))
    C[2:5, 2:5] = hs.stiffness[2:5, 2:5]  # heave-roll-pitch block (C46/C56: from F0 in the yaw frame)
    A = added_mass_infinity(mesh, REF)
    # restoring with gravity (for the natural frequencies of the damping)
    Cg = C.copy()
    Cg[3, 3] -= m * G * c[2]
    Cg[4, 4] -= m * G * c[2]
    Mrb = np.zeros((6, 6))
    Mrb[:3, :3] = m * np.eye(3)
    S = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    Mrb[:3, 3:] = -m * S
    Mrb[3:, :3] = m * S
    Mrb[3:, 3:] = I - m * S @ S
    Mt = Mrb + A
    Kh = np.zeros(6)
    for i, dq in ((0, np.array([1.0, 0, 0])), (1, np.array([0, 1.0, 0]))):
        Kh[i] = -(mooring_wrench(lay, dq * 0.5)[i] - mooring_wrench(lay, -dq * 0.5)[i]) / 1.0
    k_yaw = tower_drag_yaw_stiffness(WIND, TOWER_X - TURRET_X)
    Bd = np.zeros((6, 6))
    for i in range(6):
        k = {0: Kh[0], 1: Kh[1], 2: Cg[2, 2], 3: Cg[3, 3], 4: Cg[4, 4], 5: k_yaw}[i]
        Bd[i, i] = 2 * ZETA * math.sqrt(k * Mt[i, i])
    s0, s1 = L_RECT0 - TURRET_X - BEAM / 2, L_RECT1 - TURRET_X  # strip positions from the turret (bow tip .. stern)
    Bq = np.zeros((6, 6))
    Bq[1, 1] = 0.5 * RHO * CD_HULL * DRAFT * (s1 - s0)
    Bq[5, 5] = 0.5 * RHO * CD_HULL * DRAFT * (s1**4 + abs(s0) ** 4) / 4.0

    print("\n[linear_hydro]")
    print(f"displaced_volume = {V:.2f}\ncob = [{cob[0]:.6f}, {cob[1]:.6f}, {cob[2]:.6f}]")
    print("stiffness = " + fmt_matrix(C, "{:.6e}"))
    print("added_mass = " + fmt_matrix(A, "{:.6e}"))
    print("damping = " + fmt_matrix(Bd, "{:.4e}"))
    print("quadratic_damping = " + fmt_matrix(Bq, "{:.4e}"))
    T = 2 * np.pi / np.sqrt(np.array([Kh[0], Kh[1], Cg[2, 2], Cg[3, 3], Cg[4, 4], k_yaw]) / np.diag(Mt))
    print("# natural periods [s] (diagonal): " + ", ".join(f"{x:.1f}" for x in T))
    print(f"# weathervane yaw stiffness (tower + nacelle drag at {WIND} m/s) {k_yaw:.4e} N m/rad; "
          f"yaw inertia about the turret incl. A66 {Mt[5, 5]:.4e} kg m^2")
    print(f"# metacentric restoring with gravity: C44 {Cg[3, 3]:.4e}, C55 {Cg[4, 4]:.4e} N m/rad")
    print(f"# mooring at rest: wrench {np.array2string(w0, precision=4)}; surge/sway stiffness {Kh[0]:.4e} / {Kh[1]:.4e} N/m")
    print("\n[mooring] lines (fairleads relative to the turret centre [0, 0, %.1f]):" % FAIR_Z)
    for ln in lay.lines:
        print(f"  {ln.name}: fairlead = [{ln.fairlead[0]:.4f}, {ln.fairlead[1]:.4f}, {ln.fairlead[2]:.1f}], "
              f"anchor = [{ln.anchor[0]:.4f}, {ln.anchor[1]:.4f}, {ln.anchor[2]:.1f}]")
    x_t = TOWER_X - TURRET_X
    print(f"\n[turbine on the platform] tower axis x = {x_t:.1f} m from the reference point (mesh x = {TOWER_X})")
    print(f"[rotor] hub_position = [{x_t - 5.0191:.4f}, 0.0, 90.0]  # OverHang 5.0191 m upwind, hub height 90 m "
          "(Jonkman et al. 2009, Table 1-1); shaft_tilt = 5.0")
    rpm, pitch, T, Q = rotor_operating_point(WIND * (90.0 / 90.0) ** 0.14, 12.1)
    print(f"[rotor] initial_rotor_speed = 12.1 (rated), initial_pitch = {pitch:.1f}  # steady pitch at {WIND} m/s "
          f"with the project's table: thrust {T / 1e3:.0f} kN, torque {Q / 1e6:.3f} MN m")
    print(f"[rotor.tower] base = [{x_t}, 0, 10.0], top = [{x_t}, 0, 87.6], diameters 6.5 / 3.87 (Robertson et al. "
          f"2014, Table 2-1), cd = {CD_TOWER} (transcritical Re ~ 1e7, smooth cylinder)")
    print(f"[rotor.nacelle] position = [{x_t + 1.9}, 0, 89.35] (nacelle CM, Jonkman et al. 2009), area = {A_NAC}, "
          f"cd = {CD_NAC} (fowtbench.aero.config defaults)")
    print(f"[wind] speed = {WIND} at 90 m, shear 0.14 (IEC 61400-3, Jonkman 2009), direction = 120 deg")
    print(f"[mooring.turret] center = [0, 0, {FAIR_Z}], bearing = true; chain {CHAIN}; water depth {DEPTH} m")
    print(f"# shaft torque reaction on the hull's yaw: -Q sin 5 deg = {-Q * math.sin(math.radians(5)) / 1e6:.3f} MN m")


if __name__ == "__main__":
    main()
