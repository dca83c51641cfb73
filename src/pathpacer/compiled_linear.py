"""The linear method's plan for the joint limits in a few compiled calls.

The general route (``planner._on_refined_grids``) builds sparse point maps, each limit kind's row blocks and
their pairing before the reachability solver sees a row; for the joint limits a piecewise-linear z needs none
of that: every row is two coefficients of z_k and z_{k+1} at its point. Here one compiled call
(``_core.plan_linear``, rust/src/linear.rs and rows.rs) places the row points as the general route does, evaluates
the path there from its polynomial pieces (the nodes once, shared by both intervals beside them), finds the time
unit and the velocity caps, builds the rows exactly as the joint kinds do and solves them; a torque limit's
projected dynamics come from Pinocchio (``Robot.project``), called back once for all points. The dense check
is the planner's own (``DenseCheck``, compiled for piecewise-linear profiles: rust/src/dense.rs).

It serves ``method="linear"`` with the reachability solver and the safe row rule when every imposed limit is
the joint velocity, acceleration or torque limit (pathpacer.kinds), no joint has viscous friction and the path
is a scipy BSpline or PPoly (``JointPath``'s polynomial pieces). Any other plan — frame limits or a kind of the
user's, viscous friction, ``row_rule="midpoint"``, ``solver="highs"``, another spline — takes the general route,
which is also the reference this one is tested against (the same profile and report: tests/test_compiled_linear.py).
So does every plan this route cannot finish in one round: infeasible (the diagnosis), a profile that stops or
crawls somewhere (grid refinement), a dense check that fails (repair rounds), a node where the path stops
under a velocity limit, speeds that no limit bounds; it is planned again by the general route from the start.
"""

from __future__ import annotations

import time

import numpy as np

from . import _core
from . import planner as _planner
from .families import LINEAR_ROW_SPACING
from .kinds import is_joint_limit
from .path import PathSamples
from .profiles import PiecewiseLinearProfile
from .solvers.status import Status
from .trajectory import Trajectory
from .verify import DenseCheck, extra_points

KINDS = ("velocity", "acceleration", "torque")  # the joint limits rust/src/rows.rs builds rows for


def serves(settings, rest) -> bool:
    """True if this route plans with ``settings`` (planner._Settings) on ``rest`` (a RestPlan)."""
    if settings.method != "linear" or settings.row_rule != "safe" or settings.backend.name != "reachability":
        return False
    if rest.stretch is not None or rest.path._polynomial_pieces() is None:
        return False
    if not all(name in KINDS and is_joint_limit(name, limit) for name, limit in settings.bounds.items()):
        return False
    return "torque" not in settings.bounds or not np.any(settings.robot.viscous_friction)


def plan(settings, rest, notes: list[str]):
    """The verified plan, or None where the general route must plan it (see the module's docstring)."""
    started = time.perf_counter()
    path, grid, bounds = rest.path, rest.grid, settings.bounds
    robot = settings.robot if "torque" in bounds else None
    # rows on both sides of the path's corners and (with a torque limit) of friction reversals too
    extra_k, extra_theta = extra_points(path, grid, robot)
    project = None
    if robot is not None:
        def project(q, dq, ddq):
            dynamics = robot.project(PathSamples(None, q, dq, ddq, None))
            return tuple(np.ascontiguousarray(x) for x in (dynamics.a, dynamics.b, dynamics.c))
    if settings.progress is not None:
        settings.progress(f"solving {grid.size - 1} intervals")
    breaks, coef = path._polynomial_pieces()
    z, seconds, code, solve_s = _core.plan_linear(
        breaks, coef, path._x_start, path._x_length, grid, LINEAR_ROW_SPACING, extra_k.astype(np.int64),
        extra_theta, tuple(_sides(bounds.get(name)) for name in KINDS), rest.start.value, rest.end.value,
        rest.stop_nodes.astype(np.int64), project)
    solved = time.perf_counter()
    if code:
        return None  # infeasible (the general route confirms it with the exact LP and explains it), or see above
    z_start, z_end = rest.start.value * seconds**2, rest.end.value * seconds**2
    _planner._hold_ends(z, z_start, z_end)
    z[rest.stop_nodes] = 0.0
    profile = PiecewiseLinearProfile(grid, z / seconds**2)
    if profile.stalled_intervals.size or _planner._crawling(profile).size:
        return None  # the general route refines the grid there
    dense_check = DenseCheck(path, grid, bounds, settings.robot, settings.points_per_interval, "linear", rest.asked)
    if settings.progress is not None:
        settings.progress(f"checking {dense_check.n_points} points")
    report = dense_check(profile, settings.tolerance, _planner.REPAIR_AIM * settings.tolerance)
    if not report.passed:
        return None  # the general route repairs it, or raises as asked
    checked = time.perf_counter()
    dwells = _planner._dwells(rest, profile)
    trajectory = Trajectory(path, profile, settings.robot, dwells)
    if rest.stretch is not None or dwells:  # else the report's s and t are the motion's already
        report = report.on_path_parameter(rest.path_parameter, trajectory.real_time)
    return _planner.PlanResult("linear", "safe", Status.OPTIMAL, profile, report, trajectory, bounds,
                               solved - started - solve_s, solve_s, checked - solved,
                               time.perf_counter() - settings.started, grid.size - 1, (), tuple(notes),
                               settings.positions, dict(rest.asked))


def _sides(limit):
    """(lower, upper) of a joint limit in SI, as the compiled core takes them, or None."""
    if limit is None:
        return None
    return np.ascontiguousarray(limit.lower, dtype=float), np.ascontiguousarray(limit.upper, dtype=float)
