"""Joint ranges hold like every other limit: the path is checked exactly before planning, a path that leaves a
range is refused (or, when asked, planned with a warning), degrees are recognised, `check` looks at positions,
and the monotone waypoint shape never passes its waypoints."""

from __future__ import annotations

import numpy as np
import pytest

import pathpacer as pp
from pathpacer.check import check_samples
from pathpacer.positions import check_positions

PANDA = pp.Robot.from_urdf(pp.robots.example_robot_data("panda_description/urdf/panda.urdf"),
                           joints=[f"panda_joint{i}" for i in range(1, 8)])
# joint 4 (range [-3.0718, -0.0698] rad) rises to just inside its upper end, unevenly: the quintic overshoots
# its last waypoint by 0.165 rad, out of the range
NEAR_THE_END = np.array([[0.0, -0.5, 0.0, -2.6, 0.0, 1.5, 0.0],
                         [0.1, -0.45, 0.05, -0.3, 0.05, 1.55, 0.05],
                         [1.5, 0.5, 1.0, -0.1, 1.0, 2.5, 1.5]])


def test_the_quintic_overshoot_beyond_a_range_is_refused_naming_joint_s_and_excess():
    path = pp.JointPath.from_waypoints(NEAR_THE_END)
    report = check_positions(path, PANDA.position_lower, PANDA.position_upper, PANDA.joint_names)
    (excess,) = report.excesses
    dense = path(np.linspace(0, 1, 200001))[:, 3]
    assert excess.joint == 3 and excess.value == pytest.approx(dense.max(), abs=1e-9)
    assert excess.excess == pytest.approx(dense.max() + 0.0698, abs=1e-9) and excess.excess > 0.1
    with pytest.raises(pp.InvalidInput) as error:
        pp.plan(path, pp.Limits(acceleration=10.0), robot=PANDA, grid=40)
    message = str(error.value)
    assert "joint 4 (panda_joint4)" in message and f"s = {excess.s:.4f}" in message
    assert f"{excess.excess:.4g} rad above its upper limit -0.0698 rad" in message
    assert "shape='monotone'" in message and "position_limits='warn'" in message


def test_the_monotone_shape_keeps_the_same_waypoints_inside_the_ranges():
    path = pp.JointPath.from_waypoints(NEAR_THE_END, shape="monotone")
    result = pp.plan(path, pp.Limits(acceleration=10.0), robot=PANDA, grid=40)
    assert result.positions.passed and result.report.passed
    assert "positions: within every range" in result.summary()
    q = path(np.linspace(0, 1, 20001))
    assert q[:, 3].max() <= -0.1 + 1e-12           # the joint never passes its last waypoint
    assert np.allclose(path(path.spline.x), NEAR_THE_END)


def test_a_range_excess_may_be_planned_with_a_warning():
    path = pp.JointPath.from_waypoints(NEAR_THE_END)
    result = pp.plan(path, pp.Limits(acceleration=10.0), robot=PANDA, grid=40, position_limits="warn")
    assert not result.positions.passed
    assert any("leaves the joint ranges (position_limits='warn'): joint 4 (panda_joint4)" in n for n in result.notes)
    findings = {f.name: f for f in check_samples(result.sample(0.002), PANDA, PANDA.limits())}
    position = findings["position"]
    assert not position.passed and position.joint == 4 and position.unit == "rad"
    assert position.value > -0.0698 and position.bound == pytest.approx(-0.0698)


def test_waypoints_in_degrees_are_refused_with_a_hint_to_radians():
    degrees = np.degrees(np.array([[0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.0], [0.8, 0.1, 0.5, -1.5, 0.6, 2.1, 0.8]]))
    for mode in ("raise", "warn"):
        with pytest.raises(pp.InvalidInput, match=r"give the waypoints in radians \(numpy.radians"):
            pp.plan(pp.JointPath.from_waypoints(degrees), pp.Limits(acceleration=10.0), robot=PANDA, grid=20,
                    position_limits=mode)


