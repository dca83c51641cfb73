"""Where rows are imposed: points given as (interval k, position θ ∈ [0, 1] inside it) of the planning grid."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class EvaluationPoints:
    """Interval index ``k`` (K,) and position ``theta`` (K,); ``velocity`` (K,) marks points that get a
    velocity row (piecewise-linear z has velocity as column bounds at the nodes; points a repair adds
    between nodes, and every point of a B-spline z, need it as a row)."""

    k: np.ndarray
    theta: np.ndarray
    velocity: np.ndarray
    batch: np.ndarray | None = None   # (K,) which addition each point came with: 0 first, 1 the first repair …

    def __post_init__(self):
        if self.batch is None:
            object.__setattr__(self, "batch", np.zeros(np.asarray(self.k).size, dtype=int))

    @classmethod
    def for_rule(cls, n_intervals: int, rule: str, velocity: bool = False) -> "EvaluationPoints":
        """θ = ½ on every interval ("midpoint"), θ = 0 and θ = 1 ("safe"), or the grid nodes ("nodes")."""
        k = np.arange(n_intervals)
        if rule == "midpoint":
            k, theta = k, np.full(n_intervals, 0.5)
        elif rule == "safe":
            k, theta = np.concatenate([k, k]), np.repeat([0.0, 1.0], n_intervals)
        else:
            k, theta = np.append(k, n_intervals - 1), np.append(np.zeros(n_intervals), 1.0)
        return cls(k, theta, np.full(k.size, velocity))

    def select(self, mask: np.ndarray) -> "EvaluationPoints":
        return EvaluationPoints(self.k[mask], self.theta[mask], self.velocity[mask], self.batch[mask])

    def plus(self, other: "EvaluationPoints") -> "EvaluationPoints":
        """These points, then those of ``other`` not already here (with at least its velocity row), as a new
        batch: the rows of the points already here keep their places, so a solver can start from their basis."""
        mine = {(int(k), float(t)): bool(v) for k, t, v in zip(self.k, self.theta, self.velocity)}
        seen, keep = set(), []
        for i, (k, t, v) in enumerate(zip(other.k, other.theta, other.velocity)):
            key = (int(k), float(t))
            if key in seen or (key in mine and (mine[key] or not v)):
                continue
            seen.add(key)
            keep.append(i)
        keep = np.array(keep, dtype=int)
        batch = int(self.batch.max(initial=-1)) + 1
        return EvaluationPoints(np.concatenate([self.k, other.k[keep]]), np.concatenate([self.theta, other.theta[keep]]),
                                np.concatenate([self.velocity, other.velocity[keep]]),
                                np.concatenate([self.batch, np.full(keep.size, batch)]))

    def joined(self, other: "EvaluationPoints") -> "EvaluationPoints":
        """These points and those of ``other`` not already here, all as one first batch (a plan's starting rows);
        a point in both keeps its velocity row if either has one."""
        k, theta = np.concatenate([self.k, other.k]), np.concatenate([self.theta, other.theta])
        velocity = np.concatenate([self.velocity, other.velocity])
        # 2k + θ names a point: intervals map to disjoint [2k, 2k + 1], so θ = 1 of k and θ = 0 of k + 1 stay apart
        _, first, which = np.unique(2 * k + theta, return_index=True, return_inverse=True)
        either = np.zeros(first.size, dtype=bool)
        np.logical_or.at(either, which.ravel(), velocity)
        keep = np.sort(first)
        return EvaluationPoints(k[keep], theta[keep], either[which.ravel()][keep])

    @property
    def count(self) -> int:
        return self.k.size

    def positions(self, grid: np.ndarray) -> np.ndarray:
        return grid[self.k] + self.theta * np.diff(grid)[self.k]
