"""Trajectory files record the robot their plan was for (planned and locked joints, payload, mounting), and
`pathpacer check FILE --robot URDF` checks against that robot: the same torque as the plan's, without repeating
--lock, --payload or --base-rpy; a check against another robot (another payload, mounting, locked position or
URDF) fails, saying what differs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pathpacer as pp
from pathpacer.cli import main

URDF = str(pp.robots.example_robot_data("panda_description/urdf/panda.urdf"))
LIMITS = str(Path(__file__).resolve().parents[1] / "examples" / "panda" / "joint_limits.yaml")
ARM = [f"panda_joint{i}" for i in range(1, 8)]
WAYPOINTS = [[0.0, -0.6, 0.0, -2.2, 0.0, 1.6, 0.8], [0.9, -0.2, 0.4, -1.6, 0.3, 1.9, 1.2],
             [1.6, 0.3, -0.2, -2.0, 0.8, 2.4, 0.2]]
# 1.5 kg, its centre 0.1 m out along the hand's z, with an inertia about it [kg·m²]; on a wall
PAYLOAD = "1.5,0,0,0.1,0.004,0,0,0.005,0,0.002@panda_hand"
WALL = "1.5707963,0,0"
FORMATS = (".csv", ".json", ".npz", ".yaml", ".goal.yaml")


def run(argv, capsys):
    code = main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def torque_line(out: str) -> str:
    return next(line for line in out.splitlines() if line.strip().startswith("torque"))


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    """The files of one CLI plan of the Panda arm with a locked finger, a payload with inertia and a wall mounting."""
    folder = tmp_path_factory.mktemp("recorded")
    waypoints = folder / "waypoints.csv"
    waypoints.write_text(",".join(ARM) + "\n" + "\n".join(",".join(map(str, row)) for row in WAYPOINTS) + "\n")
    outs = [folder / f"panda{suffix}" for suffix in FORMATS]
    argv = ["plan", "--robot", URDF, "--joints", ",".join(ARM), "--lock", "panda_finger_joint1=0.03",
            "--joint-limits", LIMITS, "--payload", PAYLOAD, "--base-rpy", WALL, "--waypoints", waypoints, "--grid", 60]
    for out in outs:
        argv += ["--out", out]
    assert main([str(a) for a in argv]) == 0
    return outs


def test_every_format_records_the_robot_and_reads_it_back(tmp_path):
    robot = pp.Robot.from_urdf(URDF, joints=ARM, locked={"panda_finger_joint1": 0.03}, joint_limits=LIMITS) \
        .with_payload(1.5, (0, 0, 0.1), (0.004, 0, 0, 0.005, 0, 0.002), "panda_hand").mounted((1.5707963, 0, 0))
    samples = pp.plan(pp.JointPath.from_waypoints(WAYPOINTS), robot=robot, grid=30).sample(0.01)
    record = samples.robot
    assert record["locked"] == {"panda_finger_joint1": 0.03} and record["joints"] == ARM
    assert record["payloads"] == [{"mass_kg": 1.5, "com_m": [0.0, 0.0, 0.1], "inertia": [0.004, 0, 0, 0.005, 0, 0.002],
                                   "frame": "panda_hand"}]
    assert record["gravity_m_s2"] == pytest.approx([0.0, -9.81, 0.0], abs=1e-5)    # on a wall
    for suffix in FORMATS:
        file = samples.save(tmp_path / f"panda{suffix}")
        assert pp.SampledTrajectory.load(file).robot == record, suffix


@pytest.mark.parametrize("index", range(len(FORMATS)), ids=FORMATS)
def test_check_of_each_export_takes_the_plans_robot_from_the_file(planned, index, capsys):
    file = planned[index]
    code, out, err = run(["check", file, "--robot", URDF, "--joint-limits", LIMITS], capsys)
    assert code == 0, out + err
    assert "robot        ok: the one planned for" in out and "payload 1.5 kg" in out and "1 locked" in out
    assert "records the robot it was planned for" in err
    if FORMATS[index] != ".csv":
        return
    # the same as giving every flag again
    code, again, _ = run(["check", file, "--robot", URDF, "--joint-limits", LIMITS, "--lock", "panda_finger_joint1=0.03",
                          "--payload", PAYLOAD, "--base-rpy", WALL], capsys)
    assert code == 0 and torque_line(again) == torque_line(out)


def test_the_checked_torque_is_the_plans_own(planned):
    samples = pp.SampledTrajectory.load(planned[0])
    robot = pp.Robot.from_urdf(URDF, joints=ARM, locked={"panda_finger_joint1": 0.03}) \
        .with_payload(1.5, (0, 0, 0.1), (0.004, 0, 0, 0.005, 0, 0.002), "panda_hand").mounted((1.5707963, 0, 0))
    tau = robot.inverse_dynamics(samples.q, samples.qd, samples.qdd)
    assert np.allclose(tau, samples.tau, rtol=0, atol=1e-9 * np.abs(samples.tau).max())
    bare = pp.Robot.from_urdf(URDF, joints=ARM).inverse_dynamics(samples.q, samples.qd, samples.qdd)
    assert np.abs(bare - samples.tau).max() > 1.0          # [N·m]: the payload and the wall matter


@pytest.mark.parametrize("flags, words", [
    (["--payload", "0.5"], ["payload 1.5 kg at (0, 0, 0.1) m in panda_hand, inertia (0.004, 0, 0, 0.005, 0, 0.002) kg·m² in the plan", "in the plan, 0.5 kg"]),
    (["--gravity", "0,0,-9.81"], ["gravity (0, -9.81, ", "m/s² in the plan, (0, 0, -9.81) here"]),
    (["--lock", "panda_finger_joint1=0.01"], ["panda_finger_joint1 locked at 0.03 in the plan, at 0.01 here"]),
])
def test_a_check_against_another_robot_fails_saying_what_differs(planned, capsys, flags, words):
    code, out, _ = run(["check", planned[0], "--robot", URDF] + flags, capsys)
    assert code == 1
    assert "robot        DIFFERENT: not the robot the trajectory was planned for" in out
    assert "check FAILED: robot (another robot than planned for)" in out
    for word in words:
        assert word in out


def test_a_check_against_another_urdf_with_the_same_joint_names_fails(tmp_path, capsys):
    ur = "ur_description/urdf/{}_robot.urdf"
    ur10 = pp.Robot.from_urdf(pp.robots.example_robot_data(ur.format("ur10")))
    path = pp.JointPath.from_waypoints([[0.0, -1.2, 1.0, -1.4, -1.5, 0.0], [0.6, -1.0, 1.4, -1.9, -1.2, 0.5]])
    file = pp.plan(path, robot=ur10, grid=30).sample(0.01).save(tmp_path / "ur10.csv")
    code, out, _ = run(["check", file, "--robot", pp.robots.example_robot_data(ur.format("ur5"))], capsys)
    assert code == 1 and "its links weigh" in out and "'ur10_robot' it was planned for" in out
    assert "another robot or URDF" in out


def test_a_file_without_a_record_is_checked_as_given_and_says_so(planned, tmp_path, capsys):
    lines = planned[0].read_text().splitlines(keepends=True)
    assert lines[0].startswith("t,s,q_panda_joint1") and lines[-1].startswith("# pathpacer robot: {")
    bare = tmp_path / "bare.csv"
    bare.write_text("".join(lines[:-1]))
    code, out, err = run(["check", bare, "--robot", URDF, "--joint-limits", LIMITS], capsys)
    assert "does not record the robot it was planned for" in err and "give --lock, --payload" in err
    assert "planned for" not in out                              # no robot finding: nothing to compare with
    _, recorded, _ = run(["check", planned[0], "--robot", URDF, "--joint-limits", LIMITS], capsys)
    assert torque_line(out) != torque_line(recorded)              # checked without the payload and the wall


def test_a_check_without_the_plans_joint_limits_says_that_acceleration_goes_unchecked(planned, capsys):
    code, out, err = run(["check", planned[1], "--robot", URDF], capsys)
    assert code == 0 and "acceleration" not in out
    assert "the plan's robot had acceleration limits that 'panda' as given has not" in err
    assert "give the plan's --joint-limits FILE.yaml" in err
