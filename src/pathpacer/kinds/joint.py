"""What the joint limit kinds share: bounds per joint, constant along the path (``limits.JointBounds``)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..formulations.rows import RowBlock
from ..limits import JointBounds, units
from .base import LimitKind


class JointLimit(JointBounds, LimitKind):
    """A limit on one quantity of every joint, within [lower_j, upper_j]; a kind subclasses it with its rows
    and its value along a motion."""

    shares_legend = True
    drawn_unlimited = True   # a trajectory's plot shows this quantity in its unit where no limit is imposed

    @classmethod
    def unlimited(cls, name: str, n_joints: int, kinds=None, joint_names=None) -> "JointLimit":
        """The kind with every joint's limit unset: what a plot draws for a quantity without a limit."""
        return cls(name, np.full(n_joints, -np.inf), np.full(n_joints, np.inf), kinds, joint_names)

    @property
    def quantity(self) -> str:
        return self.name

    @property
    def job_key(self) -> str:
        return f"limits.{self.name}"

    @property
    def cli_flag(self) -> str:
        return self.spelling.flag

    @property
    def components(self) -> int:
        return self.upper.size

    def label(self, j: int) -> str:
        return JointBounds.label(self, j)

    def unit_of(self, j: int) -> str:
        return self.unit(j)

    @property
    def short_label(self) -> str:
        return f"joint {self.name}"

    def panel(self, ax, view) -> None:
        """Every joint's value over time divided by its limit (±1 the limits), shaded where some joint is above
        ``view.binding`` of its limit; in its unit when no joint's limit is set."""
        values = np.asarray(self.values(view.motion), dtype=float)
        if self.unset.size < self.components:
            shown = self.normalised(values, view.s)
            view.shade(ax, np.any(np.abs(shown) > view.binding, axis=1),
                       f"some joint > {100 * view.binding:g} % of its limit")
            for level in (1.0, -1.0):
                ax.axhline(level, color="k", lw=1.0, ls="--")
            ax.set_ylim(-1.15, 1.15)
            ylabel = f"{self.name} / limit [-]"
            title = f"{self.short_label}, divided by its limit (largest {100 * float(np.max(np.abs(shown))):.1f} %)"
        else:
            shown = values
            ylabel = f"{self.name} [{units(self.name, self.kinds)}]"
            title = f"{self.short_label} (no limit imposed)"
        names = view.joint_names
        for j in range(shown.shape[1]):
            ax.plot(view.t, shown[:, j], lw=1.2, color=f"C{j % 10}", label=names[j])
        view.finish(ax, ylabel, title)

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
