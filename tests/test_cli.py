"""The pathpacer command line, called in-process through ``main([...])``."""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np
import pytest

import pathpacer
from pathpacer.check import check_samples, passed
from pathpacer.cli import main, read_waypoints
from pathpacer.demo import DEMO_WAYPOINTS, write_waypoints

PLANAR2_WAYPOINTS = np.array([[0.2, -0.5], [0.8, 0.3], [1.4, 0.9]])
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def racer3_files(tmp_path_factory):
    """Waypoints of the demo path and the trajectory `pathpacer plan` exports for them on the Racer3."""
    folder = tmp_path_factory.mktemp("racer3")
    waypoints = write_waypoints(folder / "waypoints.csv", DEMO_WAYPOINTS,
                                [f"joint_{j + 1}" for j in range(6)])
    trajectory = folder / "trajectory.csv"
    code = main(["plan", "--robot", "racer3", "--waypoints", str(waypoints), "--out", str(trajectory)])
    assert code == 0
    return waypoints, trajectory


@pytest.fixture(scope="module")
def planar2_waypoints(tmp_path_factory):
    return write_waypoints(tmp_path_factory.mktemp("planar2") / "waypoints.csv", PLANAR2_WAYPOINTS)


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out, err


# ------------------------------------------------------------------------------------------- round trips

def test_racer3_plan_exports_a_trajectory_that_check_passes(racer3_files, capsys):
    _, trajectory = racer3_files
    code, out, _ = run(capsys, "check", trajectory, "--robot", "racer3")
    assert code == 0, out
    for name in ("velocity", "acceleration", "torque", "consistency"):
        assert name in out
    assert "check passed" in out


def test_plan_prints_duration_solve_time_and_utilisation_of_each_limit(racer3_files, tmp_path, capsys):
    waypoints, _ = racer3_files
    code, out, _ = run(capsys, "plan", "--robot", "racer3", "--waypoints", waypoints, "--grid", 60,
                       "--out", tmp_path / "t.npz")
    assert code == 0
    assert "duration:" in out and "solve" in out
    for name in ("velocity", "acceleration", "torque"):
        assert any(line.strip().startswith(name) and "%" in line for line in out.splitlines()), name
    assert (tmp_path / "t.npz").is_file()


def test_planar2_with_given_limits_round_trip_passes_and_binds_the_given_limits(planar2_waypoints, tmp_path,
                                                                               capsys):
    trajectory = tmp_path / "planar2.json"
    code, out, _ = run(capsys, "plan", "--robot", "planar2", "--waypoints", planar2_waypoints,
                       "--max-velocity", "2,3", "--max-acceleration", 10, "--max-torque", "50,20",
                       "--out", trajectory)
    assert code == 0, out
    samples = pathpacer.SampledTrajectory.load(trajectory)
    assert np.max(np.abs(samples.qd[:, 0])) == pytest.approx(2.0, rel=2e-3)   # the given limits bind
    assert np.max(np.abs(samples.qd[:, 1])) <= 3.0 * 1.001
    code, out, _ = run(capsys, "check", trajectory, "--robot", "planar2", "--max-velocity", "2,3",
                       "--max-acceleration", 10, "--max-torque", "50,20")
    assert code == 0, out


def test_header_line_is_detected_and_gives_the_same_waypoints(tmp_path):
    with_header = write_waypoints(tmp_path / "a.csv", PLANAR2_WAYPOINTS, ["joint_1", "joint_2"])
    without = write_waypoints(tmp_path / "b.csv", PLANAR2_WAYPOINTS)
    q_header, names = read_waypoints(with_header)
    q_plain, no_names = read_waypoints(without)
    assert names == ["joint_1", "joint_2"] and no_names is None
    np.testing.assert_array_equal(q_header, q_plain)


def test_header_naming_the_robot_joints_in_another_order_reorders_the_columns(tmp_path, capsys):
    swapped = write_waypoints(tmp_path / "swapped.csv", PLANAR2_WAYPOINTS[:, ::-1], ["joint_2", "joint_1"])
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", swapped, "--out", tmp_path / "t.csv")
    assert code == 0 and "reordered" in err
    samples = pathpacer.SampledTrajectory.load(tmp_path / "t.csv")
    np.testing.assert_allclose(samples.q[0], PLANAR2_WAYPOINTS[0], atol=1e-12)


