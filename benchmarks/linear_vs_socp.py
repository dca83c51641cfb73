"""linear against socp on coarse grids: how far the two optima drift apart, and what makes linear slower.

    .venv/bin/python benchmarks/linear_vs_socp.py [--paths 20]

On ``--paths`` seeded random Racer3 paths (``pathpacer.paths.random_joint_path``, default limits) at N = 20, 50,
100 and 200: the duration of ``linear`` over that of ``socp`` (same rows: the safe rule), and of ``linear`` with
the rows inside the intervals left out (``row_rule="midpoint"`` is the paper's; here the inner rows are removed
by planning with the rows at the interval ends only) and the repair rounds each needed. Prints medians and
maxima of the ratios.
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np

import pathpacer as pp
from pathpacer.families import PiecewiseLinearFamily
from pathpacer.formulations.points import EvaluationPoints


def _ends_only(self, row_rule):
    return EvaluationPoints.for_rule(self.grid.size - 1, row_rule)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--paths", type=int, default=20)
    args = parser.parse_args()
    robot = pp.robots.racer3()
    print("| N | linear / socp, median | max | pairs > 0.1 % | linear without inner rows / socp, median | max "
          "| repair rounds linear / socp |")
    print("|---|---|---|---|---|---|---|")
    inner = PiecewiseLinearFamily.initial_points
    for N in (20, 50, 100, 200):
        ratios, bare, repairs = [], [], [0, 0]
        for seed in range(args.paths):
            path = pp.paths.random_joint_path(robot, seed)
            linear = pp.plan(path, robot=robot, method="linear", grid=N)
            socp = pp.plan(path, robot=robot, method="socp", grid=N)
            PiecewiseLinearFamily.initial_points = _ends_only
            try:
                ends = pp.plan(path, robot=robot, method="linear", grid=N)
            finally:
                PiecewiseLinearFamily.initial_points = inner
            ratios.append(linear.duration_s / socp.duration_s)
            bare.append(ends.duration_s / socp.duration_s)
            repairs[0] += len(linear.report.repairs)
            repairs[1] += len(socp.report.repairs)
        over = sum(r > 1.001 for r in ratios)
        print(f"| {N} | {statistics.median(ratios):.5f} | {max(ratios):.5f} | {over} of {len(ratios)} | "
              f"{statistics.median(bare):.5f} | {max(bare):.5f} | {repairs[0]} / {repairs[1]} |")


if __name__ == "__main__":
    main()
