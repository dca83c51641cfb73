"""Frame limits from the command line and job files: the tool-speed limit on a UR5, end to end, recomputed from
the exported joint positions by forward kinematics at 1 kHz."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

import pathpacer as pp
from pathpacer.cli import main
from pathpacer.frame_kinematics import FrameKinematics
from pathpacer.inputs import InvalidJob

UR5 = str(pp.robots.example_robot_data("ur_description/urdf/ur5_robot.urdf"))
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "ur5"      # job.yaml, waypoints.csv


def every_20th(samples):
    """Every 20th sample (a ROS file of 1 kHz samples is slow to write and read)."""
    from dataclasses import replace
    from pathpacer.trajectory import FIELDS
    return replace(samples, **{f: getattr(samples, f)[::20] for f in ("t", "s", *FIELDS)
                               if getattr(samples, f) is not None})


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out, err


@pytest.fixture(scope="module")
def ur5_plan(tmp_path_factory):
    folder = tmp_path_factory.mktemp("ur5")
    shutil.copy(EXAMPLE / "waypoints.csv", folder / "W.csv")
    code = main(["plan", "--robot", UR5, "--waypoints", str(folder / "W.csv"), "--max-tool-speed", "0.25",
                 "--out", str(folder / "T.csv")])
    assert code == 0
    return folder


def test_the_tool_speed_from_forward_kinematics_of_the_exported_positions_stays_at_the_limit(ur5_plan):
    """The issue's "done when": tool0's speed, recomputed from the CSV's joint positions at 1 kHz, ≤ 0.25 m/s
    within the tolerance, and it reaches the limit."""
    samples = pp.SampledTrajectory.load(ur5_plan / "T.csv")
    assert np.median(np.diff(samples.t)) == pytest.approx(1e-3)
    robot = pp.Robot.from_urdf(UR5)
    p = FrameKinematics(robot, "tool0").positions(samples.q)
    speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / np.diff(samples.t)
    assert speed.max() <= 0.25 * (1 + 1e-3)
    assert speed.max() >= 0.25 * (1 - 1e-3)


def test_check_recomputes_the_tool_speed_and_fails_a_lower_limit_naming_the_frame(ur5_plan, capsys):
    code, out, _ = run(capsys, "check", ur5_plan / "T.csv", "--robot", UR5, "--max-tool-speed", 0.25)
    assert code == 0 and "linear speed" in out and "frame 'tool0'" in out
    code, out, _ = run(capsys, "check", ur5_plan / "T.csv", "--robot", UR5, "--max-tool-speed", 0.2,
                       "--tool-frame", "tool0")
    assert code == 1 and "EXCEEDED" in out and "frame 'tool0'" in out and "125.0" in out
    assert "check FAILED: linear speed (frame 'tool0', 125 %)" in out     # not "joint 1": a frame has no joint


def test_a_speed_limit_along_the_path_is_checked_at_each_samples_s_and_needs_a_file_that_has_it(ur5_plan):
    """pathpacer's CSV holds s: the limit 0.24 + 0.02 s m/s is met where the speed of 0.25 m/s runs at s > 0.5
    and exceeded before; a ROS JointTrajectory holds no s, and the check says so instead of judging at s = NaN."""
    from pathpacer.check import check_samples
    robot = pp.Robot.from_urdf(UR5)
    samples = pp.SampledTrajectory.load(ur5_plan / "T.csv")
    limits = pp.Limits(frames=[pp.FrameLimits("tool0", linear_speed=lambda s: 0.24 + 0.02 * s)])
    speed = next(f for f in check_samples(samples, robot, limits) if f.name == "linear speed")
    i = int(np.argmin(np.abs(samples.t - speed.t_s)))
    assert not speed.passed and speed.bound == pytest.approx(0.24 + 0.02 * samples.s[i])
    assert speed.ratio == pytest.approx(speed.value / speed.bound) and speed.value == pytest.approx(0.25, rel=1e-3)
    assert samples.s[i] < 0.5
    ros = pp.SampledTrajectory.load(every_20th(samples).save(ur5_plan / "T.yaml"))
    assert np.isnan(ros.s).all()
    with pytest.raises(pp.InvalidInput, match="linear speed of frame 'tool0' varies along the path.*no path "
                                              "parameter s.*csv"):
        check_samples(ros, robot, limits)
    with pytest.raises(pp.InvalidInput, match="plot: .*no path parameter s"):
        from pathpacer.plot import plot_samples
        plot_samples(ros, limits, ur5_plan / "varying.png", robot=robot)
    constant = pp.Limits(frames=[pp.FrameLimits("tool0", linear_speed=0.25)])
    assert next(f for f in check_samples(ros, robot, constant) if f.name == "linear speed").passed


def test_checks_printout_keeps_its_columns_for_long_frame_limit_names(ur5_plan, capsys):
    code, out, _ = run(capsys, "check", ur5_plan / "T.csv", "--robot", UR5, "--max-tool-speed", 0.25,
                       "--max-tool-acceleration", 100)
    rows = [line for line in out.splitlines() if line.startswith("  ") and " %  " in line]
    assert code == 0 and any("linear acceleration norm " in row for row in rows) and len(rows) >= 5
    assert len({row.index(" %  ") for row in rows}) == 1, rows        # the percentages stand in one column


def test_the_plot_has_a_panel_per_frame_limit(ur5_plan, capsys):
    code, _, _ = run(capsys, "plot", ur5_plan / "T.csv", "--robot", UR5, "--max-tool-speed", 0.25, "--out",
                     ur5_plan / "plot.png")
    assert code == 0 and (ur5_plan / "plot.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_tool_point_flag_limits_a_tip_off_the_frames_origin(ur5_plan, capsys):
    """--tool-point 0,0,0.15: the tip 15 cm along tool0's z at 0.25 m/s by forward kinematics of the exported
    positions, the flange faster there; check finds the tip at the limit, tool0's origin alone passes at 0.25."""
    code, _, _ = run(capsys, "plan", "--robot", UR5, "--waypoints", ur5_plan / "W.csv", "--max-tool-speed", 0.25,
                     "--tool-point", "0,0,0.15", "--out", ur5_plan / "tip.csv", "--quiet")
    samples = pp.SampledTrajectory.load(ur5_plan / "tip.csv")
    robot = pp.Robot.from_urdf(UR5)
    tip, origin = FrameKinematics(robot, "tool0", (0, 0, 0.15)), FrameKinematics(robot, "tool0")
    speeds = [np.linalg.norm(np.diff(point.positions(samples.q), axis=0), axis=1) / np.diff(samples.t)
              for point in (tip, origin)]
    assert code == 0 and 0.25 * (1 - 1e-3) <= speeds[0].max() <= 0.25 * (1 + 1e-3)
    assert speeds[1].max() > 0.25 * 1.05
    code, out, _ = run(capsys, "check", ur5_plan / "tip.csv", "--robot", UR5, "--max-tool-speed", 0.25,
                       "--tool-point", "0,0,0.15")
    assert code == 0 and "frame 'tool0' at (0, 0, 0.15) m" in out
    code, _, err = run(capsys, "plan", "--robot", UR5, "--waypoints", ur5_plan / "W.csv", "--tool-point", "0,0,1")
    assert code == 2 and "--tool-point says where the tool limits apply" in err