# ------------------------------------------------------------------------------------------- check failures

def test_check_fails_when_qdd_is_edited_above_the_acceleration_limit(racer3_files, tmp_path, capsys):
    _, trajectory = racer3_files
    samples = pathpacer.SampledTrajectory.load(trajectory)
    qdd = samples.qdd.copy()
    qdd[300, 2] = 1.2 * pathpacer.robots.RACER3_ACCELERATION_LIMIT[2]   # 120 % of joint 3's limit
    edited = tmp_path / "edited.csv"
    dataclasses.replace(samples, qdd=qdd).save(edited)
    code, out, _ = run(capsys, "check", edited, "--robot", "racer3")
    assert code == 1
    line = next(line for line in out.splitlines() if line.strip().startswith("acceleration"))
    assert "EXCEEDED" in line and "joint 3" in line and "120.00 %" in line
    assert "check FAILED" in out


def test_check_fails_the_consistency_check_when_qd_columns_are_scaled(racer3_files, tmp_path, capsys):
    _, trajectory = racer3_files
    samples = pathpacer.SampledTrajectory.load(trajectory)
    # qd 20 samples late: the same values, so within the velocity limits, but not the derivative of q
    corrupted = dataclasses.replace(samples, qd=np.roll(samples.qd, 20, axis=0))
    robot = pathpacer.robots.racer3()
    limits = robot.limits().replace(jerk=None)
    findings = {f.name: f for f in check_samples(corrupted, robot, limits, 1e-3)}
    assert not findings["consistency"].passed
    # its velocity and acceleration columns are within the limits (torque, recomputed from the wrong qd, may not be)
    assert findings["velocity"].passed and findings["acceleration"].passed
    assert passed(check_samples(samples, robot, limits, 1e-3))       # the original file is consistent
    corrupted.save(tmp_path / "corrupted.csv")
    code, out, _ = run(capsys, "check", tmp_path / "corrupted.csv", "--robot", "racer3")
    assert code == 1 and "consistency" in out.split("check FAILED")[1]


def test_check_with_a_jerk_limit_reports_the_jumps_of_qdd(racer3_files, capsys):
    _, trajectory = racer3_files
    code, out, _ = run(capsys, "check", trajectory, "--robot", "racer3", "--max-jerk", 700)
    assert code == 1
    assert "jerk" in out.split("check FAILED")[1]


# ------------------------------------------------------------------------------------------- invalid input

def test_missing_waypoint_file_is_invalid_input(tmp_path, capsys):
    missing = tmp_path / "nowhere.csv"
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", missing, "--out", tmp_path / "t.csv")
    assert code == 2
    assert err.startswith("error:") and "nowhere.csv" in err and "does not exist" in err


def test_non_numeric_max_velocity_item_names_the_flag_the_item_and_the_form(planar2_waypoints, tmp_path, capsys):
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", planar2_waypoints,
                       "--max-velocity", "2,fast", "--out", tmp_path / "t.csv")
    assert code == 2
    assert "--max-velocity, item 2: expected a positive number [rad/s], got fast" in err and "comma-separated" in err


def test_wrong_number_of_per_joint_values_names_the_count(planar2_waypoints, tmp_path, capsys):
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", planar2_waypoints,
                       "--max-torque", "50,20,10", "--out", tmp_path / "t.csv")
    assert code == 2
    assert "--max-torque" in err and "3 values" in err and "2 joints" in err


def test_unknown_robot_name_is_invalid_input(planar2_waypoints, tmp_path, capsys):
    code, _, err = run(capsys, "plan", "--robot", "ur5e", "--waypoints", planar2_waypoints,
                       "--out", tmp_path / "t.csv")
    assert code == 2
    assert "unknown robot 'ur5e'" in err and "racer3" in err


