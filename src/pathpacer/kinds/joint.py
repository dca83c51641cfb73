"""What the joint limit kinds share: bounds per joint, constant along the path (``limits.JointBounds``)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..formulations.rows import RowBlock
from ..limits import JointBounds
from .base import LimitKind


class JointLimit(JointBounds, LimitKind):
    """A limit on one quantity of every joint, within [lower_j, upper_j]; a kind subclasses it with its rows
    and its value along a motion."""

    @property
    def quantity(self) -> str:
        return self.name

    @property
    def job_key(self) -> str:
        return f"limits.{self.name}"

    @property
    def cli_flag(self) -> str:
        return f"--max-{self.name}"

    @property
    def components(self) -> int:
        return self.upper.size

    def label(self, j: int) -> str:
        return JointBounds.label(self, j)

    def unit_of(self, j: int) -> str:
        return self.unit(j)

    def bounds_at(self, s) -> tuple[np.ndarray, np.ndarray]:
        shape = (np.size(s), self.upper.size)
        return np.broadcast_to(self.lower, shape), np.broadcast_to(self.upper, shape)

    def ratio(self, values: np.ndarray, s=None) -> np.ndarray:
        return np.where(values >= 0, values / self.upper, values / self.lower)

    def in_time_unit(self, seconds: float) -> "JointLimit":
        factor = seconds**self.time_power
        return replace(self, lower=self.lower * factor, upper=self.upper * factor)

    def block(self, quantity, coef_z, coef_dz, coef_d2z, constant, points, lower=None, upper=None, scale=None):
        """A RowBlock of this limit at ``points``: coefficients (M', n) per point and joint, its own bounds
        unless others are given; a joint whose limit is unset gets no rows."""
        n = coef_z.shape[1]
        unset = self.unset
        if not n or unset.size == n:
            return None
        shape = coef_z.shape
        block = RowBlock(quantity, coef_z, coef_dz, coef_d2z, np.broadcast_to(constant, shape),
                         np.broadcast_to(self.lower if lower is None else lower, shape),
                         np.broadcast_to(self.upper if upper is None else upper, shape),
                         np.broadcast_to(np.maximum(self.upper, -self.lower) if scale is None else scale, shape),
                         points)
        if unset.size:
            block.keep = np.ones(shape, dtype=bool)
            block.keep[:, unset] = False
        return block


def floor(z_reference) -> float:
    """The least reference z used in a linearisation: keeps its slope moderate near z = 0."""
    return 1e-4 * max(float(np.max(z_reference, initial=0.0)), 1e-6)