def test_tool_flags_are_refused_with_a_reason(ur5_plan, capsys):
    waypoints = ur5_plan / "W.csv"
    code, _, err = run(capsys, "plan", "--robot", UR5, "--waypoints", waypoints, "--tool-frame", "tool0")
    assert code == 2 and "--tool-frame says where the tool limits apply" in err
    code, _, err = run(capsys, "plan", "--robot", UR5, "--waypoints", waypoints, "--max-tool-speed", 0.2,
                       "--tool-frame", "tool")
    assert code == 2 and "--tool-frame: the robot 'ur5_robot' has no frame 'tool'" in err and "tool0" in err
    code, _, err = run(capsys, "plan", "--robot", UR5, "--waypoints", waypoints, "--max-tool-speed", "-1")
    assert code == 2 and "--max-tool-speed" in err and "positive number [m/s]" in err
    code, _, err = run(capsys, "check", ur5_plan / "T.csv", "--max-tool-speed", 0.2, "--max-velocity", 1)
    assert code == 2 and "needs the robot model" in err


def test_a_job_file_takes_frame_limits_along_the_path_and_gives_them_back():
    data = {"robot": "racer3",
            "path": {"waypoints": [[0, 0, 0, 0, 0, 0], [0.8, 0.5, -0.4, 0.6, 0.5, 1.0], [1.5, 0.2, 0.3, -0.5, 1.0, 2.0]]},
            "grid": 50,
            "limits": {"tool": {"linear_speed": {"s": [0, 1], "value": [0.2, 0.6]}},
                       "frames": [{"frame": "link_3", "linear_velocity": [None, None, 0.3], "point": [0, 0, 0.05]}]}}
    job = pp.Job.from_dict(data)
    assert pp.Job.from_dict(job.to_dict()) == job
    result = job.plan()
    samples = result.sample(1e-3)
    robot = job.load_robot()
    tool = FrameKinematics(robot, "ee_link").of_motion(samples.q, samples.qd, samples.qdd)
    ratio = np.linalg.norm(tool.velocity, axis=1) / (0.2 + 0.4 * samples.s)
    assert ratio.max() <= 1 + 1e-3 and ratio.max() > 0.999
    elbow = FrameKinematics(robot, "link_3", (0, 0, 0.05)).of_motion(samples.q, samples.qd, samples.qdd)
    assert np.abs(elbow.velocity[:, 2]).max() <= 0.3 * (1 + 1e-3)


