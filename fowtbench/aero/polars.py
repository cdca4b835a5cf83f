"""Airfoil polars of a whole blade, stacked for vectorised lookup at every node.

All polars are sampled at the union of their angle-of-attack grids: linear interpolation on
the union reproduces each polar's own piecewise-linear curve exactly (a breakpoint of one polar
is a point on the straight segment of another), so a node's (Cl, Cd, Cm) is one
``searchsorted`` and one gather for all nodes at once. Angles are wrapped into [-pi, pi)
(AeroDyn's polars cover -180..180 deg).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np


@dataclass(frozen=True)
class PolarSet:
    """alpha (m,) [rad], increasing, -pi..pi; cl, cd, cm (n_polars, m); names (n_polars,)."""

    alpha: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    names: tuple

    @classmethod
    def from_polars(cls, polars: Sequence) -> tuple["PolarSet", np.ndarray]:
        """(PolarSet of the distinct polars, index of each given polar in it). ``polars``:
        objects with ``name``, ``alpha`` [rad], ``cl``, ``cd`` and optional ``cm``."""
        uniq, ids = [], []
        for p in polars:
            for j, q in enumerate(uniq):
                if q is p:
                    ids.append(j)
                    break
            else:
                uniq.append(p)
                ids.append(len(uniq) - 1)
        grid = np.unique(np.concatenate([np.asarray(p.alpha, float) for p in uniq]))
        cm = [np.zeros_like(p.alpha) if getattr(p, "cm", None) is None else p.cm for p in uniq]
        return cls(grid, np.stack([np.interp(grid, p.alpha, p.cl) for p in uniq]),
                   np.stack([np.interp(grid, p.alpha, p.cd) for p in uniq]),
                   np.stack([np.interp(grid, p.alpha, c) for p, c in zip(uniq, cm)]),
                   tuple(p.name for p in uniq)), np.array(ids, dtype=np.int64)

    def lookup(self, ids: np.ndarray, alpha: np.ndarray):
        """(cl, cd, cm) at ``alpha`` [rad] (any shape) for polars ``ids`` (same shape)."""
        a = (np.asarray(alpha, float) + math.pi) % (2.0 * math.pi) - math.pi
        g = self.alpha
        a = np.clip(a, g[0], g[-1])
        j = np.clip(np.searchsorted(g, a, side="right") - 1, 0, len(g) - 2)
        w = (a - g[j]) / (g[j + 1] - g[j])
        return tuple(T[ids, j] * (1.0 - w) + T[ids, j + 1] * w for T in (self.cl, self.cd, self.cm))
