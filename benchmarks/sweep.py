"""A seeded sweep of random planning problems, each plan checked independently of pathpacer's own report.

    .venv/bin/python benchmarks/sweep.py [--cases 5000] [--seed 0] [--jobs 1] [--json out.json] [--quiet]

Each case draws a robot (the built-ins racer3 and planar2; example-robot-data's UR5, Panda arm, xArm7 and
Z1 arm where that package is installed), a path (quintic ``JointPath.from_waypoints``; scipy
``CubicSpline`` with clamped, natural or not-a-knot ends, on uniform or non-uniform knots; near-duplicate
waypoints; tiny motions), limits at 5–150 % of the robot's own, a method (linear, socp, bspline), a grid
(20 … 500 intervals, sometimes non-uniform) and boundary speeds, and plans it.

A returned plan is checked without pathpacer's verification: the exported trajectory is sampled at a fine
rate and at both sides of every path breakpoint and grid node; velocity, acceleration and jerk of the
samples, and the finite differences of the sampled positions, against the limits; the torque recomputed
with Pinocchio from the URDF (our own model; Coulomb friction against the direction of travel, at rest the
direction of the motion that follows or precedes it); positions against the joint ranges; the exported
q̇, q̈ against the finite differences of q.

An ``Infeasible`` is checked too: raising the named limit of the named joint by 1.02 × ``excess`` must
make the job plan or fail on another limit or joint; a largest boundary speed it names, planned with, must
make it plan; and a re-plan on a finer grid that passes the
independent check proves a profile exists, so the ``Infeasible`` was wrong. ``SolverFailed`` and
``VerificationFailed`` are wrong types unless nothing plans (checked the same way); any other exception
is a crash.

The outcome counts and every finding are printed (and written to ``--json``).
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
import traceback
import warnings
from collections import Counter
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np
import pinocchio
from scipy.interpolate import CubicSpline

import pathpacer as pp

ROBOTS = ("racer3", "planar2", "ur5", "panda", "xarm7", "z1")
PATH_KINDS = ("quintic", "cubic", "near_duplicate", "tiny")
METHODS = ("linear", "socp", "bspline")
TOLERANCE = 1e-3            # the planner's default: a limit may be exceeded by 0.1 %
FD_SLACK = 1e-2             # finite differences of positions: their own truncation error, on top of TOLERANCE
JERK_FD_SLACK = 3e-2
CONSISTENCY = 2e-2          # exported q̇, q̈ against finite differences of q, in units of the limit
ROUNDING = 1e-15            # relative rounding of the sampled positions, for the finite differences' noise floor

# example-robot-data arms: (file under robots/, joints locked (gripper), acceleration [rad/s²], jerk [rad/s³]);
# the accelerations and jerks are the makers' published figures where there are some (Panda), else typical
ERD_ARMS = {
    "ur5": ("ur_description/urdf/ur5_joint_limited_robot.urdf", (), [15.0] * 6, [3000.0] * 6),
    "panda": ("panda_description/urdf/panda.urdf", ("panda_finger_joint1", "panda_finger_joint2"),
              [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0], [7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0]),
    "xarm7": ("xarm_description/urdf/xarm7.urdf", (), [20.0] * 7, [4000.0] * 7),
    "z1": ("z1_description/urdf/z1.urdf", ("jointGripper",), [20.0] * 6, [4000.0] * 6),
}


def erd_root() -> Path | None:
    """example-robot-data's robots folder (the pip package installs it under cmeel.prefix/share)."""
    for entry in sys.path:
        candidate = Path(entry) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if candidate.is_dir():
            return candidate
    return None


def available_robots() -> tuple[str, ...]:
    return ROBOTS if erd_root() is not None else ROBOTS[:2]


@dataclass(frozen=True)
class Arm:
    """A robot for the planner and, apart from it, our own Pinocchio model of the same URDF for the check."""

    name: str
    robot: pp.Robot
    model: pinocchio.Model        # loaded and reduced here, not by pathpacer
    coulomb: np.ndarray
    viscous: np.ndarray


