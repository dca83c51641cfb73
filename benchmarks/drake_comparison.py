"""pathpacer side by side with Drake's TOPP-RA on a UR5 path with a translational speed limit of the tool frame.

Drake's ``Toppra`` (``pydrake.multibody.optimization``) is the one tool users know that limits a frame's
translational speed (``AddFrameTranslationalSpeedLimit``: the norm, as a bound on ṡ). Both get:

- the same UR5 (``example-robot-data``'s ``ur5_robot.urdf``; Drake reads it without its meshes),
- the same joint path, the very same spline: pathpacer's quintic ``JointPath.from_waypoints`` (a scipy
  BSpline on s ∈ [0, 1]) is handed to Drake as a ``BsplineTrajectory`` with its knots and control points,
- the same limits: the URDF's joint velocity and effort limits, a joint acceleration limit (the UR5 publishes
  none: ``ACCELERATION``), and the linear speed of frame ``tool0`` at ``--speeds`` [m/s],
- the same grid: N + 1 evenly spaced points, N = 100 and 1000.

Both results go through pathpacer's dense check: Drake's ṡ at its break points (its s(t) has one segment
per grid interval, constant s̈ in each) make a ``PiecewiseLinearProfile``, which ``pathpacer.verify``
checks with the same limits, the tool speed recomputed by Pinocchio's kinematics on the motion. Each case
runs interleaved (pathpacer, Drake, pathpacer, ...) after one warm-up of each; medians. pathpacer's time is
its whole ``plan`` (building, solving, dense check, repairs); Drake's the construction of ``Toppra``, its
constraints and ``SolvePathParameterization``.

    .venv/bin/pip install -e '.[bench]'        # drake, toppra (optional extras, never runtime dependencies)
    .venv/bin/python benchmarks/drake_comparison.py [--repeats 7] [--grids 100,1000] [--speeds 0.25,1.0]
        [--out docs/drake-comparison.md] [--json results.json]
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import re
import shlex
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from report_sections import machine

import pathpacer as pp
from pathpacer.profiles import PiecewiseLinearProfile

try:
    from pydrake.math import BsplineBasis
    from pydrake.multibody.optimization import Toppra
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.trajectories import BsplineTrajectory
except ImportError:  # pragma: no cover - the message is the point
    sys.exit("drake is not installed: .venv/bin/pip install -e '.[bench]'  (or: pip install drake)")

URDF = "ur_description/urdf/ur5_robot.urdf"
FRAME = "tool0"
ACCELERATION = 8.0  # [rad/s²] every joint (illustrative: Universal Robots publish no joint acceleration limit)
# a sweep over the table in front of the robot: shoulder pan through 1.6 rad, wrist kept roughly level
WAYPOINTS = np.array([[-0.8, -1.9, 1.9, -1.6, -1.57, 0.0],
                      [-0.2, -1.5, 1.5, -1.6, -1.57, 0.4],
                      [0.4, -1.2, 1.2, -1.5, -1.40, 0.8],
                      [0.8, -1.6, 1.7, -1.7, -1.57, 1.2]])


def ur5():
    return pp.Robot.from_urdf(pp.robots.example_robot_data(URDF), name="ur5")


def drake_plant():
    """The UR5 as a Drake MultibodyPlant (visual and collision elements stripped: their meshes are not needed)."""
    text = Path(pp.robots.example_robot_data(URDF)).read_text()
    text = re.sub(r"<visual>.*?</visual>|<collision>.*?</collision>", "", text, flags=re.S)
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModelsFromString(text, "urdf")
    plant.Finalize()
    return plant


def drake_path(path: pp.JointPath) -> BsplineTrajectory:
    spline = path.spline
    return BsplineTrajectory(BsplineBasis(spline.k + 1, list(spline.t)), [c.reshape(-1, 1) for c in spline.c])


def drake_plan(plant, trajectory, robot, grid, speed):
    """Drake's TOPP-RA with the same limits; returns (z on the grid, seconds)."""
    started = time.perf_counter()
    toppra = Toppra(trajectory, plant, grid)
    toppra.AddJointVelocityLimit(-robot.velocity_limit, robot.velocity_limit)
    toppra.AddJointAccelerationLimit(np.full(robot.n_joints, -ACCELERATION), np.full(robot.n_joints, ACCELERATION))
    toppra.AddJointTorqueLimit(-robot.effort_limit, robot.effort_limit)
    toppra.AddFrameTranslationalSpeedLimit(plant.GetFrameByName(FRAME), speed)
    s_of_t = toppra.SolvePathParameterization()
    elapsed = time.perf_counter() - started
    if s_of_t is None:
        raise RuntimeError("Drake's Toppra found no parameterisation")
    times = np.asarray(s_of_t.get_segment_times())
    s = np.array([s_of_t.value(t)[0, 0] for t in times])
    if np.abs(s - grid).max() > 1e-9:
        raise RuntimeError("Drake's segments do not end on the grid points")
    speed_at = np.array([s_of_t.EvalDerivative(t, 1)[0, 0] for t in times])
    return np.maximum(speed_at, 0.0) ** 2, elapsed


