"""Robots as users bring them (issue 10's defects, one test or more each): joints chosen by name and the rest
locked, continuous and mimic joints, per-joint limits, MoveIt joint_limits.yaml, units by joint kind."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pinocchio
import pytest
import yaml

import pathpacer as pp
from pathpacer.check import check_samples

PANDA_URDF = pp.robots.example_robot_data("panda_description/urdf/panda.urdf")
KINOVA_URDF = pp.robots.example_robot_data("kinova_description/robots/kinova.urdf")
PANDA_ARM = [f"panda_joint{i}" for i in range(1, 8)]
PANDA_LIMITS = Path(__file__).resolve().parents[1] / "examples" / "panda" / "joint_limits.yaml"
PANDA_WAYPOINTS = np.array([[0.0, -0.6, 0.0, -2.2, 0.0, 1.6, 0.8],
                            [0.9, -0.2, 0.4, -1.6, 0.3, 1.9, 1.2],
                            [1.6, 0.3, -0.2, -2.0, 0.8, 2.4, 0.2]])


def panda(**options) -> pp.Robot:
    return pp.Robot.from_urdf(PANDA_URDF, joints=PANDA_ARM, **options)


def edited_urdf(tmp_path, joint: str, **attributes) -> str:
    """The Panda URDF with ``attributes`` of one joint's <limit> changed (e.g. effort="0")."""
    text = PANDA_URDF.read_text()
    start = text.index(f'<joint name="{joint}"')
    end = text.index("</joint>", start)
    block = text[start:end]
    for key, value in attributes.items():
        block = re.sub(rf'{key}="[^"]*"', f'{key}="{value}"', block)
    file = tmp_path / "panda_edited.urdf"
    file.write_text(text[:start] + block + text[end:])
    return str(file)


# ------------------------------------------------------------------------------ choosing the planned joints

def test_panda_plans_its_seven_arm_joints_with_the_fingers_locked():
    robot = panda(locked={"panda_finger_joint1": 0.03})
    assert robot.n_joints == 7 and robot.joint_names == tuple(PANDA_ARM)
    locked = {j.name: j for j in robot.locked}
    assert set(locked) == {"panda_finger_joint1", "panda_finger_joint2"}
    assert locked["panda_finger_joint2"].position == pytest.approx(0.03)      # the mimic follows its locked leader
    text = robot.describe()
    assert "7 planned joints" in text and "panda_finger_joint1 = 0.03 m" in text


def test_locked_fingers_still_weigh_on_the_arm():
    """Gravity torque of the reduced model = the whole model's with the fingers where they are locked, and differs
    from a model without the hand by the hand's weight."""
    robot = panda(locked={"panda_finger_joint1": 0.02})
    full = pinocchio.buildModelFromUrdf(str(PANDA_URDF))
    q = np.array([0.3, -0.4, 0.2, -2.0, 0.1, 1.7, 0.5])
    q_full = np.concatenate([q, [0.02, 0.02]])
    expected = pinocchio.rnea(full, full.createData(), q_full, np.zeros(9), np.zeros(9))[:7]
    zero = np.zeros((1, 7))
    assert np.allclose(robot.rnea(q[None], zero, zero)[0], expected, atol=1e-10)


def test_a_mimic_joint_follows_its_planned_leader():
    robot = pp.Robot.from_urdf(PANDA_URDF, joints=PANDA_ARM + ["panda_finger_joint1"])
    assert robot.n_joints == 8 and robot.joint_kinds[-1] == "prismatic"
    (mimic,) = robot.mimic
    assert mimic.name == "panda_finger_joint2" and mimic.modelled
    # the leader drives both fingers: its force is the sum of both fingers' forces in the unmimicked model
    full = pinocchio.buildModelFromUrdf(str(PANDA_URDF))
    q = np.array([0.1, 0.2, 0.0, -1.5, 0.0, 1.5, 0.0, 0.02])
    v = np.linspace(-0.3, 0.3, 8)
    a = np.linspace(0.5, -0.5, 8)
    tau_full = pinocchio.rnea(full, full.createData(), np.append(q, q[-1]), np.append(v, v[-1]), np.append(a, a[-1]))
    tau = robot.rnea(q[None], v[None], a[None])[0]
    assert np.allclose(tau[:7], tau_full[:7], atol=1e-9)
    assert tau[7] == pytest.approx(tau_full[7] + tau_full[8], abs=1e-9)


