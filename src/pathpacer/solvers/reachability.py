"""Reachability analysis for the piecewise-linear max-speed LP (compiled: rust/src/reachability.rs).

Every row of the piecewise-linear method couples only the two nodes of one interval (both interval ends,
inner points, friction-reversal points, repair points, and the linearised viscous-friction rows of each
sequential step): lower ≤ α z_k + β z_{k+1} ≤ upper. Backward controllable sets and a greedy forward pass
solve that in O(N): the greedy profile is pointwise the largest one reachable, which is the LP's optimum
wherever the binding rows are monotone (opposite signs of α and β); near a joint reversal, where the LP's
optimum makes z alternate from node to node, the greedy one is smoother and slightly slower
(docs/methods.md, "Reachability and the exact LP"). The forward pass also finds, at every node, the top of the
set reachable from the start: no profile has more z there, so w · top bounds the LP's optimum (``shortfall``).
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from .. import _core
from ..formulations.max_speed_lp import node_bounds
from ..formulations.rows import reference_free, row_blocks
from . import highs
from .status import SolverOutcome, Status
from .whole import rows_by_batch

BACKEND = "reachability"


class Reachability:
    """The greedy optimum over every row of all batches so far; the rows that no reference profile changes are
    converted once per batch, the viscous-friction tangents at every step."""

    def __init__(self, family, bounds, col_caps, z_start, z_end):
        self.family, self.bounds = family, bounds
        self.col_caps, self.z_start, self.z_end = col_caps, z_start, z_end
        self.col_lower, self.col_upper = node_bounds(col_caps, z_start, z_end)
        self._exact = None  # HiGHS, only to confirm an infeasible problem or where the greedy one may be short
        self.weights = family.objective_weights()
        self._fixed: dict[int, tuple] = {}  # id of a batch → its reference-free rows, converted

    def rows(self, batches, x_reference=None):
        """Every row of ``batches`` at ``x_reference`` (for a diagnosis)."""
        z_ref = None if x_reference is None else np.concatenate([b.maps.value @ x_reference for b in batches])
        return rows_by_batch(batches, self.bounds, z_ref)

    def solve(self, batches, x_reference=None, coarse: bool = False) -> SolverOutcome:
        """``coarse`` is for row generation: this solves over every row anyway."""
        parts = []
        for batch in batches:
            fixed = reference_free(self.bounds, batch.at)
            if id(batch) not in self._fixed:
                self._fixed[id(batch)] = _pair_rows(batch, row_blocks(batch.at, self.bounds, velocity_rows=batch.velocity,
                                                                      quantities=fixed))
            parts.append(self._fixed[id(batch)])
            moving = set(self.bounds) - fixed
            if moving:
                z_ref = None if x_reference is None else batch.maps.value @ x_reference
                parts.append(_pair_rows(batch, row_blocks(batch.at, self.bounds, velocity_rows=batch.velocity,
                                                          z_reference=z_ref, z_caps=batch.caps, quantities=moving)))
        interval, alpha, beta, lower, upper = (np.concatenate(column) for column in zip(*parts))
        interval = interval.astype(np.int64, copy=False)
        start = time.perf_counter()
        z, failed, top = _core.reachability(interval, alpha, beta, lower, upper, self.col_lower, self.col_upper)
        elapsed = time.perf_counter() - start
        if failed >= 0:
            return self._exactly(batches, x_reference, elapsed)
        if np.any(z >= 0.1 * _core.NO_CAP):
            k = int(np.argmax(z))
            return SolverOutcome(Status.SOLVER_ERROR, None, np.nan, elapsed, BACKEND,
                                 f"the limits do not bound the path speed at s = {self.family.grid[k]:.4f}")
        # its iterations: the stages of the backward pass (one pair of two-variable LPs per interval)
        return SolverOutcome(Status.OPTIMAL, z, float(self.weights @ z), elapsed, BACKEND, "greedy profile",
                             z.size - 1)


    def _exactly(self, batches, x_reference, elapsed) -> SolverOutcome:
        """The exact LP's outcome (HiGHS), its solve time with ``elapsed`` added. On a problem the greedy pass
        found infeasible it has the last word: a problem infeasible by less than HiGHS's tolerance (1e-7) is
        feasible to it, and its optimum is returned for the dense check to judge, as with solver="highs";
        otherwise INFEASIBLE, which the planner's diagnosis (HiGHS too) explains."""
        if self._exact is None:
            self._exact = highs.engine(self.family, self.bounds, self.col_caps, self.z_start, self.z_end)
        outcome = self._exact.solve(batches, x_reference)
        return replace(outcome, solve_time_s=outcome.solve_time_s + elapsed)


def shortfall(z, top, weights) -> float:
    """w · (top − z) / w · z: at least how much more ∫z the LP's optimum may have than the greedy profile z,
    relative to it, by the reachable sets' tops ``top`` (``_core.reachability(..., tops=True)``'s third result)."""
    total = float(weights @ z)
    gap = float(weights @ np.maximum(top - z, 0.0))
    return gap / total if total > 0 else (np.inf if gap > 0 else 0.0)


def _pair_rows(batch, blocks):
    """The rows of ``blocks`` (at the batch's points) as (interval k, α, β, lower, upper), flat: each row reads
    lower ≤ α z_k + β z_{k+1} ≤ upper."""
    columns, values, _ = batch.maps.banded()
    out = []
    for block in blocks:
        p = block.points
        value, slope = values[0, p], values[1, p]  # (M', 2): weights of z_k and z_{k+1}
        alpha = block.coef_z * value[:, :1] + block.coef_dz * slope[:, :1]
        beta = block.coef_z * value[:, 1:] + block.coef_dz * slope[:, 1:]
        lower, upper = block.lower - block.constant, block.upper - block.constant
        interval = np.broadcast_to(columns[p, :1], alpha.shape)
        keep = np.ones(alpha.shape, dtype=bool) if block.keep is None else block.keep
        out.append((interval[keep], alpha[keep], beta[keep], lower[keep], upper[keep]))
    if not out:
        empty = np.empty(0)
        return np.empty(0, dtype=np.int64), empty, empty, empty, empty
    return tuple(np.concatenate(column) for column in zip(*out))


def engine(family, bounds, col_caps, z_start, z_end):
    return Reachability(family, bounds, col_caps, z_start, z_end)
