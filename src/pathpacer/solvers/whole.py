"""The problem built whole for every step and handed to one solve function: for a backend that keeps no model
to add rows to (Clarabel, an interior-point method, has no warm start)."""

from __future__ import annotations

import numpy as np

from ..formulations.rows import ConeRows, build_rows, reference_free, stacked


class WholeProblem:
    """Solves ``family.problem(...)`` (all rows of all batches) with ``solve`` at every step."""

    def __init__(self, family, bounds, col_caps, z_start, z_end, solve):
        self.family, self.bounds, self.col_caps, self.z_start, self.z_end = family, bounds, col_caps, z_start, z_end
        self._solve = solve

    def rows(self, batches, x_reference=None):
        z_ref = None if x_reference is None else np.concatenate([b.maps.value @ x_reference for b in batches])
        return rows_by_batch(batches, self.bounds, z_ref)

    def solve(self, batches, x_reference=None, coarse: bool = False):
        """``coarse`` is for row generation; a whole problem has every row anyway. A conic family takes the limits
        that have an exact cone (``cone(at)``: a frame point's acceleration norm) as cones, in place of their rows."""
        rows = self.rows(batches, x_reference)
        conic = [code for code, limit in enumerate(self.bounds.values()) if hasattr(limit, "cone")]
        if getattr(self.family, "conic", False) and conic:
            rows = rows.select(~np.isin(rows.quantity, conic))
            cones = ConeRows.joined([ConeRows.at_points(b.maps, *limit.cone(b.at)) for b in batches
                                     for limit in self.bounds.values() if hasattr(limit, "cone")], self.family.n_var)
            return self._solve(self.family.problem(rows, self.col_caps, self.z_start, self.z_end, cones))
        return self._solve(self.family.problem(rows, self.col_caps, self.z_start, self.z_end))


def rows_by_batch(batches, bounds, z_ref):
    """The rows of each batch of points, batch after batch: a repair round's rows extend the last round's.

    Within a batch, the rows that do not depend on the reference profile come first, built once."""
    parts, offsets = [], []
    for b in batches:
        fixed = reference_free(bounds, b.at)
        if b.fixed_rows is None:
            b.fixed_rows = build_rows(b.maps, b.at, bounds, velocity_rows=b.velocity, quantities=fixed)
        parts.append(b.fixed_rows)
        offsets.append(b.index[0])
        moving = set(bounds) - fixed
        if moving:
            parts.append(build_rows(b.maps, b.at, bounds, velocity_rows=b.velocity,
                                    z_reference=None if z_ref is None else z_ref[b.index], z_caps=b.caps,
                                    quantities=moving))
            offsets.append(b.index[0])
    return parts[0] if len(parts) == 1 else stacked(parts, offsets)
