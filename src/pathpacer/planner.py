"""plan(): build the problem, solve it, check the result densely, repair or refuse."""

from __future__ import annotations

import time
from dataclasses import dataclass, field, fields, replace
from typing import Callable

import numpy as np

from . import compiled_linear
from .diagnose import check_boundary_speeds, explain_infeasibility, explain_stall, feasible_point
from .errors import Infeasible, InvalidInput, PathpacerError, SolverFailed, TimeBudgetExceeded, VerificationFailed
from .families import BSplineFamily, PiecewiseLinearFamily, default_control_points
from .formulations.points import EvaluationPoints
from .formulations.rows import PointMaps, velocity_caps
from .kinds import JOINT_KINDS, AtPoints, Motion
from .limits import JointBounds, Limits, joint_label, units
from .path import JointPath, take_rows
from .positions import POSITION_LIMITS, PositionReport, check_positions, continuous_turns
from .positions import enforce as enforce_positions
from .profiles import BSplineProfile, PiecewiseLinearProfile
from .rest_points import RestPlan, resolve
from .robot import Robot
from .scaling import TimeUnit, time_unit
from .solvers import for_method
from .solvers.status import Status
from .trajectory import SampledTrajectory, Trajectory
from .verify import DEFAULT_POINTS_PER_INTERVAL, DEFAULT_TOLERANCE, DenseCheck, VerificationReport, friction_reversals, \
    path_corners

METHODS = ("linear", "socp", "bspline")
ROW_RULES = ("safe", "midpoint")
ON_VIOLATION = ("repair", "raise")
# a repair adds rows wherever the check finds a limit above this fraction of the tolerance, not only where it
# fails: the neighbours of a failing point come close to failing too, and one round then mostly suffices
REPAIR_AIM = 0.5
MIN_TOLERANCE = 1e-6  # below the solvers' own accuracy no plan could pass
MAX_GRID = 20000      # intervals; a linear plan on 4000 takes over a second, and it grows faster than N
MAX_REFINEMENTS = 4   # grids refined where a profile stalls (or a piecewise-linear one crawls), before giving up
CRAWL_SHARE = 1e-6    # an interval crawls if z stays below this share of the profile's largest z at both its ends
Z_CEILING = 1e8       # the largest z at a node, in the time unit (z of order one): a path speed 1e4 times the usual
COARSE_SHARE = 0.05   # an infeasible plan on a coarse grid whose limit falls short by at most this is tried finer
FINE_GRID = 400       # … on at least this many intervals
MAX_RESTARTS = 3      # a sequential scheme's steps that may go on from a feasible point after an infeasible one
STALL_FLOOR = 1e-3    # a stall's diagnosis asks what keeps z below this there (in the time unit: z of order one)


@dataclass(frozen=True)
class ScpIterate:
    """One step of the sequential scheme (jerk, viscous friction): objective of its LP/SOCP, the duration [s]
    and, with a jerk limit, the largest |jerk|/limit on the constraint points' dense check (filled by plan)."""

    objective: float
    duration_s: float
    jerk_ratio: float | None = None


@dataclass
class PlanResult:
    """A verified plan. ``grid`` (N+1,), ``z`` (N+1,) [1/s²], ``path_speed`` ṡ (N+1,) [1/s] at the nodes,
    ``path_acceleration`` s̈ (N,) [1/s²] per interval; timings in seconds; ``report`` the dense check."""

    method: str
    row_rule: str
    status: Status
    profile: PiecewiseLinearProfile | BSplineProfile
    report: VerificationReport
    trajectory: Trajectory
    limits: dict  # the imposed limits by name: limit kinds (pathpacer.kinds), JointBounds for the joints' own
    build_time_s: float
    solve_time_s: float
    verify_time_s: float
    total_time_s: float
    solver_iterations: int
    scp_history: tuple[ScpIterate, ...] = ()
    notes: tuple[str, ...] = field(default=())
    positions: PositionReport | None = None   # the joint ranges along the path (with a robot)
    #: q̈ (n,) [rad/s²] asked at the rest points and given end accelerations, by planned parameter (the dense
    #: check's steps: RestPlan.asked)
    steps: dict = field(default_factory=dict, repr=False)

    @property
    def duration_s(self) -> float:
        """The motion's duration [s], dwells at stops included."""
        return self.trajectory.duration_s

    @property
    def path(self) -> JointPath:
        """The path as planned: ``profile`` is a profile along its parameter (a stretched σ where the B-spline
        method comes to rest, pathpacer.rest_points; the user's s otherwise)."""
        return self.trajectory.path

    @property
    def grid(self) -> np.ndarray:
        return self._at_nodes()[0]

    @property
    def z(self) -> np.ndarray:
        return self._at_nodes()[1] ** 2

    @property
    def path_speed(self) -> np.ndarray:
        return self._at_nodes()[1]

    @property
    def path_acceleration(self) -> np.ndarray:
        if self.profile.kind != "bspline":  # per interval, constant there (these methods plan on s itself)
            return self.profile.path_acceleration
        return self._at_nodes()[2]

    def _at_nodes(self):
        """s, ṡ [1/s], s̈ [1/s²] at the grid nodes, in the user's path parameter."""
        profile = self.profile
        acceleration = profile.path_acceleration if profile.kind == "bspline" else np.zeros(profile.grid.size)
        return self.trajectory.path_motion(profile.grid, profile.speed, acceleration)

    def sample(self, dt_s: float) -> SampledTrajectory:
        """The motion every ``dt_s`` seconds, ending exactly at ``duration_s``."""
        return self.trajectory.sample(dt_s)

    def verify(self, tolerance: float | None = None, points_per_interval: int | None = DEFAULT_POINTS_PER_INTERVAL,
               repair_above: float | None = None) -> VerificationReport:
        """The dense check run again on what was planned: this plan's path and profile (along its own parameter),
        limits, robot and steps at rest points, with ``tolerance`` (default: the plan's) and
        ``points_per_interval`` check points inside each interval (a denser check than the plan's, e.g. 100).
        Its positions are the user's s and its times the motion's (dwells included), as in ``report``."""
        tolerance = self.report.tolerance if tolerance is None else tolerance
        report = DenseCheck(self.path, self.profile.grid, self.limits, self.trajectory.robot, points_per_interval,
                            self.profile.kind, self.steps)(self.profile, tolerance, repair_above)
        return report.on_path_parameter(self.trajectory.path_parameter, self.trajectory.real_time)

    def summary(self) -> str:
        robot = self.trajectory.robot
        joints = robot.describe() + "\n" if robot is not None and (robot.locked or robot.mimic) else ""
        return joints + (f"{self.method} ({self.row_rule} rows), N = {self.grid.size - 1}: duration {self.duration_s:.6f} s, "
                f"plan {1e3 * self.total_time_s:.2f} ms (build {1e3 * self.build_time_s:.2f}, solve "
                f"{1e3 * self.solve_time_s:.2f}, verify {1e3 * self.verify_time_s:.2f})\n" + self.report.summary()
                + ("" if self.positions is None else "\n" + self.positions.summary())
                + "".join(f"\nnote: {note}" for note in self.notes))


