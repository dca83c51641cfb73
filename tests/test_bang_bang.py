"""One joint with velocity and acceleration limits: the time-optimal motion is bang-bang, known in closed form."""

import numpy as np
import pytest

import pathpacer as pp


def bang_bang_duration(distance, v_max, a_max):
    if distance >= v_max**2 / a_max:        # accelerate, cruise at v_max, decelerate
        return distance / v_max + v_max / a_max
    return 2.0 * np.sqrt(distance / a_max)  # triangle: never reaches v_max


@pytest.mark.parametrize("distance, v_max, a_max", [(2.0, 1.5, 3.0), (0.5, 2.0, 2.0)])
def test_lp_converges_to_the_bang_bang_optimum_as_the_grid_is_refined(distance, v_max, a_max):
    path = pp.JointPath.from_waypoints([[0.0], [distance]])
    limits = pp.Limits(velocity=v_max, acceleration=a_max)
    exact = bang_bang_duration(distance, v_max, a_max)
    errors = [pp.plan(path, limits, grid=N).duration_s - exact for N in (25, 99, 401)]
    assert all(e >= -1e-9 for e in errors), "a discretised plan can't beat the continuous optimum"
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 2e-3 * exact


def test_bang_bang_with_switches_on_grid_nodes_is_exact():
    # distance 2, v 1.5, a 3: z = 2 a s reaches v² at s = v²/(2a) = 0.375 = 3/8 of the path, a node of N = 16
    path = pp.JointPath.from_waypoints([[0.0], [2.0]])
    result = pp.plan(path, pp.Limits(velocity=1.5, acceleration=3.0), grid=16)
    assert result.duration_s == pytest.approx(bang_bang_duration(2.0, 1.5, 3.0), rel=1e-9)
    samples = result.sample(1e-3)
    assert np.abs(samples.qd).max() == pytest.approx(1.5, rel=1e-9)
    assert np.abs(samples.qdd).max() == pytest.approx(3.0, rel=1e-9)


def test_socp_gives_the_same_bang_bang_duration():
    path = pp.JointPath.from_waypoints([[0.0], [2.0]])
    limits = pp.Limits(velocity=1.5, acceleration=3.0)
    lp = pp.plan(path, limits, grid=50)
    socp = pp.plan(path, limits, method="socp", grid=50)
    assert socp.duration_s == pytest.approx(lp.duration_s, rel=1e-5)


def test_asymmetric_acceleration_limits_give_the_closed_form_duration():
    # distance 2, v 1.5, accelerate at +3, brake at −1: T = d/v + v/(2 a_up) + v/(2 a_down)
    path = pp.JointPath.from_waypoints([[0.0], [2.0]])
    limits = pp.Limits(velocity=1.5, acceleration=3.0, min_acceleration=-1.0)
    exact = 2.0 / 1.5 + 1.5 / 6.0 + 1.5 / 2.0
    for method in ("linear", "socp", "bspline"):
        result = pp.plan(path, limits, grid=400, method=method)
        assert result.duration_s == pytest.approx(exact, rel=2e-3), method
        samples = result.sample(1e-3)
        assert samples.qdd.max() <= 3.0 * 1.001 and samples.qdd.min() >= -1.0 * 1.001
    reverse = pp.plan(pp.JointPath.from_waypoints([[2.0], [0.0]]), limits, grid=400)
    assert reverse.duration_s == pytest.approx(exact, rel=2e-3), "moving the other way, the sides swap"
