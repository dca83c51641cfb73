"""An infeasible job says which limit binds, on which joint, where along the path and by how much."""

import numpy as np
import pytest
from planar_arm import gravity_vector

import pathpacer as pp


def test_gravity_beyond_a_joint_torque_limit_names_torque_that_joint_and_the_place():
    robot = pp.robots.planar2()
    # joint 1 swings through horizontal (q1 = 0), where gravity needs the most torque
    path = pp.JointPath.from_waypoints([[-1.2, 0.0], [0.0, 0.0], [1.2, 0.0]])
    static = np.abs([gravity_vector(q)[0] for q in path.evaluate(np.linspace(0, 1, 201)).q])
    limit = 0.8 * static.max()
    with pytest.raises(pp.Infeasible) as caught:
        pp.plan(path, pp.Limits(velocity=[3, 4], torque=[limit, 25.0]), robot=robot, grid=100)
    err = caught.value
    assert err.limit == "torque" and err.joint == 1
    low, high = err.s_interval
    assert low <= 0.5 <= high, "the horizontal pose at s = 0.5 lies in the reported interval"
    assert "joint 1" in str(err) and "N·m" in str(err)


def test_the_elbow_joint_is_named_when_only_it_lacks_torque():
    robot = pp.robots.planar2()
    path = pp.JointPath.from_waypoints([[0.0, -1.0], [0.0, 1.0]])
    with pytest.raises(pp.Infeasible) as caught:
        pp.plan(path, pp.Limits(torque=[60.0, 2.0]), robot=robot, grid=50)
    assert caught.value.limit == "torque" and caught.value.joint == 2


def test_infeasible_reports_come_the_same_from_the_socp():
    robot = pp.robots.planar2()
    path = pp.JointPath.from_waypoints([[0.0, -1.0], [0.0, 1.0]])
    errors = []
    for method in ("linear", "socp"):
        with pytest.raises(pp.Infeasible) as caught:
            pp.plan(path, pp.Limits(torque=[60.0, 2.0]), robot=robot, grid=50, method=method)
        errors.append(caught.value)
    lp, socp = errors
    assert socp.limit == lp.limit == "torque" and socp.joint == lp.joint == 2
    assert socp.s_interval == pytest.approx(lp.s_interval)
    assert socp.excess == pytest.approx(lp.excess, rel=1e-6) and socp.excess > 0


def test_the_bspline_method_names_the_same_limit_and_joint_from_its_generated_rows():
    # row generation holds only broken rows; the diagnosis builds every row at every point
    robot = pp.robots.planar2()
    path = pp.JointPath.from_waypoints([[-1.2, 0.0], [0.0, 0.0], [1.2, 0.0]])
    static = np.abs([gravity_vector(q)[0] for q in path.evaluate(np.linspace(0, 1, 201)).q])
    limits = pp.Limits(velocity=[3, 4], torque=[0.8 * static.max(), 25.0], jerk=1e4)
    errors = []
    for method in ("linear", "bspline"):
        with pytest.raises(pp.Infeasible) as caught:
            pp.plan(path, limits.replace(jerk=None) if method == "linear" else limits, robot=robot, grid=100,
                    method=method)
        errors.append(caught.value)
    linear, smooth = errors
    assert smooth.limit == linear.limit == "torque" and smooth.joint == linear.joint == 1
    assert smooth.s_interval[0] <= 0.5 <= smooth.s_interval[1]
    # its smallest raise is its own (a smooth z passes the stretch otherwise than a piecewise-linear one):
    # a little more plans, a little less does not
    limit = limits.torque[0]
    pp.plan(path, limits.replace(torque=[limit + 1.02 * smooth.excess, 25.0]), robot=robot, grid=100,
            method="bspline")
    with pytest.raises(pp.Infeasible):
        pp.plan(path, limits.replace(torque=[limit + 0.9 * smooth.excess, 25.0]), robot=robot, grid=100,
                method="bspline")
