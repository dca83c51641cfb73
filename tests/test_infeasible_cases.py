"""Constructed infeasible jobs: the error names the right limit, joint and place, and the CLI exits 3.

Each case has a known answer worked out by hand:

- gravity: on the planar arm (tests/planar_arm.py) joint 2 holds g2 = −g m2 lc2 cos(q1 + q2), largest
  (2.943 N·m) where the forearm is horizontal, q1 + q2 = 0. With q1 = 0.3 along the path, that pose is
  q2 = −0.3, at s = 0.55 on the path below; a torque limit of 90 % of 2.943 N·m cannot hold the arm
  still there (by 0.294 N·m), on the stretch where |cos(q1 + q2)| > 0.9. Swinging through that stretch
  takes a much smaller raise of the limit (found by bisection in the test).
- a boundary speed beyond the velocity limit: q̇ = q'(s) ṡ at the end itself.
- a start speed that cannot be braked: on a straight path q' = (0.5, 0.2) and q'' = 0, so joint 1's
  acceleration is ½ q1' z' = 0.25 z' ≥ −A; from z_0 = ṡ_0² to rest over Δs = 1 needs A ≥ 0.25 z_0.

The diagnosis also gives the worst place, the pose there and the amount (the smallest raise of that one
joint's limit with which the job plans), checked here against a bisection over that limit.
"""

from __future__ import annotations

import numpy as np
import pytest
from planar_arm import gravity_vector

import pathpacer as pp
from pathpacer.cli import main

GRAVITY_WAYPOINTS = [[0.3, -1.4], [0.3, -0.6], [0.3, 0.6]]
STRAIGHT_WAYPOINTS = [[0.0, 0.0], [0.5, 0.2]]
STRAIGHT_LIMITS = pp.Limits(velocity=[3.0, 3.0], acceleration=[5.0, 5.0])


def gravity_case():
    """(path, limits, s of the worst pose, the static stretch (s_from, s_to), excess [N·m])."""
    path = pp.JointPath.from_waypoints(GRAVITY_WAYPOINTS)
    s = np.linspace(0, 1, 4001)
    g2 = np.abs([gravity_vector(q)[1] for q in path.evaluate(s).q])
    limit = 0.9 * g2.max()
    over = s[g2 > limit]
    return path, pp.Limits(torque=[60.0, limit]), float(s[np.argmax(g2)]), (over.min(), over.max()), \
        float(g2.max() - limit)


def plan_error(path, limits, **options) -> pp.Infeasible:
    with pytest.raises(pp.Infeasible) as caught:
        pp.plan(path, limits, **{"grid": 100, **options})
    return caught.value


# ------------------------------------------------------------------------------------------- gravity

def test_the_gravity_case_has_the_worked_out_answer():
    _, limits, s_worst, (low, high), excess = gravity_case()
    assert s_worst == pytest.approx(0.55, abs=2e-3)         # where q2 = -0.3 on this spline
    assert excess == pytest.approx(0.1 * 9.81 * 1.5 * 0.2, rel=1e-6)
    assert 0.25 < low < s_worst < high < 0.85


@pytest.mark.parametrize("method", ["linear", "socp"])
def test_gravity_beyond_the_elbow_torque_names_torque_joint_2_and_a_stretch_around_the_worst_pose(method):
    path, limits, s_worst, _, _ = gravity_case()
    err = plan_error(path, limits, robot=pp.robots.planar2(), method=method)
    assert err.limit == "torque" and err.joint == 2
    low, high = err.s_interval
    assert low <= s_worst <= high
    assert "joint 2" in str(err) and "N·m" in str(err)


def smallest_feasible(plan_with, low, high, steps=24):
    """Bisection for the smallest value (of a limit or speed) at which ``plan_with(value)`` plans."""
    for _ in range(steps):
        middle = 0.5 * (low + high)
        try:
            plan_with(middle)
            high = middle
        except pp.Infeasible:
            low = middle
    return high



def test_gravity_beyond_the_elbow_torque_reports_the_place_the_pose_and_the_raise_that_would_do():
    path, limits, _, (low, high), _ = gravity_case()
    robot = pp.robots.planar2()
    err = plan_error(path, limits, robot=robot)
    # second route to "by how much": the smallest joint-2 torque limit with which the job plans. It is far
    # less than gravity's static excess (0.294 N·m): the arm can swing through the horizontal pose.
    limit = float(limits.torque[1])
    needed = smallest_feasible(lambda x: pp.plan(path, pp.Limits(torque=[60.0, x]), robot=robot, grid=100),
                               limit, limit + 0.3)
    assert err.excess == pytest.approx(needed - limit, rel=0.05, abs=1e-4)
    assert low - 0.03 <= err.s_worst <= high + 0.03
    np.testing.assert_allclose(err.pose, path.evaluate(np.array([err.s_worst])).q[0], atol=1e-9)
    reported_low, reported_high = err.s_interval
    assert reported_low >= low - 0.03 and reported_high <= high + 0.03, "the stretch where gravity alone fails"


# ------------------------------------------------------------------------------------------- boundary speed beyond the velocity limit

