"""Every arm of example-robot-data with at least six actuated revolute joints plans from its unmodified URDF
(arm joints chosen by name, the rest locked), with a MoveIt joint_limits.yaml giving acceleration limits, and
its sampled trajectory passes the independent check against the unmodified URDF loaded again (the library's
and `pathpacer check` on the exported file): velocity, acceleration, torque (recomputed, the locked joints'
weight included) and positions. The torque of the reduced
model also equals the whole model's inverse dynamics with the locked joints held where they are locked."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio
import pytest
import yaml

import pathpacer as pp
from pathpacer.check import check_samples
from pathpacer.cli import main

from arms import ALL, FAST

ACCELERATION_PER_VELOCITY = 4.0   # [1/s]: the test files' acceleration limit, 4 × the URDF velocity limit


def write_joint_limits(file, robot: pp.Robot, urdf_velocity) -> None:
    """A MoveIt joint_limits.yaml with acceleration limits for the planned joints (and no change of velocity)."""
    entries = {}
    for name, v in zip(robot.joint_names, urdf_velocity):
        acceleration = ACCELERATION_PER_VELOCITY * (v if np.isfinite(v) else 2.0)
        entries[name] = {"has_velocity_limits": False, "max_velocity": 0.0,
                         "has_acceleration_limits": True, "max_acceleration": float(acceleration)}
    file.write_text(yaml.safe_dump({"joint_limits": entries}))


def quiet_waypoints(robot: pp.Robot, seed: int, count: int = 4, amplitude: float = 0.3) -> np.ndarray:
    """Waypoints around a pose where gravity needs little of the effort limits (an arm stretched out sideways may
    not hold itself up), within the middle of every range."""
    rng = np.random.default_rng(seed)
    lower = np.where(np.isfinite(robot.position_lower), robot.position_lower, -np.pi)
    upper = np.where(np.isfinite(robot.position_upper), robot.position_upper, np.pi)

    def load(q):
        zero = np.zeros_like(q)
        return (np.abs(robot.rnea(q, zero, zero)) / robot.effort_limit).max(axis=1)

    candidates = lower + (upper - lower) * rng.uniform(0.25, 0.75, size=(500, robot.n_joints))
    centre = candidates[np.argmin(load(candidates))]
    reach = np.minimum(amplitude, 0.2 * (upper - lower))
    around = centre + reach * rng.uniform(-1.0, 1.0, size=(50 * count, robot.n_joints))
    return np.vstack([centre, around[np.argsort(load(around))[:count - 1]]])


def whole_model_torque(urdf, robot: pp.Robot, samples) -> np.ndarray:
    """Inverse dynamics of the whole URDF model (no mimic modelling) with the locked joints at their positions and
    mimic followers of locked leaders where they follow: the planned joints' columns."""
    model = pinocchio.buildModelFromUrdf(str(urdf))
    data = model.createData()
    q0 = pinocchio.neutral(model)

    def put(q, name, value):
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 1:
            q[joint.idx_q] = value
        else:
            q[joint.idx_q:joint.idx_q + 2] = np.cos(value), np.sin(value)

    for locked in robot.locked:
        if locked.kind != "other" and model.existJointName(locked.name):
            put(q0, locked.name, locked.position)
    ids = [model.getJointId(name) for name in robot.joint_names]
    v_index = [model.joints[i].idx_v for i in ids]
    out = np.empty_like(samples.q)
    for k in range(samples.t.size):
        q, v, a = q0.copy(), np.zeros(model.nv), np.zeros(model.nv)
        for j, name in enumerate(robot.joint_names):
            put(q, name, samples.q[k, j])
        v[v_index], a[v_index] = samples.qd[k], samples.qdd[k]
        out[k] = pinocchio.rnea(model, data, q, v, a)[v_index]
    return out


