"""The reachability solver (the default for ``linear``) against the exact LP (``solver="highs"``): durations,
∫z, and where the two optima differ.

    .venv/bin/python benchmarks/reachability_vs_lp.py [--paths 10] [--out docs/benchmarks.md]

Plans the paper's four paths (Racer3 with its default friction and limits) and ``--paths`` seeded random
Racer3 paths (``pathpacer.paths.random_joint_path``, seeds 0 …; no friction, torque limits at 40 % of the
efforts) at N = 100, 300 and 1000 with both solvers, each through the whole ``plan`` (rows, repair rounds,
sequential steps for viscous friction, dense check). Reports the relative duration gap (reachability minus
LP), the largest |z difference| and where it sits relative to the nearest joint reversal. Rewrites the
"reachability_vs_lp" section of ``--out``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from report_sections import add_out_arguments, machine, report_file, write_section

import pathpacer as pp
from pathpacer import paths


def cases(n_paths):
    robot, plain = pp.robots.racer3(), pp.robots.racer3(friction=False)
    for name in paths.NAMES:
        yield f"paper path {name}", paths.paper(name), robot, None
    for seed in range(n_paths):
        yield f"random {seed}", paths.random_joint_path(plain, seed), plain, pp.Limits(torque=0.4 * plain.effort_limit)


def nearest_reversal(path, s):
    """Distance in s from ``s`` to the nearest point where some joint reverses (q'_j changes sign)."""
    changes = np.concatenate([path.direction_changes(j) for j in range(path.n_joints)])
    return float(np.min(np.abs(changes - s))) if changes.size else np.inf


def run(n_paths, grids=(100, 300, 1000)):
    rows = []
    for label, path, robot, limits in cases(n_paths):
        for N in grids:
            exact = pp.plan(path, limits, robot=robot, grid=N, solver="highs")
            greedy = pp.plan(path, limits, robot=robot, grid=N)
            gap = greedy.duration_s / exact.duration_s - 1
            integral = float(greedy.profile.delta @ (greedy.z[:-1] + greedy.z[1:]) / 2)
            integral_lp = float(exact.profile.delta @ (exact.z[:-1] + exact.z[1:]) / 2)
            k = int(np.argmax(np.abs(greedy.z - exact.z)))
            rows.append(dict(label=label, N=N, exact=exact.duration_s, greedy=greedy.duration_s, gap=gap,
                             integral_gap=integral / integral_lp - 1, dz=abs(greedy.z[k] - exact.z[k]) / exact.z.max(),
                             reversal=nearest_reversal(path, greedy.grid[k]) * N, passed=greedy.report.passed,
                             worst=greedy.report.worst.ratio - 1,
                             repairs=(len(exact.report.repairs), len(greedy.report.repairs))))
            print(f"{label} N={N}: gap {gap:+.2e}", file=sys.stderr, flush=True)
    return rows


def markdown(rows, n_paths, seconds, command):
    m = machine()
    lines = ["## Reachability (the default for `linear`) against the exact LP (`solver=\"highs\"`)", "",
             f"Reproduce: `{command}`  ", f"Date: {time.strftime('%Y-%m-%dT%H:%M:%S%z')} (run took {seconds:.0f} s); "
             f"{m['platform']}, {m['cpu']}; pathpacer {m['pathpacer']}", "",
             f"The paper's four paths (Racer3, its default friction and limits) and {n_paths} seeded random Racer3 "
             "paths (no friction, torque limits at 40 % of the efforts), each planned whole by both solvers "
             "(rows, repairs, viscous steps, dense check). *gap*: reachability's duration over the LP's, less 1 "
             "(positive: the greedy profile is slower); *∫z gap*: the same for the LP's objective; *largest Δz*: "
             "the largest |z difference| over max z, and its distance from the nearest joint reversal in grid "
             "intervals.", "",
             "| path | N | LP duration [s] | reachability [s] | gap | ∫z gap | largest Δz | from a reversal [intervals] "
             "| check | worst use − 1 | repairs LP / reach. |", "|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---|"]
    for r in rows:
        lines.append(f"| {r['label']} | {r['N']} | {r['exact']:.6f} | {r['greedy']:.6f} | {r['gap']:+.2e} | "
                     f"{r['integral_gap']:+.2e} | {r['dz']:.1e} | {r['reversal']:.1f} | "
                     f"{'passed' if r['passed'] else 'FAILED'} | {r['worst']:+.1e} | {r['repairs'][0]} / {r['repairs'][1]} |")
    lines += ["", "| N | largest gap | median gap | smallest gap |", "|---:|---:|---:|---:|"]
    for N in sorted({r["N"] for r in rows}):
        gaps = [r["gap"] for r in rows if r["N"] == N]
        lines.append(f"| {N} | {max(gaps):+.2e} | {np.median(gaps):+.2e} | {min(gaps):+.2e} |")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--paths", type=int, default=10)
    add_out_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    rows = run(args.paths)
    command = ".venv/bin/python benchmarks/reachability_vs_lp.py" + "".join(" " + a for a in (argv or sys.argv[1:]))
    write_section(report_file(args), "reachability_vs_lp", markdown(rows, args.paths, time.perf_counter() - started, command))


if __name__ == "__main__":
    main()
