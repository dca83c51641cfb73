"""Independent dense check of every imposed limit, on the grid and between its points."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from . import _core
from .kinds import Motion, as_kinds, is_joint_limit
from .limits import UNITS, against
from .path import JointPath
from .rest_points import along_profile
from .robot import Robot

DEFAULT_TOLERANCE = 1e-3        # a limit may be exceeded by at most 0.1 %
DEFAULT_POINTS_PER_INTERVAL = None  # as many as CHECK_DENSITY asks for
# by profile kind, the fewest check points inside an interval and the largest spacing between them (a fraction of
# the path) by default. With the peak search, the maximum of every limit and joint above 99 % agrees with a 40×
# denser check's to 5e-6 (benchmarks/check_density.py, seeded random Racer3 paths at N = 50 … 2000) when a
# piecewise-linear z has 1 point per interval from N = 100 on and 3 at N = 50, a B-spline z 5, and 11 at N = 50;
# a spline overshooting between near-duplicate waypoints (tests/test_sweep.py, N = 39 and 40) needed 5 and 8 per
# interval at N = 40, hence 1/400 for linear (9 at N = 40, 3 at N = 100, 1 from N = 400 on)
CHECK_DENSITY = {"linear": (1, 1 / 400), "bspline": (5, 1 / 600)}
PEAK_RISE = 1e-3                # how far a peak between check points may rise above them, at most (measured:
# up to 0.0034 % at N = 100, benchmarks/between_points.py); a check point further below the repair threshold
# has no peak beside it to look for
#: a step of q̈ at a rest point (or where an end acceleration is given) counts as a jerk of step × this rate: what
#: a controller sampling at 1 kHz sees across the boundary
STEP_RATE_HZ = 1000.0
#: the limits the compiled arithmetic (rust/src/check.rs) computes, in its order: the joint limit kinds of these
#: names; a plan with any other kind is checked in numpy
COMPILED_LIMITS = ("velocity", "acceleration", "jerk", "torque")
#: a z that falls (or rises) by this factor or more across an interval is checked at STEEP_POINTS more points
#: there: |q'| √z then bends too sharply for the peak search's parabolas (seen: velocity 100.1–100.5 % next to a
#: node where the LP left z near zero, at N = 88–270, with the check passing; and 100.26 % where z rose by a
#: factor 3.2 across one interval of a socp plan at N = 322, sweep seed 3599: the parabola through the three
#: check points there peaked at 99.6 %). The parabola through √z at θ = 0, ½, 1 errs by 0.023 % where z changes
#: by 1.5× across the interval, 0.12 % at 2×, 0.59 % at 3.15× (measured, z linear): a quarter of the tolerance at 1.5×
STEEP_SHARE = 2 / 3
STEEP_POINTS = 24
REST_QUARTER = 0.25
#: distances from a rest point (in δ) of more check points, 8 an octave from δ to 2^-20 δ: its path bends on
#: the scale of the distance from it (a given start acceleration: jerk 100.30 % at δ/120, between points 2e-3 δ
#: apart; two close stops: q̈ 100.15 % at 0.55 δ from the end)
REST_GRADES = 2.0 ** (-np.arange(20 * 8) / 8)
#: how far below the repair threshold three neighbouring check points may lie and still bracket a peak above it:
#: more than PEAK_RISE where the path bends sharply within an interval (a monotone-shape path of xarm7 under a
#: B-spline profile: 99.60 % at the check points, 100.12 % at the peak between them, which the exported samples
#: showed); the parabola's vertex decides which of them is evaluated, so the wider reach costs little
PEAK_REACH = 0.05
PEAK_SLACK = 1e-5               # a parabola's vertex this far below the threshold is looked at too: its estimate
# of the peak is off by about that much where the quantity is not quite a parabola


@dataclass(frozen=True)
class LimitCheck:
    """The largest utilisation of one limit on one of its components (a joint, an axis; 1-based): ``ratio`` =
    |value| / limit, at ``s`` and ``t_s``. ``limit`` is its name among the plan's limits ("velocity", "linear
    speed of frame 'tool0'"); ``label`` says what it is ("velocity of joint 3"), ``unit`` its unit."""

    limit: str
    joint: int
    ratio: float
    s: float
    t_s: float
    value: float
    bound: float
    unit: str = ""      # of value and bound (rad/s … N·m, m/s … N for a prismatic joint, m/s for a frame)
    label: str = ""     # the component, e.g. "joint 3 (panda_joint3)", "frame 'tool0' along x"
    quantity: str = ""  # what is limited, when ``limit`` (its name among the plan's limits) says more
    detail: str = ""    # what the value is, where it is not the quantity itself (a step at a rest point)

    def describe(self) -> str:
        quantity = self.quantity or self.limit
        what = f"{quantity} of {self.label}" if self.label else (quantity if self.quantity else
                                                                   f"{quantity} of joint {self.joint}")
        unit = self.unit or UNITS.get(self.limit, "")
        detail = f" ({self.detail})" if self.detail else ""
        return (f"{what}: {against(self.value, self.bound, unit)} "
                f"({100 * self.ratio:.2f} %) at s = {self.s:.4f}, t = {self.t_s:.4f} s{detail}")


