"""Constraint rows of the piecewise-linear profile, linear in the node values z_0 … z_N.

Key: grid s_0 < … < s_N, Δ_k = s_{k+1} − s_k. A row is imposed at an evaluation point of interval k,
s_e = s_k + θ Δ_k, where z(s_e) = (1 − θ) z_k + θ z_{k+1} and z' = (z_{k+1} − z_k) / Δ_k.
θ = ½ is the paper's midpoint rule; θ = 0 and θ = 1 (both interval ends) is the safe rule.
Velocity limits are not rows but column bounds on z_k (see ``velocity_caps``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..limits import JointBounds
from ..path import PathSamples
from ..robot import ProjectedDynamics

VELOCITY, ACCELERATION, TORQUE = 0, 1, 2
QUANTITY_NAMES = ("velocity", "acceleration", "torque")


@dataclass(frozen=True)
class EvaluationPoints:
    """Where rows are imposed: interval index ``k`` (K,) and position ``theta`` (K,) in [0, 1] inside it.

    ``velocity`` (K,) marks points that also get a velocity row (nodes have velocity as column bounds;
    points added by a repair between nodes need it as a row).
    """

    k: np.ndarray
    theta: np.ndarray
    velocity: np.ndarray

    @classmethod
    def for_rule(cls, n_intervals: int, rule: str) -> "EvaluationPoints":
        """θ = ½ on every interval ("midpoint"), or θ = 0 and θ = 1 ("safe")."""
        k = np.arange(n_intervals)
        if rule == "midpoint":
            return cls(k, np.full(n_intervals, 0.5), np.zeros(n_intervals, dtype=bool))
        return cls(np.concatenate([k, k]), np.repeat([0.0, 1.0], n_intervals), np.zeros(2 * n_intervals, dtype=bool))

    @classmethod
    def empty(cls) -> "EvaluationPoints":
        return cls(np.empty(0, dtype=int), np.empty(0), np.empty(0, dtype=bool))

    def plus(self, other: "EvaluationPoints") -> "EvaluationPoints":
        """Both sets, without repeating a point (a repeated point keeps its velocity row if either has one)."""
        k = np.concatenate([self.k, other.k])
        theta = np.concatenate([self.theta, other.theta])
        velocity = np.concatenate([self.velocity, other.velocity])
        keys, first, inverse = np.unique(np.stack([k, theta]), axis=1, return_index=True, return_inverse=True)
        merged_velocity = np.zeros(first.size, dtype=bool)
        np.logical_or.at(merged_velocity, inverse.ravel(), velocity)
        return EvaluationPoints(k[first], theta[first], merged_velocity)

    @property
    def count(self) -> int:
        return self.k.size

    def positions(self, grid: np.ndarray) -> np.ndarray:
        return grid[self.k] + self.theta * np.diff(grid)[self.k]


@dataclass(frozen=True)
class LinearRows:
    """Rows lower ≤ A z ≤ upper with A (R, N+1) sparse, and what each row stands for.

    ``quantity`` (R,) is ACCELERATION or TORQUE, ``joint`` (R,) 0-based, ``point`` (R,) the index into the
    evaluation points, ``scale`` (R,) the limit's magnitude (for scaled slack in diagnosis).
    """

    A: sp.csr_matrix
    lower: np.ndarray
    upper: np.ndarray
    quantity: np.ndarray
    joint: np.ndarray
    point: np.ndarray
    scale: np.ndarray

    @property
    def count(self) -> int:
        return self.A.shape[0]


def velocity_caps(dq_nodes: np.ndarray, velocity: JointBounds | None) -> np.ndarray:
    """Largest z_k (N+1,) that keeps every joint's q' √z within its velocity limit at the nodes."""
    if velocity is None:
        return np.full(dq_nodes.shape[0], np.inf)
    limit = np.where(dq_nodes >= 0, velocity.upper, -velocity.lower)
    with np.errstate(divide="ignore"):
        caps = (limit / np.abs(dq_nodes)) ** 2
    return caps.min(axis=1)


def build_rows(grid: np.ndarray, points: EvaluationPoints, samples: PathSamples,
               bounds: dict[str, JointBounds], dynamics: ProjectedDynamics | None,
               z_reference: np.ndarray | None = None, z_caps: np.ndarray | None = None) -> LinearRows:
    """Acceleration and torque rows at ``points`` (``samples`` and ``dynamics`` evaluated there).

    Viscous friction d √z is not linear: where ``dynamics.d`` is non-zero, each torque row is split into an
    upper and a lower row that use a conservative linear bound of √z (the tangent at ``z_reference``, the
    previous iterate, on the side where √z pushes towards the limit; the chord from 0 to ``z_caps`` on the
    other). Without ``z_reference`` the viscous term is left out (a first reference profile, not conservative),
    in rows of the same shape, so that a solver can start the next step from this one's basis.
    """
    n_nodes = grid.size
    delta = np.diff(grid)[points.k]
    parts = []
    if "velocity" in bounds and points.velocity.any():
        parts.append(_velocity_rows(samples.dq, bounds["velocity"], points))
    if "acceleration" in bounds:
        parts.append(_rows_of(ACCELERATION, samples.ddq, 0.5 * samples.dq, 0.0, bounds["acceleration"],
                              points, delta))
    if "torque" in bounds and dynamics is not None:
        torque = bounds["torque"]
        if not np.any(dynamics.d):
            parts.append(_rows_of(TORQUE, dynamics.b, dynamics.a, dynamics.c, torque, points, delta))
        else:
            parts.extend(_viscous_torque_rows(dynamics, torque, points, delta, z_reference, z_caps))
    if not parts:
        return LinearRows(sp.csr_matrix((0, n_nodes)), *(np.empty(0) for _ in range(2)),
                          *(np.empty(0, dtype=int) for _ in range(3)), np.empty(0))
    alpha, beta, gamma, lower, upper, quantity, joint, point, scale = (np.concatenate(x) for x in zip(*parts))
    k = points.k[point]
    theta = points.theta[point]
    width = np.diff(grid)[k]
    left = alpha * (1.0 - theta) - beta / width
    right = alpha * theta + beta / width
    rows = np.arange(alpha.size)
    A = sp.csr_matrix((np.concatenate([left, right]), (np.concatenate([rows, rows]), np.concatenate([k, k + 1]))),
                      shape=(alpha.size, n_nodes))
    return LinearRows(A, lower - gamma, upper - gamma, quantity, joint, point, scale)


def _rows_of(quantity, alpha, beta, gamma, limit: JointBounds, points, delta):
    """Rows value = alpha z(s_e) + beta z' + gamma within [lower, upper], flattened point-major."""
    K, n = alpha.shape
    point = np.repeat(np.arange(K), n)
    joint = np.tile(np.arange(n), K)
    gamma = np.broadcast_to(gamma, (K, n)).ravel()
    return (alpha.ravel(), beta.ravel(), gamma, limit.lower[joint], limit.upper[joint],
            np.full(K * n, quantity), joint, point, np.maximum(limit.upper, -limit.lower)[joint])


