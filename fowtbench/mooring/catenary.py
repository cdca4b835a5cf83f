"""Quasi-static elastic catenary of one mooring line, with seabed contact and friction.

The line lies in the vertical plane through its anchor and its fairlead. In that plane,
``x`` is the horizontal distance from the anchor toward the fairlead and ``z`` the height
of the fairlead above the anchor. Unknowns are the horizontal and vertical components
``H`` and ``V`` [N] of the tension the line exerts *at the fairlead* (pulling the
fairlead toward the anchor and down). Line data: unstretched length ``L`` [m], axial
stiffness ``EA`` [N], apparent weight in water per unit length ``w`` [N/m], seabed
friction coefficient ``cb`` [-] (Coulomb, acting on the part that rests on the seabed).

The equations are those of the FAST/MAP "Catenary" routine: Jonkman, J. M. (2007),
*Dynamics Modeling and Loads Analysis of an Offshore Floating Wind Turbine*,
NREL/TP-500-41958, Appendix B, eqs. (B-1)-(B-2) (fully suspended line) and
(B-7)-(B-8) (line partly resting on a seabed with friction). (The paper, Wang &
Jonkman, DeepWind 2025, motivates the large-heading work by line failure and
single-point moorings, slide 2, and ends with line-failure examples, but gives no mooring
equations itself.)

Everything here is a pure function of its arguments: the solver's warm start only
changes the number of Newton iterations, not the answer beyond the tolerance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..jit import jitable


class LineSolveError(ValueError):
    """The catenary equations have no acceptable solution (line cannot reach its anchor
    without exceeding the allowed strain, or the Newton iteration failed)."""


@dataclass(frozen=True)
class LineProperties:
    """Elastic line: unstretched length L [m], EA [N], weight in water w [N/m],
    seabed friction coefficient cb [-], ``contact``: the anchor lies on the seabed so the
    lower part of the line may rest on it (else the line is always fully suspended)."""

    L: float
    EA: float
    w: float
    cb: float = 0.0
    contact: bool = True


@dataclass(frozen=True)
class CatenarySolution:
    """Solution of one line. H, V: fairlead tension components [N]; HA, VA: anchor
    tension components [N] (VA > 0: the line pulls the anchor up); LB: unstretched length
    resting on the seabed [m] (0 when fully suspended); iterations: Newton iterations."""

    H: float
    V: float
    HA: float
    VA: float
    LB: float
    iterations: int

    @property
    def fairlead_tension(self) -> float:
        return math.hypot(self.H, self.V)

    @property
    def anchor_tension(self) -> float:
        return math.hypot(self.HA, self.VA)


@jitable
def _span(H: float, V: float, L: float, EA: float, w: float, cb: float, contact: bool):
    """Scalar kernel of :func:`catenary_span`: (x_F, z_F, dx/dH, dx/dV, dz/dH, dz/dV)."""
    a = V / H
    Sa = math.sqrt(1.0 + a * a)
    asa = math.asinh(a)
    if not contact or V >= w * L:
        b = (V - w * L) / H
        Sb = math.sqrt(1.0 + b * b)
        asb = math.asinh(b)
        x = H / w * (asa - asb) + H * L / EA
        z = H / w * (Sa - Sb) + (V * L - 0.5 * w * L * L) / EA
        j01 = (1.0 / Sa - 1.0 / Sb) / w
        return (x, z, (asa - asb - a / Sa + b / Sb) / w + L / EA, j01, j01, (a / Sa - b / Sb) / w + L / EA)
    LB = L - V / w
    x = LB + H / w * asa + H * L / EA
    dx_dH = (asa - a / Sa) / w + L / EA
    dx_dV = -1.0 / w + 1.0 / (w * Sa)
    if cb > 0.0:
        x0 = LB - H / (cb * w)  # length of seabed line with zero tension (anchor slack)
        if x0 > 0.0:
            x += cb * w / (2.0 * EA) * (-LB * LB + x0 * x0)
            dx_dH += -x0 / EA
            dx_dV += H / (w * EA)
        else:
            x += -cb * w / (2.0 * EA) * LB * LB
            dx_dV += cb * LB / EA
    z = H / w * (Sa - 1.0) + V * V / (2.0 * EA * w)
    return (x, z, dx_dH, dx_dV, (1.0 / Sa - 1.0) / w, a / Sa / w + V / (EA * w))


def catenary_span(H: float, V: float, p: LineProperties) -> tuple[float, float, np.ndarray]:
    """Fairlead position (x_F, z_F) [m] relative to the anchor for fairlead tension
    components (H > 0, V) [N], and the 2x2 Jacobian d(x_F, z_F)/d(H, V) [m/N].

    Fully suspended line (no contact, or V >= w L): Jonkman (2007) eqs. (B-1), (B-2):
      x_F = H/w [asinh(V/H) - asinh((V - wL)/H)] + H L / EA
      z_F = H/w [sqrt(1 + (V/H)^2) - sqrt(1 + ((V - wL)/H)^2)] + (V L - w L^2 / 2) / EA
    Line partly on the seabed, L_B = L - V/w: eqs. (B-7), (B-8):
      x_F = L_B + H/w asinh(V/H) + H L / EA
            + cb w / (2 EA) [-L_B^2 + (L_B - H/(cb w)) max(L_B - H/(cb w), 0)]
      z_F = H/w [sqrt(1 + (V/H)^2) - 1] + V^2 / (2 EA w)
    """
    x, z, j00, j01, j10, j11 = _span(H, V, p.L, p.EA, p.w, p.cb, p.contact)
    return x, z, np.array([[j00, j01], [j10, j11]])


@jitable
def _anchor(H: float, V: float, L: float, w: float, cb: float, contact: bool):
    """Scalar kernel of :func:`anchor_tension`: (HA, VA, LB)."""
    if not contact or V >= w * L:
        return H, V - w * L, 0.0
    LB = L - V / w
    return max(H - cb * w * LB, 0.0), 0.0, LB


def anchor_tension(H: float, V: float, p: LineProperties) -> tuple[float, float, float]:
    """(HA, VA, LB) at the anchor for fairlead tension (H, V); Jonkman (2007), App. B:
    suspended: HA = H, VA = V - w L; on the seabed: HA = max(H - cb w L_B, 0), VA = 0."""
    return _anchor(H, V, p.L, p.w, p.cb, p.contact)


@jitable
def _hanging_length(h: float, L: float, EA: float, w: float) -> float:
    """Scalar kernel of :func:`vertical_hanging_length`."""
    if h <= 0.0:
        return 0.0
    k = w / (2.0 * EA)
    Ls = 2.0 * h / (1.0 + math.sqrt(1.0 + 4.0 * k * h))  # stable form of the root
    return min(Ls, L)


def vertical_hanging_length(h: float, p: LineProperties) -> float:
    """Unstretched length of a line hanging vertically whose stretched length is h [m]:
    the root of  Ls + w Ls^2 / (2 EA) = h  (tension grows linearly, w per unit length,
    from zero at the lowest point). Returned limited to L."""
    return _hanging_length(h, p.L, p.EA, p.w)


@jitable
def _guess(x: float, z: float, L: float, w: float):
    """Scalar kernel of :func:`initial_guess`: (H0, V0)."""
    if x <= 1e-9 * L:
        lam = 1.0e6
    elif L * L <= x * x + z * z:
        lam = 0.2
    else:
        lam = math.sqrt(3.0 * ((L * L - z * z) / (x * x) - 1.0))
    H0 = max(abs(w * x / (2.0 * lam)), 1e-6 * w * L)
    V0 = 0.5 * w * (z / math.tanh(lam) + L)
    return H0, V0


def initial_guess(x: float, z: float, p: LineProperties) -> tuple[float, float]:
    """Starting (H, V) of Peyrot & Goulois (1979), as used by FAST's Catenary routine
    (Jonkman 2007, App. B): lambda0 = sqrt(3 ((L^2 - z^2)/x^2 - 1)) (0.2 if the line is
    taut), H0 = |w x / (2 lambda0)|, V0 = w/2 (z / tanh(lambda0) + L)."""
    return _guess(x, z, p.L, p.w)


#: status codes of :func:`_solve` (the compiled path reports errors by code; the
#: messages are raised by :func:`solve_catenary` / the mooring module)
OK, BELOW_ANCHOR, TOO_SHORT, NOT_CONVERGED = 0, 1, 2, 3


@jitable
def _damped_step(H: float, V: float, dH: float, dV: float, cap0: float) -> float:
    """The Newton step's first trial length, shared by both line solvers: move by at most
    ~ the line's weight cap0 (or the current tension), and keep H positive."""
    step = 1.0
    big = max(abs(dH), abs(dV))
    cap = max(cap0, abs(V), H)
    if big > cap:
        step = cap / big
    while H + step * dH <= 0.0:
        step *= 0.5
    return step


