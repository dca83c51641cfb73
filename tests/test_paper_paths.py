"""The paper's paths A–D: C³ joint paths inside the joint ranges, IK to below 1e-6, LP ≡ SOCP, clear IK errors."""

import numpy as np
import pinocchio
import pytest
from scipy.interpolate import CubicSpline
from scipy.optimize import fsolve

import pathpacer as pp
from pathpacer import paths
from pathpacer.ik import IKOptions, OutOfReach, SingularPose, frame_pose, solve_path, solve_pose
from pathpacer.taskspace import ToolOrientation, ToolPath

TASK_SPACE = ("B", "C", "D")


def _breakpoints(path):
    spline = path.spline
    knots = spline.t[spline.k + 1 : -spline.k - 1] if hasattr(spline, "t") else spline.x[1:-1]
    return np.unique(knots)


def _third_derivative_jumps(path):
    """Largest |q'''(b⁺) − q'''(b⁻)| over the spline's interior breakpoints b, relative to max |q'''|."""
    b = _breakpoints(path)
    eps = 1e-12
    jump = np.abs(path.evaluate(b + eps).dddq - path.evaluate(b - eps).dddq).max()
    return jump / np.abs(path.evaluate(np.linspace(path.s_start, path.s_end, 4001)).dddq).max()


def test_the_c3_check_sees_the_jerk_jumps_of_a_cubic_spline():
    # the negative control for the test below: a C² spline must fail the same check
    cubic = pp.JointPath(CubicSpline(np.linspace(0, 1, 6), paths.PATH_A_WAYPOINTS[[0, 1, 2, 3, 4, 2]]))
    assert _third_derivative_jumps(cubic) > 0.1


@pytest.mark.parametrize("name", paths.NAMES)
def test_each_paper_path_is_c3_its_third_derivative_continuous_at_every_breakpoint(name):
    path = paths.paper(name)
    assert (path.s_start, path.s_end) == (0.0, 1.0)
    assert _breakpoints(path).size >= 3
    assert _third_derivative_jumps(path) < 1e-6


@pytest.mark.parametrize("name", paths.NAMES)
def test_each_paper_path_stays_inside_the_joint_ranges(name):
    robot = pp.robots.racer3()
    q = paths.paper(name)(np.linspace(0, 1, 20001))
    assert np.all(q.min(axis=0) > robot.position_lower + 0.05)
    assert np.all(q.max(axis=0) < robot.position_upper - 0.05)


def test_path_a_moves_all_six_joints():
    q = paths.paper("A")(np.linspace(0, 1, 2001))
    assert np.all(q.max(axis=0) - q.min(axis=0) > 0.5)   # rad


def test_path_b_lies_in_the_cubes_diagonal_plane_on_the_iso_rectangle():
    b = paths.paper_path("B")
    p = b.tool_path(np.linspace(0, 1, 4001))
    a, centre = paths.CUBE_EDGE_M, paths.CUBE_CENTRE_M
    # the plane through the upper near edge and the lower far edge: (x − xc) + (z − zc) = 0
    assert np.abs((p[:, 0] - centre[0]) + (p[:, 2] - centre[2])).max() < 1e-12
    assert b.geometry["sides_m"] == pytest.approx([0.8 * a, 0.8 * a * np.sqrt(2)], rel=1e-12)
    corners = paths.rectangle_corners()
    # the straight parts run along the rectangle's edges: every path point lies on or inside it
    u = (p - corners[0]) @ (corners[1] - corners[0]) / np.sum((corners[1] - corners[0]) ** 2)
    v = (p - corners[0]) @ (corners[3] - corners[0]) / np.sum((corners[3] - corners[0]) ** 2)
    assert u.min() > -1e-12 and u.max() < 1 + 1e-12 and v.min() > -1e-12 and v.max() < 1 + 1e-12
    assert np.isclose(u, 0.5).any() and np.isclose(v, 1.0).any()


@pytest.mark.parametrize("name", TASK_SPACE)
def test_the_ik_follows_the_tool_path_to_below_a_micrometre_and_a_microradian(name):
    entry = paths.paper_path(name)
    assert entry.ik.max_position_error_m < 1e-6 and entry.ik.max_orientation_error_rad < 1e-6
    # checked independently, by forward kinematics at points the IK never looked at
    s = np.sort(np.random.default_rng(7).uniform(0, 1, 400))
    position, rotation = frame_pose(pp.robots.racer3(), entry.joint_path(s))
    target = entry.tool_path.evaluate(s)
    assert np.linalg.norm(position - target.position_m, axis=1).max() < 1e-6
    angle = [np.linalg.norm(pinocchio.log3(t.T @ r)) for t, r in zip(target.rotation, rotation)]
    assert max(angle) < 1e-6


def test_the_joint_derivatives_match_finite_differences_of_independently_solved_poses():
    entry = paths.paper_path("B")
    robot, tool, joint = pp.robots.racer3(), entry.tool_path, entry.joint_path
    s = np.linspace(0.05, 0.95, 13)     # straight edges and blended corners alike
    options = IKOptions(tolerance=1e-13)

    def solved(points):
        target = tool.evaluate(points)
        return np.array([solve_pose(robot, p, r, joint(x)[0], options)
                         for x, p, r in zip(points, target.position_m, target.rotation)])

    def third(h):
        q = [solved(s + m * h) for m in (-2, -1, 1, 2)]
        return (q[3] - 2 * q[2] + 2 * q[1] - q[0]) / (2 * h**3), (q[2] - q[1]) / (2 * h), \
            (q[2] - 2 * solved(s) + q[1]) / h**2
    d3_h, d1_h, d2_h = third(2e-3)
    d3_half, d1_half, d2_half = third(1e-3)
    exact = joint.evaluate(s)
    richardson = [(4 * half - h) / 3 for h, half in ((d1_h, d1_half), (d2_h, d2_half), (d3_h, d3_half))]
    for estimate, value in zip(richardson, (exact.dq, exact.ddq, exact.dddq)):
        assert np.abs(estimate - value).max() < 1e-4 * np.abs(value).max()


