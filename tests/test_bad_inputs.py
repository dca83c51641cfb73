"""Bad input raises InvalidInput naming the input, the joint and the value."""

import numpy as np
import pytest
from paths import RACER3_WAYPOINTS

import pathpacer as pp

PATH = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)


@pytest.mark.parametrize("limits, words", [
    (pp.Limits(velocity=[1, 1, -2, 1, 1, 1]), ["velocity", "joint 3", "-2"]),
    (pp.Limits(velocity=[1, 1, 1]), ["velocity", "3 values", "6 joints"]),
    (pp.Limits(acceleration=[1, 1, 1, 1, np.nan, 1]), ["acceleration", "joint 5", "nan"]),
    (pp.Limits(velocity=2.0, min_velocity=[-1, -1, -1, -1, 0.5, -1]), ["min_velocity", "joint 5", "0.5"]),
    (pp.Limits(velocity=2.0, jerk=100.0), ["jerk", "piecewise-linear"]),
    (pp.Limits(velocity=2.0, torque=50.0), ["torque", "robot"]),
    (pp.Limits(), ["no limit"]),
])
def test_bad_limits_name_the_limit_joint_and_value(limits, words):
    with pytest.raises(pp.InvalidInput) as caught:
        pp.plan(PATH, limits)
    for word in words:
        assert word in str(caught.value)


@pytest.mark.parametrize("options, words", [
    ({"method": "fastest"}, ["method", "'fastest'"]),
    ({"grid": 1}, ["grid"]),
    ({"grid": np.array([0.0, 0.5, 0.4, 1.0])}, ["strictly increasing"]),
    ({"grid": np.array([0.0, 0.5, 0.9])}, ["path start", "end"]),
    ({"start_speed": -1.0}, ["start_speed", "-1"]),
    ({"row_rule": "edges"}, ["row_rule"]),
    ({"tolerance": 0.0}, ["tolerance", "1e-06"]),
    ({"points_per_interval": 1.5}, ["points_per_interval", "1.5"]),
    ({"max_repairs": -1}, ["max_repairs", "-1"]),
    ({"start_speed": "0.1"}, ["start_speed", "'0.1'"]),
    ({"method": "bspline", "degree": 1}, ["degree", "linear"]),
    ({"method": "bspline", "control_points": 500}, ["control_points", "500"]),
])
def test_bad_plan_options_are_named(options, words):
    with pytest.raises(pp.InvalidInput) as caught:
        pp.plan(PATH, pp.Limits(velocity=2.0), **options)
    for word in words:
        assert word in str(caught.value)


def test_bad_waypoints_are_named():
    with pytest.raises(pp.InvalidInput, match="waypoints 2 and 3 are identical"):
        pp.JointPath.from_waypoints([[0, 0], [1, 1], [1, 1], [2, 0]])
    with pytest.raises(pp.InvalidInput, match="waypoint 2, joint 1 is nan"):
        pp.JointPath.from_waypoints([[0, 0], [np.nan, 1]])
    with pytest.raises(pp.InvalidInput, match="m ≥ 2"):
        pp.JointPath.from_waypoints([[0, 0]])
    with pytest.raises(pp.InvalidInput, match="scipy spline"):
        pp.JointPath([[0, 1], [2, 3]])


def test_a_path_with_another_joint_count_than_the_robot_is_refused():
    with pytest.raises(pp.InvalidInput, match="2 joints but the path has 6"):
        pp.plan(PATH, robot=pp.robots.planar2())


def test_bad_sampling_rate_and_urdf_file_are_named():
    result = pp.plan(PATH, pp.Limits(velocity=2.0, acceleration=5.0), grid=20)
    with pytest.raises(pp.InvalidInput, match="dt_s"):
        result.sample(0.0)
    with pytest.raises(pp.InvalidInput, match="no file at"):
        pp.Robot.from_urdf("/nonexistent/robot.urdf")


def test_negative_friction_is_refused_with_the_joint_named():
    with pytest.raises(pp.InvalidInput, match="viscous_friction of joint 2"):
        pp.robots.planar2().with_friction(viscous=[0.1, -0.2])
