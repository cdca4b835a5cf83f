"""SubDyn-like linear frame finite-element model.

Wang & Jonkman, DeepWind 2025, slide 10: "SubDyn is a linear-frame finite-element solver";
its EoM ``M U'' + C U' + K U = F`` partitioned into boundary (R) and interior (L) DOFs.
This module builds M and K; :mod:`fowtbench.structure.craig_bampton` partitions and
reduces them.

Model (all in the substructure's reference configuration, coordinates in the earth
frame at rest, which is also the body frame of the Guyan (rigid-body) motion):

* joints with ids and coordinates [m];
* members between two joints: ``kind = "beam"`` (Euler-Bernoulli or Timoshenko, split
  into ``n_elements`` elements, section properties linearly interpolated from the
  sections at the two ends, evaluated at each element's midpoint as SubDyn does) or
  ``kind = "rigid"`` (rigid link, optional mass per length as a uniform rigid rod);
* concentrated masses at joints (mass, centre-of-mass offset, inertia about the CM);
* interface joints, rigidly attached to the transition-piece (TP) reference point;
* reaction joints (bottom-fixed structures) with per-DOF fixity.

The assembled :class:`FEModel` offers what two independent consumers need: node
coordinates, DOF maps, the unconstrained matrices, the rigid-link elimination matrix,
the constrained matrices, and rigid-body fields / nodal load vectors.

DOF order everywhere: node-major, ``[ux, uy, uz, rx, ry, rz]`` per node.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ..frames import spatial_transform
from ..modules import rigid_body_mass
from .beam import ELEMENT_TYPES, BeamProps, circular_tube, global_matrices

MEMBER_KINDS = ("beam", "rigid")


class FrameError(ValueError):
    """Bad frame topology or data. ``key`` names the offending item (e.g. ``members[2]``)."""

    def __init__(self, key: str, problem: str):
        self.key = key
        self.problem = problem
        super().__init__(f"[{key}] {problem}")


@dataclass(frozen=True)
class Section:
    """A member cross-section. ``kind = "circular"``: outer diameter D and wall thickness
    t [m] of material E, G [Pa], rho [kg/m^3] (SubDyn's circular beam property set);
    ``kind = "general"``: sectional properties given directly (``props``)."""

    name: str
    kind: str
    props: BeamProps
    D: float = 0.0
    t: float = 0.0
    E: float = 0.0
    G: float = 0.0
    rho: float = 0.0

    @staticmethod
    def circular(name: str, D: float, t: float, E: float, G: float, rho: float) -> "Section":
        if not (D > 0 and t > 0):
            raise FrameError(f"sections.{name}", f"diameter and wall thickness must be positive (D={D}, t={t})")
        if t > D / 2:
            raise FrameError(f"sections.{name}", f"wall thickness {t} exceeds the radius {D / 2}")
        if not (E > 0 and G > 0 and rho >= 0):
            raise FrameError(f"sections.{name}", "E and G must be positive and rho non-negative")
        if not (E / (2 * G) - 1.0 > -1.0 and E / (2 * G) - 1.0 < 0.5):
            raise FrameError(f"sections.{name}", f"E/G = {E / G:g} gives a Poisson ratio outside (-1, 0.5)")
        return Section(name, "circular", circular_tube(D, t, E, G, rho), D, t, E, G, rho)

    @staticmethod
    def general(name: str, props: BeamProps) -> "Section":
        p = props
        if min(p.EA, p.EIy, p.EIz, p.GJ, p.kGAy, p.kGAz) <= 0:
            raise FrameError(f"sections.{name}", "stiffness properties (EA, EIy, EIz, GJ, kGA) must be positive")
        if min(p.m, p.rho_Iy, p.rho_Iz, p.rho_J) < 0:
            raise FrameError(f"sections.{name}", "mass properties must not be negative")
        return Section(name, "general", props)


def interpolate_section(s1: Section, s2: Section, s: float) -> BeamProps:
    """Properties at fraction s in [0, 1] from the section s1 to s2 of a tapered member.

    Two circular sections of the same material: D and t are interpolated linearly (a
    conical tube, as SubDyn's tapered members); otherwise every property is.
    """
    if s1.kind == s2.kind == "circular" and (s1.E, s1.G, s1.rho) == (s2.E, s2.G, s2.rho):
        return circular_tube(s1.D + s * (s2.D - s1.D), s1.t + s * (s2.t - s1.t), s1.E, s1.G, s1.rho)
    a, b = s1.props.__dict__, s2.props.__dict__
    return BeamProps(**{k: a[k] + s * (b[k] - a[k]) for k in a})


@dataclass(frozen=True)
class Member:
    id: int
    joint1: int
    joint2: int
    kind: str = "beam"
    section1: Section | None = None
    section2: Section | None = None
    element_type: str = "euler_bernoulli"
    n_elements: int = 1
    orientation: np.ndarray | None = None  # vector in the local x-z plane (see beam.element_frame)
    rigid_mass_per_length: float = 0.0      # [kg/m] rigid links only


@dataclass(frozen=True)
class PointMass:
    """Concentrated mass at a joint: mass [kg], cm offset from the joint [m], inertia
    about its own CM [kg m^2] (3x3, global axes)."""

    joint: int
    mass: float
    cm: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))


@dataclass(frozen=True)
class Reaction:
    """Reaction (support) joint; ``fixed[i]`` True fixes DOF i of [ux, uy, uz, rx, ry, rz]."""

    joint: int
    fixed: tuple[bool, bool, bool, bool, bool, bool] = (True,) * 6


@dataclass(frozen=True)
class Frame:
    """A frame structure as described in the module docstring. ``tp_point``: the TP
    reference point [m]; ``interface``: ids of the joints rigidly attached to it."""

    joints: dict[int, np.ndarray]
    members: tuple[Member, ...]
    interface: tuple[int, ...]
    tp_point: np.ndarray
    masses: tuple[PointMass, ...] = ()
    reactions: tuple[Reaction, ...] = ()
    rotary_inertia: bool = True
    name: str = "frame"

    @property
    def floating(self) -> bool:
        return len(self.reactions) == 0


def validate_frame(f: Frame) -> None:
    """Reject bad topology and data with a :class:`FrameError` naming the item."""
    if not f.joints:
        raise FrameError("joints", "no joints")
    if not f.members:
        raise FrameError("members", "no members")
    pts = np.array(list(f.joints.values()), float)
    scale = max(float(np.ptp(pts, axis=0).max()), 1.0)
    used: set[int] = set()
    for i, m in enumerate(f.members):
        key = f"members[{i}]"
        for j in (m.joint1, m.joint2):
            if j not in f.joints:
                raise FrameError(key, f"member {m.id} refers to unknown joint {j}")
        if m.joint1 == m.joint2:
            raise FrameError(key, f"member {m.id} connects joint {m.joint1} to itself")
        L = float(np.linalg.norm(f.joints[m.joint2] - f.joints[m.joint1]))
        if L < 1e-9 * scale:
            raise FrameError(key, f"member {m.id} has zero length (joints {m.joint1} and {m.joint2} coincide)")
        if m.kind not in MEMBER_KINDS:
            raise FrameError(key, f"member kind {m.kind!r} is not supported (use one of {MEMBER_KINDS})")
        if m.kind == "beam":
            if m.section1 is None or m.section2 is None:
                raise FrameError(key, f"beam member {m.id} needs a section at both ends")
            if m.element_type not in ELEMENT_TYPES:
                raise FrameError(key, f"element type {m.element_type!r} is not supported (use one of {ELEMENT_TYPES})")
            if m.n_elements < 1:
                raise FrameError(key, f"n_elements must be >= 1, got {m.n_elements}")
        elif m.rigid_mass_per_length < 0:
            raise FrameError(key, "rigid-link mass per length must not be negative")
        used.update((m.joint1, m.joint2))
    for j in f.joints:
        if j not in used:
            raise FrameError(f"joints.{j}", f"joint {j} is dangling: no member connects to it")
    groups = connected_groups(f.joints, ((m.joint1, m.joint2) for m in f.members))
    if len(groups) > 1:
        parts = sorted((sorted(g) for g in groups), key=len)
        raise FrameError("members", f"structure is not connected: {len(groups)} separate parts, e.g. joints {parts[0]}")
    if not f.interface:
        raise FrameError("interface", "at least one interface joint (attached to the TP) is required")
    for j in f.interface:
        if j not in f.joints:
            raise FrameError("interface", f"unknown interface joint {j}")
    if len(set(f.interface)) != len(f.interface):
        raise FrameError("interface", "interface joints repeated")
    for i, r in enumerate(f.reactions):
        if r.joint not in f.joints:
            raise FrameError(f"reactions[{i}]", f"unknown reaction joint {r.joint}")
        if r.joint in f.interface:
            raise FrameError(f"reactions[{i}]", f"joint {r.joint} cannot be both a reaction and an interface joint")
        if not any(r.fixed):
            raise FrameError(f"reactions[{i}]", "a reaction joint must fix at least one DOF")
    for i, pm in enumerate(f.masses):
        if pm.joint not in f.joints:
            raise FrameError(f"masses[{i}]", f"unknown joint {pm.joint}")
        if pm.mass < 0:
            raise FrameError(f"masses[{i}]", f"mass must not be negative, got {pm.mass}")
        ev = np.linalg.eigvalsh(0.5 * (pm.inertia + pm.inertia.T))
        if ev.min() < -1e-9 * max(abs(ev).max(), 1.0):
            raise FrameError(f"masses[{i}]", "inertia must be positive semi-definite")


@dataclass(frozen=True)
class Element:
    node1: int
    node2: int
    member: int          # member id
    kind: str            # "beam" | "rigid"
    props: BeamProps | None
    element_type: str | None


@dataclass
class FEModel:
    """Assembled frame model.

    nodes (nn, 3) [m] reference coordinates; node_joint[n]: joint id or -1 (internal node);
    joint_node: joint id -> node; dof_map (nn, 6): indices into the unconstrained vector
    (``dof_map[n, k] = 6 n + k``); M_full, K_full (6nn x 6nn): unconstrained (rigid links
    not applied, supports free); master[n]: the independent node that node n follows
    (itself if independent); T_c (6nn x nc): rigid-link elimination, U_full = T_c U_c;
    cdof_map (nn, 6): constrained-vector index of each independent node's DOF (-1 for
    slave nodes); M, K (nc x nc) = T_c^T (M_full, K_full) T_c, supports free;
    fixed: constrained indices fixed by reactions; interface_nodes: independent nodes
    of the interface joints; tp_point [m].
    """

    frame: Frame
    nodes: np.ndarray
    node_joint: np.ndarray
    joint_node: dict[int, int]
    elements: list[Element]
    dof_map: np.ndarray
    M_full: np.ndarray
    K_full: np.ndarray
    master: np.ndarray
    T_c: np.ndarray
    cdof_map: np.ndarray
    M: np.ndarray
    K: np.ndarray
    fixed: np.ndarray
    interface_nodes: tuple[int, ...]
    tp_point: np.ndarray

    @property
    def n_nodes(self) -> int:
        return len(self.nodes)

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    @property
    def independent_nodes(self) -> np.ndarray:
        return np.flatnonzero(self.cdof_map[:, 0] >= 0)

    @property
    def free(self) -> np.ndarray:
        """Constrained indices not fixed by reactions."""
        return np.setdiff1d(np.arange(self.n_dof), self.fixed)

    def rigid_field(self, twist: Sequence[float], point: Sequence[float] | None = None) -> np.ndarray:
        """Constrained DOF vector of a small rigid-body displacement ``[u; theta]`` of the
        point ``point`` (default the TP point): each independent node gets
        ``[u + theta x (x_n - point); theta]``."""
        p = self.tp_point if point is None else np.asarray(point, float)
        tw = np.asarray(twist, float)
        U = np.zeros(self.n_dof)
        for n in self.independent_nodes:
            U[self.cdof_map[n]] = spatial_transform(self.nodes[n] - p) @ tw
        return U

    def gravity_load(self, g_vec: Sequence[float]) -> np.ndarray:
        """Consistent self-weight load vector (constrained DOFs) for the gravity
        acceleration vector g_vec [m/s^2] in the model axes: ``M @ rigid translation``.
        With consistent mass this is exactly the distributed weight's consistent load."""
        return self.M @ self.rigid_field(np.concatenate([np.asarray(g_vec, float), np.zeros(3)]))

    def nodal_load(self, loads: dict[int, Sequence[float]]) -> np.ndarray:
        """Constrained load vector from wrenches ``{node: [F, M]}`` at any nodes (loads on
        rigid-link slaves are moved to their masters through T_c^T)."""
        F = np.zeros(6 * self.n_nodes)
        for n, w in loads.items():
            F[self.dof_map[n]] += np.asarray(w, float)
        return self.T_c.T @ F

    def expand(self, U_c: np.ndarray) -> np.ndarray:
        """All-node DOF vector(s) (6nn, ...) from constrained vector(s)."""
        return self.T_c @ U_c

    def eigen(self, n: int | None = None, fixed: bool = True, dofs: np.ndarray | None = None
              ) -> tuple[np.ndarray, np.ndarray]:
        """Eigenfrequencies [Hz] and mode shapes (constrained DOFs, mass-normalised) of the
        full FE model, with the reaction DOFs fixed (``fixed=True``) or all free; or, if
        ``dofs`` is given, of the model restricted to those constrained DOFs (all others
        held at zero)."""
        from scipy.linalg import eigh

        if dofs is not None:
            idx = np.asarray(dofs, int)
        else:
            idx = self.free if fixed else np.arange(self.n_dof)
        k = len(idx) if n is None else min(n, len(idx))
        Kr, Mr = self.K[np.ix_(idx, idx)], self.M[np.ix_(idx, idx)]
        # Solve the inverse problem M v = mu (K + s M) v, mu = 1 / (w^2 + s), for the k largest
        # mu. The direct problem K v = w^2 M v loses eps * w_max^2 / w^2 of relative accuracy
        # (w_max of short stiff elements is huge: ~1e-8 for a semi's first modes); this one
        # keeps ~eps * (w_k / w_1)^2, and it also copes with massless DOFs (mu = 0). The
        # shift s is the k-th eigenvalue estimated from a cheap first pass.
        try:
            w2_est = eigh(Kr, Mr, eigvals_only=True, subset_by_index=[0, k - 1], driver="gvx")
            s = max(float(w2_est[-1]), 1e-12 * np.trace(Kr) / max(np.trace(Mr), 1e-300))
        except np.linalg.LinAlgError:
            s = 1e-3 * np.trace(Kr) / max(np.trace(Mr), 1e-300)
        n = len(idx)
        mu, V = eigh(Mr, Kr + s * Mr, subset_by_index=[n - k, n - 1], driver="gvx")
        keep = mu > 1e-12 * mu.max()  # drop massless (infinite-frequency) modes
        mu, V = mu[keep][::-1], V[:, keep][:, ::-1]
        w2 = 1.0 / mu - s
        V = V / np.sqrt(np.einsum("ik,ij,jk->k", V, Mr, V))
        k = len(w2)
        Phi = np.zeros((self.n_dof, k))
        Phi[idx] = V
        return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi), Phi


