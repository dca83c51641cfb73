"""The reachability solver (the default for method "linear") against the exact LP (HiGHS), closed forms, and the
solver registry."""

from types import SimpleNamespace

import numpy as np
import pytest
from paths import random_racer3_path

import pathpacer as pp
from pathpacer.families import PiecewiseLinearFamily, inner_points
from pathpacer.formulations.points import EvaluationPoints
from pathpacer.formulations.rows import velocity_caps
from pathpacer.kinds import AtPoints
from pathpacer.solvers import BACKENDS, Backend
from pathpacer.solvers.highs import solve_lp
from pathpacer.solvers.reachability import Reachability


def linear_setting(path, robot, grid, bounds, z_reference_from=None):
    """One batch of the safe rule's points with its rows, as plan() makes it."""
    family = PiecewiseLinearFamily(grid, "linear", BACKENDS["reachability"])
    points = EvaluationPoints.for_rule(grid.size - 1, "safe").joined(inner_points(grid, 1 / 300))
    s = points.positions(grid)
    samples = path.evaluate(s)
    at = AtPoints(samples, robot.project(samples))
    node_caps = velocity_caps(AtPoints(path.evaluate(grid)), bounds)
    maps = family.point_maps(points)
    batch = SimpleNamespace(index=np.arange(s.size), maps=maps, at=at,
                            caps=family.caps_at_points(maps, node_caps, at, bounds), velocity=points.velocity,
                            fixed_rows=None)
    return family, node_caps, batch


@pytest.mark.parametrize("seed, viscous", [(3, False), (4, True), (5, True)])
def test_the_greedy_profile_keeps_every_row_and_the_exact_lp_gains_little_on_it(seed, viscous):
    robot = pp.robots.racer3(friction=viscous)
    path = random_racer3_path(seed)
    bounds = pp.Limits(torque=0.4 * robot.effort_limit).merged_over(robot.limits()).replace(jerk=None).bounds(6)
    grid = np.linspace(0.0, 1.0, 101)
    family, node_caps, batch = linear_setting(path, robot, grid, bounds)
    engine = Reachability(family, bounds, node_caps, 0.0, 0.0)
    reference = engine.solve([batch]).x if viscous else None  # a viscous step linearises around an iterate
    greedy = engine.solve([batch], reference)
    rows = engine.rows([batch], reference)
    activity = rows.A @ greedy.x
    broken = np.maximum(activity - rows.upper, rows.lower - activity)  # rows read in units of their limits
    assert broken.max() <= 1e-9, "every row holds to 1e-9 of its limit"
    assert np.all(greedy.x <= node_caps * (1 + 1e-12)) and np.all(greedy.x >= 0)
    exact = solve_lp(family.problem(rows, node_caps, 0.0, 0.0))
    # the exact LP maximises ∫z: the greedy profile, feasible for it, cannot beat it; it comes within 0.5 %
    # (measured on seeds 3-8: 6e-5 to 2.4e-3 less ∫z, the rows broken by at most 1.1e-15 of their limits)
    assert greedy.objective <= exact.objective * (1 + 1e-9)
    assert greedy.objective >= exact.objective * (1 - 5e-3)


def test_with_monotone_rows_the_greedy_profile_is_the_lps_optimum_on_a_non_uniform_grid_with_moving_ends():
    # a straight single-joint path: q' constant, q'' = 0, so every acceleration row is ½ q' z' (opposite signs on
    # z_k and z_{k+1}) and the greedy profile is z = min(z_0 + 2 a s/q', v²/q'², z_T + 2 a (1 − s)/q'), node by node
    path = pp.JointPath.from_waypoints([[0.0], [2.0]])
    limits = pp.Limits(velocity=1.5, acceleration=3.0)
    grid = np.sort(np.concatenate([[0.0, 1.0], np.random.default_rng(1).uniform(0, 1, 40)]))
    greedy = pp.plan(path, limits, grid=grid, start_speed=0.3, end_speed=0.5)
    exact = pp.plan(path, limits, grid=grid, start_speed=0.3, end_speed=0.5, solver="highs")
    d = 2.0
    expected = np.minimum.reduce([0.3**2 + 2 * 3.0 * grid / d, np.full(grid.size, (1.5 / d) ** 2),
                                  0.5**2 + 2 * 3.0 * (1 - grid) / d])
    np.testing.assert_allclose(greedy.z, expected, rtol=1e-11)
    np.testing.assert_allclose(exact.z, expected, rtol=1e-7)
    assert greedy.duration_s == pytest.approx(exact.duration_s, rel=1e-9)


