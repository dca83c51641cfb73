"""Cartesian limits of a frame point: the kinematics against finite differences of forward kinematics and
closed forms, and each kind's rows against the quantity they bound."""

import numpy as np
import pinocchio
import pytest

import pathpacer as pp
from pathpacer.errors import InvalidInput
from pathpacer.formulations.rows import PointMaps, assemble
from pathpacer.frame_kinematics import FrameKinematics, default_frame
from pathpacer.frame_limits import FrameLimits, PathBound
from pathpacer.kinds.frame_acceleration import FrameAcceleration
from pathpacer.kinds.frame_acceleration_axes import FrameAccelerationAxes
from pathpacer.kinds.frame_speed import FrameSpeed
from pathpacer.kinds.frame_velocity import FrameVelocity
from pathpacer.path import PathSamples
from pathpacer.paths import random_joint_path

POINT = (0.03, -0.02, 0.12)  # a tool tip off the flange [m]


@pytest.fixture(scope="module")
def racer3():
    return pp.robots.racer3()


def _rotations(robot, frame, q):
    model, data = robot.model, robot.model.createData()
    frame_id = model.getFrameId(frame)
    out = []
    for row in q:
        pinocchio.framesForwardKinematics(model, data, row)
        out.append(data.oMf[frame_id].rotation.copy())
    return np.array(out)


@pytest.mark.parametrize("seed", [1, 2])
def test_path_derivatives_match_finite_differences_of_forward_kinematics(racer3, seed):
    path = random_joint_path(racer3, seed)
    kinematics = FrameKinematics(racer3, "flange", POINT)
    s = np.linspace(0.05, 0.95, 40)
    along = kinematics.along_path(path.evaluate(s))
    h = 1e-4
    p = {m: kinematics.positions(path(s + m * h)) for m in (-2, -1, 0, 1, 2)}
    dp = (p[-2] - 8 * p[-1] + 8 * p[1] - p[2]) / (12 * h)
    ddp = (-p[-2] + 16 * p[-1] - 30 * p[0] + 16 * p[1] - p[2]) / (12 * h**2)
    np.testing.assert_allclose(along.dp, dp, atol=1e-9 * np.abs(dp).max())
    np.testing.assert_allclose(along.ddp, ddp, atol=1e-5 * np.abs(ddp).max())
    # the turn rate: log of the rotation from s − h to s + h, in base axes, over 2h
    before, after = _rotations(racer3, "flange", path(s - h)), _rotations(racer3, "flange", path(s + h))
    turn = np.array([pinocchio.log3(b @ a.T) for a, b in zip(before, after)]) / (2 * h)
    np.testing.assert_allclose(along.turn, turn, atol=1e-6 * np.abs(turn).max())


def test_the_third_path_derivative_is_that_of_the_forward_kinematics_positions(racer3):
    """p''' (a central difference of Pinocchio's classical acceleration) against the third difference of the tip's
    positions alone, h = 1e-3 (error ~h² p⁽⁵⁾)."""
    path = random_joint_path(racer3, 4)
    tip = FrameKinematics(racer3, "ee_link", POINT, derivatives=3)
    s = np.linspace(0.05, 0.95, 7)
    h = 1e-3
    p = {k: tip.positions(path.evaluate(s + k * h).q) for k in (-2, -1, 1, 2)}
    third = (p[2] - 2 * p[1] + 2 * p[-1] - p[-2]) / (2 * h**3)
    along = tip.along_path(path.evaluate(s))
    np.testing.assert_allclose(along.dddp, third, atol=1e-4 * np.abs(third).max())
    assert FrameKinematics(racer3, "ee_link", POINT).along_path(path.evaluate(s)).dddp.shape == (7, 0)


