"""Planning speed of pathpacer: the max-speed LP (``linear``, HiGHS) against the min-time SOCP (``socp``, Clarabel).

Racer3 without friction, its own limits (URDF velocity and effort, illustrative acceleration defaults; the
jerk default is dropped by ``plan`` for these methods), on one fixed smooth 6-DOF joint path. For each grid
size N both methods run interleaved (linear, socp, linear with friction, linear, socp, ...) after one
warm-up each, so that machine noise hits them alike. Also: peak traced memory of one ``linear`` plan
against N, and the peak resident memory of the same plan in a fresh process.

    make bench        # or: .venv/bin/python benchmarks/plan_speed.py [--repeats 7] [--grids 100,200,1000]
        [--out docs/benchmarks.md] [--json results.json]

Prints a Markdown report and writes it to ``--out``.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import gc
import json
import shlex
import statistics
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
from report_sections import add_out_arguments, machine, report_file, write_section

import pathpacer

#: A Racer3 joint path [rad], one row per waypoint. Every joint moves substantially (joint 1 by 2.6 rad,
#: joint 6 by 3.3 rad); the quintic spline through it stays well inside the joint ranges of racer3.urdf
#: (checked at start-up, see ``check_path``).
WAYPOINTS = np.array([
    [-1.2, -0.4, -0.6, -1.5, -0.9, -1.8],
    [-0.6, 0.3, -1.1, -0.6, -0.2, -0.6],
    [0.0, 0.8, -1.5, 0.3, 0.6, 0.6],
    [0.6, 1.1, -1.0, 1.1, 1.1, 1.5],
    [1.0, 0.6, -0.5, 0.6, 0.4, 0.3],
    [1.4, 0.0, -0.1, -0.2, -0.4, -0.9],
])
MEMORY_GRIDS = (100, 200, 400, 1000, 2000)
BINDS = 0.99            # a limit "binds" when its largest utilisation is at least this
PARTS = ("total", "build", "solve", "verify", "other")
REFERENCE = """\
**Not measured here** — figures from elsewhere, for orientation only (the paper's Table 1, Marauli et al.
2023; the HiGHS rows were reported to the project by its developers, not reproduced in this repository); other
machines, other software, other paths:

| source | problem | N | time |
|---|---|---:|---:|
| paper (MATLAB/YALMIP/MOSEK, i5-9500), path A | conventional min-time SOCP | 100 | 4.969 s |
| paper (same) | presented max-speed LP | 100 | 0.490 s |
| a plain sparse HiGHS LP of the piecewise-linear problem | LP | 100 | ≈ 3 ms |
| same | LP | 1000 | 50–85 ms |
"""


# --------------------------------------------------------------------------------------------- set-up

def check_path(path, robot) -> dict:
    """Range used by the path against the joint ranges; raises if any joint leaves 90 % of its range."""
    q = path(np.linspace(path.s_start, path.s_end, 4001))
    lo, hi = robot.position_lower, robot.position_upper
    centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    use = np.max(np.abs(q - centre), axis=0) / half
    if np.any(use > 0.9):
        raise SystemExit(f"the benchmark path uses {use.max():.0%} of a joint range; keep it well inside")
    return {"q_min": q.min(axis=0).tolist(), "q_max": q.max(axis=0).tolist(),
            "travel": (q.max(axis=0) - q.min(axis=0)).tolist(), "range_use": use.tolist()}


def choose_limits(path, robot):
    """The robot's own limits, or 0.5 × effort when the full efforts never bind on this path."""
    full = pathpacer.plan(path, robot=robot, method="linear", grid=100)
    torque_full = full.report.utilisation()["torque"].ratio
    if torque_full >= BINDS:
        return None, torque_full, "the robot's own limits (URDF velocity and effort, illustrative acceleration)"
    limits = pathpacer.Limits(torque=0.5 * robot.effort_limit)
    return limits, torque_full, (
        f"the robot's own velocity and acceleration limits, torque limited to **0.5 × the URDF effort**: with the "
        f"full efforts the torque never binds on this path (largest utilisation {100 * torque_full:.1f} % at "
        f"N = 100), so the torque rows would be inactive")


