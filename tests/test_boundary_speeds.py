"""Start and end path speeds ṡ_0, ṡ_T are honoured, and a boundary speed beyond a velocity limit is refused."""

import numpy as np
import pytest
from paths import RACER3_WAYPOINTS

import pathpacer as pp

LIMITS = pp.Limits(velocity=[7.0, 7.0, 8.0, 10.0, 10.0, 15.0], acceleration=[30.0, 30.0, 40.0, 50.0, 50.0, 80.0])


@pytest.mark.parametrize("method", ["linear", "socp"])
def test_nonzero_boundary_speeds_are_honoured_in_the_profile_and_the_samples(method):
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    result = pp.plan(path, LIMITS, grid=80, start_speed=0.8, end_speed=0.3, method=method)
    assert result.path_speed[0] == pytest.approx(0.8, rel=1e-6)
    assert result.path_speed[-1] == pytest.approx(0.3, rel=1e-6)
    samples = result.sample(1e-3)
    ends = path.evaluate(np.array([0.0, 1.0]))
    np.testing.assert_allclose(samples.qd[0], 0.8 * ends.dq[0], rtol=1e-5)
    np.testing.assert_allclose(samples.qd[-1], 0.3 * ends.dq[1], rtol=1e-5, atol=1e-9)


def test_moving_boundaries_shorten_the_motion():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    rest = pp.plan(path, LIMITS, grid=80).duration_s
    moving = pp.plan(path, LIMITS, grid=80, start_speed=0.8, end_speed=0.8).duration_s
    assert moving < rest


def test_a_start_speed_beyond_the_velocity_limit_is_infeasible_and_says_the_largest_allowed():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    dq0 = path.evaluate(np.array([0.0])).dq[0]
    largest = np.min(np.array([7.0, 7.0, 8.0, 10.0, 10.0, 15.0]) / np.abs(dq0))
    binding = int(np.argmin(np.array([7.0, 7.0, 8.0, 10.0, 10.0, 15.0]) / np.abs(dq0))) + 1
    with pytest.raises(pp.Infeasible) as caught:
        pp.plan(path, LIMITS, start_speed=1.5 * largest)
    assert caught.value.limit == "velocity" and caught.value.joint == binding
    assert f"{largest:.6g}" in str(caught.value)
    # just inside plans, given the acceleration to brake from there
    pp.plan(path, LIMITS.replace(acceleration=1e5), grid=50, start_speed=0.999 * largest)
