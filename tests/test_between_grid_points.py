"""The dense check: limits between grid points, the midpoint rule's end spike, and repair."""

import numpy as np
import pytest
from paths import RACER3_WAYPOINTS, random_racer3_path, rest_to_rest_path

import pathpacer as pp
from pathpacer.verify import DenseCheck

LIMITS = pp.Limits(velocity=[7.0, 7.0, 8.0, 10.0, 10.0, 15.0], acceleration=[30.0, 30.0, 40.0, 50.0, 50.0, 80.0])


def test_midpoint_rule_end_spike_is_caught_by_the_dense_check():
    path = rest_to_rest_path(RACER3_WAYPOINTS)
    with pytest.raises(pp.VerificationFailed) as caught:
        pp.plan(path, LIMITS, grid=100, row_rule="midpoint", on_violation="raise")
    worst = caught.value.report.worst
    assert worst.limit == "acceleration"
    assert worst.ratio > 1.5
    assert worst.s < 0.05 or worst.s > 0.95, "the spike sits next to the path ends"
    z = caught.value.result.z
    assert max(z[1] / z[2], z[-2] / z[-3]) > 3.0, "the unverified profile spikes at the first or last interior node"


def test_safe_rule_has_no_end_spike_and_passes_the_dense_check_on_the_same_path():
    path = rest_to_rest_path(RACER3_WAYPOINTS)
    raw = pp.plan(path, LIMITS, grid=100, max_repairs=0, tolerance=0.5)  # the unrepaired optimum
    assert not raw.report.repairs
    assert 1.0 < raw.report.worst.ratio < 1.005, "only the O(Δ²) curvature residual between the nodes is left"
    result = pp.plan(path, LIMITS, grid=100)
    assert result.report.passed
    assert result.report.worst.ratio <= 1.001
    assert result.report.utilisation()["acceleration"].ratio > 0.99


def test_default_repair_fixes_the_midpoint_rule_and_says_what_it_did():
    result = pp.plan(rest_to_rest_path(RACER3_WAYPOINTS), LIMITS, grid=100, row_rule="midpoint")
    assert result.report.passed and result.report.repairs
    assert "added rows at the" in result.report.repairs[0]


def test_a_coarse_grid_holds_the_limits_between_its_points_by_rows_inside_or_by_repair():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    with pytest.raises(pp.VerificationFailed) as caught:  # the paper's rule: one row per interval
        pp.plan(path, LIMITS, grid=8, row_rule="midpoint", on_violation="raise")
    assert caught.value.report.worst.ratio > 1.01
    repaired = pp.plan(path, LIMITS, grid=8, row_rule="midpoint")
    assert repaired.report.passed and repaired.report.repairs and repaired.grid.size == 9
    safe = pp.plan(path, LIMITS, grid=8)  # rows inside each interval, at most 1/300 of the path apart
    assert safe.report.passed and not safe.report.repairs
    for result in (repaired, safe):
        dense = pp.verify(result.path, result.profile, LIMITS.bounds(6), points_per_interval=200)
        assert dense.worst.ratio <= 1.0 + result.report.tolerance, "and on a denser check (200 points per interval)"


def test_dense_check_scales_exactly_with_a_scaled_profile():
    # velocity ∝ √z and acceleration ∝ z when the whole profile is scaled: two routes to one ratio
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    result = pp.plan(path, LIMITS, grid=80)
    bounds = LIMITS.bounds(6)
    faster = pp.profiles.PiecewiseLinearProfile(result.grid, 1.21 * result.z)
    # at the regular check points only (no peak above 1000 % to look for between them): the same points for both
    report = pp.verify(path, faster, bounds, repair_above=10.0)
    base = {c.limit: c.ratio for c in pp.verify(result.path, result.profile, bounds, repair_above=10.0).utilisation().values()}
    scaled = {c.limit: c.ratio for c in report.utilisation().values()}
    assert scaled["velocity"] == pytest.approx(1.1 * base["velocity"], rel=1e-12)
    assert scaled["acceleration"] == pytest.approx(1.21 * base["acceleration"], rel=1e-12)
    assert not report.passed


def test_sampled_trajectory_respects_every_limit_at_1khz():
    robot = pp.robots.racer3()
    result = pp.plan(pp.JointPath.from_waypoints(RACER3_WAYPOINTS), robot=robot, grid=100)
    samples = result.sample(1e-3)
    for name, values in (("velocity", samples.qd), ("acceleration", samples.qdd), ("torque", samples.tau)):
        ratio = result.limits[name].ratio(values)
        assert ratio.max() <= 1.0 + result.report.tolerance, name


@pytest.mark.parametrize("friction", [False, True])
@pytest.mark.parametrize("seed", range(5))
def test_the_safe_rule_holds_every_limit_between_the_nodes_of_random_paths_without_a_repair(seed, friction):
    # without its rows inside the intervals every one of these plans needed a repair round (velocity there);
    # with Coulomb friction, without rows on both sides of each reversal (torque jumps there) most did
    result = pp.plan(random_racer3_path(seed), robot=pp.robots.racer3(friction=friction), grid=100)
    assert result.report.passed and not result.report.repairs


@pytest.mark.parametrize("where", ["mid-interval", "next to its start", "next to its end"])
def test_the_check_looks_for_a_peak_between_its_points_anywhere_in_an_interval(where):
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    grid = np.linspace(0.0, 1.0, 4)
    check = DenseCheck(path, grid, LIMITS.bounds(6))
    spacing = 1.0 / (check.points_per_interval + 1)  # of θ
    theta_peak = {"mid-interval": 0.5 + 0.3 * spacing, "next to its start": 0.4 * spacing,
                  "next to its end": 1.0 - 0.3 * spacing}[where]
    s = grid[check.k] + check.theta * np.diff(grid)[check.k]
    ratio = 1.0012 - 30.0 * (s - (grid[1] + theta_peak / 3.0)) ** 2  # a parabola peaking between check points
    k, theta = check._peaks({"velocity": ratio[:, None]}, 5e-4)
    assert list(k) == [1] and theta == pytest.approx([theta_peak], abs=1e-9)


def test_a_check_with_nothing_it_can_check_passes_with_no_entries():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    result = pp.plan(path, LIMITS, grid=20)
    for bounds in ({}, {"torque": pp.Limits(torque=100.0).bounds(6)["torque"]}):  # torque needs a robot
        report = pp.verify(result.path, result.profile, bounds)
        assert report.passed and report.worst is None and report.checks == ()
