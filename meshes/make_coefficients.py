"""Regenerate the hydrodynamic coefficient files shipped in meshes/wamit/ (Capytaine BEM).

    python meshes/make_coefficients.py [--quick]

For each case listed in CASES: builds the hull's BEM-resolution mesh from its published
dimensions (``fowtbench.meshes``; written next to the hydrostatics mesh as
``meshes/<hull>_bem.ply``), reads rho, g, water depth, the rigid-body mass properties and
the linear mooring stiffness from the case file (they set the body motions that enter
the far-field mean drift), and runs ``fowtbench.hydro.panel_bem.run_bem``. Output:
``meshes/wamit/<hull>.1 .3 .hst .8`` (WAMIT formats, ULEN = 1, about the platform
reference point at the still-water level; ``.hst`` from the finer hydrostatics mesh
``meshes/<hull>.ply``, without gravity terms). ``--quick`` runs a coarse check (few
frequencies) into a temporary folder instead.

The hull is mirror-symmetric about the x-z plane and is solved as such (half the panels).
Runtime: about 30 min on a shared 2-core machine (OC4: 2.9k panels, 200 m depth).
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import tomllib
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(REPO))

from fowtbench import meshes  # noqa: E402
from fowtbench.hydro.panel_bem import run_bem  # noqa: E402

#: case file -> (hull name, BEM mesh builder). Panels <= 4 m: six per wavelength up to
#: omega = 1.6 rad/s (lambda = 24 m).
CASES = {
    "benchmarks/oc4semi_rigid.toml": ("oc4_deepcwind", lambda: meshes.oc4_deepcwind(n_theta=24, max_edge=4.0, n_theta_brace=8)),
}
OMEGAS = np.round(np.arange(0.05, 1.6001, 0.05), 4)  # rad/s
HEADINGS = np.arange(-180.0, 180.1, 30.0)  # deg


def case_inputs(path: Path) -> dict:
    c = tomllib.loads(path.read_text())
    env, plat = c["environment"], c["platform"]
    K = np.asarray(c["mooring"]["stiffness"], float) if "mooring" in c and "stiffness" in c["mooring"] else None
    return dict(rho=float(env["rho"]), g=float(env["g"]), water_depth=float(env.get("water_depth", np.inf)),
                mass=float(plat["mass"]), cog=np.asarray(plat["cm"], float), inertia_cog=np.asarray(plat["inertia"], float),
                mooring_stiffness=K)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="coarse check run into a temporary folder")
    args = ap.parse_args()
    out_dir = Path(tempfile.mkdtemp()) if args.quick else HERE / "wamit"
    for case_file, (hull, build) in CASES.items():
        mesh = build()
        mesh_path = HERE / f"{hull}_bem.ply"
        if not args.quick:
            mesh.export(mesh_path, file_type="ply", encoding="binary")
        else:
            mesh_path = out_dir / f"{hull}_bem.ply"
            mesh.export(mesh_path, file_type="ply", encoding="binary")
        inp = case_inputs(REPO / "cases" / case_file)
        omegas = OMEGAS[::8] if args.quick else OMEGAS
        heads = HEADINGS[::3] if args.quick else HEADINGS
        paths = run_bem(mesh_path, out_dir / hull, omegas, heads, drift=True, hydrostatics_mesh=HERE / f"{hull}.ply",
                        symmetric_xz=True, **inp)
        print(case_file, "->", ", ".join(str(p) for p in paths))


if __name__ == "__main__":
    main()
