"""3D beam elements with consistent mass: Euler-Bernoulli and Timoshenko.

The element is SubDyn's (Wang & Jonkman, DeepWind 2025, slide 10: "SubDyn is a
linear-frame finite-element solver", EoM M U'' + C U' + K U = F): two nodes, six DOFs
each, ``[ux, uy, uz, rx, ry, rz]`` (m, rad), in the order node 1, node 2.

Local frame: x along the element from node 1 to node 2; y and z principal axes of the
section. Bending in the local x-y plane (v, rz) uses ``EIz``; bending in x-z (w, ry)
uses ``EIy`` (with ry = -dw/dx, hence the sign flips of the coupling terms).

Timoshenko elements use the interdependent interpolation (Friedman & Kosmatka 1993,
Computers & Structures 47:473): cubic deflection and quadratic rotation shape functions
that solve the homogeneous Timoshenko equations exactly, with ``phi = 12 EI / (kGA L^2)``.
With phi = 0 they reduce to the Hermite cubics of the Euler-Bernoulli element. The
element mass and stiffness matrices are integrated from those shape functions by Gauss
quadrature (exact: the integrands are polynomials of degree <= 6), so one code path
serves both theories and the closed-form stiffness is a check, not an input.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ELEMENT_TYPES = ("euler_bernoulli", "timoshenko")

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(5)  # exact to degree 9 on [-1, 1]


@dataclass(frozen=True)
class BeamProps:
    """Sectional properties of a beam (per unit length), local section axes y, z.

    EA [N]; EIy, EIz [N m^2] bending stiffness about local y and z; GJ [N m^2];
    kGAy, kGAz [N] shear stiffness (shear correction factor included) for shear along
    local y and z (only Timoshenko elements use them); m [kg/m] mass per length;
    rho_Iy, rho_Iz, rho_J [kg m] mass moments of inertia per length about y, z, x
    (rotary inertia; ``rho_J = rho_Iy + rho_Iz`` for a solid of one material).
    """

    EA: float
    EIy: float
    EIz: float
    GJ: float
    kGAy: float
    kGAz: float
    m: float
    rho_Iy: float
    rho_Iz: float
    rho_J: float

    def scaled(self, **factors: float) -> "BeamProps":
        d = dict(self.__dict__)
        for k, f in factors.items():
            d[k] = d[k] * f
        return BeamProps(**d)


def tube_shear_factor(D: float, t: float, nu: float) -> float:
    """Cowper's (1966, J. Appl. Mech. 33:335) shear coefficient of a hollow circular
    section, outer diameter D, wall thickness t [m], Poisson ratio nu [-]."""
    c = (D - 2.0 * t) / D
    c2 = c * c
    return 6.0 * (1.0 + nu) * (1.0 + c2) ** 2 / ((7.0 + 6.0 * nu) * (1.0 + c2) ** 2 + (20.0 + 12.0 * nu) * c2)


def circular_tube(D: float, t: float, E: float, G: float, rho: float) -> BeamProps:
    """Properties of a circular tube (SubDyn's circular member), D outer diameter and t
    wall thickness [m] (t = D/2 for a solid rod), E, G [Pa], rho [kg/m^3]."""
    Di = D - 2.0 * t
    A = np.pi / 4.0 * (D**2 - Di**2)
    I = np.pi / 64.0 * (D**4 - Di**4)
    J = 2.0 * I
    nu = E / (2.0 * G) - 1.0
    k = tube_shear_factor(D, t, nu)
    return BeamProps(E * A, E * I, E * I, G * J, k * G * A, k * G * A, rho * A, rho * I, rho * I, rho * J)


def general_section(E: float, G: float, rho: float, A: float, Iy: float, Iz: float, J: float,
                    kappa_y: float, kappa_z: float) -> BeamProps:
    """Properties of a general section from geometry: area A [m^2], second moments Iy, Iz
    and torsion constant J [m^4], shear coefficients kappa_y, kappa_z [-]."""
    return BeamProps(E * A, E * Iy, E * Iz, G * J, kappa_y * G * A, kappa_z * G * A, rho * A, rho * Iy, rho * Iz,
                     rho * (Iy + Iz))


def _planar_shapes(xi: np.ndarray, L: float, phi: float):
    """Interdependent Timoshenko shape functions on xi = x/L in [0, 1] for the planar DOFs
    (v1, t1, v2, t2) with t = dv/dx in the Euler-Bernoulli limit (phi = 0).

    Returns Nv, dNv/dx, Nt, dNt/dx, each (len(xi), 4). Friedman & Kosmatka (1993).
    """
    f = 1.0 / (1.0 + phi)
    x1, x2, x3 = xi, xi**2, xi**3
    Nv = f * np.stack([2 * x3 - 3 * x2 - phi * x1 + 1 + phi,
                       L * (x3 - (2 + phi / 2) * x2 + (1 + phi / 2) * x1),
                       -2 * x3 + 3 * x2 + phi * x1,
                       L * (x3 - (1 - phi / 2) * x2 - (phi / 2) * x1)], axis=1)
    dNv = f / L * np.stack([6 * x2 - 6 * x1 - phi + 0 * x1,
                            L * (3 * x2 - (4 + phi) * x1 + (1 + phi / 2)),
                            -6 * x2 + 6 * x1 + phi,
                            L * (3 * x2 - (2 - phi) * x1 - phi / 2)], axis=1)
    Nt = f * np.stack([6.0 / L * (x2 - x1),
                       3 * x2 - (4 + phi) * x1 + 1 + phi,
                       -6.0 / L * (x2 - x1),
                       3 * x2 - (2 - phi) * x1], axis=1)
    dNt = f / L * np.stack([6.0 / L * (2 * x1 - 1),
                            6 * x1 - (4 + phi),
                            -6.0 / L * (2 * x1 - 1),
                            6 * x1 - (2 - phi)], axis=1)
    return Nv, dNv, Nt, dNt


def planar_bending(L: float, EI: float, kGA: float, m: float, rho_I: float, timoshenko: bool,
                   rotary_inertia: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """4x4 stiffness and consistent mass of planar bending, DOFs (v1, t1, v2, t2),
    t = rotation of the section (= dv/dx for Euler-Bernoulli).

    Stiffness energy: EI (t')^2 + kGA (v' - t)^2 (second term only for Timoshenko; it is
    identically zero for phi = 0); kinetic energy: m v^2 + rho_I t^2.
    """
    phi = 12.0 * EI / (kGA * L * L) if timoshenko else 0.0
    xi = 0.5 * (_GAUSS_X + 1.0)
    w = 0.5 * L * _GAUSS_W
    Nv, dNv, Nt, dNt = _planar_shapes(xi, L, phi)
    K = EI * (dNt.T * w) @ dNt
    if timoshenko:
        gam = dNv - Nt
        K = K + kGA * (gam.T * w) @ gam
    M = m * (Nv.T * w) @ Nv
    if rotary_inertia:
        M = M + rho_I * (Nt.T * w) @ Nt
    return K, M


def local_matrices(L: float, p: BeamProps, element_type: str = "euler_bernoulli",
                   rotary_inertia: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """12x12 local stiffness and consistent mass of a 3D beam element of length L [m].

    DOFs [u1, v1, w1, rx1, ry1, rz1, u2, ...] in the element frame (x along the axis).
    """
    if element_type not in ELEMENT_TYPES:
        raise ValueError(f"unknown beam element type {element_type!r}; expected one of {ELEMENT_TYPES}")
    if not L > 0:
        raise ValueError(f"beam element length must be positive, got {L}")
    timo = element_type == "timoshenko"
    K = np.zeros((12, 12))
    M = np.zeros((12, 12))
    # axial (0, 6) and torsion (3, 9): linear shape functions
    bar_k = np.array([[1.0, -1.0], [-1.0, 1.0]]) / L
    bar_m = np.array([[2.0, 1.0], [1.0, 2.0]]) * L / 6.0
    # torsional inertia is always kept (without it torsion has no mass); ``rotary_inertia``
    # switches the bending rotary inertia (Rayleigh's correction) only
    for idx, k, mm in (((0, 6), p.EA, p.m), ((3, 9), p.GJ, p.rho_J)):
        ii = np.ix_(idx, idx)
        K[ii] += k * bar_k
        M[ii] += mm * bar_m
    # bending in x-y: v (1, 7) and rz (5, 11), rz = +dv/dx
    Kb, Mb = planar_bending(L, p.EIz, p.kGAy, p.m, p.rho_Iz, timo, rotary_inertia)
    idx = (1, 5, 7, 11)
    K[np.ix_(idx, idx)] += Kb
    M[np.ix_(idx, idx)] += Mb
    # bending in x-z: w (2, 8) and ry (4, 10), ry = -dw/dx: flip the rotation DOFs
    Kb, Mb = planar_bending(L, p.EIy, p.kGAz, p.m, p.rho_Iy, timo, rotary_inertia)
    S = np.diag([1.0, -1.0, 1.0, -1.0])
    idx = (2, 4, 8, 10)
    K[np.ix_(idx, idx)] += S @ Kb @ S
    M[np.ix_(idx, idx)] += S @ Mb @ S
    return K, M


def element_frame(p1: np.ndarray, p2: np.ndarray, ref: np.ndarray | None = None) -> np.ndarray:
    """3x3 matrix whose rows are the element's local x, y, z axes in global coordinates.

    x = (p2 - p1)/L. The local z axis is the part of ``ref`` normal to x; by default ref
    is global Z, or global X for a (nearly) vertical element (then local z = global X,
    local y = z x x). For circular sections the choice does not matter.
    """
    d = np.asarray(p2, float) - np.asarray(p1, float)
    L = float(np.linalg.norm(d))
    ex = d / L
    if ref is None:
        ref = np.array([1.0, 0.0, 0.0]) if abs(ex[2]) > 0.999 else np.array([0.0, 0.0, 1.0])
    ref = np.asarray(ref, float)
    ez = ref - ex * (ref @ ex)
    nz = np.linalg.norm(ez)
    if nz < 1e-8 * max(np.linalg.norm(ref), 1e-300):
        raise ValueError("section orientation vector is parallel to the element axis")
    ez = ez / nz
    ey = np.cross(ez, ex)
    return np.vstack([ex, ey, ez])


def global_matrices(p1, p2, props: BeamProps, element_type: str = "euler_bernoulli",
                    rotary_inertia: bool = True, ref=None) -> tuple[np.ndarray, np.ndarray]:
    """12x12 stiffness and mass of the element between points p1 and p2 in global axes:
    ``K_g = T^T K_l T`` with T = blockdiag(Lambda x 4), Lambda from :func:`element_frame`."""
    lam = element_frame(p1, p2, ref)
    L = float(np.linalg.norm(np.asarray(p2, float) - np.asarray(p1, float)))
    Kl, Ml = local_matrices(L, props, element_type, rotary_inertia)
    T = np.kron(np.eye(4), lam)
    return T.T @ Kl @ T, T.T @ Ml @ T
