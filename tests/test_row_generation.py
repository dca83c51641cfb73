"""Row generation for the B-spline LP against the whole LP: two routes to one optimum."""

from types import SimpleNamespace

import numpy as np
import pytest
from paths import RACER3_WAYPOINTS, random_racer3_path

import pathpacer as pp
from pathpacer.families import BSplineFamily
from pathpacer.formulations.rows import build_rows, velocity_caps
from pathpacer.kinds import AtPoints
from pathpacer.row_generation import RowGeneration
from pathpacer.solvers.highs import solve_lp

N = 60


def setting(path, robot, jerk_factor=0.5):
    limits = pp.Limits(jerk=jerk_factor * pp.robots.RACER3_JERK_LIMIT).merged_over(robot.limits())
    bounds = limits.bounds(6)
    grid = np.linspace(0.0, 1.0, N + 1)
    family = BSplineFamily(grid, 37, 3, pp.solvers.BACKENDS["highs"])
    points = family.initial_points("safe")
    s = points.positions(grid)
    samples = path.evaluate(s)
    at = AtPoints(samples, robot.project(samples))
    batch = SimpleNamespace(index=np.arange(s.size), maps=family.point_maps(points), at=at,
                            caps=velocity_caps(at, bounds),
                            velocity=np.ones(s.size, dtype=bool), coarse=(points.theta == 0) | (points.theta == 1),
                            positions=s)
    return family, bounds, batch


def whole_lp_optimum(family, bounds, batch, x_reference):
    z_reference = None if x_reference is None else batch.maps.value @ x_reference
    rows = build_rows(batch.maps, batch.at, bounds, velocity_rows=batch.velocity,
                      z_reference=z_reference, z_caps=batch.caps)
    outcome = solve_lp(family.problem(rows, family.column_caps(None), 0.0, 0.0))
    return outcome, rows


def broken_by(rows, x):
    """The worst row's excess, relative to its bound (free rows never break)."""
    Ax = rows.A @ x
    nearest = np.fmin(np.abs(rows.lower), np.abs(rows.upper))
    scale = np.maximum(1.0, np.where(np.isfinite(nearest), nearest, 1.0))
    return float(np.max(np.fmax(Ax - rows.upper, rows.lower - Ax) / scale))


@pytest.mark.parametrize("seed, viscous", [(0, False), (1, True), (2, False), (3, True)])
def test_row_generation_reaches_the_whole_lps_optimum_without_and_with_a_reference(seed, viscous):
    robot = pp.robots.racer3()
    if viscous:
        robot = robot.with_friction(viscous=[6.0, 6.0, 3.0, 1.0, 0.8, 0.5])
    family, bounds, batch = setting(random_racer3_path(seed), robot)
    engine = RowGeneration(family, bounds, family.column_caps(None), 0.0, 0.0)
    reference = None
    for _ in range(3):  # the jerk-free start, then two steps linearised at the last optimum
        generated = engine.solve([batch], reference)
        whole, rows = whole_lp_optimum(family, bounds, batch, reference)
        assert generated.objective == pytest.approx(whole.objective, rel=1e-9)
        assert broken_by(rows, generated.x) < 1e-8, "the generated optimum keeps every row, held or not"
        assert engine.lp.n_rows < 0.5 * rows.count, "it held only a part of the rows"
        reference = generated.x


def test_a_coarse_start_is_a_relaxation_and_the_next_solve_completes_it():
    family, bounds, batch = setting(pp.JointPath.from_waypoints(RACER3_WAYPOINTS), pp.robots.racer3())
    engine = RowGeneration(family, bounds, family.column_caps(None), 0.0, 0.0)
    coarse = engine.solve([batch], None, coarse=True)
    fine = engine.solve([batch], None)
    whole, _ = whole_lp_optimum(family, bounds, batch, None)
    assert coarse.objective >= fine.objective * (1 - 1e-12)
    assert fine.objective == pytest.approx(whole.objective, rel=1e-9)


def test_swapped_tangent_rows_give_the_same_optimum_as_a_fresh_model():
    family, bounds, batch = setting(random_racer3_path(7), pp.robots.racer3(), jerk_factor=0.3)
    live = RowGeneration(family, bounds, family.column_caps(None), 0.0, 0.0)
    start = live.solve([batch], None)
    step = live.solve([batch], start.x)
    fresh = RowGeneration(family, bounds, family.column_caps(None), 0.0, 0.0).solve([batch], start.x)
    assert step.objective == pytest.approx(fresh.objective, rel=1e-9)
    second = live.solve([batch], step.x)
    assert second.iterations < fresh.iterations, "the swapped rows kept their basis: a warm step is short"


def test_without_velocity_limits_the_bspline_lp_is_still_bounded_and_solved():
    # no velocity rows to start from: the first subset leaves the objective unbounded, so every row is held
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    limits = pp.Limits(acceleration=pp.robots.RACER3_ACCELERATION_LIMIT)
    smooth = pp.plan(path, limits, method="bspline", grid=100)
    linear = pp.plan(path, limits, grid=100)
    assert smooth.report.passed
    assert smooth.duration_s == pytest.approx(linear.duration_s, rel=5e-3)


def test_holding_every_row_after_a_few_rounds_gives_the_same_optimum(monkeypatch):
    import pathpacer.row_generation as row_generation
    family, bounds, batch = setting(random_racer3_path(8), pp.robots.racer3())
    generated = RowGeneration(family, bounds, family.column_caps(None), 0.0, 0.0).solve([batch])
    monkeypatch.setattr(row_generation, "ESCALATE_AFTER", 1)
    escalated = RowGeneration(family, bounds, family.column_caps(None), 0.0, 0.0)
    outcome = escalated.solve([batch])
    whole, rows = whole_lp_optimum(family, bounds, batch, None)
    assert outcome.objective == pytest.approx(generated.objective, rel=1e-9)
    assert escalated.lp.n_rows == np.count_nonzero(np.isfinite(rows.lower) | np.isfinite(rows.upper))


def test_a_start_basis_the_simplex_cannot_use_falls_back_to_the_slack_basis(monkeypatch):
    # HiGHS refuses a nearly singular start basis ("excessive dual values", seen before the end nodes were
    # kept out of the guess); make its first solve fail that way and check the fallback
    from pathpacer.solvers.highs import LiveLp
    from pathpacer.solvers.status import SolverOutcome, Status
    family, bounds, batch = setting(random_racer3_path(9), pp.robots.racer3())
    solve, calls, fell_back = LiveLp.solve, [], []

    def first_fails(self):
        calls.append(1)
        if len(calls) == 1:
            return SolverOutcome(Status.SOLVER_ERROR, None, np.nan, 0.0, "HiGHS", "Not Set")
        return solve(self)

    monkeypatch.setattr(LiveLp, "solve", first_fails)
    forget = LiveLp.forget_start
    monkeypatch.setattr(LiveLp, "forget_start", lambda self: fell_back.append(1) or forget(self))
    outcome = RowGeneration(family, bounds, family.column_caps(None), 0.0, 0.0).solve([batch])
    whole, _ = whole_lp_optimum(family, bounds, batch, None)
    assert fell_back == [1]
    assert outcome.status == Status.OPTIMAL and outcome.objective == pytest.approx(whole.objective, rel=1e-9)
