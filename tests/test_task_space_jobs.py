"""Tool paths in job files (path.task_space): lines through points with blended corners, followed by a frame of
the robot through its inverse kinematics; with a tool-speed limit the tool runs its lines at that speed.
Checked against the geometry itself: forward kinematics of the exported joint positions."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

import pathpacer as pp
from pathpacer.cli import main
from pathpacer.frame_kinematics import FrameKinematics
from pathpacer.ik import frame_pose
from pathpacer.inputs import InvalidJob
from pathpacer.taskspace import ToolOrientation, ToolPath

SEAM = Path(__file__).resolve().parents[1] / "examples" / "ur5" / "seam.yaml"


@pytest.fixture(scope="module")
def seam(tmp_path_factory):
    """examples/ur5/seam.yaml planned from the command line: its job, samples and robot."""
    folder = tmp_path_factory.mktemp("seam")
    shutil.copy(SEAM, folder / "seam.yaml")
    assert main(["plan", str(folder / "seam.yaml"), "--quiet"]) == 0
    job = pp.Job.load(folder / "seam.yaml")
    return job, pp.SampledTrajectory.load(folder / "seam.csv"), job.load_robot(), folder


def test_the_exported_joint_positions_put_the_tool_on_its_lines_and_blends_at_the_seeds_orientation(seam):
    job, samples, robot, _ = seam
    spec = job.path.task_space
    _, rotation = frame_pose(robot, spec.seed, "tool0")
    geometry = ToolPath.polyline(np.array(spec.points), spec.blend_m, ToolOrientation(start=rotation[0]))
    positions, rotations = frame_pose(robot, samples.q, "tool0")
    assert np.abs(positions - geometry(samples.s)).max() < 1e-6                       # [m]
    assert np.abs(rotations - rotation[0]).max() < 1e-6
    assert np.allclose(positions[[0, -1]], np.array(spec.points)[[0, -1]], atol=1e-9)


def test_the_tool_runs_its_lines_at_the_speed_limit_and_never_above_it(seam, capsys):
    _, samples, robot, folder = seam
    p = FrameKinematics(robot, "tool0").positions(samples.q)
    speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / np.diff(samples.t)
    assert speed.max() <= 0.25 * (1 + 1e-3)
    assert np.mean(speed >= 0.25 * (1 - 1e-3)) > 0.7     # 74 %: slower only to start, stop and turn at 2 m/s²
    assert main(["check", str(folder / "seam.csv"), "--job", str(folder / "seam.yaml")]) == 0
    assert "linear acceleration norm" in capsys.readouterr().out


def test_a_point_off_the_frame_follows_the_path_and_the_tool_limits_are_of_it():
    """path.task_space.point 10 cm along tool0's z (below it, the tool pointing down): the tip, not tool0, runs the
    lines (FK of the tip within 1e-6 m of them), and limits.tool without a frame limits the tip at 0.25 m/s."""
    import yaml
    data = yaml.safe_load(SEAM.read_text())
    data.pop("output")
    data["path"]["task_space"]["point"] = [0.0, 0.0, 0.1]
    data["path"]["task_space"]["points"] = [[x, y, z - 0.1] for x, y, z in data["path"]["task_space"]["points"]]
    job = pp.Job.from_dict(data)
    result = job.plan()
    robot = job.load_robot()
    (tool,) = job.resolve_limits(robot).frames
    assert (tool.frame, tool.point) == ("tool0", (0.0, 0.0, 0.1))
    samples = result.sample(1e-3)
    spec = job.path.task_space
    tip = FrameKinematics(robot, "tool0", spec.point).positions(samples.q)
    geometry = ToolPath.polyline(np.array(spec.points), spec.blend_m)
    assert np.abs(tip - geometry(samples.s)).max() < 1e-6
    speed = np.linalg.norm(np.diff(tip, axis=0), axis=1) / np.diff(samples.t)
    assert 0.25 * (1 - 1e-3) <= speed.max() <= 0.25 * (1 + 1e-3)
    assert pp.Job.from_dict(job.to_dict()).path == job.path


def test_a_tool_path_stops_at_its_points_a_collinear_one_exactly_a_corner_at_its_blends_middle():
    """stops: [{waypoint: 2, dwell_s: 0.5}, {waypoint: 3}] on the seam with a point halfway along its first line:
    the tool rests 0.5 s exactly there (FK of the samples), and comes to rest where the blend of the corner
    passes closest to it."""
    import yaml
    data = yaml.safe_load(SEAM.read_text())
    data.pop("output")
    points = data["path"]["task_space"]["points"]
    middle = [(a + b) / 2 for a, b in zip(points[0], points[1])]
    data["path"]["task_space"]["points"] = [points[0], middle, *points[1:]]
    data["stops"] = [{"waypoint": 2, "dwell_s": 0.5}, {"waypoint": 3}]
    job = pp.Job.from_dict(data)
    result = job.plan()
    robot = job.load_robot()
    samples = result.sample(1e-3)
    tip = FrameKinematics(robot, "tool0").positions(samples.q)
    resting = np.linalg.norm(samples.qd, axis=1) < 1e-12
    at_middle = np.linalg.norm(tip - middle, axis=1) < 1e-9
    assert np.count_nonzero(resting & at_middle) >= 500 and not np.any(at_middle & ~resting)
    s = job.build_path(robot).waypoint_s
    dense = np.linspace(s[1], s[3], 20001)
    closest = dense[np.argmin(np.linalg.norm(ToolPath.polyline(np.array(job.path.task_space.points), 0.03)(dense)
                                             - points[1], axis=1))]
    assert s[2] == pytest.approx(closest, abs=1e-4)
    assert np.interp(s[2], result.grid, result.z) == pytest.approx(0.0, abs=1e-12)


def test_a_tool_path_holds_the_orientation_it_is_given():
    """rpy: the seed's orientation of tool0 tilted 0.35 rad about the base's x: every sample's tool0 orientation
    is that rotation (FK of the samples), not the seed's; the job gives it back."""
    import pinocchio
    import yaml
    data = yaml.safe_load(SEAM.read_text())
    data.pop("output")
    robot = pp.Job.from_dict(data).load_robot()
    seed_rotation = frame_pose(robot, data["path"]["task_space"]["seed"], "tool0")[1][0]
    rpy = pinocchio.rpy.matrixToRpy(seed_rotation) + np.array([0.35, 0.0, 0.0])
    data["path"]["task_space"]["rpy"] = rpy.tolist()
    job = pp.Job.from_dict(data)
    rotations = frame_pose(robot, job.plan().sample(1e-3).q, "tool0")[1]
    assert np.abs(rotations - pinocchio.rpy.rpyToMatrix(*rpy)).max() < 1e-6
    assert np.abs(rotations - seed_rotation).max() > 0.3
    assert pp.Job.from_dict(job.to_dict()).path == job.path


