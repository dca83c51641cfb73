"""The jerk of a frame point per base axis (kinds/frame_jerk_axes.py), through the sequential scheme of the B-spline
method: plans that hold it between grid points and bind it, on seeded random Racer3 paths (its kinematics are
tested in tests/test_frame_limits.py)."""

from __future__ import annotations

import numpy as np
import pytest

import pathpacer as pp
from pathpacer.frame_kinematics import FrameKinematics

TIP = (0.0, 0.0, 0.1)


@pytest.fixture(scope="module")
def racer3():
    return pp.robots.racer3()


@pytest.mark.parametrize("seed, limit", [(3, 200.0), (6, (np.inf, 150.0, np.inf))])
def test_a_plan_holds_the_tips_jerk_between_grid_points_and_binds_it(racer3, seed, limit):
    """The jerk recomputed from the exported 1 kHz samples (the rate of Pinocchio's acceleration of the tip between
    samples, an independent route) stays within the limit on every bounded axis and reaches it."""
    frame = pp.FrameLimits("ee_link", linear_jerk_axes=limit, point=TIP)
    result = pp.plan(pp.paths.random_joint_path(racer3, seed=seed), pp.Limits(frames=[frame]), robot=racer3,
                     method="bspline", grid=60)
    assert result.report.passed
    samples = result.sample(1e-3)
    acceleration = FrameKinematics(racer3, "ee_link", TIP).of_motion(samples.q, samples.qd, samples.qdd).acceleration
    jerk = np.diff(acceleration, axis=0) / np.diff(samples.t)[:, None]
    ratio = np.abs(jerk) / np.broadcast_to(limit, (3,))
    assert ratio.max() <= 1 + 2e-3
    assert ratio.max() >= 0.99
    check = result.report.utilisation()["linear jerk of frame 'ee_link' at (0, 0, 0.1) m"]
    assert check.unit == "m/s³" and 0.99 <= check.ratio <= 1 + 1e-3


def test_a_frame_jerk_needs_the_bspline_method_and_is_a_key_of_a_jobs_frame_entry(racer3):
    frame = pp.FrameLimits("ee_link", linear_jerk_axes=200.0)
    with pytest.raises(pp.InvalidInput, match="linear jerk limits need a smooth speed profile.*bspline"):
        pp.plan(pp.paths.random_joint_path(racer3, seed=3), pp.Limits(frames=[frame]), robot=racer3)
    data = {"robot": "racer3", "path": {"paper": "A"}, "method": "bspline", "grid": 40,
            "limits": {"frames": [{"frame": "ee_link", "linear_jerk_axes": {"max": [100, 100, 50], "min": -80}}]}}
    job = pp.Job.from_dict(data)
    assert pp.Job.from_dict(job.to_dict()) == job
    (limits,) = job.resolve_limits(racer3).frames
    np.testing.assert_array_equal(limits.linear_jerk_axes, [100, 100, 50])
    assert limits.min_linear_jerk_axes == -80


def test_check_takes_a_frame_jerk_from_a_file_without_jerks_as_from_one_with_them(racer3):
    """A ROS JointTrajectory has no qddd: `check` takes the rate of its accelerations, and finds the same largest
    jerk of the tip as from the file's own qddd column (it said "not checked" and passed)."""
    from dataclasses import replace

    from pathpacer.check import check_samples
    limits = pp.Limits(frames=[pp.FrameLimits("ee_link", linear_jerk_axes=200.0, point=TIP)])
    result = pp.plan(pp.paths.random_joint_path(racer3, seed=3), limits, robot=racer3, method="bspline", grid=60)
    samples = result.sample(1e-3)
    findings = [next(f for f in check_samples(s, racer3, limits) if f.name == "linear jerk")
                for s in (samples, replace(samples, qddd=None))]
    assert all(f.checked for f in findings) and "the rate of qdd" in findings[1].detail
    assert findings[1].ratio == pytest.approx(findings[0].ratio, rel=1e-3) and findings[0].ratio > 0.99
    tight = pp.Limits(frames=[pp.FrameLimits("ee_link", linear_jerk_axes=150.0, point=TIP)])
    tightened = check_samples(replace(samples, qddd=None), racer3, tight)
    assert not next(f for f in tightened if f.name == "linear jerk").passed


def test_the_plot_of_a_file_without_jerks_has_the_frame_jerks_panel_as_from_one_with_them(racer3):
    from dataclasses import replace

    import matplotlib.pyplot as plt

    from pathpacer.plot import samples_figure
    limits = pp.Limits(frames=[pp.FrameLimits("ee_link", linear_jerk_axes=200.0, point=TIP)])
    samples = pp.plan(pp.paths.random_joint_path(racer3, seed=3), limits, robot=racer3, method="bspline",
                      grid=40).sample(2e-3)
    titles = []
    for file in (samples, replace(samples, qddd=None)):
        fig = samples_figure(file, limits, robot=racer3)
        titles.append([ax.get_title() for ax in fig.axes if ax.get_title()])
        plt.close(fig)
    assert titles[0] == titles[1] and any("linear jerk" in title for title in titles[1])
