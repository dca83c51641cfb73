"""Joint torque a z' + b z + c + d √z within [lower, upper] (the path-projected dynamics, ``robot.project``).

√z in viscous friction is concave: its tangent at the reference z̄ lies above it, the chord from 0 to the
velocity cap below it; each side of the limit takes the bound that is conservative for it (a linearisation:
with viscous friction the rows move with the reference).
"""

from __future__ import annotations

import numpy as np

from .base import Spelling
from .joint import JointLimit, floor


class JointTorque(JointLimit):
    """Torque [N·m] of every joint (needs a robot model)."""

    needs_robot = True
    colour = "C4"
    spelling = Spelling("--max-torque", "T", "joint torque limit", "N·m", " (default: the robot's URDF effort limits)")
    time_power = 2
    hint = "raise the torque limit, slow the boundary speeds, or move the path away from this pose"

    def moves(self, at) -> bool:
        return at.dynamics is not None and bool(np.any(at.dynamics.d))

    def blocks(self, at, quantity: int, *, z_reference=None, z_caps=None, **_):
        dyn = at.dynamics
        if dyn is None:
            return []
        points = np.arange(dyn.a.shape[0])
        zero = np.zeros_like(dyn.a)
        if not np.any(dyn.d):
            return [self.block(quantity, dyn.b, dyn.a, zero, dyn.c, points)]
        if z_reference is None:
            over_slope = under_slope = over_offset = under_offset = zero
        else:
            # any tangent of √z lies above it; flooring the touch point keeps the slope moderate near z = 0
            root = np.sqrt(np.maximum(z_reference, floor(z_reference)))[:, None]
            chord = np.where(np.isfinite(z_caps), 1.0 / np.sqrt(np.maximum(z_caps, 1e-300)), 0.0)[:, None]
            d = dyn.d
            tangent_slope, tangent_offset = d / (2.0 * root), d * root / 2.0
            over_slope = np.where(d >= 0, tangent_slope, d * chord)
            over_offset = np.where(d >= 0, tangent_offset, 0.0)
            under_slope = np.where(d >= 0, d * chord, tangent_slope)
            under_offset = np.where(d >= 0, 0.0, tangent_offset)
        return [self.block(quantity, dyn.b + over_slope, dyn.a, zero, dyn.c + over_offset, points, lower=-np.inf),
                self.block(quantity, dyn.b + under_slope, dyn.a, zero, dyn.c + under_offset, points, upper=np.inf)]

    def values(self, motion) -> np.ndarray:
        return motion.torque

    def static_ratio(self, static: np.ndarray, joint: int) -> np.ndarray:
        """Gravity plus Coulomb friction (the torque at rest) over the limit of ``joint``."""
        return np.where(static >= 0, static / self.upper[joint], static / self.lower[joint])