def plan(path: JointPath, limits: Limits | None = None, robot: Robot | None = None, method: str = "linear",
         grid=100, *, start_speed: float = 0.0, end_speed: float = 0.0, row_rule: str = "safe",
         tolerance: float = DEFAULT_TOLERANCE, points_per_interval: int | None = DEFAULT_POINTS_PER_INTERVAL,
         on_violation: str = "repair", max_repairs: int = 6, max_scp_iterations: int = 30,
         scp_tolerance: float = 1e-7, control_points: int | None = None, degree: int = 3,
         solver: str | None = None, position_limits: str = "raise",
         progress: Callable[[str], None] | None = None, start_acceleration=None, end_acceleration=None,
         stops=(), dwell_s=0.0, time_limit_s: float | None = None) -> PlanResult:
    """Time-optimal motion along ``path`` within ``limits``.

    path: a JointPath. limits: Limits; with a robot, any limit left unset comes from ``robot.limits()``.
    method: "linear" (the paper's max-speed LP), "socp" (min-time baseline, Clarabel), or "bspline"
    (max-speed LP over a B-spline z, HiGHS: smooth, the method for jerk limits).
    solver: the backend by name (``pathpacer.solvers.BACKENDS``); default per method: "reachability" for
    "linear" (compiled, O(N)), "highs" for "bspline", "clarabel" for "socp". ``solver="highs"`` solves the
    linear method's LP exactly (the paper's optimum; docs/methods.md says where the two differ).
    grid: number of intervals N, or the grid points themselves (increasing, from path start to end).
    start_speed, end_speed: path speed ṡ [1/s] at the ends (0 = rest).
    start_acceleration, end_acceleration: path acceleration s̈ [1/s²] at the ends, or "free"; by default zero
    at a rest end when a jerk limit is imposed (the motion starts and stops with q̈ = 0 and its jerk within the
    limit), free otherwise (from rest, a step of acceleration: an unbounded jerk at that instant). A number
    needs method "bspline"; at a rest end it is ≥ 0 at the start and ≤ 0 at the end.
    stops: path parameters s inside the path where the motion comes to rest, with the rule of the ends (zero
    acceleration under a jerk limit unless an end is "free"); ``dwell_s`` [s], one for all or one per stop,
    is how long it stays there (in the samples and exports). ``JointPath.waypoint_s`` has the s of the
    waypoints of ``JointPath.from_waypoints``.
    row_rule: "safe" (rows at both ends of each interval and inside it, at most 1/300 of the path apart, and
    on both sides of every Coulomb-friction reversal; row generation holds only those that bind) or "midpoint" (the
    paper's: one row per interval).
    tolerance: largest allowed relative excess of any limit on the dense check (1e-3 = 0.1 %).
    points_per_interval: the dense check's points inside each interval (default by the profile's kind,
    pathpacer.verify.check_density: for linear 3 at N = 100, 1 from N = 400 on; 5 for bspline), besides both ends, the path's
    corners and the peaks between the points.
    on_violation: "repair" (add rows at the points where the dense check fails and solve again, up to
    ``max_repairs`` times) or "raise" (VerificationFailed at the first failing check, carrying the
    unverified result).
    control_points, degree: the B-spline z of method "bspline" (default: 0.6 N + 1 control points, the
    paper's 61 for N = 100; degree 3). Its rows sit at the grid points and at least 3 points inside every
    interval (at most 1/500 of the path apart, finer next to the path ends), whatever
    ``row_rule``; its knots on grid nodes.
    max_scp_iterations, scp_tolerance: the sequential scheme for jerk and viscous friction stops when the
    duration changes by less than ``scp_tolerance`` (relative) or after ``max_scp_iterations`` steps.
    position_limits: with a robot, the path's positions are checked against its joint ranges before planning
    (exactly: at the path's ends and wherever a joint reverses); "raise" (InvalidInput naming joint, s and
    excess) or "warn" (a note). Waypoints that look like degrees are refused either way.
    progress: called with a short text at every step (each solve of the sequential scheme, each dense check
    and repair round), for a caller that shows a long plan's progress.
    time_limit_s: a wall-clock budget [s] for the whole plan (None: none). Before each step (a solve, a dense
    check) the plan stops with TimeBudgetExceeded (a SolverFailed) once the budget is spent, so it is exceeded
    by one step at most; a plan refined where its profile crawled keeps the verified plan it had. Without it,
    max_repairs and max_scp_iterations bound the number of solves.
    """
    started = time.perf_counter()
    grid_s, bounds, notes = _validated(path, limits, robot, method, grid, start_speed, end_speed, row_rule,
                                       tolerance, points_per_interval, on_violation, max_repairs,
                                       max_scp_iterations)
    if time_limit_s is not None and not (_is_number(time_limit_s) and 0 < time_limit_s < np.inf):
        raise InvalidInput(f"plan: time_limit_s is a wall-clock budget in seconds and must be a number > 0 (or None "
                           f"for none), got {time_limit_s!r}.")
    if position_limits not in POSITION_LIMITS:
        raise InvalidInput(f"plan: position_limits must be one of {', '.join(map(repr, POSITION_LIMITS))}, got "
                           f"{position_limits!r}.")
    positions = None
    if robot is not None:
        positions = check_positions(path, robot.position_lower, robot.position_upper, robot.joint_names,
                                    robot.joint_kinds)
        notes.extend(enforce_positions(positions, position_limits))
        notes.extend(continuous_turns(path, robot.joint_kinds, robot.joint_names))
    points_per_interval = None if points_per_interval is None else int(points_per_interval)
    max_repairs = int(max_repairs)
    backend = for_method(method, solver)
    check_boundary_speeds(path, bounds, start_speed, end_speed)
    rest = resolve(path, grid_s, np.ndim(grid) == 0, method == "bspline", bool(_needing_smooth(bounds)), start_speed,
                   end_speed, start_acceleration, end_acceleration, stops, dwell_s)
    settings = _Settings(method, row_rule, backend, control_points, degree, robot, bounds, tolerance,
                         points_per_interval, on_violation, max_repairs, max_scp_iterations, scp_tolerance, progress,
                         started, positions, time_limit_s)
    if compiled_linear.serves(settings, rest):  # the joint limits of a linear plan: rows, solve in one compiled call
        result = compiled_linear.plan(settings, rest, list(notes))
        if result is not None:
            return result
    return _on_finer_grid_if_short(settings, rest, notes)


