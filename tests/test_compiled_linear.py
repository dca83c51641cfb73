"""The compiled route of a linear plan (pathpacer.compiled_linear: rows, solve and check in a few compiled calls)
gives the general route's rows, profile and report, and hands every plan it does not serve or cannot finish to it."""

import numpy as np
import pytest
from scipy.interpolate import make_interp_spline

import pathpacer as pp
from pathpacer import _core, compiled_linear
from pathpacer.families import LINEAR_ROW_SPACING
from pathpacer.path import PathSamples
from pathpacer.verify import extra_points

COULOMB_ONLY = pp.robots.racer3().with_friction(viscous=0.0)  # reversal points, and a route for its torque


def both_routes(monkeypatch, path, limits=None, robot=None, **options):
    """(compiled, general) results of the same plan, and how often the compiled route ran to the end."""
    finished = []
    plan = compiled_linear.plan

    def counting(*args):
        result = plan(*args)
        finished.append(result is not None)
        return result
    monkeypatch.setattr(compiled_linear, "plan", counting)
    compiled = pp.plan(path, limits, robot=robot, **options)
    monkeypatch.setattr(compiled_linear, "serves", lambda settings, rest: False)
    general = pp.plan(path, limits, robot=robot, **options)
    monkeypatch.undo()
    return compiled, general, finished


def assert_same_plan(compiled, general):
    np.testing.assert_allclose(compiled.z, general.z, rtol=1e-12, atol=1e-12 * general.z.max())
    assert compiled.duration_s == pytest.approx(general.duration_s, rel=1e-12)
    # the rows are the same, but the solver meets them in another order: z agrees to rounding, and so do the
    # check's values, its peaks' places and times (measured: bit for bit on most plans, 1e-15 on the others)
    assert compiled.report.summary() == general.report.summary()
    assert [(c.limit, c.joint) for c in compiled.report.checks] == [(c.limit, c.joint) for c in general.report.checks]
    for field in ("ratio", "s", "t_s", "value"):
        np.testing.assert_allclose([getattr(c, field) for c in compiled.report.checks],
                                   [getattr(c, field) for c in general.report.checks], rtol=1e-12, atol=1e-12)
    for a, b in zip(compiled.report.violating_points, general.report.violating_points):
        np.testing.assert_array_equal(a, b)
    assert (compiled.method, compiled.row_rule, compiled.status, compiled.notes) == \
        (general.method, general.row_rule, general.status, general.notes)


@pytest.mark.parametrize("seed, grid, torque, options", [
    (0, 100, False, {}),
    (1, 37, True, {}),                                     # Coulomb friction: rows and checks at reversals
    (2, 400, True, {}),
    (3, 20, False, {"start_speed": 0.4, "end_speed": 0.2}),
    (4, 60, True, {"stops": [0.5], "dwell_s": 0.1}),
    (5, np.sort(np.r_[0.0, np.random.default_rng(5).uniform(0, 1, 70), 1.0]), True, {}),  # a non-uniform grid
])
def test_the_compiled_route_gives_the_general_routes_plan(monkeypatch, seed, grid, torque, options):
    robot = COULOMB_ONLY
    path = pp.paths.random_joint_path(robot, seed)
    limits = pp.Limits(velocity=robot.velocity_limit, acceleration=robot.acceleration_limit,
                       torque=0.7 * robot.effort_limit if torque else None)
    compiled, general, finished = both_routes(monkeypatch, path, limits, robot if torque else None, grid=grid,
                                              **options)
    assert finished == [True]
    assert_same_plan(compiled, general)
    assert compiled.report.passed and not general.report.repairs