def test_non_numeric_waypoint_names_line_and_column(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("joint_1,joint_2\n0.1,0.2\n0.3,abc\n")
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", bad, "--out", tmp_path / "t.csv")
    assert code == 2 and "line 3, column 2" in err and "'abc'" in err


def test_waypoints_with_the_wrong_number_of_columns_for_the_robot_are_invalid(planar2_waypoints, tmp_path,
                                                                              capsys):
    code, _, err = run(capsys, "plan", "--robot", "racer3", "--waypoints", planar2_waypoints,
                       "--out", tmp_path / "t.csv")
    assert code == 2 and "2 joint columns" in err and "6 joints" in err


@pytest.mark.parametrize("name, content", [("garbage.npz", "not a zip"), ("broken.json", "{"),
                                           ("header_only.csv", "t,s,q_1,q_2\n"), ("other.csv", "a,b\n1,2\n")])
def test_unreadable_trajectory_file_is_invalid_input(tmp_path, capsys, name, content):
    (tmp_path / name).write_text(content)
    code, _, err = run(capsys, "check", tmp_path / name, "--robot", "planar2")
    assert code == 2 and err.startswith("error:") and name in err


def test_argparse_errors_exit_with_2(capsys):
    code, _, err = run(capsys, "plan", "--robot", "planar2")
    assert code == 2 and "--waypoints" in err


# ------------------------------------------------------------------------------------------- infeasible

def test_torque_below_gravity_is_infeasible_and_names_torque_and_a_joint(planar2_waypoints, tmp_path, capsys):
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", planar2_waypoints,
                       "--max-torque", 1, "--out", tmp_path / "t.csv")
    assert code == 3
    assert err.startswith("error:") and "torque" in err and "joint 1" in err
    assert not (tmp_path / "t.csv").exists()


# ------------------------------------------------------------------------------------------- demo and plot

def test_demo_writes_its_three_files_and_its_check_passes(tmp_path, capsys):
    folder = tmp_path / "demo"
    code, out, _ = run(capsys, "demo", "--out-dir", folder)
    assert code == 0, out
    for name in ("trajectory.csv", "trajectory.yaml", "waypoints.csv", "plot.png", "job.yaml"):
        assert (folder / name).is_file(), name
    assert (folder / "plot.png").read_bytes()[:8] == PNG_SIGNATURE
    assert "duration" in out and str(folder.resolve()) in out and "check passed" in out
    waypoints, names = read_waypoints(folder / "waypoints.csv")
    np.testing.assert_allclose(waypoints, DEMO_WAYPOINTS)
    # the job file replays the demo from anywhere, to the same trajectory
    original = pathpacer.SampledTrajectory.load(folder / "trajectory.csv")
    (folder / "trajectory.csv").unlink()
    assert pathpacer.Job.load(folder / "job.yaml").run().duration_s == pytest.approx(original.duration_s, rel=1e-12)
    np.testing.assert_array_equal(pathpacer.SampledTrajectory.load(folder / "trajectory.csv").q, original.q)


def test_demo_waypoints_stay_inside_the_racer3_joint_ranges():
    robot = pathpacer.robots.racer3()
    q = pathpacer.JointPath.from_waypoints(DEMO_WAYPOINTS)(np.linspace(0, 1, 501))
    margin = 0.1 * (robot.position_upper - robot.position_lower)
    assert np.all(q >= robot.position_lower + margin) and np.all(q <= robot.position_upper - margin)
    assert np.ptp(DEMO_WAYPOINTS[:, 0]) >= 1.0


def test_plot_command_writes_a_png(racer3_files, tmp_path, capsys):
    _, trajectory = racer3_files
    out_file = tmp_path / "traj.png"
    code, out, _ = run(capsys, "plot", trajectory, "--robot", "racer3", "--out", out_file)
    assert code == 0 and str(out_file) in out
    assert out_file.read_bytes()[:8] == PNG_SIGNATURE


def test_plan_with_plot_writes_a_png(planar2_waypoints, tmp_path, capsys):
    code, _, _ = run(capsys, "plan", "--robot", "planar2", "--waypoints", planar2_waypoints,
                     "--out", tmp_path / "t.csv", "--plot", tmp_path / "plan.png")
    assert code == 0
    assert (tmp_path / "plan.png").read_bytes()[:8] == PNG_SIGNATURE


# ------------------------------------------------------------------------------------------- job files

