"""What each piece of the live-LP row generation buys: the planner with one piece switched off at a time.

    .venv/bin/python benchmarks/row_generation_ablation.py [--repeats 7] [--out docs/benchmarks.md]

On the Racer3 path of plan_speed.py, per variant: median plan time (dense check included), HiGHS time,
HiGHS solves, simplex iterations, repair rounds and duration, for the jerk-limited `bspline` (jerk 50 % of
the defaults) at N = 100 and 1000 and for `linear` (without and with the Racer3's viscous friction). Variants
are made by switching pieces off in this process (monkeypatching), all run interleaved:

- start basis off: no guessed basis from the velocity-cap profile (`_start_from_the_velocity_caps`);
- fronts off: no rows held ahead of a moving front (FRONT_BELOW = 0);
- coarse start off: the sequential scheme's start solved on every point;
- midpoint rows: B-spline rows at the nodes and interval midpoints only (instead of points at most 1/500 of the
  path apart);
- all rows held: every row in the model from the first solve (ESCALATE_AFTER = 0), i.e. the whole LP kept live.

Also: simplex iterations with and without the start basis over 50 plans (10 seeded random Racer3 paths ×
21, 41, 61, 81, 101 control points, N = 100); the sequential scheme's duration changes step by step when its
stopping rule is not allowed to stop early; durations with 1, 2, 4, 8 Gauss spans per interval; and a chain
of rows (a 1-DOF bang-bang path), row generation's worst case.
Rewrites the "row_generation" section of ``--out``.
"""

from __future__ import annotations

import argparse
import contextlib
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from plan_speed import WAYPOINTS
from report_sections import add_out_arguments, machine, report_file, write_section

import pathpacer as pp
import pathpacer.row_generation as row_generation
from pathpacer.families import BSplineFamily
from pathpacer.formulations.points import EvaluationPoints
from pathpacer.profiles import BSplineProfile
from pathpacer.solvers.highs import LiveLp

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from paths import random_racer3_path  # noqa: E402  (the tests' seeded random paths)

JERK = pp.Limits(jerk=0.5 * pp.robots.RACER3_JERK_LIMIT)


class _Solves:
    """Counts LiveLp solves (HiGHS runs)."""

    count = 0

    def __enter__(self):
        self.original = LiveLp.solve
        counter = self

        def counted(lp):
            counter.count += 1
            return counter.original(lp)

        LiveLp.solve = counted
        return self

    def __exit__(self, *exc):
        LiveLp.solve = self.original


def _midpoint_rows(self, row_rule):
    n = self.grid.size - 1
    nodes = EvaluationPoints.for_rule(n, "nodes", velocity=True)
    return EvaluationPoints(np.concatenate([nodes.k, np.arange(n)]), np.concatenate([nodes.theta, np.full(n, 0.5)]),
                            np.ones(nodes.count + n, dtype=bool))


@contextlib.contextmanager
def variant(name):
    saved = (row_generation.RowGeneration._start_from_the_velocity_caps, row_generation.FRONT_BELOW,
             row_generation.ESCALATE_AFTER, BSplineFamily.coarse_start, BSplineFamily.initial_points)
    if name == "start basis off":
        row_generation.RowGeneration._start_from_the_velocity_caps = lambda self, batch: None
    elif name == "fronts off":
        row_generation.FRONT_BELOW = 0.0
    elif name == "coarse start off":
        BSplineFamily.coarse_start = False
    elif name == "midpoint rows":
        BSplineFamily.initial_points = _midpoint_rows
    elif name == "all rows held":
        row_generation.ESCALATE_AFTER = 0
    try:
        yield
    finally:
        (row_generation.RowGeneration._start_from_the_velocity_caps, row_generation.FRONT_BELOW,
         row_generation.ESCALATE_AFTER, BSplineFamily.coarse_start, BSplineFamily.initial_points) = saved


CASES = (
    ("bspline, jerk 50 %", 100, "bspline", False,
     ("full", "start basis off", "fronts off", "coarse start off", "midpoint rows", "all rows held")),
    ("bspline, jerk 50 %", 1000, "bspline", False, ("full", "start basis off", "fronts off", "all rows held")),
    ("linear", 100, "linear", False, ("full", "fronts off", "all rows held")),
    ("linear", 1000, "linear", False, ("full", "fronts off", "all rows held")),
    ("linear, viscous friction", 100, "linear", True, ("full", "all rows held")),
    ("linear, viscous friction", 1000, "linear", True, ("full", "all rows held")),
)


