"""pathpacer side by side with toppra, the time-optimal path parameterisation library users know.

Both get the same joint path, the very same scipy spline object (the paper's paths A–D from
``pathpacer.paths``, s ∈ [0, 1]); toppra reads it through a four-line ``AbstractGeometricPath``
adapter. Both get the same limits: the Racer3's velocity, acceleration and torque limits (URDF
velocity and effort, the acceleration defaults or the ``--acceleration`` sets given), friction off
(toppra's torque constraint takes an inverse-dynamics callback: Pinocchio's RNEA on the same model).
Both use the same grid: N + 1 evenly spaced points, N = 100 and 1000.

Each case runs interleaved (pathpacer, toppra, pathpacer, toppra, ...) after one warm-up of each, so
that machine noise hits both alike; medians are reported. pathpacer's time is its whole ``plan``:
building, solving, the dense check and any repair rounds. toppra's is the construction of its
constraints and ``TOPPRA`` instance and ``compute_parameterization`` (the squared path speeds on the
grid, which is all its time-optimality needs; its default spline output stage is not timed).

Both results are then checked by the same checker: toppra's squared speeds sd² on its grid make a
``pathpacer.profiles.PiecewiseLinearProfile`` (constant path acceleration per interval, exactly
toppra's ``ParametrizeConstAccel`` output), which ``pathpacer.verify`` checks at both ends of every
interval and ten points inside it, with the path's own derivatives: the same dense check that
pathpacer's own plans must pass.

    .venv/bin/pip install -e '.[bench]'        # toppra, an optional extra (never a runtime dependency)
    .venv/bin/python benchmarks/toppra_comparison.py [--repeats 7] [--grids 100,1000] [--paths ABCD]
        [--acceleration default --acceleration 100,100,90,120,120,180] [--out docs/toppra-comparison.md]
        [--json results.json]
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import json
import shlex
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from report_sections import add_out_arguments, machine, report_file
import pinocchio

import pathpacer as pp
from pathpacer import paths
from pathpacer.profiles import PiecewiseLinearProfile

try:
    import toppra
    import toppra.algorithm
    import toppra.constraint
except ImportError:  # pragma: no cover - the message is the point
    sys.exit("toppra is not installed: .venv/bin/pip install -e '.[bench]'  (or: pip install toppra)")

QUANTITIES = ("velocity", "acceleration", "torque")
DEFAULT_SETS = ("default",)  # the Racer3 defaults are the set sized so that every limit binds (docs/paths.md)


class ScipySplinePath(toppra.interpolator.AbstractGeometricPath):
    """toppra's view of a scipy spline (anything with ``.derivative()``) on [s_start, s_end]."""

    def __init__(self, spline, s_start: float, s_end: float):
        self._derivatives = [spline, spline.derivative(), spline.derivative(2)]
        self._interval = np.array([s_start, s_end], dtype=float)
        self._dof = int(np.atleast_1d(spline(s_start)).size)

    def __call__(self, path_positions, order=0):
        return self._derivatives[order](path_positions)

    @property
    def dof(self):
        return self._dof

    @property
    def path_interval(self):
        return self._interval


# ------------------------------------------------------------------------------------------- runs

def toppra_plan(path: pp.JointPath, robot: pp.Robot, grid: np.ndarray):
    """toppra with its defaults (velocity at the grid points, acceleration 'interpolation', torque
    'collocation', the solver wrapper it picks); returns (sd² on the grid, seconds, instance)."""
    started = time.perf_counter()
    model, data = robot.model, robot.model.createData()

    def inverse_dynamics(q, v, a):
        return pinocchio.rnea(model, data, q, v, a)

    constraints = [toppra.constraint.JointVelocityConstraint(np.c_[-robot.velocity_limit, robot.velocity_limit]),
                   toppra.constraint.JointAccelerationConstraint(
                       np.c_[-robot.acceleration_limit, robot.acceleration_limit]),
                   toppra.constraint.JointTorqueConstraint(inverse_dynamics,
                                                           np.c_[-robot.effort_limit, robot.effort_limit],
                                                           np.zeros(robot.n_joints))]
    instance = toppra.algorithm.TOPPRA(constraints, ScipySplinePath(path.spline, path.s_start, path.s_end),
                                       gridpoints=grid)
    _sdd, sd, _v = instance.compute_parameterization(0.0, 0.0)
    elapsed = time.perf_counter() - started
    if sd is None or not np.all(np.isfinite(sd)):
        raise RuntimeError(f"toppra failed: {instance.problem_data.return_code}")
    return np.asarray(sd) ** 2, elapsed, instance


