"""Job files: the same schema in YAML, JSON and Python; validation names the key, the expectation and the value."""

from __future__ import annotations

import json
import numpy as np
import pytest
import yaml

import pathpacer as pp
from pathpacer.demo import write_waypoints
from pathpacer.job import InvalidJob

WAYPOINTS = [[0.2, -0.5], [0.8, 0.3], [1.4, 0.9]]


def job_dict(**changes):
    data = {"robot": "planar2", "path": {"waypoints": WAYPOINTS}, "grid": 30}
    data.update(changes)
    return data


def invalid(data, **options) -> InvalidJob:
    with pytest.raises(InvalidJob) as caught:
        pp.Job.from_dict(data, **options)
    return caught.value


# ------------------------------------------------------------------------------------------- running

def test_a_job_plans_the_same_motion_as_the_python_call():
    result = pp.Job.from_dict(job_dict(limits={"velocity": [2.0, 3.0]}, start_speed=0.0)).run()
    robot = pp.robots.planar2()
    direct = pp.plan(pp.JointPath.from_waypoints(WAYPOINTS), pp.Limits(velocity=[2.0, 3.0]), robot=robot, grid=30)
    assert isinstance(result, pp.PlanResult)
    assert result.duration_s == pytest.approx(direct.duration_s, rel=1e-12)


def test_yaml_and_json_files_load_to_the_same_job_and_relative_files_are_taken_from_the_job_folder(
        tmp_path, monkeypatch):
    folder = tmp_path / "jobs"
    folder.mkdir()
    write_waypoints(folder / "waypoints.csv", WAYPOINTS)
    data = {"robot": "planar2", "path": {"waypoints_file": "waypoints.csv"},
            "output": {"rate_hz": 250, "trajectory": ["out.csv", "out.yaml"], "plot": "plot.png"}}
    (folder / "job.yaml").write_text(yaml.safe_dump(data))
    (folder / "job.json").write_text(json.dumps(data))
    monkeypatch.chdir(tmp_path)                       # not the job folder
    from_yaml = pp.Job.load("jobs/job.yaml")
    from_json = pp.Job.load("jobs/job.json")
    assert from_yaml.replace(source=None) == from_json.replace(source=None)
    assert from_yaml.path.waypoints_file == (folder / "waypoints.csv").resolve()
    result = from_yaml.run()
    for name in ("out.csv", "out.yaml", "plot.png"):
        assert (folder / name).is_file(), name
    samples = pp.SampledTrajectory.load(folder / "out.csv")
    assert np.diff(samples.t)[:-1] == pytest.approx(0.004) and samples.t[-1] == result.duration_s


def test_scale_of_the_robots_own_limit_in_either_form():
    robot = pp.robots.planar2()
    for form in ({"scale": 0.8}, "80%"):
        job = pp.Job.from_dict(job_dict(limits={"velocity": form, "torque": {"scale": [0.5, 1.0]}}))
        limits = job.resolve_limits(robot)
        np.testing.assert_allclose(limits.velocity, 0.8 * robot.velocity_limit)
        np.testing.assert_allclose(limits.torque, [0.5, 1.0] * robot.effort_limit)
    result = job.run()
    np.testing.assert_allclose(result.limits["velocity"].upper, 0.8 * robot.velocity_limit)
    assert max(c.ratio for c in result.report.checks if c.limit == "velocity") <= 1.001


def test_asymmetric_limits_with_max_and_min():
    job = pp.Job.from_dict(job_dict(limits={"velocity": {"max": [2.0, 3.0], "min": -1.0}}))
    result = job.run()
    bounds = result.limits["velocity"]
    np.testing.assert_array_equal(bounds.upper, [2.0, 3.0])
    np.testing.assert_array_equal(bounds.lower, [-1.0, -1.0])


def test_friction_overrides_reach_the_robot_model():
    job = pp.Job.from_dict(job_dict(robot={"model": "planar2", "viscous_friction": [0.5, 0.2],
                                           "coulomb_friction": 0.1}))
    robot = job.load_robot()
    np.testing.assert_array_equal(robot.viscous_friction, [0.5, 0.2])
    np.testing.assert_array_equal(robot.coulomb_friction, [0.1, 0.1])


