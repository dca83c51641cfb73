"""Jerk of a frame point per base axis: p⃛_i = L_i √z, L = p''' z + 3/2 p'' z' + ½ p' z'' (the joint
jerk's form with p for q), within [lower_i(s), upper_i(s)].

As for the joint jerk, ±L_i ≤ J_i/√z with J_i/√z replaced by its tangent at the reference z̄ (convex, so the tangent
lies below it: conservative): a row linear in (z, z', z''), moved by the sequential scheme; it needs a profile with
a bounded z'' (method "bspline"). p''' is the rate of Pinocchio's classical acceleration along the path
(``FrameKinematics(derivatives=3)``), and the jerk along a motion its rate along (q̇, q̈, q⃛).
"""

from __future__ import annotations

import numpy as np

from ..formulations.rows import RowBlock
from .base import Spelling
from .frame import FrameLimit
from .joint import floor


class FrameJerkAxes(FrameLimit):
    """Each base axis of the point's jerk p⃛ within [lower(s), upper(s)] [m/s³]."""

    axes = True
    quantity = "linear jerk"
    field = "linear_jerk_axes"
    time_power = 3
    unit = "m/s³"
    derivatives = 3
    needs_smooth_profile = True
    doc = ("each axis of the jerk p⃛ within [min_linear_jerk_axes, linear_jerk_axes] (method 'bspline'; a number for "
           "all three axes, three numbers, inf for an axis left free)")
    spelling = Spelling(None, "J", "limit of each base axis of the point's jerk", "m/s³")
    hint = "raise the frame's jerk limit along that axis or lower the boundary speeds"

    def moves(self, at) -> bool:
        return True

    def blocks(self, at, quantity: int, *, z_reference=None, **_):
        """±(z̄^{3/2}/J_i) L_i + ½ z ≤ 3/2 z̄ at every point of ``at``, per bounded axis and side (free rows without a
        reference, so that every step has rows of one shape)."""
        path = at.frame(self.kinematics)
        lower, upper = self.bounds_at(path.s)
        free = z_reference is None
        z_bar = np.ones((path.s.size, 1)) if free else np.maximum(z_reference, floor(z_reference))[:, None]
        weight = z_bar**1.5
        points = np.arange(path.s.size)
        zero = np.zeros_like(path.dp)
        rows = []
        for sign, limit in ((1.0, upper), (-1.0, -lower)):
            keep = np.isfinite(limit)
            w = np.where(keep, sign * weight / np.where(keep, limit, 1.0), 0.0)
            rows.append(RowBlock(quantity, w * path.dddp + 0.5, w * 1.5 * path.ddp, w * 0.5 * path.dp, zero,
                                 np.full_like(zero, -np.inf), np.full_like(zero, np.inf) if free else 1.5 * z_bar + zero,
                                 z_bar + zero, points, keep))
        return rows

    def values(self, motion) -> np.ndarray | None:
        """p⃛ (M, 3) along a Motion (None where its q⃛ is not known)."""
        return self.motion_of(motion).jerk

    def raise_in_units(self, sigma: float, scale: float) -> None:
        return None  # its rows are linearised and scaled by the reference speed: no plain unit