def one_case(path, robot, n, repeats):
    grid = np.linspace(path.s_start, path.s_end, n + 1)
    pp.plan(path, robot=robot, grid=n)            # warm-ups
    toppra_plan(path, robot, grid)
    ours, theirs = [], []
    for _ in range(repeats):
        result = pp.plan(path, robot=robot, grid=n)
        ours.append({"total": result.total_time_s, "build": result.build_time_s, "solve": result.solve_time_s,
                     "verify": result.verify_time_s})
        z, seconds, instance = toppra_plan(path, robot, grid)
        theirs.append(seconds)
    profile = PiecewiseLinearProfile(grid, z)
    t0 = time.perf_counter()
    report = pp.verify(path, profile, result.limits, robot)
    check_s = time.perf_counter() - t0
    median = {k: statistics.median(r[k] for r in ours) for k in ours[0]}
    return {
        "n": n,
        "pathpacer": {"time_s": median, "time_min_s": min(r["total"] for r in ours),
                      "duration_s": result.duration_s, "repairs": len(result.report.repairs),
                      "passed": result.report.passed, "utilisation": _utilisation(result.report)},
        "toppra": {"time_s": statistics.median(theirs), "time_min_s": min(theirs), "duration_s": profile.duration_s,
                   "passed": report.passed, "utilisation": _utilisation(report), "check_time_s": check_s,
                   "solver_wrapper": type(instance.solver_wrapper).__name__},
        "ratio_time": statistics.median(o["total"] / t for o, t in zip(ours, theirs)),
    }


def _utilisation(report):
    return {name: {"ratio": c.ratio, "joint": c.joint, "s": c.s} for name, c in report.utilisation().items()}


# ------------------------------------------------------------------------------------------- report


def cell(u, name):
    if name not in u:
        return "–"
    return f"{100 * u[name]['ratio']:.2f} % (j{u[name]['joint']})"