def test_options_pass_further_plan_arguments_through():
    result = pp.Job.from_dict(job_dict(options={"points_per_interval": 50})).run()
    assert result.report.points_per_interval == 50


def test_overrides_win_over_the_file_and_none_removes_a_key(tmp_path):
    file = tmp_path / "job.yaml"
    file.write_text(yaml.safe_dump(job_dict(output={"rate_hz": 100})))
    job = pp.Job.load(file, overrides={"grid": 12, "output.dt_s": 0.002, "output.rate_hz": None,
                                       "robot.model": "planar2"})
    assert job.grid == 12 and job.output.dt_s == 0.002
    assert job.robot.model == "planar2"


def test_to_dict_loads_back_to_the_same_job_for_replay(tmp_path):
    job = pp.Job.from_dict(job_dict(limits={"velocity": {"scale": 0.8}, "acceleration": [10, 12],
                                            "torque": {"max": 30, "min": -20}},
                                    robot={"model": "planar2", "viscous_friction": 0.3}, end_speed=0.0,
                                    output={"dt_s": 0.002, "trajectory": str(tmp_path / "a.yaml"),
                                            "frame_id": "world"}), base_dir=tmp_path)
    assert pp.Job.from_dict(job.to_dict()) == job
    assert pp.Job.load(job.save(tmp_path / "replay.yaml")).replace(source=None) == job


def test_numbers_written_the_yaml_1_1_way_are_read_as_numbers(tmp_path):
    (tmp_path / "job.yaml").write_text("robot: planar2\npath: {waypoints: [[0, 0], [1, 1]]}\ntolerance: 1e-3\n")
    assert pp.Job.load(tmp_path / "job.yaml").tolerance == 1e-3      # PyYAML reads 1e-3 as a string


# ------------------------------------------------------------------------------------------- validation

def test_a_bad_per_joint_limit_names_its_index_the_expectation_and_the_value():
    err = invalid(job_dict(limits={"velocity": [2.0, 3.0, 1.0, -1.0]}))
    assert err.key == "limits.velocity[3]" and err.value == -1.0
    assert "limits.velocity[3]: expected a positive number [rad/s]" in str(err) and "got -1.0" in str(err)


def test_a_per_joint_list_of_the_wrong_length_names_the_key_and_the_joint_count():
    job = pp.Job.from_dict(job_dict(limits={"torque": [10, 20, 30]}))
    with pytest.raises(InvalidJob, match=r"limits.torque: 3 values given, but the robot 'planar2' has 2 joints"):
        job.run()


