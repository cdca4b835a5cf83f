"""``[tower]`` and ``[substructure]`` case sections.

Either section may hold its data inline or point to a structure file with
``file = "structures/....toml"`` (relative to the case file) whose ``[tower]`` /
``[substructure]`` table is used as the base; any other key given next to ``file``
overrides the file's value (e.g. ``n_modes``). Errors name the file and key.

``[substructure]`` (SubDyn-like frame, see fem.py; lengths m, SI units)::

    tp_point = [0, 0, 10]          # TP reference point
    interface = [2]                # joints rigidly attached to the TP
    n_modes = 12                   # Craig-Bampton fixed-interface modes kept
    element_type = "euler_bernoulli" | "timoshenko"   # default for members
    n_elements = 4                 # default elements per member (SubDyn NDiv)
    rotary_inertia = true
    reaction_form = "v4"           # "original" | "pre_v4" | "v4" (reaction.py)
    load_module = false            # true: case.load_modules gets the SubDyn-like module (module.py)
    joints = [[id, x, y, z], ...]
    [substructure.sections.NAME]   kind = "circular": D, t, E, G, rho
                                   kind = "general": EA, EIy, EIz, GJ, kGAy, kGAz, m, rho_Iy, rho_Iz, rho_J
    [[substructure.members]]       id, joints = [j1, j2], kind = "beam" | "rigid",
                                   section (or sections = [s1, s2] tapered), element_type,
                                   n_elements, orientation = [x, y, z], mass_per_length (rigid)
    [[substructure.masses]]        joint, mass, cm = [..], inertia = 3x3 or [Ixx, Iyy, Izz]
    [[substructure.reactions]]     joint, fixed = [6 booleans] (default all fixed)
    [substructure.damping]         modal = "modal" (zeta) | "rayleigh" (alpha, beta);
                                   guyan = "none" | "rayleigh" (guyan_alpha, guyan_beta) | "matrix" (guyan_matrix)
    [substructure.reference]       free-form published values (kept for verification)

``[tower]`` (ElastoDyn-like tower, see tower.py)::

    base_height = 0.0   top_height = 87.6        # TowerBsHt, TowerHt [m]
    n_elements = 40     element_type = "euler_bernoulli"
    damping_fa = [1.0, 1.0]   damping_ss = [1.0, 1.0]   # percent of critical (TwrFADmp)
    columns = ["ht_fract", "mass_den", "fa_stiff", "ss_stiff", ...]   # also gj_stiff, ea_stiff, fa_iner, ss_iner
    stations = [[...], ...]
    [[tower.top_bodies]]  name, mass, cm = [x, y, z] (from the tower top), inertia (3x3 about own CM)
    [tower.reference]     free-form published values (kept for verification)
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from ..case import CaseError, Environment, Table, with_file
from .beam import BeamProps, ELEMENT_TYPES
from .craig_bampton import GUYAN_DAMPING, MODAL_DAMPING, CraigBampton, Damping, reduce
from .fem import MEMBER_KINDS, FEModel, Frame, FrameError, Member, PointMass, Reaction, Section, assemble
from .reaction import REACTION_FORMS, ReactionLoad, TPMotion, reaction_load
from .tower import TowerDefinition, TowerModes, TowerTop, tower_modes

TOWER_COLUMNS = ("ht_fract", "mass_den", "fa_stiff", "ss_stiff", "gj_stiff", "ea_stiff", "fa_iner", "ss_iner")
GENERAL_KEYS = ("EA", "EIy", "EIz", "GJ", "kGAy", "kGAz", "m", "rho_Iy", "rho_Iz", "rho_J")


def _inertia(t: Table, k: str) -> np.ndarray:
    v = t.raw(k, None)
    if v is None:
        return np.zeros((3, 3))
    a = t.array(k)
    if a.shape == (3,):
        a = np.diag(a)
    if a.shape != (3, 3):
        raise t.error(k, f"must be [Ixx, Iyy, Izz] or a 3x3 matrix, got shape {a.shape}")
    if np.abs(a - a.T).max() > 1e-9 * max(np.abs(a).max(), 1.0):
        raise t.error(k, "must be symmetric")
    if np.linalg.eigvalsh(a).min() < -1e-9 * max(np.abs(a).max(), 1.0):
        raise t.error(k, "must be positive semi-definite")
    return a


# -----------------------------------------------------------------------------
# substructure
# -----------------------------------------------------------------------------
@dataclass
class SubstructureSection:
    """Parsed ``[substructure]``: the frame, reduction settings and, built on first use,
    the FE model (``fe``) and the Craig-Bampton model (``cb``)."""

    frame: Frame
    n_modes: int
    damping: Damping
    reaction_form: str
    source: str = ""
    load_module: bool = False
    g: float = 9.80665

    @cached_property
    def fe(self) -> FEModel:
        return assemble(self.frame)

    @cached_property
    def cb(self) -> CraigBampton:
        return reduce(self.fe, self.n_modes, self.damping)

    def reaction(self, motion: TPMotion, q=None, qd=None, F_ext=None, g: float = 9.80665,
                 form: str | None = None) -> ReactionLoad:
        """TP reaction load with this section's (or the given) form (reaction.py)."""
        return reaction_load(self.cb, form or self.reaction_form, motion, q, qd, F_ext, g)

    def load_modules(self, case) -> list:
        """With ``load_module = true``: the SubDyn-like module (module.py), TP placed from the
        joint coordinates relative to the platform reference point (0, 0, ref_height).
        Off by default: the reaction carries the substructure's whole rigid-body inertia,
        which a case's [platform] mass may already contain; a formulation may also couple
        the modal states itself through .cb / .reaction."""
        if not self.load_module:
            return []
        from .module import FlexibleSubstructure

        offset = self.frame.tp_point - np.array([0.0, 0.0, case.platform.ref_height])
        return [FlexibleSubstructure(self.cb, self.reaction_form, offset, self.g)]