def report(args, info, sets, results, started, elapsed):
    cmd = ".venv/bin/python benchmarks/toppra_comparison.py" + "".join(" " + shlex.quote(a) for a in sys.argv[1:])
    m = info
    wrapper = next(iter(next(iter(results.values())).values()))[0]["toppra"]["solver_wrapper"]
    L = ["# Side by side with toppra", "",
         f"Reproduce: `.venv/bin/pip install -e '.[bench]'` then `{cmd}`  ",
         f"Date: {started.isoformat(timespec='seconds')} (run took {elapsed:.0f} s)  ",
         f"Machine: {m['platform']}, Python {m['python']}, {m['cpu']}, {m['cpu_count']} CPUs (load average at "
         f"start {', '.join(f'{x:.2f}' for x in m['load_average'] or ())})  ",
         "Versions: " + ", ".join(f"{k} {v}" for k, v in m["versions"].items()) + f", pathpacer {m['pathpacer']}", "",
         "> **The machine is shared and noisy.** Read the medians and the per-round ratios (the two libraries run "
         "interleaved, so noise hits both alike); single timings are indicative only.", "",
         "## Set-up", "",
         "- Paths: the paper's A–D (`pathpacer.paths.paper`, docs/paths.md), s ∈ [0, 1]. Both libraries get the same "
         "scipy spline object: pathpacer as a `JointPath`, toppra through a four-line `AbstractGeometricPath` adapter "
         "(`ScipySplinePath` in this script) that evaluates the spline and its derivatives.",
         "- Robot: `pathpacer.robots.racer3(friction=False)` (toppra's torque constraint has no viscous term; friction "
         "off for both). Limits: URDF velocity and effort (torque) limits, and the acceleration limits of each set "
         "below, symmetric. pathpacer drops the robot's jerk default for the piecewise-linear LP; toppra has no jerk.",
         "- Grid: N + 1 evenly spaced points on [0, 1], the same for both. Start and end at rest.",
         "- pathpacer: `pp.plan(path, robot=robot, grid=N)`, its defaults: the max-speed LP (HiGHS), rows at both "
         "ends of each interval and inside it (the safe rule), the dense check (both ends and 10 points inside every "
         "interval, and the peaks between them; 0.1 % tolerance) with repair rounds. Its time is the whole `plan`, "
         "check included.",
         f"- toppra {m['versions']['toppra']}: `toppra.algorithm.TOPPRA` with its defaults: velocity constraints at the "
         "grid points, `JointAccelerationConstraint` with its default discretisation (interpolation), "
         "`JointTorqueConstraint` with its default (collocation) and an inverse-dynamics callback "
         f"(`pinocchio.rnea` on the same model), solver wrapper `{wrapper}` (its automatic choice). Its time: "
         "building the constraints and the instance, and `compute_parameterization(0, 0)`.",
         "- Same checker for both: toppra's sd² on its grid → `pathpacer.profiles.PiecewiseLinearProfile` (constant "
         "path acceleration in each interval, as toppra's own `ParametrizeConstAccel`) → `pathpacer.verify` with "
         "pathpacer's bounds. Durations are that profile's exact duration for both.",
         f"- Timing: per case one warm-up each, then {args.repeats} interleaved rounds; medians.", ""]
    for label, text in sets.items():
        L += [f"## Limits: {label}", "", text, "",
              "| path | N | pathpacer plan [ms] | toppra [ms] | **ratio** pathpacer/toppra | pathpacer t_T [s] | toppra t_T [s] "
              "| rel. diff. | pathpacer: velocity / acceleration / torque (dense check) | toppra: velocity / "
              "acceleration / torque (dense check) |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---|---|"]
        for name, cases in results[label].items():
            for case in cases:
                ours, theirs = case["pathpacer"], case["toppra"]
                L.append(f"| {name} | {case['n']} | {1e3 * ours['time_s']['total']:.2f} | {1e3 * theirs['time_s']:.2f} | "
                         f"**{case['ratio_time']:.2f}** | {ours['duration_s']:.5f} | {theirs['duration_s']:.5f} | "
                         f"{theirs['duration_s'] / ours['duration_s'] - 1:+.2e} | "
                         + " / ".join(cell(ours["utilisation"], q) for q in QUANTITIES) + " | "
                         + " / ".join(cell(theirs["utilisation"], q) for q in QUANTITIES) + " |")
        L += ["", "pathpacer's time, split (medians, ms): build / solve / dense check, and repair rounds:", "",
              "| path | N | build | solve | check | repairs | toppra's result: dense check [ms] | passes the check? |",
              "|---|---:|---:|---:|---:|---:|---:|---|"]
        for name, cases in results[label].items():
            for case in cases:
                t, theirs = case["pathpacer"]["time_s"], case["toppra"]
                L.append(f"| {name} | {case['n']} | {1e3 * t['build']:.2f} | {1e3 * t['solve']:.2f} | "
                         f"{1e3 * t['verify']:.2f} | {case['pathpacer']['repairs']} | {1e3 * theirs['check_time_s']:.2f} | "
                         f"{'yes' if theirs['passed'] else 'no'} |")
        L.append("")
    L += ["## Observations (automatic)", ""] + observations(results) + [""]
    L += ["Utilisation: the largest |value| / limit over the dense check (joint in brackets); above 100.10 % the "
          "check fails. t_T rel. diff.: toppra's duration against pathpacer's (negative: toppra's motion is shorter; "
          "where its check fails, it is shorter by exceeding a limit between grid points).", ""]
    return "\n".join(L)


