"""B-spline speed profiles and jerk limits by sequential LPs."""

import importlib

import numpy as np
import pytest
from paths import RACER3_WAYPOINTS, random_racer3_path

import pathpacer as pp
from pathpacer.profiles import BSplineBasis, BSplineProfile

ROBOT = pp.robots.racer3(friction=False)
JERK = pp.robots.RACER3_JERK_LIMIT


def third_difference(q, dt):
    """Central finite-difference jerk of positions sampled every dt: O(dt²) accurate."""
    return (q[4:] - 2 * q[3:-1] + 2 * q[1:-3] - q[:-4]) / (2 * dt**3)


def test_with_a_jerk_limit_that_never_binds_bspline_comes_within_half_a_percent_of_linear():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    linear = pp.plan(path, robot=ROBOT, grid=100)
    smooth = pp.plan(path, pp.Limits(jerk=1e7), robot=ROBOT, method="bspline", grid=100)
    assert smooth.report.utilisation()["jerk"].ratio < 0.1
    assert smooth.duration_s == pytest.approx(linear.duration_s, rel=5e-3)


@pytest.mark.parametrize("seed", [3, 4])
def test_jerk_stays_within_the_limit_analytically_and_by_finite_differences_at_1khz(seed):
    path = random_racer3_path(seed)
    result = pp.plan(path, pp.Limits(jerk=0.5 * JERK), robot=ROBOT, method="bspline", grid=100)
    assert result.report.utilisation()["jerk"].ratio > 0.99, "the jerk limit binds"
    bound = result.limits["jerk"]
    mismatch = []
    for dt in (1e-3, 5e-4, 2.5e-4):
        samples = result.sample(dt)
        n = samples.t.size - 1  # the last step is shorter than dt
        fd = third_difference(samples.q[:n], dt)
        assert bound.ratio(samples.qddd).max() <= 1 + result.report.tolerance
        assert bound.ratio(fd).max() <= 1 + result.report.tolerance
        mismatch.append(np.abs(fd - samples.qddd[2:n - 2]) / bound.upper)
    # two routes to one jerk: the difference quotient converges to the analytic jerk, as dt² where q⁗ is
    # smooth, as dt at the profile's knots (where the third derivative of z jumps; how near a sample falls to
    # a knot varies with dt, so the largest mismatch is compared over a factor 4 in dt)
    assert np.quantile(mismatch[0], 0.99) < 1e-2 and mismatch[0].max() < 5e-2
    assert np.quantile(mismatch[1], 0.99) < 0.4 * np.quantile(mismatch[0], 0.99)
    assert mismatch[2].max() < 0.5 * mismatch[0].max()


def test_the_jerk_signal_is_continuous_for_a_cubic_profile_on_a_quintic_path():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    result = pp.plan(path, pp.Limits(jerk=0.5 * JERK), robot=ROBOT, method="bspline", grid=100)
    steps = []
    for dt in (1e-3, 5e-4, 2.5e-4):  # a jump would not shrink with dt; a continuous signal's steps halve
        samples = result.sample(dt)
        steps.append(np.abs(np.diff(samples.qddd[:-1], axis=0)).max())
    assert steps[1] < 0.6 * steps[0] and steps[2] < 0.6 * steps[1]


def test_tightening_the_jerk_limit_never_shortens_the_motion():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    durations = [pp.plan(path, pp.Limits(jerk=f * JERK), robot=ROBOT, method="bspline", grid=80).duration_s
                 for f in (0.5, 0.25, 0.125, 0.0625)]
    assert all(b >= a * (1 - 1e-9) for a, b in zip(durations, durations[1:]))
    assert durations[-1] > 1.05 * durations[0]


def test_the_sequential_objective_never_gets_worse_and_is_recorded_per_iteration():
    path = random_racer3_path(5)
    result = pp.plan(path, pp.Limits(jerk=0.3 * JERK), robot=ROBOT, method="bspline", grid=80,
                     on_violation="raise", tolerance=0.05)
    history = result.scp_history
    assert len(history) >= 2
    objectives = [h.objective for h in history]
    assert all(b >= a - 1e-9 * abs(a) for a, b in zip(objectives, objectives[1:]))
    assert all(h.jerk_ratio is not None and h.jerk_ratio <= 1.0 + 1e-6 for h in history), \
        "every accepted iterate is jerk-feasible at its rows (the tangent is conservative)"


def test_more_control_points_never_lengthen_the_motion_beyond_discretisation_noise():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    durations = [pp.plan(path, pp.Limits(jerk=JERK), robot=ROBOT, method="bspline", grid=100,
                         control_points=n).duration_s for n in (21, 41, 61, 81)]
    assert all(b <= a * (1 + 2e-3) for a, b in zip(durations, durations[1:]))


def test_torque_with_viscous_friction_holds_on_the_sampled_smooth_trajectory():
    robot = pp.robots.racer3().with_friction(viscous=[6.0, 6.0, 3.0, 1.0, 0.8, 0.5])
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    limits = pp.Limits(torque=0.45 * robot.effort_limit)
    result = pp.plan(path, limits, robot=robot, method="bspline", grid=100)
    samples = result.sample(1e-3)
    rigid = robot.with_friction(viscous=0.0).inverse_dynamics(samples.q, samples.qd, samples.qdd,
                                                              path.evaluate(samples.s).dq)
    tau = rigid + robot.viscous_friction * samples.qd
    assert result.limits["torque"].ratio(tau).max() <= 1 + result.report.tolerance
    assert result.report.utilisation()["torque"].ratio > 0.99


