"""The entry layer (pathpacer.inputs) that the CLI and job files share, and the input handling it owns:
limits and their shares, robots, waypoint and trajectory files, and what happens to extreme or malformed input."""

from __future__ import annotations

import ast
import json
import re
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import yaml

import pathpacer as pp
from pathpacer.cli import main
from pathpacer.inputs import LimitSpec, Naming, Validator, parse_limit, read_waypoints, resolve_limits

PACKAGE = pathlib.Path(pp.__file__).parent
WAYPOINTS = [[0.2, -0.5], [0.8, 0.3], [1.4, 0.9]]


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err and "internal error" not in err
    return code, out, err


def write_csv(folder, text, name="w.csv", encoding="utf-8"):
    file = folder / name
    file.write_bytes(text.encode(encoding))
    return file


# ------------------------------------------------------------------------------------------- structure

def _imports() -> dict[str, set[str]]:
    """Module -> the pathpacer modules it imports (at any depth of the file: function-level imports too), the
    package's own __init__ left out."""
    modules = {".".join(f.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__"): f
               for f in PACKAGE.rglob("*.py")}
    graph = {}
    for name, file in modules.items():
        package = name if file.name == "__init__.py" else name.rsplit(".", 1)[0]
        graph[name] = set()
        for node in ast.walk(ast.parse(file.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level:
                parts = package.split(".")
                target = ".".join(parts[:len(parts) - node.level + 1] + ([node.module] if node.module else []))
                submodules = [f"{target}.{a.name}" for a in node.names if f"{target}.{a.name}" in modules]
                graph[name] |= set(submodules) if len(submodules) == len(node.names) else {target, *submodules}
        # the package itself (``from . import __version__``) is no module's dependency
        graph[name] = {m for m in graph[name] if m in modules and m not in (name, "pathpacer")}
    return graph


def test_the_entry_layer_is_in_no_import_cycle_and_sits_on_top():
    graph = _imports()
    entry = {"pathpacer.cli", "pathpacer.job", "pathpacer.inputs", "pathpacer.demo", "pathpacer.export",
             "pathpacer.trajectory", "pathpacer.check", "pathpacer.plot", "pathpacer.progress"}

    def reaches(start, goal, seen):
        for target in graph[start]:
            if target == goal or (target not in seen and reaches(target, goal, seen | {target})):
                return True
        return False

    for module in sorted(entry):
        assert not reaches(module, module, {module}), f"{module} is in an import cycle"
    # the layers: the core (paths, robots, limits, planning, trajectories, files) never imports the entry layer
    # (inputs), which never imports what runs jobs (job, demo, batch), which never imports the command line
    runners = {"pathpacer.job", "pathpacer.demo", "pathpacer.batch", "pathpacer.batch_store", "pathpacer.sweep",
               "pathpacer.cluster", "pathpacer.batch_cli", "pathpacer.cli", "pathpacer"}
    for module, targets in graph.items():
        assert "pathpacer.cli" not in targets, f"{module} imports the CLI"
        if module not in runners:
            assert not targets & (runners - {"pathpacer"}), f"{module} imports {targets & runners}"
            if module != "pathpacer.inputs":
                assert "pathpacer.inputs" not in targets, f"{module} (core) imports the entry layer"
    assert "pathpacer.trajectory" not in graph["pathpacer.export"]


# ------------------------------------------------------------------------------------------- limits

def test_a_share_means_the_same_for_every_limit_the_robot_has_from_a_flag_and_from_a_job_key():
    robot = pp.robots.racer3()
    own = robot.limits()
    validator = Validator()
    for quantity in own.imposed():
        for form in ("80%", {"scale": 0.8}, "80%,80%,80%,80%,80%,80%", {"scale": [0.8] * 6}):
            limits = resolve_limits({quantity: parse_limit(form, quantity, validator)}, robot, 6)
            np.testing.assert_allclose(getattr(limits, quantity), 0.8 * getattr(own, quantity))
            lower = getattr(own, f"min_{quantity}")
            if lower is not None:
                np.testing.assert_allclose(getattr(limits, f"min_{quantity}"), 0.8 * lower)
    # the job file and the CLI flag reach the planner with the same limits
    job = pp.Job.from_dict({"robot": "racer3", "path": {"paper": "A"}, "limits": {"torque": "70%,80%,90%,1e2%,90%,80%"}})
    np.testing.assert_allclose(job.resolve_limits(robot).torque, [0.7, 0.8, 0.9, 1.0, 0.9, 0.8] * robot.effort_limit)


@pytest.mark.parametrize("text, expected", [
    ("3", LimitSpec(upper=3.0)), ("3,3.5", LimitSpec(upper=(3.0, 3.5))), (" 80% ", LimitSpec(scale=0.8)),
    ("80%,90%", LimitSpec(scale=(0.8, 0.9))), ([2, "3"], LimitSpec(upper=(2.0, 3.0))),
    ({"max": 2, "min": -1}, LimitSpec(upper=2.0, lower=-1.0))])
def test_the_forms_of_a_limit(text, expected):
    assert parse_limit(text, "velocity", Validator()) == expected


@pytest.mark.parametrize("text, words", [
    ("80%,3", ["percentages for all joints", "not both"]), ("0%", ["a percentage > 0"]),
    ("-1", ["a positive number [rad/s]"]), ("1e999", ["a positive number"]), ("2,,3", ["item 2"])])
def test_a_bad_limit_names_the_flag_and_the_forms(text, words):
    naming = Naming(flags={"limits.velocity": "--max-velocity"})
    with pytest.raises(pp.InvalidInput) as caught:
        parse_limit(text, "velocity", Validator(naming))
    assert str(caught.value).startswith("--max-velocity")
    for word in words:
        assert word in str(caught.value)


# ------------------------------------------------------------------------------------------- robots

def test_a_malformed_urdf_gives_the_parsers_reason_in_pathpacers_message(tmp_path, capfd):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text('<robot name="arm"><link name="a"/><link name="b"/><joint name="elbow" type="revolute">'
                    '<parent link="a"/><child link="b"/></joint></robot>')
    (tmp_path / "t.csv").write_text("t,q_1\n0,0\n1,1\n")
    code = main(["check", str(tmp_path / "t.csv"), "--robot", str(urdf)])
    out, err = capfd.readouterr()
    assert code == 2
    assert err.startswith("error: --robot: ") and "arm.urdf is not a URDF file pathpacer can read" in err
    assert "Joint [elbow] is of type REVOLUTE but it does not specify limits" in err
    assert err.count("\n") == 1, "one message, and nothing from the C++ parser above it"


def test_a_robot_key_in_a_job_file_is_named_by_its_key(tmp_path):
    job = pp.Job.from_dict({"robot": "ur5", "path": {"waypoints": WAYPOINTS}}, source=tmp_path / "job.yaml")
    with pytest.raises(pp.InvalidInput, match=r"job.yaml: robot.model: unknown robot 'ur5'"):
        job.run()


# ------------------------------------------------------------------------------------------- waypoint files

def test_a_header_written_with_a_byte_order_mark_keeps_its_names_and_every_waypoint(tmp_path, capsys):
    robot = pp.robots.planar2()
    swapped = "joint_2,joint_1\n" + "\n".join(f"{b},{a}" for a, b in WAYPOINTS) + "\n"
    file = write_csv(tmp_path, swapped, encoding="utf-8-sig")          # what spreadsheet programs write
    waypoints, names = read_waypoints(file)
    assert names == ["joint_2", "joint_1"] and waypoints.shape == (3, 2)
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", file, "--out", tmp_path / "t.csv")
    assert code == 0 and "reordered" in err
    np.testing.assert_allclose(pp.SampledTrajectory.load(tmp_path / "t.csv").q[0], WAYPOINTS[0], atol=1e-12)
    plain = write_csv(tmp_path, "\n".join(f"{a},{b}" for a, b in WAYPOINTS), "plain.csv", encoding="utf-8-sig")
    assert read_waypoints(plain)[0].shape == (3, 2) and read_waypoints(plain)[1] is None
    assert robot.n_joints == 2


def test_a_first_line_mixing_numbers_and_text_is_a_bad_row_not_a_header(tmp_path, capsys):
    file = write_csv(tmp_path, "0,abc\n0.5,0.2\n1,1\n")
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", file, "--out", tmp_path / "t.csv")
    assert code == 2 and "line 1, column 2: 'abc' is not a finite number" in err
    assert "a header line holds joint names only" in err
    assert not (tmp_path / "t.csv").exists()


@pytest.mark.parametrize("cell", ["nan", "inf", "-inf"])
def test_a_waypoint_that_is_not_finite_names_its_line_and_column(tmp_path, capsys, cell):
    file = write_csv(tmp_path, f"0,0\n0.5,{cell}\n1,1\n")
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", file)
    assert code == 2 and "line 2, column 2" in err


def test_a_waypoint_a_million_radians_away_is_planned_or_refused_by_name_never_an_internal_error(tmp_path, capsys):
    file = write_csv(tmp_path, "0,0\n1e6,1\n0.5,1.5\n")
    code, _, err = run(capsys, "plan", "--waypoints", file, "--max-velocity", 2, "--max-acceleration", 10,
                       "--out", tmp_path / "t.csv")
    # 1e6 rad at 2 rad/s take ~10⁶ s: 10⁹ samples at the default 1 ms, more than a file may hold
    assert code == 2 and err.startswith("error: --dt: a step of 0.001 s gives 1.03e+09 samples")
    code, _, _ = run(capsys, "plan", "--waypoints", file, "--max-velocity", 2, "--max-acceleration", 10,
                     "--dt", 1000, "--out", tmp_path / "t.csv")
    assert code == 0 and pp.SampledTrajectory.load(tmp_path / "t.csv").q[:, 0].max() == pytest.approx(1e6, rel=1e-3)


# ------------------------------------------------------------------------------------------- extreme values

@pytest.mark.parametrize("flag, value, words", [
    ("--grid", "1e9", ["--grid: expected a number of intervals (an integer from 2 to 20000)", "got 1e9"]),
    ("--grid", "1000000000", ["--grid: expected a number of intervals (an integer from 2 to 20000)"]),
    ("--grid", "0", ["--grid: expected"]), ("--grid", "many", ["--grid: expected"]),
    ("--dt", "1e-12", ["--dt: expected a sampling step ≥ 1e-06 [s]", "got 1e-12"]),
    ("--rate-hz", "1e15", ["--rate-hz: expected a sampling rate > 0 and ≤ 1e+06 [Hz]"]),
    ("--tolerance", "1.5", ["--tolerance: expected a fraction in [0, 1)"]),
    ("--start-speed", "-1", ["--start-speed: expected a path speed"])])
def test_extreme_flag_values_are_invalid_input_naming_the_flag(tmp_path, capsys, flag, value, words):
    file = write_csv(tmp_path, "0,0\n1,1\n")
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", file, flag, value)
    assert code == 2
    for word in words:
        assert word in err


@pytest.mark.parametrize("text, words", [
    ("grid: 1.0e+308", ["job.yaml: grid: expected a number of intervals", "1e+308"]),
    ("grid: " + "[" * 5000 + "]" * 5000, ["job.yaml: lists or mappings nested too deeply"]),
    ("output: {dt_s: 1.0e-300}", ["job.yaml: output.dt_s: expected a sampling step"]),
    ("limits: {velocity: 1.0e+309}", ["job.yaml: limits.velocity: expected a positive number [rad/s]"])])
def test_extreme_job_values_are_invalid_input_naming_the_file_and_the_key(tmp_path, capsys, text, words):
    job = tmp_path / "job.yaml"
    job.write_text(f"robot: planar2\npath: {{waypoints: {WAYPOINTS}}}\n{text}\n")
    code, _, err = run(capsys, "plan", job)
    assert code == 2
    for word in words:
        assert word in err


def test_deeply_nested_json_is_invalid_input(tmp_path, capsys):
    job = tmp_path / "job.json"
    job.write_text(json.dumps({"robot": "planar2", "path": {"waypoints": WAYPOINTS}})[:-1] + ', "grid": '
                   + "[" * 5000 + "]" * 5000 + "}")
    code, _, err = run(capsys, "plan", job)
    assert code == 2 and "nested too deeply" in err


def test_a_step_longer_than_the_motion_gives_its_start_and_its_end():
    result = pp.plan(pp.JointPath.from_waypoints(WAYPOINTS), robot=pp.robots.planar2(), grid=20)
    for dt in (10 * result.duration_s, 1e9, result.duration_s):
        samples = result.sample(dt)
        assert samples.t.tolist() == [0.0, result.duration_s], dt
        np.testing.assert_allclose(samples.q[[0, -1]], np.array(WAYPOINTS)[[0, -1]], atol=1e-12)


def test_a_failing_second_output_leaves_no_first_one_behind(tmp_path, capsys, monkeypatch):
    import pathpacer.export as export

    def full_disk(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setitem(export.FORMATS, ".yaml", export.Format("ros", full_disk, export.read_joint_trajectory))
    (tmp_path / "old.csv").write_text("kept\n")
    file = write_csv(tmp_path, "0,0\n1,1\n")
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", file, "--out", tmp_path / "a.csv",
                       "--out", tmp_path / "old.csv", "--out", tmp_path / "b.yaml", "--plot", tmp_path / "p.png")
    assert code == 2 and "No space left on device" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.csv", "w.csv"]
    assert (tmp_path / "old.csv").read_text() == "kept\n"       # not half-replaced either


def test_an_output_that_is_a_folder_is_refused_before_planning(tmp_path, capsys):
    (tmp_path / "b.yaml").mkdir()
    file = write_csv(tmp_path, "0,0\n1,1\n")
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", file, "--out", tmp_path / "a.csv",
                       "--out", tmp_path / "b.yaml")
    assert code == 2 and err.startswith("error: --out:") and "is a folder" in err
    assert not (tmp_path / "a.csv").exists()


# ------------------------------------------------------------------------------------------- CLI language

def test_a_csv_given_as_a_job_gets_the_waypoints_hint(tmp_path, capsys):
    file = write_csv(tmp_path, "0,0\n1,1\n", "ok.csv")
    code, _, err = run(capsys, "plan", file)
    assert code == 2 and "a CSV file is not a job file" in err and f"--waypoints {file}" in err


@pytest.mark.parametrize("argv, words", [
    (["--max-velocity", "2"], ["--max-torque: a torque limit needs a robot model; give --robot NAME_OR_URDF"]),
    ([], ["no limits to plan with: give a robot (--robot NAME_OR_URDF)", "--max-velocity V"]),
    (["--max-velocity", "80%"], ["--max-velocity: 80% is a share of the robot's own velocity limit, but no robot "
                                 "is given (--robot NAME_OR_URDF)"])])
def test_messages_from_the_command_line_name_flags_not_python_objects(tmp_path, capsys, argv, words):
    file = write_csv(tmp_path, "0,0\n1,1\n")
    extra = ["--max-torque", "5"] if argv == ["--max-velocity", "2"] else []
    code, _, err = run(capsys, "plan", "--waypoints", file, *argv, *extra)
    assert code == 2
    for word in words:
        assert word in err
    assert "pathpacer.Limits" not in err and "Robot.from_urdf" not in err and " key" not in err


def test_a_jerk_limit_with_a_piecewise_linear_method_names_the_flag_to_change(tmp_path, capsys):
    file = write_csv(tmp_path, "0,0\n1,1\n")
    code, _, err = run(capsys, "plan", "--robot", "planar2", "--waypoints", file, "--max-jerk", 500)
    assert code == 2 and "--max-jerk: a jerk limit needs a smooth speed profile" in err and "--method bspline" in err
    job = tmp_path / "job.yaml"
    job.write_text(yaml.safe_dump({"robot": "planar2", "path": {"waypoints": WAYPOINTS}, "limits": {"jerk": 500}}))
    code, _, err = run(capsys, "plan", job)
    assert code == 2 and "job.yaml: limits.jerk: a jerk limit" in err and "method: bspline" in err


def test_a_broken_pipe_ends_quietly_with_the_plans_code_and_the_files_written(tmp_path):
    file = write_csv(tmp_path, "0,0\n1,1\n0.5,1.5\n")
    command = [sys.executable, "-m", "pathpacer.cli", "plan", "--robot", "planar2", "--waypoints", str(file),
               "--out", str(tmp_path / "t.csv"), "--verbose"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()                               # the reader is gone before the first line, as `| head -0`
    err = process.stderr.read().decode()
    assert process.wait(timeout=60) == 0, err
    assert err == "" and (tmp_path / "t.csv").is_file()


def test_limits_are_printed_as_magnitudes_against_the_upper_or_lower_limit(tmp_path, capsys):
    waypoints = write_csv(tmp_path, "0,0\n-1,-1.2\n")                    # moving down: lower limits bind
    code, out, _ = run(capsys, "plan", "--robot", "planar2", "--waypoints", waypoints, "--out", tmp_path / "t.csv")
    assert code == 0
    lines = [line for line in out.splitlines() if " against the " in line]
    assert lines and any("against the lower limit 3 rad/s" in line for line in lines), out
    assert not any(re.search(r": -\d|limit -\d", line) for line in lines), lines
    code, out, _ = run(capsys, "check", tmp_path / "t.csv", "--robot", "planar2")
    assert code == 0 and "against the lower limit" in out and not re.search(r"limit -\d", out)


def test_help_names_every_file_a_command_reads_or_writes(capsys):
    for command, words in (("check", [".yaml", ".goal.yaml", "other tool"]), ("plot", [".yaml"]),
                           ("demo", ["waypoints.csv", "job.yaml", "trajectory.csv", "trajectory.yaml", "plot.png"])):
        assert main([command, "--help"]) == 0
        text = " ".join(capsys.readouterr().out.split())
        for word in words:
            assert word in text, (command, word)
