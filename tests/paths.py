"""Seeded random joint paths and spline helpers shared by the tests."""

import numpy as np
from scipy.interpolate import make_interp_spline

import pathpacer as pp

RACER3_WAYPOINTS = np.array([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                             [0.8, 0.5, -0.4, 0.6, 0.5, 1.0],
                             [1.5, 0.2, 0.3, -0.5, 1.0, 2.0],
                             [2.0, 0.6, 0.1, 0.3, -0.4, 2.5]])


def random_racer3_path(seed: int, n_waypoints: int = 5) -> pp.JointPath:
    """Waypoints drawn inside the middle half of the Racer3's joint ranges."""
    robot = pp.robots.racer3()
    rng = np.random.default_rng(seed)
    middle = 0.5 * (robot.position_lower + robot.position_upper)
    half = 0.25 * (robot.position_upper - robot.position_lower)
    half[5] = 2.0  # joint 6 has ±47 rad of range: keep its moves arm-sized
    return pp.JointPath.from_waypoints(middle + half * rng.uniform(-1, 1, size=(n_waypoints, 6)))


def rest_to_rest_path(waypoints) -> pp.JointPath:
    """A quintic spline whose q' and q'' vanish at both ends (the shape that provokes the midpoint spike)."""
    Q = np.asarray(waypoints, dtype=float)
    s = np.linspace(0, 1, Q.shape[0])
    clamped = [(1, np.zeros(Q.shape[1])), (2, np.zeros(Q.shape[1]))]
    return pp.JointPath(make_interp_spline(s, Q, k=5, bc_type=(clamped, clamped)))