def test_jerk_limits_with_the_piecewise_linear_method_point_to_bspline():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    with pytest.raises(pp.InvalidInput, match="bspline"):
        pp.plan(path, pp.Limits(jerk=100.0), robot=ROBOT)


def test_the_robots_default_jerk_limit_applies_to_bspline_and_is_left_out_for_linear_without_a_note():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    assert "jerk" in pp.plan(path, robot=ROBOT, method="bspline", grid=60).limits
    linear = pp.plan(path, robot=ROBOT, grid=60)
    # a jerk default the user did not ask for is no news (issue 11: every linear Racer3 plan used to say so)
    assert "jerk" not in linear.limits and not any("jerk" in note for note in linear.notes)


def test_time_near_a_start_from_rest_is_the_closed_form_two_root_s_over_c():
    # z = c s: ṡ = √(c s) ⇒ t(s) = 2 √(s / c), finite although 1/√z is singular at s = 0
    basis = BSplineBasis(0.0, 1.0, 8, 3)
    c = 3.0
    greville = np.array([basis.knots[i + 1:i + 4].mean() for i in range(8)])  # z = c s exactly
    profile = BSplineProfile(basis, c * greville, np.linspace(0, 1, 11))
    s = np.array([1e-8, 1e-4, 0.01, 0.3, 1.0])
    np.testing.assert_allclose(profile.time_at(s), 2 * np.sqrt(s / c), rtol=1e-10)
    t = np.linspace(0, profile.duration_s, 9)
    s_of_t, speed, accel, _ = profile.at_time(t)
    np.testing.assert_allclose(s_of_t, c * t**2 / 4, atol=1e-13)  # constant s̈ = c/2
    np.testing.assert_allclose(accel, c / 2, rtol=1e-12)


def test_bspline_basis_maps_match_scipy_values_derivatives_and_integral():
    basis = BSplineBasis(0.0, 1.0, 13, 3)
    p = np.random.default_rng(0).uniform(0, 2, 13)
    spline = basis.spline(p)
    s = np.linspace(0, 1, 37)
    maps = basis.point_maps(s)
    np.testing.assert_allclose(maps.value @ p, spline(s), atol=1e-12)
    np.testing.assert_allclose(maps.slope @ p, spline.derivative()(s), atol=1e-10)
    np.testing.assert_allclose(maps.curvature @ p, spline.derivative(2)(s), atol=1e-8)
    assert basis.integrals() @ p == pytest.approx(spline.integrate(0, 1), rel=1e-12)


@pytest.mark.parametrize("seed", [None, 6])
def test_a_forty_times_denser_check_finds_no_jerk_beyond_the_tolerance(seed):
    # z'' has corners at the knots, and so has the jerk: knots on grid nodes put every corner on a checked point
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS) if seed is None else random_racer3_path(seed)
    result = pp.plan(path, pp.Limits(jerk=0.5 * JERK), robot=ROBOT, method="bspline", grid=100)
    fine = pp.verify(result.path, result.profile, result.limits, ROBOT, points_per_interval=400)
    # the check looks for the peaks between its points, so the tolerance holds on a much denser check too
    assert fine.worst.ratio <= 1 + result.report.tolerance
    assert fine.worst.ratio - result.report.worst.ratio < 5e-5
    assert fine.utilisation()["jerk"].ratio > 0.99


# plans whose largest utilisation lies between the regular check points (with the ends at zero acceleration,
# on the demo waypoints and random path 1 it lies on one, or the peak search is off by 2e-6)
@pytest.mark.parametrize("seed", [2, 3])
def test_the_check_finds_the_peaks_between_its_points_that_a_forty_times_denser_check_finds(seed, monkeypatch):
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS) if seed is None else random_racer3_path(seed)
    result = pp.plan(path, pp.Limits(jerk=0.5 * JERK), robot=ROBOT, method="bspline", grid=100)
    # peaks looked for wherever a limit may pass 100 % between the check points (the planner: 100.05 %)
    checked = pp.verify(result.path, result.profile, result.limits, ROBOT, repair_above=0.0)
    fine = pp.verify(result.path, result.profile, result.limits, ROBOT, points_per_interval=400, repair_above=0.0)
    # the regular points alone: no window counts as near a peak (the check also looks beside each limit's largest
    # point whatever the threshold, so a high threshold alone no longer turns the peak search off)
    monkeypatch.setattr(importlib.import_module("pathpacer.verify"), "PEAK_RISE", -np.inf)
    regular = pp.verify(result.path, result.profile, result.limits, ROBOT, repair_above=10.0)
    assert checked.peak_points > 0
    assert regular.worst.ratio < checked.worst.ratio - 1e-5, "the largest peak lies between the regular points"
    assert checked.worst.ratio == pytest.approx(fine.worst.ratio, abs=1e-6)


def test_max_scp_iterations_caps_the_steps_and_every_capped_plan_still_keeps_the_limits():
    path = pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    limits = pp.Limits(jerk=0.3 * JERK)
    durations = []
    for steps in (1, 2, 30):
        result = pp.plan(path, limits, robot=ROBOT, method="bspline", grid=100, max_scp_iterations=steps)
        assert len(result.scp_history) <= steps and result.report.passed
        durations.append(result.duration_s)
    assert durations[0] >= durations[1] >= durations[2] * (1 - 1e-12), "each step may only shorten the motion"