def _section(t: Table, name: str) -> Section:
    kind = t.str("kind", "circular", choices=("circular", "general"))
    try:
        if kind == "circular":
            s = Section.circular(name, t.float("D", positive=True), t.float("t", positive=True),
                                 t.float("E", positive=True), t.float("G", positive=True),
                                 t.float("rho", nonnegative=True))
        else:
            vals = {k: t.float(k, nonnegative=True) for k in GENERAL_KEYS}
            s = Section.general(name, BeamProps(**vals))
    except FrameError as exc:
        raise t.error(kind, exc.problem) from None
    t.finish()
    return s


def parse_substructure(t: Table, env: Environment) -> SubstructureSection:
    t = with_file(t, "substructure")
    default_type = t.str("element_type", "euler_bernoulli", choices=ELEMENT_TYPES)
    default_n = t.int("n_elements", 1, minimum=1)
    rows = t.array("joints")
    if rows.ndim != 2 or rows.shape[1] != 4:
        raise t.error("joints", f"must be rows [id, x, y, z], got shape {rows.shape}")
    joints: dict[int, np.ndarray] = {}
    for i, r in enumerate(rows):
        if r[0] != int(r[0]):
            raise t.error(f"joints[{i}]", f"joint id must be an integer, got {r[0]}")
        jid = int(r[0])
        if jid in joints:
            raise t.error(f"joints[{i}]", f"duplicate joint id {jid}")
        joints[jid] = r[1:].copy()
    sec_t = t.sub("sections")
    sections = {name: _section(sec_t.sub(name), name) for name in list(sec_t.data)}
    sec_t.finish()
    members = []
    for i, mt in enumerate(t.subs("members")):
        jj = mt.raw("joints")
        if not (isinstance(jj, list) and len(jj) == 2 and all(isinstance(x, int) and not isinstance(x, bool)
                                                              for x in jj)):
            raise mt.error("joints", f"must be two joint ids [j1, j2], got {jj!r}")
        kind = mt.str("kind", "beam", choices=MEMBER_KINDS)
        s1 = s2 = None
        if kind == "beam":
            if "sections" in mt:
                names = mt.raw("sections")
                if not (isinstance(names, list) and len(names) == 2 and all(isinstance(x, str) for x in names)):
                    raise mt.error("sections", "must be two section names [at joint 1, at joint 2]")
            else:
                names = [mt.str("section")] * 2
            for nm in names:
                if nm not in sections:
                    raise mt.error("section", f"unknown section {nm!r} (defined: {', '.join(sections) or 'none'})")
            s1, s2 = sections[names[0]], sections[names[1]]
        orient = mt.array("orientation", (3,), default=None)
        members.append(Member(mt.int("id", i + 1), jj[0], jj[1], kind, s1, s2,
                              mt.str("element_type", default_type, choices=ELEMENT_TYPES),
                              mt.int("n_elements", default_n, minimum=1), orient,
                              mt.float("mass_per_length", 0.0, nonnegative=True)))
        mt.finish()
    masses = []
    for mt in t.subs("masses"):
        masses.append(PointMass(mt.int("joint"), mt.float("mass", nonnegative=True),
                                mt.array("cm", (3,), default=np.zeros(3)), _inertia(mt, "inertia")))
        mt.finish()
    reactions = []
    for rt in t.subs("reactions"):
        fx = rt.raw("fixed", [True] * 6)
        if not (isinstance(fx, list) and len(fx) == 6 and all(isinstance(x, bool) for x in fx)):
            raise rt.error("fixed", "must be six booleans [ux, uy, uz, rx, ry, rz]")
        reactions.append(Reaction(rt.int("joint"), tuple(fx)))
        rt.finish()
    iface = t.raw("interface")
    if not (isinstance(iface, list) and iface and all(isinstance(x, int) for x in iface)):
        raise t.error("interface", f"must be a non-empty list of joint ids, got {iface!r}")
    frame = Frame(joints, tuple(members), tuple(iface), t.array("tp_point", (3,)), tuple(masses), tuple(reactions),
                  t.bool("rotary_inertia", True), t.str("name", "substructure"))
    dt = t.sub("damping", required=False)
    if dt is None:
        damping = Damping()
    else:
        modal = dt.str("modal", "modal", choices=MODAL_DAMPING)
        zeta = dt.raw("zeta", 0.01)
        zeta = dt.array("zeta") if isinstance(zeta, list) else dt.float("zeta", 0.01, nonnegative=True)
        guyan = dt.str("guyan", "none", choices=GUYAN_DAMPING)
        damping = Damping(modal, zeta, dt.float("alpha", 0.0, nonnegative=True), dt.float("beta", 0.0, nonnegative=True),
                          guyan, dt.float("guyan_alpha", 0.0, nonnegative=True),
                          dt.float("guyan_beta", 0.0, nonnegative=True),
                          dt.matrix("guyan_matrix", 6, None, definite="semi") if guyan == "matrix" else None)
        dt.finish()
    sec = SubstructureSection(frame, t.int("n_modes", 10, minimum=0), damping,
                              t.str("reaction_form", "v4", choices=REACTION_FORMS), str(t.file),
                              t.bool("load_module", False), env.g)
    t.raw("reference", None)  # free-form published values / provenance
    t.finish()
    try:
        from .fem import validate_frame

        validate_frame(frame)
    except FrameError as exc:
        raise t.error(exc.key, exc.problem) from None
    if isinstance(damping.zeta, np.ndarray) and len(damping.zeta) != sec.n_modes:
        raise CaseError(t.file, t.key("damping.zeta"), f"needs {sec.n_modes} values (one per mode), got {len(damping.zeta)}")
    return sec