def plan_once(path, limits, robot, method, n):
    gc.collect()
    wall = time.perf_counter()
    result = pathpacer.plan(path, limits=limits, robot=robot, method=method, grid=n)
    wall = time.perf_counter() - wall
    util = {name: {"ratio": c.ratio, "joint": c.joint} for name, c in result.report.utilisation().items()}
    return {
        "total": result.total_time_s, "build": result.build_time_s, "solve": result.solve_time_s,
        "verify": result.verify_time_s,
        "other": result.total_time_s - result.build_time_s - result.solve_time_s - result.verify_time_s,
        "wall": wall, "duration_s": result.duration_s, "iterations": result.solver_iterations,
        "scp_steps": len(result.scp_history), "repairs": list(result.report.repairs),
        "utilisation": util, "notes": list(result.notes),
    }


# --------------------------------------------------------------------------------------------- timing

CASES = (("linear", "linear", False), ("socp", "socp", False), ("linear+friction", "linear", True))


def time_grid(path, limits, robots, n, repeats):
    runs = {name: [] for name, _, _ in CASES}
    for name, method, friction in CASES:  # warm-up, not recorded
        plan_once(path, limits, robots[friction], method, n)
    for _ in range(repeats):
        for name, method, friction in CASES:
            runs[name].append(plan_once(path, limits, robots[friction], method, n))
    return {name: summarise(r) for name, r in runs.items()}


def summarise(runs):
    out = {f"{part}_{stat}": fn([r[part] for r in runs])
           for part in PARTS + ("wall",) for stat, fn in (("median", statistics.median), ("min", min))}
    durations = [r["duration_s"] for r in runs]
    out.update(duration_s=durations[0], duration_spread=max(durations) - min(durations),
               iterations=runs[0]["iterations"], iterations_all=sorted({r["iterations"] for r in runs}),
               scp_steps=runs[0]["scp_steps"], repairs=runs[0]["repairs"],
               utilisation=runs[0]["utilisation"], notes=runs[0]["notes"], raw=runs)
    return out


# --------------------------------------------------------------------------------------------- memory

def traced_peak(path, limits, robot, n):
    gc.collect()
    tracemalloc.start()
    try:
        pathpacer.plan(path, limits=limits, robot=robot, method="linear", grid=n)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return peak


def _status_kib(field):
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith(field + ":"))


def rss_probe(n, half_effort):
    """Run in a fresh process: growth of the peak resident set [bytes] over one linear plan at N = n.

    Linux: the peak (VmHWM) is reset to the current RSS through /proc/self/clear_refs just before the plan."""
    robot = pathpacer.robots.racer3(friction=False)
    path = pathpacer.JointPath.from_waypoints(WAYPOINTS)
    limits = pathpacer.Limits(torque=0.5 * robot.effort_limit) if half_effort else None
    pathpacer.plan(path, limits=limits, robot=robot, method="linear", grid=10)  # imports, lazy set-up
    gc.collect()
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    before = _status_kib("VmRSS")
    pathpacer.plan(path, limits=limits, robot=robot, method="linear", grid=n)
    peak = _status_kib("VmHWM")
    print(json.dumps({"before": before * 1024, "peak": peak * 1024}))


def rss_growth(n, half_effort):
    """(peak RSS growth, RSS before) [bytes] of one plan in a fresh process; (nan, nan) where unsupported."""
    cmd = [sys.executable, __file__, "--rss-probe", str(n)] + (["--half-effort"] if half_effort else [])
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, check=True)
        probe = json.loads(done.stdout.strip().splitlines()[-1])
    except (subprocess.CalledProcessError, ValueError, IndexError):
        return float("nan"), float("nan")
    return probe["peak"] - probe["before"], probe["before"]