@pytest.mark.parametrize("end, s_end", [("start_speed", 0.0), ("end_speed", 1.0)])
def test_a_boundary_speed_beyond_the_velocity_limit_names_velocity_joint_1_and_that_end(end, s_end):
    path = pp.JointPath.from_waypoints(STRAIGHT_WAYPOINTS)
    err = plan_error(path, STRAIGHT_LIMITS, **{end: 1.2 * 3.0 / 0.5})   # joint 1 at 3.6 rad/s, limit 3
    assert err.limit == "velocity" and err.joint == 1
    assert err.s_interval == (s_end, s_end)
    assert end in str(err) and "3.6 rad/s" in str(err) and "6 1/s" in str(err)   # 6 = the largest allowed



def test_a_boundary_speed_beyond_the_velocity_limit_reports_the_pose_and_the_excess():
    path = pp.JointPath.from_waypoints(STRAIGHT_WAYPOINTS)
    err = plan_error(path, STRAIGHT_LIMITS, end_speed=1.2 * 3.0 / 0.5)
    np.testing.assert_allclose(err.pose, [0.5, 0.2], atol=1e-9)
    assert err.excess == pytest.approx(0.6, rel=1e-6)          # 3.6 rad/s against 3 rad/s


# ------------------------------------------------------------------------------------------- a start speed that cannot be braked

@pytest.mark.parametrize("end, at", [("start_speed", 0), ("end_speed", 1)])
def test_a_boundary_speed_that_cannot_be_braked_names_acceleration_joint_1_and_that_end(end, at):
    path = pp.JointPath.from_waypoints(STRAIGHT_WAYPOINTS)
    speed = 0.9 * 3.0 / 0.5                 # within the velocity limit: z = 29.16 needs A ≥ 7.29 to brake
    err = plan_error(path, STRAIGHT_LIMITS, **{end: speed})
    assert err.limit == "acceleration" and err.joint == 1
    low, high = err.s_interval
    assert (low, high)[at] == pytest.approx(float(at)), "the stretch begins (ends) at the moving end"
    assert "joint 1" in str(err) and "rad/s²" in str(err)



def test_a_start_speed_that_cannot_be_braked_says_how_much_acceleration_and_the_largest_start_speed():
    path = pp.JointPath.from_waypoints(STRAIGHT_WAYPOINTS)
    err = plan_error(path, STRAIGHT_LIMITS, start_speed=0.9 * 3.0 / 0.5)
    # the smallest raise of joint 1's acceleration limit that makes the job feasible: 7.29 − 5 rad/s²
    assert err.excess == pytest.approx(2.29, rel=0.02)
    assert err.s_worst == pytest.approx(0.0, abs=0.02)
    np.testing.assert_allclose(err.pose, [0.0, 0.0], atol=0.01)
    assert "start_speed" in str(err) and "4.47" in str(err)   # √20: the largest start speed A = 5 can brake


def test_a_job_infeasible_by_a_hair_still_raises_infeasible_not_a_crash():
    path = pp.JointPath.from_waypoints(STRAIGHT_WAYPOINTS)
    outcomes = []
    for k in range(3, 12):                   # just below the 7.29 rad/s² that braking from ṡ = 5.4 needs
        limits = pp.Limits(velocity=[3.0, 3.0], acceleration=[7.29 * (1 - 10.0**-k), 5.0])
        try:
            result = pp.plan(path, limits, grid=100, start_speed=5.4)
        except pp.Infeasible as err:
            assert err.limit == "acceleration" and err.joint == 1
            outcomes.append("infeasible")
        else:  # within the solver's tolerance of feasible: then it must be a plan that keeps the limits
            assert result.report.passed
            outcomes.append("planned")
    assert outcomes[0] == "infeasible" and outcomes[:4] == ["infeasible"] * 4, "clearly short of 7.29: refused"


# ------------------------------------------------------------------------------------------- the command line

def write_job(folder, text):
    job = folder / "job.yaml"
    job.write_text(text)
    return job


def test_cli_exits_3_naming_the_joint_and_limit_of_an_infeasible_job_file(tmp_path, capsys):
    _, limits, _, _, _ = gravity_case()
    job = write_job(tmp_path, f"""
robot: planar2
path:
  waypoints: {GRAVITY_WAYPOINTS}
limits:
  torque: [60.0, {float(limits.torque[1])!r}]
output:
  trajectory: never.csv
""")
    code = main(["plan", str(job)])
    out, err = capsys.readouterr()
    assert code == 3
    assert err.startswith("error:") and "torque limit of joint 2" in err and "s in [" in err
    assert not (tmp_path / "never.csv").exists()


@pytest.mark.parametrize("flags, words", [(["--start-speed", 7.2], ["start_speed", "velocity limit", "joint 1"]),
                                          (["--start-speed", 5.4], ["acceleration limit of joint 1", "s in [0.0000"])])
def test_cli_exits_3_for_boundary_speeds_the_limits_cannot_take(tmp_path, capsys, flags, words):
    job = write_job(tmp_path, f"""
path:
  waypoints: {STRAIGHT_WAYPOINTS}
limits:
  velocity: 3
  acceleration: 5
""")
    code = main(["plan", str(job), *map(str, flags)])
    _, err = capsys.readouterr()
    assert code == 3
    for word in words:
        assert word in err, word
