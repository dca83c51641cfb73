"""`pathpacer plan` checks the samples it writes as `pathpacer check` would (issue 9: the sampled positions are
verified), and that check judges a piecewise-linear plan's coarse samples fairly."""

from __future__ import annotations

import numpy as np
import pytest
from paths import random_racer3_path

import pathpacer as pp
from pathpacer.check import check_plan_samples, check_samples, passed
from pathpacer.cli import main
from pathpacer.demo import DEMO_WAYPOINTS, write_waypoints

ROBOT = pp.robots.racer3()


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out, err


@pytest.fixture
def waypoints(tmp_path):
    return write_waypoints(tmp_path / "waypoints.csv", DEMO_WAYPOINTS, ROBOT.joint_names)


def test_plan_says_the_check_of_its_samples_passed(waypoints, tmp_path, capsys):
    out_file = tmp_path / "t.csv"
    code, out, _ = run(capsys, "plan", "--robot", "racer3", "--waypoints", waypoints, "--method", "bspline",
                       "--max-jerk", "50%", "--end-acceleration", "free", "--out", out_file)
    assert code == 0 and out_file.is_file()
    line = next(line for line in out.splitlines() if line.startswith("check of the samples"))
    assert "passed" in line and "q follows qd and qdd" in line
    # the free end is not padded (its step was asked for); `pathpacer check` without --free-ends flags it
    code, out, _ = run(capsys, "check", out_file, "--robot", "racer3", "--max-jerk", "50%")
    assert code == 1 and "jerk" in out.split("check FAILED")[1]


def test_plan_writes_nothing_when_its_samples_fail_the_check(waypoints, tmp_path, capsys, monkeypatch):
    # a defect like issue 9's class 1 (positions ahead of their velocities, all columns within the limits)
    # passed the plan's own check and was written; now the samples are checked before they are
    sample = pp.Trajectory.sample

    def positions_ahead(self, dt_s):
        samples = sample(self, dt_s)
        q = samples.q.copy()
        q[len(q) // 2:-1] = samples.q[len(q) // 2 + 1:]
        return pp.SampledTrajectory(samples.t, samples.s, q, samples.qd, samples.qdd, samples.qddd, samples.tau,
                                    samples.joint_names, joint_kinds=samples.joint_kinds)

    monkeypatch.setattr(pp.Trajectory, "sample", positions_ahead)
    out_file = tmp_path / "t.csv"
    code, out, err = run(capsys, "plan", "--robot", "racer3", "--waypoints", waypoints, "--out", out_file)
    assert code == 4 and not out_file.exists() and not list(tmp_path.glob("*partial*"))
    assert "nothing written" in err and "consistency" in err and "EXCEEDED" in err
    # the job layer refuses them for every caller (the Python API, `pathpacer batch`)
    job = pp.Job.from_dict({"robot": "racer3", "path": {"waypoints_file": str(waypoints)},
                            "output": {"trajectory": [str(out_file)]}})
    with pytest.raises(pp.VerificationFailed, match="nothing written"):
        job.run()
    assert not out_file.exists()


def test_a_linear_plans_50_hz_samples_pass_the_consistency_check():
    # a piecewise-linear z makes qdd jump at every grid node; inside a 20 ms step the Hermite rule is off by up
    # to |jump| Δt / 12: the check failed this plan's own 50 Hz samples at 1.66 % of the velocity limit
    result = pp.plan(random_racer3_path(1, 6), robot=ROBOT, grid=100)
    samples = result.sample(0.02)
    consistency = {f.name: f for f in check_samples(samples, ROBOT, result.limits)}["consistency"]
    assert consistency.passed and consistency.ratio < 0.5e-2
    # and still finds positions one sample ahead of their velocities
    ahead = pp.SampledTrajectory(samples.t, samples.s, np.roll(samples.q, -1, axis=0), samples.qd, samples.qdd)
    assert not {f.name: f for f in check_samples(ahead, ROBOT, result.limits)}["consistency"].passed


def test_samples_too_far_apart_for_finite_differences_are_judged_at_1_khz():
    result = pp.plan(random_racer3_path(4, 6), robot=ROBOT, grid=100)
    coarse = result.sample(0.2)
    assert not {f.name: f for f in check_samples(coarse, ROBOT, result.limits)}["consistency"].passed
    findings = check_plan_samples(result, coarse)
    consistency = {f.name: f for f in findings}["consistency"]
    assert passed(findings) and consistency.ratio < 1e-3 and "sampled every 0.001 s" in consistency.detail