@dataclass(frozen=True)
class VerificationReport:
    """Per limit and joint, the largest |value|/limit over the dense points; ``passed`` if all ≤ 1 + tolerance."""

    checks: tuple[LimitCheck, ...]
    tolerance: float
    points_per_interval: int
    n_points: int
    violating_points: tuple[np.ndarray, np.ndarray] = field(repr=False)  # (interval k, position θ in it)
    repairs: tuple[str, ...] = ()
    peak_points: int = 0  # points added at local maxima between the regular ones
    unset: tuple[str, ...] = ()  # the limits left unset for some joint, e.g. "torque of joint 3 (panda_joint3)"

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

    def on_path_parameter(self, path_parameter, real_time=None) -> "VerificationReport":
        """The report with each check's ``s`` mapped by ``path_parameter`` (from a planned parameter σ to s), and
        its ``t_s`` by ``real_time`` if given (from the profile's time to the motion's, dwells at stops added)."""
        s = path_parameter(np.array([c.s for c in self.checks]))
        t = np.array([c.t_s for c in self.checks]) if real_time is None else \
            real_time(np.array([c.t_s for c in self.checks]))
        return replace(self, checks=tuple(replace(c, s=float(x), t_s=float(y)) for c, x, y in zip(self.checks, s, t)))

    def summary(self) -> str:
        peaks = f", and {self.peak_points} at peaks between them" if self.peak_points else ""
        lines = [f"dense check: {self.n_points} points ({self.points_per_interval} inside each interval and its "
                 f"ends{peaks}), tolerance {100 * self.tolerance:g} %: {'passed' if self.passed else 'FAILED'}"]
        lines += ["  " + check.describe() for check in self.utilisation().values()]
        if self.unset:
            lines.append(f"  not checked (no limit set): {', '.join(self.unset)}")
        lines += [f"  repair: {r}" for r in self.repairs]
        return "\n".join(lines)


def verify(path: JointPath, profile, bounds: dict, robot: Robot | None = None,
           points_per_interval: int | None = DEFAULT_POINTS_PER_INTERVAL,
           tolerance: float = DEFAULT_TOLERANCE, repair_above: float | None = None,
           steps: dict | None = None) -> VerificationReport:
    """Evaluate every limit in ``bounds`` at both ends of each interval and ``points_per_interval`` points inside
    (by default as many as ``check_density`` gives for the profile's kind), on both sides of every corner of the
    path, and on both sides of every point where a joint
    with Coulomb friction reverses (its torque jumps there); and where three neighbouring points inside an
    interval bracket a peak whose parabola rises above 1 + ``repair_above``, at the peak itself.

    Uses the path's own derivatives and the profile's own z, z', z''; the torque comes from inverse dynamics
    (batched RNEA, friction added) on the motion q, q̇, q̈ at the points, not from the projected form
    a z' + b z + c + d √z the planner's rows use, and a frame point's speed and acceleration from Pinocchio's
    kinematics on that motion, not from the rows' p', p''. Torque is checked only when a robot is given.
    ``bounds``: the imposed limits by name (``PlanResult.limits``; limit kinds, ``pathpacer.kinds``).
    ``violating_points`` lists the points (interval k, position θ) whose ratio exceeds 1 + ``repair_above``
    (default: the tolerance). ``steps``: {path parameter of a grid node: q̈ (n,) [rad/s²] asked there} (a
    plan's rest points, ``RestPlan.asked``): with a jerk limit, a jump of q̈ from it counts as the jerk a
    controller at STEP_RATE_HZ sees.

    A B-spline plan that comes to rest is planned along a stretched parameter (``pathpacer.rest_points``); its
    ``result.profile`` knows it, so ``path`` may be the path you planned (in s) or ``result.path``: the check
    runs on the stretched path either way, and reports positions s of your path. ``result.verify()`` checks a
    plan with its own rest points' steps.
    """
    path, steps, to_s = along_profile(path, profile, steps)
    report = DenseCheck(path, profile.grid, bounds, robot, points_per_interval, profile.kind, steps)(
        profile, tolerance, repair_above)
    return report if to_s is None else report.on_path_parameter(to_s)