@jitable
def _solve(x: float, z: float, L: float, EA: float, w: float, cb: float, contact: bool, H: float, V: float,
           tol: float, max_iter: int, max_strain: float):
    """Scalar kernel of :func:`solve_catenary` (the same code runs as Python and compiled):
    returns (status, H, V, HA, VA, LB, iterations, rx, rz); ``H <= 0`` on entry asks for
    :func:`initial_guess`; (rx, rz) is the last residual (for the error message)."""
    if z <= 0.0:
        return BELOW_ANCHOR, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0.0, 0.0
    if math.hypot(x, z) > L * (1.0 + max_strain):
        return TOO_SHORT, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0.0, 0.0
    if contact:
        Ls = _hanging_length(z, L, EA, w)
        if Ls < L and x <= (L - Ls) * (1.0 + 1e-12):
            # slack: the part on the seabed needs no horizontal tension to span x
            return OK, 0.0, w * Ls, 0.0, 0.0, L - Ls, 0, 0.0, 0.0
    if not H > 0.0:
        H, V = _guess(x, z, L, w)
    scale = tol * L
    lim = w * L
    xs, zs, j00, j01, j10, j11 = _span(H, V, L, EA, w, cb, contact)
    rx, rz = xs - x, zs - z
    rn = max(abs(rx), abs(rz))
    for it in range(max_iter + 1):
        if rn < scale:
            HA, VA, LB = _anchor(H, V, L, w, cb, contact)
            return OK, H, V, HA, VA, LB, it, rx, rz
        det = j00 * j11 - j01 * j10
        if det == 0.0:
            dH, dV = -rx * EA / L, -rz * EA / L
        else:  # Newton step, 2x2 Cramer's rule
            dH = (-rx * j11 + rz * j01) / det
            dV = (-rz * j00 + rx * j10) / det
        step = _damped_step(H, V, dH, dV, lim)
        # backtrack on the residual norm (slack lines are strongly nonlinear)
        Hn, Vn = H, V
        sp = (xs, zs, j00, j01, j10, j11)
        rxn, rzn, rnn = rx, rz, rn
        for _ in range(40):
            Hn, Vn = H + step * dH, V + step * dV
            sp = _span(Hn, Vn, L, EA, w, cb, contact)
            rxn, rzn = sp[0] - x, sp[1] - z
            rnn = max(abs(rxn), abs(rzn))
            if rnn < rn or step < 1e-6:
                break
            step *= 0.5
        H, V = Hn, Vn
        xs, zs, j00, j01, j10, j11 = sp
        rx, rz, rn = rxn, rzn, rnn
    return NOT_CONVERGED, H, V, 0.0, 0.0, 0.0, max_iter, rx, rz