@dataclass(frozen=True)
class _Settings:
    """What a plan keeps from its arguments, validated, for every grid it plans on."""

    method: str
    row_rule: str
    backend: object
    control_points: int | None
    degree: int
    robot: Robot | None
    bounds: dict
    tolerance: float
    points_per_interval: int | None
    on_violation: str
    max_repairs: int
    max_scp_iterations: int
    scp_tolerance: float
    progress: Callable[[str], None] | None
    started: float
    positions: PositionReport | None
    time_limit_s: float | None = None


class _Stalled(Exception):
    """The profile stops on some intervals (z = 0 at both their ends): it never gets across, so it is no plan.
    ``explain(refinements, remedy)``: the error that names what keeps it from moving there (``remedy()``: what
    to try where nothing does)."""

    def __init__(self, profile, explain: Callable[[int, Callable[[], str]], Exception]):
        super().__init__("stalled")
        self.profile, self.explain = profile, explain


def _on_refined_grids(settings: _Settings, rest: RestPlan, notes: list[str]) -> PlanResult:
    """The plan on ``rest``'s grid or, where its profile stalls (or a piecewise-linear one crawls) there, on grids
    refined where it does (up to MAX_REFINEMENTS times).

    On a coarse grid the max-∫z LP can trade the z of one node for its neighbour's, through rows whose
    coefficients on both share a sign (an acceleration row where |q''| Δ outweighs |q'|/2); its optimum then
    has z = 0 at a node next to a rest end (a stall: no motion) or z ≈ 1e-11 there (a motion of days), although
    a profile that keeps moving keeps every row: the SOCP finds one. Halving the intervals there makes those
    rows monotone (measured on a Z1 path that stalled at N = 20 and 21 and crawled for 1.6e5 s at N = 40: one
    refinement each, 14–16 s). A B-spline profile planned to rest stalls likewise on a coarse grid, inside a
    rest point's stretch: φ′ is small there and the rows let w rise far towards the rest point, and the max-∫w
    objective buys that with a zero of w beside it; its knots sit on grid nodes, so a refined grid gives it finer
    knots there too (Racer3 sweep seed 994330 at N = 20: one refinement, to 24 intervals)."""
    best, refined = None, []
    for attempt in range(MAX_REFINEMENTS + 1):
        try:
            result = _plan_on(settings, rest, list(notes))
        except _Stalled as stall:
            where, last = stall.profile.stalled_grid_intervals, stall
        except PathpacerError:
            if best is None:
                raise
            break  # a crawling plan stands; its refinement was only a try at a faster one
        else:
            if best is None or result.duration_s < best.duration_s:
                best = result
            where = _crawling(result.profile)
        if not where.size or attempt == MAX_REFINEMENTS:
            break
        stretch = rest.path_parameter(rest.grid[[where[0], where[0] + 1]])
        refined.append(f"[{stretch[0]:.4f}, {stretch[1]:.4f}]")
        rest = _refined(rest, where)
        if settings.progress is not None:
            settings.progress(f"refining the grid on s in {refined[-1]} ({rest.grid.size - 1} intervals)")
    if best is None:
        raise last.explain(len(refined), lambda: _stall_remedy(settings, rest))
    if refined:
        where = ", ".join(dict.fromkeys(refined))
        best.notes = best.notes + (f"the grid was refined on s in {where}, to {best.grid.size - 1} intervals: on "
                                   f"the coarser grid the max-∫z profile stopped or crawled there (z near zero at "
                                   f"both ends of an interval).",)
    return best


def _on_finer_grid_if_short(settings: _Settings, rest: RestPlan, notes: list[str]) -> PlanResult:
    """The plan on ``rest``'s grid; if no profile there keeps the limits but one limit falls short by little
    (COARSE_SHARE at most) and the grid is coarse, the plan on a finer one (each interval cut into as many as
    make FINE_GRID or more), whose profiles can follow the path where the coarse ones cannot (measured: a Z1
    path short by 0.38 % of a torque limit with a B-spline z at N = 26, which plans at N = 104 and 400).
    If that is infeasible too, its error (and its raise) is the one raised."""
    try:
        return _on_refined_grids(settings, rest, notes)
    except Infeasible as err:
        intervals = rest.grid.size - 1
        share = _shortfall(err, settings.bounds)
        if share is None or share > COARSE_SHARE or intervals >= FINE_GRID:
            raise
        parts = int(np.ceil(FINE_GRID / intervals))
        if settings.progress is not None:
            settings.progress(f"no profile on {intervals} intervals, short by {100 * share:.3g} %: trying "
                              f"{intervals * parts}")
        finer = _subdivided(rest, parts)
        short = (f"no profile on the grid of {intervals} intervals keeps the limits (the {err.limit} limit of "
                 f"joint {err.joint} would have to rise by {100 * share:.3g} %)")
        try:
            result = _on_refined_grids(settings, finer, notes)
        except Infeasible as again:
            raise Infeasible(f"{again} (on a grid of {finer.grid.size - 1} intervals: {short})", limit=again.limit,
                             joint=again.joint, frame=again.frame, s_interval=again.s_interval,
                             s_worst=again.s_worst, pose=again.pose, excess=again.excess) from None
        result.notes = result.notes + (f"{short}; one on {result.grid.size - 1} intervals does: planned there.",)
        return result


def _shortfall(err: Infeasible, bounds: dict) -> float | None:
    """The raise an Infeasible names as a share of its joint limit, None where it names none."""
    limit = bounds.get(err.limit)
    if err.joint is None or err.excess is None or not hasattr(limit, "upper"):
        return None
    size = max(abs(float(limit.upper[err.joint - 1])), abs(float(limit.lower[err.joint - 1])))
    return err.excess / size if np.isfinite(size) and size > 0 else None


def _subdivided(rest: RestPlan, parts: int) -> RestPlan:
    """``rest`` on its grid with every interval cut into ``parts`` equal ones."""
    grid = rest.grid
    finer = np.append((grid[:-1, None] + np.diff(grid)[:, None] * np.arange(parts) / parts).ravel(), grid[-1])
    return replace(rest, grid=finer, stop_nodes=np.searchsorted(finer, grid[rest.stop_nodes]))


