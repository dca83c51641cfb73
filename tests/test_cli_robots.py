"""Real robots on the command line and in job files: --joints, --lock, --joint-limits, --payload, --gravity,
--base-rpy (robot.* keys); `check` against the unmodified URDF; shares of every limit the robot has."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pathpacer as pp
from pathpacer.cli import main
from pathpacer.job import Job

ROOT = Path(__file__).resolve().parents[1]
URDF = str(pp.robots.example_robot_data("panda_description/urdf/panda.urdf"))
LIMITS = str(ROOT / "examples" / "panda" / "joint_limits.yaml")
ARM = ",".join(f"panda_joint{i}" for i in range(1, 8))
WAYPOINTS = ("panda_joint1,panda_joint2,panda_joint3,panda_joint4,panda_joint5,panda_joint6,panda_joint7,"
             "panda_finger_joint1\n0.0,-0.6,0.0,-2.2,0.0,1.6,0.8,0.01\n0.9,-0.2,0.4,-1.6,0.3,1.9,1.2,0.01\n"
             "1.6,0.3,-0.2,-2.0,0.8,2.4,0.2,0.01\n")


def run(argv, capsys):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.fixture
def waypoints(tmp_path):
    file = tmp_path / "waypoints.csv"
    file.write_text(WAYPOINTS)
    return str(file)


def test_plan_and_check_a_panda_from_its_unmodified_urdf(tmp_path, waypoints, capsys):
    out_file = str(tmp_path / "panda.csv")
    code, out, err = run(["plan", "--robot", URDF, "--joints", ARM, "--joint-limits", LIMITS, "--waypoints", waypoints,
                          "--max-acceleration", "80%", "--payload", "1.5,0,0,0.1", "--out", out_file], capsys)
    assert code == 0, err
    assert "7 planned joints" in out and "locked (2): panda_finger_joint1 = 0 m" in out
    assert "columns are taken by name" in err                   # the finger's column is left out by its name
    assert "acceleration   100.00 %" in out
    # the check, against the unmodified URDF: the planned joints come from the file's joint names
    code, out, err = run(["check", out_file, "--robot", URDF, "--joint-limits", LIMITS, "--payload", "1.5,0,0,0.1",
                          "--max-acceleration", "80%"], capsys)
    assert code == 0, out + err
    assert "check passed" in out and "position" in out and "records the robot it was planned for" in err
    assert "robot        ok: the one planned for: 'panda', 7 joints planned" in out
    # without --payload the file's own payload is taken: the same torque; with another one the check fails
    torque_with = float(out.split("torque")[1].split("%")[0])
    _, out, _ = run(["check", out_file, "--robot", URDF, "--joint-limits", LIMITS], capsys)
    assert float(out.split("torque")[1].split("%")[0]) == torque_with
    # the datasheet acceleration (not 80 % of it) checked: 80 % used
    assert "acceleration    80.0" in out
    code, out, _ = run(["check", out_file, "--robot", URDF, "--payload", "0.5,0,0,0.1"], capsys)
    assert code == 1 and "DIFFERENT" in out and "payload 1.5 kg at (0, 0, 0.1) m in panda_link7 in the plan" in out


def test_check_finds_positions_outside_the_range(tmp_path, capsys):
    robot = pp.Robot.from_urdf(URDF, joints=ARM.split(","))
    waypoints = np.array([[0.0, -0.5, 0.0, -2.6, 0.0, 1.5, 0.0], [0.1, -0.45, 0.05, -0.3, 0.05, 1.55, 0.05],
                          [1.5, 0.5, 1.0, -0.1, 1.0, 2.5, 1.5]])
    result = pp.plan(pp.JointPath.from_waypoints(waypoints), pp.Limits(acceleration=10.0), robot=robot, grid=40,
                     position_limits="warn")
    file = tmp_path / "outside.csv"
    result.sample(0.002).save(file)
    code, out, _ = run(["check", str(file), "--robot", URDF], capsys)
    assert code == 1 and "position" in out and "EXCEEDED" in out and "joint 4 (panda_joint4)" in out


def test_a_share_needs_the_limit_and_says_where_to_give_it(waypoints, capsys):
    code, _, err = run(["plan", "--robot", URDF, "--joints", ARM, "--waypoints", waypoints, "--max-jerk", "50%",
                        "--method", "bspline"], capsys)
    assert code == 2 and "no jerk limit of its own" in err and "--joint-limits FILE.yaml" in err
    code, _, err = run(["plan", "--robot", URDF, "--joints", ARM, "--joint-limits", LIMITS, "--waypoints", waypoints,
                        "--max-jerk", "50%", "--method", "bspline"], capsys)
    assert code == 0, err


@pytest.mark.parametrize("flags, words", [
    (["--joints", "panda_joint1,panda_jont2"], ["--joints", "no joint 'panda_jont2'", "did you mean panda_joint2"]),
    (["--lock", "panda_finger_joint1"], ["--lock", "NAME=POSITION"]),
    (["--joints", ARM, "--lock", "panda_finger_joint1=0.5"], ["--lock", "outside its range [0, 0.04] m"]),
    (["--joint-limits", "nowhere.yaml"], ["--joint-limits", "nowhere.yaml"]),
    (["--payload", "0,1"], ["--payload", "MASS[,X,Y,Z[,IXX,", "2 numbers given: 1, 4 or 10"]),
    (["--joints", ARM, "--payload", "2,0,0,0.1,5"], ["--payload", "5 numbers given", "got 2,0,0,0.1,5"]),
    (["--joints", ARM, "--payload", "2,0,0,0.1,1,2,0,1,0,1"], ["--payload", "(1, 2, 0, 1, 0, 1) kg·m²",
                                                               "positive semi-definite"]),
    (["--joints", ARM, "--payload", "2,0,0,0.1@gripper"], ["--payload", "no frame 'gripper'", "panda_hand"]),
    (["--joints", ARM, "--payload", "2,0,0,0.1@"], ["--payload", "a link name after @"]),
    (["--gravity", "0,9.81"], ["--gravity", "three numbers"]),
])
def test_bad_robot_flags_name_the_flag(waypoints, capsys, flags, words):
    code, _, err = run(["plan", "--robot", URDF, "--waypoints", waypoints] + flags, capsys)
    assert code == 2
    for word in words:
        assert word in err


def test_robot_flags_need_a_urdf_or_a_robot(capsys, tmp_path):
    code, _, err = run(["plan", "--robot", "racer3", "--joints", "a,b", "--path", "A"], capsys)
    assert code == 2 and "apply to URDF files" in err
    file = tmp_path / "x.csv"
    file.write_text("t,s,q_1\n0,0,0\n1,1,1\n")
    code, _, err = run(["check", str(file), "--joints", "a"], capsys)
    assert code == 2 and "give --robot" in err


def test_a_job_file_carries_the_robot_keys_and_writes_them_back(tmp_path):
    job_file = tmp_path / "job.yaml"
    job_file.write_text(f"""
