"""Closed-form hydrodynamic data of slender vertical columns, in the WAMIT layout.

For tests and studies of the heading machinery that need data which are smooth in
heading over the full circle and not symmetric (an arbitrary layout of columns), and
for checks against the BEM data of a real hull in the long-wave limit. Not a substitute
for BEM: radiation and diffraction interaction between columns are ignored.

Column c: radius a_c, draft T_c, axis at (x_c, y_c) (earth/body x-y of the reference
point). Long-wave (G. I. Taylor) approximation with Airy kinematics (finite depth h):
* heave: Froude-Krylov pressure on the bottom, rho g pi a^2 cosh(k(h-T))/cosh(kh);
* horizontal: inertia coefficient Cm (2 for a circle), rho Cm pi a^2 int_{-T}^0 du/dt dz;
* moments about the origin r x F with the horizontal force at its centre of pressure;
each column's contribution carries the phase exp(-i k (x_c cos b + y_c sin b)) of the
incident wave at the column (WAMIT / paper convention, Re{X A e^{i omega t}}).
A model mean drift, smooth in heading, for the same layout:
X_d = rho g a (k a)^2 / (1 + (k a)^2) along the wave direction per column, with its
yaw moment about the origin.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..environment.waves import wave_number
from .wamit import DOFS


def _profiles(k, h, T):
    kh = k * h
    # cosh(k(h-T))/cosh(kh), and int_{-T}^0 cosh(k(z+h)) dz / sinh(kh), stable in deep water
    e = np.exp(-k * T)
    heave = (e + np.exp(-k * (2 * h - T))) / (1 + np.exp(-2 * kh))
    horiz = (1 - e - np.exp(-2 * kh) + np.exp(-k * (2 * h - T))) / (k * (1 - np.exp(-2 * kh)))
    # centre of pressure of the horizontal load, z_p = int z cosh / int cosh
    zs = np.linspace(-T, 0.0, 201)
    wz = np.cosh(np.minimum(np.multiply.outer(k, zs + h), 700.0))
    zp = np.trapezoid(wz * zs, zs, axis=-1) / np.trapezoid(wz, zs, axis=-1)
    return heave, horiz, zp


def column_excitation(omega, headings_deg, columns, *, rho=1025.0, g=9.80665, depth=200.0, cm=2.0) -> xr.DataArray:
    """First-order excitation per unit amplitude (omega, heading, dof), complex, [N/m, N m/m].
    ``columns``: iterable of (x_c, y_c, a_c, T_c) [m]."""
    w = np.asarray(omega, float)
    b = np.radians(np.asarray(headings_deg, float))
    k = wave_number(w, depth, g)
    X = np.zeros((len(w), len(b), 6), complex)
    cb, sb = np.cos(b)[None, :], np.sin(b)[None, :]
    for xc, yc, a, T in columns:
        hv, hz, zp = _profiles(k, depth, T)
        ph = np.exp(-1j * k[:, None] * (xc * cb + yc * sb))
        F3 = rho * g * np.pi * a**2 * hv[:, None] * ph
        Fh = 1j * rho * cm * np.pi * a**2 * (w**2 * hz)[:, None] * ph
        F1, F2 = Fh * cb, Fh * sb
        z = zp[:, None]
        X[..., 0] += F1
        X[..., 1] += F2
        X[..., 2] += F3
        X[..., 3] += yc * F3 - z * F2
        X[..., 4] += z * F1 - xc * F3
        X[..., 5] += xc * F2 - yc * F1
    return xr.DataArray(X, dims=("omega", "heading", "dof"),
                        coords={"omega": w, "heading": np.asarray(headings_deg, float), "dof": list(DOFS)},
                        name="excitation", attrs={"file": "<analytic columns>"})


def column_mean_drift(omega, headings_deg, columns, *, rho=1025.0, g=9.80665, depth=200.0) -> xr.DataArray:
    """Model mean drift per unit amplitude squared (omega, heading, dof) [N/m^2, N m/m^2]."""
    w = np.asarray(omega, float)
    b = np.radians(np.asarray(headings_deg, float))
    k = wave_number(w, depth, g)
    F = np.zeros((len(w), len(b), 6))
    cb, sb = np.cos(b)[None, :], np.sin(b)[None, :]
    for xc, yc, a, T in columns:
        d = (rho * g * a * (k * a) ** 2 / (1 + (k * a) ** 2))[:, None]
        F[..., 0] += d * cb
        F[..., 1] += d * sb
        F[..., 5] += xc * d * sb - yc * d * cb
    return xr.DataArray(F, dims=("omega", "heading", "dof"),
                        coords={"omega": w, "heading": np.asarray(headings_deg, float), "dof": list(DOFS)},
                        name="mean_drift", attrs={"file": "<analytic columns>"})


#: An asymmetric three-column layout (x, y, radius, draft) [m] used by tests and studies.
THREE_COLUMNS = ((40.0, 0.0, 6.0, 20.0), (-25.0, 35.0, 6.0, 20.0), (-30.0, -30.0, 8.0, 15.0))