def _crawling(profile) -> np.ndarray:
    """The intervals of a piecewise-linear profile whose z stays below CRAWL_SHARE of its largest at both ends."""
    if profile.kind == "bspline":
        return np.empty(0, dtype=int)
    z = profile.z
    return np.flatnonzero(np.maximum(z[:-1], z[1:]) <= CRAWL_SHARE * z.max())


def _refined(rest: RestPlan, intervals: np.ndarray) -> RestPlan:
    """``rest`` on its grid with the intervals ``intervals`` and their neighbours halved."""
    grid = rest.grid
    k = np.unique(np.clip(np.concatenate([intervals - 1, intervals, intervals + 1]), 0, grid.size - 2))
    finer = np.union1d(grid, 0.5 * (grid[k] + grid[k + 1]))
    return replace(rest, grid=finer, stop_nodes=np.searchsorted(finer, grid[rest.stop_nodes]))


def _plan_on(settings: _Settings, rest: RestPlan, notes: list[str]) -> PlanResult:
    """Solve, check and repair on ``rest``'s path and grid."""
    method, row_rule, robot, bounds = settings.method, settings.row_rule, settings.robot, settings.bounds
    tolerance, max_repairs = settings.tolerance, settings.max_repairs
    path, grid_s = rest.path, rest.grid  # from here on the path as planned, on its own parameter
    family = _family(method, grid_s, settings.control_points, settings.degree, settings.backend, rest)
    points = family.initial_points(row_rule)
    if method == "bspline" or row_rule == "safe":  # the paper's midpoint rule is kept as it is
        points = _with_one_sided_points(points, path, grid_s, robot, bounds)
    x, history, dense_check, outcome = None, [], None, []
    # the solvers see the problem in a time unit of its own (z of order one), the check in SI
    unit = time_unit(path.evaluate(grid_s), bounds)
    evaluations = _Evaluations(path, robot, robot is not None and any(limit.needs_robot for limit in bounds.values()),
                               bounds, unit)
    state = _Problem(settings.progress, settings.started, settings.time_limit_s)
    repairs: list[str] = []
    build_s = solve_s = verify_s = 0.0
    iterations = 0
    for round_index in range(max_repairs + 1):
        # a repair round linearises around the last round's profile, if that came from the sequential scheme
        reference = x if history else None
        baseline = history[-1].duration_s if history else None
        profile, x, outcome, history, build_round = _solve(path, unit.bounds(bounds), unit, family, points,
                                                           evaluations, state, rest, settings.max_scp_iterations,
                                                           settings.scp_tolerance, reference, baseline,
                                                           coarse_start=round_index == 0)
        build_s += build_round
        solve_s += sum(o.solve_time_s for o in outcome)
        iterations += sum(o.iterations for o in outcome)
        t1 = time.perf_counter()
        if dense_check is None:
            dense_check = DenseCheck(path, grid_s, bounds, robot, settings.points_per_interval, profile.kind,
                                     rest.asked)
        state.say(f"checking {dense_check.n_points} points" + (f" (repair round {round_index})" if round_index else ""))
        report = dense_check(profile, tolerance, REPAIR_AIM * tolerance)
        verify_s += time.perf_counter() - t1
        if outcome[-1].status == Status.INACCURATE and not any("inaccurate" in n for n in notes):
            notes.append(f"{outcome[-1].backend} solved to reduced accuracy ({outcome[-1].message}): the plan "
                         f"passed the dense check, but may be slower than the optimum.")
        trajectory = Trajectory(path, profile, robot, _dwells(rest, profile))
        result = PlanResult(method, family.rows_label(row_rule), outcome[-1].status, profile,
                            report.with_repairs(repairs).on_path_parameter(rest.path_parameter, trajectory.real_time),
                            trajectory, bounds, build_s, solve_s, verify_s, time.perf_counter() - settings.started,
                            iterations, tuple(history), tuple(notes), settings.positions, dict(rest.asked))
        if report.passed:
            return result
        worst = result.report.worst.describe()
        if settings.on_violation == "raise":
            raise VerificationFailed(f"the dense check failed: {worst} exceeds the tolerance of "
                                     f"{100 * tolerance:g} %.", report=result.report, result=result)
        if round_index == max_repairs:
            break
        # every limit is linear in the profile's variables at any point: impose it where it failed
        k, theta = report.violating_points
        points = points.plus(EvaluationPoints(k, theta, np.ones(k.size, dtype=bool)))
        repairs.append(f"round {round_index + 1}: {worst}; added rows at the {k.size} points above "
                       f"{100 * (1 + REPAIR_AIM * tolerance):.6g} % (s = {_where(grid_s, k, theta, rest)})")
    raise VerificationFailed(f"the dense check still fails after {max_repairs} repairs: {worst}; try a finer grid.",
                             report=result.report, result=result)


def _is_number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)