def test_without_mimic_modelling_a_follower_is_locked_with_a_note(monkeypatch):
    real = pinocchio.buildModelFromUrdf

    def without_mimic(path, *args, **kwargs):
        if "mimic" in kwargs:
            raise TypeError("no mimic keyword in this Pinocchio")
        return real(path, *args)

    monkeypatch.setattr(pinocchio, "buildModelFromUrdf", without_mimic)
    robot = pp.Robot.from_urdf(PANDA_URDF, joints=PANDA_ARM + ["panda_finger_joint1"])
    assert robot.n_joints == 8
    assert [j.name for j in robot.locked] == ["panda_finger_joint2"]
    assert any("panda_finger_joint2 mimics the planned joint panda_finger_joint1" in n for n in robot.notes)


def test_joints_in_the_users_order_are_the_paths_columns():
    order = ["panda_joint3", "panda_joint1", "panda_joint2"] + PANDA_ARM[3:]
    mixed, plain = pp.Robot.from_urdf(PANDA_URDF, joints=order), panda()
    rng = np.random.default_rng(1)
    q, v, a = rng.uniform(-1, 1, (3, 5, 7))
    permutation = [2, 0, 1, 3, 4, 5, 6]
    assert np.allclose(mixed.rnea(q, v, a), plain.rnea(q[:, np.argsort(permutation)], v[:, np.argsort(permutation)],
                                                       a[:, np.argsort(permutation)])[:, permutation], atol=1e-10)


@pytest.mark.parametrize("options, words", [
    ({"joints": ["panda_joint1", "panda_jiont2"]}, ["no joint 'panda_jiont2'", "did you mean panda_joint2"]),
    ({"joints": PANDA_ARM + ["panda_finger_joint2"]}, ["panda_finger_joint2 mimics panda_finger_joint1"]),
    ({"joints": ["panda_joint1", "panda_joint1"]}, ["panda_joint1 more than once"]),
    ({"joints": PANDA_ARM, "locked": {"panda_joint1": 0.0}}, ["both planned", "and locked"]),
    ({"joints": PANDA_ARM, "locked": {"panda_finger_joint1": 0.5}}, ["outside its range [0, 0.04] m"]),
    ({"joints": PANDA_ARM, "locked": {"panda_finger_joint2": 0.01}}, ["lock panda_finger_joint1 instead"]),
])
def test_a_wrong_joint_choice_names_the_joint_and_the_fix(options, words):
    with pytest.raises(pp.InvalidInput) as error:
        pp.Robot.from_urdf(PANDA_URDF, **options)
    for word in words:
        assert word in str(error.value)


# ------------------------------------------------------------------------------ continuous joints

def test_continuous_joints_plan_as_angles_without_a_range():
    robot = pp.Robot.from_urdf(KINOVA_URDF)
    assert robot.joint_kinds.count("continuous") == 3
    continuous = np.array([k == "continuous" for k in robot.joint_kinds])
    assert np.all(np.isinf(robot.position_lower[continuous])) and np.all(np.isfinite(robot.velocity_limit))
    # angles beyond ±π on the endless joints are fine; the inverse dynamics is the model's with (cos, sin)
    full = pinocchio.buildModelFromUrdf(str(KINOVA_URDF))
    theta = np.array([[4.0, 2.0, 2.0, -5.0, 2.0, 7.0]])
    expected = pinocchio.rnea(full, full.createData(), pinocchio.integrate(full, pinocchio.neutral(full), theta[0]),
                              np.full(6, 0.2), np.full(6, -0.1))
    assert np.allclose(robot.rnea(theta, np.full((1, 6), 0.2), np.full((1, 6), -0.1))[0], expected, atol=1e-10)
    waypoints = np.array([[0.0, 2.5, 2.5, 0.0, 2.5, 0.0], [3.5, 2.9, 2.0, -4.0, 3.0, 6.5]])
    result = pp.plan(pp.JointPath.from_waypoints(waypoints), pp.Limits(acceleration=2.0), robot=robot, grid=40)
    assert result.report.passed and result.positions.passed



