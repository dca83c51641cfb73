"""Joint ranges along a path: the path alone decides them (no speed profile moves q off the path), so they are
checked once, exactly, before planning.

A joint's extremes along q(s) lie at the path's ends or where q'_j changes sign. The check samples the path
densely; where a sampled extreme comes within the interpolation error (max |q''| h²/8 for a spacing h, with
a margin) of a limit, it evaluates q exactly at that joint's reversals (``JointPath.direction_changes``,
refined by bisection) instead.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from .errors import InvalidInput
from .limits import joint_label, unit
from .path import JointPath

POSITION_LIMITS = ("raise", "warn")
#: a range is exceeded when q passes it by more than this [rad or m] (rounding of waypoints set on a limit)
RANGE_SLACK = 1e-9
SAMPLES = 2049
#: waypoints that leave a range but fit every range once read as degrees were almost surely given in degrees
DEGREES = np.pi / 180.0


@dataclass(frozen=True)
class RangeExcess:
    """Joint ``joint`` (0-based) leaves its range: ``value`` beyond ``bound`` by ``excess`` > 0 at ``s``, outside
    on ``s_interval``."""

    joint: int
    label: str
    value: float
    bound: float
    excess: float
    s: float
    s_interval: tuple[float, float]
    unit: str

    def describe(self) -> str:
        side = "above its upper" if self.value > self.bound else "below its lower"
        return (f"{self.label} reaches {self.value:.6g} {self.unit} at s = {self.s:.4f}, {self.excess:.4g} "
                f"{self.unit} {side} limit {self.bound:.6g} {self.unit} (outside for s in "
                f"[{self.s_interval[0]:.4f}, {self.s_interval[1]:.4f}])")


@dataclass(frozen=True)
class PositionReport:
    """Per joint, the lowest and highest position along the path [rad or m] and the range; ``excesses`` where
    a joint leaves it (empty: ``passed``). Continuous joints and joints without a range have ±inf bounds."""

    lowest: np.ndarray
    highest: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    excesses: tuple[RangeExcess, ...]
    labels: tuple[str, ...]
    units: tuple[str, ...]

    @property
    def passed(self) -> bool:
        return not self.excesses

    def closest(self) -> tuple[int, float] | None:
        """(joint, margin): the joint closest to an end of its range, relative to the range's width (as
        ``pathpacer check`` ranks them: rad and m are not compared), and its distance to it [rad or m]."""
        margin = np.minimum(self.upper - self.highest, self.lowest - self.lower)
        ranged = np.isfinite(margin)
        if not ranged.any():
            return None
        relative = margin[ranged] / (self.upper - self.lower)[ranged]
        j = int(np.flatnonzero(ranged)[np.argmin(relative)])
        return j, float(margin[j])

    def summary(self) -> str:
        closest = self.closest()
        if closest is None:
            return "positions: no joint has a range"
        if self.excesses:
            return "positions: OUTSIDE the range: " + "; ".join(e.describe() for e in self.excesses)
        j, margin = closest
        return (f"positions: within every range; closest {self.labels[j]}, {margin:.4g} {self.units[j]} inside "
                f"[{self.lower[j]:.6g}, {self.upper[j]:.6g}] {self.units[j]}")


def check_positions(path: JointPath, lower, upper, joint_names=None, kinds=None) -> PositionReport:
    """Every joint's extremes along ``path`` against its range [``lower``, ``upper``] (n,) [rad or m]; the same
    path checked against the same ranges again (a replan with other limits) gets the report of the first time."""
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    key = (lower.tobytes(), upper.tobytes(), None if joint_names is None else tuple(joint_names),
           None if kinds is None else tuple(kinds))
    reports = _REPORTS.setdefault(path, {})
    if key not in reports:
        reports[key] = _checked(path, lower, upper, joint_names, kinds)
    return reports[key]


# per path (while it lives), its reports by ranges: a path never changes, nor does what it passes through
_REPORTS: "weakref.WeakKeyDictionary[JointPath, dict]" = weakref.WeakKeyDictionary()


def _checked(path: JointPath, lower: np.ndarray, upper: np.ndarray, joint_names, kinds) -> PositionReport:
    n = path.n_joints
    s = np.linspace(path.s_start, path.s_end, SAMPLES)
    samples = path.evaluate(s)
    low_at, high_at = samples.q.argmin(axis=0), samples.q.argmax(axis=0)
    lowest, highest = samples.q.min(axis=0), samples.q.max(axis=0)
    s_low, s_high = s[low_at], s[high_at]
    between = 2.0 * np.abs(samples.ddq).max(axis=0) * (s[1] - s[0]) ** 2 / 8.0  # twice the bound: q'' varies
    labels = tuple(joint_label(j, joint_names) for j in range(n))
    units = tuple(unit("position", kinds[j] if kinds else None) for j in range(n))
    for j in np.flatnonzero((highest + between > upper - RANGE_SLACK) | (lowest - between < lower + RANGE_SLACK)):
        turns = path.direction_changes(j)
        if turns.size:
            q = path.evaluate(turns).q[:, j]
            if q.min() < lowest[j]:
                lowest[j], s_low[j] = q.min(), turns[np.argmin(q)]
            if q.max() > highest[j]:
                highest[j], s_high[j] = q.max(), turns[np.argmax(q)]
    excesses = []
    for j in range(n):
        for value, bound, s, sign in ((highest[j], upper[j], s_high[j], 1.0), (lowest[j], lower[j], s_low[j], -1.0)):
            if np.isfinite(bound) and sign * (value - bound) > RANGE_SLACK:
                excesses.append(RangeExcess(j, labels[j], float(value), float(bound), float(sign * (value - bound)),
                                            float(s), _outside(path, j, bound, sign, s), units[j]))
    return PositionReport(lowest, highest, lower, upper, tuple(excesses), labels, units)


def _outside(path: JointPath, joint: int, bound: float, sign: float, s_worst: float) -> tuple[float, float]:
    """The stretch of s around ``s_worst`` where joint ``joint`` stays beyond ``bound`` (to 1e-4 of the path)."""
    s = np.linspace(path.s_start, path.s_end, 10001)
    beyond = sign * (path.evaluate(s).q[:, joint] - bound) > 0
    k = int(np.clip(np.searchsorted(s, s_worst), 0, s.size - 1))
    if not beyond[k]:
        return float(s_worst), float(s_worst)
    first = k - int(np.argmin(beyond[k::-1])) + 1 if not beyond[:k + 1].all() else 0
    last = k + int(np.argmin(beyond[k:])) - 1 if not beyond[k:].all() else s.size - 1
    return float(s[first]), float(s[last])


def looks_like_degrees(report: PositionReport) -> bool:
    """Out of range as given, past a full turn on some revolute joint (no range in radians goes there, and a
    radian path that only overshoots a range does not), but inside every range once multiplied by π/180:
    degrees where radians belong."""
    ranged = np.isfinite(report.lower) & np.isfinite(report.upper)
    if report.passed or not ranged.any():
        return False
    revolute = ranged & (np.array(report.units) == "rad")
    if not np.any(np.maximum(np.abs(report.lowest), np.abs(report.highest))[revolute] > 2 * np.pi + RANGE_SLACK):
        return False
    low, high = report.lowest[ranged] * DEGREES, report.highest[ranged] * DEGREES
    return bool(np.all(low >= report.lower[ranged] - RANGE_SLACK) and np.all(high <= report.upper[ranged] + RANGE_SLACK))


def enforce(report: PositionReport, mode: str) -> list[str]:
    """Raise InvalidInput on a range excess (always when the waypoints look like degrees), or, with ``mode``
    "warn", return it as notes."""
    if report.passed:
        return []
    text = "; ".join(e.describe() for e in report.excesses)
    if looks_like_degrees(report):
        raise InvalidInput(f"plan: the path leaves the joint ranges ({text}); read as degrees it would fit every "
                           f"range: give the waypoints in radians (numpy.radians(waypoints)), prismatic joints in m.")
    if mode == "raise":
        raise InvalidInput(f"plan: the path leaves the joint ranges: {text}. Move the waypoints inside the ranges, "
                           f"use a path shape that does not overshoot between them (JointPath.from_waypoints(..., "
                           f"shape='monotone')), or pass position_limits='warn' to plan it anyway.")
    return [f"the path leaves the joint ranges (position_limits='warn'): {text}."]


def continuous_turns(path: JointPath, kinds, joint_names=None) -> list[str]:
    """Notes for each continuous joint that turns by more than half a turn between two waypoints of ``path``
    (``JointPath.from_waypoints``): the angles are taken as given (the long way round, as planned), where a
    controller's wrapped angles (3.1 then -3.1 rad) may have meant the short way."""
    if path.waypoint_s is None or not kinds or "continuous" not in kinds:
        return []
    q = path.evaluate(np.asarray(path.waypoint_s, dtype=float)).q
    notes = []
    for j in (j for j, kind in enumerate(kinds) if kind == "continuous"):
        turns = np.diff(q[:, j])
        k = int(np.argmax(np.abs(turns)))
        if abs(turns[k]) > np.pi:
            short = (turns[k] + np.pi) % (2 * np.pi) - np.pi
            notes.append(f"{joint_label(j, joint_names)}, a continuous joint, turns by {turns[k]:.4g} rad between waypoints "
                         f"{k + 1} and {k + 2}, as its angles are given; the short way round is {short:.4g} rad "
                         f"(waypoint {k + 2} at {q[k, j] + short:.6g} rad instead of {q[k + 1, j]:.6g}).")
    return notes