def limits(speed):
    return pp.Limits(acceleration=ACCELERATION, frames=[pp.FrameLimits(FRAME, linear_speed=speed)])


def one_case(robot, plant, path, trajectory, n, speed, repeats):
    grid = np.linspace(0.0, 1.0, n + 1)
    ours_limits = limits(speed)
    pp.plan(path, ours_limits, robot=robot, grid=n)      # warm-ups
    drake_plan(plant, trajectory, robot, grid, speed)
    ours, theirs = [], []
    for _ in range(repeats):
        result = pp.plan(path, ours_limits, robot=robot, grid=n)
        ours.append(result.total_time_s)
        z, seconds = drake_plan(plant, trajectory, robot, grid, speed)
        theirs.append(seconds)
    profile = PiecewiseLinearProfile(grid, z)
    report = pp.verify(path, profile, result.limits, robot)
    tool = f"linear speed of frame {FRAME!r}"
    return {"n": n, "speed": speed,
            "pathpacer": {"time_s": statistics.median(ours), "duration_s": result.duration_s,
                          "passed": result.report.passed, "repairs": len(result.report.repairs),
                          "tool": result.report.utilisation()[tool].ratio, "worst": result.report.worst.describe()},
            "drake": {"time_s": statistics.median(theirs), "duration_s": profile.duration_s, "passed": report.passed,
                      "tool": report.utilisation()[tool].ratio, "worst": report.worst.describe()},
            "ratio_time": statistics.median(o / t for o, t in zip(ours, theirs))}


