"""Mass properties of the whole floating system from ElastoDyn's inputs, as ElastoDyn
models them (undeflected structure, platform undisplaced).

ElastoDyn's mass model (its input-file documentation and its parameter set-up routine,
which computes ``Nacd2Iner = NacYIner - NacMass (NacCMxn^2 + NacCMyn^2)``, takes
``Hubg1Iner = HubIner`` (``Hubg2Iner = 0``) for three blades, element masses
``MassB * DRNodes`` at equal-element centres, and the rotor inertia
``sum m (r cos PreCone)^2``):

* platform: point mass ``PtfmMass`` at (PtfmCMxt, PtfmCMyt, PtfmCMzt) with the inertia
  tensor [[PtfmRIner, PtfmXYIner, PtfmXZIner], [., PtfmPIner, PtfmYZIner], [., ., PtfmYIner]]
  about its CM (the products are the tensor entries, ``-int(xy dm)``);
* tower: ``TwrNodes`` equal elements from TowerBsHt to TowerHt, each a point mass at its
  centre with the tower mass density linearly interpolated there (times AdjTwMa);
* yaw bearing: point mass YawBrMass at the tower top;
* nacelle: point mass NacMass at (NacCMxn, NacCMyn, NacCMzn) from the tower top (nacelle
  frame, yawed by NacYaw), with inertia about the vertical axis through its CM of
  ``NacYIner - NacMass (NacCMxn^2 + NacCMyn^2)`` (NacYIner is about the yaw axis);
* shaft axis ``c1 = (cos ShftTilt, 0, sin ShftTilt)`` (nacelle frame); rotor apex at
  ``Twr2Shft`` above the tower top plus ``OverHang`` along c1; hub mass at HubCM along c1
  from the apex with HubIner about c1; generator inertia GenIner about c1 (a rigid
  rotation of the whole system turns the generator rotor at the body rate);
* blades: ``BldNodes`` equal elements from HubRad to TipRad along the coned blade axis
  ``cos(PreCone) e_r(psi) + sin(PreCone) c1`` (positive cone downwind), point masses with
  BMassDen (times AdjBlMs) interpolated at element centres; tip-brake masses at TipRad;
  v5 pitch-bearing and blade pitch inertias (PBrIner, BlPIner) about the blade axis.

Frames: x downwind, y to the left looking downwind, z up; origin at the still-water
level (ElastoDyn's xt, yt, zt). Units: kg, m, kg m^2.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..frames import rot_z

#: ElastoDyn masses [kg] and inertias [kg m^2] that must be finite and not negative
#: (a negative or NaN one used to drop out of the whole-system sum silently, issue 23)
ED_MASS_KEYS = ("PtfmMass", "YawBrMass", "NacMass", "HubMass", "TipMass(1)", "TipMass(2)", "TipMass(3)")
ED_INERTIA_KEYS = ("PtfmRIner", "PtfmPIner", "PtfmYIner", "NacYIner", "HubIner", "GenIner",
                   "PBrIner(1)", "PBrIner(2)", "PBrIner(3)", "BlPIner(1)", "BlPIner(2)", "BlPIner(3)")
#: a mass beyond this is a typo (the heaviest floating structures are ~1e9 kg)
MAX_MASS = 1e10


@dataclass(frozen=True)
class Body:
    """A component: mass [kg], centre of mass [m] (earth frame, origin at SWL) and inertia
    [kg m^2] about its own centre of mass."""

    mass: float
    cm: np.ndarray
    inertia: np.ndarray


@dataclass(frozen=True)
class MassProperties:
    total: Body
    components: dict = field(default_factory=dict)
    rotor_axis: np.ndarray | None = None
    apex: np.ndarray | None = None

    def summary(self) -> dict[str, float]:
        """The mass quantities ElastoDyn's summary file (.sum) lists: rotor mass and
        inertia about the rotor axis [kg, kg m^2], tower-top mass (rotor, nacelle, yaw
        bearing), tower mass, platform mass, and the total including the platform."""
        c = self.components
        blades = [b for k, b in c.items() if k.startswith("blade")]
        rotor = [c["hub"]] + blades
        a, e = self.apex, self.rotor_axis
        J = c["hub"].inertia.copy()  # (the generator's inertia is on the high-speed shaft, not in RotIner)
        for b in blades:
            J = J + parallel_axis(b.inertia, b.mass, b.cm - a)
        rotor_mass = float(sum(b.mass for b in rotor))
        return {"rotor mass": rotor_mass, "rotor inertia": float(e @ J @ e),
                "tower-top mass": rotor_mass + float(c["nacelle"].mass + c["yaw bearing"].mass),
                "tower mass": float(c["tower"].mass), "platform mass": float(c["platform"].mass),
                "mass incl. platform": float(self.total.mass)}


def parallel_axis(inertia: np.ndarray, mass: float, d: np.ndarray) -> np.ndarray:
    """Inertia about a point displaced by ``-d`` from the body's CM (d = cm - point)."""
    d = np.asarray(d, float)
    return inertia + mass * (np.dot(d, d) * np.eye(3) - np.outer(d, d))


