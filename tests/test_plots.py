"""Plots: the velocity-limit curve, where each limit binds, and which panels are drawn."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import pathpacer as pp
from pathpacer.limits import JointBounds
from pathpacer.plot import (binding_masks, binding_spans, panel_quantities, plot_result, plot_samples,
                            velocity_limit_curve)

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# a straight line in joint space, q = s (1, 0.2), s in [0, 1]: joint 1 sets the pace
LINE = [[0.0, 0.0], [1.0, 0.2]]
LINE_LIMITS = pp.Limits(velocity=[1.0, 10.0], acceleration=[2.0, 100.0])


def png_size(file) -> tuple[int, int]:
    data = Path(file).read_bytes()
    assert data[:8] == PNG_SIGNATURE
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


@pytest.fixture(scope="module")
def bang_coast_bang():
    """Joint 1 accelerates at 2 rad/s² for 0.5 s to 1 rad/s, cruises 0.5 s, brakes 0.5 s: T = 1.5 s."""
    return pp.plan(pp.JointPath.from_waypoints(LINE), LINE_LIMITS, grid=40)


def test_velocity_limit_curve_is_the_smallest_squared_speed_over_the_joints():
    path = pp.JointPath.from_waypoints(LINE)
    bounds = JointBounds("velocity", np.array([-1.0, -0.1]), np.array([1.0, 0.1]))
    curve = velocity_limit_curve(path, np.linspace(0, 1, 5), bounds)
    np.testing.assert_allclose(curve, 0.25)              # joint 2: (0.1 / 0.2)² = 0.25 < joint 1: 1


def test_binding_spans_join_stretches_closer_than_the_gap():
    x = np.arange(10.0)
    mask = np.array([0, 1, 1, 0, 1, 0, 0, 0, 1, 1], dtype=bool)
    assert binding_spans(x, mask) == [(1.0, 2.0), (4.0, 4.0), (8.0, 9.0)]
    assert binding_spans(x, mask, merge_gap=2.5) == [(1.0, 4.0), (8.0, 9.0)]
    assert binding_spans(x, np.zeros(10, dtype=bool)) == []


def test_binding_masks_of_bang_coast_bang_show_acceleration_then_velocity_then_acceleration(bang_coast_bang):
    assert bang_coast_bang.duration_s == pytest.approx(1.5, rel=1e-6)
    samples = bang_coast_bang.sample(1e-3)
    masks = binding_masks(samples, bang_coast_bang.limits)
    t = samples.t
    cruise = (t > 0.51) & (t < 0.99)
    ramps = (t < 0.49) | (t > 1.01)
    assert masks["velocity"][cruise].all() and not masks["velocity"][ramps].any()
    assert masks["acceleration"][ramps].all() and not masks["acceleration"][cruise].any()
    (start, stop), = binding_spans(samples.s, masks["velocity"])
    assert start == pytest.approx(0.25, abs=0.01) and stop == pytest.approx(0.75, abs=0.01)


def test_a_jerk_limit_adds_a_jerk_panel_between_acceleration_and_torque(tmp_path):
    robot = pp.robots.planar2()
    result = pp.plan(pp.JointPath.from_waypoints([[0.2, -0.5], [0.8, 0.3], [1.4, 0.9]]), robot=robot, grid=30)
    samples = result.sample(1e-3)
    assert panel_quantities(samples, result.limits) == ["velocity", "acceleration", "torque"]
    jerk = JointBounds("jerk", np.full(2, -400.0), np.full(2, 400.0))
    with_jerk = dataclasses.replace(result, limits={**result.limits, "jerk": jerk})
    assert panel_quantities(samples, with_jerk.limits) == ["velocity", "acceleration", "jerk", "torque"]
    plain = plot_result(result, tmp_path / "plain.png")
    jerky = plot_result(with_jerk, tmp_path / "jerk.png")
    (w1, h1), (w2, h2) = png_size(plain), png_size(jerky)
    assert w1 == w2 and h2 - h1 == 330                  # one more panel: 3 in at 110 dpi


def test_plot_samples_draws_a_ros_document_without_s_or_qddd(bang_coast_bang, tmp_path):
    file = bang_coast_bang.sample(0.004).save(tmp_path / "t.yaml")
    loaded = pp.SampledTrajectory.load(file)
    out = plot_samples(loaded, LINE_LIMITS, tmp_path / "t.png")
    width, height = png_size(out)
    assert (width, height) == (1320, 660)               # 12 in wide; velocity and acceleration: 2 panels of 3 in


def _overlaps(a, b) -> bool:
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


@pytest.mark.parametrize("n_joints", [2, 9, 30])
def test_no_legend_covers_a_panel_and_all_of_them_stay_inside_the_figure(n_joints):
    from pathpacer.plot import result_figure
    waypoints = np.random.default_rng(n_joints).uniform(-1, 1, (3, n_joints))
    result = pp.plan(pp.JointPath.from_waypoints(waypoints), pp.Limits(velocity=2.0, acceleration=10.0), grid=20)
    fig = result_figure(result)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    assert len(legends) == 2                                     # z panel's, and the joints'
    page = fig.bbox
    for legend in legends:
        box = legend.get_window_extent(renderer)
        assert page.x0 <= box.x0 and box.x1 <= page.x1 and page.y0 <= box.y0 and box.y1 <= page.y1
        for ax in fig.axes:
            assert not _overlaps(box, ax.get_window_extent(renderer)), (legend, ax.get_title())
    joints = fig.legends[0]
    assert len(joints.get_texts()) == n_joints + 1               # every joint, and the shading


def test_the_title_names_the_robot_and_the_method_and_the_z_label_the_profile():
    from pathpacer.plot import result_figure
    robot = pp.robots.planar2()
    path = pp.JointPath.from_waypoints([[0.2, -0.5], [0.8, 0.3], [1.4, 0.9]])
    for method, words in (("linear", ["piecewise linear", "40 intervals"]),
                          ("bspline", ["cubic B-spline", "control points"])):
        fig = result_figure(pp.plan(path, robot=robot, method=method, grid=40))
        assert fig._suptitle.get_text().startswith(f"planar2: {method} method, grid 40")
        labels = fig.axes[0].get_legend_handles_labels()[1]
        assert any(all(word in label for word in words) for label in labels), labels
        assert not any("intervals" in label for label in labels) or method == "linear"


@pytest.fixture(scope="module")
def frame_plan():
    """A Racer3 tool tip under a speed limit that rises along the path, an acceleration norm and a velocity
    limit along z: three frame limits with long names."""
    robot = pp.robots.racer3()
    frame = pp.FrameLimits("ee_link", linear_speed=lambda s: 0.6 + 0.6 * s, linear_acceleration=6.0,
                           linear_velocity=[np.inf, np.inf, 0.5], point=(0, 0, 0.1))
    return pp.plan(pp.paths.random_joint_path(robot, seed=3), pp.Limits(frames=[frame]), robot=robot, grid=60)


def _panel(fig, title_start):
    axes, = [ax for ax in fig.axes if ax.get_title().startswith(title_start)]
    return {line.get_label(): line for line in axes.get_lines()}


def test_a_frame_panel_draws_the_tool_speed_against_its_limit_along_the_path(frame_plan):
    """The frame kind's own panel: the tip's speed in m/s (recomputed here by Pinocchio's kinematics of the
    samples) under the dashed limit 0.6 + 0.6 s at each sample's s; it reaches the limit and stays below it."""
    from pathpacer.frame_kinematics import FrameKinematics
    from pathpacer.plot import result_figure
    fig = result_figure(frame_plan, dt_s=frame_plan.duration_s / 500)
    lines = _panel(fig, "linear speed of frame 'ee_link' at (0, 0, 0.1) m [m/s] against its limit")
    samples = frame_plan.sample(frame_plan.duration_s / 500)
    tip = FrameKinematics(frame_plan.trajectory.robot, "ee_link", (0, 0, 0.1))
    speed = np.linalg.norm(tip.of_motion(samples.q, samples.qd, samples.qdd).velocity, axis=1)
    np.testing.assert_allclose(lines["linear speed"].get_ydata(), speed, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(lines["limit"].get_ydata(), 0.6 + 0.6 * samples.s)
    ratio = speed / (0.6 + 0.6 * samples.s)
    assert 0.999 < ratio.max() <= 1 + 1e-3
    axes = _panel(fig, "linear velocity of frame")          # per axis: only z is bounded, on both sides
    assert {"along x", "along y", "along z", "limit along z"} <= set(axes)
    assert "limit along x" not in axes


def test_a_limit_of_ones_own_gets_its_panel_from_its_kind(tmp_path):
    """A kind without a panel of its own gets the base's: each component divided by its limit."""
    namespace = {}
    guide = Path(__file__).resolve().parents[1] / "docs" / "adding-a-limit.md"
    import re
    source, = re.findall(r"```python\n(.*?)```", guide.read_text(), flags=re.S)
    exec(compile(source.split("robot = pp.robots")[0], str(guide), "exec"), namespace)
    robot = pp.robots.racer3()
    result = pp.plan(pp.paths.random_joint_path(robot, seed=1), pp.Limits(extra=[namespace["JointSpaceSpeed"](3.0)]),
                     robot=robot, grid=40)
    from pathpacer.plot import result_figure
    fig = result_figure(result, dt_s=result.duration_s / 400)
    line = _panel(fig, "joint-space speed [rad/s], divided by its limit")["joint-space speed"]
    samples = result.sample(result.duration_s / 400)
    np.testing.assert_allclose(line.get_ydata(), np.linalg.norm(samples.qd, axis=1) / 3.0)


def test_no_legend_of_a_plot_with_long_frame_limit_names_leaves_the_figure(frame_plan):
    from pathpacer.plot import result_figure
    fig = result_figure(frame_plan)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    assert len(legends) == 5                                     # z panel's, the joints', one per frame limit
    labels = [text.get_text() for text in fig.axes[0].get_legend().get_texts()]
    assert any(label.startswith("linear acceleration norm") for label in labels)
    for legend in legends:
        box = legend.get_window_extent(renderer)
        assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1, [t.get_text() for t in legend.get_texts()]
        for ax in fig.axes:
            assert not _overlaps(box, ax.get_window_extent(renderer)), (legend, ax.get_title())