def test_the_jerk_along_a_motion_is_the_rate_of_its_acceleration(racer3):
    result = pp.plan(random_joint_path(racer3, 5), robot=racer3, method="bspline", grid=40)
    samples = result.sample(1e-3)
    tip = FrameKinematics(racer3, "ee_link", POINT, derivatives=3)
    motion = tip.of_motion(samples.q, samples.qd, samples.qdd, samples.qddd)
    rate = np.diff(motion.acceleration, axis=0) / np.diff(samples.t)[:, None]  # at the steps' middles
    middle = 0.5 * (motion.jerk[1:] + motion.jerk[:-1])
    # the trapezoid's own error: Δt/2 times a jump of the snap (the joints' q⃛ against q̈ show 3.6e-3 here)
    np.testing.assert_allclose(middle, rate, atol=5e-3 * np.abs(motion.jerk).max())
    assert tip.of_motion(samples.q, samples.qd, samples.qdd).jerk is None      # no q⃛, no jerk


def test_a_point_off_the_frame_moves_with_the_frame(racer3):
    path = random_joint_path(racer3, 3)
    samples = path.evaluate(np.linspace(0, 1, 7))
    origin_kinematics, tip_kinematics = FrameKinematics(racer3, "flange"), FrameKinematics(racer3, "flange", POINT)
    origin, tip = origin_kinematics.along_path(samples), tip_kinematics.along_path(samples)
    rotation = _rotations(racer3, "flange", samples.q)
    np.testing.assert_allclose(tip_kinematics.positions(samples.q),
                               origin_kinematics.positions(samples.q) + rotation @ np.array(POINT), atol=1e-14)
    np.testing.assert_allclose(tip.dp, origin.dp + np.cross(origin.turn, rotation @ np.array(POINT)), atol=1e-12)
    assert racer3.model.nframes == pp.robots.racer3().model.nframes  # the robot's own model is untouched


def test_motion_along_a_profile_is_the_path_derivatives_times_the_speed(racer3):
    """Two routes: Pinocchio on the motion (q, q'√z, q''z + ½q'z'), and p'√z, p''z + ½p'z' from the path."""
    path = random_joint_path(racer3, 4)
    rng = np.random.default_rng(0)
    samples = path.evaluate(rng.uniform(0, 1, 30))
    z, dz = rng.uniform(0, 4, 30), rng.uniform(-20, 20, 30)
    kinematics = FrameKinematics(racer3, "ee_link", POINT)
    along = kinematics.along_path(samples)
    motion = kinematics.of_motion(samples.q, samples.dq * np.sqrt(z)[:, None],
                                  samples.ddq * z[:, None] + 0.5 * samples.dq * dz[:, None])
    np.testing.assert_allclose(motion.velocity, along.velocity(z), atol=1e-12)
    np.testing.assert_allclose(motion.angular_velocity, along.angular_velocity(z), atol=1e-12)
    np.testing.assert_allclose(motion.acceleration, along.acceleration(z, dz), atol=1e-10)


def test_one_turning_joint_gives_the_circle_closed_forms():
    """Planar arm, elbow held at c: the tip circles the shoulder at r = |l1 + l2 e^{ic}|, so its speed is r|θ'|√z,
    its acceleration norm r √((θ''z + ½θ'z')² + (θ'²z)²), and the frame turns at |θ'|√z."""
    robot = pp.robots.planar2()
    c, l1, l2 = 0.7, 0.5, 0.4
    r = np.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * np.cos(c))
    s = np.linspace(0, 1, 9)
    theta, rate, curve = 0.3 + s**2, 2 * s + 0.5, np.full_like(s, 2.0)
    zeros = np.zeros_like(s)
    samples = PathSamples(s, np.column_stack([theta, np.full_like(s, c)]), np.column_stack([rate, zeros]),
                          np.column_stack([curve, zeros]), np.zeros((s.size, 2)))
    z, dz = 1.0 + s, np.full_like(s, 3.0)
    along = FrameKinematics(robot, "ee_link").along_path(samples)
    np.testing.assert_allclose(np.linalg.norm(along.velocity(z), axis=1), r * rate * np.sqrt(z), rtol=1e-13)
    np.testing.assert_allclose(np.linalg.norm(along.angular_velocity(z), axis=1), rate * np.sqrt(z), rtol=1e-13)
    expected = r * np.hypot(curve * z + 0.5 * rate * dz, rate**2 * z)
    np.testing.assert_allclose(np.linalg.norm(along.acceleration(z, dz), axis=1), expected, rtol=1e-13)


