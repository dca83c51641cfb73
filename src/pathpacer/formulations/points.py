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

    def plus(self, other: "EvaluationPoints") -> "EvaluationPoints":
        """Both sets, without repeating a point (a repeated point keeps its velocity row if either has one)."""
        k = np.concatenate([self.k, other.k])
        theta = np.concatenate([self.theta, other.theta])
        velocity = np.concatenate([self.velocity, other.velocity])
        _, first, inverse = np.unique(np.stack([k, theta]), axis=1, return_index=True, return_inverse=True)
        merged_velocity = np.zeros(first.size, dtype=bool)
        np.logical_or.at(merged_velocity, inverse.ravel(), velocity)
        return EvaluationPoints(k[first], theta[first], merged_velocity)

    @property
    def count(self) -> int:
        return self.k.size

    def positions(self, grid: np.ndarray) -> np.ndarray:
        return grid[self.k] + self.theta * np.diff(grid)[self.k]