def _velocity_rows(dq, limit: JointBounds, points):
    """(q' √z)² ≤ limit² on the side of q', linear in z: rows only at the points marked ``velocity``."""
    chosen = np.flatnonzero(points.velocity)
    dq = dq[chosen]
    side = np.where(dq >= 0, limit.upper, -limit.lower)
    n = dq.shape[1]
    scale = np.maximum(limit.upper, -limit.lower)
    return (dq.ravel() ** 2, np.zeros(dq.size), np.zeros(dq.size), np.full(dq.size, -np.inf),
            (side**2).ravel(), np.full(dq.size, VELOCITY), np.tile(np.arange(n), chosen.size),
            np.repeat(chosen, n), np.tile(scale**2, chosen.size))


def _viscous_torque_rows(dynamics, torque, points, delta, z_reference, z_caps):
    """Two one-sided rows per (point, joint): an over-estimate of d √z against the upper limit, an under-estimate against the lower."""
    if z_reference is None:
        z_reference = np.zeros(z_caps.size)
        dynamics = type(dynamics)(dynamics.a, dynamics.b, dynamics.c, np.zeros_like(dynamics.d))
    z_ref = (1.0 - points.theta) * z_reference[points.k] + points.theta * z_reference[points.k + 1]
    # any tangent of the concave √z lies above it; flooring the touch point keeps the slope moderate near z = 0
    root = np.sqrt(np.maximum(z_ref, 1e-4 * max(float(z_reference.max()), 1e-6)))[:, None]
    caps = (1.0 - points.theta) * z_caps[points.k] + points.theta * z_caps[points.k + 1]
    chord_slope = np.where(np.isfinite(caps), 1.0 / np.sqrt(np.maximum(caps, 1e-300)), 0.0)[:, None]
    d = dynamics.d
    # tangent: √z ≤ root/2 + z/(2 root);  chord: √z ≥ z · chord_slope on [0, cap]
    tangent_slope, tangent_offset = d / (2.0 * root), d * root / 2.0
    chord = d * chord_slope
    over_slope = np.where(d >= 0, tangent_slope, chord)
    over_offset = np.where(d >= 0, tangent_offset, 0.0)
    under_slope = np.where(d >= 0, chord, tangent_slope)
    under_offset = np.where(d >= 0, 0.0, tangent_offset)
    inf = np.full(torque.upper.shape, np.inf)
    upper_rows = _rows_of(TORQUE, dynamics.b + over_slope, dynamics.a, dynamics.c + over_offset,
                          JointBounds("torque", -inf, torque.upper), points, delta)
    lower_rows = _rows_of(TORQUE, dynamics.b + under_slope, dynamics.a, dynamics.c + under_offset,
                          JointBounds("torque", torque.lower, inf), points, delta)
    scale = np.maximum(torque.upper, -torque.lower)
    return [_with_scale(upper_rows, scale), _with_scale(lower_rows, scale)]


def _with_scale(rows, scale):
    *head, joint, point, _ = rows
    return (*head, joint, point, scale[joint])