def _bound(what, unit, components, upper, lower=None):
    return PathBound(what, unit, components, upper, lower)


def _rows_at(blocks, M, z, dz):
    """Each block's row values coef_z z + coef_dz z' (M', c), with identity point maps (z and z' the variables)."""
    return [b.coef_z * z[b.points, None] + b.coef_dz * dz[b.points, None] for b in blocks]


@pytest.fixture(scope="module")
def tool_along(racer3):
    path = random_joint_path(racer3, 5)
    return racer3, FrameKinematics(racer3, "ee_link", POINT).along_path(path.evaluate(np.linspace(0, 1, 301)))


@pytest.mark.parametrize("angular", [False, True])
def test_speed_caps_are_exact_and_may_vary_along_the_path(tool_along, angular):
    _, along = tool_along
    limit = (lambda s: 0.2 + 0.3 * s) if not angular else (lambda s: 1.0 + np.sin(3 * s) ** 2)
    kind = FrameSpeed(None, _bound("speed", "m/s", 1, limit), angular=angular)
    caps = kind.caps_along(along)
    moving = np.isfinite(caps)
    speed = np.linalg.norm((along.angular_velocity if angular else along.velocity)(caps[moving]), axis=1)
    np.testing.assert_allclose(speed, limit(along.s[moving]), rtol=1e-13)
    assert moving.mean() > 0.9
    # the rows say the same: ‖p'‖² z ≤ V², tight at the cap
    points = np.flatnonzero(moving)
    (block,) = kind.rows_along(along, 0, points)
    np.testing.assert_allclose((block.coef_z[:, 0] * caps[points]), block.upper[:, 0], rtol=1e-13)


def test_per_axis_velocity_cap_is_the_tightest_axis_on_its_side(tool_along):
    _, along = tool_along
    upper, lower = np.array([0.3, np.inf, 0.1]), np.array([-0.05, -0.2, -np.inf])
    kind = FrameVelocity(None, _bound("velocity", "m/s", 3, upper, lower))
    caps = kind.caps_along(along)
    velocity = along.velocity(np.where(np.isfinite(caps), caps, 0.0))
    ratio = np.max(np.where(velocity >= 0, velocity / upper, velocity / lower), axis=1)
    np.testing.assert_allclose(ratio[np.isfinite(caps)], 1.0, rtol=1e-12)
    points = np.arange(along.s.size)
    (block,) = kind.rows_along(along, 0, points)
    assert np.all(block.keep.sum(axis=1) <= 1)
    kept = block.keep.any(axis=1)
    np.testing.assert_allclose(block.upper[block.keep] / block.coef_z[block.keep], caps[kept], rtol=1e-12)


def test_per_axis_acceleration_rows_are_the_acceleration(tool_along):
    _, along = tool_along
    rng = np.random.default_rng(1)
    M = along.s.size
    z, dz = rng.uniform(0, 3, M), rng.uniform(-30, 30, M)
    kind = FrameAccelerationAxes(None, _bound("acceleration", "m/s²", 3, [2.0, 2.0, np.inf]))
    (block,) = kind.rows_along(along, 0, np.arange(M))
    (values,) = _rows_at([block], M, z, dz)
    np.testing.assert_allclose(values, along.acceleration(z, dz), atol=1e-12)
    assert not block.keep[:, 2].any() and block.keep[:, :2].all()  # a free axis has no rows


def test_acceleration_plane_keeps_the_norm_so_the_cone_is_exact(tool_along):
    _, along = tool_along
    rng = np.random.default_rng(2)
    M = along.s.size
    z, dz = rng.uniform(0, 3, M), rng.uniform(-30, 30, M)
    kind = FrameAcceleration(None, _bound("acceleration", "m/s²", 1, 5.0))
    coef_z, coef_dz, radius = kind.cone_along(along, np.arange(M))
    plane = coef_z * z[:, None] + coef_dz * dz[:, None]
    np.testing.assert_allclose(np.linalg.norm(plane, axis=1), np.linalg.norm(along.acceleration(z, dz), axis=1),
                               rtol=1e-12)
    np.testing.assert_allclose(radius, 5.0)