def solve_error(status: int, x: float, z: float, L: float, max_strain: float, max_iter: int,
                residual=None) -> LineSolveError:
    """The :class:`LineSolveError` of a failed :func:`_solve` (status code)."""
    if status == BELOW_ANCHOR:
        return LineSolveError(f"fairlead must be above the anchor (height above anchor {z:g} m)")
    if status == TOO_SHORT:
        return LineSolveError(
            f"line cannot reach its anchor: fairlead-anchor distance {math.hypot(x, z):.6g} m exceeds the "
            f"unstretched length {L:.6g} m by more than {100 * max_strain:g}% strain")
    return LineSolveError(f"catenary Newton iteration did not converge in {max_iter} iterations "
                          f"(x = {x:.6g} m, z = {z:.6g} m, residual {residual})")


def solve_catenary(x: float, z: float, p: LineProperties, guess: tuple[float, float] | None = None, *,
                   tol: float = 1e-11, max_iter: int = 100, max_strain: float = 0.5) -> CatenarySolution:
    """Fairlead tension (H, V) of a line whose fairlead is at horizontal distance x >= 0
    and height z > 0 above its anchor [m]. Damped Newton on eqs. (B-1)-(B-8) (see
    :func:`catenary_span`) with analytic Jacobian, converged to |residual| < tol L.

    ``guess``: warm start (H, V) (e.g. last step's solution); it changes the iteration
    count, not the answer (beyond tol). Special cases: a line with more length than it
    needs to reach the fairlead vertically lies slack on the seabed (H = 0, the hanging
    part vertical). Raises :class:`LineSolveError` if the line would have to stretch
    more than ``max_strain`` to reach, or Newton does not converge.
    """
    x, z = float(x), float(z)  # numpy scalars make the scalar Newton loop ~5x slower
    H0, V0 = (float(guess[0]), float(guess[1])) if guess is not None and guess[0] > 0.0 else (0.0, 0.0)
    st, H, V, HA, VA, LB, it, rx, rz = _solve(x, z, p.L, p.EA, p.w, p.cb, p.contact, H0, V0, tol, max_iter,
                                             max_strain)
    if st != OK:
        raise solve_error(st, x, z, p.L, max_strain, max_iter, (rx, rz))
    return CatenarySolution(float(H), float(V), float(HA), float(VA), float(LB), it)


