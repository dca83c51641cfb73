"""Velocity of a frame point per base axis: exact caps on z, as for joint velocities.

v_i = p'_i √z within [lower_i, upper_i] is z ≤ (bound_i / p'_i)² on the side of p'_i's sign; at each point
only the axis with the smallest cap can bind, so only its row is kept.
"""

from __future__ import annotations

import numpy as np

from ..formulations.rows import RowBlock
from .base import Spelling, axis_caps
from .frame import FrameLimit


class FrameVelocity(FrameLimit):
    """Each base axis of the point's velocity v within [lower(s), upper(s)] [m/s]."""

    caps_z = True
    rows_in_square = True
    axes = True
    quantity = "linear velocity"
    field = "linear_velocity"
    unit = "m/s"
    doc = ("each axis of v within [min_linear_velocity, linear_velocity] (a number for all three axes, three "
           "numbers, inf for an axis left free; the lower bounds default to the negatives)")
    spelling = Spelling(None, "V", "limit of each base axis of the point's velocity", "m/s")
    hint = "raise the frame's velocity limit along that axis or lower the boundary speeds"

    def caps_along(self, path) -> np.ndarray:
        lower, upper = self.bounds_at(path.s)
        return axis_caps(path.dp, lower, upper).min(axis=1)

    def rows_along(self, path, quantity: int, points: np.ndarray) -> list[RowBlock]:
        """At each of ``points``, the row p'_i² z ≤ bound_i² of the axis with the smallest cap [(m/s)²]."""
        points = np.asarray(points)
        rate = path.dp[points]
        lower, upper = self.bounds_at(path.s[points])
        caps = axis_caps(rate, lower, upper)
        axis = np.argmin(caps, axis=1)
        keep = np.zeros(caps.shape, dtype=bool)
        keep[np.arange(points.size), axis] = np.isfinite(caps[np.arange(points.size), axis])
        side = np.where(rate >= 0, upper, -lower)
        zero = np.zeros_like(rate)
        scale = np.where(np.isfinite(side), side, 1.0) ** 2
        return [RowBlock(quantity, np.where(keep, rate**2, 0.0), zero, zero, zero, np.full_like(rate, -np.inf),
                         np.where(keep, side**2, np.inf), scale, points, keep)]

    def values(self, motion) -> np.ndarray:
        return self.motion_of(motion).velocity
