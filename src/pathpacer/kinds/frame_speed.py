"""Linear speed of a frame point, or angular speed of the frame: an exact cap on z.

ṡ is a scalar, so ‖p' √z‖ ≤ V is z ≤ V² / ‖p'‖² (p' the point's path derivative; for the angular speed the
frame's turn rate ω/ṡ): a row ‖p'‖² z ≤ V², or a column bound where z is a variable itself.
"""

from __future__ import annotations

import numpy as np

from ..formulations.rows import RowBlock
from .base import Spelling, norm_caps
from .frame import FrameLimit


class FrameSpeed(FrameLimit):
    """‖v‖ ≤ V(s) [m/s] of the point of ``kinematics`` (``FrameAngularSpeed``: ‖ω‖ ≤ W(s) [rad/s] of its frame;
    ``angular=True`` makes one)."""

    caps_z = True
    rows_in_square = True
    angular = False
    quantity = "linear speed"
    field = "linear_speed"
    unit = "m/s"
    doc = "‖v‖ of the point"
    spelling = Spelling("--max-tool-speed", "V", "linear speed limit of the tool frame's origin", "m/s")
    hint = "raise the linear speed limit of the frame or lower the boundary speeds"

    def __new__(cls, kinematics=None, bound=None, angular: bool | None = None):
        return super().__new__(FrameAngularSpeed if angular and cls is FrameSpeed else cls)

    def __init__(self, kinematics, bound, angular: bool | None = None):
        super().__init__(kinematics, bound)

    def _rate(self, path) -> np.ndarray:
        return path.turn if self.angular else path.dp

    def caps_along(self, path) -> np.ndarray:
        """Largest z (M,) at the points of ``path`` (a FramePath)."""
        return norm_caps(self._rate(path), self.bounds_at(path.s)[1][:, 0])

    def rows_along(self, path, quantity: int, points: np.ndarray) -> list[RowBlock]:
        """Rows ‖p'‖² z ≤ V² at ``points`` (indices into ``path``), in the limit's square [(m/s)²]."""
        rate, limit = self._rate(path)[points], self.bounds_at(path.s[points])[1]
        square = np.sum(rate**2, axis=1, keepdims=True)
        zero = np.zeros_like(square)
        keep = square > 0
        return [RowBlock(quantity, square, zero, zero, zero, np.full_like(square, -np.inf), limit**2, limit**2,
                         np.asarray(points), keep)]

    def from_positions(self, q, t, s) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """The point's speed from its forward-kinematics positions alone: ‖Δp‖ / Δt between samples (M − 1, 1),
        at the steps' middles (t, s). A chord never exceeds the largest speed within its step, so at 1 kHz it
        meets the true peak to the square of the step. None for the angular speed."""
        if self.angular:
            return None
        p = self.kinematics.positions(q)
        chords = np.linalg.norm(np.diff(p, axis=0), axis=1, keepdims=True) / np.diff(t)[:, None]
        return chords, 0.5 * (t[1:] + t[:-1]), 0.5 * (s[1:] + s[:-1])

    def values(self, motion) -> np.ndarray:
        """‖v‖ (or ‖ω‖) (M, 1) along a Motion (or a FrameMotion)."""
        frame = self.motion_of(motion)
        vector = frame.angular_velocity if self.angular else frame.velocity
        return np.linalg.norm(vector, axis=1, keepdims=True)


class FrameAngularSpeed(FrameSpeed):
    """‖ω‖ ≤ W(s) [rad/s] of the frame of ``kinematics`` (its turn rate ω/ṡ for p')."""

    angular = True
    quantity = "angular speed"
    field = "angular_speed"
    unit = "rad/s"
    doc = "‖ω‖ of the frame"
    spelling = Spelling("--max-tool-angular-speed", "W", "angular speed limit of the tool frame", "rad/s")
    hint = "raise the angular speed limit of the frame or lower the boundary speeds"
