"""Plan times and durations on the arms of example-robot-data (tests/arms.py FAST: one arm per robot), from the
unmodified URDFs with the arm's joints chosen by name, the rest locked, and acceleration limits of 4 × the URDF
velocity limit per second (as tests/test_real_robots.py), on the same quiet paths; linear and B-spline z at
N = 100, medians of 5 plans, dense check included. Writes docs/real-robots.md.

    .venv/bin/python benchmarks/real_robots.py
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

import pathpacer as pp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from arms import FAST  # noqa: E402
from test_real_robots import ACCELERATION_PER_VELOCITY, quiet_waypoints  # noqa: E402

REPEATS = 5


def median_plan(path, limits, robot, method):
    times, result = [], None
    for _ in range(REPEATS):
        started = time.perf_counter()
        result = pp.plan(path, limits, robot=robot, method=method, grid=100)
        times.append(time.perf_counter() - started)
    return statistics.median(times), result


def main(out=ROOT / "docs" / "real-robots.md"):
    rows = []
    for case, urdf, joints in FAST:
        started = time.perf_counter()
        robot = pp.Robot.from_urdf(pp.robots.example_robot_data(urdf), joints=joints)
        load_s = time.perf_counter() - started
        velocity = np.where(np.isfinite(robot.velocity_limit), robot.velocity_limit, 2.0)
        limits = pp.Limits(acceleration=ACCELERATION_PER_VELOCITY * velocity)
        path = pp.JointPath.from_waypoints(quiet_waypoints(robot, seed=len(case)), shape="monotone")
        linear_s, linear = median_plan(path, limits, robot, "linear")
        smooth_s, smooth = median_plan(path, limits, robot, "bspline")
        binding = ", ".join(name for name, c in linear.report.utilisation().items() if c.ratio > 0.99)
        rows.append((case, robot.n_joints, len(robot.locked), 1e3 * load_s, 1e3 * linear_s, 1e3 * smooth_s,
                     linear.duration_s, smooth.duration_s, binding))
        print(case, f"{1e3 * linear_s:.1f} ms", f"{1e3 * smooth_s:.1f} ms", flush=True)
    lines = ["# Plans on the arms of example-robot-data", "",
             "Made by `.venv/bin/python benchmarks/real_robots.py` (a shared 2-core machine: medians of "
             f"{REPEATS} plans, dense check included; compare the columns side by side, not across runs).",
             "Unmodified URDFs, the arm's joints planned and every other joint locked; acceleration limits 4 × the "
             "URDF velocity limit per second; the seeded quiet paths of tests/test_real_robots.py (monotone shape, "
             "4 waypoints); N = 100.", "",
             "| arm | planned | locked | load [ms] | linear [ms] | bspline [ms] | duration linear [s] | "
             "duration bspline [s] | binding (linear, > 99 %) |", "|---|---|---|---|---|---|---|---|---|"]
    for case, n, locked, load_ms, linear_ms, smooth_ms, t_lin, t_smooth, binding in rows:
        lines.append(f"| {case} | {n} | {locked} | {load_ms:.0f} | {linear_ms:.1f} | {smooth_ms:.1f} | {t_lin:.4f} | "
                     f"{t_smooth:.4f} | {binding} |")
    ratio = statistics.median(r[5] / r[4] for r in rows)
    lines += ["", f"Median ratio bspline / linear plan time over the {len(rows)} arms: {ratio:.2f}."]
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