@lru_cache(maxsize=None)
def arm(name: str, friction: bool = True) -> Arm:
    if name in ("racer3", "planar2"):
        robot = pp.robots.racer3(friction=friction) if name == "racer3" else pp.robots.planar2()
        with __import__("importlib").resources.as_file(pp.robots.urdf_path(name)) as file:
            model = pinocchio.buildModelFromUrdf(str(file))
        return Arm(name, robot, model, np.array(robot.coulomb_friction), np.array(robot.viscous_friction))
    relative, locked, acceleration, jerk = ERD_ARMS[name]
    full = pinocchio.buildModelFromUrdf(str(erd_root() / relative))
    ids = [full.getJointId(j) for j in locked]
    model = pinocchio.buildReducedModel(full, ids, pinocchio.neutral(full)) if ids else full
    n = model.nv
    # friction: a few percent of the effort limit (none is published), so that Coulomb's convention is exercised
    coulomb = 0.02 * np.array(model.effortLimit) if friction else np.zeros(n)
    viscous = 0.005 * np.array(model.effortLimit) if friction else np.zeros(n)
    robot = pp.Robot(model=model, joint_names=tuple(model.names[1:]), velocity_limit=np.array(model.velocityLimit),
                     effort_limit=np.array(model.effortLimit), position_lower=np.array(model.lowerPositionLimit),
                     position_upper=np.array(model.upperPositionLimit), coulomb_friction=coulomb,
                     viscous_friction=viscous, acceleration_limit=acceleration, jerk_limit=jerk, name=name)
    own = pinocchio.buildModelFromUrdf(str(erd_root() / relative))
    own = pinocchio.buildReducedModel(own, ids, pinocchio.neutral(own)) if ids else own
    return Arm(name, robot, own, coulomb, viscous)


@dataclass
class Case:
    """One drawn problem, reproducible from ``seed`` alone (``draw(seed)``)."""

    seed: int
    robot: str
    friction: bool
    path_kind: str
    spline: str                      # quintic, or the CubicSpline end condition
    knots: str                       # uniform, chord (quintic default), random
    waypoints: list
    x: list | None                   # knots of a cubic spline (its own domain)
    method: str
    grid: int | list
    limits: dict                     # quantity -> per-joint upper limits
    start_speed: float
    end_speed: float