def memory(path, limits, robot, half_effort):
    pathpacer.plan(path, limits=limits, robot=robot, method="linear", grid=100)  # warm-up
    rows = []
    for n in MEMORY_GRIDS:
        peak = traced_peak(path, limits, robot, n)
        rss, baseline = rss_growth(n, half_effort)
        rows.append({"N": n, "traced_peak": peak, "rss_growth": rss, "rss_baseline": baseline})
    ns = np.array([r["N"] for r in rows], dtype=float)
    peaks = np.array([r["traced_peak"] for r in rows], dtype=float)
    slope, intercept = np.polyfit(ns, peaks, 1)
    fit = slope * ns + intercept
    exponents = np.diff(np.log(peaks)) / np.diff(np.log(ns))
    return {"rows": rows, "slope_bytes_per_point": slope, "intercept_bytes": intercept,
            "fit_max_rel_error": float(np.max(np.abs(fit - peaks) / peaks)),
            "loglog_exponents": exponents.tolist()}


# --------------------------------------------------------------------------------------------- report


def ms(x):
    return f"{1e3 * x:.2f}"


def mb(x):
    return f"{x / 2**20:.2f}"


def util_cell(u, name):
    if name not in u:
        return "–"
    return f"{100 * u[name]['ratio']:.2f} % (j{u[name]['joint']})"


