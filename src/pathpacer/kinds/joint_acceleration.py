"""Joint acceleration q'' z + ½ q' z' within [lower, upper]: rows linear in (z, z')."""

from __future__ import annotations

import numpy as np

from .base import Spelling
from .joint import JointLimit


class JointAcceleration(JointLimit):
    """Acceleration [rad/s²] of every joint."""

    time_power = 2
    colour = "C2"
    spelling = Spelling("--max-acceleration", "A", "joint acceleration limit", "rad/s²",
                        " (default: the robot's documented defaults, if any)")
    hint = "raise the acceleration limit or lower the boundary speeds"
    missing = "the plan accelerates as hard as the other limits allow"

    def blocks(self, at, quantity: int, **_):
        samples = at.samples
        part = self.block(quantity, samples.ddq, 0.5 * samples.dq, np.zeros_like(samples.dq), 0.0,
                          np.arange(samples.dq.shape[0]))
        return [part] if part is not None else []

    def typical_z(self, at) -> list[np.ndarray]:
        """A/|q''| (at constant speed) and A/|q'| (speeding up from rest over half the path: ½ q' z' ≤ A, the
        limit of a short motion, whose velocity caps lie far above anything it can reach), each over the joints."""
        limit = np.minimum(self.upper, -self.lower)
        with np.errstate(divide="ignore"):
            return [np.min(limit / np.abs(at.samples.ddq), axis=1), np.min(limit / np.abs(at.samples.dq), axis=1)]

    def values(self, motion) -> np.ndarray:
        return motion.qdd
