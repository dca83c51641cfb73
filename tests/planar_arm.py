"""Closed-form dynamics of the 2-DOF planar test arm (src/pathpacer/robots/planar2.urdf).

Written from the textbook Lagrangian derivation, independently of Pinocchio, so the tests can
check the robot model against it.

Geometry. Both joints rotate about +y; each link lies along its local +x. A rotation by q about
+y maps the x axis to (cos q, 0, -sin q): a positive angle turns the tip towards -z. With
q12 = q1 + q2, lc1 = l1/2, lc2 = l2/2, the centres of mass in the base frame are

    p1 = lc1 (cos q1, 0, -sin q1)
    p2 = l1 (cos q1, 0, -sin q1) + lc2 (cos q12, 0, -sin q12)

and the link angular velocities are (0, q1', 0) and (0, q1' + q2', 0), so only the inertia
about the y axis through each COM, I1 = m1 l1^2/12 and I2 = m2 l2^2/12, enters.

Kinetic energy T = 1/2 q'^T M(q) q' with

    M11 = m1 lc1^2 + I1 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2) + I2
    M12 = M21 = m2 (lc2^2 + l1 lc2 cos q2) + I2
    M22 = m2 lc2^2 + I2

Only M11 and M12 depend on q (through q2), with dM11/dq2 = -2h, dM12/dq2 = -h, where
h = m2 l1 lc2 sin q2. The Christoffel symbols c_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)
give C(q, q') q' = (-h (2 q1' q2' + q2'^2),  h q1'^2).

Potential energy, gravity g along -z: V = g (m1 z1 + m2 z2)
    = -g [ (m1 lc1 + m2 l1) sin q1 + m2 lc2 sin q12 ],
so the gravity vector dV/dq is
    g1 = -g [ (m1 lc1 + m2 l1) cos q1 + m2 lc2 cos q12 ]
    g2 = -g m2 lc2 cos q12.
At q = 0 the arm is horizontal along +x and gravity pulls the tip towards -z, i.e. in the
positive joint direction, so g(q) < 0 there: holding the arm still takes negative torques.

Equation of motion: tau = M(q) q'' + C(q, q') q' + g(q).
"""

from __future__ import annotations

import numpy as np

L1 = 0.5
L2 = 0.4
M1 = 2.0
M2 = 1.5
GRAVITY = 9.81

LC1 = L1 / 2.0
LC2 = L2 / 2.0
I1 = M1 * L1**2 / 12.0  # about the COM, axis y
I2 = M2 * L2**2 / 12.0


def mass_matrix(q) -> np.ndarray:
    """Joint-space inertia matrix M(q), shape (2, 2)."""
    q = np.asarray(q, dtype=float)
    c2 = np.cos(q[1])
    m22 = M2 * LC2**2 + I2
    m12 = M2 * (LC2**2 + L1 * LC2 * c2) + I2
    m11 = M1 * LC1**2 + I1 + M2 * (L1**2 + LC2**2 + 2.0 * L1 * LC2 * c2) + I2
    return np.array([[m11, m12], [m12, m22]])


def coriolis_vector(q, qd) -> np.ndarray:
    """Coriolis and centrifugal torques C(q, q') q', shape (2,)."""
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    h = M2 * L1 * LC2 * np.sin(q[1])
    return np.array([
        -h * (2.0 * qd[0] * qd[1] + qd[1] ** 2),
        h * qd[0] ** 2,
    ])


def gravity_vector(q) -> np.ndarray:
    """Gravity torques g(q) = dV/dq, shape (2,), gravity 9.81 m/s^2 along -z."""
    q = np.asarray(q, dtype=float)
    c1 = np.cos(q[0])
    c12 = np.cos(q[0] + q[1])
    return np.array([
        -GRAVITY * ((M1 * LC1 + M2 * L1) * c1 + M2 * LC2 * c12),
        -GRAVITY * M2 * LC2 * c12,
    ])


def inverse_dynamics(q, qd, qdd) -> np.ndarray:
    """Joint torques tau = M(q) q'' + C(q, q') q' + g(q), shape (2,)."""
    qdd = np.asarray(qdd, dtype=float)
    return mass_matrix(q) @ qdd + coriolis_vector(q, qd) + gravity_vector(q)