def test_a_continuous_joint_that_turns_the_long_way_round_gets_a_note_with_the_short_way():
    # wrapped angles, as a controller logs them: 3.0 then -3.1 rad is planned as -6.1 rad, the long way round
    robot = pp.Robot.from_urdf(KINOVA_URDF)
    waypoints = np.array([[3.0, 2.9, 1.3, -2.1, 1.4, 0.0], [-3.1, 3.1, 1.0, -1.5, 1.2, 1.0]])
    result = pp.plan(pp.JointPath.from_waypoints(waypoints), pp.Limits(acceleration=2.0), robot=robot, grid=30)
    turns = [note for note in result.notes if "a continuous joint, turns by" in note]
    assert len(turns) == 1 and "joint 1 (j2s6s200_joint_1)" in turns[0] and "-6.1 rad" in turns[0]
    assert f"the short way round is {2 * np.pi - 6.1:.4g} rad (waypoint 2 at {3.0 + 2 * np.pi - 6.1:.6g} rad" in turns[0]
    # where joint 1 stays put, no note
    short = pp.plan(pp.JointPath.from_waypoints(waypoints * [0, 1, 1, 1, 1, 1]),
                    pp.Limits(acceleration=2.0), robot=robot, grid=30)
    assert not [note for note in short.notes if "continuous joint" in note]


# ------------------------------------------------------------------------------ per-joint limits

@pytest.mark.parametrize("attribute, quantity, acceleration", [("effort", "torque", None),
                                                                 ("velocity", "velocity", 15.0)])
def test_one_unset_urdf_limit_leaves_every_other_joint_limited(tmp_path, attribute, quantity, acceleration):
    """A zero effort (velocity) on joint 3 used to drop the torque (velocity) limit of every joint; now only that
    joint's is unset, the plan says so by name, and the trajectory passes the check against the original URDF
    on every other joint."""
    robot = pp.Robot.from_urdf(edited_urdf(tmp_path, "panda_joint3", **{attribute: "0"}), joints=PANDA_ARM)
    original = panda()
    assert np.isinf(getattr(robot, "effort_limit" if quantity == "torque" else "velocity_limit")[2])
    path = pp.JointPath.from_waypoints(PANDA_WAYPOINTS)
    result = pp.plan(path, pp.Limits(acceleration=acceleration), robot=robot, grid=60)
    assert quantity in result.limits and np.isinf(result.limits[quantity].upper[2])
    note = next(n for n in result.notes if n.startswith(f"no {quantity} limit"))
    assert "joint 3 (panda_joint3)" in note and "give the limit" in note
    assert f"{quantity} of joint 3 (panda_joint3)" in result.report.summary()
    samples = result.sample(0.002)
    bounds = original.limits().bounds(7)
    values = {"torque": original.inverse_dynamics(samples.q, samples.qd, samples.qdd), "velocity": samples.qd}
    ratio = bounds[quantity].ratio(values[quantity])
    others = np.delete(ratio, 2, axis=1)
    assert others.max() <= 1.002           # every other joint within its limit of the original URDF
    assert others.max() > 0.95             # and the limit binds somewhere: it was imposed


def test_per_joint_lists_may_leave_a_joint_unset():
    limits = pp.Limits(velocity=[1.0, None, 2.0], acceleration=[1.0, np.inf, 3.0])
    bounds = limits.bounds(3)
    assert np.isinf(bounds["velocity"].upper[1]) and np.isinf(bounds["velocity"].lower[1])
    assert list(bounds["acceleration"].unset) == [1]
    assert pp.Limits(velocity=[None, None]).bounds(2) == {}