robot:
  model: {URDF}
  joints: [{ARM}]
  locked: {{panda_finger_joint1: 0.02}}
  joint_limits: {LIMITS}
  payload: {{mass_kg: 1.0, com_m: [0, 0, 0.05], frame: panda_hand}}
  base_rpy: [3.14159265, 0, 0]
path:
  waypoints: [[0.0, -0.6, 0.0, -2.2, 0.0, 1.6, 0.8], [0.9, -0.2, 0.4, -1.6, 0.3, 1.9, 1.2]]
  shape: monotone
limits:
  acceleration: 80%
grid: 40
""".replace("  shape: monotone\n", ""))
    job = Job.load(job_file)
    robot = job.load_robot()
    assert robot.joint_names == tuple(ARM.split(",")) and robot.locked[0].position == pytest.approx(0.02)
    assert robot.model.gravity.linear[2] == pytest.approx(9.81)          # hanging from the ceiling
    result = job.plan()
    assert np.allclose(result.limits["acceleration"].upper, 0.8 * robot.acceleration_limit)
    again = Job.from_dict(job.to_dict())
    assert again.robot == job.robot


@pytest.mark.parametrize("key, value, words", [
    ("joints", 3, ["robot.joints", "joint names"]),
    ("locked", [1, 2], ["robot.locked", "mapping"]),
    ("payload", {"mass_kg": 1.0, "colour": "red"}, ["robot.payload.colour", "unknown key"]),
    ("payload", {"mass_kg": -1.0}, ["robot.payload.mass_kg"]),
    ("base_rpy", [0, 0], ["robot.base_rpy", "three numbers"]),
])
def test_bad_robot_keys_name_the_key(key, value, words):
    with pytest.raises(pp.InvalidInput) as error:
        Job.from_dict({"robot": {"model": URDF, key: value}, "path": {"waypoints": [[0.0] * 7, [0.1] * 7]}})
    for word in words:
        assert word in str(error.value)


def test_the_panda_job_example_plans_and_its_trajectory_passes_the_check(tmp_path, capsys, monkeypatch):
    """examples/panda/job.yaml and the check its comment gives, run as written (from a copy of the folder)."""
    import shutil
    shutil.copytree(ROOT / "examples" / "panda", tmp_path / "panda")
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["plan", "panda/job.yaml"], capsys)
    assert code == 0, err
    assert "payload 1 kg" in out and "jerk" in out and (tmp_path / "panda" / "panda.csv").is_file()
    comment = (ROOT / "examples" / "panda" / "job.yaml").read_text().split("then\n", 1)[1].split("(docs")[0]
    command = comment.replace("#", " ").replace("\\", " ").replace("examples/panda", "panda").split()
    assert command[0] == "pathpacer"
    code, out, err = run(command[1:], capsys)
    assert code == 0 and "check passed" in out, out + err
    assert "the one planned for: 'panda', 7 joints planned, 1 locked, payload 1 kg at (0, 0, 0.05) m in panda_hand" in out
