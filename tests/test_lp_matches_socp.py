"""Two independent formulations of the same problem: the max-speed LP and the min-time SOCP.

The LP here is the exact one (solver="highs"); the default reachability solver's greedy optimum is held
against both in tests/test_reachability.py."""

import pytest
from paths import random_racer3_path

import pathpacer as pp


def _both(path, robot, **options):
    return (pp.plan(path, robot=robot, method="linear", solver="highs", **options),
            pp.plan(path, robot=robot, method="socp", **options))


@pytest.mark.parametrize("seed", [11, 12, 13])
def test_lp_and_socp_give_the_same_duration_on_random_6dof_paths_with_torque_limits(seed):
    robot = pp.robots.racer3(friction=False)
    # torque limits at 40 % of the Racer3's efforts, so that torque binds somewhere along the path
    limits = pp.Limits(torque=0.4 * robot.effort_limit)
    lp, socp = _both(random_racer3_path(seed), robot, limits=limits, grid=100)
    assert lp.report.utilisation()["torque"].ratio > 0.99, "torque must bind for this test to mean anything"
    assert lp.duration_s == pytest.approx(socp.duration_s, rel=1e-4)


def test_lp_and_socp_agree_with_the_papers_midpoint_rule_too():
    robot = pp.robots.racer3(friction=False)
    lp, socp = _both(random_racer3_path(21), robot, grid=80, row_rule="midpoint", on_violation="repair")
    assert lp.duration_s == pytest.approx(socp.duration_s, rel=1e-4)


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(30, 50))
def test_lp_and_socp_agree_on_a_wider_seeded_sweep(seed):
    robot = pp.robots.racer3(friction=False)
    lp, socp = _both(random_racer3_path(seed, n_waypoints=6), robot,
                     limits=pp.Limits(torque=0.5 * robot.effort_limit), grid=200)
    assert lp.duration_s == pytest.approx(socp.duration_s, rel=1e-4)