def test_a_plan_without_acceleration_limits_says_so():
    result = pp.plan(pp.JointPath.from_waypoints(PANDA_WAYPOINTS), robot=panda(), grid=40)
    assert any(n.startswith("no acceleration limit on any joint") for n in result.notes)
    assert "note: no acceleration limit" in result.summary()


# ------------------------------------------------------------------------------ joint_limits.yaml

def test_joint_limits_file_gives_the_panda_its_datasheet_accelerations():
    robot = panda(joint_limits=PANDA_LIMITS)
    assert robot.acceleration_limit.tolist() == [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
    assert robot.jerk_limit[0] == 7500.0
    result = pp.plan(pp.JointPath.from_waypoints(PANDA_WAYPOINTS), robot=robot, grid=60)
    worst = result.report.utilisation()["acceleration"]
    assert worst.ratio == pytest.approx(1.0, abs=2e-3)    # the datasheet's limit binds (60.9 rad/s² without it)
    assert not any("acceleration" in n for n in result.notes)


def test_joint_limits_file_overrides_the_urdf_only_where_its_flag_is_true(tmp_path):
    file = tmp_path / "joint_limits.yaml"
    file.write_text(yaml.safe_dump({"joint_limits": {
        "panda_joint1": {"has_velocity_limits": True, "max_velocity": 1.0, "has_effort_limits": True,
                         "max_effort": 50.0, "has_acceleration_limits": True, "max_acceleration": 5.0},
        "panda_joint2": {"has_velocity_limits": False, "max_velocity": 9.0, "has_acceleration_limits": False,
                         "max_acceleration": 3.0, "has_position_limits": True, "min_position": -1.0,
                         "max_position": 1.0}},
        "default_velocity_scaling_factor": 0.1}))
    robot = panda(joint_limits=file)
    assert robot.velocity_limit[:2].tolist() == [1.0, 2.175] and robot.effort_limit[0] == 50.0
    assert robot.acceleration_limit[0] == 5.0 and np.isinf(robot.acceleration_limit[1:]).all()
    assert (robot.position_lower[1], robot.position_upper[1]) == (-1.0, 1.0)
    assert any("max_velocity = 9.0 ignored" in n for n in robot.notes)
    assert any("default_velocity_scaling_factor ignored" in n for n in robot.notes)


@pytest.mark.parametrize("content, words", [
    ({"joint_limits": {"panda_joint9": {"has_acceleration_limits": True, "max_acceleration": 1.0}}},
     ["panda_joint9", "not in the URDF"]),
    ({"joint_limits": {"panda_joint1": {"has_acceleration_limits": True, "max_acceleration": -1.0}}},
     ["joint_limits.panda_joint1.max_acceleration must be > 0"]),
    ({"joint_limits": {"panda_joint1": {"has_acceleration_limits": True}}}, ["max_acceleration is missing"]),
    ({"joint_limits": {"panda_joint1": {"has_acceleration_limit": True}}}, ["unknown key(s) has_acceleration_limit"]),
    ({"limits": {}}, ["a mapping 'joint_limits:'"]),
])
def test_a_malformed_joint_limits_file_names_the_key(tmp_path, content, words):
    file = tmp_path / "joint_limits.yaml"
    file.write_text(yaml.safe_dump(content))
    with pytest.raises(pp.InvalidInput) as error:
        panda(joint_limits=file)
    for word in words:
        assert word in str(error.value)


def test_a_share_applies_to_every_limit_the_robot_has():
    robot = panda(joint_limits=PANDA_LIMITS)
    own = robot.limits()
    for quantity in ("velocity", "acceleration", "jerk", "torque"):
        scaled = own.scaled(0.8, quantity)
        assert np.allclose(getattr(scaled, quantity), 0.8 * getattr(own, quantity))


# ------------------------------------------------------------------------------ units by joint kind

def test_prismatic_joints_are_reported_in_metres_and_newtons():
    robot = pp.Robot.from_urdf(PANDA_URDF, joints=PANDA_ARM + ["panda_finger_joint1"])
    waypoints = np.column_stack([PANDA_WAYPOINTS, [0.0, 0.03, 0.01]])
    result = pp.plan(pp.JointPath.from_waypoints(waypoints, shape="monotone"), pp.Limits(velocity=[None] * 7 + [0.01]),
                     robot=robot, grid=40)
    velocity = result.report.utilisation()["velocity"]
    assert velocity.joint == 8 and velocity.unit == "m/s" and " m/s against the " in velocity.describe()
    torque = [c for c in result.report.checks if c.limit == "torque"]
    assert torque[-1].unit == "N" and torque[0].unit == "N·m"
    findings = check_samples(result.sample(0.002), robot, robot.limits().replace(velocity=[None] * 7 + [0.01]))
    assert next(f for f in findings if f.name == "velocity").unit == "m/s"
    assert pp.limits.unit("jerk", "prismatic") == "m/s³" and pp.limits.unit("torque", "continuous") == "N·m"


def test_exports_and_plots_say_metres_for_prismatic_joints(tmp_path):
    robot = pp.Robot.from_urdf(PANDA_URDF, joints=PANDA_ARM + ["panda_finger_joint1"])
    waypoints = np.column_stack([PANDA_WAYPOINTS, [0.0, 0.03, 0.01]])
    result = pp.plan(pp.JointPath.from_waypoints(waypoints, shape="monotone"), pp.Limits(acceleration=5.0),
                     robot=robot, grid=30)
    samples = result.sample(0.01)
    assert samples.joint_kinds[-1] == "prismatic"
    samples.save(tmp_path / "t.json")
    units = yaml.safe_load((tmp_path / "t.json").read_text())["units"]
    assert units["q"] == ["rad"] * 7 + ["m"] and units["tau"][-1] == "N" and units["qdd"][0] == "rad/s^2"
    samples.save(tmp_path / "t.yaml")
    assert "(m, m/s, m/s^2, N for prismatic joints)" in (tmp_path / "t.yaml").read_text().splitlines()[0]
    from pathpacer.plot import plot_samples
    plot_samples(samples, None, tmp_path / "t.png")     # unlimited panels labelled "rad/s or m/s"
    assert pp.limits.units("velocity", samples.joint_kinds) == "rad/s or m/s"


def test_inverse_kinematics_works_on_continuous_joints_and_the_users_joint_order():
    """pathpacer.ik maps the planned angles to the model's (cos, sin) pairs and its Jacobian's columns to the
    planned order: a pose solved from a seed is the pose of the angles found, by Pinocchio's own kinematics."""
    from pathpacer import ik

    robot = pp.Robot.from_urdf(KINOVA_URDF, joints=[f"j2s6s200_joint_{i}" for i in (2, 1, 3, 4, 5, 6)])
    frame = "j2s6s200_end_effector"
    target = np.array([3.5, 2.9, 2.0, -4.0, 3.0, 6.5])           # planned order: joint 2 first
    position, rotation = ik.frame_pose(robot, target, frame)
    full = pinocchio.buildModelFromUrdf(str(KINOVA_URDF))
    data = full.createData()
    model_order = target[[1, 0, 2, 3, 4, 5]]
    pinocchio.framesForwardKinematics(full, data, pinocchio.integrate(full, pinocchio.neutral(full), model_order))
    placement = data.oMf[full.getFrameId(frame)]
    assert np.allclose(position[0], placement.translation, atol=1e-12)
    found = ik.solve_pose(robot, position[0], rotation[0], target + 0.05, ik.IKOptions(frame=frame))
    again, _ = ik.frame_pose(robot, found, frame)
    assert np.allclose(again[0], position[0], atol=1e-9)
