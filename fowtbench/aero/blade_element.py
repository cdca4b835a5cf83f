"""Steady blade-element-momentum (BEM) solver, used to compute rotor performance tables.

The solver follows the classical BEM theory with Prandtl tip and hub losses and Buhl's
empirical high-induction correction, solved with Ning's one-equation residual in the
inflow angle (guaranteed convergence by bracketing):

* Hansen, *Aerodynamics of Wind Turbines*, 2nd ed. (2008), ch. 6 (BEM equations, eqs. 6.20-6.40);
* Buhl, "A new empirical relationship between thrust coefficient and induction factor for the
  turbulent windmill state", NREL/TP-500-36834 (2005), eq. 12 (with tip loss F);
* Ning, "A simple solution method for the blade element momentum equations with guaranteed
  convergence", Wind Energy 17:1327-1345 (2014), eqs. 15-22 (the residual and brackets).

Conventions: a blade element at span s (from the rotor centre, along the coned blade) sees the
axial inflow ``Vx = U cos(cone)`` and the in-plane speed ``Vy = Omega s cos(cone)``; the inflow
angle phi is measured from the rotor plane; the angle of attack is ``alpha = phi - (twist +
pitch)`` (pitch to feather positive, as OpenFAST). Coefficients use the tip radius R and the
swept area pi R^2: ``Ct = T / (q A)``, ``Cq = Q / (q A R)``, ``Cp = Q Omega / (q A U)`` with
``q = rho U^2 / 2``; ``TSR = Omega R / U``. Reynolds-number effects are not modelled (the
NREL 5-MW polars are single-Reynolds tables), so the coefficients are non-dimensional
functions of (TSR, pitch) only.

No code here is taken from another BEM implementation; the equations are the cited ones.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
from scipy.optimize import brentq


class BladeFileError(ValueError):
    """A blade or airfoil file is malformed: names the file, the line/field and the problem."""


@dataclass(frozen=True)
class Polar:
    """Lift and drag coefficients against angle of attack (radians, -pi..pi, increasing)."""

    name: str
    alpha: np.ndarray
    cl: np.ndarray
    cd: np.ndarray

    def coefficients(self, alpha: float) -> tuple[float, float]:
        """(Cl, Cd) at ``alpha`` [rad], wrapped into [-pi, pi), linear interpolation."""
        a = (alpha + math.pi) % (2.0 * math.pi) - math.pi
        return float(np.interp(a, self.alpha, self.cl)), float(np.interp(a, self.alpha, self.cd))


def read_polar(path: str | Path) -> Polar:
    """Read an airfoil table: ``#`` comment lines, then rows ``alpha[deg] Cl Cd``."""
    path = Path(path)
    if not path.exists():
        raise BladeFileError(f"{path}: airfoil file not found")
    rows = []
    for n, line in enumerate(path.read_text().splitlines(), start=1):
        s = line.split("#", 1)[0].strip()
        if not s:
            continue
        parts = s.split()
        try:
            vals = [float(x) for x in parts[:3]]
        except ValueError:
            raise BladeFileError(f"{path}: line {n}: expected 'alpha Cl Cd' numbers, got {line!r}") from None
        if len(vals) < 3:
            raise BladeFileError(f"{path}: line {n}: expected 3 columns (alpha Cl Cd), got {len(parts)}")
        rows.append(vals)
    if len(rows) < 2:
        raise BladeFileError(f"{path}: fewer than 2 rows of data")
    a = np.array(rows)
    if np.any(np.diff(a[:, 0]) <= 0):
        i = int(np.argmax(np.diff(a[:, 0]) <= 0))
        raise BladeFileError(f"{path}: angles of attack must increase (row {i + 2}: {a[i + 1, 0]} after {a[i, 0]})")
    if a[0, 0] > -180.0 + 1e-9 or a[-1, 0] < 180.0 - 1e-9:
        raise BladeFileError(f"{path}: table must cover -180..180 deg (has {a[0, 0]}..{a[-1, 0]})")
    return Polar(path.stem, np.radians(a[:, 0]), a[:, 1], a[:, 2])