def test_the_compiled_rows_are_the_general_routes_rows(monkeypatch):
    """Every row (both interval ends, inner points, reversal points; velocity, acceleration, torque) the
    general route hands the reachability solver, the compiled one builds, to rounding."""
    robot = COULOMB_ONLY
    path = pp.paths.random_joint_path(robot, 1)
    limits = pp.Limits(torque=0.6 * robot.effort_limit)
    seen = {}
    solve = _core.reachability

    def spy(*args):
        seen["rows"] = args
        return solve(*args)
    monkeypatch.setattr(_core, "reachability", spy)
    monkeypatch.setattr(compiled_linear, "serves", lambda settings, rest: False)
    result = pp.plan(path, limits, robot=robot, grid=50)
    monkeypatch.undo()
    grid, bounds = result.profile.grid, result.limits
    extra_k, extra_theta = extra_points(path, grid, robot)
    assert extra_k.size  # the Racer3 reverses joints on this path: rows on both sides of each reversal

    def project(q, dq, ddq):
        dynamics = robot.project(PathSamples(None, q, dq, ddq, None))
        return tuple(np.ascontiguousarray(x) for x in (dynamics.a, dynamics.b, dynamics.c))
    sides = tuple(compiled_linear._sides(bounds.get(name)) for name in compiled_linear.KINDS)
    interval, alpha, beta, lower, upper, col_lower, col_upper, _ = _core.linear_rows(
        *path._polynomial_pieces(), path._x_start, path._x_length, grid, LINEAR_ROW_SPACING, extra_k, extra_theta,
        sides, 0.0, 0.0, np.empty(0, dtype=np.int64), project)
    mine = np.stack([interval, alpha, beta, lower, upper], axis=1)
    theirs = np.stack([np.asarray(x, dtype=float) for x in seen["rows"][:5]], axis=1)
    assert mine.shape == theirs.shape and mine.shape[0] > 50 * 4 * 6 * 2
    order = lambda rows: rows[np.lexsort(rows.T[::-1])]  # noqa: E731 (rows sorted by interval, α, β, …)
    np.testing.assert_allclose(order(mine), order(theirs), rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(col_lower, seen["rows"][5])
    np.testing.assert_array_equal(col_upper, seen["rows"][6])


@pytest.mark.parametrize("why", ["frame limit", "viscous friction", "midpoint rule", "exact LP", "b-spline path"])
def test_plans_the_compiled_route_does_not_serve_take_the_general_one(monkeypatch, why):
    robot = pp.robots.racer3()  # viscous friction
    path = pp.paths.random_joint_path(robot, 2)
    limits, options = pp.Limits(acceleration=robot.acceleration_limit), {}
    if why == "frame limit":
        limits = pp.Limits(frames=[pp.FrameLimits(robot.tool_link(), linear_speed=1.0)])
    elif why == "viscous friction":
        limits = pp.Limits(torque=robot.effort_limit)
    elif why == "midpoint rule":
        options = {"row_rule": "midpoint"}
    elif why == "exact LP":
        options = {"solver": "highs"}
    else:  # a spline with no polynomial pieces of its own (Bernstein coefficients)
        from scipy.interpolate import BPoly
        path = pp.JointPath(BPoly(0.5 * np.random.default_rng(0).random((6, 1, 6)), [0.0, 1.0]))
    ran = []
    monkeypatch.setattr(compiled_linear, "plan", lambda *args: ran.append(1))
    result = pp.plan(path, limits, robot=robot, grid=40, **options)
    assert not ran and result.report.passed


def test_a_plan_the_compiled_route_cannot_finish_is_planned_again_by_the_general_one(monkeypatch):
    """An infeasible torque limit: the compiled pass finds no profile, the general route's diagnosis names it;
    the error is the one the general route gives alone."""
    robot = COULOMB_ONLY
    path = pp.paths.random_joint_path(robot, 0)
    limits = pp.Limits(torque=0.05 * robot.effort_limit)  # below what gravity needs
    finished = []
    plan = compiled_linear.plan
    monkeypatch.setattr(compiled_linear, "plan", lambda *args: finished.append(plan(*args)))
    with pytest.raises(pp.Infeasible) as compiled:
        pp.plan(path, limits, robot=robot, grid=40)
    assert finished == [None]
    monkeypatch.setattr(compiled_linear, "serves", lambda settings, rest: False)
    with pytest.raises(pp.Infeasible) as general:
        pp.plan(path, limits, robot=robot, grid=40)
    assert str(compiled.value) == str(general.value)


def test_a_path_of_many_joints_plans_alike_on_both_routes(monkeypatch):
    """More joints than the compiled path evaluation holds side by side (8): evaluated 8 at a time."""
    rng = np.random.default_rng(11)
    path = pp.JointPath(make_interp_spline(np.linspace(0, 1, 6), rng.uniform(-1, 1, (6, 11)), k=5))
    s = np.linspace(0, 1, 333)
    samples = path.evaluate(s)
    for order, name in enumerate(("q", "dq", "ddq", "dddq")):
        np.testing.assert_allclose(getattr(samples, name), path.spline.derivative(order)(s) if order else path.spline(s),
                                   rtol=0, atol=1e-12 * max(1.0, np.abs(getattr(samples, name)).max()))
    compiled, general, finished = both_routes(monkeypatch, path, pp.Limits(velocity=1.0, acceleration=3.0), grid=200)
    assert finished == [True]
    assert_same_plan(compiled, general)


def test_a_plan_that_needs_a_repair_is_repaired_by_the_general_route(monkeypatch):
    """On this 11-joint path the velocity passes its limit between the rows at N = 100 (by 0.13 %, where the
    joint with the smallest cap changes): the compiled route's check fails, and the general route repairs."""
    rng = np.random.default_rng(11)
    path = pp.JointPath(make_interp_spline(np.linspace(0, 1, 6), rng.uniform(-1, 1, (6, 11)), k=5))
    compiled, general, finished = both_routes(monkeypatch, path, pp.Limits(velocity=1.0, acceleration=3.0), grid=100)
    assert finished == [False]
    assert len(compiled.report.repairs) == 1 and compiled.report.passed
    assert_same_plan(compiled, general)
