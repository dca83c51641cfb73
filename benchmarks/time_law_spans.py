"""How many Gauss–Legendre spans per grid interval the B-spline time law needs: the duration of bspline plans
with 1, 2, 4 and 8 spans against 16, on the Racer3 through examples/waypoints.csv and ten seeded random paths.

    .venv/bin/python benchmarks/time_law_spans.py

Prints the largest relative difference of each count from 16 spans (docs/methods.md quotes it).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import pathpacer as pp
from pathpacer.profiles import BSplineProfile

ROOT = Path(__file__).resolve().parents[1]


def main():
    robot = pp.robots.racer3()
    waypoints = np.loadtxt(ROOT / "examples" / "waypoints.csv", delimiter=",", skiprows=2)
    paths = [pp.JointPath.from_waypoints(waypoints)] + [pp.paths.random_joint_path(robot, seed) for seed in range(10)]
    worst = {spans: 0.0 for spans in (1, 2, 4, 8)}
    for path in paths:
        profile = pp.plan(path, robot=robot, method="bspline", grid=100).profile
        reference = BSplineProfile(profile.basis, profile.p, profile.grid, 16).duration_s
        for spans in worst:
            duration = BSplineProfile(profile.basis, profile.p, profile.grid, spans).duration_s
            worst[spans] = max(worst[spans], abs(duration / reference - 1))
    print("| spans per interval | largest relative difference of the duration from 16 spans |")
    print("|---:|---:|")
    for spans, difference in worst.items():
        print(f"| {spans} | {difference:.1e} |")


if __name__ == "__main__":
    main()
