"""Viscous friction d √z by the sequential scheme: conservative, monotone, and right on the sampled motion."""

import numpy as np
import pytest
from paths import RACER3_WAYPOINTS

import pathpacer as pp


@pytest.fixture(scope="module")
def heavy_friction():
    # viscous friction large enough to matter: up to ~20 % of the torque limits at full speed
    robot = pp.robots.racer3().with_friction(viscous=[6.0, 6.0, 3.0, 1.0, 0.8, 0.5])
    limits = pp.Limits(torque=0.45 * robot.effort_limit)
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    return robot, limits, path


@pytest.mark.parametrize("method", ["linear", "socp"])
def test_torque_with_viscous_friction_holds_on_the_sampled_trajectory(heavy_friction, method):
    robot, limits, path = heavy_friction
    result = pp.plan(path, limits, robot=robot, grid=100, method=method)
    samples = result.sample(1e-3)
    rigid = robot.with_friction(viscous=0.0).inverse_dynamics(samples.q, samples.qd, samples.qdd,
                                                              path.evaluate(samples.s).dq)
    tau = rigid + robot.viscous_friction * samples.qd  # inverse dynamics plus F_v q̇, recomputed here
    np.testing.assert_allclose(tau, samples.tau, atol=1e-9 * np.abs(tau).max())
    ratio = result.limits["torque"].ratio(tau)
    assert ratio.max() <= 1.0 + result.report.tolerance
    assert result.report.utilisation()["torque"].ratio > 0.99, "torque binds"
    assert len(result.scp_history) >= 1


def test_the_sequential_objective_never_gets_worse(heavy_friction):
    robot, limits, path = heavy_friction
    history = pp.plan(path, limits, robot=robot, grid=100).scp_history
    assert len(history) >= 2
    objectives = [step.objective for step in history]
    assert all(b >= a - 1e-9 * abs(a) for a, b in zip(objectives, objectives[1:]))


def test_viscous_friction_costs_time_and_more_of_it_costs_more(heavy_friction):
    robot, limits, path = heavy_friction
    durations = [pp.plan(path, limits, robot=robot.with_friction(viscous=scale * robot.viscous_friction),
                         grid=100).duration_s for scale in (0.0, 0.5, 1.0)]
    assert durations[0] < durations[1] < durations[2]


def test_lp_and_socp_agree_with_viscous_friction(heavy_friction):
    robot, limits, path = heavy_friction
    lp = pp.plan(path, limits, robot=robot, grid=100)
    socp = pp.plan(path, limits, robot=robot, grid=100, method="socp")
    assert lp.duration_s == pytest.approx(socp.duration_s, rel=1e-3)