# -----------------------------------------------------------------------------
# tower
# -----------------------------------------------------------------------------
@dataclass
class TowerSection:
    """Parsed ``[tower]``: the definition and, computed on first use, the modes."""

    definition: TowerDefinition
    top_bodies: tuple[tuple[str, float, np.ndarray, np.ndarray], ...]
    reference: dict[str, Any] = field(default_factory=dict)

    @cached_property
    def modes(self) -> TowerModes:
        return tower_modes(self.definition)

    def load_modules(self, case) -> list:
        return []


def combine_bodies(bodies) -> TowerTop:
    """One rigid body from several (name, mass, cm, inertia about own cm)."""
    m = sum(b[1] for b in bodies)
    if m <= 0:
        return TowerTop(0.0)
    c = sum(b[1] * b[2] for b in bodies) / m
    I = np.zeros((3, 3))
    for _, mb, cb, Ib in bodies:
        r = cb - c
        I = I + Ib + mb * (r @ r * np.eye(3) - np.outer(r, r))
    return TowerTop(m, c, I)


def parse_tower(t: Table, env: Environment) -> TowerSection:
    t = with_file(t, "tower")
    base = t.float("base_height", 0.0)
    top = t.float("top_height")
    if top <= base:
        raise t.error("top_height", f"must be above base_height ({base}), got {top}")
    cols = t.raw("columns")
    if not (isinstance(cols, list) and all(isinstance(c, str) for c in cols)):
        raise t.error("columns", "must be a list of column names")
    for c in cols:
        if c not in TOWER_COLUMNS:
            raise t.error("columns", f"unknown column {c!r} (known: {', '.join(TOWER_COLUMNS)})")
    for c in TOWER_COLUMNS[:4]:
        if c not in cols:
            raise t.error("columns", f"required column {c!r} missing")
    raw = t.raw("stations")
    if not isinstance(raw, list) or not raw:
        raise t.error("stations", "must be a list of rows")
    for i, row in enumerate(raw):
        if not isinstance(row, list) or len(row) != len(cols):
            n = len(row) if isinstance(row, list) else "not a list"
            raise t.error("stations", f"row {i}: must be rows of {len(cols)} numbers (one per column), got {n}")
    st = t.array("stations")
    if st.ndim != 2 or st.shape[1] != len(cols):
        raise t.error("stations", f"must be rows of {len(cols)} numbers (one per column), got shape {st.shape}")
    data = {c: st[:, i] for i, c in enumerate(cols)}
    hf = data["ht_fract"]
    if len(hf) < 2 or hf[0] != 0.0 or hf[-1] != 1.0 or np.any(np.diff(hf) <= 0):
        raise t.error("stations", "ht_fract must increase strictly from 0 to 1")
    for c in cols[1:]:
        bad = np.flatnonzero(data[c] < 0 if c.endswith("iner") else data[c] <= 0)
        if len(bad):
            raise t.error("stations", f"row {int(bad[0])}: {c} must be {'non-negative' if c.endswith('iner') else 'positive'}")
    bodies = []
    for bt in t.subs("top_bodies"):
        bodies.append((bt.str("name", "body"), bt.float("mass", nonnegative=True), bt.array("cm", (3,)),
                       _inertia(bt, "inertia")))
        bt.finish()

    def damp(k):
        v = t.array(k, (2,), default=np.array([1.0, 1.0]), nonnegative=True)
        return (float(v[0]) / 100.0, float(v[1]) / 100.0)

    d = TowerDefinition(base, top, hf, data["mass_den"], data["fa_stiff"], data["ss_stiff"], combine_bodies(bodies),
                        data.get("gj_stiff"), data.get("ea_stiff"), data.get("fa_iner"), data.get("ss_iner"),
                        t.int("n_elements", 40, minimum=2), t.str("element_type", "euler_bernoulli", choices=ELEMENT_TYPES),
                        damp("damping_fa"), damp("damping_ss"))
    ref = t.raw("reference", {})
    if not isinstance(ref, dict):
        raise t.error("reference", "must be a table")
    t.finish()
    return TowerSection(d, tuple(bodies), dict(ref))


def load_structure_file(path: str | Path, section: str, env: Environment | None = None):
    """Parse a structure file (``cases/structures/*.toml``) on its own."""
    from ..case import read_toml

    path = Path(path)
    data = read_toml(path)
    if section not in data:
        raise CaseError(path, section, f"no [{section}] table")
    parser = {"tower": parse_tower, "substructure": parse_substructure}[section]
    return parser(Table(path, data[section], section), env or Environment())
