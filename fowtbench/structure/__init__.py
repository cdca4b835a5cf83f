"""Structure package: SubDyn-like frame FE, Craig-Bampton reduction, TP reaction loads
(original, pre-v4 and v4 floating corrections) and ElastoDyn-style tower modes.

Shared by the two dynamics formulations (README, "Architecture": physics is shared):

* :mod:`.fem` -- ``Frame`` (joints, members, sections, point masses, interface and
  reaction joints) -> ``assemble(frame) -> FEModel``: node coordinates ``nodes``,
  ``dof_map`` / ``cdof_map`` (node -> DOF indices, 6 per node ``[ux, uy, uz, rx, ry, rz]``),
  unconstrained ``M_full, K_full``, rigid-link elimination ``T_c``, constrained ``M, K``
  (supports free; ``fixed`` lists the reaction DOFs), ``gravity_load``, ``nodal_load``,
  ``rigid_field``, ``eigen``; ``rigid_body_properties(frame)`` from the geometry alone.
* :mod:`.craig_bampton` -- ``reduce(fe, n_modes, Damping) -> CraigBampton`` with the paper's
  Phi_R, Phi_m, M_BB, M_Bm, K_BB, K_mm, C_BB, C_mm, T_I (Wang & Jonkman, DeepWind 2025,
  slide 10), the rigid-body properties read from M_BB (mass, r_PG, I_BB), the CB basis.
* :mod:`.reaction` -- ``reaction_load(cb, form, TPMotion, q, qd, F_ext)`` for
  ``form in ("original", "pre_v4", "v4")`` (slides 11-12), split as F = wrench - mass @ acc;
  ``modal_acceleration`` (the modal EoM); ``rigid_body_reaction`` (Newton-Euler reference).
* :mod:`.tower` -- ``tower_modes(TowerDefinition) -> TowerModes``: FA/SS modes 1-2 of the
  clamped tower with its top body, fitted to ElastoDyn's polynomials, with generalised
  mass, stiffness, gravity stiffness and axial-reduction integrals.
* :mod:`.config` -- the ``[tower]`` and ``[substructure]`` case sections (data in
  ``cases/structures/``).
"""
