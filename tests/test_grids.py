"""Non-uniform grids and grid convergence."""

import numpy as np
import pytest
from paths import RACER3_WAYPOINTS

import pathpacer as pp


def test_a_non_uniform_grid_gives_the_duration_of_a_uniform_one():
    robot = pp.robots.racer3(friction=False)
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    uniform = pp.plan(path, robot=robot, grid=400).duration_s
    u = np.linspace(0, 1, 201)
    clustered = 0.5 - 0.5 * np.cos(np.pi * u)  # dense near the ends, where the motion starts and stops
    result = pp.plan(path, robot=robot, grid=clustered)
    assert result.grid.size == 201
    assert result.duration_s == pytest.approx(uniform, rel=2e-3)


def test_duration_converges_as_the_grid_is_refined():
    robot = pp.robots.racer3(friction=False)
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    d = [pp.plan(path, robot=robot, grid=N).duration_s for N in (50, 100, 200, 400)]
    steps = np.abs(np.diff(d))
    assert steps[-1] < steps[0]
    assert steps[-1] < 1e-3 * d[-1]


@pytest.mark.parametrize("length", [1e-3, 1000.0])
def test_a_spline_on_any_parameter_domain_plans_like_one_on_zero_to_one(length):
    from scipy.interpolate import CubicSpline
    robot = pp.robots.planar2()
    Q = np.array([[0.2, -0.4], [1.0, 0.3], [0.1, 1.2], [-0.6, 0.5]])
    unit = pp.JointPath(CubicSpline(np.linspace(0, 1, 4), Q, bc_type="clamped"))
    scaled = pp.JointPath(CubicSpline(np.linspace(0, length, 4), Q, bc_type="clamped"))
    np.testing.assert_allclose(scaled.evaluate(np.array([0.3])).ddq, unit.evaluate(np.array([0.3])).ddq, rtol=1e-9)
    for method in ("linear", "socp"):
        reference = pp.plan(unit, robot=robot, method=method)
        result = pp.plan(scaled, robot=robot, method=method)
        assert result.status == pp.solvers.Status.OPTIMAL
        assert result.duration_s == pytest.approx(reference.duration_s, rel=1e-5)


def test_a_path_that_stops_at_a_node_with_only_velocity_limits_plans_within_them():
    # q' = 0 at s = 0.5: no velocity limit caps z at that node; its neighbours' midpoints do
    path = pp.JointPath.from_waypoints([[0.0], [1.0], [0.0]])
    result = pp.plan(path, pp.Limits(velocity=1.0), grid=10)
    assert result.report.passed
    assert np.abs(result.sample(1e-3).qd).max() <= 1.001
