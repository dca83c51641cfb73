"""Throughput of batch planning against the number of workers: serial, a local process pool, a Dask LocalCluster.

1000 jobs (``--jobs``) of the Racer3 benchmark path (benchmarks/plan_speed.py), each with its own random
limits (velocity, acceleration and torque each a seeded random share of 60-100 % of the robot's own), method
``linear``, N = 100, planned by ``pathpacer.plan_many`` with nothing written (the planning alone), and once
more with every job's trajectory exported (CSV at 250 Hz into an output folder, as ``pathpacer batch`` does).
Each executor is started and warmed up first (its start-up is reported apart). The jobs are then planned in
``--rounds`` slices (100 jobs each for 1000 jobs and 10 rounds): every case plans each slice, the cases taking
turns within a round in an order that rotates from round to round, so that the noise of a shared machine hits
all of them alike; a case's throughput is all its jobs over all its time, with the spread of its rounds. The same again for 1000 short jobs (no robot, N = 20), where the cost of a task shows:
one job per task against the default bundles. The per-task overhead is the time per task of 2000 empty tasks
through each executor.

    .venv/bin/python benchmarks/batch_throughput.py [--jobs 1000] [--workers 1,2,3] [--rounds 10]
        [--out docs/batch.md] [--figure docs/figures/batch-throughput.png] [--json results.json]

Prints a Markdown report; ``--out`` rewrites its section of that file.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import shlex
import statistics
import sys
import tempfile
import time
from concurrent.futures import Executor, ProcessPoolExecutor, wait
from pathlib import Path

import numpy as np
from plan_speed import WAYPOINTS
from report_sections import machine, write_section

import pathpacer
from pathpacer.batch import TASK_TARGET_S, SerialExecutor, local_pool, machine_workers, plan_many

SEED = 20240601
SHARES = (0.6, 1.0)
EMPTY_TASKS = 2000


def make_jobs(count: int, seed: int = SEED) -> list[tuple[str, pathpacer.Job]]:
    """The Racer3 benchmark path with random limits: velocity, acceleration and torque each at a random share
    of the robot's own; linear, N = 100; a trajectory CSV at 250 Hz when outputs are written."""
    rng = np.random.default_rng(seed)
    jobs = []
    for i in range(count):
        shares = rng.uniform(*SHARES, size=3)
        limits = {name: {"scale": float(share)} for name, share in zip(("velocity", "acceleration", "torque"), shares)}
        jobs.append((f"job-{i:04d}", pathpacer.Job.from_dict({
            "robot": "racer3", "path": {"waypoints": WAYPOINTS.tolist()}, "method": "linear", "grid": 100,
            "limits": limits, "output": {"rate_hz": 250, "trajectory": "trajectory.csv"}})))
    return jobs


def make_short_jobs(count: int, seed: int = SEED) -> list[tuple[str, pathpacer.Job]]:
    """Short jobs, to see the cost of a task: the same path without a robot (random velocity and acceleration
    limits only), N = 20."""
    rng = np.random.default_rng(seed)
    return [(f"short-{i:04d}", pathpacer.Job.from_dict({
        "path": {"waypoints": WAYPOINTS.tolist()}, "method": "linear", "grid": 20,
        "limits": {"velocity": float(rng.uniform(2.0, 4.0)), "acceleration": float(rng.uniform(15.0, 30.0))}}))
        for i in range(count)]


class Counting(Executor):
    """An executor that counts the tasks it passes on (and looks like the one it wraps to plan_many)."""

    def __init__(self, inner):
        self.inner, self.tasks = inner, 0

    def __getattr__(self, name):            # _max_workers of a pool, _client of a Dask executor
        return getattr(self.inner, name)

    def submit(self, fn, /, *args, **kwargs):
        self.tasks += 1
        return self.inner.submit(fn, *args, **kwargs)


def _empty(_):
    return None


def _spin(count: int) -> float:
    total = 0
    for i in range(count):
        total += i * i
    return total


