"""The conventional baseline (Verscheure et al. 2009): minimise travel time as a second-order cone program.

Variables x = (z_0 … z_N, e_0 … e_N, w_0 … w_{N-1}); e_k ≤ √z_k and w_k ≥ 1 / (e_k + e_{k+1}), so that
Σ 2 Δ_k w_k is the travel time of the piecewise-linear z. Cone form (Clarabel's): A x + s = b, s ∈ K.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .max_speed_lp import node_bounds
from .rows import ConeRows, LinearRows


@dataclass(frozen=True)
class ConicProgram:
    """minimise q·x subject to A x + s = b with s in ``cones``: ("zero", n), ("nonneg", n), ("soc", 3) blocks, in order."""

    q: np.ndarray
    A: sp.csc_matrix
    b: np.ndarray
    cones: tuple[tuple[str, int], ...]
    n_z: int


def build_min_time_socp(grid: np.ndarray, rows: LinearRows, z_caps: np.ndarray,
                        z_start: float, z_end: float, exact: ConeRows | None = None) -> ConicProgram:
    """``exact``: limits taken exactly as second-order cones ‖B z‖ ≤ radius (a frame point's acceleration norm)."""
    n = grid.size
    N = n - 1
    n_var = 2 * n + N
    z = np.arange(n)
    e = n + np.arange(n)
    w = 2 * n + np.arange(N)
    delta = np.diff(grid)

    q = np.zeros(n_var)
    q[w] = 2.0 * delta

    blocks_A, blocks_b, cones = [], [], []

    # equalities: boundary speeds
    blocks_A.append(sp.csr_matrix(([1.0, 1.0], ([0, 1], [z[0], z[-1]])), shape=(2, n_var)))
    blocks_b.append(np.array([z_start, z_end]))
    cones.append(("zero", 2))

    # inequalities A_row z ≤ upper and −A_row z ≤ −lower, velocity caps, z ≥ 0
    col_lower, col_upper = node_bounds(z_caps, z_start, z_end)
    A_rows = sp.hstack([rows.A, sp.csr_matrix((rows.count, n + N))]).tocsr()
    finite_up = np.isfinite(rows.upper)
    finite_lo = np.isfinite(rows.lower)
    capped = np.flatnonzero(np.isfinite(col_upper))
    eye_z = sp.eye(n, n_var, format="csr")
    blocks_A += [A_rows[finite_up], -A_rows[finite_lo], eye_z[capped], -eye_z]
    blocks_b += [rows.upper[finite_up], -rows.lower[finite_lo], col_upper[capped], -col_lower]
    cones.append(("nonneg", int(finite_up.sum() + finite_lo.sum() + capped.size + n)))

    # e_k² ≤ z_k:  ‖(2 e_k, z_k − 1)‖ ≤ z_k + 1
    soc_rows, soc_cols, soc_vals, soc_b = [], [], [], []
    for offset, (col, val, const) in enumerate([((z,), (-1.0,), 1.0), ((e,), (-2.0,), 0.0), ((z,), (-1.0,), -1.0)]):
        for c_idx, v in zip(col, val):
            soc_rows.append(3 * np.arange(n) + offset)
            soc_cols.append(c_idx)
            soc_vals.append(np.full(n, v))
        soc_b.append((offset, const))
    first = _assemble_soc(soc_rows, soc_cols, soc_vals, soc_b, n, n_var)

    # w_k (e_k + e_{k+1}) ≥ 1:  ‖(2, e_k + e_{k+1} − w_k)‖ ≤ e_k + e_{k+1} + w_k
    soc_rows, soc_cols, soc_vals = [], [], []
    for offset, terms in enumerate([[(e[:-1], -1.0), (e[1:], -1.0), (w, -1.0)], [],
                                    [(e[:-1], -1.0), (e[1:], -1.0), (w, 1.0)]]):
        for col, v in terms:
            soc_rows.append(3 * np.arange(N) + offset)
            soc_cols.append(col)
            soc_vals.append(np.full(N, v))
    second = _assemble_soc(soc_rows, soc_cols, soc_vals, [(0, 0.0), (1, 2.0), (2, 0.0)], N, n_var)

    for A_block, b_block in (first, second):
        blocks_A.append(A_block)
        blocks_b.append(b_block)
    cones += [("soc", 3)] * (n + N)

    if exact is not None and exact.radius.size:
        # ‖B_i z‖ ≤ radius_i: the slack (radius_i, B_i z) in the cone, i.e. rows (0, −B_i) with b (radius_i, 0, 0)
        K = exact.radius.size
        stacked = sp.vstack([sp.csr_matrix((K, n_var)), -sp.hstack([exact.B, sp.csr_matrix((2 * K, n + N))])],
                            format="csr")
        source = np.empty(3 * K, dtype=int)  # each cone's three rows together: its lead (zero) row, its B rows
        source[0::3], source[1::3], source[2::3] = np.arange(K), K + 2 * np.arange(K), K + 2 * np.arange(K) + 1
        blocks_A.append(stacked[source])
        b = np.zeros(3 * K)
        b[0::3] = exact.radius
        blocks_b.append(b)
        cones += [("soc", 3)] * K

    A = sp.vstack(blocks_A).tocsc()
    return ConicProgram(q, A, np.concatenate(blocks_b), tuple(cones), n)


def _assemble_soc(rows, cols, vals, constants, count, n_var):
    A = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(3 * count, n_var))
    b = np.zeros(3 * count)
    for offset, const in constants:
        b[offset::3] = const
    return A, b
