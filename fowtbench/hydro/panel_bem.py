"""Hydrodynamic coefficients from a hull mesh with Capytaine (a real BEM solver), written
in WAMIT's formats so that ``fowtbench.hydro.wamit`` (and OpenFAST's HydroDyn) read them.

Pipeline (:func:`run_bem` is the command-line entry point):

1. the closed hull mesh (``fowtbench.meshes`` conventions: metres, origin at the
   platform reference point on the still-water plane) is clipped at z = 0 by Capytaine
   (``immersed_part``) and, by default, given an interior lid on the waterplane
   (``generate_lid``) that removes the irregular frequencies of the boundary-integral
   equation (they fall inside the wave band for columns of 10-25 m: the first is near
   omega^2 a / g ~ 2.4 tanh(2.4 T / a) for a column of radius a and draft T);
2. radiation problems for the six rigid-body DOFs about the reference point at each
   frequency, plus omega = 0 and omega = infinity (HydroDyn needs both limits), and
   diffraction problems at each finite frequency and heading;
3. the added-mass and damping matrices are symmetrised, (A + A^T)/2: reciprocity makes
   the exact matrices symmetric (Newman 1977, Marine Hydrodynamics, sec. 6.17), the
   asymmetry of a panel solution is discretisation error, and Capytaine's ``.1`` writer
   emits the transpose of WAMIT's I/J ordering (I = radiating DOF), which is then
   harmless;
4. ``.1``, ``.3`` and ``.hst`` are written by Capytaine's own exporter
   (``capytaine.io.wamit``): WAMIT non-dimensionalisation with ULEN = 1, excitation
   conjugated to WAMIT's exp(+i omega t) convention, periods in seconds, headings in
   degrees (direction of propagation from +x toward +y, as in WAMIT and the paper,
   Wang & Jonkman, DeepWind 2025, slide 14). The ``.hst`` holds the mesh hydrostatics of
   ``fowtbench.hydro.mesh_hydrostatics`` (WAMIT convention, no gravity terms, as
   OpenFAST decks use it);
5. optionally the mean drift force (surge, sway, yaw) from the far-field (Maruo 1960)
   momentum formula on the Kochin functions of the diffraction and radiation potentials,
   with the body's motion RAO from the given rigid-body mass matrix and mooring stiffness
   (Capytaine's ``far_field_mean_drift_force``), written as WAMIT ``.8``.

Conventions of the returned Capytaine dataset: SI, omega [rad/s], wave_direction [rad],
Capytaine's exp(-i omega t) complex amplitudes (the WAMIT files hold the conjugates).
"""
from __future__ import annotations

import logging
from pathlib import Path
from typing import Sequence

import numpy as np
import trimesh
import xarray as xr
from tqdm import tqdm

from ..modules import rigid_body_mass
from .wamit import DOFS as WAMIT_DOFS
from .mesh_hydrostatics import G_STANDARD, RHO_SEAWATER, MeshError, check_mesh, hydrostatics, load_mesh

DOF_NAMES = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")


def _cpt():
    """Capytaine, imported on use (an optional dependency: only the BEM pipeline needs it)."""
    try:
        import capytaine
    except ImportError as exc:  # pragma: no cover - exercised only without capytaine
        raise ImportError("the BEM pipeline needs Capytaine: pip install capytaine") from exc
    logging.getLogger("capytaine").setLevel(logging.ERROR)
    return capytaine


