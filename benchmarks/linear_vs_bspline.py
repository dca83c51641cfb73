"""Why B-spline plans come out shorter than linear ones on the arms of example-robot-data (tests/arms.py FAST, the
quiet paths and acceleration limits of benchmarks/real_robots.py): per arm at N = 100 the durations of the
linear method with its default greedy solver, with the exact LP (HiGHS), the SOCP and the B-spline method;
then, on three arms, the linear and B-spline durations as the grid is refined.

    .venv/bin/python benchmarks/linear_vs_bspline.py [--arms 22] [--grids 100,200,400,800,1600,3200]

Prints markdown tables (docs/methods.md, "Why a B-spline plan is shorter", quotes them).
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

import numpy as np

import pathpacer as pp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from arms import FAST  # noqa: E402
from test_real_robots import ACCELERATION_PER_VELOCITY, quiet_waypoints  # noqa: E402


def problem(case, urdf, joints):
    robot = pp.Robot.from_urdf(pp.robots.example_robot_data(urdf), joints=joints)
    velocity = np.where(np.isfinite(robot.velocity_limit), robot.velocity_limit, 2.0)
    limits = pp.Limits(acceleration=ACCELERATION_PER_VELOCITY * velocity)
    path = pp.JointPath.from_waypoints(quiet_waypoints(robot, seed=len(case)), shape="monotone")
    return robot, limits, path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--arms", type=int, default=len(FAST))
    parser.add_argument("--grids", default="100,200,400,800,1600,3200")
    args = parser.parse_args(argv)
    print("| arm | linear (greedy) [s] | linear (HiGHS) [s] | socp [s] | bspline [s] | greedy / LP − 1 | "
          "socp / LP − 1 | bspline / LP − 1 |\n|---|---:|---:|---:|---:|---:|---:|---:|")
    ratios = []
    for case, urdf, joints in FAST[:args.arms]:
        robot, limits, path = problem(case, urdf, joints)
        d = {label: pp.plan(path, limits, robot=robot, grid=100, **options).duration_s for label, options in
             (("greedy", {}), ("highs", {"solver": "highs"}), ("socp", {"method": "socp"}),
              ("bspline", {"method": "bspline"}))}
        ratio = [d["greedy"] / d["highs"] - 1, d["socp"] / d["highs"] - 1, d["bspline"] / d["highs"] - 1]
        ratios.append(ratio)
        print(f"| {case} | {d['greedy']:.5f} | {d['highs']:.5f} | {d['socp']:.5f} | {d['bspline']:.5f} | "
              + " | ".join(f"{r:.2e}" for r in ratio) + " |", flush=True)
    medians = [statistics.median(column) for column in zip(*ratios)]
    print("| median | | | | | " + " | ".join(f"{m:.2e}" for m in medians) + " |\n")
    grids = [int(g) for g in args.grids.split(",")]
    print("| arm | method | " + " | ".join(f"N = {g}" for g in grids) + " | limit (2 d(N) − d(N/2)) |\n|---|---|"
          + "---:|" * (len(grids) + 1))
    for case, urdf, joints in FAST[:3]:
        robot, limits, path = problem(case, urdf, joints)
        linear = [pp.plan(path, limits, robot=robot, grid=g).duration_s for g in grids]
        smooth = [pp.plan(path, limits, robot=robot, grid=g, method="bspline").duration_s for g in grids[:3]]
        print(f"| {case} | linear | " + " | ".join(f"{d:.6f}" for d in linear)
              + f" | {2 * linear[-1] - linear[-2]:.6f} |")
        print(f"| {case} | bspline | " + " | ".join(f"{d:.6f}" for d in smooth) + " |" * (len(grids) - 2), flush=True)


if __name__ == "__main__":
    main()