def combine(bodies: list[Body]) -> Body:
    """Total mass, CM and inertia about the total CM of rigidly joined bodies."""
    m = sum(b.mass for b in bodies)
    cm = sum(b.mass * b.cm for b in bodies) / m
    J = sum(parallel_axis(b.inertia, b.mass, b.cm - cm) for b in bodies)
    return Body(m, cm, J)


def point_masses(m: np.ndarray, r: np.ndarray) -> Body:
    """Body of point masses ``m[i]`` at rows ``r[i]``."""
    m = np.asarray(m, float)
    r = np.asarray(r, float)
    M = float(m.sum())
    cm = (m[:, None] * r).sum(0) / M
    d = r - cm
    J = np.eye(3) * np.sum(m * np.einsum("ij,ij->i", d, d)) - np.einsum("i,ij,ik->jk", m, d, d)
    return Body(M, cm, J)


def element_centres(n: int) -> np.ndarray:
    """Normalised centres of ``n`` equal elements on [0, 1] (ElastoDyn's node layout)."""
    return (np.arange(n) + 0.5) / n


def tower_body(ed: dict, tower: dict) -> Body:
    n = int(ed["TwrNodes"])
    L = ed["TowerHt"] - ed["TowerBsHt"]
    if L <= 0:
        raise ValueError(f"TowerHt ({ed['TowerHt']}) must exceed TowerBsHt ({ed['TowerBsHt']})")
    h = element_centres(n)
    mass = np.interp(h, tower["HtFract"], tower["TMassDen"]) * tower["AdjTwMa"] * (L / n)
    r = np.zeros((n, 3))
    r[:, 2] = ed["TowerBsHt"] + h * L
    r[:, 0] = ed.get("PtfmRefxt", 0.0)
    r[:, 1] = ed.get("PtfmRefyt", 0.0)
    return point_masses(mass, r)


def shaft_geometry(ed: dict) -> dict[str, np.ndarray]:
    """Tower top, shaft axis c1, rotor-plane axes c2, c3 and the rotor apex (earth frame)."""
    Ry = rot_z(np.radians(ed["NacYaw"]))
    base = np.array([ed.get("PtfmRefxt", 0.0), ed.get("PtfmRefyt", 0.0), 0.0])
    top = base + np.array([0.0, 0.0, ed["TowerHt"]])
    t = np.radians(ed["ShftTilt"])
    c1 = Ry @ np.array([np.cos(t), 0.0, np.sin(t)])
    c2 = Ry @ np.array([-np.sin(t), 0.0, np.cos(t)])
    c3 = np.cross(c1, c2)
    apex = top + np.array([0.0, 0.0, ed["Twr2Shft"]]) + ed["OverHang"] * c1
    return {"top": top, "yaw": Ry, "c1": c1, "c2": c2, "c3": c3, "apex": apex}


