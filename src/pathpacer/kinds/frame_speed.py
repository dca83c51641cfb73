"""Linear speed of a frame point, or angular speed of the frame: an exact cap on z.

ṡ is a scalar, so ‖p' √z‖ ≤ V is z ≤ V² / ‖p'‖² (p' the point's path derivative; for the angular speed the
frame's turn rate ω/ṡ): a row ‖p'‖² z ≤ V², or a column bound where z is a variable itself.
"""

from __future__ import annotations

import numpy as np

from ..formulations.rows import RowBlock
from .base import norm_caps


class FrameSpeed:
    """‖v‖ ≤ V(s) of the point of ``kinematics`` (``angular``: ‖ω‖ ≤ W(s) of its frame), ``bound`` a PathBound."""

    components = ("",)

    def __init__(self, kinematics, bound, angular: bool = False):
        self.kinematics, self.bound, self.angular = kinematics, bound, angular
        self.name = "angular speed" if angular else "linear speed"
        self.unit = "rad/s" if angular else "m/s"

    def _rate(self, path) -> np.ndarray:
        return path.turn if self.angular else path.dp

    def caps(self, path) -> np.ndarray:
        """Largest z (M,) at the points of ``path`` (a FramePath)."""
        return norm_caps(self._rate(path), self.bound.at(path.s)[1][:, 0])

    def blocks(self, path, quantity: int, points: np.ndarray) -> list[RowBlock]:
        """Rows ‖p'‖² z ≤ V² at ``points`` (indices into ``path``), in the limit's square [(m/s)²]."""
        rate, limit = self._rate(path)[points], self.bound.at(path.s[points])[1]
        square = np.sum(rate**2, axis=1, keepdims=True)
        zero = np.zeros_like(square)
        keep = square > 0
        return [RowBlock(quantity, square, zero, zero, zero, np.full_like(square, -np.inf), limit**2, limit**2,
                         np.asarray(points), keep)]

    def values(self, motion) -> np.ndarray:
        """‖v‖ (or ‖ω‖) (M, 1) along a FrameMotion."""
        vector = motion.angular_velocity if self.angular else motion.velocity
        return np.linalg.norm(vector, axis=1, keepdims=True)
