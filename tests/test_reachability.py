"""The reachability solver (the default for method "linear") against the exact LP (HiGHS), closed forms, and the
solver registry."""

from types import SimpleNamespace

import numpy as np
import pytest
from paths import random_racer3_path

import pathpacer as pp
from pathpacer import _core, compiled_linear
from pathpacer.families import PiecewiseLinearFamily, inner_points
from pathpacer.formulations.points import EvaluationPoints
from pathpacer.formulations.rows import velocity_caps
from pathpacer.kinds import AtPoints
from pathpacer.solvers import BACKENDS, Backend
from pathpacer.solvers.highs import solve_lp
from pathpacer.solvers.reachability import Reachability, shortfall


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


@pytest.mark.parametrize("seed, viscous", [(3, False), (4, True)])
def test_the_reachable_sets_tops_bound_the_exact_lps_optimum_at_every_node(seed, viscous, monkeypatch):
    robot = pp.robots.racer3(friction=viscous)
    path = random_racer3_path(seed)
    bounds = pp.Limits(torque=0.4 * robot.effort_limit).merged_over(robot.limits()).replace(jerk=None).bounds(6)
    grid = np.linspace(0.0, 1.0, 101)
    family, node_caps, batch = linear_setting(path, robot, grid, bounds)
    engine = Reachability(family, bounds, node_caps, 0.0, 0.0)
    reference = engine.solve([batch]).x if viscous else None
    seen, solve = [], _core.reachability
    monkeypatch.setattr(_core, "reachability", lambda *args: seen.append(solve(*args, tops=True)) or seen[-1])
    greedy = engine.solve([batch], reference)
    z, failed, top = seen[-1]
    exact = solve_lp(family.problem(engine.rows([batch], reference), node_caps, 0.0, 0.0))
    assert failed == -1 and np.all(top >= z)
    # no profile that keeps the rows has more z at a node than its top (HiGHS keeps rows to 1e-7)
    assert np.all(exact.x <= top * (1 + 1e-6) + 1e-9)
    bound = shortfall(z, top, family.objective_weights())
    assert exact.objective / greedy.objective - 1 <= bound + 1e-9
    assert bound < 5e-3  # measured 1.3e-3 … 2.8e-3 on random Racer3 paths at N = 100


def z1_near_duplicate_path():
    """Sweep case 13 (benchmarks/sweep.py draw(13)): the Z1 arm, a not-a-knot cubic through 8 waypoints of which
    the last two lie 3.4e-5 rad apart, with the URDF's effort limits and these velocity and acceleration limits."""
    from arms import FAST
    from scipy.interpolate import CubicSpline
    waypoints = np.array([
        [0.24641055597852266, 1.8132336685508452, -1.1235050558031363, 0.07047163950421717, 0.5182661371755215,
         1.1201978480623827],
        [0.8832658327800763, 1.312151413744304, -1.740845012214363, 0.0407408411079624, 0.18664023464745802,
         -0.8530221559056854],
        [0.14011001116742233, 1.4020149833893814, -2.0856926984458775, -0.11092663157899728, -0.12107360714657488,
         1.1646242266304514],
        [-1.0496497467853754, 2.0557146191940423, -0.9107525568394598, 0.13638630362369364, -0.37830058680742673,
         0.7321276442011455],
        [-0.7975207277804816, 1.2440530529656555, -1.224227794443203, -0.10217289988676763, -0.04726146617775305,
         -0.4947198517423674],
        [-1.0903589699771434, 1.297630697025651, -1.0166244011056325, 0.45119663774177393, -0.5067110119894725,
         0.13315534697945228],
        [-0.34449199990772705, 1.348622053010354, -0.8076307858413552, 0.4225982912596293, 0.00844138553127487,
         0.01880205338089285],
        [-0.3444920259503396, 1.34862957493216, -0.8076638709242626, 0.4225704179680665, 0.00846015948226554,
         0.0188166459515385]])
    _, urdf, joints = next(arm for arm in FAST if arm[0] == "z1")
    robot = pp.Robot.from_urdf(pp.robots.example_robot_data(urdf), joints=joints)
    path = pp.JointPath(CubicSpline(np.linspace(0.0, 19.476093197211675, 8), waypoints, bc_type="not-a-knot"))
    return robot, path, pp.Limits(velocity=0.7633196703273136, acceleration=12.917182770341952)


def test_on_a_coarse_grid_far_from_monotone_rows_the_tops_show_how_far_the_greedy_profile_may_be_short(monkeypatch):
    """Along this path at N = 21 most rows are far from monotone: the greedy profile nearly stops at three nodes
    (z ≈ 1e-12) and takes 16.62 s, the exact LP's plan 14.21 s (docs/methods.md, "Reachability and the exact LP":
    plan such grids with solver="highs", or finer). The tops see it: they allow 28 % more ∫z than the greedy
    profile has (the LP's optimum has 11.5 % more), where on the arms' paths at N = 100 they allow < 0.6 %."""
    robot, path, limits = z1_near_duplicate_path()
    seen, solve = [], _core.reachability
    monkeypatch.setattr(_core, "reachability", lambda *args: seen.append(solve(*args, tops=True)) or seen[-1])
    monkeypatch.setattr(compiled_linear, "serves", lambda settings, rest: False)
    greedy = pp.plan(path, limits, robot=robot, grid=21)
    z, failed, top = seen[0]
    monkeypatch.undo()
    exact = pp.plan(path, limits, robot=robot, grid=21, solver="highs")
    weights = np.full(22, 1 / 21)
    weights[[0, -1]] *= 0.5
    assert failed == -1 and greedy.report.passed and exact.report.passed
    assert exact.duration_s < 0.9 * greedy.duration_s
    assert shortfall(z, top, weights) > 0.2


def test_a_rest_start_or_a_start_box_that_holds_zero_is_within_the_first_controllable_set(monkeypatch):
    """(issue 9's finding on sweep case 13) the backward pass's two-variable LP at interval 0 put the lower end
    of K_0 at 1e-17 (rounding) and shrank it above z_0 = 0: the rest start, and a start box [0, 1e-12 … 1e-3],
    were called infeasible although HiGHS keeps every row with z_0 = 0; the plan then fell back to HiGHS."""
    robot, path, limits = z1_near_duplicate_path()
    seen, solve = [], _core.reachability
    monkeypatch.setattr(_core, "reachability", lambda *args: seen.append(args) or solve(*args))
    monkeypatch.setattr(compiled_linear, "serves", lambda settings, rest: False)
    pp.plan(path, limits, robot=robot, grid=21)
    interval, alpha, beta, lower, upper, col_lower, col_upper = seen[0]
    for first in (0.0, 1e-12, 1e-6, 1e-3):
        up = col_upper.copy()
        up[0] = first
        z, failed, top = solve(interval, alpha, beta, lower, upper, col_lower, up)
        assert failed == -1 and z[0] == 0.0, first
        activity = alpha * z[interval] + beta * z[interval + 1]
        assert np.all(activity <= upper + 1e-9 * np.maximum(1, np.abs(upper))), first
        assert np.all(activity >= lower - 1e-9 * np.maximum(1, np.abs(lower))), first
