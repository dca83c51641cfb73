"""The problem in a time unit of its own, so that every solver sees a squared path speed of order one.

s always runs over [0, 1] (``JointPath`` normalises it), but the time scale of a motion does not: a 1e-5 rad
motion at full speed has z = ṡ² ≈ 1e10 1/s², a slow heavy one 1e-6. Solvers hold absolute tolerances
(HiGHS 1e-7 on rows and bounds; Clarabel's cones have the constants 1 and 2 in them), so either end
degrades them: reduced accuracy, false infeasibility, rows that pass within tolerance but break the limit.

In a time unit T [s] the squared speed is z̃ = z T², and every limit is the same limit in that unit:
velocity v T, acceleration a T², torque τ T² (the projected torque a z' + b z + c + d √z becomes
a z̃' + b z̃ + c T² + d T √z̃), jerk j T³, boundary speeds ṡ T. T is a power of two, so that the scaling
itself is exact in floating point.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .formulations.rows import velocity_caps
from .kinds import AtPoints
from .robot import ProjectedDynamics


@dataclass(frozen=True)
class TimeUnit:
    """A time unit of ``seconds``; z̃ = z · seconds²."""

    seconds: float = 1.0

    def bounds(self, bounds: dict) -> dict:
        """Each limit kind in this unit: its value · seconds^``time_power`` (velocity 1, acceleration and torque 2,
        jerk 3)."""
        return {name: limit.in_time_unit(self.seconds) for name, limit in bounds.items()}

    def dynamics(self, dynamics: ProjectedDynamics | None) -> ProjectedDynamics | None:
        if dynamics is None:
            return None
        return replace(dynamics, c=dynamics.c * self.seconds**2, d=dynamics.d * self.seconds)

    def z(self, z_per_s2):
        """z [1/s²] in this unit."""
        return z_per_s2 * self.seconds**2

    def z_per_s2(self, z):
        """z of this unit in 1/s²."""
        return z / self.seconds**2

    def limit_in_si(self, limit, value):
        """A value of the limit kind ``limit`` in this unit back in SI (rad/s, rad/s², N·m, rad/s³, m/s …)."""
        return None if value is None else value / self.seconds ** limit.time_power


def time_unit(samples, bounds: dict, caps: np.ndarray | None = None) -> TimeUnit:
    """The power of two nearest to 1/√z_typ, z_typ the median over the path samples (the grid nodes) of the
    largest z each limit that needs no dynamics allows there on its own: the caps of the speeds (velocity
    (v/q')²) and each kind's ``typical_z`` (acceleration A/|q''| and A/|q'|). Without a finite one, 1 s.
    ``caps``: the speeds' caps at the samples, if already at hand (``velocity_caps``)."""
    at = AtPoints(samples)
    z = velocity_caps(at, bounds) if caps is None else caps
    for limit in bounds.values():
        for typical in limit.typical_z(at):
            z = np.minimum(z, typical)
    z = np.sort(z[np.isfinite(z) & (z > 0)])
    if z.size == 0:
        return TimeUnit()
    middle = z.size // 2  # the median, as numpy's (the mean of the two middle values for an even count)
    median = z[middle] if z.size % 2 else 0.5 * (z[middle - 1] + z[middle])
    return TimeUnit(float(2.0 ** np.round(-0.5 * np.log2(median))))