def connected_groups(joints, links) -> list[list[int]]:
    """The joints split into the groups that ``links`` (joint pairs) connect, each group in
    the joints' order (union-find with path halving)."""
    parent = {j: j for j in joints}

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b in links:
        parent[find(a)] = find(b)
    groups: dict[int, list[int]] = {}
    for j in joints:
        groups.setdefault(find(j), []).append(j)
    return list(groups.values())


def _rigid_groups(frame: Frame) -> dict[int, int]:
    """joint -> master joint of its rigid-link group. The master is the group's
    reaction joint if it has one, else its interface joint, else its lowest id."""
    groups = connected_groups(frame.joints, ((m.joint1, m.joint2) for m in frame.members if m.kind == "rigid"))
    reaction_joints = {r.joint for r in frame.reactions}
    master: dict[int, int] = {}
    for members in groups:
        rj = [j for j in members if j in reaction_joints]
        ij = [j for j in members if j in frame.interface]
        if len(rj) > 1:
            raise FrameError("reactions", f"reaction joints {sorted(rj)} are rigidly linked to each other")
        if rj and ij:
            raise FrameError("interface", f"interface joint {ij[0]} is rigidly linked to reaction joint {rj[0]}")
        m = rj[0] if rj else (min(ij) if ij else min(members))
        for j in members:
            master[j] = m
    return master