@dataclass(frozen=True)
class Blade:
    """Aerodynamic definition of a rotor (all blades identical).

    span: element centres along the blade from the rotor centre [m]; dspan: element lengths [m];
    chord [m]; twist [rad] (positive towards feather); polars: one per element; n_blades;
    tip_radius R and hub_radius [m]; precone [rad].
    """

    name: str
    span: np.ndarray
    dspan: np.ndarray
    chord: np.ndarray
    twist: np.ndarray
    polars: tuple[Polar, ...]
    n_blades: int
    tip_radius: float
    hub_radius: float
    precone: float


def load_blade(path: str | Path) -> Blade:
    """Read a blade definition (TOML: ``n_blades``, ``tip_radius``, ``hub_radius``, ``precone``
    [deg], ``airfoil_files`` {name: path}, and ``[[element]]`` rows with ``span``, ``dspan``,
    ``twist`` [deg], ``chord``, ``airfoil``)."""
    path = Path(path)
    if not path.exists():
        raise BladeFileError(f"{path}: blade file not found")
    try:
        d = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise BladeFileError(f"{path}: not valid TOML: {exc}") from None

    def need(table, key, where):
        if key not in table:
            raise BladeFileError(f"{path}: [{where}] missing key '{key}'")
        return table[key]

    files = need(d, "airfoil_files", "<root>")
    polars = {k: read_polar(path.parent / v) for k, v in files.items()}
    els = need(d, "element", "<root>")
    cols = {k: [] for k in ("span", "dspan", "twist", "chord")}
    pol = []
    for i, e in enumerate(els):
        for k in cols:
            v = need(e, k, f"element[{i}]")
            if not isinstance(v, (int, float)) or isinstance(v, bool):
                raise BladeFileError(f"{path}: [element[{i}].{k}] must be a number, got {v!r}")
            cols[k].append(float(v))
        af = need(e, "airfoil", f"element[{i}]")
        if af not in polars:
            raise BladeFileError(f"{path}: [element[{i}].airfoil] unknown airfoil {af!r} (known: {', '.join(polars)})")
        pol.append(polars[af])
    span = np.array(cols["span"])
    R = float(need(d, "tip_radius", "<root>"))
    rh = float(need(d, "hub_radius", "<root>"))
    if np.any(np.diff(span) <= 0) or span[0] <= rh or span[-1] >= R:
        raise BladeFileError(f"{path}: element spans must increase strictly between hub_radius {rh} and tip_radius {R}")
    return Blade(
        name=str(d.get("name", path.stem)), span=span, dspan=np.array(cols["dspan"]),
        chord=np.array(cols["chord"]), twist=np.radians(cols["twist"]), polars=tuple(pol),
        n_blades=int(need(d, "n_blades", "<root>")), tip_radius=R, hub_radius=rh,
        precone=math.radians(float(d.get("precone", 0.0))),
    )


# -----------------------------------------------------------------------------
# Element equations
# -----------------------------------------------------------------------------
def prandtl_factor(n_blades: int, r: float, tip_radius: float, hub_radius: float, phi: float) -> float:
    """Combined Prandtl tip and hub loss factor F = F_tip F_hub (Hansen 2008, eq. 6.35):
    F_tip = 2/pi acos(exp(-B (R - r) / (2 r sin|phi|))), F_hub likewise with (r - R_hub) / R_hub."""
    s = abs(math.sin(phi))
    if s < 1e-12:
        return 1e-12
    ft = 2.0 / math.pi * math.acos(min(1.0, math.exp(-n_blades * (tip_radius - r) / (2.0 * r * s))))
    fh = 2.0 / math.pi * math.acos(min(1.0, math.exp(-n_blades * (r - hub_radius) / (2.0 * hub_radius * s))))
    return max(ft * fh, 1e-12)


