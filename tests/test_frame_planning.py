"""Plans under Cartesian limits of a frame point: they hold on the sampled motion (forward kinematics of the
joint positions), bind where they should, and meet closed forms and scaling laws."""

import numpy as np
import pytest
from paths import random_racer3_path

import pathpacer as pp
from pathpacer.frame_kinematics import FrameKinematics
from pathpacer.kinds.frame_acceleration import POLYGON_SIDES

TIP = (0.0, 0.0, 0.1)       # a tool tip 10 cm beyond the Racer3's flange [m]
FREE = dict(velocity=100.0, acceleration=1e5, torque=1e6)   # joint limits far out of the way


@pytest.fixture(scope="module")
def racer3():
    return pp.robots.racer3()


def fk_speeds(robot, result, frame, point=(0, 0, 0), dt=1e-3):
    """Chord speeds of the point between 1 kHz samples, from forward kinematics of the sampled q alone [m/s],
    and the times between the samples."""
    samples = result.sample(dt)
    p = FrameKinematics(robot, frame, point).positions(samples.q)
    return np.linalg.norm(np.diff(p, axis=0), axis=1) / np.diff(samples.t), 0.5 * (samples.t[1:] + samples.t[:-1]), samples


@pytest.mark.parametrize("seed, method", [(0, "linear"), (1, "linear"), (2, "bspline"), (3, "socp")])
def test_tool_speed_holds_and_binds_on_seeded_random_paths(racer3, seed, method):
    V = 0.8
    limits = pp.Limits(frames=[pp.FrameLimits("ee_link", linear_speed=V, point=TIP)])
    result = pp.plan(random_racer3_path(seed), limits, robot=racer3, method=method, grid=60)
    assert result.report.passed
    speed, _, _ = fk_speeds(racer3, result, "ee_link", TIP)
    assert speed.max() <= V * (1 + 1e-3)
    assert speed.max() >= V * (1 - 2e-3), "the tool-speed limit binds somewhere"
    check = result.report.utilisation()["linear speed of frame 'ee_link' at (0, 0, 0.1) m"]
    assert 1 - 1e-3 <= check.ratio <= 1 + 1e-3


def test_a_speed_that_varies_along_the_path_holds_pointwise(racer3):
    def V(s):
        return 0.15 + 0.25 * s   # [m/s], slower at the start
    limits = pp.Limits(frames=[pp.FrameLimits("ee_link", linear_speed=V)])
    result = pp.plan(random_racer3_path(4), limits, robot=racer3, grid=80)
    samples = result.sample(1e-3)
    kinematics = FrameKinematics(racer3, "ee_link")
    speed = np.linalg.norm(kinematics.of_motion(samples.q, samples.qd, samples.qdd).velocity, axis=1)
    ratio = speed / V(samples.s)
    assert ratio.max() <= 1 + 1e-3
    # it binds both where the limit is low and where it is high
    assert ratio[samples.s < 0.3].max() > 0.99 and ratio[samples.s > 0.7].max() > 0.99


def test_angular_speed_and_per_axis_velocity_hold(racer3):
    frame = pp.FrameLimits("ee_link", angular_speed=2.0, linear_velocity=(0.4, 0.4, 0.15),
                           min_linear_velocity=(-0.4, -0.4, -0.05), point=TIP)
    result = pp.plan(random_racer3_path(5), pp.Limits(frames=[frame]), robot=racer3, grid=80)
    samples = result.sample(1e-3)
    motion = FrameKinematics(racer3, "ee_link", TIP).of_motion(samples.q, samples.qd, samples.qdd)
    angular = np.linalg.norm(motion.angular_velocity, axis=1)
    assert angular.max() <= 2.0 * (1 + 1e-3)
    v = motion.velocity
    ratio = np.where(v >= 0, v / [0.4, 0.4, 0.15], v / [-0.4, -0.4, -0.05])
    assert ratio.max() <= 1 + 1e-3
    utilisation = result.report.utilisation()
    binding = [name for name, check in utilisation.items() if check.ratio > 0.999]
    assert any("angular speed" in name for name in binding) or any("linear velocity" in name for name in binding)