def time_cases(repeats):
    path = pp.JointPath.from_waypoints(WAYPOINTS)
    robots = {False: pp.robots.racer3(friction=False), True: pp.robots.racer3()}
    rows = []
    for label, N, method, friction, variants in CASES:
        limits = JERK if method == "bspline" else None
        times = {v: [] for v in variants}
        last = {}
        for round_index in range(repeats + 1 if N <= 100 else max(2, repeats // 2) + 1):
            for v in variants:
                with variant(v), _Solves() as solves:
                    started = time.perf_counter()
                    result = pp.plan(path, limits, robot=robots[friction], method=method, grid=N, solver="highs")
                    elapsed = time.perf_counter() - started
                if round_index:
                    times[v].append((elapsed, result.solve_time_s))
                last[v] = (result, solves.count)
        for v in variants:
            result, solves = last[v]
            rows.append((label, N, v, 1e3 * statistics.median(t for t, _ in times[v]),
                         1e3 * statistics.median(s for _, s in times[v]), solves, result.solver_iterations,
                         len(result.report.repairs), result.duration_s,
                         result.report.repairs[0].split(";")[0] if result.report.repairs else ""))
    return rows


def chain(repeats):
    """A 1-DOF bang-bang path at N = 401 (`linear`): each row breaks only once its neighbour holds."""
    path = pp.JointPath.from_waypoints([[0.0], [0.5]])
    limits = pp.Limits(velocity=2.0, acceleration=2.0)
    out = {}
    for name in ("full", "all rows held"):
        with variant(name):
            pp.plan(path, limits, grid=401, solver="highs")
            out[name] = 1e3 * statistics.median(_timed(lambda: pp.plan(path, limits, grid=401, solver="highs"))
                                                for _ in range(repeats))
    return out


def _timed(run):
    started = time.perf_counter()
    run()
    return time.perf_counter() - started


def start_basis_sweep():
    robot = pp.robots.racer3(friction=False)
    totals = {}
    for name in ("full", "start basis off"):
        total = 0
        with variant(name):
            for seed in range(10):
                path = random_racer3_path(seed)
                for control_points in (21, 41, 61, 81, 101):
                    total += pp.plan(path, JERK, robot=robot, method="bspline", grid=100,
                                     control_points=control_points).solver_iterations
        totals[name] = total
    return totals


def scp_changes():
    """Relative duration change of each step of the sequential scheme, not allowed to stop before 1e-15."""
    from dataclasses import replace
    robot = pp.robots.racer3(friction=False)
    saved = pp.solvers.BACKENDS["highs"]
    pp.solvers.BACKENDS["highs"] = replace(saved, precision=0.0)  # else the scheme settles at 1e-9
    try:
        result = pp.plan(pp.JointPath.from_waypoints(WAYPOINTS), JERK, robot=robot, method="bspline", grid=100,
                         scp_tolerance=1e-15)
    finally:
        pp.solvers.BACKENDS["highs"] = saved
    d = [h.duration_s for h in result.scp_history]
    return [abs(b - a) / b for a, b in zip(d, d[1:])]


def span_agreement():
    robot = pp.robots.racer3(friction=False)
    worst = 0.0
    for path in [pp.JointPath.from_waypoints(WAYPOINTS)] + [random_racer3_path(seed) for seed in (1, 2, 3)]:
        r = pp.plan(path, JERK, robot=robot, method="bspline", grid=100)
        durations = [BSplineProfile(r.profile.basis, r.profile.p, r.profile.grid, spans_per_interval=k).duration_s
                     for k in (1, 2, 4, 8)]
        worst = max(worst, max(abs(d - durations[-1]) / durations[-1] for d in durations))
    return worst


def report(rows, totals, changes, spans, chained, repeats, command, elapsed, info):
    lines = ["## What row generation's pieces buy (`row_generation.py`)", "",
             f"Reproduce: `{command}`  ",
             f"Run took {elapsed:.0f} s; {info['platform']}, {info['cpu']} ({info['cpu_count']} cores), load "
             f"average at the start {', '.join(f'{x:.2f}' for x in info['load_average'] or ())}. Median of "
             f"{repeats} interleaved plans per variant at N = 100 (fewer at N = 1000) after a warm-up; the "
             "variants switch one piece off at a time (see the script's docstring).", "",
             "| case | N | variant | plan [ms] | HiGHS [ms] | HiGHS solves | simplex iterations | repair rounds | "
             "duration [s] | first repair |",
             "|---|---:|---|---:|---:|---:|---:|---:|---:|---|"]
    for label, N, v, ms, solve_ms, solves, iterations, repairs, duration, first in rows:
        lines.append(f"| {label} | {N} | {v} | {ms:.1f} | {solve_ms:.1f} | {solves} | {iterations} | {repairs} | "
                     f"{duration:.6f} | {first} |")
    full, off = totals["full"], totals["start basis off"]
    lines += ["", f"Start basis over 50 plans (10 random Racer3 paths × 21–101 control points, N = 100, jerk 50 %): "
              f"{full} simplex iterations with it, {off} without ({100 * (1 - full / off):.0f} % fewer).", "",
              "Sequential scheme on the benchmark path, relative duration change of each step after the first "
              "when it may not stop before 1e-15: " + ", ".join(f"{c:.1e}" for c in changes) + " (the stopping "
              "rule stops after a step that kept its basis once change² is below the tolerance).", "",
              f"Time law: durations with 1, 2, 4 and 8 Gauss spans per interval differ by at most {spans:.1e} "
              "(relative) on the benchmark path and three random paths.", "",
              f"A chain of rows (1-DOF bang-bang path, `linear`, N = 401): {chained['full']:.1f} ms with row "
              f"generation, {chained['all rows held']:.1f} ms with all rows held."]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=7)
    add_out_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    info = machine()
    rows = time_cases(args.repeats)
    totals = start_basis_sweep()
    changes = scp_changes()
    spans = span_agreement()
    chained = chain(args.repeats)
    command = ".venv/bin/python benchmarks/row_generation_ablation.py" + "".join(" " + a for a in (argv or sys.argv[1:]))
    text = report(rows, totals, changes, spans, chained, args.repeats, command, time.perf_counter() - started, info)
    print(text)
    write_section(report_file(args), "row_generation", text)


if __name__ == "__main__":
    main()