def capytaine_body(mesh: trimesh.Trimesh, ref: Sequence[float] = (0.0, 0.0, 0.0), lid: bool = True,
                   name: str = "hull", source: str = "<mesh>", symmetric_xz: bool = False):
    """Capytaine ``FloatingBody`` of the immersed part of a closed hull mesh (body frame
    = earth frame at the undisplaced pose), with six rigid-body DOFs about ``ref`` [m]
    and, if ``lid``, an interior waterplane lid against irregular frequencies.

    ``symmetric_xz``: the hull is symmetric about the x-z plane (y -> -y); only its
    y >= 0 half is kept and Capytaine's reflection symmetry rebuilds the other, so the
    panels are exact mirror images (the coefficients obey the symmetry to round-off,
    where a boolean-union mesh's own triangulation would break it by ~1e-3) and the
    solver works on half-size blocks. Needs ``ref`` on that plane."""
    cpt = _cpt()
    check_mesh(mesh, source)
    zmin, zmax = mesh.bounds[:, 2]
    if zmin >= 0.0 or zmax <= 0.0:
        raise MeshError(source, "the hull must pierce the still-water plane z = 0 for a BEM run of a floating body")
    hull = cpt.Mesh(vertices=np.asarray(mesh.vertices, float), faces=np.asarray(mesh.faces), name=name).immersed_part()
    # Boolean unions and the clipping leave sliver triangles of (near) zero area (1e-8 m^2
    # beside 1 m^2 panels); their normals are ill-defined and they make the Green-function
    # matrices NaN. They carry no surface, so dropping them changes no integral.
    areas = np.asarray(hull.faces_areas)
    keep = np.nonzero(areas > 1e-5 * np.median(areas))[0]
    if len(keep) < len(areas):
        hull = hull.extract_faces(keep, name=name)
    if symmetric_xz:
        if abs(ref[1]) > 0.0:
            raise ValueError("symmetric_xz needs the reference point on the symmetry plane (ref y = 0)")
        half = hull.clipped(origin=(0.0, 0.0, 0.0), normal=(0.0, 1.0, 0.0))
        a = np.asarray(half.faces_areas)
        half = half.extract_faces(np.nonzero(a > 1e-5 * np.median(a))[0])
        hull = cpt.ReflectionSymmetricMesh(half=half, plane="xOz", name=name)
    lid_mesh = hull.generate_lid(z=0.0) if lid else None
    return cpt.FloatingBody(mesh=hull, lid_mesh=lid_mesh, dofs=cpt.rigid_body_dofs(rotation_center=tuple(ref)), name=name)


def solve(body, omegas: Sequence[float], headings_deg: Sequence[float] = (0.0,), rho: float = RHO_SEAWATER,
          g: float = G_STANDARD, water_depth: float = np.inf, limits: bool = True, dofs: Sequence[str] = DOF_NAMES,
          kochin_theta: np.ndarray | None = None, progress: bool = True) -> xr.Dataset:
    """Solve the radiation (each DOF in ``dofs``) and diffraction problems of ``body`` at
    the finite frequencies ``omegas`` [rad/s] and ``headings_deg`` [deg]; with
    ``limits`` also the radiation problems at omega = 0 and infinity. Returns
    Capytaine's dataset with A and B symmetrised (module docstring). With
    ``kochin_theta`` [rad] the Kochin functions are added (for the far-field drift)."""
    cpt = _cpt()
    omegas = np.asarray(omegas, float)
    if omegas.size == 0 or np.any(~np.isfinite(omegas)) or np.any(omegas <= 0):
        raise ValueError("BEM frequencies must be finite and positive (the 0 and infinity limits are added by limits=True)")
    for d in dofs:
        if d not in DOF_NAMES:
            raise ValueError(f"unknown DOF {d!r}; use {DOF_NAMES}")
    betas = np.radians(np.asarray(headings_deg, float))
    common = dict(rho=rho, g=g, water_depth=water_depth)
    problems = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=w, **common) for w in omegas for d in dofs]
    problems += [cpt.DiffractionProblem(body=body, wave_direction=b, omega=w, **common) for w in omegas for b in betas]
    # grouped by frequency: the solver caches the influence matrices and their LU
    # factorisation of the last frequency, so all problems of one frequency share them
    problems.sort(key=lambda p: float(p.omega))
    # The omega = 0 and infinity limits are solved with the deep-water Green function:
    # Capytaine's finite-depth one needs kh >= 0.1. At infinite frequency the free
    # surface is a node (phi = 0) and a seabed many drafts below barely matters; at zero
    # frequency it does matter, which only affects the PER = -1 row of the .1 file.
    lim = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=w, rho=rho, g=g, water_depth=np.inf)
           for w in ((0.0, np.inf) if limits else ()) for d in dofs]
    solver = cpt.BEMSolver()
    keep = kochin_theta is not None
    results = [solver.solve(p, keep_details=keep) for p in tqdm(problems + lim, desc="BEM problems", disable=not progress)]
    ds = cpt.assemble_dataset(results[: len(problems)], hydrostatics=False)
    if lim:
        ds_lim = cpt.assemble_dataset(results[len(problems):], hydrostatics=False)
        ds_lim = ds_lim.assign_coords(water_depth=ds["water_depth"])
        ds = xr.merge([ds, ds_lim], join="outer", compat="no_conflicts", combine_attrs="override")
    for var in ("added_mass", "radiation_damping"):
        a = ds[var].transpose(..., "influenced_dof", "radiating_dof")
        if a.sizes["influenced_dof"] == a.sizes["radiating_dof"]:
            ds[var] = 0.5 * (a + a.rename(influenced_dof="radiating_dof", radiating_dof="influenced_dof"))
    if kochin_theta is not None:
        finite = [r for r in results if 0.0 < float(r.problem.omega) < np.inf]
        from capytaine.io.xarray import kochin_data_array

        kochin = kochin_data_array(finite, xr.DataArray(kochin_theta, dims="theta"))
        ds = ds.merge(kochin, join="left", compat="override")
    return ds