class DenseCheck:
    """The dense check of one path on one grid: the path at the check points is evaluated once, so that
    checking another profile on the same grid (a repair round) costs only the inverse dynamics and the
    arithmetic."""

    def __init__(self, path: JointPath, grid: np.ndarray, bounds: dict,
                 robot: Robot | None = None, points_per_interval: int | None = DEFAULT_POINTS_PER_INTERVAL,
                 kind: str = "linear", steps: dict | None = None):
        """``kind``: of the profiles to check ("linear", "bspline"), for the default density. ``steps``: {parameter
        of a grid node: q̈ (n,) asked there}: at rest points and given end accelerations a jump from it counts as a
        jerk (STEP_RATE_HZ), where a jerk limit is imposed."""
        self.steps = dict(steps or {}) if "jerk" in bounds else {}
        self.points_per_interval = check_density(grid, kind) if points_per_interval is None else \
            int(points_per_interval)
        self.bounds = {name: limit for name, limit in as_kinds(bounds).items()
                       if robot is not None or not getattr(limit, "needs_robot", False)}
        self.need = set(self.bounds)
        dynamics = any(getattr(limit, "needs_robot", False) for limit in self.bounds.values())
        self.path, self.grid = path, grid
        self.robot = robot if dynamics else None
        # both sides of the path's corners and of friction reversals, after the regular points
        self._extra = extra_points(path, grid, self.robot)
        self.n_extra = self._extra[0].size
        self.near_rest = near_rest_points(path, grid)
        pieces = short_pieces(path, grid, self.points_per_interval)
        # each short piece at its ends, quarters and middle: the peaks between them are found for each profile
        self._piece_s = (pieces[:, :1] + np.diff(pieces, axis=1) * np.linspace(0.0, 1.0, 5)).ravel() \
            if pieces.size else np.empty(0)
        self._piece_samples = path.evaluate(self._piece_s) if pieces.size else None
        self.compiled = all(name in COMPILED_LIMITS and is_joint_limit(name, limit)
                            for name, limit in self.bounds.items())
        self._sides = {name: (np.ascontiguousarray(bounds[name].lower, dtype=float),
                              np.ascontiguousarray(bounds[name].upper, dtype=float))
                       for name in self.need} if self.compiled else {}
        # a piecewise-linear profile on a path of polynomial pieces without jerk: the whole check compiled
        self._pieces = path._polynomial_pieces() if self.compiled and kind == "linear" and "jerk" not in self.need \
            else None

    @cached_property
    def _points(self):
        """(k, θ) of every check point (``check_points``) and the path there, evaluated once."""
        n = self.grid.size - 1
        u = np.linspace(0.0, 1.0, self.points_per_interval + 2)
        k = np.concatenate([np.repeat(np.arange(n), u.size), self._extra[0]])
        theta = np.concatenate([np.tile(u, n), self._extra[1]])
        s = self.grid[k] + np.diff(self.grid)[k] * theta
        return k, theta, self.path.evaluate(s)

    @property
    def k(self) -> np.ndarray:
        return self._points[0]

    @property
    def theta(self) -> np.ndarray:
        return self._points[1]

    @property
    def samples(self):
        return self._points[2]

    @cached_property
    def n_points(self) -> int:
        """The check points, each once (neighbouring intervals share their end node: it counts once; evaluating
        it twice costs less than gathering the rows of one evaluation)."""
        return int(np.unique(self.samples.s).size)

    def __call__(self, profile, tolerance: float = DEFAULT_TOLERANCE, repair_above: float | None = None,
                 compiled: bool = True) -> VerificationReport:
        """The report for ``profile``: its arithmetic compiled (rust/src/check.rs), or with ``compiled=False``
        in numpy (the reference the compiled check is tested against)."""
        repair_above = tolerance if repair_above is None else repair_above
        if compiled and self.compiled:
            return self._compiled(profile, tolerance, repair_above)
        at, values = self._values(profile, self.k, self.theta, self.samples)
        at_s = at.s
        ratios = {name: self.bounds[name].ratio(value, at_s) for name, value in values.items()}
        k, theta = self.k, self.theta
        peak_k, peak_theta = _joined_points(self._peaks(ratios, repair_above), steep_points(profile), self.near_rest,
                                            self._piece_peaks(profile))
        if peak_k.size:  # the local maxima between check points that may pass the repair threshold
            s = self.grid[peak_k] + np.diff(self.grid)[peak_k] * peak_theta
            peak_at, peak_values = self._values(profile, peak_k, peak_theta, self.path.evaluate(s))
            k, theta = np.concatenate([k, peak_k]), np.concatenate([theta, peak_theta])
            at_s = np.concatenate([at.s, peak_at.s])
            values = {name: np.concatenate([values[name], peak_values[name]]) for name in values}
            ratios = {name: np.concatenate([ratios[name], self.bounds[name].ratio(peak_values[name], peak_at.s)])
                      for name in ratios}
        violating = np.zeros(k.size, dtype=bool)
        worst = {}
        for name in values:
            ratio = ratios[name]
            violating |= (ratio > 1.0 + repair_above).any(axis=1)
            i = np.argmax(ratio, axis=0)
            columns = np.arange(i.size)
            worst[name] = (i, ratio[i, columns], values[name][i, columns])
        return self._report(profile, tolerance, k, theta, at_s, worst, violating, peak_k.size)

    def _compiled(self, profile, tolerance, repair_above) -> VerificationReport:
        if self._pieces is not None and profile.kind == "linear" and self._piece_samples is None:
            return self._compiled_linear(profile, tolerance, repair_above)  # (short pieces: their peaks in numpy)
        at = profile.at_points(self.k, self.theta, with_time=False)
        per = self.points_per_interval + 2
        worst, violating, keys = self._limits(at, self.samples, repair_above, self.k.size - self.n_extra, per)
        k, theta, at_s = self.k, self.theta, at.s
        peak_k = np.floor(keys).astype(int)
        peak_k, peak_theta = _joined_points((peak_k, keys - peak_k), steep_points(profile), self.near_rest,
                                            self._piece_peaks(profile))
        if peak_k.size:  # the local maxima between check points that may pass the repair threshold
            peak_at = profile.at_points(peak_k, peak_theta, with_time=False)
            s = self.grid[peak_k] + np.diff(self.grid)[peak_k] * peak_theta  # as the reference does
            peak_worst, peak_violating, _ = self._limits(peak_at, self.path.evaluate(s), repair_above, 0, 0)
            for name, (index, ratio, value) in peak_worst.items():
                higher = ratio > worst[name][1]  # strictly: on a tie the regular point, as argmax over both
                worst[name] = tuple(np.where(higher, new, old) for new, old in
                                    zip((index + k.size, ratio, value), worst[name]))
            k, theta = np.concatenate([k, peak_k]), np.concatenate([theta, peak_theta])
            at_s = np.concatenate([at_s, peak_at.s])
            violating = np.concatenate([violating, peak_violating])
        return self._report(profile, tolerance, k, theta, at_s, worst, violating, peak_k.size)

    def _compiled_linear(self, profile, tolerance, repair_above) -> VerificationReport:
        """The whole check of a piecewise-linear profile in one compiled call (rust/src/dense.rs): the same points,
        arithmetic and peaks as ``_compiled`` (the steep intervals' and near-rest points with the peaks; a path
        with short pieces goes ``_compiled``'s way); the torque from inverse dynamics on the motion, called back."""
        torque = None
        if self.robot is not None:
            robot = self.robot

            def torque(q, qd, qdd, direction):
                return np.ascontiguousarray(robot.inverse_dynamics(q, qd, qdd, motion_direction=direction))
        names = [name for name in UNITS if name in self.need]
        breaks, coef = self._pieces
        # (the compiled check sorts them with the peaks and takes each once, as _joined_points)
        more = (np.concatenate(side) for side in zip(steep_points(profile), self.near_rest))
        k, theta, s, largest, violating, n_peaks, n_points = _core.check_linear(
            breaks, coef, self.path._x_start, self.path._x_length, self.grid, profile.z, profile.node_times,
            self.points_per_interval + 2,
            *self._extra, *more,
            tuple(self._sides.get(name) for name in ("velocity", "acceleration", "torque")),
            (1.0 + repair_above, 1.0 + repair_above - PEAK_REACH, 1.0 + repair_above - PEAK_SLACK, PEAK_RISE), torque)
        self.__dict__["n_points"] = n_points
        return self._report(profile, tolerance, k, theta, s, dict(zip(names, largest)), violating, n_peaks)

    def _limits(self, at, samples, repair_above, n_regular, per):
        """The compiled arithmetic at the points of ``at`` (with the path's ``samples`` there): per checked
        quantity (index, ratio, value) of each joint's largest ratio, the points above the repair threshold, and
        the peaks (k + θ) to look at between the first ``n_regular`` points (``per`` to an interval)."""
        torque = None
        if self.robot is not None:
            z, dz = np.maximum(at.z, 0.0)[:, None], at.dz[:, None]
            values = self.robot.inverse_dynamics(samples.q, samples.dq * np.sqrt(z),
                                                 samples.ddq * z + 0.5 * samples.dq * dz, motion_direction=samples.dq)
            torque = (np.ascontiguousarray(values, dtype=float), *self._sides["torque"])
        names = [name for name in COMPILED_LIMITS if name in self.need]
        largest, violating, keys = _core.check_limits(
            samples.dq, samples.ddq, samples.dddq, np.ascontiguousarray(at.z, dtype=float),
            np.ascontiguousarray(at.dz, dtype=float), np.ascontiguousarray(at.d2z, dtype=float),
            *(self._sides.get(name) for name in ("velocity", "acceleration", "jerk")), torque,
            1.0 + repair_above, n_regular, per, 1.0 + repair_above - PEAK_REACH, 1.0 + repair_above - PEAK_SLACK,
            PEAK_RISE)
        return dict(zip(names, (tuple(np.asarray(a) for a in best) for best in largest))), violating, keys

    def _report(self, profile, tolerance, k, theta, at_s, worst, violating, n_peaks) -> VerificationReport:
        """The report from each checked quantity's (index, ratio, value) of every joint's largest ratio among
        the points (k, θ) at ``at_s`` (or (index, ratio, value, s, t), its places already known)."""
        worst = _placed(profile, k, theta, at_s, worst)
        checks = []
        for name, (_, largest, values, s_at, t_at) in worst.items():
            limit = self.bounds[name]
            # each component's bounds where its largest ratio is, in one call (row j: component j's point)
            if is_joint_limit(name, limit):  # constant bounds
                lowers, uppers = limit.lower.tolist(), limit.upper.tolist()
            else:
                columns = np.arange(len(s_at))
                lowers, uppers = (bound[columns, columns].tolist() for bound in limit.bounds_at(np.asarray(s_at)))
            quantity = limit.quantity
            for j, (ratio, value) in enumerate(zip(largest.tolist(), values.tolist())):
                lower, upper = lowers[j], uppers[j]
                if math.isinf(upper) and math.isinf(lower):
                    continue  # that component's limit is unset: a joint's is reported in ``unset``
                checks.append(LimitCheck(name, j + 1, ratio, s_at[j], t_at[j], value, upper if value >= 0 else lower,
                                         limit.unit_of(j), limit.label(j), quantity))
        if self.steps:
            checks = self._with_steps(profile, checks)
        unset = tuple(f"{limit.quantity} of {limit.label(j)}" for name, limit in self.bounds.items()
                      if name in worst for j in getattr(limit, "unset", ()))
        return VerificationReport(tuple(checks), tolerance, self.points_per_interval, self.n_points,
                                  (k[violating], theta[violating]), peak_points=int(n_peaks), unset=unset)

    def _with_steps(self, profile, checks: list[LimitCheck]) -> list[LimitCheck]:
        """``checks`` with each joint's jerk check replaced by the jump of q̈ at a rest point (or where an end
        acceleration is given) from the asked value, as a jerk at STEP_RATE_HZ, where that is larger."""
        x = np.array(sorted(self.steps))
        asked = np.array([self.steps[v] for v in x])
        k = np.clip(np.searchsorted(self.grid, x, side="right") - 1, 0, self.grid.size - 2)
        theta = np.clip((x - self.grid[k]) / np.diff(self.grid)[k], 0.0, 1.0)
        at = profile.at_points(k, theta)
        step = Motion.along(self.path.evaluate(x), at.z, at.dz, at.d2z).qdd - asked
        jerk = self.bounds["jerk"]
        value = step * STEP_RATE_HZ
        ratio = jerk.ratio(value)
        out = []
        for check in checks:
            j = check.joint - 1
            i = int(np.argmax(ratio[:, j]))
            if check.limit == "jerk" and ratio[i, j] > check.ratio:
                check = replace(check, ratio=float(ratio[i, j]), s=float(x[i]), t_s=float(at.t[i]),
                                value=float(value[i, j]),
                                bound=float(jerk.upper[j] if value[i, j] >= 0 else jerk.lower[j]),
                                detail=f"a step of q̈ by {step[i, j]:.4g} from the state asked at this rest point "
                                       f"or end, seen at {STEP_RATE_HZ:g} Hz")
            out.append(check)
        return out

    def _values(self, profile, k, theta, samples):
        """The profile at the points (θ of intervals k) and every checked quantity there, (M, n) each."""
        at = profile.at_points(k, theta, with_time=False)
        # the motion itself: torque from one RNEA pass on it, frame points from Pinocchio's kinematics on it,
        # routes independent of the rows' projections
        motion = Motion.along(samples, at.z, at.dz, at.d2z, self.robot)
        return at, {name: limit.values(motion) for name, limit in self.bounds.items()}

    def _piece_peaks(self, profile) -> tuple[np.ndarray, np.ndarray]:
        """(k, θ): the five points of each short piece of the path (``short_pieces``) and the vertices of the
        parabolas through each three neighbouring ones, for every checked quantity and component (on a cubic
        segment with a piecewise-linear z, acceleration and torque without friction are parabolas there)."""
        if self._piece_samples is None:
            return np.empty(0, dtype=int), np.empty(0)
        k, theta = _in_grid(self._piece_s, self.grid)
        _, values = self._values(profile, k, theta, self._piece_samples)
        ratio = np.concatenate([self.bounds[name].ratio(value, self._piece_s) for name, value in values.items()],
                               axis=1).reshape(-1, 5, sum(v.shape[1] for v in values.values()))
        left, middle, right = ratio[:, :-2], ratio[:, 1:-1], ratio[:, 2:]
        bend, rising = left - 2.0 * middle + right, left - right
        with np.errstate(divide="ignore", invalid="ignore"):
            offset = np.clip(0.5 * rising / bend, -1.0, 1.0)  # in quarters of the piece, from the middle point
        piece, m, column = np.nonzero((bend < 0) & np.isfinite(offset))
        s_from, width = self._piece_s[0::5], self._piece_s[4::5] - self._piece_s[0::5]
        s = np.concatenate([self._piece_s, s_from[piece] + width[piece] * 0.25 * (m + 1 + offset[piece, m, column])])
        return _in_grid(np.unique(s), self.grid)

    def _peaks(self, ratios, repair_above: float):
        """(k, θ) of the local maxima inside intervals whose parabola through three neighbouring check points of
        the interval rises above 1 + ``repair_above`` (less PEAK_SLACK): there the quantity is evaluated again
        at the parabola's vertex, so that a peak between check points is not missed by the interpolation error
        (docs/verification.md). A vertex may lie up to half a spacing either side of
        the middle point, or up to the interval's end from the first and last inner points. Only check points
        within PEAK_REACH of the threshold can be near such a peak. The same holds for the peaks that may rise
        above the largest check point of their limit and joint: they are evaluated too, so that the check's
        maxima agree with a 40× denser check's (benchmarks/check_density.py)."""
        if not ratios:
            return np.empty(0, dtype=int), np.empty(0)
        n_regular, per = self.k.size - self.n_extra, self.points_per_interval + 2
        ratio = np.concatenate([r[:n_regular] for r in ratios.values()], axis=1)
        ratio = ratio.reshape(-1, per, ratio.shape[1])  # (interval, point in it, limit and joint)
        highest = np.maximum(np.maximum(ratio[:, :-2], ratio[:, 1:-1]), ratio[:, 2:])
        # peaks that may pass the repair threshold, and those that may rise above their limit's largest check
        # point (so that the check's maxima are exact to the parabola's error, not the spacing's)
        largest = ratio.max(axis=(0, 1))
        near = np.minimum(1.0 + repair_above - PEAK_REACH, largest - PEAK_RISE)
        above = np.minimum(1.0 + repair_above - PEAK_SLACK, largest)
        interval, m, column = np.nonzero(highest > near)  # m + 1: the middle point
        left, middle, right = (ratio[interval, m + shift, column] for shift in range(3))
        bend, rising = left - 2.0 * middle + right, left - right
        with np.errstate(divide="ignore", invalid="ignore"):
            offset = 0.5 * rising / bend  # the vertex, in check spacings from the middle point
            top = middle - 0.125 * rising**2 / bend
        lowest = np.where(m == 0, -1.0, -0.5)
        farthest = np.where(m == per - 3, 1.0, 0.5)
        # strictly inside: a vertex on a node is the node's own check point (on both sides of it)
        peak = (bend < 0) & (offset > lowest) & (offset < farthest) & (top > above[column])
        if not peak.any():
            return np.empty(0, dtype=int), np.empty(0)
        key = np.unique(interval[peak] + (m[peak] + 1 + offset[peak]) / (per - 1))  # k + θ names the point
        k = np.floor(key).astype(int)
        return k, key - k