@pytest.mark.parametrize("row_rule", ["safe", "midpoint"])
@pytest.mark.parametrize("name", paths.NAMES)
def test_lp_and_socp_agree_in_duration_on_each_paper_path(name, row_rule):
    robot = pp.robots.racer3()
    path = paths.paper(name)
    lp = pp.plan(path, robot=robot, method="linear", grid=100, row_rule=row_rule, solver="highs")
    socp = pp.plan(path, robot=robot, method="socp", grid=100, row_rule=row_rule)
    greedy = pp.plan(path, robot=robot, method="linear", grid=100, row_rule=row_rule)
    assert lp.report.passed and socp.report.passed and greedy.report.passed
    assert lp.duration_s == pytest.approx(socp.duration_s, rel=1e-3)
    # the default (reachability) is a feasible point of the same LP, so never faster than the min-time optimum;
    # on these task-space paths its greedy optimum is up to 0.14 % slower than the exact LP's at N = 100
    # (measured: path C 1.35e-3, B 1.02e-3, D 2.7e-4, A 1.4e-5), where the LP makes z alternate from node to
    # node near joint reversals (docs/methods.md, "Reachability and the exact LP")
    assert socp.duration_s * (1 - 2e-5) <= greedy.duration_s <= lp.duration_s * (1 + 2.5e-3)


def _reach_along_x(z_tcp):
    """Where a tool pointing down at height z_tcp [m] runs out of reach along +x (docs/.../racer3.md)."""
    shoulder_x, shoulder_z = 0.05, 0.242 + 0.123
    reach = 0.27 + np.hypot(0.05, 0.306)          # upper arm + elbow offset and forearm, to the wrist centre
    return shoulder_x + np.sqrt(reach**2 - (z_tcp + 0.08 - shoulder_z) ** 2)


def test_a_point_out_of_reach_is_named_by_s_and_tcp_position():
    z = 0.37
    line = ToolPath.polyline(np.array([[0.40, 0.0, z], [0.80, 0.0, z]]), 0.01, ToolOrientation(paths.TOOL_DOWN))
    with pytest.raises(OutOfReach) as caught:
        solve_path(pp.robots.racer3(), line, paths.SEED_Q)
    err = caught.value
    edge = _reach_along_x(z)
    assert edge < err.tcp_position_m[0] < edge + 0.005
    assert np.allclose(line(np.array([err.s]))[0], err.tcp_position_m)
    assert f"s = {err.s:.4f}" in str(err) and f"{err.tcp_position_m[0]:.4f}" in str(err)
    assert isinstance(err, pp.InvalidInput) and isinstance(err, pp.PathpacerError)


def test_a_path_into_the_wrist_singularity_stops_just_before_it_and_says_where():
    robot, z = pp.robots.racer3(), 0.22
    # independently: the tool-down pose with q5 = 0 (wrist axes 4 and 6 aligned) at this height
    def residual(x):
        position, rotation = frame_pose(robot, [0.0, x[0], x[1], 0.0, 0.0, 0.0])
        return [position[0, 2] - z, rotation[0, 0, 2]]
    q2, q3 = fsolve(residual, [0.5, -2.3], xtol=1e-13)
    singular_x = frame_pose(robot, [0.0, q2, q3, 0.0, 0.0, 0.0])[0][0, 0]
    line = ToolPath.polyline(np.array([[0.40, 0.0, z], [0.15, 0.0, z]]), 0.01, ToolOrientation(paths.TOOL_DOWN))
    with pytest.raises(SingularPose) as caught:
        solve_path(robot, line, paths.SEED_Q)
    err = caught.value
    assert singular_x < err.tcp_position_m[0] < singular_x + 0.015
    assert err.singular_value < IKOptions().min_singular_value
    assert np.allclose(line(np.array([err.s]))[0], err.tcp_position_m)
    assert f"s = {err.s:.4f}" in str(err)


def test_unknown_paper_path_names_are_refused():
    with pytest.raises(pp.InvalidInput, match="A, B, C, D"):
        paths.paper("E")
    assert paths.paper(" b ") is paths.paper("B")


def test_random_joint_paths_are_seeded_and_their_ends_lie_in_the_middle_half_of_the_joint_ranges():
    robot = pp.robots.racer3()
    first, again, other = (pp.paths.random_joint_path(robot, seed) for seed in (7, 7, 8))
    s = np.linspace(0.0, 1.0, 50)
    assert np.array_equal(first.evaluate(s).q, again.evaluate(s).q)
    assert not np.allclose(first.evaluate(s).q, other.evaluate(s).q)
    ends = first.evaluate(np.array([0.0, 1.0])).q  # the first and last waypoints
    offset = np.abs(ends - 0.5 * (robot.position_lower + robot.position_upper))
    assert np.all(offset[:, :5] <= 0.25 * (robot.position_upper - robot.position_lower)[:5])
    assert np.all(offset[:, 5] <= 2.0), "joint 6 (±47 rad of range) moves at most 2 rad from its middle"
