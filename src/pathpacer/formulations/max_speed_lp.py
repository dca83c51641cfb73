"""The paper's problem (eq. MaxZ_OPF1): maximise ∫ z ds for a piecewise-linear z, as an LP in z_0 … z_N."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .rows import LinearRows


@dataclass(frozen=True)
class LinearProgram:
    """maximise c·x subject to row_lower ≤ A x ≤ row_upper, col_lower ≤ x ≤ col_upper (A sparse CSR)."""

    c: np.ndarray
    A: sp.csr_matrix
    row_lower: np.ndarray
    row_upper: np.ndarray
    col_lower: np.ndarray
    col_upper: np.ndarray
    maximize: bool = True


def trapezoid_weights(grid: np.ndarray) -> np.ndarray:
    """w with w·z = Σ ½ (z_k + z_{k+1}) Δ_k, the exact integral of a piecewise-linear z."""
    delta = np.diff(grid)
    weights = np.zeros(grid.size)
    weights[:-1] += 0.5 * delta
    weights[1:] += 0.5 * delta
    return weights


def node_bounds(z_caps: np.ndarray, z_start: float, z_end: float) -> tuple[np.ndarray, np.ndarray]:
    """0 ≤ z_k ≤ cap_k, with z_0 and z_N fixed to the squared boundary path speeds [1/s²]."""
    lower = np.zeros(z_caps.size)
    upper = z_caps.copy()
    lower[0] = upper[0] = z_start
    lower[-1] = upper[-1] = z_end
    return lower, upper


def build_max_speed_lp(grid: np.ndarray, rows: LinearRows, z_caps: np.ndarray,
                       z_start: float, z_end: float) -> LinearProgram:
    col_lower, col_upper = node_bounds(z_caps, z_start, z_end)
    return LinearProgram(trapezoid_weights(grid), rows.A, rows.lower, rows.upper, col_lower, col_upper)
