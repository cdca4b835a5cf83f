"""Linear hydrodynamic coefficients of the OC3-Hywind spar used in cases/nrel5mw_oc3spar.toml.

Run: ``python cases/derive_oc3_linear_hydro.py``. Geometry: Jonkman (2010), NREL/TP-500-47535,
Table 2-1: draft 120 m, diameter 6.5 m from the SWL to 4 m depth, linear taper to 9.4 m at
12 m depth, 9.4 m below. Displaced volume and the centre of buoyancy are integrated from it
(published: 8,029 m^3). The case uses the infinite-frequency added mass computed by
Capytaine on the project's spar mesh (meshes/oc3_hywind.ply, 4,128 immersed panels, deep
water; about 20 s); for comparison the script also prints slender-body strip theory (added-mass coefficient 1 of
a circular section, rho pi r^2 per unit length, G. K. Batchelor, 1967) about the reference
point at the SWL: A11 = A22 = rho pi int r^2 dz, A15 = -A24 = rho pi int r^2 z dz,
A44 = A55 = rho pi int r^2 z^2 dz; heave: half the added mass of a disc of the base radius
in unbounded fluid, (8/3) rho a^3 / 2. The hydrostatic restoring C33 and C44 = C55 are the
published ones (Jonkman 2010, section 5: 332,940 N/m and -4,999,180,000 N m/rad).
"""
import numpy as np

RHO = 1025.0
z = np.linspace(-120.0, 0.0, 120001)
d = np.where(z > -4.0, 6.5, np.where(z > -12.0, 6.5 + (9.4 - 6.5) * (-4.0 - z) / 8.0, 9.4))
r2 = (d / 2) ** 2
V = np.pi * np.trapezoid(r2, z)
zb = np.pi * np.trapezoid(r2 * z, z) / V
A11 = RHO * np.pi * np.trapezoid(r2, z)
A15 = RHO * np.pi * np.trapezoid(r2 * z, z)
A55 = RHO * np.pi * np.trapezoid(r2 * z**2, z)
A33 = 4.0 / 3.0 * RHO * 4.7**3

def bem_infinite_frequency_added_mass():
    """A-infinity about the SWL from Capytaine on meshes/oc3_hywind.ply (fowtbench.hydro.panel_bem)."""
    from pathlib import Path

    import trimesh

    from fowtbench.hydro.panel_bem import _cpt, capytaine_body

    cpt = _cpt()
    mesh = trimesh.load(Path(__file__).parents[1] / "meshes" / "oc3_hywind.ply")
    body = capytaine_body(mesh, lid=False)
    solver = cpt.BEMSolver()
    res = [solver.solve(cpt.RadiationProblem(body=body, radiating_dof=d, omega=np.inf, rho=RHO, water_depth=np.inf))
           for d in ("Surge", "Heave", "Pitch", "Yaw")]
    return cpt.assemble_dataset(res)["added_mass"].squeeze()


if __name__ == "__main__":
    print(f"displaced_volume = {V:.1f}\ncob z = {zb:.4f}")
    print("strip theory:")
    print(f"  A11 = A22 = {A11:.6e}\n  A15 = -A24 = {A15:.6e}\n  A44 = A55 = {A55:.6e}\n  A33 = {A33:.6e}")
    A = bem_infinite_frequency_added_mass()
    print("Capytaine (used in the case):")
    for i in ("Surge", "Heave", "Pitch"):
        print("  " + "  ".join(f"A[{i},{j}] = {float(A.sel(influenced_dof=i, radiating_dof=j)):.6e}"
                               for j in ("Surge", "Heave", "Pitch")))
