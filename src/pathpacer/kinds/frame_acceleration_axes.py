"""Acceleration of a frame point per base axis: a_i = p''_i z + ½ p'_i z', rows linear in (z, z')."""

from __future__ import annotations

import numpy as np

from ..formulations.rows import RowBlock
from .base import Spelling
from .frame import FrameLimit


class FrameAccelerationAxes(FrameLimit):
    """Each base axis of the point's acceleration p̈ within [lower(s), upper(s)] [m/s²]."""

    axes = True
    quantity = "linear acceleration"
    field = "linear_acceleration_axes"
    time_power = 2
    unit = "m/s²"
    doc = "each axis of a within [min_linear_acceleration_axes, linear_acceleration_axes]"
    spelling = Spelling(None, "A", "limit of each base axis of the point's acceleration", "m/s²")
    hint = "raise the frame's acceleration limit along that axis or lower the boundary speeds"

    def rows_along(self, path, quantity: int, points: np.ndarray) -> list[RowBlock]:
        """Rows p''_i z + ½ p'_i z' within the bounds at ``points``, one per axis that is bounded [m/s²]."""
        points = np.asarray(points)
        lower, upper = self.bounds_at(path.s[points])
        keep = np.isfinite(lower) | np.isfinite(upper)
        zero = np.zeros_like(lower)
        scale = np.fmax(np.where(np.isfinite(upper), upper, np.nan), np.where(np.isfinite(lower), -lower, np.nan))
        return [RowBlock(quantity, path.ddp[points], 0.5 * path.dp[points], zero, zero, lower, upper,
                         np.where(np.isnan(scale), 1.0, scale), points, keep)]

    def values(self, motion) -> np.ndarray:
        return self.motion_of(motion).acceleration
