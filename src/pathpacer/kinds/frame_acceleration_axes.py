"""Acceleration of a frame point per base axis: a_i = p''_i z + ½ p'_i z', rows linear in (z, z')."""

from __future__ import annotations

import numpy as np

from ..formulations.rows import RowBlock
from ..frame_limits import AXES


class FrameAccelerationAxes:
    """Each axis of the point's acceleration p̈ within [lower(s), upper(s)] (``bound``: 3 components)."""

    name = "linear acceleration"
    unit = "m/s²"
    components = AXES

    def __init__(self, kinematics, bound):
        self.kinematics, self.bound = kinematics, bound

    def blocks(self, path, quantity: int, points: np.ndarray) -> list[RowBlock]:
        """Rows p''_i z + ½ p'_i z' within the bounds at ``points``, one per axis that is bounded [m/s²]."""
        points = np.asarray(points)
        lower, upper = self.bound.at(path.s[points])
        keep = np.isfinite(lower) | np.isfinite(upper)
        zero = np.zeros_like(lower)
        scale = np.fmax(np.where(np.isfinite(upper), upper, np.nan), np.where(np.isfinite(lower), -lower, np.nan))
        return [RowBlock(quantity, path.ddp[points], 0.5 * path.dp[points], zero, zero, lower, upper,
                         np.where(np.isnan(scale), 1.0, scale), points, keep)]

    def values(self, motion) -> np.ndarray:
        return motion.acceleration