def _validated(path, limits, robot, method, grid, start_speed, end_speed, row_rule, tolerance,
               points_per_interval, on_violation, max_repairs, max_scp_iterations):
    if not isinstance(path, JointPath):
        raise InvalidInput(f"plan: path must be a JointPath (JointPath.from_waypoints(Q) or JointPath(spline)), "
                           f"got {type(path).__name__}.")
    for name, value, allowed in (("method", method, METHODS), ("row_rule", row_rule, ROW_RULES),
                                 ("on_violation", on_violation, ON_VIOLATION)):
        if value not in allowed:
            raise InvalidInput(f"plan: {name} must be one of {', '.join(map(repr, allowed))}, got {value!r}.")
    _check_types(limits, robot)
    if robot is not None and robot.n_joints != path.n_joints:
        raise InvalidInput(f"plan: the robot {robot.name!r} has {robot.n_joints} joints but the path has "
                           f"{path.n_joints}; give one path column per robot joint.")
    notes = []
    if limits is None and robot is None:
        raise InvalidInput("plan: give limits (pathpacer.Limits) or a robot whose own limits apply.")
    if method == "bspline" and row_rule == "midpoint":
        raise InvalidInput("plan: row_rule 'midpoint' belongs to the piecewise-linear methods; the B-spline "
                           "method imposes its rows at the grid points (leave row_rule at 'safe').")
    user = limits if limits is not None else Limits()
    smooth = method == "bspline"
    if robot is not None:
        own = robot.limits()
        if not smooth:      # a robot's jerk default is for smooth profiles; the user did not ask about it
            own = own.replace(jerk=None, min_jerk=None)
        effective = user.merged_over(own)
    else:
        effective = user
    kinds = robot.joint_kinds if robot is not None else None
    names = robot.joint_names if robot is not None else path.joint_names
    bounds = effective.bounds(path.n_joints, kinds, names, robot)
    for limit in bounds.values():
        if limit.needs_smooth_profile and not smooth:
            raise InvalidInput(f"plan: {limit.quantity} limits need a smooth speed profile; method {method!r} uses a "
                               f"piecewise-linear z, whose {limit.quantity} is not bounded between grid points. Use "
                               f"method='bspline' (CLI: --method bspline).")
        if limit.needs_robot and robot is None:
            raise InvalidInput(f"plan: {limit.quantity} limits need a robot model; pass robot=Robot.from_urdf(...) "
                               f"or pathpacer.robots.racer3().")
    if not bounds:
        raise InvalidInput("plan: no limit is imposed, so the time-optimal motion is infinitely fast; give at "
                           "least a velocity or acceleration limit.")
    if robot is not None:
        notes.extend(robot.notes)
        notes.extend(unset_limit_notes(path, bounds, smooth, names, kinds))
    for name, value in (("start_speed", start_speed), ("end_speed", end_speed)):
        if not (_is_number(value) and np.isfinite(value) and value >= 0):
            raise InvalidInput(f"plan: {name} is the path speed ṡ [1/s] at that end and must be a number ≥ 0, "
                               f"got {value!r}.")
    if not (_is_number(tolerance) and MIN_TOLERANCE <= tolerance < 1):
        raise InvalidInput(f"plan: tolerance is a fraction (1e-3 = 0.1 %) from {MIN_TOLERANCE:g} (the solvers' "
                           f"own accuracy) to below 1, got {tolerance!r}.")
    for name, value, least in (("points_per_interval", points_per_interval, 1), ("max_repairs", max_repairs, 0),
                               ("max_scp_iterations", max_scp_iterations, 1)):
        if name == "points_per_interval" and value is None:
            continue  # the check's own density (verify.check_density)
        if not (_is_number(value) and float(value).is_integer() and value >= least):
            raise InvalidInput(f"plan: {name} must be a whole number ≥ {least}, got {value!r}.")
    return _grid(path, grid), bounds, notes


def _check_grid_size(intervals: int):
    if intervals > MAX_GRID:
        raise InvalidInput(f"plan: a grid of {intervals} intervals is more than {MAX_GRID}: the problem would take "
                           f"minutes to build and solve; the dense check verifies every limit between grid points "
                           f"anyway, so 100 to 1000 intervals suffice (give grid=1000 at most for B-splines).")


def _check_types(limits, robot):
    if isinstance(limits, Robot):
        raise InvalidInput("plan: limits got a Robot; pass it as robot= (pathpacer.plan(path, robot=robot)), and "
                           "limits (pathpacer.Limits(...)) only for limits other than the robot's own.")
    if limits is not None and not isinstance(limits, Limits):
        raise InvalidInput(f"plan: limits must be pathpacer.Limits (e.g. Limits(acceleration=15.0)), got "
                           f"{type(limits).__name__}.")
    if isinstance(robot, str):
        raise InvalidInput(f"plan: robot must be a pathpacer.Robot, got the string {robot!r}; use "
                           f"pathpacer.robots.{robot}() for a built-in robot or pathpacer.Robot.from_urdf(file)."
                           if robot in ("racer3", "planar2") else
                           f"plan: robot must be a pathpacer.Robot, got the string {robot!r}; load it with "
                           f"pathpacer.Robot.from_urdf({robot!r}) (or pathpacer.robots.racer3()).")
    if robot is not None and not isinstance(robot, Robot):
        raise InvalidInput(f"plan: robot must be a pathpacer.Robot (Robot.from_urdf(file) or "
                           f"pathpacer.robots.racer3()), got {type(robot).__name__}.")


def unset_limit_notes(path: JointPath, bounds: dict[str, JointBounds], smooth: bool, names, kinds) -> list[str]:
    """Notes naming each joint whose limit is unset (and asking for it where the joint moves), and each joint
    limit missing altogether whose kind says what that means (``missing``: acceleration)."""
    moving = None  # which joints move along the path: asked only where a limit is unset
    notes = []
    for quantity, kind in JOINT_KINDS.items():
        if kind.needs_smooth_profile and not smooth:
            continue
        limit = bounds.get(quantity)
        if limit is None:
            if kind.missing:
                notes.append(f"no {quantity} limit on any joint: {kind.missing}; give {quantity} limits "
                             f"(Limits({quantity}=...), {kind.spelling.flag}, or max_{quantity} in a joint_limits.yaml).")
            continue
        unset = limit.unset
        if not unset.size:
            continue
        labels = ", ".join(joint_label(j, names) for j in unset)
        if moving is None:
            moving = np.abs(path.evaluate(np.linspace(path.s_start, path.s_end, 201)).dq).max(axis=0) > 0
        moved = [joint_label(j, names) for j in unset if moving[j]]
        symbol = units(quantity, [kinds[j] for j in unset] if kinds else None)
        if moved:
            ask = f"; {', '.join(moved)} {'moves' if len(moved) == 1 else 'move'} along the path: give the limit [{symbol}]"
        elif limit.needs_robot:   # a torque
            ask = f"; give it [{symbol}] (a joint carries its load even where it does not move)"
        else:
            ask = " (not moving along this path)"
        notes.append(f"no {quantity} limit for {labels}: unset there, every other joint's {quantity} limit is "
                     f"imposed{ask}.")
    return notes


def _grid(path: JointPath, grid) -> np.ndarray:
    if np.ndim(grid) == 0:
        if not _is_number(grid) or not float(grid).is_integer() or int(grid) < 2:
            raise InvalidInput(f"plan: grid must be a number of intervals ≥ 2 or an array of grid points, "
                               f"got {grid!r}.")
        _check_grid_size(int(grid))
        return np.linspace(path.s_start, path.s_end, int(grid) + 1)
    points = np.asarray(grid, dtype=float)
    if points.ndim == 1:
        _check_grid_size(points.size - 1)
    if points.ndim != 1 or points.size < 3 or np.any(np.diff(points) <= 0) or not np.all(np.isfinite(points)):
        raise InvalidInput("plan: grid points must be a 1-D strictly increasing array of at least 3 finite values.")
    span = max(path.length, 1.0)
    if abs(points[0] - path.s_start) > 1e-12 * span or abs(points[-1] - path.s_end) > 1e-12 * span:
        raise InvalidInput(f"plan: grid points must run from the path start {path.s_start:g} to its end "
                           f"{path.s_end:g}, got {points[0]:g} … {points[-1]:g}.")
    points[0], points[-1] = path.s_start, path.s_end
    return points


