"""pathpacer against its peers, toppra and COPP, on the same spline: planning time, duration and limit use, every
tool's result run through pathpacer's dense check.

    .venv/bin/python benchmarks/peers.py [--repeats 9] [--grids 100,300,1000,10000] [--out docs/benchmarks.md]

Needs the ``bench`` extra (``pip install -e '.[bench]'``: toppra, copp-py, example-robot-data).

Robots: example-robot-data's UR5 (its URDF's velocity and effort limits, 15 rad/s² on every joint as in
benchmarks/sweep.py) and the Racer3 (``racer3(friction=False)``, its own limits: the peers model no friction).
Path: per robot, the seeded random path ``pathpacer.paths.random_joint_path(robot, 1)`` (a quintic scipy
spline), handed to every tool as that same spline. Cases: velocity and acceleration limits, and velocity,
acceleration and torque. Per N, one warm-up round, then ``--repeats`` rounds in which the three tools run one
after another (interleaved, so that the machine's load hits all alike; a garbage collection before each call,
outside the timing); times are medians of wall time around each tool's whole call:

- pathpacer: ``pp.plan(path, limits, robot=..., grid=N)``, its defaults (the reachability solver, the dense
  check and any repair inside the call);
- toppra: ``TOPPRA`` with ``JointVelocityConstraint``, ``JointAccelerationConstraint`` and, with torque,
  ``JointTorqueConstraint`` on ``pinocchio.rnea`` (its defaults: interpolation discretisation for
  acceleration, collocation for torque, the seidel solver wrapper), ``compute_parameterization(0, 0)``;
- COPP: ``copp_py.solver.topp2_ra`` with the stations' q, q', q'' from the spline and its own velocity,
  acceleration and torque API (torque through an ``inverse_dynamics`` callback on ``pinocchio.rnea``).

Each peer's z = ṡ² on the grid is taken as a piecewise-linear profile and checked by ``pathpacer.verify`` (its
default density: both ends and 10 points inside every interval, peaks between them), as pathpacer's own are.
Rewrites the "peers" section of ``--out``.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pinocchio
from report_sections import machine, write_section

import pathpacer as pp
from pathpacer.profiles import PiecewiseLinearProfile

UR5 = "ur_description/urdf/ur5_joint_limited_robot.urdf"
UR5_ACCELERATION = 15.0  # rad/s², every joint (benchmarks/sweep.py)
CASES = ("vel+acc", "vel+acc+torque")


def erd_root() -> Path:
    for entry in sys.path:
        candidate = Path(entry) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if candidate.is_dir():
            return candidate
    raise SystemExit("example-robot-data is not installed: pip install -e '.[bench]'")


def robots() -> dict[str, pp.Robot]:
    return {"UR5": pp.Robot.from_urdf(erd_root() / UR5, acceleration_limit=[UR5_ACCELERATION] * 6, name="ur5"),
            "Racer3": pp.robots.racer3(friction=False)}


def limits_of(robot: pp.Robot, case: str) -> pp.Limits:
    torque = robot.effort_limit if case == "vel+acc+torque" else None
    return pp.Limits(velocity=robot.velocity_limit, acceleration=robot.acceleration_limit, torque=torque)


class ScipySplinePath:
    """toppra's view of a scipy spline on [0, 1] (pathpacer's paths are parametrised so)."""

    def __init__(self, path: pp.JointPath):
        self._path = path
        self.dof = path.n_joints
        self.path_interval = np.array([path.s_start, path.s_end])

    def __call__(self, s, order=0):
        samples = self._path.evaluate(np.atleast_1d(s))
        value = (samples.q, samples.dq, samples.ddq, samples.dddq)[order]
        return value if np.ndim(s) else value[0]

    def eval(self, s):
        return self(s, 0)

    def evald(self, s):
        return self(s, 1)

    def evaldd(self, s):
        return self(s, 2)


def run_pathpacer(path, limits, robot, grid):
    result = pp.plan(path, limits, robot=robot if limits.torque is not None else None, grid=grid.size - 1)
    return result.z, result


def run_toppra(path, limits, robot, grid):
    import toppra
    model, data = robot.model, robot.model.createData()
    constraints = [toppra.constraint.JointVelocityConstraint(np.c_[-limits.velocity, limits.velocity]),
                   toppra.constraint.JointAccelerationConstraint(np.c_[-limits.acceleration, limits.acceleration])]
    if limits.torque is not None:
        constraints.append(toppra.constraint.JointTorqueConstraint(
            lambda q, v, a: pinocchio.rnea(model, data, q, v, a), np.c_[-limits.torque, limits.torque],
            np.zeros(robot.n_joints)))
    instance = toppra.algorithm.TOPPRA(constraints, ScipySplinePath(path), gridpoints=grid,
                                       solver_wrapper="seidel")
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)
    if sd is None:
        raise RuntimeError(f"toppra failed ({instance.problem_data.return_code})")
    return np.asarray(sd) ** 2, None


def run_copp(path, limits, robot, grid):
    import copp_py as copp
    model, data = robot.model, robot.model.createData()
    dynamics = (lambda q, v, a: pinocchio.rnea(model, data, q, v, a)) if limits.torque is not None else None
    stations = path.evaluate(grid)
    arm = copp.Robot(robot.n_joints, capacity=grid.size, inverse_dynamics=dynamics)
    arm.append_s(grid)
    arm.set_q(stations.q, stations.dq, stations.ddq, 0)
    arm.add_velocity_limits(limits.velocity, -limits.velocity, start_idx_s=0)
    arm.add_acceleration_limits(limits.acceleration, -limits.acceleration, start_idx_s=0)
    if limits.torque is not None:
        arm.add_torque_limits(limits.torque, -limits.torque, start_idx_s=0)
    problem = copp.solver.topp2_ra.Problem(arm.constraints, idx_s_interval=(0, grid.size - 1), a_boundary=(0.0, 0.0))
    return np.asarray(copp.solver.topp2_ra.solve(problem)), None


TOOLS = {"pathpacer": run_pathpacer, "toppra": run_toppra, "COPP": run_copp}


def one(path, robot, case, n, repeats):
    limits = limits_of(robot, case)
    grid = np.linspace(0.0, 1.0, n + 1)
    times = {tool: [] for tool in TOOLS}
    parts = []
    outcome = {}
    for round_index in range(repeats + 1):
        for tool, run in TOOLS.items():
            gc.collect()  # no tool pays for the garbage the one before it left
            started = time.perf_counter()
            z, result = run(path, limits, robot, grid)
            elapsed = time.perf_counter() - started
            if round_index:
                times[tool].append(elapsed)
                if result is not None:
                    parts.append((result.build_time_s, result.solve_time_s, result.verify_time_s, elapsed))
            outcome[tool] = (z, result)
    bounds = limits.bounds(robot.n_joints)
    row = {"n": n, "case": case}
    for tool in TOOLS:
        z, result = outcome[tool]
        if result is None:
            profile = PiecewiseLinearProfile(grid, np.maximum(z, 0.0))
            report = pp.verify(path, profile, bounds, robot if limits.torque is not None else None)
            duration = profile.duration_s
        else:
            report, duration = result.report, result.duration_s
        worst = report.worst
        row[tool] = {"ms": 1e3 * statistics.median(times[tool]), "duration_s": duration, "passed": report.passed,
                     "worst": f"{100 * worst.ratio:.2f} % ({worst.limit[:3]} j{worst.joint})"}
    for other in ("toppra", "COPP"):
        row[f"/{other}"] = statistics.median(a / b for a, b in zip(times["pathpacer"], times[other]))
    build, solve, verify, total = (statistics.median(p[i] for p in parts) for i in range(4))
    row["parts_ms"] = (1e3 * build, 1e3 * solve, 1e3 * verify, 1e3 * (total - build - solve - verify))
    return row


def memory_kib(path, robot, case, n):
    """Peak traced memory of one pathpacer plan at N [KiB] (Python and NumPy allocations)."""
    limits = limits_of(robot, case)
    run_pathpacer(path, limits, robot, np.linspace(0, 1, n + 1))
    tracemalloc.start()
    run_pathpacer(path, limits, robot, np.linspace(0, 1, n + 1))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 1024


def rnea_threads(robot: pp.Robot, repeats: int, sizes=(100, 1000, 10000)) -> dict:
    """Median time [ms] of one ``pinocchio.rneaInParallel`` call on M random states with 1 and 2 threads,
    interleaved (what robot.py's choice of threads rests on)."""
    pools = {threads: pinocchio.ModelPool(robot.model, threads) for threads in (1, 2)}
    out = {}
    for m in sizes:
        x = np.asfortranarray(np.random.default_rng(0).uniform(-1, 1, (robot.n_joints, m)))
        times = {threads: [] for threads in pools}
        for round_index in range(repeats + 1):
            for threads, pool in pools.items():
                started = time.perf_counter()
                pinocchio.rneaInParallel(threads, pool, x, x, x)
                if round_index:
                    times[threads].append(time.perf_counter() - started)
        out[m] = {threads: 1e3 * statistics.median(t) for threads, t in times.items()}
    return out


def slope(ns, values):
    return float(np.polyfit(np.log(ns), np.log(values), 1)[0])


def markdown(rows, memory, repeats, seconds, command, threads=None):
    m = machine(("numpy", "scipy", "pin", "toppra", "copp-py", "example-robot-data"))
    lines = ["## pathpacer against toppra and COPP (`peers.py`)", "",
             f"Reproduce: `{command}`  ",
             f"Date: {time.strftime('%Y-%m-%dT%H:%M:%S%z')} (run took {seconds:.0f} s)  ",
             f"Machine: {m['platform']}, Python {m['python']}, {m['cpu']}, {m['cpu_count']} CPUs (load average at "
             f"start {', '.join(f'{x:.2f}' for x in m['load_average'] or ())})  ",
             "Versions: " + ", ".join(f"{k} {v}" for k, v in m["versions"].items()) + f", pathpacer {m['pathpacer']}",
             "", "> **The machine is shared and noisy.** Read the medians and the ratios (the tools run interleaved, "
             "so load hits all alike).", "",
             f"Medians of {repeats} interleaved rounds after a warm-up (fewer at N = 10⁴, see the script). Set-up: "
             "the script's docstring. *time*: wall time of each tool's whole call, pathpacer's including its dense "
             "check and any repair; *worst use*: the largest |value|/limit on pathpacer's dense check of that "
             "tool's profile (a peer passes the check when it is ≤ 100.1 %).", ""]
    for robot in dict.fromkeys(r["robot"] for r in rows):
        for case in CASES:
            mine = [r for r in rows if r["robot"] == robot and r["case"] == case]
            if not mine:
                continue
            lines += [f"### {robot}, {case}", "",
                      "| N | pathpacer [ms] | toppra [ms] | COPP [ms] | × toppra | × COPP | duration pathpacer / toppra / "
                      "COPP [s] | worst use pathpacer | toppra | COPP | pathpacer build / solve / verify / other [ms] |",
                      "|---:|---:|---:|---:|---:|---:|---|---|---|---|---|"]
            for r in mine:
                parts = " / ".join(f"{p:.2f}" for p in r["parts_ms"])
                lines.append(
                    f"| {r['n']} | {r['pathpacer']['ms']:.3f} | {r['toppra']['ms']:.3f} | {r['COPP']['ms']:.3f} | "
                    f"{r['/toppra']:.3f} | {r['/COPP']:.2f} | {r['pathpacer']['duration_s']:.5f} / "
                    f"{r['toppra']['duration_s']:.5f} / {r['COPP']['duration_s']:.5f} | "
                    + " | ".join(f"{r[t]['worst']}{'' if r[t]['passed'] else ' ✗'}" for t in TOOLS) + f" | {parts} |")
            ns = [r["n"] for r in mine]
            if len(ns) > 1:
                lines += ["", f"pathpacer's log-log slope of time against N ({ns[0]} … {ns[-1]}): "
                          f"{slope(ns, [r['pathpacer']['ms'] for r in mine]):.2f}; of traced memory: "
                          f"{slope(ns, [memory[(robot, case, n)] for n in ns]):.2f} "
                          f"({', '.join(f'{memory[(robot, case, n)]:.0f}' for n in ns)} KiB)"]
            lines.append("")
    if threads:
        lines += ["### `rneaInParallel` with 1 and 2 threads (UR5, one call on M states, interleaved medians)", "",
                  "| M | 1 thread [ms] | 2 threads [ms] |", "|---:|---:|---:|"]
        lines += [f"| {m} | {t[1]:.3f} | {t[2]:.3f} |" for m, t in threads.items()]
        lines.append("")
    lines += ["### The issue's targets, from the rows above", "", "| target | measured | met |", "|---|---|---|"]
    for robot in dict.fromkeys(r["robot"] for r in rows):
        for r in rows:
            if r["robot"] != robot:
                continue
            ms = r["pathpacer"]["ms"]
            if r["n"] == 100:
                limit = 2.0 if r["case"] == "vel+acc+torque" else 0.5
                lines.append(f"| {robot} {r['case']}, N = 100: whole verified plan ≤ {limit} ms | {ms:.2f} ms | "
                             f"{'yes' if ms <= limit else 'no'} |")
            if r["n"] == 1000:
                top = 0.25 if r["case"] == "vel+acc+torque" else 0.1
                lines.append(f"| {robot} {r['case']}, N = 1000: ≤ 1.0 × COPP, ≤ {top} × toppra | {r['/COPP']:.2f} × "
                             f"COPP, {r['/toppra']:.3f} × toppra | "
                             f"{'yes' if r['/COPP'] <= 1.0 and r['/toppra'] <= top else 'no'} |")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--grids", default="100,300,1000,10000")
    parser.add_argument("--out", default="docs/benchmarks.md")
    args = parser.parse_args(argv)
    grids = [int(g) for g in args.grids.split(",")]
    started = time.perf_counter()
    rows, memory = [], {}
    for name, robot in robots().items():
        path = pp.paths.random_joint_path(robot, 1)
        for case in CASES:
            for n in grids:
                repeats = args.repeats if n <= 1000 else max(3, args.repeats // 3)
                row = one(path, robot, case, n, repeats)
                row["robot"] = name
                rows.append(row)
                memory[(name, case, n)] = memory_kib(path, robot, case, n)
                print(f"{name} {case} N={n}: pathpacer {row['pathpacer']['ms']:.2f} ms, toppra "
                      f"{row['toppra']['ms']:.2f}, COPP {row['COPP']['ms']:.2f}", file=sys.stderr, flush=True)
    threads = rnea_threads(robots()["UR5"], args.repeats)
    command = ".venv/bin/python benchmarks/peers.py" + "".join(" " + a for a in (argv or sys.argv[1:]))
    write_section(Path(args.out), "peers", markdown(rows, memory, args.repeats, time.perf_counter() - started, command,
                                                    threads))


if __name__ == "__main__":
    main()