def observations(results):
    out = []
    for label, by_path in results.items():
        for n in sorted({c["n"] for cases in by_path.values() for c in cases}):
            cases = [(name, c) for name, cs in by_path.items() for c in cs if c["n"] == n]
            ratios = [c["ratio_time"] for _, c in cases]
            out.append(f"- {label}, N = {n}: pathpacer's whole plan takes {min(ratios):.1f}–{max(ratios):.1f}× "
                       f"toppra's time (medians of per-round ratios over the paths).")
            for q in QUANTITIES:
                worst = max(((name, c["toppra"]["utilisation"][q]) for name, c in cases
                             if q in c["toppra"]["utilisation"]), key=lambda item: item[1]["ratio"], default=None)
                if worst and worst[1]["ratio"] > 1.001:
                    out.append(f"  - toppra exceeds the {q} limit by up to {100 * (worst[1]['ratio'] - 1):.2f} % "
                               f"(path {worst[0]}, joint {worst[1]['joint']}, s = {worst[1]['s']:.3f}) between its "
                               f"grid points.")
            worst = max(max(c["pathpacer"]["utilisation"][q]["ratio"] for q in c["pathpacer"]["utilisation"])
                        for _, c in cases)
            out.append(f"  - pathpacer's largest utilisation of any limit: {100 * worst:.2f} %; every pathpacer plan "
                       f"{'passed' if all(c['pathpacer']['passed'] for _, c in cases) else 'did NOT pass'} the check.")
    return out


# ------------------------------------------------------------------------------------------- main

def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--grids", default="100,1000")
    parser.add_argument("--paths", default="ABCD")
    parser.add_argument("--acceleration", action="append", default=None,
                        help="'default' (the robot's own) or per-joint limits [rad/s²]; repeat for several sets "
                             f"(default: {' and '.join(DEFAULT_SETS)})")
    add_out_arguments(parser, "toppra-comparison.md")
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    if args.repeats < 5:
        parser.error("--repeats must be ≥ 5 (medians)")
    grids = [int(g) for g in args.grids.split(",") if g.strip()]
    started = _dt.datetime.now().astimezone()
    t0 = time.perf_counter()
    info = machine(("numpy", "scipy", "highspy", "clarabel", "pin", "toppra"))
    toppra.setup_logging("WARNING")
    base = pp.robots.racer3(friction=False)
    robots, sets = {}, {}
    for spec in args.acceleration or DEFAULT_SETS:
        if spec == "default":
            label = "Racer3 defaults"
            robots[label] = base
            sets[label] = (f"`racer3(friction=False)` as shipped: acceleration {_list(base.acceleration_limit)} "
                           f"rad/s², velocity {_list(base.velocity_limit)} rad/s, torque {_list(base.effort_limit)} N·m.")
        else:
            values = np.array([float(x) for x in spec.split(",")])
            label = f"acceleration {_list(values)}"
            robots[label] = dataclasses.replace(base, acceleration_limit=values, _pool=None)
            sets[label] = (f"The same with acceleration limits {_list(values)} rad/s² (the default set proposed in "
                           f"docs/paths.md, where velocity, acceleration and torque each bind on every path).")
    results = {}
    for label, robot in robots.items():
        results[label] = {}
        for name in args.paths:
            path = paths.paper(name)
            results[label][name] = []
            for n in grids:
                print(f"{label}: path {name}, N = {n} ...", file=sys.stderr, flush=True)
                results[label][name].append(one_case(path, robot, n, args.repeats))
    elapsed = time.perf_counter() - t0
    text = report(args, info, sets, results, started, elapsed)
    out = report_file(args, "toppra-comparison.md")
    out.write_text(text, encoding="utf-8")
    print(text)
    if args.json:
        Path(args.json).write_text(json.dumps({"command": sys.argv, "date": started.isoformat(), "machine": info,
                                               "results": results}, indent=1, default=float), encoding="utf-8")
    print(f"wrote {out}" + (f" and {args.json}" if args.json else ""), file=sys.stderr)
    return 0


def _list(values):
    return "(" + ", ".join(f"{x:g}" for x in values) + ")"


if __name__ == "__main__":
    sys.exit(main())