@pytest.fixture(scope="module")
def ur5_job(tmp_path_factory):
    """examples/ur5/job.yaml (tool0 and the forearm, its speed along the path) planned to a CSV, and a ROS file of
    it (which holds no s)."""
    folder = tmp_path_factory.mktemp("ur5_job")
    for name in ("job.yaml", "waypoints.csv"):
        shutil.copy(EXAMPLE / name, folder / name)
    assert main(["plan", str(folder / "job.yaml"), "--quiet"]) == 0
    every_20th(pp.SampledTrajectory.load(folder / "ur5.csv")).save(folder / "T.yaml")
    return folder


def test_the_docs_show_the_shipped_ur5_job():
    import yaml
    text = (EXAMPLE.parents[1] / "docs" / "frame-limits.md").read_text(encoding="utf-8")
    shown = text.split("[examples/ur5/job.yaml](../examples/ur5/job.yaml)", 1)[1].split("```yaml\n", 1)[1]
    assert yaml.safe_load(shown.split("```", 1)[0]) == yaml.safe_load((EXAMPLE / "job.yaml").read_text())


def test_check_takes_the_robot_and_every_frames_limits_from_the_job_that_planned_the_file(ur5_job, capsys):
    """`pathpacer check T.csv --job job.yaml` checks the forearm's limit along the path as well as tool0's, each
    at the limit; the job's frame limit tightened fails naming that frame, a flag overrides the job's tool."""
    job = ur5_job / "job.yaml"
    code, out, _ = run(capsys, "check", ur5_job / "ur5.csv", "--job", job)
    rows = {row.split("frame ")[1].split(" at ")[0]: row for row in out.splitlines() if "linear speed" in row}
    assert code == 0 and set(rows) == {"'tool0'", "'forearm_link'"} and "limits of" in out
    assert all("100.0" in row and row.endswith("ok") for row in rows.values()), rows
    tight = ur5_job / "tight.yaml"
    tight.write_text(job.read_text().replace("value: [0.3, 0.15]", "value: [0.15, 0.15]"))
    code, out, _ = run(capsys, "check", ur5_job / "ur5.csv", "--job", tight)
    assert code == 1 and "check FAILED: linear speed (frame 'forearm_link'" in out
    code, out, _ = run(capsys, "check", ur5_job / "ur5.csv", "--job", job, "--max-tool-speed", 0.2)
    assert code == 1 and "check FAILED: linear speed (frame 'tool0', 125 %)" in out
    code, _, err = run(capsys, "check", ur5_job / "T.yaml", "--job", job)
    assert code == 2 and "forearm_link' varies along the path" in err
    code, _, err = run(capsys, "check", ur5_job / "ur5.csv", "--job", ur5_job / "waypoints.csv")
    assert code == 2 and "not a job file" in err