def cpu_ceiling(workers: list[int], count: int = 2_000_000) -> dict[int, float]:
    """What the machine gives right now: the speedup of n processes over one on a pure-Python loop (2n loops
    of about 0.1-0.3 s each), the most any executor could reach with n workers."""
    out = {}
    for n in workers:
        started = time.perf_counter()
        for _ in range(2 * n):
            _spin(count)
        serial = time.perf_counter() - started
        with ProcessPoolExecutor(n) as pool:
            list(pool.map(_spin, [1] * n))
            started = time.perf_counter()
            list(pool.map(_spin, [count] * (2 * n)))
            out[n] = serial / (time.perf_counter() - started)
    return out


def empty_task_time(executor) -> float:
    """Seconds per task of EMPTY_TASKS tasks that do nothing, all submitted at once."""
    started = time.perf_counter()
    wait([executor.submit(_empty, i) for i in range(EMPTY_TASKS)])
    return (time.perf_counter() - started) / EMPTY_TASKS


def start_executors(workers: list[int]):
    """name -> (executor, workers, start-up seconds to the first planned job), and what to close at the end."""
    from distributed import Client, LocalCluster

    executors, closers = {"serial": (SerialExecutor(), 1, 0.0)}, []
    warm = make_jobs(8, seed=1)
    for n in workers:
        started = time.perf_counter()
        pool = local_pool(n)
        plan_many(warm[:2 * n], pool, progress=False)
        executors[f"pool-{n}"] = (pool, n, time.perf_counter() - started)
        closers.append(pool.shutdown)
        started = time.perf_counter()
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                               host="127.0.0.1")
        client = Client(cluster)
        dask = client.get_executor(pure=False, retries=2)
        plan_many(warm[:2 * n], dask, progress=False)
        executors[f"dask-{n}"] = (dask, n, time.perf_counter() - started)
        closers += [client.close, cluster.close]
    plan_many(warm[:2], SerialExecutor(), progress=False)
    return executors, closers


def timed(jobs, executor, chunk=None, out_dir=None) -> dict:
    counting = Counting(executor)
    started = time.perf_counter()
    records = plan_many(jobs, counting, chunk=chunk, progress=False, out_dir=out_dir, force=True)
    elapsed = time.perf_counter() - started
    if not all(r.ok for r in records):
        raise SystemExit(f"a job failed: {next(r for r in records if not r.ok).message}")
    return {"elapsed_s": elapsed, "jobs_per_s": len(jobs) / elapsed, "tasks": counting.tasks,
            "durations": [r.duration_s for r in records],
            "wall_median_s": statistics.median(r.wall_time_s for r in records),
            "plan_median_s": statistics.median(r.plan_time_s for r in records)}