def _plan_and_check(case, urdf_relative, joints, tmp_path, grid=50, dt=0.004):
    urdf = pp.robots.example_robot_data(urdf_relative)
    plain = pp.Robot.from_urdf(urdf, joints=joints)
    limits_file = tmp_path / f"{case}_joint_limits.yaml"
    write_joint_limits(limits_file, plain, plain.velocity_limit)
    robot = pp.Robot.from_urdf(urdf, joints=joints, joint_limits=limits_file)
    assert robot.joint_names == tuple(joints)
    assert robot.acceleration_limit is not None and np.all(np.isfinite(robot.acceleration_limit))
    assert sum(kind in ("revolute", "continuous") for kind in robot.joint_kinds) >= 6
    path = pp.JointPath.from_waypoints(quiet_waypoints(robot, seed=len(case)), shape="monotone",
                                       joint_names=list(joints))
    result = pp.plan(path, robot=robot, grid=grid)
    assert result.report.passed and result.positions.passed
    assert "acceleration" in result.limits
    samples = result.sample(dt)
    # the check, on a robot loaded again from the same unmodified files
    again = pp.Robot.from_urdf(urdf, joints=joints, joint_limits=limits_file)
    findings = {f.name: f for f in check_samples(samples, again, again.limits(), tolerance=2e-3)}
    for name in ("velocity", "acceleration", "position"):
        assert findings[name].passed, (case, findings[name])
    if "torque" in findings:
        assert findings["torque"].passed, (case, findings["torque"])
    # and `pathpacer check` on the exported file against the unmodified URDF (the file names the planned joints)
    exported = tmp_path / f"{case}.csv"
    samples.save(exported)
    assert main(["check", str(exported), "--robot", str(urdf), "--joint-limits", str(limits_file)]) == 0, case
    # the torque with the locked joints' weight: the whole model says the same
    torque = whole_model_torque(urdf, robot, samples)
    scale = np.maximum(np.abs(torque).max(axis=0), 1e-6)
    assert np.all(np.abs(torque - samples.tau) / scale < 1e-8), case
    return robot, result