class _Evaluations:
    """The path, its projected dynamics if torque is limited and the paths of the frame points with limits, at
    every s asked for so far: a repair round evaluates only the points it adds."""

    def __init__(self, path: JointPath, robot: Robot | None, with_dynamics: bool, bounds: dict,
                 unit: TimeUnit = TimeUnit()):
        self.path, self.robot, self.unit = path, robot if with_dynamics else None, unit
        self.kinematics = list(dict.fromkeys(k.kinematics for k in bounds.values() if hasattr(k, "kinematics")))
        self.s = np.empty(0)
        self.samples = self.dynamics = None
        self.frames = [None] * len(self.kinematics)

    def at(self, s: np.ndarray) -> AtPoints:
        """The path (and what the limits need of it) at ``s`` (M,)."""
        new = np.setdiff1d(s, self.s)
        if new.size:
            samples = self.path.evaluate(new)
            dynamics = (self.unit.dynamics(self.robot.project(samples, _travel_direction(self.path, samples)))
                        if self.robot is not None else None)
            order = np.argsort(np.concatenate([self.s, new]), kind="stable")
            self.s = np.concatenate([self.s, new])[order]
            self.samples = _joined(self.samples, samples, order)
            self.dynamics = _joined(self.dynamics, dynamics, order)
            self.frames = [_joined(old, k.along_path(samples), order) for old, k in zip(self.frames, self.kinematics)]
        index = np.searchsorted(self.s, s)
        return AtPoints(take_rows(self.samples, index), None if self.dynamics is None else take_rows(self.dynamics, index),
                        {k: take_rows(f, index) for k, f in zip(self.kinematics, self.frames)})


def _travel_direction(path: JointPath, samples) -> np.ndarray:
    """q' at ``samples``, but at a rest point of a stretched parameter with zero acceleration (φ′ = φ″ = 0, so
    q' = q'' = 0 there) the direction of the user's path: Coulomb friction at rest acts against the motion beside
    it, as in the dense check's points next to it (sweep seed 658: rows without it at a UR5's rest end asked
    1.4 % too little torque of the raise). At a "free" rest point (φ″ ≠ 0) q'' keeps its own direction."""
    resting = (samples.dq == 0.0) & (samples.ddq == 0.0)
    if getattr(path, "stretch", None) is None or not np.any(resting):
        return samples.dq
    return np.where(resting, path.base.evaluate(path.stretch.evaluate(samples.s)[0]).dq, samples.dq)


def _joined(old, new, order):
    """``old`` and ``new`` (dataclasses of arrays) one after the other, rows put in ``order``."""
    if new is None:
        return None
    if old is None:
        return take_rows(new, order)
    joined = type(new)(*(np.concatenate([getattr(old, f.name), getattr(new, f.name)]) for f in fields(new)))
    return take_rows(joined, order)


