"""τ = a z' + b z + c + d √z against two independent routes: closed-form 2-DOF dynamics and RNEA on a sampled motion."""

import numpy as np
import pytest
from planar_arm import coriolis_vector, gravity_vector, mass_matrix
from paths import RACER3_WAYPOINTS, random_racer3_path

import pathpacer as pp


def test_planar_arm_coefficients_match_the_closed_form_dynamics():
    robot = pp.robots.planar2()
    path = pp.JointPath.from_waypoints([[0.2, -0.4], [1.0, 0.3], [0.1, 1.2], [-0.6, 0.5]])
    samples = path.evaluate(np.linspace(0, 1, 37))
    dyn = robot.project(samples)
    for i in range(samples.s.size):
        q, dq, ddq = samples.q[i], samples.dq[i], samples.ddq[i]
        M = mass_matrix(q)
        np.testing.assert_allclose(dyn.a[i], 0.5 * M @ dq, atol=1e-10)
        np.testing.assert_allclose(dyn.b[i], M @ ddq + coriolis_vector(q, dq), atol=1e-10)
        np.testing.assert_allclose(dyn.c[i], gravity_vector(q), atol=1e-10)
        np.testing.assert_allclose(dyn.d[i], 0.0)


def test_coulomb_and_viscous_friction_enter_c_and_d_with_the_sign_of_the_path_direction():
    robot = pp.robots.planar2().with_friction(coulomb=[1.5, 0.5], viscous=[0.7, 0.2])
    path = pp.JointPath.from_waypoints([[0.2, 0.4], [1.0, -0.3]])
    samples = path.evaluate(np.array([0.3]))
    dyn = robot.project(samples)
    np.testing.assert_allclose(dyn.c[0], gravity_vector(samples.q[0]) + [1.5, -0.5], atol=1e-10)
    np.testing.assert_allclose(dyn.d[0], [0.7, 0.2] * samples.dq[0], atol=1e-12)


@pytest.mark.parametrize("seed", [0, 1])
def test_projected_torque_equals_inverse_dynamics_on_the_sampled_trajectory(seed):
    robot = pp.robots.racer3()  # with its Coulomb and viscous friction
    path = random_racer3_path(seed) if seed else pp.JointPath.from_waypoints(RACER3_WAYPOINTS)
    result = pp.plan(path, robot=robot, grid=60)
    traj = result.sample(0.002)
    z = (traj.qd[:, 0] / path.evaluate(traj.s).dq[:, 0]) ** 2  # one route to ṡ²: from the samples
    speed, accel = result.trajectory.profile.at_time(traj.t)[1:3]
    np.testing.assert_allclose(z[5:-5], speed[5:-5] ** 2, rtol=1e-8)
    projected = robot.project(path.evaluate(traj.s)).torque(speed**2, 2 * accel)
    np.testing.assert_allclose(projected, traj.tau, atol=1e-8 * np.abs(traj.tau).max())
