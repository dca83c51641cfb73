"""Misuse gets pathpacer's own errors, naming the argument and the fix, not an AttributeError from deep inside."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import make_interp_spline

import pathpacer as pp

ROBOT = pp.robots.planar2()
PATH = pp.JointPath.from_waypoints([[0.0, 0.0], [0.5, 0.3], [1.0, -0.2]])


@pytest.mark.parametrize("call, words", [
    (lambda: pp.plan(PATH, ROBOT), ["limits got a Robot", "robot="]),
    (lambda: pp.plan(PATH, robot="racer3"), ["robot must be a pathpacer.Robot", "pathpacer.robots.racer3()"]),
    (lambda: pp.plan(PATH, robot="arm.urdf"), ["Robot.from_urdf('arm.urdf')"]),
    (lambda: pp.plan(PATH, {"velocity": 1.0}), ["limits must be pathpacer.Limits", "dict"]),
    (lambda: pp.plan(PATH, robot=object()), ["robot must be a pathpacer.Robot", "object"]),
    (lambda: pp.JointPath(make_interp_spline(np.linspace(0, 1, 4), np.ones((4, 2)), k=1)),
     ["degree 1", "degree ≥ 3", "from_waypoints"]),
    (lambda: pp.JointPath.from_waypoints(np.array([0.0, 0.4, 1.0])), ["2-D array", "1-D array of 3 values",
                                                                        "Q[:, None]"]),
    (lambda: pp.plan(PATH, pp.Limits(velocity=1.0), grid=100000), ["100000 intervals", "more than 20000"]),
    (lambda: pp.plan(PATH, pp.Limits(velocity=1.0), robot=ROBOT, position_limits="ignore"), ["position_limits"]),
])
def test_misuse_raises_invalid_input_naming_the_argument(call, words):
    with pytest.raises(pp.InvalidInput) as error:
        call()
    for word in words:
        assert word in str(error.value)


def test_a_cubic_spline_is_a_path():
    path = pp.JointPath(make_interp_spline(np.linspace(0, 1, 5), np.random.default_rng(0).normal(size=(5, 2)), k=3))
    assert path.n_joints == 2


def test_sampling_too_long_a_motion_is_refused_with_the_numbers():
    result = pp.plan(PATH, pp.Limits(velocity=0.05, acceleration=1.0), robot=ROBOT, grid=20)
    with pytest.raises(pp.InvalidInput) as error:
        result.sample(1e-7)
    message = str(error.value)
    assert f"{result.duration_s:.6g} s" in message and "more than 1e+07" in message and "dt_s ≥" in message


def test_a_plan_reports_its_steps_to_a_progress_callback():
    robot = pp.robots.racer3()
    steps: list[str] = []
    pp.plan(pp.paths.random_joint_path(robot, seed=2), robot=robot, method="bspline", grid=60, progress=steps.append)
    assert steps[0].startswith("solving 60 intervals, step 1 of the sequential scheme")
    assert any(step.startswith("checking ") for step in steps)


def test_a_long_plan_on_the_command_line_says_what_it_does(capsys):
    import io

    from pathpacer.job import Job
    from pathpacer.progress import Progress

    stream = io.StringIO()
    with Progress(0, "planning", stream=stream, enabled=True, delay_s=0.0) as bar:
        job = Job.from_dict({"robot": "racer3", "path": {"paper": "A"}, "method": "bspline", "grid": 40})
        job.plan(progress=bar.status)
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("planning ") and "solving 40 intervals" in lines[0]
    assert any("checking" in line for line in lines)
