"""Independent dense check of every imposed limit, on the grid and between its points."""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

import numpy as np

from .limits import UNITS, JointBounds
from .path import JointPath, PathSamples
from .robot import ProjectedDynamics, Robot

DEFAULT_TOLERANCE = 1e-3        # a limit may be exceeded by at most 0.1 %
DEFAULT_POINTS_PER_INTERVAL = 10


@dataclass(frozen=True)
class LimitCheck:
    """The largest utilisation of one limit on one joint (1-based): ``ratio`` = |value| / limit, at ``s`` and ``t_s``."""

    limit: str
    joint: int
    ratio: float
    s: float
    t_s: float
    value: float
    bound: float

    def describe(self) -> str:
        unit = UNITS[self.limit]
        return (f"{self.limit} of joint {self.joint}: {self.value:.6g} {unit} against the limit {self.bound:.6g} "
                f"{unit} ({100 * self.ratio:.2f} %) at s = {self.s:.4f}, t = {self.t_s:.4f} s")


@dataclass(frozen=True)
class VerificationReport:
    """Per limit and joint, the largest |value|/limit over the dense points; ``passed`` if all ≤ 1 + tolerance."""

    checks: tuple[LimitCheck, ...]
    tolerance: float
    points_per_interval: int
    n_points: int
    violating_points: tuple[np.ndarray, np.ndarray] = field(repr=False)  # (interval k, position θ in it)
    repairs: tuple[str, ...] = ()

    @property
    def passed(self) -> bool:
        return all(check.ratio <= 1.0 + self.tolerance for check in self.checks)

    @property
    def worst(self) -> LimitCheck | None:
        return max(self.checks, key=lambda c: c.ratio, default=None)

    @property
    def violations(self) -> tuple[LimitCheck, ...]:
        return tuple(c for c in self.checks if c.ratio > 1.0 + self.tolerance)

    def utilisation(self) -> dict[str, LimitCheck]:
        """The most utilised joint of each limit."""
        out: dict[str, LimitCheck] = {}
        for check in self.checks:
            if check.limit not in out or check.ratio > out[check.limit].ratio:
                out[check.limit] = check
        return out

    def with_repairs(self, repairs) -> "VerificationReport":
        return replace(self, repairs=tuple(repairs))

    def summary(self) -> str:
        lines = [f"dense check: {self.n_points} points ({self.points_per_interval} inside each interval and its "
                 f"ends), tolerance {100 * self.tolerance:g} %: {'passed' if self.passed else 'FAILED'}"]
        lines += ["  " + check.describe() for check in self.utilisation().values()]
        lines += [f"  repair: {r}" for r in self.repairs]
        return "\n".join(lines)


def joint_quantities(samples, z, dz, d2z, need: set[str],
                     dynamics: ProjectedDynamics | None = None) -> dict[str, np.ndarray]:
    """Velocity, acceleration, jerk and torque (M, n) along a path at M points of a profile (z, z', z'' each (M,)).

    Torque needs the projected ``dynamics`` at the same points."""
    root = np.sqrt(np.maximum(z, 0.0))[:, None]
    zc, dzc, d2zc = z[:, None], dz[:, None], d2z[:, None]
    out = {}
    if "velocity" in need:
        out["velocity"] = samples.dq * root
    if "acceleration" in need:
        out["acceleration"] = samples.ddq * zc + 0.5 * samples.dq * dzc
    if "jerk" in need:
        out["jerk"] = (samples.dddq * zc + 1.5 * samples.ddq * dzc + 0.5 * samples.dq * d2zc) * root
    if "torque" in need and dynamics is not None:
        out["torque"] = dynamics.torque(z, dz)
    return out


def verify(path: JointPath, profile, bounds: dict[str, JointBounds], robot: Robot | None = None,
           points_per_interval: int = DEFAULT_POINTS_PER_INTERVAL,
           tolerance: float = DEFAULT_TOLERANCE) -> VerificationReport:
    """Evaluate every limit in ``bounds`` at both ends of each interval and ``points_per_interval`` points inside.

    Uses the path's own derivatives and the profile's own z, z', z''; the dynamics for all points come
    from one batched pass. Torque is checked only when a robot is given.
    """
    dense = profile.dense(points_per_interval)
    n_int, per = dense.s.shape
    # neighbouring intervals share their end node: evaluate the path there once
    unique_s = np.concatenate([dense.s[:, :-1].ravel(), dense.s[-1:, -1]])
    index = np.arange(n_int)[:, None] * (per - 1) + np.arange(per)
    samples = path.evaluate(unique_s)
    need = set(bounds) - ({"torque"} if robot is None else set())
    dynamics = robot.project(samples) if "torque" in need else None
    expand = index.ravel()
    samples = PathSamples(*(x[expand] for x in astuple_shallow(samples)))
    if dynamics is not None:
        dynamics = ProjectedDynamics(*(x[expand] for x in astuple_shallow(dynamics)))
    values = joint_quantities(samples, dense.z.ravel(), dense.dz.ravel(), dense.d2z.ravel(), need, dynamics)
    checks = []
    violating = np.zeros((n_int, per), dtype=bool)
    s_flat, t_flat = dense.s.ravel(), dense.t.ravel()
    for name in sorted(values, key=list(UNITS).index):
        limit = bounds[name]
        ratio = limit.ratio(values[name])
        violating |= (ratio > 1.0 + tolerance).reshape(n_int, per, -1).any(axis=2)
        worst = np.argmax(ratio, axis=0)
        for j, i in enumerate(worst):
            value = values[name][i, j]
            checks.append(LimitCheck(name, j + 1, float(ratio[i, j]), float(s_flat[i]), float(t_flat[i]),
                                     float(value), float(limit.upper[j] if value >= 0 else limit.lower[j])))
    k, j = np.nonzero(violating)
    return VerificationReport(tuple(checks), tolerance, points_per_interval, int(unique_s.size),
                              (k, np.linspace(0.0, 1.0, per)[j]))


def astuple_shallow(instance) -> tuple:
    """A dataclass's fields in order, without astuple's deep copy."""
    return tuple(getattr(instance, f.name) for f in fields(instance))
