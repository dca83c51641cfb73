"""Joint velocity q' √z within [lower, upper]: an exact cap on z, z ≤ (v / q')² on the side of q'."""

from __future__ import annotations

import numpy as np

from .base import Spelling, axis_caps
from .joint import JointLimit


class JointVelocity(JointLimit):
    """Velocity [rad/s] of every joint."""

    caps_z = True
    rows_in_square = True
    time_power = 1
    colour = "C0"
    spelling = Spelling("--max-velocity", "V", "joint velocity limit", "rad/s",
                        " (default: the robot's URDF velocity limits)")
    hint = "raise the velocity limit or lower the boundary speeds"

    def joint_caps(self, dq: np.ndarray) -> np.ndarray:
        """Largest z (M, n) that keeps each joint's q' √z within its limit (on the side of q'); inf where q' = 0."""
        return axis_caps(dq, self.lower, self.upper)

    def caps(self, at) -> np.ndarray:
        return self.joint_caps(at.samples.dq).min(axis=1)

    def blocks(self, at, quantity: int, *, cap_rows=None, **_):
        """At each point of ``cap_rows`` (M,) bool, every joint's row reads q'² z ≤ v²: only the joint with the
        smallest cap binds, so only its row is kept [(rad/s)²]."""
        if cap_rows is None or not cap_rows.any():
            return []
        chosen = np.flatnonzero(cap_rows)
        dq = at.samples.dq[chosen]
        side = np.where(dq >= 0, self.upper, -self.lower)
        caps = self.joint_caps(dq)
        j = np.argmin(caps, axis=1)
        keep = np.isfinite(caps[np.arange(chosen.size), j])
        chosen, j, dq, side = chosen[keep], j[keep], dq[keep], side[keep]
        mask = np.zeros_like(dq, dtype=bool)
        mask[np.arange(chosen.size), j] = True
        zero = np.zeros_like(dq)
        # rows of the other joints stay empty: ``keep`` drops them
        part = self.block(quantity, np.where(mask, dq**2, 0.0), zero, zero, 0.0, chosen, lower=-np.inf,
                          upper=np.where(mask, side**2, np.inf), scale=np.maximum(self.upper, -self.lower) ** 2)
        if part is None:
            return []
        part.keep = mask if part.keep is None else part.keep & mask
        return [part]

    def values(self, motion) -> np.ndarray:
        return motion.qd
