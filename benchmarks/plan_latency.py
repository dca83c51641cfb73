"""One plan after another, each timed on its own: how long a whole verified `linear` plan takes when nothing
interrupts it, and how often the machine does (a plan preempted by another process loses a scheduler time slice,
a flat few milliseconds, which medians over a loaded machine hide or exaggerate).

    .venv/bin/python benchmarks/plan_latency.py [--plans 25] [--grids 100,1000]

The cases of benchmarks/peers.py (UR5 and Racer3, vel+acc without a robot, vel+acc+torque with it, the seeded
random path of each), three warm-up plans, then ``--plans`` plans each after a garbage collection. Prints per
case the fastest plan, the median, the slowest, and how many took more than the fastest + 3 ms.
"""

from __future__ import annotations

import argparse
import gc
import os
import statistics
import time

import numpy as np
from peers import CASES, limits_of, robots

import pathpacer as pp


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--plans", type=int, default=25)
    parser.add_argument("--grids", default="100,1000")
    args = parser.parse_args(argv)
    print(f"load average at the start: {', '.join(f'{x:.2f}' for x in os.getloadavg())}\n")
    print("| robot | case | N | fastest [ms] | median [ms] | slowest [ms] | plans > fastest + 3 ms |\n"
          "|---|---|---:|---:|---:|---:|---:|")
    for name, robot in robots().items():
        path = pp.paths.random_joint_path(robot, 1)
        for case in CASES:
            limits = limits_of(robot, case)
            planned_with = robot if limits.torque is not None else None
            for grid in (int(g) for g in args.grids.split(",")):
                for _ in range(3):
                    pp.plan(path, limits, robot=planned_with, grid=grid)
                times = []
                for _ in range(args.plans):
                    gc.collect()
                    started = time.perf_counter()
                    pp.plan(path, limits, robot=planned_with, grid=grid)
                    times.append(1e3 * (time.perf_counter() - started))
                fastest = min(times)
                slow = int(np.sum(np.array(times) > fastest + 3.0))
                print(f"| {name} | {case} | {grid} | {fastest:.2f} | {statistics.median(times):.2f} | "
                      f"{max(times):.2f} | {slow} of {len(times)} |", flush=True)


if __name__ == "__main__":
    main()
