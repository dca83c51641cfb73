"""Smooth, jerk-limited planning speed: ``linear`` vs ``bspline`` without and with jerk limits.

    .venv/bin/python benchmarks/smooth_speed.py [--repeats 5] [--grids 100,1000] [--random-paths 10]
        [--out docs/benchmarks.md]

For the Racer3 on the smooth 6-DOF joint path of plan_speed.py, per N: median plan time (build, solve,
dense verification included), duration, SCP steps and repair rounds of ``linear``, ``bspline`` without a
jerk limit, and ``bspline`` with the jerk limit at 50 % of the Racer3's illustrative defaults (so that it
binds). The three run interleaved, so machine noise hits them alike. Then the same three cases at N = 100
on ``--random-paths`` seeded random paths (what a user's paths look like more than one hand-made path
does). Rewrites the "smooth_speed" section of ``--out``.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from plan_speed import WAYPOINTS
from report_sections import add_out_arguments, report_file, write_section

import pathpacer as pp

CASES = (("linear", "linear", None),
         ("bspline, no jerk limit", "bspline", pp.Limits(jerk=1e9)),
         ("bspline, jerk 50 % of default", "bspline", pp.Limits(jerk=0.5 * pp.robots.RACER3_JERK_LIMIT)))


def run(grids, repeats):
    robot = pp.robots.racer3(friction=False)
    path = pp.JointPath.from_waypoints(WAYPOINTS)
    rows = []
    for N in grids:
        times = {name: [] for name, _, _ in CASES}
        solve = {name: [] for name, _, _ in CASES}
        last = {}
        for round_index in range(repeats + 1):  # round 0 warms up
            for name, method, limits in CASES:
                started = time.perf_counter()
                result = pp.plan(path, limits, robot=robot, method=method, grid=N)
                elapsed = time.perf_counter() - started
                if round_index:
                    times[name].append(elapsed)
                    solve[name].append(result.solve_time_s)
                last[name] = result
        base = statistics.median(times["linear"])
        for name, _, _ in CASES:
            r = last[name]
            jerk = r.report.utilisation().get("jerk")
            rows.append((N, name, 1e3 * statistics.median(times[name]), statistics.median(times[name]) / base,
                         1e3 * statistics.median(solve[name]), r.solver_iterations, r.duration_s,
                         len(r.scp_history), len(r.report.repairs),
                         f"{100 * jerk.ratio:.2f} % (j{jerk.joint})" if jerk else "–", r.report.passed))
    return rows


def run_random_paths(seeds, repeats, N=100):
    """Per case, over seeded random Racer3 paths (``pathpacer.paths.random_joint_path``): each path's median
    plan time [s], its ratio to ``linear`` on the same path, repair rounds, SCP steps, whether all passed."""
    robot = pp.robots.racer3(friction=False)
    out = {name: {"times": [], "ratios": [], "repairs": 0, "steps": [], "passed": True} for name, _, _ in CASES}
    for seed in seeds:
        path = pp.paths.random_joint_path(robot, seed)
        times, last = {name: [] for name, _, _ in CASES}, {}
        for round_index in range(repeats + 1):  # round 0 warms up
            for name, method, limits in CASES:
                started = time.perf_counter()
                last[name] = pp.plan(path, limits, robot=robot, method=method, grid=N)
                if round_index:
                    times[name].append(time.perf_counter() - started)
        for name, _, _ in CASES:
            result = last[name]
            out[name]["times"].append(statistics.median(times[name]))
            out[name]["ratios"].append(statistics.median(times[name]) / statistics.median(times["linear"]))
            out[name]["repairs"] += len(result.report.repairs)
            out[name]["steps"].append(len(result.scp_history))
            out[name]["passed"] &= result.report.passed
    return out


def report_random(out, seeds, repeats, N=100):
    lines = ["", f"### On {len(seeds)} seeded random paths (N = {N})", "",
             f"`pathpacer.paths.random_joint_path(racer3, seed)` for seeds {seeds[0]}–{seeds[-1]}: quintic splines "
             "through five waypoints drawn in the middle half of each joint's range, the same limits; per path "
             f"the median of {repeats} interleaved plans per case after a warm-up.", "",
             "| case | median over the paths [ms] | fastest – slowest path [ms] | × linear (median over the paths) "
             "| repair rounds (all paths) | SCP steps (median) | check |",
             "|---|---:|---:|---:|---:|---:|---|"]
    for name, r in out.items():
        lines.append(f"| {name} | {1e3 * statistics.median(r['times']):.1f} | {1e3 * min(r['times']):.1f} – "
                     f"{1e3 * max(r['times']):.1f} | {statistics.median(r['ratios']):.2f} | {r['repairs']} | "
                     f"{statistics.median(r['steps']):g} | {'all passed' if r['passed'] else 'FAILED'} |")
    return lines


def report(rows, repeats, command, elapsed, random_lines=()):
    versions = f"numpy {np.__version__}, pathpacer {pp.__version__}"
    lines = ["## Smooth, jerk-limited plans (`bspline`)", "",
             f"Reproduce: `{command}`  ",
             f"Date: {_dt.datetime.now(_dt.timezone.utc).isoformat(timespec='seconds')} (run took {elapsed:.0f} s); "
             f"{platform.platform()}, {platform.processor() or platform.machine()}; {versions}  ",
             f"Median of {repeats} interleaved runs after a warm-up; every plan includes the dense check "
             "(and its repairs); shared machine, so read the medians and the ratios.", "",
             "Racer3 (`racer3(friction=False)`, its own velocity, acceleration and torque limits), the 6-DOF path "
             "of `plan_speed.py`. B-spline z: degree 3, 0.6 N + 1 control points (61 at N = 100), rows at the "
             "grid points and at least three points inside every interval (at most 1/500 of the path apart), "
             "solved by row generation in one live HiGHS model (docs/methods.md).", "",
             "| N | case | median plan [ms] | × linear | of it in HiGHS [ms] | simplex iterations | duration [s] | "
             "SCP steps | repair rounds | jerk use | check |",
             "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for N, name, ms, ratio, solve_ms, iterations, duration, steps, repairs, jerk, passed in rows:
        lines.append(f"| {N} | {name} | {ms:.1f} | {ratio:.2f} | {solve_ms:.1f} | {iterations} | {duration:.6f} | "
                     f"{steps} | {repairs} | {jerk} | {'passed' if passed else 'FAILED'} |")
    lines += ["", "For orientation only (not measured here): the paper took 0.899 s for the jerk-capable B-spline "
              "at N = 100 (MATLAB/MOSEK, i5-9500); the one public jerk-limited peer's sequential LP about 80 ms "
              "at N = 100 and 2.6 s at N = 1000 on this kind of machine. SCP steps count the conservative steps "
              "after the jerk-free start (0: the jerk-free optimum already kept the limit)."]
    return "\n".join(lines + list(random_lines))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--grids", default="100,1000")
    parser.add_argument("--random-paths", type=int, default=10, help="seeded random paths at N = 100 (0: none)")
    add_out_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    rows = run([int(g) for g in args.grids.split(",")], args.repeats)
    seeds = list(range(args.random_paths))
    random_lines = report_random(run_random_paths(seeds, args.repeats), seeds, args.repeats) if seeds else ()
    command = ".venv/bin/python benchmarks/smooth_speed.py" + "".join(" " + a for a in (argv or sys.argv[1:]))
    text = report(rows, args.repeats, command, time.perf_counter() - started, random_lines)
    print(text)
    write_section(report_file(args), "smooth_speed", text)


if __name__ == "__main__":
    main()