# -----------------------------------------------------------------------------------
# Multi-segment lines with point loads (clump weights, buoys) at the junctions
# -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class SegmentedLine:
    """A line of homogeneous pieces in series, listed from the anchor to the fairlead:
    ``pieces`` = ((L, EA, w), ...) [m, N, N/m]; ``loads``: net downward point load at each
    junction [N] (clump weight in water > 0, buoy net buoyancy < 0), len(pieces) - 1 of
    them; cb, contact as for :class:`LineProperties` (friction on every grounded piece)."""

    pieces: tuple[tuple[float, float, float], ...]
    loads: tuple[float, ...] = ()
    cb: float = 0.0
    contact: bool = True

    @property
    def L(self) -> float:
        return sum(p[0] for p in self.pieces)

    def equivalent(self) -> LineProperties:
        """Homogeneous line of the same length and total weight (for starting guesses)."""
        W = sum(p[0] * p[2] for p in self.pieces) + sum(self.loads)
        L = self.L
        EA = L / sum(p[0] / p[1] for p in self.pieces)
        return LineProperties(L, EA, max(W / L, 1e-3 * max(p[2] for p in self.pieces)), self.cb, self.contact)


def segmented_span(H: float, V: float, line: SegmentedLine):
    """Fairlead position (x_F, z_F) relative to the anchor of a segmented line with
    fairlead tension (H > 0, V); also (HA, VA, LB) at the anchor, the junction
    positions (x, z) relative to the anchor (anchor -> fairlead order), and whether a buoy
    lies on the grounded part.

    Walks down from the fairlead: each suspended piece obeys Jonkman (2007) eqs. (B-1),
    (B-2) between its top vertical tension V_t and bottom V_b = V_t - w L (the horizontal
    tension H is the same in every suspended piece); a junction load W_j reduces the
    vertical tension below it by W_j. Where the vertical tension reaches zero (contact
    allowed) the line touches down, as in eqs. (B-7), (B-8); on the grounded part the
    horizontal tension falls by cb w per unit length (Coulomb friction) down to zero.
    A buoy on the grounded part would lift it: that is not modelled (the buoy is ignored
    there and the last returned flag is True; :func:`solve_segmented` rejects such a
    solution).
    """
    pieces, loads = line.pieces, line.loads
    n = len(pieces)
    sx = sz = 0.0  # fairlead minus current point
    Vt = V
    marks = []  # (sx, sz) at the junctions, fairlead -> anchor
    grounded_from = None  # (piece index, grounded length of that piece)
    LB = 0.0
    buoy_grounded = False
    for k in range(n - 1, -1, -1):
        L, EA, w = pieces[k]
        Vb = Vt - w * L
        if line.contact and Vt <= 0.0:
            grounded_from = (k, L)
            break
        if line.contact and Vb < 0.0:
            Ls = Vt / w
            a = Vt / H
            sx += H / w * math.asinh(a) + H * Ls / EA
            sz += H / w * (math.sqrt(1.0 + a * a) - 1.0) + Vt * Vt / (2.0 * EA * w)
            grounded_from = (k, L - Ls)
            break
        a, b = Vt / H, Vb / H
        sx += H / w * (math.asinh(a) - math.asinh(b)) + H * L / EA
        sz += H / w * (math.sqrt(1.0 + a * a) - math.sqrt(1.0 + b * b)) + (Vt * L - 0.5 * w * L * L) / EA
        if k > 0:
            marks.append((sx, sz))
            Vt = Vb - loads[k - 1]
    HA, VA = H, 0.0
    if grounded_from is None:
        VA = Vb  # vertical tension at the anchor (> 0: the line pulls it up)
    else:
        k, lg = grounded_from
        Hc = H
        gx = 0.0
        for j in range(k, -1, -1):
            L, EA, w = pieces[j]
            lj = lg if j == k else L
            if j < k and loads[j] < 0.0:
                buoy_grounded = True  # the span is then not physical (see docstring)
            LB += lj
            drop = line.cb * w * lj
            if Hc - drop >= 0.0:
                gx += lj + (Hc * lj - 0.5 * line.cb * w * lj * lj) / EA
                Hc -= drop
            else:
                gx += lj + Hc * Hc / (2.0 * line.cb * w * EA)
                Hc = 0.0
            if j > 0:
                marks.append((sx + gx, sz))  # grounded junction: at anchor level
        HA = Hc
        sx += gx
    xF, zF = sx, sz
    junctions = [(xF - mx, zF - mz) for (mx, mz) in marks][::-1]
    return xF, zF, HA, VA, LB, junctions, buoy_grounded


