"""The paper's problem: maximise ∫ z ds (eq. MaxZ_OPF1 for piecewise-linear z, MaxZ_OPF2 for B-spline z).

∫ z ds is linear in the profile's variables (trapezoid weights of the nodes, or the integrals of the
basis functions), and so are the rows; the problem is an LP.
"""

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


# in the problem's time unit (pathpacer.scaling), where z is of order one: 1e-3 of a typical path speed
FREE_END_FLOOR = 1e-6


def node_bounds(z_caps: np.ndarray, z_start, z_end) -> tuple[np.ndarray, np.ndarray]:
    """0 ≤ x_i ≤ cap_i, with the first and last fixed to the squared boundary path speeds [1/s²].

    (For a clamped B-spline the first and last control points are z at the ends, so this serves both.)
    ``z_start``, ``z_end``: a number fixes the end variable; a sequence fixes the first (last) few variables,
    from the end inwards (a B-spline with a given end slope); None leaves it free, but at least FREE_END_FLOOR
    (a rest end of the B-spline method, on a stretched parameter: there w = σ̇² > 0, and a w that vanished there
    with its slope would never set off).
    """
    lower = np.zeros(z_caps.size)
    upper = z_caps.copy()
    for values, columns in ((z_start, np.arange(z_caps.size)), (z_end, np.arange(z_caps.size)[::-1])):
        if values is None:
            lower[columns[0]] = min(FREE_END_FLOOR, upper[columns[0]])
            continue
        for column, value in zip(columns, np.atleast_1d(np.asarray(values, dtype=float))):
            lower[column] = upper[column] = value
    return lower, upper


def build_max_speed_lp(weights: np.ndarray, rows: LinearRows, col_caps: np.ndarray,
                       z_start: float, z_end: float) -> LinearProgram:
    """``weights`` give ∫ z ds = weights · x; ``col_caps`` upper bounds of x (inf where none)."""
    col_lower, col_upper = node_bounds(col_caps, z_start, z_end)
    return LinearProgram(weights, rows.A, rows.lower, rows.upper, col_lower, col_upper)