def _solve(path, bounds, unit, family, points, evaluations, state, rest: RestPlan, max_iter,
           scp_tol, x_reference=None, reference_duration=None, coarse_start=True):
    """One solve: a single LP/SOCP, or the sequential scheme when jerk limits or viscous friction are present.

    ``bounds``, the evaluations' dynamics and the variables x are in the time unit ``unit``; the profile it
    returns is in SI. ``rest``: the plan's rest points (for the errors' path parameters and speeds).

    ``x_reference``: a solution of the same family to linearise around first (a repair round passes the
    previous round's); without it, the scheme starts from a solve that leaves jerk and viscous terms out.
    ``state``: the plan's _Problem (its batches of points and its solver engine, kept across repair rounds).
    ``reference_duration``: the duration [s] of ``x_reference``; a first step that does not move it has
    converged (the rows a repair added did not shift the linearisation point).
    ``coarse_start``: a family that can solve the scheme's start on the grid nodes only (the first round:
    a repair round's new points are not nodes, and its rows are already in the live model).
    """
    t0 = time.perf_counter()
    grid_s = family.grid
    positions = points.positions(grid_s)
    at_points = evaluations.at(positions)  # first: they include the nodes (but for the midpoint rule)
    dynamics = at_points.dynamics
    node_caps = _bounded_where_the_path_stops(velocity_caps(evaluations.at(grid_s), bounds), grid_s, evaluations,
                                              bounds)
    # where the path nearly stops (q' ≈ 0 between near-duplicate waypoints) the velocity caps reach 1e13 in the
    # time unit: no solver keeps its accuracy over such a range (Clarabel returned z = 0 on a third of a path
    # then), and the time the motion spends there is nil either way
    node_caps = np.minimum(node_caps, Z_CEILING)
    batches = [state.batch(points, b, family, node_caps, at_points, bounds) for b in np.unique(points.batch)]
    maps = PointMaps.joined([b.maps for b in batches])
    # a B-spline's control points have no caps of their own: next to a rest point of a stretched parameter
    # (φ′ ≈ φ″ ≈ 0) only the jerk rows bound them, which the sequential scheme's start leaves out (an unbounded
    # start LP on a Racer3 path refined there, sweep seed 1509)
    col_caps = np.minimum(family.column_caps(node_caps), Z_CEILING)
    z_start, z_end = (_in_unit(value, unit) for value in family.end_values())
    engine = state.engine(family, bounds, col_caps, z_start, z_end)
    viscous = dynamics is not None and np.any(dynamics.d)
    sequential = any(limit.moves(at_points) for limit in bounds.values())  # a jerk, viscous friction
    build_s = time.perf_counter() - t0
    history, outcomes = [], []
    x_ref = x_reference if sequential else None
    # the scheme's start only gives the first linearisation point: row generation may solve it on the nodes
    coarse = sequential and x_ref is None and family.coarse_start and coarse_start
    restarts = 0  # from a feasible point, after a step whose linearised rows could not all hold
    for step in range(max_iter + 2 if sequential else 1):  # the start (on the nodes, then maybe on every point)
        t1 = time.perf_counter()
        state.say(f"solving {grid_s.size - 1} intervals" + (f", step {step + 1} of the sequential scheme"
                                                            if sequential else ""))
        outcome = engine.solve(batches, x_ref, coarse)
        build_s += time.perf_counter() - t1 - outcome.solve_time_s  # rows built (or generated) on the way
        outcomes.append(outcome)
        if outcome.status == Status.INFEASIBLE and x_ref is not None and restarts < MAX_RESTARTS:
            # the tangents at x_ref may cut off every profile although some keeps the true limits: go on from one
            restarts += 1
            start = feasible_point(lambda x: engine.rows(batches, x), x_ref, col_caps, z_start, z_end)
            if start is not None:
                x_ref = start
                continue
        if outcome.status == Status.INFEASIBLE:
            raise explain_infeasibility(engine.rows(batches, x_ref), rest.path_parameter(positions),
                                        at_points.samples.q, col_caps, z_start, z_end, bounds,
                                        None if dynamics is None else dynamics.c, time_unit=unit,
                                        rows_at=(lambda x: engine.rows(batches, x)) if sequential else None,
                                        speed_scale=rest.speed_scale)
        if not outcome.status.usable:
            raise SolverFailed(f"{outcome.backend} could not solve the {family.method} problem "
                               f"({outcome.status.value}: {outcome.message}) on a grid of {grid_s.size - 1} intervals.")
        x = outcome.x[:family.n_var].copy()
        # the first and last variables are z at the ends, fixed: an interior-point solver meets the equality only
        # to its tolerance (ṡ = 0.05 1/s at a rest end of a tiny motion, measured); the rows allow it exactly
        _hold_ends(x, z_start, z_end)
        x[getattr(family, "stop_nodes", [])] = 0.0  # z = 0 at a stop, exactly (an interior-point solver: 4e-12)
        if not coarse:  # a coarse start is only a linearisation point: its profile is never used
            profile = family.profile(unit.z_per_s2(x))
            if profile.stalled_intervals.size:
                def explain(refinements, remedy, profile=profile, x_ref=x_ref):
                    floor = STALL_FLOOR  # in the time unit, where z is of order one
                    return explain_stall(engine.rows(batches, x_ref), rest.path_parameter(positions),
                                         at_points.samples.q, col_caps, z_start, z_end, bounds,
                                         _stalled_columns(family, profile), floor,
                                         _stalled_stretch(profile, rest), refinements, grid_s.size - 1,
                                         None if dynamics is None else dynamics.c, time_unit=unit,
                                         rows_at=(lambda x: engine.rows(batches, x)) if sequential else None,
                                         speed_scale=rest.speed_scale, remedy=remedy)
                raise _Stalled(profile, explain)
        if sequential and x_ref is None and not viscous and _smooth_ratio(maps, x, at_points, bounds) <= 1.0 + 1e-9:
            if coarse:  # it may: solve the start on every point before accepting it
                coarse = False
                continue
            break  # the jerk-free optimum keeps the jerk limit: it is optimal for the jerk-limited LP too
        coarse = False
        if sequential and x_ref is not None:
            history.append(ScpIterate(outcome.objective, profile.duration_s, _smooth_ratio(maps, x, at_points, bounds)))
            settled = max(scp_tol, family.backend.precision)
            previous = history[-2].duration_s if len(history) >= 2 else reference_duration
            if previous is not None:
                change = abs(history[-1].duration_s - previous) / history[-1].duration_s
                # a step that kept its basis moved only the active tangents: a Newton step on a fixed active
                # set, whose next change is about change² (measured 2.0e-6, then 1.8e-12): no need to take it
                if change <= settled or (outcome.iterations == 0 and change**2 <= settled):
                    break
            if len(history) == max_iter:
                break
        x_ref = x
    return profile, x, outcomes, history, build_s


@dataclass
class _Batch:
    """One batch of points (the first, or one repair's) with all it needs for its rows, kept across steps."""

    index: np.ndarray            # where its points stand among all points
    maps: PointMaps
    at: AtPoints
    caps: np.ndarray
    velocity: np.ndarray
    coarse: np.ndarray           # (M,) bool: the grid nodes among them
    positions: np.ndarray        # (M,) s of each point
    fixed_rows: object = None    # its rows that no reference profile changes, once built


class _Problem:
    """What a plan keeps across its steps and repair rounds: its batches of points by number (a batch's rows
    change only with the reference profile), and the engine that solves over them."""

    def __init__(self, progress: Callable[[str], None] | None = None, started: float = 0.0,
                 time_limit_s: float | None = None):
        self._batches: dict[int, _Batch] = {}
        self._engine = None
        self._progress = progress
        self._started, self._time_limit_s = started, time_limit_s

    def say(self, step: str):
        """Announce the next step, after making sure the plan's time budget allows it."""
        elapsed = time.perf_counter() - self._started
        if self._time_limit_s is not None and elapsed > self._time_limit_s:
            raise TimeBudgetExceeded(f"planning stopped after {elapsed:.3g} s, past its time budget "
                                     f"(time_limit_s = {self._time_limit_s:g} s), before {step}: give it more "
                                     f"time, or plan on fewer intervals.", time_limit_s=self._time_limit_s,
                                     elapsed_s=elapsed, step=step)
        if self._progress is not None:
            self._progress(step)

    def batch(self, points, batch, family, node_caps, at_points, bounds) -> _Batch:
        if batch not in self._batches:
            index = np.flatnonzero(points.batch == batch)
            chosen = points.select(index)
            maps = family.point_maps(chosen)
            at = at_points.take(index)
            self._batches[batch] = _Batch(index, maps, at, family.caps_at_points(maps, node_caps, at, bounds),
                                          chosen.velocity,
                                          (chosen.theta == 0.0) | (chosen.theta == 1.0), chosen.positions(family.grid))
        return self._batches[batch]

    def engine(self, family, bounds, col_caps, z_start, z_end):
        if self._engine is None:
            self._engine = family.backend.engine(family, bounds, col_caps, z_start, z_end)
        return self._engine


def _in_unit(value, unit: TimeUnit):
    """An end value of ``family.end_values()`` [1/s²] (None, a number, or a pair) in the time unit."""
    if value is None:
        return None
    return unit.z(value) if np.ndim(value) == 0 else tuple(unit.z(np.asarray(value, dtype=float)))


def _hold_ends(x, z_start, z_end):
    """Set the variables the ends hold fixed to their values: an interior-point solver meets the equality only
    to its tolerance (ṡ = 0.05 1/s at a rest end of a tiny motion, measured); the rows allow it exactly."""
    for values, columns in ((z_start, np.arange(x.size)), (z_end, np.arange(x.size)[::-1])):
        for column, value in zip(columns, [] if values is None else np.atleast_1d(values)):
            x[column] = value