def solve_segmented(x: float, z: float, line: SegmentedLine, guess: tuple[float, float] | None = None, *,
                    tol: float = 1e-11, max_iter: int = 100, max_strain: float = 0.5) -> CatenarySolution:
    """(H, V) of a segmented line whose fairlead is at (x, z) from its anchor: Newton on
    :func:`segmented_span` with a central-difference Jacobian (relative step 1e-6), same
    damping and backtracking as :func:`solve_catenary`, converged to |residual| < tol L."""
    x, z = float(x), float(z)
    if z <= 0.0:
        raise LineSolveError(f"fairlead must be above the anchor (height above anchor {z:g} m)")
    L = line.L
    if math.hypot(x, z) > L * (1.0 + max_strain):
        raise LineSolveError(f"line cannot reach its anchor: fairlead-anchor distance {math.hypot(x, z):.6g} m "
                             f"exceeds the unstretched length {L:.6g} m by more than {100 * max_strain:g}% strain")
    if line.contact:
        T, Ls = hanging_tension(z, line)
        if Ls < L and x <= (L - Ls) * (1.0 + 1e-12):
            from_top = 0.0
            for k in range(len(line.pieces) - 1, 0, -1):
                from_top += line.pieces[k][0]
                if from_top > Ls and line.loads[k - 1] < 0.0:
                    raise LineSolveError("a buoy lies on the grounded part of the slack line (it would lift "
                                         "the line off the seabed there): not supported by the quasi-static model")
            return CatenarySolution(0.0, T, 0.0, 0.0, L - Ls, 0)  # slack, as solve_catenary
    eq = line.equivalent()
    H, V = guess if guess is not None and guess[0] > 0.0 else initial_guess(x, z, eq)
    H, V = float(H), float(V)
    cap0 = eq.w * L

    def res(H, V):
        s = segmented_span(H, V, line)
        return s[0] - x, s[1] - z

    rx, rz = res(H, V)
    rn = max(abs(rx), abs(rz))
    for it in range(max_iter + 1):
        if rn < tol * L:
            _, _, HA, VA, LB, _, buoy = segmented_span(H, V, line)
            if buoy:
                raise LineSolveError("a buoy lies on the grounded part of the line (it would lift the line "
                                     "off the seabed there): not supported by the quasi-static model")
            return CatenarySolution(H, V, float(HA), float(VA), float(LB), it)
        hH, hV = 1e-6 * max(H, 1e-3 * cap0), 1e-6 * max(abs(V), 1e-3 * cap0)
        hH = min(hH, 0.5 * H)
        a1, b1 = res(H + hH, V)
        a2, b2 = res(H - hH, V)
        c1, d1 = res(H, V + hV)
        c2, d2 = res(H, V - hV)
        j00, j10 = (a1 - a2) / (2 * hH), (b1 - b2) / (2 * hH)
        j01, j11 = (c1 - c2) / (2 * hV), (d1 - d2) / (2 * hV)
        det = j00 * j11 - j01 * j10
        if det == 0.0 or not math.isfinite(det):
            raise LineSolveError("segmented line: singular Jacobian")
        dH = (-rx * j11 + rz * j01) / det
        dV = (-rz * j00 + rx * j10) / det
        step = _damped_step(H, V, dH, dV, cap0)
        for _ in range(40):
            Hn, Vn = H + step * dH, V + step * dV
            rxn, rzn = res(Hn, Vn)
            rnn = max(abs(rxn), abs(rzn))
            if rnn < rn or step < 1e-6:
                break
            step *= 0.5
        H, V, rx, rz, rn = Hn, Vn, rxn, rzn, rnn
    raise LineSolveError(f"segmented catenary Newton iteration did not converge (x = {x:.6g} m, z = {z:.6g} m)")


