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