def _placed(profile, k, theta, at_s, worst: dict) -> dict:
    """``worst`` {name: (index, ratio, value)} with the s and t [s] (lists) of each index's point added; an entry
    that has them already stays."""
    missing = [entry[0] for entry in worst.values() if len(entry) == 3]
    if not missing:
        return worst
    # the time law is the costly part of the profile: evaluate it only where the report needs it
    index = np.concatenate(missing)
    where, inverse = np.unique(index, return_inverse=True)
    times = profile.at_points(k[where], theta[where]).t[inverse].tolist() if where.size else []
    positions = at_s[index].tolist()
    out, first = {}, 0
    for name, entry in worst.items():
        if len(entry) == 3:
            last = first + entry[0].size
            entry = (*entry, positions[first:last], times[first:last])
            first = last
        out[name] = entry
    return out


def steep_points(profile) -> tuple[np.ndarray, np.ndarray]:
    """(k, θ): STEEP_POINTS evenly spaced points inside each interval across whose ends z changes by a factor of
    1/STEEP_SHARE or more (a B-spline z next to a rest end, on its stretched parameter, bent its acceleration
    between the check points too: 100.10 % at N = 144)."""
    z = profile.z
    steep = np.flatnonzero(np.minimum(z[:-1], z[1:]) < STEEP_SHARE * np.maximum(z[:-1], z[1:]))
    theta = np.arange(1, STEEP_POINTS + 1) / (STEEP_POINTS + 1)
    return np.repeat(steep, theta.size), np.tile(theta, steep.size)


