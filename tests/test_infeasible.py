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