def write_report(args, info, results, started, elapsed):
    cmd = ".venv/bin/python benchmarks/drake_comparison.py" + "".join(" " + shlex.quote(a) for a in sys.argv[1:])
    lines = ["# Side by side with Drake: a tool-speed limit on a UR5", "",
             f"Reproduce: `.venv/bin/pip install -e '.[bench]'` then `{cmd}`  ",
             f"Date: {started.isoformat(timespec='seconds')} (run took {elapsed:.0f} s)  ",
             f"Machine: {info['platform']}, Python {info['python']}, {info['cpu']}, {info['cpu_count']} CPUs (load "
             f"average at start {', '.join(f'{x:.2f}' for x in info['load_average'] or ())})  ",
             "Versions: " + ", ".join(f"{k} {v}" for k, v in info["versions"].items()) + f", pathpacer {info['pathpacer']}",
             "", "> **The machine is shared and noisy.** Read the medians and the per-round ratios (the two run "
             "interleaved, so noise hits both alike).", "",
             "## Set-up", "",
             f"- Robot: UR5 (`example-robot-data`'s `{URDF}`), joint velocity and effort limits from the URDF, joint "
             f"acceleration {ACCELERATION:g} rad/s² (illustrative), no friction; the linear speed of frame `{FRAME}` "
             "limited to the speed in the table.",
             "- Path: pathpacer's quintic spline through four waypoints (a sweep across the table), the same spline "
             "object for both (Drake gets it as a `BsplineTrajectory` with the same knots and control points).",
             "- Grid: N + 1 evenly spaced points, the same for both; rest at both ends.",
             "- pathpacer: `pp.plan(path, pp.Limits(acceleration=..., frames=[pp.FrameLimits('tool0', "
             "linear_speed=V)]), robot=ur5, grid=N)`: the max-speed LP with the safe rows, the dense check and its "
             "repairs; its time is the whole `plan`.",
             "- Drake: `Toppra(path, plant, grid)` with `AddJointVelocityLimit`, `AddJointAccelerationLimit`, "
             "`AddJointTorqueLimit` and `AddFrameTranslationalSpeedLimit`, then `SolvePathParameterization()`.",
             "- Both results through pathpacer's dense check (both ends and 10 points inside every interval, and the "
             "peaks between them; 0.1 % tolerance), the tool speed from Pinocchio's kinematics on the motion.", "",
             "| V [m/s] | N | pathpacer [ms] | Drake [ms] | ratio | pathpacer t_T [s] | Drake t_T [s] | rel. diff. | "
             "tool speed / V: pathpacer | tool speed / V: Drake | pathpacer passes | Drake passes |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|"]
    for case in results:
        ours, theirs = case["pathpacer"], case["drake"]
        lines.append(f"| {case['speed']:g} | {case['n']} | {1e3 * ours['time_s']:.2f} | {1e3 * theirs['time_s']:.2f} | "
                     f"{case['ratio_time']:.2f} | {ours['duration_s']:.5f} | {theirs['duration_s']:.5f} | "
                     f"{theirs['duration_s'] / ours['duration_s'] - 1:+.2e} | {100 * ours['tool']:.3f} % | "
                     f"{100 * theirs['tool']:.3f} % | {'yes' if ours['passed'] else 'no'} | "
                     f"{'yes' if theirs['passed'] else 'no'} |")
    lines += ["", "rel. diff.: Drake's duration over pathpacer's, minus one. tool speed / V: the largest tool speed of each "
              "result on the dense check (Pinocchio's kinematics on the motion, between grid points too), over the "
              "limit. Drake imposes its constraints at the grid points only; pathpacer's rows sit between them too.",
              "", "The worst limit of each result on the dense check:", ""]
    for case in results:
        lines.append(f"- V = {case['speed']:g} m/s, N = {case['n']}: pathpacer {case['pathpacer']['worst']}; "
                     f"Drake {case['drake']['worst']}")
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--grids", default="100,1000")
    parser.add_argument("--speeds", default="0.25,1.0", help="tool-speed limits [m/s]")
    parser.add_argument("--out", type=Path, help="write the markdown report here")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    started, t0 = _dt.datetime.now(_dt.timezone.utc), time.perf_counter()
    info = machine(["drake", "pin", "highspy", "numpy"])
    robot, plant = ur5(), drake_plant()
    path = pp.JointPath.from_waypoints(WAYPOINTS)
    trajectory = drake_path(path)
    results = []
    for speed in (float(v) for v in args.speeds.split(",")):
        for n in (int(v) for v in args.grids.split(",")):
            case = one_case(robot, plant, path, trajectory, n, speed, args.repeats)
            results.append(case)
            print(f"V = {speed:g} m/s, N = {n}: pathpacer {1e3 * case['pathpacer']['time_s']:.2f} ms, "
                  f"t_T {case['pathpacer']['duration_s']:.5f} s; Drake {1e3 * case['drake']['time_s']:.2f} ms, "
                  f"t_T {case['drake']['duration_s']:.5f} s; Drake passes the check: {case['drake']['passed']}")
    text = write_report(args, info, results, started, time.perf_counter() - t0)
    if args.out:
        args.out.write_text(text)
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    if not args.out:
        print(text)


if __name__ == "__main__":
    main()