def near_rest_points(path: JointPath, grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(k, θ): STEEP_POINTS evenly spaced points inside each interval that meets the inner quarter of a rest
    point's stretch, on a path planned on a stretched parameter (pathpacer.rest_points): the path's derivatives
    bend sharply there (a B-spline plan's acceleration passed its limit between the check points of its last
    interval, 5 % of the stretch from the rest point: 100.13 % at N = 59)."""
    stretch = getattr(path, "stretch", None)
    if stretch is None or not len(stretch.rest_points):
        return np.empty(0, dtype=int), np.empty(0)
    low, high = stretch.sigma - REST_QUARTER * stretch.delta, stretch.sigma + REST_QUARTER * stretch.delta
    meets = (grid[1:, None] > low[None, :]) & (grid[:-1, None] < high[None, :])
    intervals = np.flatnonzero(meets.any(axis=1))
    theta = np.arange(1, STEEP_POINTS + 1) / (STEEP_POINTS + 1)
    # and the stretch itself at δ/STEEP_POINTS apart, however narrow against the grid (δ shrinks where stops are
    # close: at δ = 0.0018 a start's stretch held 4 of these points, q̈ at 100.17 % between them, the check passed),
    # and beside each rest point (1e-9 of the path away): q′ = 0 there, so sign q′ leaves Coulomb friction out of
    # the torque at the point itself, which the motion just after (before) it has (a free start: 101 % there)
    notch = (stretch.sigma[:, None] + stretch.delta * np.linspace(-1.0, 1.0, 2 * STEEP_POINTS + 1)).ravel()
    graded = (stretch.sigma[:, None] + stretch.delta * np.concatenate([-REST_GRADES, REST_GRADES])).ravel()
    notch = np.concatenate([notch, graded, stretch.sigma - 1e-9, stretch.sigma + 1e-9])
    notch = notch[(notch > grid[0]) & (notch < grid[-1])]
    k = np.clip(np.searchsorted(grid, notch, side="right") - 1, 0, grid.size - 2)
    return (np.concatenate([np.repeat(intervals, theta.size), k]),
            np.concatenate([np.tile(theta, intervals.size), (notch - grid[k]) / np.diff(grid)[k]]))


def _joined_points(*points) -> tuple[np.ndarray, np.ndarray]:
    """The point sets (k, θ) as one, each point once (a point at θ = 1 of interval k stays there)."""
    k = np.concatenate([k for k, _ in points]).astype(int)
    theta = np.concatenate([theta for _, theta in points]).astype(float)
    if k.size == 0:
        return k, theta
    pairs = np.unique(np.stack([k.astype(float), theta], axis=1), axis=0)
    return pairs[:, 0].astype(int), pairs[:, 1]


def check_density(grid: np.ndarray, kind: str = "linear") -> int:
    """The default number of check points inside each interval of ``grid`` for profiles of ``kind``: as many as
    keep them CHECK_DENSITY's spacing apart in the widest interval, and at least its fewest."""
    fewest, spacing = CHECK_DENSITY[kind]
    widest = float(np.max(np.diff(grid))) / float(grid[-1] - grid[0])
    return max(fewest, int(np.ceil(widest / spacing - 1e-9)) - 1)


def check_points(path: JointPath, grid: np.ndarray, points_per_interval: int, robot: Robot | None = None):
    """(k, θ) of the dense check: both ends and ``points_per_interval`` points inside each interval, then the
    ``extra_points``."""
    n = grid.size - 1
    u = np.linspace(0.0, 1.0, points_per_interval + 2)
    k_extra, theta_extra = extra_points(path, grid, robot)
    return np.concatenate([np.repeat(np.arange(n), u.size), k_extra]), np.concatenate([np.tile(u, n), theta_extra])


def extra_points(path: JointPath, grid: np.ndarray, robot: Robot | None = None):
    """(k, θ) on both sides of every corner of the path (``path_corners``), and with a robot, both sides of each
    reversal of a joint with Coulomb friction (``friction_reversals``)."""
    k_corner, theta_corner = path_corners(path, grid)
    k_turn, theta_turn = friction_reversals(path, grid, robot)
    if not k_turn.size:
        return k_corner, theta_corner
    return np.concatenate([k_corner, k_turn]), np.concatenate([theta_corner, theta_turn])


def short_pieces(path: JointPath, grid: np.ndarray, points_per_interval: int) -> np.ndarray:
    """(P, 2): the pieces [s_from, s_to] between a corner of the path and the next corner or grid node that are
    narrower than the check's spacing in their interval: no regular check point falls inside them, and a
    quantity that peaks there would be seen at the piece's ends only (a clamped cubic whose first segment is
    1.6e-5 of the path long: acceleration 180 % inside it at N = 435, with the check passed)."""
    corners = path.corners()
    if corners.size == 0:
        return np.empty((0, 2))
    breaks = np.union1d(grid, corners)
    width = np.diff(breaks)
    k = np.clip(np.searchsorted(grid, breaks[:-1], side="right") - 1, 0, grid.size - 2)
    touches = np.isin(breaks[:-1], corners) | np.isin(breaks[1:], corners)
    short = touches & (width < np.diff(grid)[k] / (points_per_interval + 1))
    return np.stack([breaks[:-1][short], breaks[1:][short]], axis=1)


def _in_grid(s: np.ndarray, grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(k, θ) of the parameters ``s`` on ``grid`` (θ within [0, 1] of interval k)."""
    k = np.clip(np.searchsorted(grid, s, side="right") - 1, 0, grid.size - 2)
    return k, np.clip((s - grid[k]) / np.diff(grid)[k], 0.0, 1.0)


def path_corners(path: JointPath, grid: np.ndarray):
    """(k, θ) on both sides of every breakpoint of the path where q‴ may jump (a cubic spline's knots): there
    acceleration, torque and jerk have corners between which no parabola fits, and a segment shorter than the
    check's spacing would be stepped over."""
    return _both_sides(path.corners(), path, grid)


def friction_reversals(path: JointPath, grid: np.ndarray, robot: Robot | None):
    """(k, θ) on both sides (1e-9 of the path length apart) of every point where a joint with Coulomb friction
    reverses: its torque jumps there by twice the friction. Empty without a robot or friction."""
    if robot is None or not np.any(robot.coulomb_friction):
        return np.empty(0, dtype=int), np.empty(0)
    s = np.concatenate([path.direction_changes(j) for j in np.flatnonzero(robot.coulomb_friction)])
    return _both_sides(s, path, grid)


def _both_sides(s, path: JointPath, grid: np.ndarray):
    """(k, θ) of the points 1e-9 of the path length before and after each of ``s``."""
    if s.size == 0:
        return np.empty(0, dtype=int), np.empty(0)
    gap = 1e-9 * path.length
    s = np.clip(np.concatenate([s - gap, s + gap]), grid[0], grid[-1])
    k = np.clip(np.searchsorted(grid, s, side="right") - 1, 0, grid.size - 2)
    return k, (s - grid[k]) / np.diff(grid)[k]