def test_a_tool_path_job_gives_itself_back():
    job = pp.Job.load(SEAM)
    again = pp.Job.from_dict(job.to_dict())
    assert again.path == job.path and again.to_dict() == job.to_dict() and again.path.task_space.blend_m == 0.03
    assert "tool path through 4 points" in job.path.describe()


@pytest.mark.parametrize("change, key, message", [
    (lambda d: d.pop("robot"), "path.task_space", "needs a robot model"),
    (lambda d: d["path"]["task_space"].update(seed=[0.0, 1.0]), "path.task_space.seed", "2 joint angles, but the "
                                                                                      "robot 'ur5_robot' has 6"),
    (lambda d: d["path"]["task_space"].update(frame="tool"), "path.task_space.frame", "no frame 'tool'.*tool0"),
    (lambda d: d["path"]["task_space"].pop("blend_m"), "path.task_space.blend_m", r"turns at points\[1\] and needs "
                                                                                  r"a blend"),
    (lambda d: d["path"]["task_space"].update(blend_m=[0.03]), "path.task_space.blend_m", "one per interior point "
                                                                                          r"\(2 here\)"),
    (lambda d: d["path"]["task_space"].update(points=[[0.474, 0.109, 0.432], [1.5, 0.109, 0.432]]),
     "path.task_space", "leaves the reachable workspace at s = "),
    (lambda d: d["path"]["task_space"].update(points=[[0.474, 0.109, 0.432], [0.474, 0.109]]),
     r"path.task_space.points[1]", "three numbers"),
    (lambda d: d["path"]["task_space"].update(blend=0.1), "path.task_space.blend", "did you mean "
                                                                                   "path.task_space.'blend_m'"),
    (lambda d: d["path"].update(shape="monotone"), "path.shape", "no shape with a tool path"),
])
def test_a_bad_tool_path_names_its_key(change, key, message):
    import yaml
    data = yaml.safe_load(SEAM.read_text())
    data.pop("output")
    change(data)
    with pytest.raises(InvalidJob, match=message) as caught:
        pp.Job.from_dict(data).plan()
    assert caught.value.key == key and str(caught.value).startswith(key)


def test_the_docs_show_the_shipped_seam():
    import yaml
    text = (SEAM.parents[2] / "docs" / "job-file.md").read_text(encoding="utf-8")
    shown = text.split("[examples/ur5/seam.yaml](../examples/ur5/seam.yaml)", 1)[1].split("```yaml\n", 1)[1]
    assert yaml.safe_load(shown.split("```", 1)[0]) == yaml.safe_load(SEAM.read_text())