def write_job(folder, name="job.yaml", **output):
    """A planar2 job with inline waypoints; ``output`` keys go under output:."""
    import yaml
    data = {"robot": "planar2", "path": {"waypoints": PLANAR2_WAYPOINTS.tolist()}, "grid": 30,
            "output": {"trajectory": "t.csv", **output}}
    file = folder / name
    file.write_text(yaml.safe_dump(data))
    return file


def test_plan_runs_a_job_file_and_writes_its_outputs_next_to_it(tmp_path, capsys, monkeypatch):
    job = write_job(tmp_path, rate_hz=250, plot="plot.png")
    monkeypatch.chdir(tmp_path.parent)
    code, out, err = run(capsys, "plan", job)
    assert code == 0, err
    assert "grid 30" in out and "duration:" in out
    samples = pathpacer.SampledTrajectory.load(tmp_path / "t.csv")
    assert np.diff(samples.t)[0] == pytest.approx(0.004)
    assert (tmp_path / "plot.png").read_bytes()[:8] == PNG_SIGNATURE


def test_flags_override_the_keys_of_the_job_file(tmp_path, capsys, monkeypatch):
    job = write_job(tmp_path)
    monkeypatch.chdir(tmp_path)
    code, out, _ = run(capsys, "plan", job, "--grid", 12, "--dt", 0.01, "--out", "flag.yaml", "--frame-id", "world",
                       "--max-velocity", "50%")
    assert code == 0
    assert "grid 12" in out and not (tmp_path / "t.csv").exists()
    samples = pathpacer.SampledTrajectory.load(tmp_path / "flag.yaml")
    assert np.diff(samples.t)[0] == pytest.approx(0.01)
    half = 0.5 * pathpacer.robots.planar2().velocity_limit
    assert np.max(np.abs(samples.qd), axis=0) == pytest.approx(half, rel=2e-3)   # binds 50 % of the URDF's
    assert "frame_id: world" in (tmp_path / "flag.yaml").read_text()


def test_every_plan_flag_has_its_job_key():
    from pathpacer.cli import FLAG_KEYS, build_parser
    plan_parser = build_parser()._subparsers._group_actions[0].choices["plan"]
    flags = {option for action in plan_parser._actions for option in action.option_strings
             if option.startswith("--")}
    messages = {"--help", "--verbose", "--quiet", "--progress"}
    assert flags - messages == set(FLAG_KEYS)
    docs = (pathlib.Path(__file__).parents[1] / "docs" / "job-file.md").read_text()
    for flag, key in FLAG_KEYS.items():
        assert f"`{flag}" in docs and f"`{key}`" in docs, flag


def test_max_jerk_is_passed_to_plan_and_refused_by_a_piecewise_linear_method_with_exit_2(tmp_path, capsys):
    code, _, err = run(capsys, "plan", write_job(tmp_path), "--max-jerk", 500)
    assert code == 2 and "jerk" in err and err.startswith("error:")


def test_quiet_prints_nothing_and_verbose_prints_the_solver_details(tmp_path, capsys):
    job = write_job(tmp_path)
    code, out, err = run(capsys, "plan", job, "--quiet")
    assert code == 0 and out == "" and err == ""
    assert (tmp_path / "t.csv").is_file()
    code, out, _ = run(capsys, "plan", job, "--verbose")
    assert code == 0 and "solver details" in out and "solver iterations" in out and "dense check:" in out


def test_a_single_fast_plan_shows_no_progress_bar_but_many_jobs_can(tmp_path, capsys):
    one = write_job(tmp_path, "one.yaml", trajectory="one.csv")
    two = write_job(tmp_path, "two.yaml", trajectory="two.csv")
    code, _, err = run(capsys, "plan", one)
    assert code == 0 and "[" not in err
    code, out, err = run(capsys, "plan", one, two, "--progress")
    assert code == 0 and "2 of 2 jobs planned" in out
    assert "2/2 (100 %)" in err
    assert (tmp_path / "one.csv").is_file() and (tmp_path / "two.csv").is_file()


