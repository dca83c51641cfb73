"""The seeded sweep of benchmarks/sweep.py: random robots, paths, limits, methods, grids and boundary speeds,
each returned plan checked independently of pathpacer's own report (finite differences of the sampled
positions, inverse dynamics from our own Pinocchio model of the URDF, positions against the ranges), each
error judged (an Infeasible's excess re-planned). A few hundred cheap cases here, thousands behind `slow`."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import sweep  # noqa: E402


def _failures(outcomes):
    bad = []
    for o in outcomes:
        if o.findings or o.problems or o.outcome == "crash":
            bad.append((o.seed, o.robot, o.path_kind, o.method, o.grid, o.outcome, o.findings, o.problems,
                        o.message[:300] if o.outcome == "crash" else ""))
    return bad


def test_a_few_hundred_random_problems_plan_within_their_limits_or_fail_with_the_right_error():
    outcomes = [sweep.run(seed, cross_check=False, largest_grid=80, max_samples=3000) for seed in range(150)]
    summary = sweep.summarise(outcomes)
    assert summary["outcomes"].get("plan", 0) >= 50, summary
    assert not _failures(outcomes), _failures(outcomes)


@pytest.mark.slow
def test_thousands_of_random_problems():
    outcomes = [sweep.run(seed) for seed in range(1000, 4000)]
    assert not _failures(outcomes), _failures(outcomes)