@pytest.mark.parametrize("data, key, words", [
    (job_dict(limit={"velocity": 2}), "limit", ["unknown key", "did you mean 'limits'"]),
    (job_dict(limits={"speed": 2}), "limits.speed", ["unknown key", "velocity, acceleration, jerk, torque"]),
    (job_dict(path={"waypoints": WAYPOINTS, "paper": "A"}), "path", ["exactly one of"]),
    (job_dict(path={}), "path", ["exactly one of"]),
    ({"robot": "planar2"}, "path", ["a path"]),
    (job_dict(path={"waypoints": [[0, 0], [1, "x"]]}), "path.waypoints[1][1]", ["joint angle [rad]", "'x'"]),
    (job_dict(path={"waypoints": [[0, 0], [1, 1, 1]]}), "path.waypoints[1]", ["2 joint angles"]),
    (job_dict(path={"waypoints": WAYPOINTS, "s": [0, 0.5, 0.4]}), "path.s[2]", ["> path.s[1] = 0.5"]),
    (job_dict(method="fastest"), "method", ["'linear'", "'socp'", "'fastest'"]),
    (job_dict(grid=10.5), "grid", ["integer from 2 to 20000", "10.5"]),
    (job_dict(grid=1), "grid", ["integer from 2"]),
    (job_dict(grid=1.0e308), "grid", ["integer from 2 to 20000", "1e+308"]),
    (job_dict(grid=10**400), "grid", ["integer from 2 to 20000"]),
    (job_dict(grid=[0.0] * 200_000), "grid", ["list of grid points"]),
    (job_dict(output={"dt_s": 1e-12}), "output.dt_s", ["≥ 1e-06 [s]"]),
    (job_dict(output={"rate_hz": 1e15}), "output.rate_hz", ["≤ 1e+06 [Hz]"]),
    (job_dict(tolerance=1.5), "tolerance", ["[0, 1)"]),
    (job_dict(start_speed=-1), "start_speed", ["≥ 0 [1/s]"]),
    (job_dict(row_rule="edges"), "row_rule", ["'safe'", "'midpoint'"]),
    (job_dict(limits={"velocity": {"scale": 0}}), "limits.velocity.scale", ["positive factor"]),
    (job_dict(limits={"velocity": {"scale": 0.8, "max": 2}}), "limits.velocity", ["not both"]),
    (job_dict(limits={"torque": {"min": -2}}), "limits.torque.max", ["positive number [N·m]"]),
    (job_dict(limits={"torque": {"max": 2, "min": 1}}), "limits.torque.min", ["negative number [N·m]"]),
    (job_dict(robot={"model": "planar2", "viscous_friction": [-1, 0]}), "robot.viscous_friction[0]",
     ["≥ 0 [N·m·s/rad]"]),
    (job_dict(options={"bogus": 1}), "options.bogus", ["unknown key", "on_violation"]),
    (job_dict(options={"grid": 3}), "options.grid", ["key of its own"]),
    (job_dict(output={"dt_s": 0.001, "rate_hz": 1000}), "output", ["either dt_s or rate_hz"]),
    (job_dict(output={"rate_hz": 0}), "output.rate_hz", ["> 0 and ≤ 1e+06 [Hz]"]),
    (job_dict(output={"trajectory": "t.txt"}), "output.trajectory", [".csv, .json, .npz, .yaml"]),
    (job_dict(output={"trajectory": ["a.csv", "b.doc"]}), "output.trajectory[1]", [".csv"]),
    (job_dict(output={"plot": "p.jpg"}), "output.plot", [".png, .pdf, .svg"]),
    (["robot", "planar2"], "", ["a mapping of keys"]),
])
def test_validation_errors_name_the_key_the_expectation_and_the_value(data, key, words):
    err = invalid(data)
    assert err.key == key
    assert isinstance(err, pp.InvalidInput)
    for word in words:
        assert word in str(err), word


def test_errors_from_a_file_name_the_file(tmp_path):
    file = tmp_path / "job.yaml"
    file.write_text(yaml.safe_dump(job_dict(grid="many")))
    with pytest.raises(InvalidJob, match=r"job.yaml: grid: expected"):
        pp.Job.load(file)


def test_a_yaml_syntax_error_names_the_line(tmp_path):
    file = tmp_path / "job.yaml"
    file.write_text("robot: planar2\npath:\n  waypoints: [[0, 0], [1, 1]\n")
    with pytest.raises(pp.InvalidInput, match=r"job.yaml, line \d+, column \d+: not valid YAML"):
        pp.Job.load(file)


def test_a_missing_job_file_is_invalid_input(tmp_path):
    with pytest.raises(pp.InvalidInput, match="does not exist"):
        pp.Job.load(tmp_path / "nowhere.yaml")


def test_a_scale_needs_a_robot_with_that_limit():
    job = pp.Job.from_dict(job_dict(limits={"jerk": {"scale": 0.5}}))
    with pytest.raises(InvalidJob, match=r"limits.jerk: 50% is a share of the robot's own jerk limit, but the robot 'planar2' has no "
                                          r"jerk limit of its own"):
        job.run()


def test_a_jerk_limit_reaches_plan_which_refuses_it_for_a_piecewise_linear_profile():
    job = pp.Job.from_dict(job_dict(limits={"jerk": 500.0}))
    assert float(job.resolve_limits(pp.robots.planar2()).jerk) == 500.0
    with pytest.raises(pp.InvalidInput, match="jerk"):
        job.run()


def test_a_missing_output_folder_fails_before_planning(tmp_path):
    job = pp.Job.from_dict(job_dict(output={"trajectory": "missing/t.csv"}), base_dir=tmp_path)
    with pytest.raises(InvalidJob, match="does not exist"):
        job.run()