def excitation(body, omegas: Sequence[float], headings_deg: Sequence[float], rho: float = RHO_SEAWATER,
               g: float = G_STANDARD, water_depth: float = np.inf, progress: bool = False) -> xr.DataArray:
    """First-order wave excitation (Froude-Krylov + diffraction) of ``body`` from the
    diffraction problems alone, as :func:`fowtbench.hydro.wamit.read_wamit3` returns it:
    complex (omega [rad/s], heading [deg], dof) [N/m, N m/m] in WAMIT's exp(+i omega t)
    convention (the conjugate of Capytaine's). The problems are sorted by frequency, so
    each frequency's influence matrices and LU factorisation serve all its headings."""
    cpt = _cpt()
    omegas = np.asarray(omegas, float)
    if omegas.size == 0 or np.any(~np.isfinite(omegas)) or np.any(omegas <= 0):
        raise ValueError("BEM frequencies must be finite and positive")
    heads = np.asarray(headings_deg, float)
    common = dict(rho=rho, g=g, water_depth=water_depth)
    problems = [cpt.DiffractionProblem(body=body, wave_direction=np.radians(b), omega=w, **common)
                for w in omegas for b in heads]
    solver = cpt.BEMSolver()
    results = [solver.solve(p) for p in tqdm(problems, desc="BEM diffraction", disable=not progress)]
    ds = cpt.assemble_dataset(results, hydrostatics=False)
    Xc = ds["excitation_force"].sel(omega=omegas, influenced_dof=list(DOF_NAMES))
    Xc = Xc.transpose("omega", "wave_direction", "influenced_dof")
    dirs = np.asarray(Xc["wave_direction"], float)  # Capytaine may wrap the directions: match on the circle
    order = [int(np.argmin(np.abs(np.angle(np.exp(1j * (dirs - np.radians(b))))))) for b in heads]
    X = np.conj(np.asarray(Xc))[:, order]
    return xr.DataArray(X, dims=("omega", "heading", "dof"),
                        coords={"omega": omegas, "heading": heads, "dof": list(WAMIT_DOFS)},
                        name="excitation", attrs={"file": "<Capytaine>", "rho": rho, "g": g, "ulen": 1.0})


