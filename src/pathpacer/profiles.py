"""Speed-profile families z(s) = ṡ² and their exact time laws."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DensePoints:
    """A profile evaluated at P points inside each of N intervals, ends included: arrays (N, P).

    ``s`` path parameter, ``z`` squared path speed [1/s²], ``dz`` = z', ``d2z`` = z'' (one-sided at the ends,
    the interval's own), ``t`` time [s] at each point.
    """

    s: np.ndarray
    z: np.ndarray
    dz: np.ndarray
    d2z: np.ndarray
    t: np.ndarray


class PiecewiseLinearProfile:
    """z linear on each interval of ``grid``: s̈ = z'/2 is constant there, so s(t) is an exact quadratic.

    ``grid`` (N+1,) path parameter, ``z`` (N+1,) squared path speed at the nodes [1/s²], z ≥ 0.
    """

    kind = "linear"

    def __init__(self, grid: np.ndarray, z: np.ndarray):
        self.grid = np.asarray(grid, dtype=float)
        # the solver returns z within its feasibility tolerance; a −1e-12 is zero speed, not an error
        self.z = np.maximum(np.asarray(z, dtype=float), 0.0)
        self.delta = np.diff(self.grid)
        self.speed = np.sqrt(self.z)                               # ṡ at the nodes [1/s]
        self.path_acceleration = np.diff(self.z) / (2 * self.delta)  # s̈ per interval [1/s²]
        with np.errstate(divide="ignore"):
            self.interval_durations = 2 * self.delta / (self.speed[:-1] + self.speed[1:])
        self.node_times = np.concatenate([[0.0], np.cumsum(self.interval_durations)])

    @property
    def duration_s(self) -> float:
        return float(self.node_times[-1])

    @property
    def stalled_intervals(self) -> np.ndarray:
        """Intervals where z is zero at both ends: the motion would never get across them."""
        return np.flatnonzero(~np.isfinite(self.interval_durations))

    def dense(self, points_per_interval: int) -> DensePoints:
        """Both ends of every interval plus ``points_per_interval`` evenly spaced inside it."""
        u = np.linspace(0.0, 1.0, points_per_interval + 2)
        s = self.grid[:-1, None] + self.delta[:, None] * u
        z = self.z[:-1, None] + np.diff(self.z)[:, None] * u
        dz = np.broadcast_to((np.diff(self.z) / self.delta)[:, None], s.shape)
        with np.errstate(invalid="ignore", divide="ignore"):  # 0/0 at a start from rest, set just below
            t = self.node_times[:-1, None] + 2 * (s - self.grid[:-1, None]) / (self.speed[:-1, None] + np.sqrt(z))
        t[:, 0] = self.node_times[:-1]
        return DensePoints(s, z, dz, np.zeros_like(s), t)

    def at_time(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """s, ṡ [1/s], s̈ [1/s²], s⃛ [1/s³] at times ``t`` [s] (clipped to [0, duration])."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration_s)
        k = np.clip(np.searchsorted(self.node_times, t, side="right") - 1, 0, self.delta.size - 1)
        u = t - self.node_times[k]
        acc = self.path_acceleration[k]
        speed = self.speed[k] + acc * u
        s = np.minimum(self.grid[k] + self.speed[k] * u + 0.5 * acc * u**2, self.grid[k + 1])
        return s, np.maximum(speed, 0.0), acc, np.zeros_like(t)
