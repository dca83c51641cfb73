"""What every limit kind shares: its bounds at points, the ratio of a value to them, and z caps.

A limit kind is one class in one module of this package. An instance is one imposed limit (the velocity
limit of all joints, the linear speed of one frame point, …). It knows
- ``name``, ``unit`` and the labels of its components (joints, axes, or one norm);
- its rows at a set of points: RowBlocks of coefficients of z, z', z'' (``formulations.rows``), linear in
  the profile's variables, each coupling only the points it stands at;
- for a bound on z alone (a speed), its caps z ≤ cap(s) at points (exact: ṡ is a scalar);
- its value along a motion (the dense check, ``pathpacer check``) and its bounds there, from which the
  ratio |value| / limit follows.
"""

from __future__ import annotations

import numpy as np


def ratio(values: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """|value| / limit on the side of the value's sign (0 where that side is free); > 1 means exceeded."""
    return np.where(values >= 0, values / upper, values / lower)


def norm_caps(rate: np.ndarray, limit: np.ndarray) -> np.ndarray:
    """Largest z (M,) with ‖rate‖ √z ≤ limit at M points: limit² / ‖rate‖² (inf where the rate is zero).
    ``rate`` (M, 3) a path derivative (per unit s), ``limit`` (M,)."""
    with np.errstate(divide="ignore"):
        return limit**2 / np.sum(rate**2, axis=1)


def axis_caps(rate: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Largest z (M, c) keeping each component of rate · √z within [lower, upper] (on the side of its sign):
    (bound / rate)², inf where the rate is zero or that side free."""
    side = np.where(rate >= 0, upper, -lower)
    with np.errstate(divide="ignore"):
        return (side / np.abs(rate)) ** 2