@pytest.mark.parametrize("seed", [11, 12])
def test_on_a_fine_grid_the_greedy_duration_is_the_exact_lps(seed):
    # the LP's gain from alternating z near joint reversals shrinks with the spacing (docs/methods.md: at most
    # 3.7e-6 at N = 1000 on the paper's paths and ten random Racer3 paths)
    robot = pp.robots.racer3(friction=False)
    path, limits = random_racer3_path(seed), pp.Limits(torque=0.4 * robot.effort_limit)
    greedy = pp.plan(path, limits, robot=robot, grid=1000)
    exact = pp.plan(path, limits, robot=robot, grid=1000, solver="highs")
    assert greedy.report.passed
    assert exact.duration_s * (1 - 1e-9) <= greedy.duration_s <= exact.duration_s * (1 + 1e-5)


def test_an_infeasible_job_gets_the_same_diagnosis_from_either_solver():
    # ṡ = 5.4 at the start moves joint 1 at 2.7 rad/s (within 3), but braking from it needs 7.29 rad/s² (> 5)
    path = pp.JointPath.from_waypoints([[0.0, 0.0], [0.5, 0.2]])
    limits = pp.Limits(velocity=[3.0, 3.0], acceleration=[5.0, 5.0])
    errors = []
    for solver in ("reachability", "highs"):
        with pytest.raises(pp.Infeasible) as caught:
            pp.plan(path, limits, grid=100, start_speed=5.4, solver=solver)
        errors.append(caught.value)
    assert str(errors[0]) == str(errors[1])
    assert errors[0].limit == "acceleration" and errors[0].joint == 1


def test_the_registry_names_each_backends_methods_and_the_default_per_method():
    assert {"reachability", "highs", "clarabel"} <= set(pp.solvers.available_solvers())
    assert pp.solvers.DEFAULT == {"linear": "reachability", "bspline": "highs", "socp": "clarabel"}
    for name, backend in BACKENDS.items():
        assert pp.solvers.DEFAULT.keys() >= set(backend.methods) and backend.name == name
    path = pp.JointPath.from_waypoints([[0.0], [1.0]])
    result = pp.plan(path, pp.Limits(velocity=1.0, acceleration=2.0), grid=20)
    assert "reachability" in BACKENDS and result.status == pp.solvers.Status.OPTIMAL


def test_an_unknown_or_unsuitable_or_missing_solver_is_a_clear_error(monkeypatch):
    path = pp.JointPath.from_waypoints([[0.0], [1.0]])
    limits = pp.Limits(velocity=1.0, acceleration=2.0)
    with pytest.raises(pp.SolverNotFound, match="known solvers: 'reachability', 'highs', 'clarabel'"):
        pp.plan(path, limits, solver="gurobi")
    with pytest.raises(pp.InvalidInput, match="solver 'reachability' does not solve method 'bspline'.*'highs'"):
        pp.plan(path, limits, method="bspline", solver="reachability")
    missing = Backend("qpmagic", "qpmagic", ("linear",), False, 1e-9, ("qpmagic",), "pip install qpmagic", "absent")
    monkeypatch.setitem(BACKENDS, "qpmagic", missing)
    with pytest.raises(pp.SolverNotFound, match="install it with: pip install qpmagic"):
        pp.plan(path, limits, solver="qpmagic")
    assert "qpmagic" not in pp.solvers.available_solvers()