def axial_induction(k: float, F: float, phi: float) -> float:
    """Axial induction a from the loading parameter k = sigma' cn / (4 F sin^2 phi).

    Momentum region (phi > 0, k <= 2/3, i.e. a <= 0.4): a = k / (1 + k), the exact solution of
    the blade-element = momentum balance ``sigma' cn W^2 = 4 F sin^2(phi) ... `` (Ning 2014,
    eq. 17). Above a = 0.4: Buhl's empirical Ct(a) (Buhl 2005, eq. 12, with tip loss),
    ``Ct = 8/9 + (4F - 40/9) a + (50/9 - 4F) a^2``, which is tangent to the momentum curve
    4 F a (1 - a) at a = 0.4 and gives Ct = 2 at a = 1; solved in closed form (Ning 2014, eq. 18).
    Propeller-brake region (phi < 0): a = k / (k - 1) for k > 1 (Ning 2014, eq. 19).
    """
    if phi > 0:
        if k <= 2.0 / 3.0:
            return k / (1.0 + k)
        g1 = 2.0 * F * k - (10.0 / 9.0 - F)
        g2 = max(2.0 * F * k - F * (4.0 / 3.0 - F), 0.0)
        g3 = 2.0 * F * k - (25.0 / 9.0 - 2.0 * F)
        if abs(g3) < 1e-6:
            return 1.0 - 1.0 / (2.0 * math.sqrt(g2))
        return (g1 - math.sqrt(g2)) / g3
    if k > 1.0:
        return k / (k - 1.0)
    return 0.0


@dataclass(frozen=True)
class ElementSolution:
    phi: float      # inflow angle [rad]
    alpha: float    # angle of attack [rad]
    a: float        # axial induction
    ap: float       # tangential induction
    F: float        # Prandtl loss factor
    cn: float       # normal force coefficient (along the shaft)
    ct: float       # tangential force coefficient (in the direction of rotation)
    W: float        # relative speed [m/s]


def _element_state(phi, Vx, Vy, r, sigma, theta, polar, blade):
    alpha = phi - theta
    cl, cd = polar.coefficients(alpha)
    sp, cp = math.sin(phi), math.cos(phi)
    cn = cl * cp + cd * sp
    ct = cl * sp - cd * cp
    F = prandtl_factor(blade.n_blades, r, blade.tip_radius, blade.hub_radius, phi)
    k = sigma * cn / (4.0 * F * sp * sp)
    kp = sigma * ct / (4.0 * F * sp * cp)
    a = axial_induction(k, F, phi)
    return alpha, cl, cd, cn, ct, F, k, kp, a