def test_plot_takes_the_jobs_frame_limits(ur5_job, capsys, monkeypatch):
    import pathpacer.plot
    drawn = {}
    monkeypatch.setattr(pathpacer.plot, "plot_samples", lambda samples, limits, out, **_: drawn.update(
        limits=limits, out=out))
    code, _, _ = run(capsys, "plot", ur5_job / "ur5.csv", "--job", ur5_job / "job.yaml", "--out", ur5_job / "p.png")
    assert code == 0 and [f.frame for f in drawn["limits"].frames] == ["tool0", "forearm_link"]
    assert drawn["limits"].frames[1].linear_speed(np.array([0.5])) == pytest.approx(0.225)


def test_checks_rest_padding_follows_the_jobs_end_accelerations():
    from pathpacer.cli import _rest_padded
    job = pp.Job.from_dict({"path": {"paper": "A"}, "start_acceleration": "free", "end_acceleration": 0})
    assert _rest_padded(job, False) == (False, True) and _rest_padded(job, True) == (False, False)
    assert _rest_padded(pp.Job.from_dict({"path": {"paper": "A"}}), False) == (True, True)


@pytest.mark.parametrize("limits, message", [
    ({"frames": [{"frame": "ee_link"}]}, r"limits.frames\[0\]: expected at least one frame limit"),
    ({"frames": [{"frame": "ee_link", "linear_sped": 1}]}, r"limits.frames\[0\].linear_sped: unknown key; did you "
                                                           r"mean limits.frames\[0\].'linear_speed'"),
    ({"tool": {"linear_speed": {"s": [0, 0.5], "value": [1, -1]}}}, r"limits.tool.linear_speed.value\[1\]"),
    ({"frames": [{"frame": "nowhere", "linear_speed": 1}]}, r"limits.frames\[0\].frame: the robot 'racer3' has no "
                                                            r"frame 'nowhere'"),
    ({"tool": {"linear_velocity": [1, 2]}}, r"limits.tool.linear_velocity: expected a positive number \[m/s\]: one "
                                            r"number, or three")])
def test_a_bad_frame_limit_in_a_job_names_its_key(limits, message):
    data = {"robot": "racer3", "path": {"paper": "A"}, "grid": 20, "limits": limits}
    with pytest.raises(InvalidJob, match=message):
        pp.Job.from_dict(data).resolve_limits(pp.robots.racer3())


def test_the_flags_and_job_keys_are_the_kinds_own_spelling():
    """Each registered kind's spelling makes its flag of plan, check and plot (its help with its unit; plan's naming
    the job key it sets) and its job key; a frame kind is a field of FrameLimits and a key of a job's frame entry."""
    import argparse
    from dataclasses import fields

    from pathpacer.cli import FLAG_KEYS, build_parser
    from pathpacer.inputs import SPEC_KEYS
    from pathpacer.kinds import FRAME_KINDS, JOINT_KINDS
    commands, = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    spelled = [(f"limits.{name}", kind) for name, kind in JOINT_KINDS.items()] + \
              [(f"limits.tool.{name}", kind) for name, kind in FRAME_KINDS.items() if kind.spelling.flag]
    assert len(spelled) == 7
    for command in ("plan", "check", "plot"):
        actions = {flag: action for action in commands.choices[command]._actions for flag in action.option_strings}
        for key, kind in spelled:
            action = actions[kind.spelling.flag]
            assert action.metavar == kind.spelling.metavar and f"[{kind.spelling.unit}]" in action.help
            assert action.help.endswith(f"[{key}]") == (command == "plan")
            assert FLAG_KEYS[kind.spelling.flag] == key
    limit_fields = {f.name for f in fields(pp.FrameLimits)}
    for name, kind in FRAME_KINDS.items():
        assert name in SPEC_KEYS and name in limit_fields and (f"min_{name}" in limit_fields) == kind.axes
    robot = pp.robots.racer3()
    limits = pp.Limits(velocity=1, acceleration=1, jerk=1, torque=1,
                       frames=[pp.FrameLimits("ee_link", **{name: 1 for name in FRAME_KINDS})])
    for limit in limits.bounds(6, robot=robot).values():      # an imposed limit says how it was spelled
        assert limit.cli_flag == limit.spelling.flag
        assert limit.job_key in [key for key, _ in spelled] + [f"limits.frames[].{name}" for name in FRAME_KINDS]