def draw(seed: int, robots=None, largest_grid: int = 500) -> Case:
    rng = np.random.default_rng(seed)
    robots = robots or available_robots()
    name = str(rng.choice(robots))
    friction = bool(rng.random() < 0.7)
    a = arm(name, friction)
    robot = a.robot
    n = robot.n_joints
    lower = np.maximum(robot.position_lower, -np.pi)
    upper = np.minimum(robot.position_upper, np.pi)
    middle, half = 0.5 * (lower + upper), 0.5 * (upper - lower)
    kind = str(rng.choice(PATH_KINDS, p=[0.35, 0.35, 0.15, 0.15]))
    m = int(rng.integers(2, 8))
    Q = middle + half * rng.uniform(-0.45, 0.45, size=(m, n))
    if kind == "tiny":
        Q = middle + half * rng.uniform(-0.3, 0.3, size=n) + 10 ** rng.uniform(-6, -3) * rng.uniform(-1, 1, (m, n))
    if kind == "near_duplicate":
        m = max(m, 3)
        Q = middle + half * rng.uniform(-0.45, 0.45, size=(m, n))
        i = int(rng.integers(0, m))
        direction = rng.normal(size=n)
        twin = Q[i] + 10 ** rng.uniform(-11, -3) * direction / np.linalg.norm(direction)
        Q = np.insert(Q, i + 1, twin, axis=0)
    spline = "quintic" if kind == "quintic" else str(rng.choice(["quintic", "clamped", "natural", "not-a-knot"]))
    if kind == "cubic":
        spline = str(rng.choice(["clamped", "natural", "not-a-knot"]))
    knots, x = "chord", None
    if spline != "quintic":
        if Q.shape[0] < 3 and spline == "not-a-knot":
            spline = "natural"
        knots = str(rng.choice(["uniform", "random", "chord"]))
        span = 10 ** rng.uniform(-1, 2)
        if knots == "uniform":
            x = np.linspace(0.0, span, Q.shape[0])
        elif knots == "random":
            x = np.concatenate([[0.0], np.cumsum(rng.uniform(0.05, 1.0, Q.shape[0] - 1))]) * span
        else:
            chord = np.linalg.norm(np.diff(Q, axis=0), axis=1)
            x = np.concatenate([[0.0], np.cumsum(chord)])
            if not np.all(np.diff(x) > 0):
                x = np.linspace(0.0, span, Q.shape[0])
        x = x.tolist()
    method = str(rng.choice(METHODS))
    N = int(round(10 ** rng.uniform(np.log10(20), np.log10(largest_grid))))
    grid: int | list = N
    if rng.random() < 0.15:
        inner = np.sort(rng.uniform(0.0, 1.0, N - 1))
        grid = np.concatenate([[0.0], inner, [1.0]])
        grid = np.unique(grid)
        if np.min(np.diff(grid)) < 1e-6 or grid.size < 3:
            grid = N
        else:
            grid = grid.tolist()
    own = robot.limits()
    limits = {}
    for quantity in ("velocity", "acceleration", "torque", "jerk"):
        values = getattr(own, quantity)
        if values is None:
            continue
        if quantity == "jerk" and (method != "bspline" or rng.random() < 0.3):
            continue
        if quantity == "torque" and rng.random() < 0.3:
            continue
        share = 10 ** rng.uniform(np.log10(0.05), np.log10(1.5))
        if rng.random() < 0.3:
            share = share * 10 ** rng.uniform(-0.3, 0.3, size=n)
        limits[quantity] = (np.broadcast_to(values, (n,)) * share).tolist()
    start_speed = end_speed = 0.0
    if rng.random() < 0.3:
        start_speed, end_speed = (float(rng.uniform(0.0, 1.1)) if rng.random() < 0.6 else 0.0 for _ in range(2))
    case = Case(seed, name, friction, kind, spline, knots, Q.tolist(), x, method, grid, limits, start_speed,
                end_speed)
    return case


def build(case: Case):
    """(Arm, JointPath or the InvalidInput pathpacer raised for it, Limits, plan keyword arguments)."""
    a = arm(case.robot, case.friction)
    Q = np.array(case.waypoints)
    try:
        if case.spline == "quintic":
            path = pp.JointPath.from_waypoints(Q)
        else:
            path = pp.JointPath(CubicSpline(np.array(case.x), Q, bc_type=case.spline))
    except pp.InvalidInput as err:
        return a, err, None, {}
    limits = pp.Limits(**{k: np.array(v) for k, v in case.limits.items()})
    kwargs = dict(method=case.method, grid=case.grid if np.ndim(case.grid) == 0 else np.array(case.grid),
                  start_speed=0.0, end_speed=0.0)
    # boundary speeds: a share of the largest the velocity limit allows at that end
    ends = path.evaluate(np.array([0.0, 1.0]))
    for label, index, share in (("start_speed", 0, case.start_speed), ("end_speed", 1, case.end_speed)):
        if share > 0 and "velocity" in case.limits:
            with np.errstate(divide="ignore"):
                cap = np.min(np.array(case.limits["velocity"]) / np.abs(ends.dq[index]))
            kwargs[label] = float(share * cap) if np.isfinite(cap) else 0.0
    return a, path, limits, kwargs


def own_torque(a: Arm, q, qd, qdd, direction) -> np.ndarray:
    """Inverse dynamics with our own Pinocchio model, plus friction against ``direction`` (M, n)."""
    data = a.model.createData()
    tau = np.empty_like(q)
    for i in range(q.shape[0]):
        tau[i] = pinocchio.rnea(a.model, data, q[i], qd[i], qdd[i])
    return tau + a.coulomb * np.sign(direction) + a.viscous * qd


