"""Plan speed of this tree against an earlier revision, measured side by side.

    .venv/bin/python benchmarks/compare_revisions.py --base 04f8524 [--grids 100,1000] [--repeats 11]
        [--rounds 3] [--out docs/benchmarks.md]

Checks ``--base`` out into a temporary git worktree and alternates subprocess runs of the two trees (base,
this tree, base, …, ``--rounds`` each); every run plans, on the Racer3 with ``linear`` and with jerk-limited
``bspline`` (jerk 50 % of the defaults), the plan_speed.py path and five seeded random paths (the recipe of
``pathpacer.paths.random_joint_path``; a random-path case's time is the mean plan time over the five), one
warm-up and ``--repeats`` timed plans per case. Reports the median over the runs of their median plan times,
and base ÷ this tree: the machine's noise hits both trees alike. Rewrites the "revision_comparison" section of ``--out``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from report_sections import add_out_arguments, machine, report_file, write_section

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

RUNNER = r"""
import json, statistics, sys, time
import numpy as np
tree, grids, repeats = sys.argv[1], [int(g) for g in sys.argv[2].split(",")], int(sys.argv[3])
sys.path[:0] = [tree + "/src", tree + "/benchmarks"]
from plan_speed import WAYPOINTS
import pathpacer as pp
robot = pp.robots.racer3(friction=False)
bench = [pp.JointPath.from_waypoints(WAYPOINTS)]
# the recipe of pathpacer.paths.random_joint_path, written out: an earlier revision may not have it
middle = 0.5 * (robot.position_lower + robot.position_upper)
half = np.minimum(0.25 * (robot.position_upper - robot.position_lower), 2.0)
randoms = [pp.JointPath.from_waypoints(middle + half * np.random.default_rng(seed).uniform(-1, 1, size=(5, 6)))
           for seed in range(5)]
jerk = pp.Limits(jerk=0.5 * pp.robots.RACER3_JERK_LIMIT)
cases = {"linear": ("linear", None, bench), "bspline, jerk 50 %": ("bspline", jerk, bench),
         "linear, 5 random paths": ("linear", None, randoms),
         "bspline, jerk 50 %, 5 random paths": ("bspline", jerk, randoms)}
out = {}
for N in grids:
    for name, (method, limits, paths) in cases.items():
        for path in paths:
            pp.plan(path, limits, robot=robot, method=method, grid=N)
        times = []
        for _ in range(repeats):
            started = time.perf_counter()
            results = [pp.plan(path, limits, robot=robot, method=method, grid=N) for path in paths]
            times.append((time.perf_counter() - started) / len(paths))
        out[f"{N}|{name}"] = [statistics.median(times), results[0].duration_s]
print(json.dumps(out))
"""


def run_tree(tree: Path, grids: str, repeats: int) -> dict:
    done = subprocess.run([sys.executable, "-c", RUNNER, str(tree), grids, str(repeats)], check=True,
                          capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--base", required=True, help="git revision to compare against")
    parser.add_argument("--grids", default="100,1000")
    parser.add_argument("--repeats", type=int, default=11)
    parser.add_argument("--rounds", type=int, default=3)
    add_out_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    base_commit = subprocess.run(["git", "rev-parse", "--short", args.base], cwd=ROOT, check=True,
                                 capture_output=True, text=True).stdout.strip()
    head_commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, check=True,
                                 capture_output=True, text=True).stdout.strip()
    info = machine()
    runs = {"base": [], "this": []}
    with tempfile.TemporaryDirectory() as scratch:
        worktree = Path(scratch) / "base"
        subprocess.run(["git", "worktree", "add", "--detach", str(worktree), base_commit], cwd=ROOT, check=True,
                       capture_output=True)
        try:
            for _ in range(args.rounds):
                runs["base"].append(run_tree(worktree, args.grids, args.repeats))
                runs["this"].append(run_tree(ROOT, args.grids, args.repeats))
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(worktree)], cwd=ROOT, capture_output=True)
    command = ".venv/bin/python benchmarks/compare_revisions.py" + "".join(" " + a for a in (argv or sys.argv[1:]))
    lines = ["## This tree against an earlier revision", "",
             f"Reproduce: `{command}`  ",
             f"Base {base_commit} against {head_commit} (with any uncommitted changes); run took "
             f"{time.perf_counter() - started:.0f} s. {args.rounds} alternating runs per tree, each the median "
             f"of {args.repeats} plans after a warm-up; the table gives the median of those medians.  ",
             f"{info['platform']}, {info['cpu']} ({info['cpu_count']} cores), load average at the start "
             f"{', '.join(f'{x:.2f}' for x in info['load_average'] or ())}.", "",
             "| N | case | base [ms] | this tree [ms] | base ÷ this | duration base [s] (first path) | duration this [s] |",
             "|---:|---|---:|---:|---:|---:|---:|"]
    for key in runs["this"][0]:
        N, name = key.split("|")
        base = statistics.median(r[key][0] for r in runs["base"])
        this = statistics.median(r[key][0] for r in runs["this"])
        lines.append(f"| {N} | {name} | {1e3 * base:.1f} | {1e3 * this:.1f} | {base / this:.2f} | "
                     f"{runs['base'][0][key][1]:.6f} | {runs['this'][0][key][1]:.6f} |")
    text = "\n".join(lines)
    print(text)
    write_section(report_file(args), "revision_comparison", text)


if __name__ == "__main__":
    main()