def test_the_acceleration_norm_polygon_is_conservative_by_at_most_its_bound_and_the_cone_is_exact(racer3):
    """Only the norm binds (joint limits far away), so the duration scales as 1/√A: the SOCP's exact cone gives
    the optimum of the piecewise-linear z, the LP's inscribed polygon at most 1/√cos(π/m) longer."""
    path = random_racer3_path(6)
    durations = {}
    for method, A in (("linear", 2.0), ("socp", 2.0), ("linear", 8.0)):
        frame = pp.FrameLimits("ee_link", linear_acceleration=A, point=TIP)
        result = pp.plan(path, pp.Limits(**FREE, frames=[frame]), robot=racer3, method=method, grid=60)
        assert result.report.passed
        samples = result.sample(1e-3)
        a = FrameKinematics(racer3, "ee_link", TIP).of_motion(samples.q, samples.qd, samples.qdd).acceleration
        assert np.linalg.norm(a, axis=1).max() <= A * (1 + 1e-3)
        durations[method, A] = result.duration_s
    cone, polygon = durations["socp", 2.0], durations["linear", 2.0]
    assert cone * (1 - 1e-6) <= polygon <= cone / np.sqrt(np.cos(np.pi / POLYGON_SIDES)) * (1 + 1e-4)
    np.testing.assert_allclose(durations["linear", 8.0], 0.5 * polygon, rtol=1e-5)   # T ∝ 1/√A


def test_per_axis_acceleration_holds(racer3):
    frame = pp.FrameLimits("flange", linear_acceleration_axes=(1.5, 1.5, 1.0))
    result = pp.plan(random_racer3_path(7), pp.Limits(frames=[frame]), robot=racer3, method="bspline", grid=60)
    samples = result.sample(1e-3)
    a = FrameKinematics(racer3, "flange").of_motion(samples.q, samples.qd, samples.qdd).acceleration
    assert (np.abs(a) / [1.5, 1.5, 1.0]).max() <= 1 + 1e-3


def test_a_turning_joint_at_a_tool_speed_limit_takes_the_closed_form_time():
    """Planar arm, elbow held at c, shoulder turning 1 rad at a constant rate: the tip runs an arc of r rad·m at
    V, with z = (V / r)² on every node but the rest ends; a piecewise-linear z spends 2Δ/√z on each end
    interval, so T = (N + 2) Δ r / V."""
    robot, c, N, V = pp.robots.planar2(), 0.7, 50, 0.2
    r = np.sqrt(0.5**2 + 0.4**2 + 2 * 0.5 * 0.4 * np.cos(c))
    path = pp.JointPath.from_waypoints([[0.0, c], [1.0, c]])   # linear in s: two points, a quintic with q'' = 0
    limits = pp.Limits(velocity=[3.0, 4.0], acceleration=1e3, frames=[pp.FrameLimits("ee_link", linear_speed=V)])
    for method in ("linear", "socp"):
        result = pp.plan(path, limits, robot=robot, method=method, grid=N)
        np.testing.assert_allclose(result.duration_s, (N + 2) / N * r / V, rtol=2e-5)


def test_an_infeasible_frame_limit_is_named_with_its_frame(racer3):
    path = random_racer3_path(8)
    frame = pp.FrameLimits("ee_link", linear_acceleration=0.05)
    with pytest.raises(pp.Infeasible) as caught:
        pp.plan(path, pp.Limits(frames=[frame]), robot=racer3, start_speed=0.5, grid=40)
    err = caught.value
    assert err.frame == "ee_link" and err.limit == "linear acceleration norm"
    assert "frame 'ee_link'" in str(err) and "m/s²" in str(err)
    with pytest.raises(pp.Infeasible, match=r"start_speed = 1 1/s makes frame 'ee_link' move at .* m/s .* linear "
                                            r"speed limit 0.01 m/s; these limits allow start_speed up to"):
        pp.plan(path, pp.Limits(frames=[pp.FrameLimits("ee_link", linear_speed=0.01)]), robot=racer3, start_speed=1.0)


