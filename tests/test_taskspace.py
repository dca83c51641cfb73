"""TCP path geometry: exact arc length, C³ (in fact C⁴) junctions, corner blends where they are asked for."""

import numpy as np
import pytest

import pathpacer as pp
from pathpacer.taskspace import Line, PathBuilder, ToolOrientation, ToolPath, Turn, corner_turn

SQUARE = np.array([[0.3, -0.1, 0.2], [0.3, 0.1, 0.2], [0.5, 0.1, 0.3], [0.5, -0.1, 0.3], [0.3, -0.1, 0.2]])


def _fd_errors(tool_path, h):
    """Largest error of dp, ddp, dddp against central differences of the next-lower derivative, step h."""
    s = np.random.default_rng(0).uniform(0.01, 0.99, 1500)
    mid, lo, hi = tool_path.evaluate(s), tool_path.evaluate(s - h), tool_path.evaluate(s + h)
    return np.array([np.abs((hi.position_m - lo.position_m) / (2 * h) - mid.dp).max(),
                     np.abs((hi.dp - lo.dp) / (2 * h) - mid.ddp).max(),
                     np.abs((hi.ddp - lo.ddp) / (2 * h) - mid.dddp).max()])


def test_the_parameter_is_exact_arc_length_so_the_tool_speed_per_unit_s_is_the_path_length():
    path = ToolPath.polyline(SQUARE, 0.03)
    samples = path.evaluate(np.linspace(0, 1, 5001))
    assert np.abs(np.linalg.norm(samples.dp, axis=1) - path.length_m).max() < 1e-12 * path.length_m
    # the length is the edges' minus what each blend cuts off plus the blend's own length
    edges = np.linalg.norm(np.diff(SQUARE, axis=0), axis=1).sum()
    turns = [seg for seg in path.segments if isinstance(seg, Turn)]
    assert path.length_m == pytest.approx(edges - 2 * 0.03 * len(turns) + sum(t.length_m for t in turns), rel=1e-12)


def test_derivatives_converge_to_finite_differences_at_second_order():
    path = (PathBuilder([0.4, 0.0, 0.3], [0, 1, 0]).line(0.1).arc(0.05, np.pi / 2, [1, 0, 0], 0.02)
            .arc(0.08, np.pi / 3, [0, 0, 1], 0.03).line(0.1).build())
    coarse, fine = _fd_errors(path, 1e-4), _fd_errors(path, 5e-5)
    assert np.all(fine < coarse / 3.5), "halving the step must cut a central difference's error by ~4"
    assert fine[2] < 1e-4 * np.abs(path.evaluate(np.linspace(0, 1, 2001)).dddp).max()


def test_position_and_its_first_three_derivatives_are_continuous_at_every_junction():
    path = ToolPath.polyline(SQUARE, 0.03)
    scale = path.evaluate(np.linspace(0, 1, 4001))
    largest = [np.abs(x).max() for x in (scale.position_m, scale.dp, scale.ddp, scale.dddp)]
    for s in path.junctions_s:
        left, right = path.evaluate([s - 1e-11]), path.evaluate([s + 1e-11])
        for a, b, big in zip((left.position_m, left.dp, left.ddp, left.dddp),
                             (right.position_m, right.dp, right.ddp, right.dddp), largest):
            assert np.abs(a - b).max() < 1e-7 * big


def test_a_corner_blend_leaves_and_rejoins_the_lines_at_the_blend_distance_and_stays_inside_the_corner():
    corner, incoming, outgoing = np.array([0.5, 0.1, 0.3]), np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    turn = corner_turn(corner, incoming, outgoing, 0.04)
    assert np.allclose(turn.start_m, corner - 0.04 * incoming, atol=1e-15)
    assert np.allclose(turn.end_m, corner + 0.04 * outgoing, atol=1e-12)
    assert np.allclose(turn.end_direction, outgoing, atol=1e-15)
    ell = np.linspace(0, turn.length_m, 201)
    p = turn.local(ell)[0]
    assert np.all(np.linalg.norm(p - corner, axis=1) > 0.01), "the blend cuts the corner"
    # it is symmetric about the bisector: the point half-way lies on it
    half = turn.local(np.array([turn.length_m / 2]))[0][0] - corner
    assert abs(half[0] + half[1]) < 1e-12 and half[0] < 0


def test_an_arc_has_constant_curvature_between_its_ramps_and_turns_by_its_angle():
    radius, ramp = 0.05, 0.02
    turn = Turn([0, 0, 0], [1, 0, 0], [0, 1, 0], np.pi / 2, radius, ramp)
    theta, kappa, _ = turn.curvature(np.linspace(ramp, turn.length_m - ramp, 50))
    assert np.allclose(kappa, 1 / radius, rtol=1e-14)
    assert turn.curvature(np.array([turn.length_m]))[0][0] == pytest.approx(np.pi / 2, rel=1e-14)
    assert np.allclose(turn.end_direction, [0, 1, 0], atol=1e-15)
    # with vanishing ramps the turn tends to the circular quarter arc, which ends at (R, R)
    sharp = Turn([0, 0, 0], [1, 0, 0], [0, 1, 0], np.pi / 2, radius, 1e-6)
    assert np.allclose(sharp.end_m, [radius, radius, 0], atol=1e-6)


def test_the_tool_orientation_turns_about_its_axis_in_proportion_to_arc_length():
    start = np.diag([1.0, -1.0, -1.0])
    path = ToolPath.polyline(SQUARE[:3], 0.03, ToolOrientation(start, axis=[0, 0, 1], angle_rad=np.pi / 3))
    samples = path.evaluate(np.array([0.0, 0.5, 1.0]))
    c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
    assert np.allclose(samples.rotation[1], np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ start, atol=1e-15)
    assert np.allclose(samples.omega, [0, 0, np.pi / 3], atol=1e-15)


def test_collinear_points_need_no_blend():
    path = ToolPath.polyline(np.array([[0.3, 0, 0.3], [0.4, 0, 0.3], [0.6, 0, 0.3]]), 0.05)
    assert len(path.segments) == 2 and all(isinstance(seg, Line) for seg in path.segments)
    assert path.length_m == pytest.approx(0.3, rel=1e-14)


def test_blends_that_do_not_fit_name_the_edge():
    with pytest.raises(pp.InvalidInput, match="edge 2"):
        ToolPath.polyline(SQUARE, [0.03, 0.2, 0.03])   # edge 2 is 0.224 m long
    with pytest.raises(pp.InvalidInput, match="reverses"):
        ToolPath.polyline(np.array([[0.3, 0, 0.3], [0.4, 0, 0.3], [0.3, 0, 0.3]]), 0.01)


def test_segments_that_do_not_meet_are_refused_and_fillets_without_ramps_are_not_offered():
    a = Line([0, 0, 0], [1, 0, 0], 0.1)
    with pytest.raises(pp.InvalidInput, match="segment 2 does not continue"):
        ToolPath((a, Line([0.1, 0.001, 0], [1, 0, 0], 0.1)))
    with pytest.raises(pp.InvalidInput, match="segment 2 does not continue"):
        ToolPath((a, Line(a.end_m, [0, 1, 0], 0.1)))
    with pytest.raises(pp.InvalidInput, match="ramp_m"):
        Turn([0, 0, 0], [1, 0, 0], [0, 1, 0], np.pi / 2, 0.05, 0.0)