def solve_element(blade: Blade, i: int, U: float, omega: float, pitch: float) -> ElementSolution:
    """Solve the BEM equations of element ``i`` for wind speed U [m/s] along the shaft, rotor speed
    omega [rad/s] and collective pitch [rad].

    Ning's residual (Ning 2014, eq. 22), zero at the BEM solution:
    ``f(phi) = sin(phi) / (1 - a) - (Vx / Vy) cos(phi) (1 - k')`` with a(phi), k'(phi) from the
    element state, ``a' = k' / (1 - k')``. It is bracketed first on (0, pi/2] (windmill and
    turbulent-wake states), then on [-pi/4, 0) (propeller brake), then on [pi/2, pi) (Ning 2014,
    sec. 3.2). At zero or negative rotor speed no induction is modelled (strip theory).
    """
    s = float(blade.span[i])
    cone = blade.precone
    r = s * math.cos(cone)
    Vx = U * math.cos(cone)
    Vy = omega * r
    sigma = blade.n_blades * float(blade.chord[i]) / (2.0 * math.pi * r)
    theta = float(blade.twist[i]) + pitch
    polar = blade.polars[i]
    # No induction: a rotor at rest (parked), or turning backwards (an idling rotor can be driven
    # in reverse), where the momentum balance of the windmill states does not apply; at these low
    # loadings the induction is small and strip theory is the limit BEM tends to.
    if Vy < 1e-9 * max(abs(Vx), 1.0) or abs(Vx) < 1e-12:
        phi = math.atan2(Vx, Vy)
        alpha, cl, cd, cn, ct, F, *_ = _element_state(phi, Vx, Vy, r, sigma, theta, polar, blade)
        return ElementSolution(phi, alpha, 0.0, 0.0, F, cn, ct, math.hypot(Vx, Vy))

    def resid(phi: float) -> float:
        *_, kp, a = _element_state(phi, Vx, Vy, r, sigma, theta, polar, blade)
        if phi < 0:  # propeller brake: written as sin(phi)(1 - k) to avoid the pole at a = 1
            k = _element_state(phi, Vx, Vy, r, sigma, theta, polar, blade)[6]
            return math.sin(phi) * (1.0 - k) - Vx / Vy * math.cos(phi) * (1.0 - kp)
        return math.sin(phi) / (1.0 - a) - Vx / Vy * math.cos(phi) * (1.0 - kp)

    eps = 1e-6
    brackets = ((eps, math.pi / 2), (-math.pi / 4, -eps), (math.pi / 2, math.pi - eps))
    phi = None
    for lo, hi in brackets:
        flo, fhi = resid(lo), resid(hi)
        if flo * fhi < 0:
            phi = brentq(resid, lo, hi, xtol=1e-10, rtol=1e-12, maxiter=200)
            break
    if phi is None:  # no sign change anywhere: fall back to the un-induced inflow (documented limit)
        phi = math.atan2(Vx, Vy)
        alpha, cl, cd, cn, ct, F, *_ = _element_state(phi, Vx, Vy, r, sigma, theta, polar, blade)
        return ElementSolution(phi, alpha, 0.0, 0.0, F, cn, ct, math.hypot(Vx, Vy))
    alpha, cl, cd, cn, ct, F, k, kp, a = _element_state(phi, Vx, Vy, r, sigma, theta, polar, blade)
    ap = kp / (1.0 - kp)
    W = math.hypot(Vx * (1.0 - a), Vy * (1.0 + ap))
    return ElementSolution(phi, alpha, a, ap, F, cn, ct, W)


def rotor_performance(blade: Blade, tsr: float, pitch: float, U: float = 1.0,
                      rho: float = 1.0) -> tuple[float, float, float]:
    """(Cp, Ct, Cq) of the rotor at tip-speed ratio ``tsr`` and pitch [rad].

    Thrust and torque are the midpoint sums over the elements (the AeroDyn v13 discretisation the
    NREL 5-MW data were published with): ``T = B sum(q_el c cn cos(cone) ds)``,
    ``Q = B sum(q_el c ct r ds)``, q_el = rho W^2 / 2 (Hansen 2008, eqs. 6.1-6.2).
    """
    R = blade.tip_radius
    omega = tsr * U / R
    T = Q = 0.0
    for i in range(len(blade.span)):
        e = solve_element(blade, i, U, omega, pitch)
        q = 0.5 * rho * e.W * e.W * float(blade.chord[i]) * float(blade.dspan[i])
        r = float(blade.span[i]) * math.cos(blade.precone)
        T += q * e.cn * math.cos(blade.precone)
        Q += q * e.ct * r
    T *= blade.n_blades
    Q *= blade.n_blades
    qA = 0.5 * rho * U * U * math.pi * R * R
    return Q * omega / (qA * U), T / qA, Q / (qA * R)


def performance_tables(blade: Blade, tsrs: Sequence[float], pitches_deg: Sequence[float],
                       progress: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cp, Ct, Cq arrays of shape (len(tsrs), len(pitches)) (rows TSR, columns pitch, as ROSCO)."""
    from tqdm import tqdm

    cp = np.zeros((len(tsrs), len(pitches_deg)))
    ct = np.zeros_like(cp)
    cq = np.zeros_like(cp)
    it = tqdm(list(enumerate(tsrs)), desc="BEM tables", disable=not progress)
    for i, lam in it:
        for j, p in enumerate(pitches_deg):
            cp[i, j], ct[i, j], cq[i, j] = rotor_performance(blade, float(lam), math.radians(p))
    return cp, ct, cq