def with_stiffness(ds: xr.Dataset, C: np.ndarray, name: str = "hydrostatic_stiffness") -> xr.Dataset:
    """Attach a 6x6 matrix (WAMIT convention, rows = influenced DOF) to the dataset."""
    out = ds.copy()
    out[name] = xr.DataArray(np.asarray(C, float), dims=("influenced_dof", "radiating_dof"),
                             coords={"influenced_dof": list(DOF_NAMES), "radiating_dof": list(DOF_NAMES)})
    return out


def mean_drift(ds: xr.Dataset, mass_matrix: np.ndarray, stiffness_total: np.ndarray,
               damping_extra: np.ndarray | None = None) -> xr.Dataset:
    """Far-field (Maruo) mean drift force in surge, sway and yaw [N/m^2, N m/m^2 per
    unit wave amplitude squared] of the freely floating body.

    ``mass_matrix``: 6x6 rigid-body mass matrix about the reference point [kg, kg m,
    kg m^2]; ``stiffness_total``: hydrostatic + gravity + mooring stiffness [WAMIT
    convention]; the RAO solves (-omega^2 (M + A) - i omega B + C) X = F_exc (Capytaine
    convention). Needs the Kochin functions (``solve(..., kochin_theta=...)``).
    """
    _cpt()
    from capytaine.post_pro.mean_drift_force import far_field_mean_drift_force
    from capytaine.post_pro.rao import rao

    fin = ds.sel(omega=[w for w in ds.omega.values if np.isfinite(w) and w > 0])
    fin = with_stiffness(with_stiffness(fin, mass_matrix, "inertia_matrix"), stiffness_total)
    X = rao(fin, dissipation=damping_extra)
    return far_field_mean_drift_force(X, fin)


def mean_drift_fixed(ds: xr.Dataset) -> xr.Dataset:
    """Far-field (Maruo) mean drift of the body held fixed (motion RAO = 0): only the
    diffraction Kochin function enters. Same units and convention as :func:`mean_drift`."""
    _cpt()
    from capytaine.post_pro.mean_drift_force import far_field_mean_drift_force

    fin = ds.sel(omega=[w for w in ds.omega.values if np.isfinite(w) and w > 0])
    X = xr.zeros_like(fin["excitation_force"].rename(influenced_dof="radiating_dof"))
    return far_field_mean_drift_force(X, fin)


def write_wamit(ds: xr.Dataset, root: str | Path, stiffness: np.ndarray, drift: xr.Dataset | None = None) -> list[Path]:
    """Write ``root.1``, ``root.3``, ``root.hst`` (and ``root.8`` if ``drift``) with
    Capytaine's WAMIT exporter; ``stiffness`` is the 6x6 hydrostatic matrix [SI, WAMIT
    convention] to put in ``.hst``. Returns the paths written."""
    _cpt()
    from capytaine.io import wamit as cw
    from capytaine.post_pro.mean_drift_force import _merge_far_field_mean_drift_variables

    missing = [d for d in DOF_NAMES if d not in ds["radiating_dof"].values]
    if missing:
        raise ValueError(f"WAMIT files need all six rigid-body DOFs; the BEM run lacks {missing}")
    root = Path(root)
    root.parent.mkdir(parents=True, exist_ok=True)
    ds = with_stiffness(ds, stiffness)
    cw.check_dataset_ready_for_export(ds)
    paths = [root.with_name(root.name + ext) for ext in (".1", ".3", ".hst")]
    cw.export_wamit_1(ds, str(paths[0]))
    cw.export_wamit_3(ds, str(paths[1]))
    cw.export_wamit_hst(ds, str(paths[2]))
    if drift is not None:
        p8 = root.with_name(root.name + ".8")
        merged = _merge_far_field_mean_drift_variables(drift)["drift_force"]
        # keep the unidirectional (mean drift) entries only: the exporter skips NaN, and
        # the bidirectional pairs would make the file |headings| times larger
        same = merged.wave_direction_k == merged.wave_direction_l
        merged = merged.where(same)
        merged = merged.assign_coords(rho=ds["rho"].item(), g=ds["g"].item(), period=ds["period"].sel(omega=merged.omega))
        cw._export_wamit_mean_drift(merged, str(p8))
        paths.append(p8)
    return paths