def report(args, info, limits_text, path_info, results, mem, started, elapsed):
    cmd = ".venv/bin/python benchmarks/plan_speed.py" + "".join(" " + shlex.quote(a) for a in sys.argv[1:])
    m = info
    L = []
    L.append("## Planning speed: max-speed LP (`linear`) vs min-time SOCP (`socp`)\n")
    L.append(f"Reproduce: `{cmd}` (`make bench` runs it with the defaults)  ")
    L.append(f"Date: {started.isoformat(timespec='seconds')} (run took {elapsed:.0f} s)  ")
    L.append(f"Machine: {m['platform']}, Python {m['python']}, {m['cpu']}, {m['cpu_count']} CPUs "
             f"(load average at start {', '.join(f'{x:.2f}' for x in m['load_average'] or ())})  ")
    L.append("Versions: " + ", ".join(f"{k} {v}" for k, v in m["versions"].items()) + f", pathpacer {m['pathpacer']}\n")
    L.append("> **The machine is shared and noisy** (other jobs run alongside). Read the **medians** and the "
             "**side-by-side ratios** (the methods run interleaved, so noise hits both alike); single "
             "timings and minima are indicative only.\n")
    L.append("### Set-up\n")
    L.append(f"- Robot: Racer3, `pathpacer.robots.racer3(friction=False)`; limits: {limits_text}. The robot's "
             "default jerk limit is dropped by `plan` for these methods (piecewise-linear z).")
    L.append(f"- Path: `JointPath.from_waypoints` of the {WAYPOINTS.shape[0]}×6 array `WAYPOINTS` in this script "
             "(quintic spline); joint travel [rad]: "
             + ", ".join(f"{t:.2f}" for t in path_info["travel"]) + "; largest use of a joint range "
             f"{100 * max(path_info['range_use']):.0f} %.")
    L.append(f"- Defaults of `plan`: `row_rule=\"safe\"`, `on_violation=\"repair\"`, dense check 10 points per "
             f"interval, tolerance 0.1 %. Per N: one warm-up of each case, then {args.repeats} rounds of "
             "(linear, socp, linear with friction). Times are `PlanResult.*_time_s`; *other* = total − build − "
             "solve − verify (input checks, result assembly).\n")

    L.append("### Side by side (medians)\n")
    L.append("| N | linear total [ms] | socp total [ms] | **ratio linear/socp** | solve ratio | linear duration [s] | "
             "socp duration [s] | rel. diff. | linear repairs | socp repairs |")
    L.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n, r in results.items():
        a, b = r["linear"], r["socp"]
        rel = (a["duration_s"] - b["duration_s"]) / b["duration_s"]
        L.append(f"| {n} | {ms(a['total_median'])} | {ms(b['total_median'])} | "
                 f"**{a['total_median'] / b['total_median']:.3f}** | {a['solve_median'] / b['solve_median']:.3f} | "
                 f"{a['duration_s']:.6f} | {b['duration_s']:.6f} | {rel:+.2e} | {len(a['repairs'])} | "
                 f"{len(b['repairs'])} |")
    L.append("")

    L.append("### Per method: median (min) [ms]\n")
    L.append("| N | case | total | build | solve | verify | other | solver iterations | SCP steps |")
    L.append("|---:|---|---:|---:|---:|---:|---:|---:|---:|")
    for n, r in results.items():
        for case, s in r.items():
            cells = " | ".join(f"{ms(s[p + '_median'])} ({ms(s[p + '_min'])})" for p in PARTS)
            its = str(s["iterations"]) + ("" if len(s["iterations_all"]) == 1 else f" (varies: {s['iterations_all']})")
            scp = str(s["scp_steps"]) if case.endswith("friction") else "–"
            L.append(f"| {n} | {case} | {cells} | {its} | {scp} |")
    L.append("\nSolver iterations: HiGHS dual simplex iterations (`linear`), Clarabel interior-point iterations "
             "(`socp`), summed over repair rounds and SCP steps. SCP steps = `len(result.scp_history)` of the "
             "final round (the sequential scheme for viscous friction; its first, friction-free step is not listed "
             "there).\n")

    L.append("### Largest utilisation of each limit (dense check; joint in brackets)\n")
    names = ("velocity", "acceleration", "torque")
    L.append("| N | case | " + " | ".join(names) + " | duration [s] |")
    L.append("|---:|---|" + "---:|" * (len(names) + 1))
    for n, r in results.items():
        for case, s in r.items():
            L.append(f"| {n} | {case} | " + " | ".join(util_cell(s["utilisation"], x) for x in names)
                     + f" | {s['duration_s']:.6f} |")
    L.append("")

    L.append("### Viscous friction (`racer3()` default friction, `linear`, sequential scheme)\n")
    L.append("| N | total median [ms] | × frictionless linear | SCP steps | solver iterations | duration [s] | "
             "vs frictionless | repairs |")
    L.append("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n, r in results.items():
        f, a = r["linear+friction"], r["linear"]
        L.append(f"| {n} | {ms(f['total_median'])} | {f['total_median'] / a['total_median']:.2f} | {f['scp_steps']} | "
                 f"{f['iterations']} | {f['duration_s']:.6f} | {100 * (f['duration_s'] / a['duration_s'] - 1):+.2f} % | "
                 f"{len(f['repairs'])} |")
    L.append("")

    L.append("### Memory of one `linear` plan against N\n")
    L.append("| N | peak traced [MiB] | traced per grid point [KiB] | peak RSS growth, fresh process [MiB] | "
             "RSS growth per grid point [KiB] |")
    L.append("|---:|---:|---:|---:|---:|")
    for row in mem["rows"]:
        L.append(f"| {row['N']} | {mb(row['traced_peak'])} | {row['traced_peak'] / row['N'] / 1024:.2f} | "
                 f"{mb(row['rss_growth'])} | {row['rss_growth'] / row['N'] / 1024:.2f} |")
    exps = ", ".join(f"{e:.2f}" for e in mem["loglog_exponents"])
    # at most linear: no exponent above 1.2 (small N sit lower, below 1, where fixed costs dominate)
    linear_ok = all(e < 1.2 for e in mem["loglog_exponents"]) and mem["loglog_exponents"][-1] > 0.8
    L.append(f"\nLeast-squares line: {mem['slope_bytes_per_point'] / 1024:.2f} KiB per grid point + "
             f"{mb(mem['intercept_bytes'])} MiB (largest deviation {100 * mem['fit_max_rel_error']:.1f} %); local "
             f"log-log exponents between consecutive N: {exps}. "
             + ("**Growth is linear in N** (below linear at small N, where fixed costs dominate)." if linear_ok
                else "**Growth is not clearly linear in N** (see exponents)."))
    L.append("\n`tracemalloc` sees Python and NumPy allocations only, not HiGHS's or Pinocchio's own C++ memory; the "
             "RSS column includes it: in a fresh process, after a warm-up plan at N = 10, the peak resident set "
             "(VmHWM) is reset through `/proc/self/clear_refs` and its growth over one plan at N is read; memory "
             "the allocator already holds from the warm-up is reused without showing.\n")

    L.append("### Reference figures (not measured here)\n")
    L.append(REFERENCE)

    L.append("### Observations (automatic)\n")
    L.extend(f"- {o}" for o in observations(results, mem, linear_ok))
    L.append("")
    return "\n".join(L)


def observations(results, mem, linear_ok):
    obs = []
    for n, r in results.items():
        a, b = r["linear"], r["socp"]
        ratio = a["total_median"] / b["total_median"]
        if ratio > 0.5:
            obs.append(f"N = {n}: linear is **not** at most half of socp (ratio {ratio:.2f}).")
        rel = abs(a["duration_s"] - b["duration_s"]) / b["duration_s"]
        if rel > 1e-4:
            obs.append(f"N = {n}: the durations differ by {rel:.1e} (relative), more than 1e-4.")
        for case, s in r.items():
            if s["verify_median"] > s["solve_median"]:
                obs.append(f"N = {n}, {case}: verify ({ms(s['verify_median'])} ms) takes longer than solve "
                           f"({ms(s['solve_median'])} ms).")
            elif s["verify_median"] > 0.25 * s["total_median"]:
                obs.append(f"N = {n}, {case}: verify is {100 * s['verify_median'] / s['total_median']:.0f} % of the "
                           f"total.")
            if s["repairs"]:
                obs.append(f"N = {n}, {case}: {len(s['repairs'])} repair round(s): " + "; ".join(s["repairs"]))
            if s["duration_spread"] > 0:
                obs.append(f"N = {n}, {case}: duration varies across repeats by {s['duration_spread']:.2e} s.")
            if len(s["iterations_all"]) > 1:
                obs.append(f"N = {n}, {case}: solver iterations vary across repeats: {s['iterations_all']}.")
            if "torque" in s["utilisation"] and s["utilisation"]["torque"]["ratio"] < BINDS:
                obs.append(f"N = {n}, {case}: the torque limit does not bind "
                           f"({100 * s['utilisation']['torque']['ratio']:.1f} %).")
    if not linear_ok:
        obs.append("memory growth is not clearly linear in N.")
    return obs or ["nothing unusual: linear ≤ half of socp at every N, durations agree, no repairs."]


# --------------------------------------------------------------------------------------------- main

def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=7, help="timed rounds per grid size (default 7)")
    parser.add_argument("--grids", default="100,200,1000", help="comma-separated grid sizes N (default 100,200,1000)")
    add_out_arguments(parser)
    parser.add_argument("--json", default=None, help="also write all raw figures to this JSON file")
    parser.add_argument("--rss-probe", type=int, default=None, help=argparse.SUPPRESS)
    parser.add_argument("--half-effort", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.rss_probe is not None:
        return rss_probe(args.rss_probe, args.half_effort)
    if args.repeats < 1:
        parser.error("--repeats must be ≥ 1")
    grids = [int(g) for g in args.grids.split(",") if g.strip()]

    started = _dt.datetime.now().astimezone()
    t_start = time.perf_counter()
    info = machine()
    robots = {False: pathpacer.robots.racer3(friction=False), True: pathpacer.robots.racer3()}
    path = pathpacer.JointPath.from_waypoints(WAYPOINTS)
    path_info = check_path(path, robots[False])
    limits, torque_full, limits_text = choose_limits(path, robots[False])
    print(f"limits: {limits_text}", file=sys.stderr)

    results = {}
    for n in grids:
        print(f"timing N = {n} ...", file=sys.stderr, flush=True)
        results[n] = time_grid(path, limits, robots, n, args.repeats)
    print("memory ...", file=sys.stderr, flush=True)
    mem = memory(path, limits, robots[False], limits is not None)
    elapsed = time.perf_counter() - t_start

    text = report(args, info, limits_text, path_info, results, mem, started, elapsed)
    print(text)
    out = report_file(args)
    write_section(out, "plan_speed", text)
    if args.json:
        payload = {"command": sys.argv, "date": started.isoformat(), "machine": info, "limits": limits_text,
                   "torque_utilisation_full_effort": torque_full, "path": path_info,
                   "waypoints": WAYPOINTS.tolist(), "results": {str(n): r for n, r in results.items()},
                   "memory": mem}
        Path(args.json).write_text(json.dumps(payload, indent=1, default=float), encoding="utf-8")
    print(f"wrote {out}" + (f" and {args.json}" if args.json else ""), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
