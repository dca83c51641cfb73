"""Smooth, jerk-limited planning speed: ``linear`` vs ``bspline`` without and with jerk limits.

    .venv/bin/python benchmarks/smooth_speed.py [--repeats 5] [--grids 100,1000] [--out docs/benchmarks.md]

For the Racer3 on the smooth 6-DOF joint path of plan_speed.py, per N: median plan time (build, solve,
dense verification included), duration, SCP steps and repair rounds of ``linear``, ``bspline`` without a
jerk limit, and ``bspline`` with the jerk limit at 50 % of the Racer3's illustrative defaults (so that it
binds). The three run interleaved, so machine noise hits them alike. Rewrites the "smooth_speed" section
of ``--out``.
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
from report_sections import write_section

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


def report(rows, repeats, command, elapsed):
    versions = f"numpy {np.__version__}, pathpacer {pp.__version__}"
    lines = ["## Smooth, jerk-limited plans (`bspline`)", "",
             f"Reproduce: `{command}`  ",
             f"Date: {_dt.datetime.now(_dt.timezone.utc).isoformat(timespec='seconds')} (run took {elapsed:.0f} s); "
             f"{platform.platform()}, {platform.processor() or platform.machine()}; {versions}  ",
             f"Median of {repeats} interleaved runs after a warm-up; every plan includes the dense check "
             "(and its repairs); shared machine, so read the medians and the ratios.", "",
             "Racer3 (`racer3(friction=False)`, its own velocity, acceleration and torque limits), the 6-DOF path "
             "of `plan_speed.py`. B-spline z: degree 3, 0.6 N + 1 control points (61 at N = 100), rows at the "
             "grid points and the quarter points of every interval, solved by row generation in one live HiGHS "
             "model (docs/methods.md).", "",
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
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--grids", default="100,1000")
    parser.add_argument("--out", default="docs/benchmarks.md")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    rows = run([int(g) for g in args.grids.split(",")], args.repeats)
    command = ".venv/bin/python benchmarks/smooth_speed.py" + "".join(" " + a for a in (argv or sys.argv[1:]))
    text = report(rows, args.repeats, command, time.perf_counter() - started)
    print(text)
    write_section(Path(args.out), "smooth_speed", text)


if __name__ == "__main__":
    main()
