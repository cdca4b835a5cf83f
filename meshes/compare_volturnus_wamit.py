"""Cross-model check: Capytaine on the VolturnUS-S mesh (made here from Allen et al. 2020
dimensions) against the WAMIT coefficients of the real IEA-15/VolturnUS-S OpenFAST deck
(../shared/data/iea15-volturnus-s/HydroData).

    python meshes/compare_volturnus_wamit.py [--omegas 0.2,0.4,...] [--out DIR]

Writes ``volturnus_capytaine_vs_wamit.json`` (relative differences of the diagonal added
mass and damping and of the excitation magnitudes at heading 0, per frequency) and a
figure ``volturnus_capytaine_vs_wamit.png`` to DIR (default meshes/wamit). The two
models differ in more than the solver: the WAMIT panel model's exact geometry is not
published with the deck, so differences of a few per cent in the coefficients and
larger ones near the zeros of an excitation component (where it changes sign) are
expected; the comparison shows how close a mesh from published dimensions gets.
Runtime: about a minute per frequency on one core.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(REPO))

from fowtbench import meshes  # noqa: E402
from fowtbench.hydro import panel_bem as bem, wamit  # noqa: E402

DECK = REPO.parent / "shared" / "data" / "iea15-volturnus-s"
RHO, G, DEPTH = 1025.0, 9.80665, 200.0  # SeaState: default density, 200 m depth


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--omegas", default="0.2,0.3,0.4,0.5,0.6,0.8,1.0,1.2", help="rad/s, comma separated")
    ap.add_argument("--out", default=str(HERE / "wamit"))
    args = ap.parse_args()
    w = np.array([float(v) for v in args.omegas.split(",")])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    body = bem.capytaine_body(meshes.volturnus_s(n_theta=24, max_edge=4.0), symmetric_xz=True)
    ds = bem.solve(body, w, [0.0], RHO, G, water_depth=DEPTH, limits=False)
    ref = wamit.read_wamit_set(DECK / "HydroData" / "IEA-15-240-RWT-UMaineSemi", RHO, G)
    names = list(bem.DOF_NAMES)
    res: dict = {"omega": w.tolist(), "panels": int(body.mesh.nb_faces), "water_depth": DEPTH}
    fig, axes = plt.subplots(3, 3, figsize=(12, 9), sharex=True)
    for col, i in enumerate((0, 2, 4)):
        a_c = ds.added_mass.sel(influenced_dof=names[i], radiating_dof=names[i]).values
        b_c = ds.radiation_damping.sel(influenced_dof=names[i], radiating_dof=names[i]).values
        x_c = np.abs(ds.excitation_force.sel(influenced_dof=names[i], wave_direction=0.0).values)
        rad = ref.radiation.sel(i=wamit.DOFS[i], j=wamit.DOFS[i])
        a_w, b_w = rad.added_mass, rad.damping
        x_w = np.abs(ref.excitation.sel(dof=wamit.DOFS[i], heading=0.0))
        for row, (lab, c, r) in enumerate((("A", a_c, a_w), ("B", b_c, b_w), ("|X|", x_c, x_w))):
            key = f"{lab.strip('|')}{i + 1}{i + 1}" if lab != "|X|" else f"X{i + 1}"
            res[key + "_rel_diff"] = (c / r.interp(omega=w).values - 1).tolist()
            ax = axes[row, col]
            ax.plot(r.omega, r.values, "k-", label="WAMIT (deck)")
            ax.plot(w, c, "o", label=f"Capytaine ({body.mesh.nb_faces} panels)")
            ax.set_title(f"{lab} {names[i]}")
            ax.set_xlim(0, w.max() * 1.1)
    axes[0, 0].legend()
    for ax in axes[-1]:
        ax.set_xlabel("omega [rad/s]")
    fig.tight_layout()
    fig.savefig(out / "volturnus_capytaine_vs_wamit.png", dpi=90)
    (out / "volturnus_capytaine_vs_wamit.json").write_text(json.dumps(res, indent=2))
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
