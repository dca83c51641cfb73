"""What every limit kind shares, and what it is given: the path at points (rows), a motion (checks).

A limit kind is one class in one module of this package; an instance is one imposed limit (the velocity
limit of every joint, the linear speed of one frame point, …), a value in the ``dict`` of limits that the
planner, the dense check, the diagnosis, the plots and ``pathpacer check`` iterate over. It holds
- ``name`` (its key in that dict, unique), ``quantity`` (what it limits, for messages), ``label(j)`` and
  ``unit_of(j)`` of its components j (joints, axes, or one norm);
- ``bounds_at(s)``: its (lower, upper) bounds (M, c) at path parameters s; ``ratio(values, s)``;
- ``blocks(at, quantity, …)``: its rows at a set of points as RowBlocks (coefficients of z, z', z'' per
  point and component, ``formulations.rows``), linear in any profile's variables, each coupling only the
  variables of its own point; ``moves(at)`` if they depend on a reference profile (a linearisation);
- ``caps(at)`` for a bound on z alone (a speed: exact, since ṡ is a scalar): z ≤ cap at the points, as
  column bounds where z is a variable itself and rows elsewhere (``cap_rows``);
- ``values(motion)`` (M, c) along a motion: the profile's motion at the check points, or sampled;
- ``hint`` (what to change when it makes a path infeasible) and ``raise_in_units(σ, scale)``;
- ``panel`` (its plot: a title) and its job/CLI spelling (``job_key``, ``cli_flag``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np


def ratio(values: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """|value| / limit on the side of the value's sign (0 where that side is free); > 1 means exceeded."""
    return np.where(values >= 0, values / upper, values / lower)


def norm_caps(rate: np.ndarray, limit: np.ndarray) -> np.ndarray:
    """Largest z (M,) with ‖rate‖ √z ≤ limit at M points: limit² / ‖rate‖² (inf where the rate is zero).
    ``rate`` (M, 3) a path derivative (per unit s), ``limit`` (M,)."""
    with np.errstate(divide="ignore"):
        return limit**2 / np.sum(rate**2, axis=1)


def axis_caps(rate: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Largest z (M, c) keeping each component of rate · √z within [lower, upper] (on the side of its sign):
    (bound / rate)², inf where the rate is zero or that side free."""
    side = np.where(rate >= 0, upper, -lower)
    with np.errstate(divide="ignore"):
        return (side / np.abs(rate)) ** 2


def combined_caps(limits, at: "AtPoints") -> np.ndarray:
    """Largest z (M,) that every cap kind among ``limits`` allows at the points (inf where none bounds it)."""
    caps = np.full(at.samples.s.size, np.inf)
    for limit in limits.values():
        if limit.caps_z:
            caps = np.minimum(caps, limit.caps(at))
    return caps


@dataclass(eq=False)
class AtPoints:
    """A path at M points, as the rows need it: ``samples`` (PathSamples), ``dynamics`` (ProjectedDynamics,
    with a torque limit) and the frame points' paths (FramePath per FrameKinematics), made when first asked."""

    samples: object
    dynamics: object = None
    frames: dict = field(default_factory=dict)

    def frame(self, kinematics):
        if kinematics not in self.frames:
            self.frames[kinematics] = kinematics.along_path(self.samples)
        return self.frames[kinematics]

    def take(self, index) -> "AtPoints":
        """The same at the points ``index`` (picked, reordered or repeated)."""
        from ..path import take_rows
        return AtPoints(take_rows(self.samples, index), None if self.dynamics is None else take_rows(self.dynamics, index),
                        {k: take_rows(v, index) for k, v in self.frames.items()})


class Motion:
    """A motion at M instants: joint positions ``q`` [rad], ``qd``, ``qdd``, ``qddd`` (each (M, n)) and, when first
    asked, its joint torque (inverse dynamics of ``robot``, friction against sign(``direction``)) and the motion
    of any frame point (Pinocchio's kinematics on q, q̇, q̈)."""

    def __init__(self, q, qd, qdd, qddd=None, robot=None, direction=None, s=None):
        self.q, self.qd, self.qdd, self.qddd = q, qd, qdd, qddd
        self.robot, self.direction, self.s = robot, direction, s
        self._frames = {}

    @classmethod
    def along(cls, samples, z, dz, d2z, robot=None) -> "Motion":
        """The motion of a path (PathSamples at M points) followed with z, z', z'' (M,) there."""
        root = np.sqrt(np.maximum(z, 0.0))[:, None]
        zc, dzc, d2zc = np.maximum(z, 0.0)[:, None], dz[:, None], d2z[:, None]
        return cls(samples.q, samples.dq * root, samples.ddq * zc + 0.5 * samples.dq * dzc,
                   (samples.dddq * zc + 1.5 * samples.ddq * dzc + 0.5 * samples.dq * d2zc) * root, robot,
                   samples.dq, samples.s)

    @cached_property
    def torque(self) -> np.ndarray:
        """Joint torque (M, n) [N·m] from inverse dynamics on the motion itself (RNEA plus friction)."""
        return self.robot.inverse_dynamics(self.q, self.qd, self.qdd, motion_direction=self.direction)

    def frame(self, kinematics):
        """The FrameMotion of ``kinematics``' point along this motion."""
        if kinematics not in self._frames:
            self._frames[kinematics] = kinematics.of_motion(self.q, self.qd, self.qdd)
        return self._frames[kinematics]
