"""Regression tests for the defect classes of issue 9 (a seeded sweep found plans that broke limits while their
own report passed, and errors of the wrong type); each test failed before its fix."""

import numpy as np
import pytest

import pathpacer as pp


# class 6: the problem reaches the solvers in a time unit of its own (z of order one)

@pytest.mark.parametrize("amplitude", [1e-4, 1e-6])
def test_socp_on_a_tiny_motion_matches_linear_and_rests_at_the_end(amplitude):
    robot = pp.robots.racer3()
    rng = np.random.default_rng(3)
    waypoints = np.array([0.3, 0.5, -0.8, 0.2, 0.6, 0.1]) + amplitude * rng.uniform(-1, 1, (4, 6))
    path = pp.JointPath.from_waypoints(waypoints)
    linear = pp.plan(path, robot=robot, method="linear", grid=100)
    socp = pp.plan(path, robot=robot, method="socp", grid=100)
    # before: socp 1.6x (1e-4 rad) and 250x (1e-6 rad) longer, solved to reduced accuracy, ṡ ≠ 0 at the end
    assert socp.duration_s == pytest.approx(linear.duration_s, rel=1e-5)
    assert socp.path_speed[-1] == 0.0 and socp.path_speed[0] == 0.0
    assert not any("reduced accuracy" in note for note in socp.notes)