def assemble(frame: Frame) -> FEModel:
    """Mesh and assemble a :class:`Frame` (validated first)."""
    validate_frame(frame)
    joint_ids = sorted(frame.joints)
    nodes = [np.asarray(frame.joints[j], float) for j in joint_ids]
    node_joint = list(joint_ids)
    joint_node = {j: i for i, j in enumerate(joint_ids)}
    elements: list[Element] = []
    for m in frame.members:
        p1, p2 = np.asarray(frame.joints[m.joint1], float), np.asarray(frame.joints[m.joint2], float)
        if m.kind == "rigid":
            elements.append(Element(joint_node[m.joint1], joint_node[m.joint2], m.id, "rigid", None, None))
            continue
        chain = [joint_node[m.joint1]]
        for k in range(1, m.n_elements):
            nodes.append(p1 + (p2 - p1) * k / m.n_elements)
            node_joint.append(-1)
            chain.append(len(nodes) - 1)
        chain.append(joint_node[m.joint2])
        for k in range(m.n_elements):
            s_mid = (k + 0.5) / m.n_elements
            props = interpolate_section(m.section1, m.section2, s_mid)
            elements.append(Element(chain[k], chain[k + 1], m.id, "beam", props, m.element_type))
    X = np.array(nodes)
    nn = len(X)
    dof_map = np.arange(6 * nn).reshape(nn, 6)
    Mf = np.zeros((6 * nn, 6 * nn))
    Kf = np.zeros((6 * nn, 6 * nn))
    orient = {m.id: m.orientation for m in frame.members}
    for e in elements:
        if e.kind != "beam":
            continue
        Ke, Me = global_matrices(X[e.node1], X[e.node2], e.props, e.element_type, frame.rotary_inertia,
                                 orient[e.member])
        idx = np.concatenate([dof_map[e.node1], dof_map[e.node2]])
        Kf[np.ix_(idx, idx)] += Ke
        Mf[np.ix_(idx, idx)] += Me
    # rigid-link mass: a uniform rigid rod, exact as a rigid body on node 1
    for m in frame.members:
        if m.kind == "rigid" and m.rigid_mass_per_length > 0:
            p1, p2 = np.asarray(frame.joints[m.joint1], float), np.asarray(frame.joints[m.joint2], float)
            L = float(np.linalg.norm(p2 - p1))
            e = (p2 - p1) / L
            mass = m.rigid_mass_per_length * L
            Icm = mass * L * L / 12.0 * (np.eye(3) - np.outer(e, e))
            idx = dof_map[joint_node[m.joint1]]
            Mf[np.ix_(idx, idx)] += rigid_body_mass(mass, 0.5 * (p2 - p1), Icm)
    for pm in frame.masses:
        idx = dof_map[joint_node[pm.joint]]
        Mf[np.ix_(idx, idx)] += rigid_body_mass(pm.mass, pm.cm, pm.inertia)
    # rigid-link elimination
    master_joint = _rigid_groups(frame)
    master = np.arange(nn)
    for j, mj in master_joint.items():
        master[joint_node[j]] = joint_node[mj]
    indep = np.flatnonzero(master == np.arange(nn))
    cdof_map = -np.ones((nn, 6), int)
    for k, n in enumerate(indep):
        cdof_map[n] = 6 * k + np.arange(6)
    nc = 6 * len(indep)
    T_c = np.zeros((6 * nn, nc))
    for n in range(nn):
        mn = master[n]
        T_c[np.ix_(dof_map[n], cdof_map[mn])] = spatial_transform(X[n] - X[mn])
    M = T_c.T @ Mf @ T_c
    K = T_c.T @ Kf @ T_c
    fixed = []
    for r in frame.reactions:
        n = joint_node[r.joint]
        fixed.extend(int(cdof_map[n, k]) for k in range(6) if r.fixed[k])
    iface = tuple(dict.fromkeys(int(master[joint_node[j]]) for j in frame.interface))
    return FEModel(frame, X, np.array(node_joint), joint_node, elements, dof_map, Mf, Kf, master, T_c, cdof_map,
                   0.5 * (M + M.T), 0.5 * (K + K.T), np.array(sorted(fixed), int), iface,
                   np.asarray(frame.tp_point, float))