# ------------------------------------------------------------------------------------------- path kinds


def test_a_named_path_comes_from_pathpacer_paths_and_an_unknown_name_lists_the_known_ones():
    job = pp.Job.from_dict({"robot": "racer3", "path": {"paper": "a"}, "grid": 20})
    assert job.build_path(job.load_robot()) is pp.paths.paper("A")
    with pytest.raises(InvalidJob, match=r"path.paper: no path 'Z'; the paper's paths are A, B, C, D"):
        pp.Job.from_dict(job_dict(path={"paper": "Z"})).run()
    with pytest.raises(InvalidJob, match=r"path.paper: the path 'A' has 6 joints but the robot 'planar2' has 2"):
        pp.Job.from_dict(job_dict(path={"paper": "A"})).run()


def test_every_example_in_the_job_file_docs_is_a_valid_job():
    import re
    from pathlib import Path
    text = (Path(__file__).parents[1] / "docs" / "job-file.md").read_text()
    blocks = [yaml.safe_load(b) for b in re.findall(r"```yaml\n(.*?)```", text, re.S)]
    jobs = [b for b in blocks if isinstance(b, dict) and "path" in b]
    kinds = {pp.Job.from_dict(b).path.kind for b in jobs}
    assert kinds == {"waypoints_file", "waypoints", "paper", "task_space"}


def test_the_solver_key_picks_the_backend_and_round_trips(monkeypatch):
    from pathpacer import planner
    asked = []
    plan = planner.plan
    monkeypatch.setattr(planner, "plan", lambda *args, **kwargs: asked.append(kwargs["solver"]) or plan(*args, **kwargs))
    exact = pp.Job.from_dict(job_dict(solver="highs"))
    greedy = pp.Job.from_dict(job_dict())
    assert exact.to_dict()["solver"] == "highs" and "solver" not in greedy.to_dict()
    assert pp.Job.from_dict(exact.to_dict()) == exact
    exact_plan, greedy_plan = exact.plan(), greedy.plan()
    assert asked == ["highs", None]
    # the exact LP's optimum is never slower than the greedy one (docs/methods.md: within 0.14 % at N = 100)
    assert exact_plan.duration_s <= greedy_plan.duration_s * (1 + 1e-9)
    assert exact_plan.duration_s == pytest.approx(greedy_plan.duration_s, rel=2e-3)


@pytest.mark.parametrize("changes, named", [
    ({"solver": "gurobi"}, ["solver", "'reachability'", "'highs'", "'clarabel'"]),
    ({"solver": "clarabel"}, ["solver", "method 'linear'", "'reachability' or 'highs'"]),
    ({"method": "socp", "solver": "highs"}, ["solver", "method 'socp'", "'clarabel'"]),
    ({"options": {"solver": "highs"}}, ["options.solver", "top level"]),
])
def test_a_solver_that_does_not_serve_the_method_is_refused_with_those_that_do(changes, named):
    message = str(invalid(job_dict(**changes)))
    for text in named:
        assert text in message, message


def test_an_output_that_would_overwrite_an_input_of_the_job_or_another_output_is_refused(tmp_path):
    (tmp_path / "w.csv").write_text("0,0\n1,0.5\n")
    job = tmp_path / "job.yaml"
    job.write_text("robot: planar2\npath: {waypoints_file: w.csv}\noutput: {trajectory: job.yaml}\n")
    before = job.read_text()
    with pytest.raises(InvalidJob, match="is the job file, which the job reads") as caught:
        pp.Job.load(job).run()
    assert caught.value.key == "output.trajectory" and job.read_text() == before
    with pytest.raises(InvalidJob, match=r"is its waypoints file \(.*path.waypoints_file\)"):
        pp.Job.load(job, overrides={"output.trajectory": str(tmp_path / "w.csv")}).run()
    with pytest.raises(InvalidJob, match="named twice as an output"):
        pp.Job.load(job, overrides={"output.trajectory": ["t.csv", "./t.csv"]}).run()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["job.yaml", "w.csv"]
