"""Joint jerk |L| √z ≤ J, L = q''' z + 3/2 q'' z' + ½ q' z'': ±L ≤ J/√z with J/√z replaced by its tangent at the
reference z̄ (J/√z is convex, so the tangent lies below it: conservative), a row linear in (z, z', z'')."""

from __future__ import annotations

import numpy as np

from .base import Spelling
from .joint import JointLimit, floor


class JointJerk(JointLimit):
    """Jerk [rad/s³] of every joint (needs a smooth profile: z'' bounded)."""

    time_power = 3
    colour = "C6"
    drawn_unlimited = False   # a plot shows the jerk only under a jerk limit
    needs_smooth_profile = True
    spelling = Spelling("--max-jerk", "J", "joint jerk limit", "rad/s³",
                        plan="; needs a method with a smooth speed profile (linear and socp refuse it, exit 2)",
                        files=" (default: not checked); the jerk is the worse of the file's qddd and the finite "
                              "difference of qdd between samples")
    hint = "raise the jerk limit or lower the boundary speeds"

    def moves(self, at) -> bool:
        return True

    def blocks(self, at, quantity: int, *, z_reference=None, **_):
        """±L ≤ tangent of J/√z at z̄, each row scaled by z̄^{3/2}/J: ±(z̄^{3/2}/J) L + ½ z ≤ 3/2 z̄.

        Without a reference the rows are there but free (no bound), so that every step has rows of one shape."""
        samples = at.samples
        points = np.arange(samples.dq.shape[0])
        free = z_reference is None
        z_bar = np.ones((points.size, 1)) if free else np.maximum(z_reference, floor(z_reference))[:, None]
        weight = z_bar**1.5
        coef_z, coef_dz, coef_d2z = samples.dddq, 1.5 * samples.ddq, 0.5 * samples.dq
        rows = []
        for sign, limit in ((1.0, self.upper), (-1.0, -self.lower)):
            w = sign * weight / limit
            rows.append(self.block(quantity, w * coef_z + 0.5, w * coef_dz, w * coef_d2z, 0.0, points, lower=-np.inf,
                                   upper=np.inf if free else 1.5 * z_bar, scale=z_bar))
        return [r for r in rows if r is not None]

    def values(self, motion) -> np.ndarray:
        return motion.qddd

    def raise_in_units(self, sigma: float, scale: float) -> None:
        return None  # its rows are linearised and scaled by the reference speed: no plain unit