def rigid_body_properties(frame: Frame, point: Sequence[float] | None = None) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass [kg], centre of mass [m] and inertia about ``point`` [kg m^2] (default the TP
    point) of the frame, computed directly from the geometry, independently of the FE
    matrices: each beam element is a straight rod of its mass per length with its
    rotary inertia (rho_Iy, rho_Iz, rho_J per length in its local axes), each rigid
    link a uniform rod, each point mass its own rigid body."""
    from .beam import element_frame

    p = np.asarray(frame.tp_point if point is None else point, float)
    fe_like = _mesh_only(frame)
    m_tot, s1, J = 0.0, np.zeros(3), np.zeros((3, 3))

    def add(mass, c, Icm):
        nonlocal m_tot, s1, J
        r = c - p
        m_tot += mass
        s1 = s1 + mass * r
        J = J + Icm + mass * (r @ r * np.eye(3) - np.outer(r, r))

    for (x1, x2, props, ref) in fe_like:
        L = float(np.linalg.norm(x2 - x1))
        lam = element_frame(x1, x2, ref)
        e = lam[0]
        mass = props.m * L
        I_rod = mass * L * L / 12.0 * (np.eye(3) - np.outer(e, e))
        rot = [props.rho_J, props.rho_Iy, props.rho_Iz] if frame.rotary_inertia else [props.rho_J, 0.0, 0.0]
        I_rod = I_rod + L * lam.T @ np.diag(rot) @ lam
        add(mass, 0.5 * (x1 + x2), I_rod)
    for m in frame.members:
        if m.kind == "rigid" and m.rigid_mass_per_length > 0:
            x1, x2 = np.asarray(frame.joints[m.joint1], float), np.asarray(frame.joints[m.joint2], float)
            L = float(np.linalg.norm(x2 - x1))
            e = (x2 - x1) / L
            mass = m.rigid_mass_per_length * L
            add(mass, 0.5 * (x1 + x2), mass * L * L / 12.0 * (np.eye(3) - np.outer(e, e)))
    for pm in frame.masses:
        add(pm.mass, np.asarray(frame.joints[pm.joint], float) + pm.cm, pm.inertia)
    return m_tot, p + s1 / m_tot, J


def _mesh_only(frame: Frame):
    out = []
    for m in frame.members:
        if m.kind != "beam":
            continue
        p1, p2 = np.asarray(frame.joints[m.joint1], float), np.asarray(frame.joints[m.joint2], float)
        for k in range(m.n_elements):
            props = interpolate_section(m.section1, m.section2, (k + 0.5) / m.n_elements)
            out.append((p1 + (p2 - p1) * k / m.n_elements, p1 + (p2 - p1) * (k + 1) / m.n_elements, props,
                        m.orientation))
    return out