def travel_direction(q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """sign q̇, and where a joint rests (q̇ = 0) the direction of the motion that follows it (or, at the end,
    precedes it), from the positions: the convention both the planner and ``pathpacer check`` document."""
    direction = np.sign(qd)
    ahead = np.sign(np.diff(q, axis=0))
    following = np.vstack([ahead, ahead[-1:]])
    preceding = np.vstack([ahead[:1], ahead])
    rest = direction == 0
    direction[rest] = np.where(following[rest] != 0, following[rest], preceding[rest])
    return direction


@dataclass
class Finding:
    kind: str          # the limit, or position, consistency, ...
    joint: int
    ratio: float
    t_s: float
    where: str = ""


def _ratio(values, lower, upper):
    return np.where(values >= 0, values / upper, values / lower)


def check_plan(a: Arm, path: pp.JointPath, limits: pp.Limits, result, max_samples: int = 12000) -> list[Finding]:
    """Every finding of the independent check of ``result`` (see the module docstring): samples every
    millisecond (at least 4000 in all, at most ``max_samples``)."""
    n = path.n_joints
    bounds = limits.merged_over(a.robot.limits()).bounds(n) if a.robot is not None else limits.bounds(n)
    if result.method != "bspline":
        bounds.pop("jerk", None)
    duration = result.duration_s
    findings: list[Finding] = []
    if not (np.isfinite(duration) and duration > 0):
        return [Finding("duration", 0, float("inf"), 0.0, f"duration {duration}")]
    dt = min(1e-3, duration / 4000)
    if duration / dt > max_samples:
        dt = duration / max_samples
    samples = result.sample(dt)
    t, q = samples.t, samples.q
    # exact values at both sides of every path breakpoint and grid node (where the path's q''' or the profile's
    # z' jump), at times found from the sampled s(t)
    breaks = np.unique(np.concatenate([_breakpoints(path), np.asarray(result.grid)]))
    t_breaks = np.interp(breaks, samples.s, t)
    eps = 1e-9 * max(duration, 1e-9)
    extra = result.trajectory.at_time(np.clip(np.concatenate([t_breaks - eps, t_breaks + eps]), 0.0, duration))
    for name in ("q", "qd", "qdd", "qddd", "t", "s"):
        if not np.all(np.isfinite(getattr(samples, name))):
            return [Finding("not finite", 0, float("inf"), 0.0, name)]
    # positions against the joint ranges
    lower, upper = a.robot.position_lower, a.robot.position_upper
    over = np.maximum(q - upper, lower - q)
    if np.any(over > 1e-9):
        i, j = np.unravel_index(int(np.argmax(over)), over.shape)
        findings.append(Finding("position", j + 1, float(over[i, j]), float(t[i]),
                                f"q = {q[i, j]:.6g} rad outside [{lower[j]:.6g}, {upper[j]:.6g}]"))
    exported = {"velocity": (samples.qd, extra.qd), "acceleration": (samples.qdd, extra.qdd),
                "jerk": (samples.qddd, extra.qddd)}
    for name, (regular, at_breaks) in exported.items():
        if name in bounds:
            b = bounds[name]
            values = np.vstack([regular, at_breaks])
            times = np.concatenate([t, extra.t])
            _worst(findings, name, _ratio(values, b.lower, b.upper), times, 1 + TOLERANCE + 1e-9)
    if "torque" in bounds:
        b = bounds["torque"]
        tau = own_torque(a, q, samples.qd, samples.qdd, travel_direction(q, samples.qd))
        # at the breakpoints the direction of travel is that of the path (they are never rest samples
        # unless the path rests there: then both sides are taken)
        direction = np.sign(extra.qd)
        direction = np.where(direction == 0, np.sign(path.evaluate(extra.s).dq), direction)
        tau_breaks = own_torque(a, extra.q, extra.qd, extra.qdd, direction)
        _worst(findings, "torque", _ratio(np.vstack([tau, tau_breaks]), b.lower, b.upper),
               np.concatenate([t, extra.t]), 1 + TOLERANCE + 1e-9)
    # finite differences of the sampled positions, on the regular part of the samples
    regular = np.flatnonzero(np.abs(np.diff(t) - dt) <= 1e-9 * dt)
    if regular.size >= 4:
        last = regular[-1] + 1
        if np.all(regular == np.arange(regular.size)):
            qq = q[:last + 1] - q[0]
            scale = ROUNDING * np.max(np.abs(q), axis=0)
            fd = {"velocity": ((qq[2:] - qq[:-2]) / (2 * dt), scale / dt, FD_SLACK),
                  "acceleration": ((qq[2:] - 2 * qq[1:-1] + qq[:-2]) / dt**2, 4 * scale / dt**2, FD_SLACK)}
            if "jerk" in bounds and qq.shape[0] >= 4:
                fd["jerk"] = ((qq[3:] - 3 * qq[2:-1] + 3 * qq[1:-2] - qq[:-3]) / dt**3, 8 * scale / dt**3,
                              JERK_FD_SLACK)
            for name, (values, noise, slack) in fd.items():
                if name not in bounds:
                    continue
                b = bounds[name]
                ratio = np.maximum(np.abs(values) - noise, 0.0) * np.sign(values)
                _worst(findings, "fd " + name, _ratio(ratio, b.lower, b.upper), t[1:1 + values.shape[0]],
                       1 + TOLERANCE + slack)
            # the exported q̇ against the positions (what a controller that integrates q̇ would follow)
            if "velocity" in bounds:
                b = bounds["velocity"]
                mid = 0.5 * (samples.qd[1:last + 1] + samples.qd[:last])
                # the trapezoid rule's own error over a step: |Δq̈| dt/8 across a jump of q̈, |q⃛| dt²/12 where
                # smooth (twice each, for a margin)
                step_error = (np.abs(np.diff(samples.qdd[:last + 1], axis=0)) * dt / 4
                              + np.abs(samples.qddd[:last]) * dt**2 / 6)
                mismatch = np.abs(np.diff(qq, axis=0) / dt - mid) - 2 * scale / dt - step_error
                ratio = mismatch / np.minimum(b.upper, -b.lower)
                _worst(findings, "consistency", ratio, t[1:last + 1], CONSISTENCY)
    return findings


def _breakpoints(path: pp.JointPath) -> np.ndarray:
    """The path's knots in s (where a cubic's q''' jumps), empty for none."""
    spline = path.spline
    x = spline.t[spline.k:-spline.k] if hasattr(spline, "t") else getattr(spline, "x", np.empty(0))
    x = np.asarray(x, dtype=float)
    return np.clip((x - x[0]) / (x[-1] - x[0]), 0.0, 1.0) if x.size >= 2 else np.empty(0)


def _worst(findings, name, ratio, times, allowed):
    i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    if ratio[i, j] > allowed:
        findings.append(Finding(name, int(j) + 1, float(ratio[i, j]), float(times[i])))


@dataclass
class Outcome:
    seed: int
    outcome: str                     # plan, Infeasible, InvalidInput, SolverFailed, VerificationFailed, crash
    method: str
    robot: str
    path_kind: str
    grid: int
    duration_s: float | None = None
    plan_s: float = 0.0
    message: str = ""
    findings: list = field(default_factory=list)     # of the independent check
    problems: list = field(default_factory=list)     # wrong error types, excess that does not work, ...


def run(seed: int, robots=None, cross_check: bool = True, largest_grid: int = 500, max_samples: int = 12000) -> Outcome:
    case = draw(seed, robots, largest_grid)
    N = case.grid if np.ndim(case.grid) == 0 else len(case.grid) - 1
    out = Outcome(seed, "", case.method, case.robot, case.path_kind, int(N))
    try:
        a, path, limits, kwargs = build(case)
        if isinstance(path, pp.InvalidInput):
            out.outcome, out.message = "InvalidInput", str(path)
            _judge_refusal(out, case, a, None)
            return out
        started = time.perf_counter()
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error", RuntimeWarning)  # a numpy warning inside planning is a finding
                result = pp.plan(path, limits, robot=a.robot, **kwargs)
        finally:
            out.plan_s = time.perf_counter() - started
        out.outcome, out.duration_s = "plan", result.duration_s
        if not result.report.passed:
            out.problems.append("a plan was returned whose own report failed")
        out.findings = [asdict(f) for f in check_plan(a, path, limits, result, max_samples)]
    except pp.Infeasible as err:
        out.outcome, out.message = "Infeasible", str(err)
        _judge_infeasible(out, err, a, path, limits, kwargs, cross_check)
    except pp.InvalidInput as err:
        out.outcome, out.message = "InvalidInput", str(err)
        _judge_refusal(out, case, a, path)
    except (pp.SolverFailed, pp.VerificationFailed) as err:
        out.outcome, out.message = type(err).__name__, str(err)
        if cross_check:
            proof = _feasible_elsewhere(a, path, limits, kwargs)
            out.problems.append(f"{type(err).__name__} on a problem that plans ({proof})" if proof
                                else f"{type(err).__name__} (no finer plan either)")
        else:
            out.problems.append(type(err).__name__)
    except Exception as err:  # noqa: BLE001 - a crash is what this sweep looks for
        out.outcome = "crash"
        out.message = f"{type(err).__name__}: {err}\n" + "".join(traceback.format_exc(limit=-6))
    return out


def _judge_refusal(out: Outcome, case: Case, a: Arm, path):
    """An InvalidInput is right for a near-duplicate or too short path segment, or a path that leaves the joint
    ranges (checked here on 20 001 points), wrong for anything else."""
    if path is not None and "joint ranges" in out.message:
        q = path(np.linspace(0.0, 1.0, 20001))
        if np.any(q > a.robot.position_upper + 1e-9) or np.any(q < a.robot.position_lower - 1e-9):
            return
        out.problems.append("InvalidInput: leaves the joint ranges, but it does not")
        return
    if case.path_kind not in ("near_duplicate", "tiny"):
        out.problems.append("InvalidInput on a well-formed problem")


def _judge_infeasible(out: Outcome, err, a, path, limits, kwargs, cross_check: bool):
    if err.limit is not None and err.joint is not None and err.excess is not None:
        raised = _raised(limits, a.robot, path.n_joints, err.limit, err.joint - 1, 1.02 * err.excess)
        try:
            pp.plan(path, raised, robot=a.robot, **kwargs)
        except pp.Infeasible as again:
            if again.limit == err.limit and again.joint == err.joint:
                out.problems.append(f"excess does not work: raised {err.limit} of joint {err.joint} by "
                                    f"1.02 × {err.excess:.4g}, still infeasible: {str(again)[:160]}")
        except pp.PathpacerError:
            pass
        except Exception as crash:  # noqa: BLE001
            out.problems.append(f"crash when re-planned with the raise: {type(crash).__name__}: {crash}")
    elif err.limit is None:
        out.problems.append("Infeasible names no limit")
    _judge_speed_advice(out, str(err), a, path, limits, kwargs)
    if cross_check:
        proof = _feasible_elsewhere(a, path, limits, kwargs)
        if proof:
            out.problems.append(f"Infeasible, yet a verified plan exists ({proof})")


def _judge_speed_advice(out: Outcome, message: str, a, path, limits, kwargs):
    """"the largest end_speed the limits allow is v 1/s": planned with the speeds named (where they are below
    the ones asked), the job must plan and pass the independent check."""
    advised = {label: float(value) for label, value in
               re.findall(r"the largest (start_speed|end_speed) the limits allow is ([0-9.e+-]+) 1/s", message)
               if float(value) < kwargs[label]}
    if not advised:
        return
    told = ", ".join(f"{label} = {value:g} 1/s" for label, value in advised.items())
    try:
        result = pp.plan(path, limits, robot=a.robot, **dict(kwargs, **advised))
    except pp.PathpacerError as again:
        out.problems.append(f"speed advice does not work: {told} gives {type(again).__name__}: {str(again)[:160]}")
    except Exception as crash:  # noqa: BLE001
        out.problems.append(f"crash when re-planned with the advised {told}: {type(crash).__name__}: {crash}")
    else:
        if check_plan(a, path, limits, result):
            out.problems.append(f"speed advice does not work: {told} plans, but breaks a limit")


def _raised(limits: pp.Limits, robot, n, quantity, joint, amount) -> pp.Limits:
    effective = limits.merged_over(robot.limits()) if robot is not None else limits
    bounds = effective.bounds(n)[quantity]
    upper, lower = bounds.upper.copy(), bounds.lower.copy()
    upper[joint] += amount
    lower[joint] -= amount
    return effective.replace(**{quantity: upper, "min_" + quantity: lower})


def _feasible_elsewhere(a, path, limits, kwargs) -> str:
    """'' or how a verified plan of the same problem was found: a finer grid, the same method."""
    N = kwargs["grid"] if np.ndim(kwargs["grid"]) == 0 else len(kwargs["grid"]) - 1
    fine = dict(kwargs, grid=int(min(max(4 * N, 400), 1000)))
    try:
        result = pp.plan(path, limits, robot=a.robot, **fine)
    except pp.PathpacerError:
        return ""
    except Exception as crash:  # noqa: BLE001
        return f"(the finer re-plan crashed: {type(crash).__name__}: {crash})"
    if check_plan(a, path, limits, result):
        return ""
    return f"{fine['method']} at N = {fine['grid']}: {result.duration_s:.6g} s"


def summarise(outcomes: list[Outcome]) -> dict:
    counts = Counter(o.outcome for o in outcomes)
    violating = [o for o in outcomes if o.findings]
    problems = [o for o in outcomes if o.problems]
    by_kind = Counter(f["kind"] for o in violating for f in o.findings)
    return {"cases": len(outcomes), "outcomes": dict(counts), "plans_violating": len(violating),
            "violations_by_kind": dict(by_kind), "cases_with_problems": len(problems),
            "crashes": counts.get("crash", 0),
            "problems_by_kind": dict(Counter(p.split(":")[0].split("(")[0].strip() for o in problems
                                             for p in o.problems)),
            "median_plan_s": float(np.median([o.plan_s for o in outcomes if o.outcome == "plan"] or [0.0])),
            "longest_plan_s": float(max([o.plan_s for o in outcomes] or [0.0]))}


def _run_many(seeds, jobs, robots, cross_check):
    if jobs <= 1:
        for s in seeds:
            yield run(s, robots, cross_check)
        return
    import multiprocessing
    with multiprocessing.get_context("fork").Pool(jobs) as pool:
        yield from pool.imap(_run_one, [(s, robots, cross_check) for s in seeds], chunksize=4)


def _run_one(args):
    return run(*args)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=5000)
    parser.add_argument("--seed", type=int, default=0, help="first seed; the cases use seed, seed + 1, …")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--json", type=Path)
    parser.add_argument("--no-cross-check", action="store_true",
                        help="skip the finer re-plans that judge Infeasible/SolverFailed/VerificationFailed")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    outcomes = []
    for o in _run_many(range(args.seed, args.seed + args.cases), args.jobs, None, not args.no_cross_check):
        outcomes.append(o)
        if (o.findings or o.problems or o.outcome == "crash") and not args.quiet:
            print(f"seed {o.seed} ({o.robot}, {o.path_kind}, {o.method}, N = {o.grid}): {o.outcome}; "
                  + "; ".join([f"{f['kind']} j{f['joint']} {100 * f['ratio']:.2f} % at t = {f['t_s']:.4g} s "
                               f"{f['where']}" for f in o.findings] + o.problems)
                  + (f"\n    {o.message[:600]}" if o.outcome == "crash" else ""), flush=True)
    summary = summarise(outcomes)
    summary["wall_s"] = time.perf_counter() - started
    summary["command"] = "benchmarks/sweep.py " + " ".join(argv if argv is not None else sys.argv[1:])
    print(json.dumps(summary, indent=2))
    if args.json:
        args.json.write_text(json.dumps({"summary": summary, "cases": [asdict(o) for o in outcomes]}, indent=1, default=float))
    bad = summary["plans_violating"] + summary["cases_with_problems"] + summary["crashes"]
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