@pytest.mark.parametrize("case, urdf, joints", FAST, ids=[c[0] for c in FAST])
def test_every_arm_plans_from_its_unmodified_urdf_and_passes_the_check(case, urdf, joints, tmp_path):
    _plan_and_check(case, urdf, joints, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("case, urdf, joints", ALL, ids=[c[0] for c in ALL])
def test_every_arm_variant_plans_smoothly_on_finer_grids(case, urdf, joints, tmp_path):
    robot, result = _plan_and_check(case, urdf, joints, tmp_path, grid=150, dt=0.001)
    smooth = pp.plan(result.trajectory.path, robot=robot, method="bspline", grid=100)
    assert smooth.report.passed


def test_an_arm_that_cannot_hold_itself_up_is_told_the_raise_that_plans():
    # PR2's URDF lacks the arm's counterbalance springs: stretched out, gravity needs more than the effort
    # limits. The diagnosis names the torque of the shoulder lift joint and a raise that is not 0 (it once said
    # "must rise by 0 N·m (0 %)"), and that raise is the one that plans: a little less does not.
    case, urdf_relative, joints = next(case for case in ALL if case[0] == "pr2_left")
    robot = pp.Robot.from_urdf(pp.robots.example_robot_data(urdf_relative), joints=joints)
    rng = np.random.default_rng(0)
    lower, upper = (np.where(np.isfinite(b), b, s * np.pi) for b, s in
                    ((robot.position_lower, -1), (robot.position_upper, 1)))
    path = pp.JointPath.from_waypoints(lower + (upper - lower) * rng.uniform(0.25, 0.75, size=(4, robot.n_joints)))
    limits = robot.limits()
    with pytest.raises(pp.Infeasible) as caught:
        pp.plan(path, limits, robot=robot, grid=50)
    err = caught.value
    assert err.limit == "torque" and err.joint == 2 and err.excess > 0.05 * robot.effort_limit[1]
    assert "l_shoulder_lift_joint" in str(err) and f"must rise by {err.excess:.4g} N·m" in str(err)
    assert "gravity and friction alone need more than the limit" in str(err)

    def torque(raise_by):
        return np.where(np.arange(robot.n_joints) == 1, robot.effort_limit + raise_by, robot.effort_limit)

    assert pp.plan(path, replace(limits, torque=torque(err.excess * (1 + 1e-6) + 1e-9)), robot=robot,
                   grid=50).report.passed
    with pytest.raises(pp.Infeasible):
        pp.plan(path, replace(limits, torque=torque(0.99 * err.excess)), robot=robot, grid=50)


def test_a_pose_the_arm_cannot_hold_at_rest_is_named_as_the_cause():
    # only the shoulder pan turns (about the vertical): gravity on the shoulder lift joint is the same all along,
    # and at the path's rest ends no speed profile can lower it, so the raise is exactly gravity's excess
    _, urdf_relative, joints = next(case for case in ALL if case[0] == "pr2_left")
    robot = pp.Robot.from_urdf(pp.robots.example_robot_data(urdf_relative), joints=joints)
    pose = np.array([0.5, 0.2, 0.0, -0.3, 0.0, -0.3, 0.0])
    zero = np.zeros((1, robot.n_joints))
    gravity = abs(robot.rnea(pose[None], zero, zero)[0, 1])
    limits = replace(robot.limits(), torque=np.where(np.arange(7) == 1, 0.9 * gravity, robot.effort_limit))
    path = pp.JointPath.from_waypoints([pose, pose + [0.5, 0, 0, 0, 0, 0, 0]])
    with pytest.raises(pp.Infeasible) as caught:
        pp.plan(path, limits, robot=robot, grid=50)
    err = caught.value
    assert err.limit == "torque" and err.joint == 2
    assert err.excess == pytest.approx(0.1 * gravity, rel=1e-6)
    assert "is exactly what gravity and friction need to hold that pose (111.1 % of the limit)" in str(err)


def test_the_worst_place_of_an_infeasible_arm_lies_in_the_stretch_it_names(tmp_path):
    # Baxter's shoulder holds the arm at rest up to s = 0.715 on this path; the worst place, s = 0.72, is just past
    # it, where the motion adds to gravity: the message named [0.54, 0.715] and "worst at s = 0.72"
    _, urdf_relative, joints = next(case for case in ALL if case[0] == "baxter_left")
    urdf = pp.robots.example_robot_data(urdf_relative)
    plain = pp.Robot.from_urdf(urdf, joints=joints)
    write_joint_limits(tmp_path / "limits.yaml", plain, plain.velocity_limit)
    robot = pp.Robot.from_urdf(urdf, joints=joints, joint_limits=tmp_path / "limits.yaml")
    lower, upper = robot.position_lower, robot.position_upper
    waypoints = lower + (upper - lower) * np.random.default_rng(1).uniform(0.25, 0.75, size=(4, robot.n_joints))
    with pytest.raises(pp.Infeasible) as caught:
        pp.plan(pp.JointPath.from_waypoints(np.round(waypoints, 6)), robot=robot)
    err = caught.value
    assert err.limit == "torque" and err.joint == 2 and err.excess > 0
    assert err.s_interval[0] <= err.s_worst <= err.s_interval[1]
    assert f"for s in [{err.s_interval[0]:.4f}, {err.s_interval[1]:.4f}]" in str(err)


def test_a_sharply_bending_path_keeps_its_limits_between_the_check_points(tmp_path):
    # the monotone shape bends joint 5 of this xArm7 path sharply before a waypoint; under a B-spline profile its
    # acceleration was 99.60 % at the check points and 100.12 % between them, which only the exported samples
    # showed (`pathpacer plan` refused to write them)
    _, urdf_relative, joints = next(case for case in ALL if case[0] == "xarm7")
    urdf = pp.robots.example_robot_data(urdf_relative)
    plain = pp.Robot.from_urdf(urdf, joints=joints)
    write_joint_limits(tmp_path / "limits.yaml", plain, plain.velocity_limit)
    robot = pp.Robot.from_urdf(urdf, joints=joints, joint_limits=tmp_path / "limits.yaml")
    waypoints = [[0.860556, -0.460384, -2.884148, 0.871804, 1.968335, 1.722058, 0.670012],
                 [1.441969, 0.108296, 2.733641, 2.518007, -3.124386, 1.588258, -2.930568],
                 [1.442968, -0.655866, 2.281920, 1.952899, -1.258447, 0.537425, -2.963655],
                 [-2.360698, 0.372036, 0.924819, 2.105144, -0.730875, 1.926208, 3.021178]]
    path = pp.JointPath.from_waypoints(waypoints, shape="monotone", joint_names=joints)
    result = pp.plan(path, robot=robot, method="bspline")
    assert result.report.passed
    samples = result.sample(0.0005)
    findings = {f.name: f for f in check_samples(samples, robot, result.limits, tolerance=1e-3)}
    assert findings["acceleration"].passed, findings["acceleration"]