def blade_bodies(ed: dict, blades: list[dict]) -> list[Body]:
    g = shaft_geometry(ed)
    nb = int(ed["NumBl"])
    n = int(ed["BldNodes"])
    L = ed["TipRad"] - ed["HubRad"]
    if L <= 0:
        raise ValueError(f"TipRad ({ed['TipRad']}) must exceed HubRad ({ed['HubRad']})")
    out = []
    for k in range(nb):
        b = blades[k]
        psi = np.radians(ed["Azimuth"]) + 2 * np.pi * k / nb
        beta = np.radians(ed[f"PreCone({k + 1})"])
        e_r = np.cos(psi) * g["c2"] + np.sin(psi) * g["c3"]
        axis = np.cos(beta) * e_r + np.sin(beta) * g["c1"]
        x = element_centres(n)
        m = np.interp(x, b["BlFract"], b["BMassDen"]) * b["AdjBlMs"] * (L / n)
        r = ed["HubRad"] + x * L
        ms = list(m) + [ed.get(f"TipMass({k + 1})", 0.0)]
        rs = list(r) + [ed["TipRad"]]
        ms_arr = np.array(ms)
        pos = g["apex"] + np.outer(rs, axis)
        keep = ms_arr > 0
        body = point_masses(ms_arr[keep], pos[keep])
        pitch_iner = ed.get(f"PBrIner({k + 1})", 0.0) + ed.get(f"BlPIner({k + 1})", 0.0)
        out.append(Body(body.mass, body.cm, body.inertia + pitch_iner * np.outer(axis, axis)))
    return out


def check_mass_inputs(deck) -> None:
    """Validate every mass and inertia input of ElastoDyn's mass model before it is used, as
    a case file's are: finite, not negative, masses not implausibly large, the platform
    inertia tensor positive semi-definite, the tower and blade mass densities and their
    adjustment factors finite and not negative, TowerHt above TowerBsHt and TipRad above
    HubRad. Raises :class:`~fowtbench.openfast.inputfile.OpenFASTInputError` naming the
    file, the line and the key. ``deck``: a :class:`fowtbench.openfast.deck.Deck`."""
    from ..case import check_matrix
    from .inputfile import OpenFASTInputError

    ed, f = deck.ed, deck.inputs["ElastoDyn"]
    for k in ED_MASS_KEYS + ED_INERTIA_KEYS + ("PtfmXYIner", "PtfmYZIner", "PtfmXZIner", "TowerHt", "TowerBsHt",
                                                "TipRad", "HubRad", "HubCM", "NacCMxn", "NacCMyn", "NacCMzn",
                                                "PtfmCMxt", "PtfmCMyt", "PtfmCMzt", "Twr2Shft", "OverHang"):
        v = ed.get(k)
        if v is None or isinstance(v, str):
            continue
        if not math.isfinite(v):
            raise f.error(k, f"must be finite, got {v}")
        if k in ED_MASS_KEYS + ED_INERTIA_KEYS and v < 0:
            raise f.error(k, f"must not be negative, got {v:g}")
        if k in ED_MASS_KEYS and v > MAX_MASS:
            raise f.error(k, f"{v:g} kg is not a plausible mass (more than {MAX_MASS:g} kg): a typo?")
    if ed["TowerHt"] <= ed["TowerBsHt"]:
        raise f.error("TowerHt", f"TowerHt ({ed['TowerHt']:g} m) must exceed TowerBsHt ({ed['TowerBsHt']:g} m)")
    if ed["TipRad"] <= ed["HubRad"]:
        raise f.error("TipRad", f"TipRad ({ed['TipRad']:g} m) must exceed HubRad ({ed['HubRad']:g} m)")
    Jp = np.array([[ed["PtfmRIner"], ed["PtfmXYIner"], ed["PtfmXZIner"]],
                   [ed["PtfmXYIner"], ed["PtfmPIner"], ed["PtfmYZIner"]],
                   [ed["PtfmXZIner"], ed["PtfmYZIner"], ed["PtfmYIner"]]])

    def err(key, problem):
        return f.error("PtfmRIner", f"platform inertia tensor (PtfmRIner ... PtfmXZIner) {problem}")

    check_matrix(Jp, err, "PtfmRIner", definite="semi")
    tables = [("ElastoDyn tower", deck.tower, ("TMassDen",), "AdjTwMa")]
    tables += [(f"ElastoDyn blade {i + 1}", b, ("BMassDen",), "AdjBlMs") for i, b in enumerate(deck.blades)]
    for name, t, cols, adj in tables:
        tf = deck.inputs.get(name)
        path = tf.path if tf is not None else name
        for c in cols:
            a = np.asarray(t[c], float)
            bad = np.flatnonzero(~np.isfinite(a) | (a < 0))
            if len(bad):
                raise OpenFASTInputError(path, None, c, f"row {bad[0] + 1} of the distributed properties: mass density "
                                         f"must be finite and not negative, got {a[bad[0]]:g}")
        v = t.get(adj)
        if v is not None and not (math.isfinite(v) and v >= 0):
            raise (tf.error(adj, f"must be finite and not negative, got {v}") if tf is not None
                   else OpenFASTInputError(path, None, adj, f"must be finite and not negative, got {v}"))


