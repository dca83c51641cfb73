"""The seeded sweep of benchmarks/sweep.py with stops and given end states: each case's robot, path, limits, grid
and boundary speeds, planned with ``method="bspline"`` and one of: two stops with a dwell; free end accelerations
and a stop; a given end acceleration at a moving end; a given acceleration from rest. Each plan is checked
independently (``sweep.check_plan``: the samples' q̇, q̈, q⃛, their finite differences, torque from our own
Pinocchio model, positions against the ranges).

    .venv/bin/python benchmarks/stops_sweep.py [--cases 500] [--seed 0]

A free stop is a step of q̈ that the user asked for: the finite-difference jerk across it (within 5 ms of the
stop, its stencil three steps wide) is counted apart, as expected; every other finding is printed and counted as a violation.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import sweep  # noqa: E402

pp = sweep.pp
MODES = ("two stops with a dwell", "free ends and a stop", "given end state", "given acceleration from rest")


def options(seed: int, kwargs: dict) -> tuple[str, dict]:
    """The mode of case ``seed`` and its plan() options on top of the sweep's ``kwargs``."""
    rng = np.random.default_rng(seed + 7)
    mode = int(rng.integers(len(MODES)))
    kwargs = dict(kwargs, method="bspline")
    if mode == 0:
        kwargs.update(stops=sorted(rng.uniform(0.1, 0.9, 2).tolist()), dwell_s=float(rng.uniform(0.0, 0.3)))
    elif mode == 1:
        kwargs.update(start_acceleration="free", end_acceleration="free", stops=[float(rng.uniform(0.2, 0.8))])
    elif mode == 2:
        kwargs.update(end_speed=kwargs["end_speed"] or 0.01, end_acceleration=float(rng.uniform(-0.05, 0.05)))
    else:
        kwargs.update(start_acceleration=float(rng.uniform(0.0, 0.1)))
    return MODES[mode], kwargs


def run(seed: int) -> tuple[str, str, list]:
    """(outcome, mode, findings) of case ``seed``: findings are (kind, joint, ratio, t) other than the step of a
    free stop."""
    case = sweep.draw(seed, largest_grid=150)
    a, path, limits, kwargs = sweep.build(case)
    if isinstance(path, pp.InvalidInput):
        return "InvalidInput", "", []
    mode, kwargs = options(seed, kwargs)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            result = pp.plan(path, limits, robot=a.robot, **kwargs)
    except (pp.Infeasible, pp.InvalidInput) as err:
        return type(err).__name__, mode, []
    findings = sweep.check_plan(a, path, limits, result, max_samples=6000)
    if kwargs.get("start_acceleration") == "free" and kwargs.get("stops"):
        samples = result.sample(1e-3)
        t_stop = np.interp(kwargs["stops"], samples.s, samples.t)
        findings = [f for f in findings if not (f.kind == "fd jerk" and np.min(np.abs(t_stop - f.t_s)) <= 5e-3)]
    if not result.report.passed:
        findings.append(sweep.Finding("own report failed", 0, 0.0, 0.0, ""))
    return "plan", mode, [(f.kind, f.joint, f.ratio, f.t_s) for f in findings]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    started, outcomes, bad = time.perf_counter(), Counter(), 0
    for seed in range(args.seed, args.seed + args.cases):
        outcome, mode, findings = run(seed)
        outcomes[(outcome, mode) if outcome == "plan" else outcome] += 1
        if findings:
            bad += 1
            print(f"seed {seed} ({mode}): " + "; ".join(f"{k} j{j} {100 * r:.2f} % at t = {t:.4g} s"
                                                        for k, j, r, t in findings), flush=True)
    for key, count in sorted(outcomes.items(), key=str):
        print(f"{key}: {count}")
    print(f"plans with findings: {bad}; wall {time.perf_counter() - started:.0f} s")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