def test_many_jobs_go_on_after_an_infeasible_one_and_exit_with_its_code(tmp_path, capsys):
    import yaml
    good = write_job(tmp_path, "good.yaml", trajectory="good.csv")
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"robot": "planar2", "path": {"waypoints": PLANAR2_WAYPOINTS.tolist()},
                                   "limits": {"torque": 1.0}}))
    code, out, err = run(capsys, "plan", bad, good)
    assert code == 3
    assert "torque" in err and "joint 1" in err and "failed: " in out
    assert (tmp_path / "good.csv").is_file()


def test_one_out_flag_for_many_jobs_is_refused(tmp_path, capsys):
    code, _, err = run(capsys, "plan", write_job(tmp_path, "a.yaml"), write_job(tmp_path, "b.yaml"),
                       "--out", tmp_path / "x.csv")
    assert code == 2 and "--out" in err and "same file" in err


def test_a_job_file_error_names_the_file_and_the_key(tmp_path, capsys):
    job = tmp_path / "job.yaml"
    job.write_text("robot: planar2\npath: {waypoints: [[0, 0], [1, 1]]}\nlimits: {velocity: [1, -2]}\n")
    code, _, err = run(capsys, "plan", job)
    assert code == 2 and "job.yaml: limits.velocity[1]: expected a positive number [rad/s]" in err


def test_plot_command_draws_a_jerk_panel_when_given_a_jerk_limit(racer3_files, tmp_path, capsys):
    _, trajectory = racer3_files
    plain, jerk = tmp_path / "plain.png", tmp_path / "jerk.png"
    assert run(capsys, "plot", trajectory, "--robot", "racer3", "--out", plain)[0] == 0
    assert run(capsys, "plot", trajectory, "--robot", "racer3", "--max-jerk", 700, "--out", jerk)[0] == 0
    assert png_height(jerk) - png_height(plain) == 330       # one more panel of 3 in at 110 dpi


def png_height(file) -> int:
    return int.from_bytes(pathlib.Path(file).read_bytes()[20:24], "big")


# ------------------------------------------------------------------------------------------- progress bar

def test_progress_bar_waits_for_its_delay_and_counts_the_steps():
    import io

    from pathpacer.progress import Progress, progress_iter
    quiet = io.StringIO()
    with Progress(3, "jobs", stream=quiet, enabled=True, delay_s=60.0) as bar:
        for _ in range(3):
            bar.advance()
    assert quiet.getvalue() == ""                              # a short run draws nothing
    log = io.StringIO()
    assert list(progress_iter("abc", "jobs", stream=log, enabled=True, delay_s=0.0)) == ["a", "b", "c"]
    lines = log.getvalue().splitlines()                        # not a terminal: one line per step
    assert [line.split("] ")[1].split(" (")[0] for line in lines] == ["1/3", "2/3", "3/3"]
    assert lines[-1].startswith("jobs [" + "#" * 28 + "]") and lines[-1].endswith(" c")
    assert Progress(3, stream=io.StringIO()).enabled is False  # auto: only on a terminal


def test_an_internal_error_exits_4_with_a_message_and_no_traceback(monkeypatch, tmp_path, capsys):
    import pathpacer.planner as planner_module

    def broken(*args, **kwargs):
        raise RuntimeError("simulated bug")

    monkeypatch.setattr(planner_module, "plan", broken)
    waypoints = write_waypoints(tmp_path / "w.csv", [[0.0, 0.0], [0.5, 0.2]])
    code = main(["plan", "--robot", "planar2", "--waypoints", str(waypoints), "--out", str(tmp_path / "t.csv")])
    err = capsys.readouterr().err
    assert code == 4
    assert err.startswith("error: internal error (RuntimeError: simulated bug)") and "Traceback" not in err


def test_the_solver_flag_sets_the_job_key_and_a_wrong_one_exits_2_naming_the_flag(tmp_path, capsys, monkeypatch):
    from pathpacer import planner
    asked = []
    plan = planner.plan
    monkeypatch.setattr(planner, "plan", lambda *args, **kwargs: asked.append(kwargs["solver"]) or plan(*args, **kwargs))
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "plan", write_job(tmp_path), "--solver", "highs")
    assert code == 0, err
    assert asked == ["highs"]
    code, _, err = run(capsys, "plan", write_job(tmp_path), "--method", "socp", "--solver", "highs")
    assert code == 2 and "--solver" in err and "'clarabel'" in err, err