def run_bem(mesh_path: str | Path, out_root: str | Path, omegas: Sequence[float], headings_deg: Sequence[float] = (0.0,),
            ref: Sequence[float] = (0.0, 0.0, 0.0), rho: float = RHO_SEAWATER, g: float = G_STANDARD,
            water_depth: float = np.inf, lid: bool = True, mass: float | None = None, cog: Sequence[float] | None = None,
            inertia_cog: np.ndarray | None = None, mooring_stiffness: np.ndarray | None = None,
            drift: bool = False, n_theta_kochin: int = 72, hydrostatics_mesh: str | Path | None = None,
            symmetric_xz: bool = False, progress: bool = True) -> list[Path]:
    """CLI entry: BEM coefficients of the hull in ``mesh_path`` -> WAMIT files at ``out_root``.

    ``omegas`` [rad/s] (finite, positive; the 0 and infinity limits are added),
    ``headings_deg`` [deg], ``ref`` [m] reference point (body coordinates) about which
    all coefficients are given, ``water_depth`` [m] (``inf`` = deep water). With
    ``drift`` the mean drift ``.8`` is written too, which needs ``mass`` [kg], ``cog``
    [m] and ``inertia_cog`` (3x3 about the CoG, kg m^2) for the body motions, plus an
    optional 6x6 ``mooring_stiffness`` [WAMIT convention]. ``hydrostatics_mesh``: a finer
    mesh of the same hull for the ``.hst`` and the drift's restoring matrix (hydrostatics
    need no panel-size limit, so they can use many more sides per circle than the BEM
    mesh). ``symmetric_xz``: use the hull's x-z mirror symmetry (:func:`capytaine_body`).
    Returns the written paths.
    """
    mesh = load_mesh(mesh_path)
    hs_mesh = mesh if hydrostatics_mesh is None else load_mesh(hydrostatics_mesh)
    hs_src = str(mesh_path if hydrostatics_mesh is None else hydrostatics_mesh)
    hs = hydrostatics(hs_mesh, ref=ref, rho=rho, g=g, source=hs_src)
    body = capytaine_body(mesh, ref=ref, lid=lid, name=Path(mesh_path).stem, source=str(mesh_path), symmetric_xz=symmetric_xz)
    theta = None
    if drift:
        if mass is None or cog is None or inertia_cog is None:
            raise ValueError("mean drift needs the body's mass, cog and inertia_cog (its motions enter the far-field drift)")
        # Kochin angles: a grid through 0 and 2 pi (Capytaine integrates over [0, 2 pi])
        # extended to cover every heading in [-pi, 2 pi] strictly inside it
        dth = 2 * np.pi / n_theta_kochin
        theta = dth * np.arange(-(n_theta_kochin // 2) - 2, n_theta_kochin + 3)
        b = np.radians(np.asarray(headings_deg, float))
        if np.any(b <= theta[0]) or np.any(b >= theta[-1]):
            raise ValueError("mean drift: headings must lie in [-180, 360) deg")
    ds = solve(body, omegas, headings_deg, rho, g, water_depth, kochin_theta=theta, progress=progress)
    dr = None
    if drift:
        hs_g = hydrostatics(hs_mesh, ref=ref, mass=mass, cog=cog, rho=rho, g=g, source=hs_src)
        K = hs_g.stiffness + (np.zeros((6, 6)) if mooring_stiffness is None else np.asarray(mooring_stiffness, float))
        dr = mean_drift(ds, rigid_body_mass(mass, np.asarray(cog, float) - np.asarray(ref, float), inertia_cog), K)
    return write_wamit(ds, out_root, hs.stiffness, dr)


# ---------------------------------------------------------------------------------
# Command line (wired into ``fowtbench`` by fowtbench.cli)
# ---------------------------------------------------------------------------------


def add_arguments(parser) -> None:
    """Arguments of ``fowtbench bem MESH OUT_ROOT --omegas ... [--headings ...] ...``."""
    parser.add_argument("mesh", help="closed hull mesh (any format trimesh reads), body frame, metres")
    parser.add_argument("out_root", help="output root: writes OUT_ROOT.1 .3 .hst (and .8 with --drift)")
    parser.add_argument("--omegas", required=True, help="frequencies [rad/s]: comma list, or start:stop:step")
    parser.add_argument("--headings", default="0", help="wave headings [deg]: comma list, or start:stop:step (default 0)")
    parser.add_argument("--ref", default="0,0,0", help="reference point x,y,z in body coordinates [m]")
    parser.add_argument("--rho", type=float, default=RHO_SEAWATER)
    parser.add_argument("--g", type=float, default=G_STANDARD)
    parser.add_argument("--depth", type=float, default=np.inf, help="water depth [m] (default: deep water)")
    parser.add_argument("--no-lid", action="store_true", help="no interior lid (irregular frequencies not removed)")
    parser.add_argument("--drift", action="store_true", help="also the far-field mean drift (.8); needs --mass --cog --inertia")
    parser.add_argument("--mass", type=float, default=None, help="body mass [kg] (for the drift's body motions)")
    parser.add_argument("--cog", default=None, help="centre of gravity x,y,z [m], body coordinates")
    parser.add_argument("--inertia", default=None, help="Ixx,Iyy,Izz[,Ixy,Ixz,Iyz] about the CoG [kg m^2]")
    parser.add_argument("--hydrostatics-mesh", default=None, help="finer mesh of the same hull for the .hst")
    parser.add_argument("--symmetric-xz", action="store_true", help="hull symmetric about the x-z plane: solve on half")


def parse_range(text: str, option: str) -> np.ndarray:
    """``"0.1,0.2"`` or ``"0.05:1.6:0.05"`` (inclusive stop) -> array; clear errors."""
    from .mesh_hydrostatics import parse_numbers

    text = str(text).strip()
    if ":" in text:
        a, b, c = parse_numbers(text.replace(":", ","), 3, option)
        if c <= 0 or b < a:
            raise ValueError(f"{option}: start:stop:step needs step > 0 and stop >= start, got {text!r}")
        return np.round(np.arange(a, b + 0.5 * c, c), 10)
    parts = text.split(",")
    return np.array(parse_numbers(text, len(parts), option))


def run_command(args) -> int:
    """Run the parsed ``fowtbench bem`` command; prints the files written."""
    from .mesh_hydrostatics import parse_numbers

    inertia = None
    if args.inertia is not None:
        n = len(str(args.inertia).split(","))
        if n not in (3, 6):
            raise ValueError("--inertia: give Ixx,Iyy,Izz or Ixx,Iyy,Izz,Ixy,Ixz,Iyz [kg m^2]")
        v = parse_numbers(args.inertia, n, "--inertia") + [0.0] * (6 - n)
        inertia = np.array([[v[0], v[3], v[4]], [v[3], v[1], v[5]], [v[4], v[5], v[2]]])
    paths = run_bem(args.mesh, args.out_root, parse_range(args.omegas, "--omegas"), parse_range(args.headings, "--headings"),
                    ref=parse_numbers(args.ref, 3, "--ref"), rho=args.rho, g=args.g, water_depth=args.depth,
                    lid=not args.no_lid, mass=args.mass, cog=None if args.cog is None else parse_numbers(args.cog, 3, "--cog"),
                    inertia_cog=inertia, drift=args.drift, hydrostatics_mesh=args.hydrostatics_mesh,
                    symmetric_xz=args.symmetric_xz)
    for p in paths:
        print(p)
    return 0


def add_command(parser) -> None:
    """Register ``fowtbench bem`` on its subparser (fowtbench.cli COMMANDS entry
    ``"bem": "fowtbench.hydro.panel_bem:add_command"``)."""
    add_arguments(parser)
    parser.set_defaults(func=run_command)