def run(count: int, workers: list[int], rounds: int) -> dict:
    workloads = {"racer3": make_jobs(count), "short": make_short_jobs(count)}
    executors, closers = start_executors(workers)
    widest = max(workers, key=lambda n: (n <= machine_workers(), n))          # the most workers the cores hold
    # (name, workload, executor, jobs per task, outputs)
    cases = [(name, "racer3", name, None, False) for name in executors]
    cases += [(f"dask-{n} one job per task", "racer3", f"dask-{n}", 1, False) for n in workers]
    cases += [(f"{name} + CSV outputs", "racer3", name, None, True) for name in ("serial", f"pool-{widest}",
                                                                                 f"dask-{widest}")]
    cases.append(("short: serial", "short", "serial", None, False))
    for name in (f"pool-{widest}", f"dask-{widest}"):
        cases += [(f"short: {name}", "short", name, None, False),
                  (f"short: {name} one job per task", "short", name, 1, False)]
    runs: dict[str, list[dict]] = {name: [] for name, *_ in cases}
    size = -(-count // rounds)
    ceiling = {"start": cpu_ceiling(workers)}
    try:
        overhead = {name: empty_task_time(executor) for name, (executor, _, _) in executors.items()
                    if name != "serial"}
        with tempfile.TemporaryDirectory() as folder:
            for round_index in range(rounds):
                turn = round_index % len(cases)
                for name, workload, executor_name, chunk, outputs in cases[turn:] + cases[:turn]:
                    jobs = workloads[workload][round_index * size:(round_index + 1) * size]
                    out_dir = Path(folder) / f"{round_index}-{len(runs[name])}" if outputs else None
                    runs[name].append(timed(jobs, executors[executor_name][0], chunk, out_dir))
                print(f"round {round_index + 1}/{rounds}: " + ", ".join(
                    f"{name} {runs[name][-1]['jobs_per_s']:.0f}" for name, *_ in cases), file=sys.stderr)
    finally:
        for close in reversed(closers):
            close()
    ceiling["end"] = cpu_ceiling(workers)
    same = True
    summary = {}
    for name, workload, executor_name, chunk, outputs in cases:
        rs = runs[name]
        reference = runs["serial" if workload == "racer3" else "short: serial"]
        same &= all(np.allclose(r["durations"], ref["durations"], rtol=1e-12, atol=0) for r, ref in zip(rs, reference))
        per_round = [r["jobs_per_s"] for r in rs]
        summary[name] = {"workload": workload, "executor": executor_name, "workers": executors[executor_name][1],
                         "chunk": chunk, "outputs": outputs, "start_s": executors[executor_name][2],
                         "jobs_per_s": sum(len(r["durations"]) for r in rs) / sum(r["elapsed_s"] for r in rs),
                         "jobs_per_s_rounds": per_round, "jobs_per_s_low": min(per_round),
                         "jobs_per_s_high": max(per_round), "tasks": sum(r["tasks"] for r in rs),
                         "wall_median_s": statistics.median(r["wall_median_s"] for r in rs),
                         "plan_median_s": statistics.median(r["plan_median_s"] for r in rs)}
    return {"jobs": count, "workers": workers, "rounds": rounds, "summary": summary, "empty_task_s": overhead,
            "same_durations": same, "task_target_s": TASK_TARGET_S, "cpu_ceiling": ceiling}


def markdown(data: dict, command: str, figure: str | None) -> str:
    s = data["summary"]
    info = data["machine"]
    lines = [
        "## Throughput against workers", "",
        f"Measured by `{command}` on {_dt.date.today().isoformat()} ({info['cpu']}, {info['cpu_count']} cores, "
        f"load average {', '.join(f'{x:.1f}' for x in info['load_average'])} at the start, "
        f"{', '.join(f'{x:.1f}' for x in data['load_average_after'])} at the end: a shared machine; "
        f"Python {info['python']}, pathpacer {info['pathpacer']}, distributed "
        f"{info['versions'].get('distributed')}). {data['jobs']} jobs of the Racer3 benchmark path "
        f"(benchmarks/plan_speed.py), each with random limits (velocity, acceleration, torque at 60-100 % of the "
        f"robot's own), `linear`, N = 100, planned by `plan_many` with nothing written unless the row says so; "
        f"workers are processes with one thread each; the jobs in {data['rounds']} slices, every case planning "
        f"each slice in turn (jobs/s: all jobs over all time; in brackets the slowest and fastest slice). Every "
        f"executor gave the same durations to the last digit: "
        f"{'yes' if data['same_durations'] else 'NO'}.", "",
        "What the machine gave at the time, the most any executor could reach: n processes running a pure-Python "
        "loop against one process, " + "; ".join(
            f"{n} workers {data['cpu_ceiling']['start'][n]:.2f}× at the start and "
            f"{data['cpu_ceiling']['end'][n]:.2f}× at the end" for n in data["workers"] if n > 1) + ".", ""]
    lines += _table(s, "racer3")
    serial = s["serial"]
    lines += ["", f"A job on its worker (median, serial): {1e3 * serial['wall_median_s']:.1f} ms, of which `plan` "
                  f"{1e3 * serial['plan_median_s']:.1f} ms. `tasks`: how many tasks the jobs went in (the default "
                  f"sizes them, batch.TASK_TARGET_S and OVERHEAD_SHARE). Start-up: from creating the executor to its "
                  f"first planned jobs (worker processes starting and importing pathpacer).", ""]
    if figure:
        lines += [f"![throughput against workers]({Path(figure).relative_to('docs') if figure.startswith('docs/') else figure})", ""]
    short = s["short: serial"]
    lines += [f"**Short jobs** (the same path without a robot: random velocity and acceleration limits only, "
              f"N = 20; {1e3 * short['wall_median_s']:.1f} ms a job), where the cost of a task shows:", ""]
    lines += _table(s, "short")
    lines += ["", "Per-task overhead, from the time per task of "
              f"{EMPTY_TASKS} empty tasks submitted at once: " + ", ".join(
                  f"{name} {1e3 * t:.2f} ms" for name, t in data["empty_task_s"].items()) + "."]
    return "\n".join(lines) + "\n"


def _table(s: dict, workload: str) -> list[str]:
    serial = next(row for row in s.values() if row["workload"] == workload and row["executor"] == "serial"
                  and not row["outputs"])["jobs_per_s"]
    lines = ["| executor | workers | jobs per task | jobs/s | × serial | tasks | start-up [s] |",
             "|---|---:|---|---|---:|---:|---:|"]
    for name, row in s.items():
        if row["workload"] != workload:
            continue
        chunk = "1" if row["chunk"] == 1 else "default"
        lines.append(f"| {name} | {row['workers']} | {chunk} | {row['jobs_per_s']:.1f} ({row['jobs_per_s_low']:.0f}–"
                     f"{row['jobs_per_s_high']:.0f}) | {row['jobs_per_s'] / serial:.2f} | {row['tasks']:.0f} | "
                     f"{row['start_s']:.2f} |")
    return lines


def draw(data: dict, file: str):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = data["summary"]
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    workers = data["workers"]
    ax.axhline(s["serial"]["jobs_per_s"], color="0.4", linestyle=":", label="serial (this process)")
    for label, pattern, style in (("process pool", "pool-{}", "o-"), ("Dask LocalCluster", "dask-{}", "s-"),
                                  ("Dask, one job per task", "dask-{} one job per task", "s--")):
        ax.plot(workers, [s[pattern.format(n)]["jobs_per_s"] for n in workers], style, label=label)
    ax.set_xlabel("workers (processes, one thread each)")
    ax.set_ylabel("jobs/s")
    ax.set_xticks(workers)
    ax.set_ylim(bottom=0)
    ax.set_title(f"{data['jobs']} Racer3 jobs, linear, N = 100, on {data['machine']['cpu_count']} cores")
    ax.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize="small")
    fig.tight_layout()
    fig.savefig(file, dpi=110)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--jobs", type=int, default=1000, help="number of jobs (default 1000)")
    parser.add_argument("--workers", default="1,2,3", help="comma-separated worker counts (default 1,2,3)")
    parser.add_argument("--rounds", type=int, default=10, help="slices of the jobs, each planned by every case in "
                                                                 "turn (default 10)")
    parser.add_argument("--out", help="rewrite the 'batch_throughput' section of this Markdown file")
    parser.add_argument("--figure", help="also draw the throughput against workers into this PNG")
    parser.add_argument("--json", help="also write all figures to this JSON file")
    args = parser.parse_args(argv)
    workers = [int(w) for w in args.workers.split(",") if w.strip()]
    before = machine(("numpy", "scipy", "highspy", "pin", "distributed"))
    data = run(args.jobs, workers, args.rounds)
    data["machine"] = before
    data["load_average_after"] = os.getloadavg()
    command = "python benchmarks/batch_throughput.py " + shlex.join(argv if argv is not None else sys.argv[1:])
    text = markdown(data, command.strip(), args.figure)
    print(text)
    if args.figure:
        draw(data, args.figure)
    if args.out:
        write_section(Path(args.out), "batch_throughput", text)
    if args.json:
        Path(args.json).write_text(json.dumps(data, indent=1, default=float))


if __name__ == "__main__":
    main()