def test_frame_limits_need_a_robot_and_a_frame_it_has(racer3):
    path = random_racer3_path(9)
    with pytest.raises(pp.InvalidInput, match="need a robot model"):
        pp.plan(path, pp.Limits(velocity=1.0, frames=[pp.FrameLimits("ee_link", linear_speed=0.1)]))
    with pytest.raises(pp.InvalidInput, match="no frame 'tool0'.*ee_link"):
        pp.plan(path, pp.Limits(frames=[pp.FrameLimits("tool0", linear_speed=0.1)]), robot=racer3)


def model_speed(robot, samples, frame: str) -> np.ndarray:
    """The frame's chord speeds [m/s] between samples by Pinocchio's own forward kinematics of the model
    configurations of the sampled angles (robot.configuration), not through pathpacer's frame kinematics."""
    import pinocchio
    model, data = robot.model, robot.model.createData()
    frame_id = model.getFrameId(frame)
    positions = []
    for q in robot.configuration(samples.q):
        pinocchio.framesForwardKinematics(model, data, q)
        positions.append(data.oMf[frame_id].translation.copy())
    return np.linalg.norm(np.diff(positions, axis=0), axis=1) / np.diff(samples.t)


def test_frame_limits_on_a_robot_with_continuous_joints_hold_by_pinocchios_own_kinematics():
    """A Kinova arm whose joints 1, 4 and 6 are continuous ((cos, sin) pairs in the model's q): the end effector's
    speed limit binds and holds (once a crash: the planned angles were handed to the model as its configuration)."""
    robot = pp.Robot.from_urdf(pp.robots.example_robot_data("kinova_description/robots/kinova.urdf"),
                               joints=[f"j2s6s200_joint_{i}" for i in range(1, 7)])
    assert robot.joint_kinds.count("continuous") == 3 and robot.model.nq == 9
    path = pp.JointPath.from_waypoints(np.array([[0.0, 2.9, 1.3, -2.0, 1.4, 0.0], [0.8, 3.2, 1.0, -1.5, 1.2, 0.5]]))
    limits = pp.Limits(acceleration=50.0, frames=[pp.FrameLimits("j2s6s200_end_effector", linear_speed=0.05)])
    speed = model_speed(robot, pp.plan(path, limits, robot=robot).sample(1e-3), "j2s6s200_end_effector")
    assert 0.05 * (1 - 1e-3) <= speed.max() <= 0.05 * (1 + 1e-3)


def test_frame_limits_hold_when_the_joints_are_planned_in_another_order_than_the_models():
    """A Panda planned with its joints in the user's order (3, 1, 2, 4, …): the hand's speed limit holds by the
    model's own kinematics (it was 22 % over, unseen by the dense check, which used the same wrong kinematics:
    the planned angles were read in the model's order)."""
    urdf = pp.robots.example_robot_data("panda_description/urdf/panda.urdf")
    robot = pp.Robot.from_urdf(urdf, joints=["panda_joint3", "panda_joint1", "panda_joint2"] +
                               [f"panda_joint{i}" for i in range(4, 8)])
    path = pp.JointPath.from_waypoints(np.array([[0.0, 0.0, -0.6, -2.2, 0.0, 1.6, 0.8],
                                                 [0.4, 0.9, -0.2, -1.6, 0.3, 1.9, 1.2]]))
    limits = pp.Limits(acceleration=10.0, frames=[pp.FrameLimits("panda_hand", linear_speed=0.2)])
    speed = model_speed(robot, pp.plan(path, limits, robot=robot).sample(1e-3), "panda_hand")
    assert 0.2 * (1 - 1e-3) <= speed.max() <= 0.2 * (1 + 1e-3)