@pytest.mark.parametrize("sides", [8, 16])
def test_acceleration_polygon_is_inscribed_and_at_most_one_minus_cos_conservative(tool_along, sides):
    """Along every direction of the acceleration plane the rows allow between A cos(π/m) and A."""
    _, along = tool_along
    A = 4.0
    kind = FrameAcceleration(None, _bound("acceleration", "m/s²", 1, A), sides=sides)
    i = np.array([40, 150, 260])
    (block,) = kind.rows_along(along, 0, i)
    coef_z, coef_dz = kind.plane(along, i)
    phi = np.linspace(0, np.pi, 2001)  # x₂ ≥ 0: the half plane z ≥ 0 reaches
    direction = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    for row in range(i.size):
        # (z, z') giving the plane coordinates x = direction: solve the 2 × 2 map
        L = np.array([[coef_z[row, 0], coef_dz[row, 0]], [coef_z[row, 1], coef_dz[row, 1]]])
        zdz = np.linalg.solve(L, direction.T)
        along_rows = block.coef_z[row][:, None] * zdz[0] + block.coef_dz[row][:, None] * zdz[1]  # (sides/2+1, D)
        with np.errstate(divide="ignore"):
            reach = np.min(np.where(along_rows > 0, block.upper[row][:, None] / along_rows, np.inf), axis=0)
        assert reach.max() <= A * (1 + 1e-12)
        assert reach.min() >= A * np.cos(np.pi / sides) * (1 - 1e-12)
        np.testing.assert_allclose([reach.min(), reach.max()], [A * np.cos(np.pi / sides), A], rtol=1e-5)


def test_rows_assemble_over_a_profile_family(tool_along):
    """The kinds' blocks are ordinary row blocks: assembled over piecewise-linear z they bound the same values."""
    from pathpacer.profiles import linear_point_maps
    _, along = tool_along
    grid = along.s
    maps = linear_point_maps(grid, np.arange(grid.size - 1), np.zeros(grid.size - 1))
    kind = FrameAccelerationAxes(None, _bound("acceleration", "m/s²", 3, 3.0))
    blocks = kind.rows_along(along, 7, np.arange(grid.size - 1))
    rows = assemble(maps, blocks)
    z = np.random.default_rng(3).uniform(0, 2, grid.size)
    dz = np.diff(z) / np.diff(grid)
    expected = along.ddp[:-1] * z[:-1, None] + 0.5 * along.dp[:-1] * dz[:, None]
    order = np.lexsort((rows.point, rows.joint))
    got = (rows.A @ z)[order]
    np.testing.assert_allclose(got, expected.T.ravel(), atol=1e-11)
    assert set(rows.quantity) == {7}
    assert isinstance(maps, PointMaps)


def test_frame_limit_input_errors_name_the_input(racer3):
    with pytest.raises(InvalidInput, match="no frame 'tool'.*ee_link"):
        FrameKinematics(racer3, "tool")
    with pytest.raises(InvalidInput, match="no limit is given"):
        FrameLimits("ee_link")
    with pytest.raises(InvalidInput, match="linear_speed must be a single number"):
        FrameLimits("ee_link", linear_speed=[1, 2, 3])
    with pytest.raises(InvalidInput, match="min_linear_velocity is given without linear_velocity"):
        FrameLimits("ee_link", linear_speed=1.0, min_linear_velocity=-1.0)
    with pytest.raises(InvalidInput, match="point of frame 'ee_link'"):
        FrameKinematics(racer3, "ee_link", point=(0, 0))
    bound = _bound("linear speed of frame 'ee_link'", "m/s", 1, lambda s: 0.5 - s)
    with pytest.raises(InvalidInput, match=r"upper bound of the linear speed of frame 'ee_link' is 0 m/s at s = 0.5;"):
        bound.at(np.linspace(0, 1, 11))
    with pytest.raises(InvalidInput, match="returned shape"):
        _bound("velocity", "m/s", 3, lambda s: np.ones((s.size, 2))).at(np.linspace(0, 1, 5))


def test_default_frame_is_the_last_link_of_the_chain(racer3):
    assert default_frame(racer3.model) == "ee_link"
    assert default_frame(pp.robots.planar2().model) == "ee_link"
