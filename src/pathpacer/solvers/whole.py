"""The problem built whole for every step and handed to one solve function: for a backend that keeps no model
to add rows to (Clarabel, an interior-point method, has no warm start)."""

from __future__ import annotations

import numpy as np

from ..formulations.rows import build_rows, reference_free, stacked


class WholeProblem:
    """Solves ``family.problem(...)`` (all rows of all batches) with ``solve`` at every step."""

    def __init__(self, family, bounds, col_caps, z_start, z_end, solve):
        self.family, self.bounds, self.col_caps, self.z_start, self.z_end = family, bounds, col_caps, z_start, z_end
        self._solve = solve

    def rows(self, batches, x_reference=None):
        z_ref = None if x_reference is None else np.concatenate([b.maps.value @ x_reference for b in batches])
        return rows_by_batch(batches, self.bounds, z_ref)

    def solve(self, batches, x_reference=None, coarse: bool = False):
        """``coarse`` is for row generation; a whole problem has every row anyway."""
        problem = self.family.problem(self.rows(batches, x_reference), self.col_caps, self.z_start, self.z_end)
        return self._solve(problem)


def rows_by_batch(batches, bounds, z_ref):
    """The rows of each batch of points, batch after batch: a repair round's rows extend the last round's.

    Within a batch, the rows that do not depend on the reference profile come first, built once."""
    parts, offsets = [], []
    for b in batches:
        fixed = reference_free(bounds, b.dynamics)
        if b.fixed_rows is None:
            b.fixed_rows = build_rows(b.maps, b.samples, bounds, b.dynamics, velocity_rows=b.velocity,
                                      quantities=fixed)
        parts.append(b.fixed_rows)
        offsets.append(b.index[0])
        moving = set(bounds) - fixed
        if moving:
            parts.append(build_rows(b.maps, b.samples, bounds, b.dynamics, velocity_rows=b.velocity,
                                    z_reference=None if z_ref is None else z_ref[b.index], z_caps=b.caps,
                                    quantities=moving))
            offsets.append(b.index[0])
    return parts[0] if len(parts) == 1 else stacked(parts, offsets)
