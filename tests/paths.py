"""Seeded random joint paths and spline helpers shared by the tests."""

import numpy as np
from scipy.interpolate import make_interp_spline

import pathpacer as pp

RACER3_WAYPOINTS = np.array([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                             [0.8, 0.5, -0.4, 0.6, 0.5, 1.0],
                             [1.5, 0.2, 0.3, -0.5, 1.0, 2.0],
                             [2.0, 0.6, 0.1, 0.3, -0.4, 2.5]])


def random_racer3_path(seed: int, n_waypoints: int = 5) -> pp.JointPath:
    """Waypoints drawn inside the middle half of the Racer3's joint ranges (joint 6 within ±2 rad)."""
    return pp.paths.random_joint_path(pp.robots.racer3(), seed, n_waypoints)


def rest_to_rest_path(waypoints) -> pp.JointPath:
    """A quintic spline whose q' and q'' vanish at both ends (the shape that provokes the midpoint spike)."""
    Q = np.asarray(waypoints, dtype=float)
    s = np.linspace(0, 1, Q.shape[0])
    clamped = [(1, np.zeros(Q.shape[1])), (2, np.zeros(Q.shape[1]))]
    return pp.JointPath(make_interp_spline(s, Q, k=5, bc_type=(clamped, clamped)))