def hanging_tension(h: float, line: SegmentedLine) -> tuple[float, float]:
    """(T, Ls): vertical tension [N] at the top of a (segmented) line hanging vertically
    from a point h [m] above the seabed with its lower part resting there, and the
    unstretched hanging length [m]. The stretched length of the hanging part equals h
    (tension zero at the touchdown, growing upward by w per unit length and by the
    junction loads); the whole line hangs if it is too short (T = its weight)."""
    pieces, loads = line.pieces, line.loads

    def height(T):
        """(stretched height, unstretched length) hung from the top with top tension T."""
        hz = ls_tot = 0.0
        for k in range(len(pieces) - 1, -1, -1):
            L, EA, w = pieces[k]
            if T <= w * L:
                ls = T / w
                return hz + ls + T * T / (2.0 * EA * w), ls_tot + ls
            hz += L + (T * L - 0.5 * w * L * L) / EA
            ls_tot += L
            T -= w * L
            if k > 0:
                T -= loads[k - 1]
                if T <= 0.0:
                    return hz, ls_tot
        return hz, ls_tot

    if h <= 0.0:
        return 0.0, 0.0
    full_T = sum(p[0] * p[2] for p in pieces) + sum(loads)
    if height(full_T)[0] <= h:
        return full_T, line.L
    lo, hi = 0.0, full_T
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if height(mid)[0] < h:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-14 * full_T:
            break
    T = 0.5 * (lo + hi)
    return T, height(T)[1]
