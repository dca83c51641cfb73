"""How dense must the dense check be? Its maximum against a 40× denser check, on seeded random paths.

    .venv/bin/python benchmarks/check_density.py [--paths 5] [--out docs/benchmarks.md]

For each grid size N (50 … 2000) and ``--paths`` seeded random Racer3 paths (``pathpacer.paths.random_joint_path``,
seeds 0 …; the Racer3 with its default friction and its own limits), plans ``linear`` (the default; and
``bspline`` with jerk limits at 50 % of the Racer3's defaults, N = 50 … 500), then checks
the plan with P points inside every interval (P = 1, 2, 3, 5, 10) and with 40 (P + 1) − 1 (40× as many points per interval), both with their
peak search, and reports the largest relative difference of the check's
maximum (over all limits and joints) and of every limit and joint's maximum above 99 % use. Rewrites the
"check_density" section of ``--out``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from report_sections import machine, write_section

import pathpacer as pp
from pathpacer.verify import DenseCheck

GRIDS = (50, 100, 200, 500, 1000, 2000)
BSPLINE_GRIDS = (50, 100, 200, 500)
JERK = pp.Limits(jerk=0.5 * pp.robots.RACER3_JERK_LIMIT)  # jerk-limited B-spline plans
DENSITIES = (1, 2, 3, 5, 10)


def maxima(report):
    return {(c.limit, c.joint): c.ratio for c in report.checks}


def run(n_paths):
    robot = pp.robots.racer3()
    rows = []
    for method, grids, limits in (("linear", GRIDS, None), ("bspline", BSPLINE_GRIDS, JERK)):
        rows += run_method(robot, method, grids, limits, n_paths)
    return rows


def run_method(robot, method, grids, limits, n_paths):
    rows = []
    for N in grids:
        for seed in range(n_paths):
            path = pp.paths.random_joint_path(robot, seed)
            result = pp.plan(path, limits, robot=robot, grid=N, method=method)
            for P in DENSITIES:
                coarse = DenseCheck(result.path, result.profile.grid, result.limits, robot, P)(result.profile)
                fine = DenseCheck(result.path, result.profile.grid, result.limits, robot, 40 * (P + 1) - 1)(result.profile)
                a, b = maxima(coarse), maxima(fine)
                worst = abs(coarse.worst.ratio - fine.worst.ratio) / fine.worst.ratio
                binding = [abs(a[key] - b[key]) / b[key] for key in b if b[key] > 0.99]
                rows.append(dict(method=method, N=N, seed=seed, P=P, worst=worst, binding=max(binding, default=0.0),
                                 points=coarse.n_points))
            print(f"{method} N={N} seed={seed}", file=sys.stderr, flush=True)
    return rows


def markdown(rows, n_paths, seconds, command):
    m = machine()
    lines = ["## How dense the dense check must be (`check_density.py`)", "", f"Reproduce: `{command}`  ",
             f"Date: {time.strftime('%Y-%m-%dT%H:%M:%S%z')} (run took {seconds:.0f} s); {m['platform']}; "
             f"pathpacer {m['pathpacer']}", "",
             f"{n_paths} seeded random Racer3 paths (default friction and limits), each planned `linear` (and `bspline` with "
             "jerk limits at 50 % of the defaults) at N; the plan "
             "checked with P points inside every interval and with 40× as many, both with the peak search. "
             "*max*: the largest relative difference of the check's maximum over all limits and joints; "
             "*binding*: of each limit and joint's maximum where that is above 99 %.", "",
             "| method | N | " + " | ".join(f"P = {P}: max / binding" for P in DENSITIES) + " |",
             "|---|---:|" + "---:|" * len(DENSITIES)]
    for method, N in dict.fromkeys((r["method"], r["N"]) for r in rows):
        cells = []
        for P in DENSITIES:
            mine = [r for r in rows if r["method"] == method and r["N"] == N and r["P"] == P]
            cells.append(f"{max(r['worst'] for r in mine):.1e} / {max(r['binding'] for r in mine):.1e}")
        lines.append(f"| {method} | {N} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--paths", type=int, default=5)
    parser.add_argument("--out", default="docs/benchmarks.md")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    rows = run(args.paths)
    command = ".venv/bin/python benchmarks/check_density.py" + "".join(" " + a for a in (argv or sys.argv[1:]))
    write_section(Path(args.out), "check_density", markdown(rows, args.paths, time.perf_counter() - started, command))


if __name__ == "__main__":
    main()