def test_radians_that_overshoot_a_range_get_no_degrees_hint():
    racer3 = pp.robots.racer3()
    # joint 3 overshoots its upper limit 1.57 rad by 0.093 rad; read as degrees these would fit every range too
    waypoints = np.array([[0, 0, 0, 0, 0, 0], [0.2, 0.1, 1.45, 0, 0, 0], [0.3, 0.2, 1.56, 0, 0, 0],
                          [0.6, 0.1, -1.0, 0, 0, 0]])
    with pytest.raises(pp.InvalidInput) as error:
        pp.plan(pp.JointPath.from_waypoints(waypoints), robot=racer3, grid=20)
    # before: "read as degrees it would fit every range: give the waypoints in radians" (issue 9's sweep, seeds
    # 47 and 114: cubic splines through waypoints in the middle of the ranges)
    assert "degrees" not in str(error.value) and "shape='monotone'" in str(error.value)
    degrees = np.degrees(np.array([[0, 0, 0, 0, 0, 0], [0.5, 0.3, 0.4, 0.2, 0.1, 0.3]]))
    with pytest.raises(pp.InvalidInput, match="read as degrees"):
        pp.plan(pp.JointPath.from_waypoints(degrees), robot=racer3, grid=20)


def test_position_check_in_the_check_passes_within_the_ranges():
    path = pp.JointPath.from_waypoints(NEAR_THE_END, shape="monotone")
    result = pp.plan(path, pp.Limits(acceleration=10.0), robot=PANDA, grid=40)
    position = next(f for f in check_samples(result.sample(0.002), PANDA, PANDA.limits()) if f.name == "position")
    assert position.passed and position.joint == 4 and position.ratio == pytest.approx(
        abs(-0.1 - (-3.0718 - 0.0698) / 2) / ((3.0718 - 0.0698) / 2), abs=1e-6)


def test_the_monotone_shape_never_passes_its_waypoints_and_is_c3():
    rng = np.random.default_rng(7)
    for _ in range(30):
        m, n = rng.integers(3, 8), rng.integers(1, 4)
        waypoints = rng.normal(size=(m, n))
        waypoints[rng.random((m, n)) < 0.2] = 0.0
        waypoints[:, 0] = np.arange(m)   # no two waypoints alike
        path = pp.JointPath.from_waypoints(waypoints, shape="monotone")
        knots = path.spline.x
        for k in range(m - 1):
            s = np.linspace(knots[k], knots[k + 1], 400)
            q = path(s)
            assert np.all(q >= np.minimum(waypoints[k], waypoints[k + 1]) - 1e-12)
            assert np.all(q <= np.maximum(waypoints[k], waypoints[k + 1]) + 1e-12)
        inner = knots[1:-1]
        for order in (1, 2, 3):
            derivative = path.spline.derivative(order)
            scale = np.abs(derivative(np.linspace(0, 1, 2001))).max() + 1.0
            assert np.allclose(derivative(inner - 1e-10), derivative(inner + 1e-10), atol=1e-6 * scale)


def test_from_waypoints_refuses_an_unknown_shape():
    with pytest.raises(pp.InvalidInput, match="shape must be one of 'quintic', 'monotone'"):
        pp.JointPath.from_waypoints([[0.0], [1.0]], shape="linear")


def test_the_closest_joint_is_the_one_nearest_its_range_for_the_range_s_width():
    # a lift 0.05 m inside its 0.35 m range (14 %) is further from its end than an arm joint 0.2 rad inside its
    # 2.75 rad range (7 %): metres and radians are not compared, as `pathpacer check` ranks them
    path = pp.JointPath.from_waypoints([[0.1, 0.2], [0.3, 1.5]], shape="monotone")
    report = check_positions(path, [0.0, 0.0], [0.35, 2.75], ["torso_lift_joint", "arm_1_joint"],
                             ["prismatic", "revolute"])
    joint, margin = report.closest()
    assert joint == 1 and margin == pytest.approx(0.2)
    assert "closest joint 2 (arm_1_joint), 0.2 rad inside [0, 2.75] rad" in report.summary()