def _family(method, grid_s, control_points, degree, backend, rest: RestPlan):
    if method != "bspline":
        return PiecewiseLinearFamily(grid_s, method, backend, (rest.start, rest.end), rest.stop_nodes)
    if not (_is_number(degree) and float(degree).is_integer() and 2 <= degree <= 7):
        raise InvalidInput(f"plan: degree of the B-spline z must be a whole number from 2 to 7, got {degree!r} "
                           f"(3 gives a continuous jerk; for degree 1 use method 'linear').")
    n_control = default_control_points(grid_s.size - 1, int(degree)) if control_points is None else control_points
    most = grid_s.size - 1 + int(degree)  # one knot span per grid interval at the most
    if not (float(n_control).is_integer() and int(degree) + 1 <= n_control <= most):
        raise InvalidInput(f"plan: control_points must be a whole number from {int(degree) + 1} (degree + 1) to "
                           f"{most} (grid intervals + degree), got {control_points!r}; the knots sit on grid "
                           f"nodes, so a finer z needs a finer grid.")
    return BSplineFamily(grid_s, int(n_control), int(degree), backend, (rest.start, rest.end), rest.stretch)


def _with_one_sided_points(points, path, grid_s, robot, bounds) -> EvaluationPoints:
    """``points`` and both sides of every corner of the path (where q‴ jumps) and of every reversal of a joint
    with Coulomb friction (where its torque jumps): the dense check looks there, and without rows there a
    repair round would add them."""
    k, theta = path_corners(path, grid_s)
    if any(limit.needs_robot for limit in bounds.values()):   # a torque: it jumps where friction reverses
        k_reversal, theta_reversal = friction_reversals(path, grid_s, robot)
        k, theta = np.concatenate([k, k_reversal]), np.concatenate([theta, theta_reversal])
    return points.joined(EvaluationPoints(k, theta, np.ones(k.size, dtype=bool))) if k.size else points


def _bounded_where_the_path_stops(node_caps, grid_s, evaluations, bounds):
    """Where q' vanishes at a node no velocity limit caps z there; cap it by the neighbouring midpoints instead
    (z at a midpoint is the mean of its nodes, so z_k ≤ 2 cap(midpoint) is implied by the velocity limit there)."""
    open_nodes = ~(node_caps < 1e20)  # HiGHS reads bounds from 1e20 on as infinite (q' ≈ 1e-16 gives 1e30)
    if not any(limit.caps_z for limit in bounds.values()) or not open_nodes.any():
        return node_caps
    mid_caps = 2.0 * velocity_caps(evaluations.at(0.5 * (grid_s[:-1] + grid_s[1:])), bounds)
    neighbours = np.minimum(np.append(mid_caps, np.inf), np.insert(mid_caps, 0, np.inf))
    return np.where(open_nodes, neighbours, node_caps)


def _needing_smooth(bounds) -> list:
    """The limits that hold only for a smooth profile (a jerk)."""
    return [limit for limit in bounds.values() if limit.needs_smooth_profile]


def _smooth_ratio(maps, x, at, bounds):
    """Largest value/limit at the rows' points for the variables x of the limits that need a smooth profile (a
    jerk: the sequential scheme's start leaves them free), None without one."""
    limits = _needing_smooth(bounds)
    if not limits:
        return None
    motion = Motion.along(at.samples, maps.value @ x, maps.slope @ x, maps.curvature @ x)
    return max(float(limit.ratio(limit.values(motion), at.samples.s).max()) for limit in limits)


def _stall_remedy(settings: _Settings, rest: RestPlan) -> str:
    """What to try where the max-∫z profile stalls on ``rest``'s grid although the limits let the path move: for a
    piecewise-linear z the other method (the min-time SOCP for the max-∫z LP, and the other way round), tried
    here on the same grid so that the advice is one that works; for a B-spline z a finer grid (its knots sit
    on grid nodes), or the SOCP where no limit needs a smooth profile."""
    if settings.method == "bspline":
        finer = (f"plan it on a finer grid (more than {rest.grid.size - 1} intervals: the B-spline's knots sit on "
                 f"grid nodes)")
        return finer + ("" if _needing_smooth(settings.bounds) else ", or with method='socp' (the min-time SOCP)")
    other = "socp" if settings.method == "linear" else "linear"
    try:
        result = _plan_on(replace(settings, method=other, backend=for_method(other)), rest, [])
    except TimeBudgetExceeded:
        raise
    except (PathpacerError, _Stalled):
        return f"nor does method {other!r} plan it on this grid; a finer grid may keep it moving"
    return f"method {other!r} plans it on this grid ({result.duration_s:.6g} s)"


def _stalled_stretch(profile, rest: RestPlan) -> tuple[float, float]:
    """The first stretch (in the user's s) where ``profile`` stops: its first run of stalled intervals."""
    if profile.kind == "bspline":
        breaks = profile.grid
        k = int(np.clip(np.searchsorted(breaks, profile.stalled_position(), side="right") - 1, 0, breaks.size - 2))
        first = last = k
    else:
        breaks, k = profile.grid, profile.stalled_intervals
        first = last = int(k[0])
        while last + 1 in k:
            last += 1
    start, end = rest.path_parameter(breaks[[first, last + 1]])
    return float(start), float(end)


def _stalled_columns(family, profile) -> np.ndarray:
    """The variables that set z where ``profile`` stops: the inner nodes of its stalled intervals, or the inner
    control point nearest to the first stalled span of a B-spline."""
    if profile.kind == "bspline":
        greville = family.basis.greville()
        return np.array([1 + int(np.argmin(np.abs(greville[1:-1] - profile.stalled_position())))])
    k = profile.stalled_intervals
    nodes = np.unique(np.concatenate([k, k + 1]))
    return nodes[(nodes > 0) & (nodes < profile.grid.size - 1) & ~np.isin(nodes, family.stop_nodes)]


def _dwells(rest: RestPlan, profile) -> list[tuple[float, float]]:
    """(profile time [s], dwell [s]) of each stop."""
    if not rest.stop_nodes.size:
        return []
    nodes = rest.stop_nodes
    at = profile.node_times[nodes] if profile.kind != "bspline" else profile.time_at(rest.grid[nodes])
    return list(zip(np.atleast_1d(at), rest.dwell_s))



def _where(grid_s, k, theta, rest, most=4) -> str:
    s = np.unique(np.round(rest.path_parameter(grid_s[k] + theta * np.diff(grid_s)[k]), 4))
    listed = ", ".join(f"{x:.4f}" for x in s[:most])
    return listed + (f", … {s[-1]:.4f}" if s.size > most else "")
