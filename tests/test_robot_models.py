"""The bundled robot models: the planar test arm against closed-form dynamics, and the Racer3
URDF against the published figures in racer3.md."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from planar_arm import (
    L1,
    L2,
    M1,
    M2,
    coriolis_vector,
    gravity_vector,
    inverse_dynamics,
    mass_matrix,
)

ROBOTS = Path(__file__).parents[1] / "src/pathpacer/robots"
PLANAR_URDF = ROBOTS / "planar2.urdf"
RACER3_URDF = ROBOTS / "racer3.urdf"

HALF_PI = np.pi / 2

# Standard DH table of racer3.md: rows (a, alpha, d, theta offset, theta sign), theta = sign*q + offset.
RACER3_DH = [
    (0.050, -HALF_PI, 0.365, 0.0, -1.0),
    (0.270, 0.0, 0.0, -HALF_PI, 1.0),
    (0.050, -HALF_PI, 0.0, -HALF_PI, -1.0),
    (0.0, -HALF_PI, 0.306, 0.0, -1.0),
    (0.0, HALF_PI, 0.0, 0.0, -1.0),
    (0.0, 0.0, 0.080, 0.0, -1.0),
]

# racer3.md joint-limit table.
RACER3_LOWER = np.array([-2.966, -1.657, -2.704, -3.489, -2.181, -47.1])
RACER3_UPPER = np.array([2.966, 2.355, 1.570, 3.489, 2.181, 47.1])
RACER3_VELOCITY = np.array([7.679, 7.854, 8.727, 10.472, 10.472, 15.708])
RACER3_EFFORT = np.array([151.0, 178.0, 74.0, 34.0, 23.0, 18.0])


@pytest.fixture(scope="module")
def planar():
    model = pin.buildModelFromUrdf(str(PLANAR_URDF))
    return model, model.createData()


@pytest.fixture(scope="module")
def racer3():
    model = pin.buildModelFromUrdf(str(RACER3_URDF))
    return model, model.createData()


def flange_position(model, data, q) -> np.ndarray:
    pin.framesForwardKinematics(model, data, q)
    return data.oMf[model.getFrameId("ee_link")].translation.copy()


def dh_flange_position(q) -> np.ndarray:
    T = np.eye(4)
    for (a, alpha, d, offset, sign), qi in zip(RACER3_DH, q):
        theta = sign * qi + offset
        ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
        T = T @ np.array([
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ])
    return T[:3, 3]


# --- planar arm: Pinocchio agrees with the closed-form Lagrangian dynamics -----------------


def test_planar_arm_constants_match_urdf(planar):
    model, _ = planar
    assert model.nq == 2 and model.nv == 2
    masses = [model.inertias[i].mass for i in (1, 2)]
    np.testing.assert_allclose(masses, [M1, M2], rtol=0, atol=1e-12)
    assert model.jointPlacements[2].translation == pytest.approx([L1, 0.0, 0.0])
    data = model.createData()
    tip = flange_position(model, data, np.zeros(2))
    assert tip == pytest.approx([L1 + L2, 0.0, 0.0], abs=1e-12)


def test_planar_arm_positive_angle_lowers_the_tip(planar):
    model, data = planar
    tip = flange_position(model, data, np.array([HALF_PI, 0.0]))
    assert tip == pytest.approx([0.0, 0.0, -(L1 + L2)], abs=1e-12)


@pytest.mark.parametrize("seed", range(20))
def test_planar_arm_pinocchio_dynamics_match_closed_form(planar, seed):
    model, data = planar
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, 2)
    qd = rng.uniform(-3.0, 3.0, 2)
    qdd = rng.uniform(-10.0, 10.0, 2)

    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T  # crba fills the upper triangle only
    np.testing.assert_allclose(M, mass_matrix(q), rtol=0, atol=1e-10)

    g = pin.computeGeneralizedGravity(model, data, q)
    np.testing.assert_allclose(g, gravity_vector(q), rtol=0, atol=1e-10)

    cqd = pin.rnea(model, data, q, qd, np.zeros(2)) - g
    np.testing.assert_allclose(cqd, coriolis_vector(q, qd), rtol=0, atol=1e-10)

    tau = pin.rnea(model, data, q, qd, qdd)
    np.testing.assert_allclose(tau, inverse_dynamics(q, qd, qdd), rtol=0, atol=1e-10)


# --- Racer3: the URDF matches the published figures -----------------------------------------


def test_racer3_flange_is_straight_up_at_1021_mm_at_zero(racer3):
    model, data = racer3
    p = flange_position(model, data, pin.neutral(model))
    assert abs(p[2] - 1.021) < 1e-3
    assert abs(p[0]) < 1e-9 and abs(p[1]) < 1e-9


@pytest.mark.parametrize("seed", range(20))
def test_racer3_dh_table_reproduces_urdf_flange_position(racer3, seed):
    model, data = racer3
    rng = np.random.default_rng(seed)
    q = rng.uniform(RACER3_LOWER, RACER3_UPPER)
    p_urdf = flange_position(model, data, q)
    p_dh = dh_flange_position(q)
    assert np.max(np.abs(p_urdf - p_dh)) < 2e-5


def test_racer3_has_six_named_joints_with_published_limits(racer3):
    model, _ = racer3
    assert model.nq == 6 and model.nv == 6
    assert list(model.names)[1:] == [f"joint_{i}" for i in range(1, 7)]
    np.testing.assert_allclose(model.lowerPositionLimit, RACER3_LOWER, rtol=0, atol=1e-12)
    np.testing.assert_allclose(model.upperPositionLimit, RACER3_UPPER, rtol=0, atol=1e-12)
    np.testing.assert_allclose(model.velocityLimit, RACER3_VELOCITY, rtol=0, atol=1e-12)
    np.testing.assert_allclose(model.effortLimit, RACER3_EFFORT, rtol=0, atol=1e-12)


def test_racer3_moving_mass_is_22_6_kg(racer3):
    model, _ = racer3
    # inertias[0] is the universe (the fixed base_link's inertia is attached there).
    moving = sum(model.inertias[i].mass for i in range(1, model.njoints))
    assert moving == pytest.approx(22.6, abs=0.1)
