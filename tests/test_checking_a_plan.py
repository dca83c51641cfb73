"""Checking a plan again after planning: ``result.verify()`` and ``pp.verify(path, result.profile, ...)`` with the
path the user planned, for B-spline plans that rest (planned along a stretched parameter, issue 14)."""

import numpy as np
import pytest
from paths import random_racer3_path

import pathpacer as pp

ROBOT = pp.robots.racer3()
LIMITS = pp.Limits(jerk=0.5 * pp.robots.RACER3_JERK_LIMIT)


@pytest.fixture(scope="module")
def resting():
    """A jerk-limited B-spline plan from rest to rest with a stop and its dwell along the way."""
    path = random_racer3_path(3)
    return path, pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=60, stops=[0.4], dwell_s=0.5)


def ratios(report):
    return {(c.limit, c.joint): c.ratio for c in report.checks}


def test_verify_with_the_path_the_user_planned_reproduces_the_plans_own_check(resting):
    # the profile is along a stretched σ; read on the user's s it gave jerk at 441 % for a plan that passed
    path, result = resting
    assert result.profile.grid[-1] == 1.0 and result.path is not path
    report = pp.verify(path, result.profile, result.limits, ROBOT)
    assert report.passed and ratios(report) == pytest.approx(ratios(result.report), rel=1e-9, abs=1e-12)
    # its positions are the user's s, as the plan's report gives them
    assert [c.s for c in report.checks] == pytest.approx([c.s for c in result.report.checks], abs=1e-12)
    planned = pp.verify(result.path, result.profile, result.limits, ROBOT)
    assert ratios(planned) == pytest.approx(ratios(report), rel=1e-12, abs=1e-15)
    assert [c.s for c in planned.checks] == pytest.approx([c.s for c in report.checks], abs=1e-12)


def test_result_verify_reruns_the_dense_check_on_what_was_planned(resting):
    path, result = resting
    again = result.verify()
    assert again.passed and again.tolerance == result.report.tolerance
    assert ratios(again) == pytest.approx(ratios(result.report), rel=1e-9, abs=1e-12)
    assert [x for c in again.checks for x in (c.s, c.t_s)] == \
        pytest.approx([x for c in result.report.checks for x in (c.s, c.t_s)])
    denser = result.verify(points_per_interval=60)
    assert denser.points_per_interval == 60 and denser.n_points > 5 * again.n_points
    for key, ratio in ratios(again).items():  # the plan's peak search finds the maxima a denser check finds
        assert ratios(denser)[key] == pytest.approx(ratio, abs=1e-4)
    strict = result.verify(tolerance=1e-6)
    assert strict.tolerance == 1e-6 and strict.passed == (max(ratios(again).values()) <= 1 + 1e-6)


def test_the_reports_times_are_the_motions_dwells_included(resting):
    # the check's times were the profile's own: after a stop they were early by the dwell
    path, result = resting
    for check in result.report.checks:
        assert float(result.trajectory.at_time(check.t_s).s) == pytest.approx(check.s, abs=1e-6), check
    assert max(c.t_s for c in result.report.checks) > 0.5 + result.trajectory.profile.time_at(
        result.trajectory.path.stretch.parameter(np.array([0.4])))[0]


def test_verify_refuses_a_path_stretched_otherwise_than_the_profile(resting):
    path, result = resting
    other = pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=60)
    with pytest.raises(pp.InvalidInput, match="another plan"):
        pp.verify(other.path, result.profile, result.limits, ROBOT)
    linear = pp.plan(path, robot=ROBOT, grid=60)
    with pytest.raises(pp.InvalidInput, match="path.base"):
        pp.verify(result.path, linear.profile, linear.limits, ROBOT)
    # a plan on the user's own parameter (piecewise linear) is checked on the user's path as before
    assert ratios(pp.verify(path, linear.profile, linear.limits, ROBOT)) == pytest.approx(ratios(linear.report))


@pytest.mark.parametrize("ends", [dict(start_acceleration="free", end_acceleration="free"),
                                  dict(end_speed=0.5, end_acceleration=-0.3), dict(start_acceleration=0.5),
                                  dict(start_speed=0.3, end_speed=0.4)],
                         ids=["free ends", "given end state", "given acceleration from rest", "moving ends"])
def test_the_users_path_checks_every_kind_of_end_as_the_plan_did(ends):
    # each kind of end stretches the parameter (or not) in its own way; the user's path in s with the plan's
    # profile must be read on the same q(φ(σ)) the plan checked, and result.verify() agree with both
    path = random_racer3_path(5)
    result = pp.plan(path, LIMITS, robot=ROBOT, method="bspline", grid=60, **ends)
    mine, again = pp.verify(path, result.profile, result.limits, ROBOT), result.verify()
    assert mine.passed and again.passed
    assert ratios(mine) == pytest.approx(ratios(result.report), rel=1e-9, abs=1e-12)
    assert ratios(again) == pytest.approx(ratios(result.report), rel=1e-9, abs=1e-12)
    assert [c.s for c in mine.checks] == pytest.approx([c.s for c in result.report.checks], abs=1e-12)
