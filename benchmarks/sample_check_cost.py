"""What `pathpacer plan` spends after planning: sampling, the check of the samples it writes, writing the CSV.

    .venv/bin/python benchmarks/sample_check_cost.py [--base b3eefc1] [--seeds 4] [--repeats 5] [--rounds 3]
        [--out docs/benchmarks.md]

On the Racer3 with its limits, the path of examples/waypoints.csv and ``--seeds`` seeded random paths
(``pathpacer.paths.random_joint_path``, 6 waypoints), each planned ``linear`` and jerk-limited ``bspline`` (jerk
50 % of the default) at N = 100, then sampled at 1 kHz and 100 Hz, checked (``check.check_plan_samples``, what
`plan` runs before it writes) and written as CSV: medians over the paths of each step's median of ``--repeats``.
With ``--base REV`` the sampling is also timed in that revision (a temporary git worktree, the same plans in
subprocesses alternating with this tree's, ``--rounds`` each): base ÷ this tree, side by side on the noisy
machine. Rewrites the "sample_check_cost" section of ``--out``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from report_sections import add_out_arguments, machine, report_file, write_section

ROOT = Path(__file__).resolve().parent.parent

# one run in one tree: per (method, rate) the median over the paths of the median times [s] of each step
RUNNER = r"""
import json, statistics, sys, tempfile, time
from pathlib import Path
import numpy as np
tree, seeds, repeats, full = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4] == "full"
sys.path.insert(0, tree + "/src")
import pathpacer as pp
robot = pp.robots.racer3()
rows = [l for l in Path(tree, "examples/waypoints.csv").read_text().splitlines() if l and l[0] in "-0123456789"]
paths = [pp.JointPath.from_waypoints(np.array([[float(x) for x in l.split(",")] for l in rows]))]
paths += [pp.paths.random_joint_path(robot, seed, 6) for seed in range(seeds)]
jerk = pp.Limits(jerk=0.5 * pp.robots.RACER3_JERK_LIMIT)
out = {}
folder = Path(tempfile.mkdtemp())
for method, limits in (("linear", None), ("bspline", jerk)):
    for dt in (1e-3, 1e-2):
        steps = {}
        for path in paths:
            times = {}
            for _ in range(repeats):
                t0 = time.perf_counter(); result = pp.plan(path, limits, robot=robot, method=method, grid=100)
                t1 = time.perf_counter(); samples = result.sample(dt); t2 = time.perf_counter()
                measured = {"plan": t1 - t0, "sample": t2 - t1}
                if full:
                    from pathpacer.check import check_plan_samples, passed
                    t3 = time.perf_counter(); ok = passed(check_plan_samples(result, samples))
                    t4 = time.perf_counter(); samples.save(folder / "t.csv"); t5 = time.perf_counter()
                    assert ok
                    measured.update(check=t4 - t3, write=t5 - t4)
                for k, v in measured.items():
                    times.setdefault(k, []).append(v)
            for k, v in times.items():
                steps.setdefault(k, []).append(statistics.median(v))
            steps.setdefault("samples", []).append(samples.t.size)
        out[f"{method} {dt:g}"] = {k: statistics.median(v) for k, v in steps.items()}
print(json.dumps(out))
"""


def run(tree: Path, seeds: int, repeats: int, full: bool) -> dict:
    done = subprocess.run([sys.executable, "-c", RUNNER, str(tree), str(seeds), str(repeats),
                           "full" if full else "sample"], capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--base", help="an earlier revision whose sampling to time side by side")
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--rounds", type=int, default=3)
    add_out_arguments(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    base_tree = None
    if args.base:
        base_tree = Path(tempfile.mkdtemp()) / "base"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(base_tree), args.base],
                       check=True, capture_output=True)
        shutil.copy(ROOT / "src/pathpacer/_core.abi3.so", base_tree / "src/pathpacer/")  # the compiled core
    ours, theirs = [], []
    try:
        for _ in range(args.rounds if base_tree else 1):
            if base_tree:
                theirs.append(run(base_tree, args.seeds, args.repeats, False))
            ours.append(run(ROOT, args.seeds, args.repeats, True))
    finally:
        if base_tree:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base_tree)], check=True)
    median = lambda runs, case, step: statistics.median(r[case][step] for r in runs)  # noqa: E731
    m = machine()
    command = "benchmarks/sample_check_cost.py " + " ".join(sys.argv[1:])
    lines = ["## After planning: sampling, the check of the samples, writing (`sample_check_cost.py`)", "",
             f"Reproduce: `.venv/bin/python {command}`  ",
             f"Date: {time.strftime('%Y-%m-%dT%H:%M:%S%z')} (run took {time.perf_counter() - started:.0f} s); "
             f"{m['platform']}; pathpacer {m['pathpacer']}", "",
             f"The Racer3 with its limits, the path of examples/waypoints.csv and {args.seeds} random paths, N = 100 "
             "(`bspline`: jerk 50 % of the default); medians over the paths of the median of "
             f"{args.repeats}, over {len(ours)} run(s). *check* is `check.check_plan_samples`, what `pathpacer plan` "
             "runs on the samples before it writes them.", "",
             "| method | step [s] | samples | plan [ms] | sample [ms] | check [ms] | write CSV [ms] | check ÷ (plan + "
             "sample + write) |" + (f" sample at {args.base} [ms] | ÷ this tree |" if base_tree else ""),
             "|---|---|---|---|---|---|---|---|" + ("---|---|" if base_tree else "")]
    for case in ours[0]:
        method, dt = case.split()
        plan, sample, check, write = (1e3 * median(ours, case, k) for k in ("plan", "sample", "check", "write"))
        row = (f"| {method} | {dt} | {median(ours, case, 'samples'):.0f} | {plan:.1f} | {sample:.1f} | {check:.1f} | "
               f"{write:.1f} | {check / (plan + sample + write):.1%} |")
        if base_tree:
            before = 1e3 * median(theirs, case, "sample")
            row += f" {before:.1f} | {before / sample:.1f} |"
        lines.append(row)
    text = "\n".join(lines) + "\n"
    print(text)
    out = report_file(args)
    write_section(out, "sample_check_cost", text)
    print(f"wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
