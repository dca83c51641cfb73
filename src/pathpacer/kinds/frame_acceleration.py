"""Acceleration norm of a frame point: ‖p'' z + ½ p' z'‖ ≤ A.

The acceleration is a combination of two known vectors, p' and p'', so it lies in their plane. With ê along
p' (along p'' where p' = 0), its coordinates there are x₁ = (p''·ê) z + ½ ‖p'‖ z' and x₂ = ‖p'' − (p''·ê) ê‖ z,
both linear in (z, z'). The linear methods take the polygon of m sides inscribed in the circle of radius A,
cos θ_j x₁ + sin θ_j x₂ ≤ A cos(π/m) for θ_j = 2πj/m: inside the circle, so conservative, by at most
1 − cos(π/m) (1.9 % at m = 16). Since x₂ ≥ 0 (z ≥ 0), the sides with sin θ_j < 0 are implied by their
mirror images: only j = 0 … m/2 are rows. The SOCP takes the circle itself, ‖(x₁, x₂)‖ ≤ A, a cone.
"""

from __future__ import annotations

import numpy as np

from ..formulations.rows import RowBlock
from .base import Spelling
from .frame import FrameLimit

POLYGON_SIDES = 16


class FrameAcceleration(FrameLimit):
    """‖p̈‖ ≤ A(s) [m/s²] of the point; ``sides`` m of the polygon, even, ≥ 4."""

    quantity = "linear acceleration norm"
    field = "linear_acceleration"
    time_power = 2
    unit = "m/s²"
    doc = "‖a‖ of the point (a = p̈, the classical acceleration, gravity not included)"
    spelling = Spelling("--max-tool-acceleration", "A", "limit of the norm of the tool frame origin's acceleration",
                        "m/s²")
    hint = "raise the frame's acceleration limit or lower the boundary speeds"

    def __init__(self, kinematics, bound, sides: int = POLYGON_SIDES):
        if sides < 4 or sides % 2:
            raise ValueError(f"the polygon needs an even number of sides ≥ 4, got {sides}")
        super().__init__(kinematics, bound)
        self.sides = int(sides)

    @staticmethod
    def plane(path, points) -> tuple[np.ndarray, np.ndarray]:
        """Coefficients of (x₁, x₂) on z and z' at ``points``: (coef_z (M', 2), coef_dz (M', 2))."""
        rate, curve = path.dp[points], path.ddp[points]
        speed = np.linalg.norm(rate, axis=1)
        bend = np.linalg.norm(curve, axis=1)
        direction = np.where((speed > 0)[:, None], rate / np.where(speed > 0, speed, 1.0)[:, None],
                             curve / np.where(bend > 0, bend, 1.0)[:, None])
        along = np.sum(curve * direction, axis=1)
        across = np.linalg.norm(curve - along[:, None] * direction, axis=1)
        coef_z = np.stack([along, across], axis=1)
        coef_dz = np.stack([0.5 * speed, np.zeros_like(speed)], axis=1)
        return coef_z, coef_dz

    def rows_along(self, path, quantity: int, points: np.ndarray) -> list[RowBlock]:
        """The inscribed polygon's rows at ``points``: m/2 + 1 sides each [m/s²]."""
        points = np.asarray(points)
        coef_z, coef_dz = self.plane(path, points)
        theta = 2.0 * np.pi * np.arange(self.sides // 2 + 1) / self.sides
        normal = np.stack([np.cos(theta), np.sin(theta)])  # (2, sides)
        limit = self.bounds_at(path.s[points])[1]            # (M', 1)
        row_z, row_dz = coef_z @ normal, coef_dz @ normal
        shape = row_z.shape
        zero = np.zeros(shape)
        upper = np.broadcast_to(limit * np.cos(np.pi / self.sides), shape)
        return [RowBlock(quantity, row_z, row_dz, zero, zero, np.full(shape, -np.inf), upper,
                         np.broadcast_to(limit, shape), points)]

    def cone_along(self, path, points) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The exact constraint ‖(x₁, x₂)‖ ≤ A at ``points``: (coef_z (M', 2), coef_dz (M', 2), A (M',))."""
        points = np.asarray(points)
        coef_z, coef_dz = self.plane(path, points)
        return coef_z, coef_dz, self.bounds_at(path.s[points])[1][:, 0]

    def cone(self, at) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For a conic method, in place of the polygon: ``cone_along`` at every point of ``at``."""
        path = at.frame(self.kinematics)
        return self.cone_along(path, np.arange(path.s.size))

    def values(self, motion) -> np.ndarray:
        return np.linalg.norm(self.motion_of(motion).acceleration, axis=1, keepdims=True)