def elastodyn_mass_properties(ed: dict, tower: dict, blades: list[dict]) -> MassProperties:
    """Mass, CM and inertia (about the CM) of the whole floating system; see the module
    docstring for ElastoDyn's mass model. ``ed``, ``tower``, ``blades``: the dictionaries
    of :class:`fowtbench.openfast.deck.Deck`."""
    g = shaft_geometry(ed)
    Jp = np.array([[ed["PtfmRIner"], ed["PtfmXYIner"], ed["PtfmXZIner"]],
                   [ed["PtfmXYIner"], ed["PtfmPIner"], ed["PtfmYZIner"]],
                   [ed["PtfmXZIner"], ed["PtfmYZIner"], ed["PtfmYIner"]]])
    comps: dict[str, Body] = {}
    comps["platform"] = Body(ed["PtfmMass"], np.array([ed["PtfmCMxt"], ed["PtfmCMyt"], ed["PtfmCMzt"]]), Jp)
    comps["tower"] = tower_body(ed, tower)
    comps["yaw bearing"] = Body(ed["YawBrMass"], g["top"].copy(), np.zeros((3, 3)))
    nac_off = np.array([ed["NacCMxn"], ed["NacCMyn"], ed["NacCMzn"]])
    j_nac = ed["NacYIner"] - ed["NacMass"] * (ed["NacCMxn"] ** 2 + ed["NacCMyn"] ** 2)
    if j_nac < 0:
        raise ValueError(f"NacYIner ({ed['NacYIner']:g}) must not be less than NacMass*(NacCMxn^2+NacCMyn^2) "
                         f"({ed['NacYIner'] - j_nac:g})")
    comps["nacelle"] = Body(ed["NacMass"], g["top"] + g["yaw"] @ nac_off, np.diag([0.0, 0.0, j_nac]))
    comps["hub"] = Body(ed["HubMass"], g["apex"] + ed["HubCM"] * g["c1"], ed["HubIner"] * np.outer(g["c1"], g["c1"]))
    comps["generator"] = Body(0.0, g["apex"].copy(), ed["GenIner"] * np.outer(g["c1"], g["c1"]))
    for k, b in enumerate(blade_bodies(ed, blades_list(blades, int(ed["NumBl"])))):
        comps[f"blade {k + 1}"] = b
    bodies = [b for b in comps.values() if b.mass > 0 or np.any(b.inertia)]
    # a massless inertia (generator) joins at any point: only its rotational inertia counts
    massive = [b for b in bodies if b.mass > 0]
    tot = combine(massive)
    J = tot.inertia + sum(b.inertia for b in bodies if b.mass == 0)
    return MassProperties(Body(tot.mass, tot.cm, J), comps, g["c1"], g["apex"])


def blades_list(blades: list[dict], nb: int) -> list[dict]:
    if len(blades) < nb:
        raise ValueError(f"{nb} blades but {len(blades)} blade files")
    return blades
