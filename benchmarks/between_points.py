"""Limits between grid points: what the rows inside the intervals and the check's peak search buy.

    .venv/bin/python benchmarks/between_points.py [--paths 20] [--out docs/benchmarks.md]

1. Repair rounds and median plan time on ``--paths`` seeded random Racer3 paths
   (``pathpacer.paths.random_joint_path``, seeds 0 …), with the planner's starting rows as they are and
   with earlier choices put back in this process (monkeypatching): ``linear`` with rows at the interval ends
   only (N = 100 and 200), ``linear`` with Coulomb friction but no rows at its reversals, and jerk-limited
   ``bspline`` (jerk 50 % of the defaults) with rows at the nodes and quarter points.
2. The dense check's maximum on the benchmark path and five random paths (jerk-limited ``bspline``,
   N = 100, peaks looked for above 100 %) against the regular check points alone and a 40× denser check.

Rewrites the "between_points" section of ``--out``.
"""

from __future__ import annotations

import argparse
import contextlib
import re
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from plan_speed import WAYPOINTS
from report_sections import add_out_arguments, machine, report_file, write_section

import pathpacer as pp
import pathpacer.planner as planner
from pathpacer.families import BSplineFamily, PiecewiseLinearFamily
from pathpacer.formulations.points import EvaluationPoints

JERK = pp.Limits(jerk=0.5 * pp.robots.RACER3_JERK_LIMIT)


def _ends_only(self, row_rule):
    return EvaluationPoints.for_rule(self.grid.size - 1, row_rule)


def _quarter_points(self, row_rule):
    n = self.grid.size - 1
    nodes = EvaluationPoints.for_rule(n, "nodes", velocity=True)
    inside = np.array([0.25, 0.5, 0.75])
    return nodes.joined(EvaluationPoints(np.repeat(np.arange(n), inside.size), np.tile(inside, n),
                                         np.ones(n * inside.size, dtype=bool)))


@contextlib.contextmanager
def rows(variant):
    saved = (PiecewiseLinearFamily.initial_points, BSplineFamily.initial_points, planner._with_friction_reversals)
    if variant == "interval ends only":
        PiecewiseLinearFamily.initial_points = _ends_only
    elif variant == "nodes and quarter points":
        BSplineFamily.initial_points = _quarter_points
    elif variant == "no rows at reversals":
        planner._with_friction_reversals = lambda points, *args: points
    try:
        yield
    finally:
        PiecewiseLinearFamily.initial_points, BSplineFamily.initial_points, planner._with_friction_reversals = saved


CASES = (("linear", 100, "linear", False, "interval ends only"),
         ("linear", 200, "linear", False, "interval ends only"),
         ("linear, Coulomb friction", 100, "linear", True, "no rows at reversals"),
         ("bspline, jerk 50 %", 100, "bspline", False, "nodes and quarter points"))


def repairs(n_paths):
    """Per case and variant: (label, N, variant, paths, repair rounds, the largest excess [%] a first check
    found, median plan time [ms], all passed). Each
    path is planned with both variants in turn, once to warm up (its friction reversals are found then) and
    once timed."""
    robots = {False: pp.robots.racer3(friction=False), True: pp.robots.racer3()}
    out = []
    for label, N, method, friction, earlier in CASES:
        robot, limits = robots[friction], JERK if method == "bspline" else None
        tally = {v: ([], [0], [True], [0.0]) for v in ("as they are", earlier)}
        for seed in range(n_paths):
            path = pp.paths.random_joint_path(robot, seed)
            for variant, (times, rounds, passed, excess) in tally.items():
                with rows(variant):
                    pp.plan(path, limits, robot=robot, method=method, grid=N)
                    started = time.perf_counter()
                    result = pp.plan(path, limits, robot=robot, method=method, grid=N)
                    times.append(time.perf_counter() - started)
                rounds[0] += len(result.report.repairs)
                passed[0] &= result.report.passed
                if result.report.repairs:  # "round 1: … (100.41 %) at s = …": what the first check found
                    excess[0] = max(excess[0], float(re.search(r"\(([\d.]+) %\)", result.report.repairs[0])[1]) - 100)
        for variant, (times, rounds, passed, excess) in tally.items():
            out.append((label, N, variant, n_paths, rounds[0], excess[0], 1e3 * statistics.median(times), passed[0]))
    return out


def peaks():
    robot = pp.robots.racer3(friction=False)
    named = [("benchmark path", pp.JointPath.from_waypoints(WAYPOINTS))]
    named += [(f"random, seed {seed}", pp.paths.random_joint_path(robot, seed)) for seed in range(5)]
    out = []
    for name, path in named:
        result = pp.plan(path, JERK, robot=robot, method="bspline", grid=100)
        checked = pp.verify(result.path, result.profile, result.limits, robot, repair_above=0.0)
        regular = pp.verify(result.path, result.profile, result.limits, robot, repair_above=10.0)
        fine = pp.verify(result.path, result.profile, result.limits, robot, points_per_interval=400, repair_above=0.0)
        out.append((name, regular.worst.ratio, checked.worst.ratio, fine.worst.ratio, checked.peak_points))
    return out


def report(repair_rows, peak_rows, command, elapsed):
    info = machine()
    lines = ["## Limits between grid points: rows inside the intervals, and the check's peaks", "",
             f"Reproduce: `{command}`  ",
             f"Run took {elapsed:.0f} s; {info['platform']}, {info['cpu']} ({info['cpu_count']} cores). Racer3, its "
             "own limits; plan times include the dense check and its repairs (per path one plan after a warm-up, the "
             "two variants in turn; shared machine: indicative only).", "",
             "| case | N | starting rows | paths | repair rounds | largest excess before a repair | "
             "median plan [ms] | check |",
             "|---|---:|---|---:|---:|---:|---:|---|"]
    for label, N, variant, n, rounds, excess, ms, passed in repair_rows:
        lines.append(f"| {label} | {N} | {variant} | {n} | {rounds} | "
                     f"{f'{excess:.2f} %' if rounds else '–'} | {ms:.1f} | "
                     f"{'all passed' if passed else 'FAILED'} |")
    lines += ["", "The check's maximum (jerk-limited `bspline`, N = 100, peaks looked for above 100 %), against "
              "the regular check points alone and a check with 400 points per interval:", "",
              "| path | regular points | the check | 400 per interval | peak points | missed by the regular points |",
              "|---|---:|---:|---:|---:|---:|"]
    for name, regular, checked, fine, count in peak_rows:
        lines.append(f"| {name} | {regular:.7f} | {checked:.7f} | {fine:.7f} | {count} | "
                     f"{100 * (checked - regular):.4f} % |")
    worst = max(abs(checked - fine) for _, _, checked, fine, _ in peak_rows)
    lines += ["", f"Largest difference between the check and the 400-point check: {worst:.1e}."]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--paths", type=int, default=20)
    add_out_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    repair_rows, peak_rows = repairs(args.paths), peaks()
    command = ".venv/bin/python benchmarks/between_points.py" + "".join(" " + a for a in (argv or sys.argv[1:]))
    text = report(repair_rows, peak_rows, command, time.perf_counter() - started)
    print(text)
    write_section(report_file(args), "between_points", text)


if __name__ == "__main__":
    main()
