"""Joint limits: velocity [rad/s], acceleration [rad/s²], jerk [rad/s³], torque [N·m].

Each limit is a scalar (all joints) or one value per joint; lower bounds default to the negative
of the upper ones. ``None`` means "not imposed".
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .errors import InvalidInput

QUANTITIES = ("velocity", "acceleration", "jerk", "torque")
UNITS = {"velocity": "rad/s", "acceleration": "rad/s²", "jerk": "rad/s³", "torque": "N·m"}

ArrayLike = float | list | tuple | np.ndarray | None


@dataclass(frozen=True)
class JointBounds:
    """Resolved bounds of one quantity: ``lower`` < 0 < ``upper``, each of shape (n_joints,)."""

    name: str
    lower: np.ndarray
    upper: np.ndarray

    def ratio(self, values: np.ndarray) -> np.ndarray:
        """|value| / limit on the side of the value's sign; > 1 means exceeded. ``values``: (..., n_joints)."""
        return np.where(values >= 0, values / self.upper, values / self.lower)


@dataclass(frozen=True)
class Limits:
    """Joint limits; each a scalar or a per-joint sequence, ``min_*`` default to ``-max``.

    velocity [rad/s], acceleration [rad/s²], jerk [rad/s³], torque [N·m].
    """

    velocity: ArrayLike = None
    acceleration: ArrayLike = None
    jerk: ArrayLike = None
    torque: ArrayLike = None
    min_velocity: ArrayLike = None
    min_acceleration: ArrayLike = None
    min_jerk: ArrayLike = None
    min_torque: ArrayLike = None

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if value is not None:
                object.__setattr__(self, f.name, _as_float_array(value, f.name))
        for name in QUANTITIES:
            if getattr(self, name) is None and getattr(self, "min_" + name) is not None:
                raise InvalidInput(f"Limits: min_{name} is given without {name}; give the upper "
                                   f"bound too (the lower one alone cannot be imposed).")

    def replace(self, **changes) -> "Limits":
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return Limits(**values)

    def imposed(self) -> tuple[str, ...]:
        return tuple(name for name in QUANTITIES if getattr(self, name) is not None)

    def bounds(self, n_joints: int) -> dict[str, JointBounds]:
        """Validated bounds of every imposed quantity, broadcast to ``n_joints``."""
        out = {}
        for name in self.imposed():
            upper = _broadcast(getattr(self, name), n_joints, name)
            minimum = getattr(self, "min_" + name)
            lower = -upper if minimum is None else _broadcast(minimum, n_joints, "min_" + name)
            _check_sign(upper, name, positive=True)
            _check_sign(lower, "min_" + name, positive=False)
            out[name] = JointBounds(name, lower, upper)
        return out

    def merged_over(self, base: "Limits") -> "Limits":
        """These limits where set, ``base``'s elsewhere (used to lay user limits over a robot's own)."""
        values = {}
        for name in QUANTITIES:
            mine = getattr(self, name)
            values[name] = mine if mine is not None else getattr(base, name)
            values["min_" + name] = getattr(self, "min_" + name) if mine is not None else getattr(base, "min_" + name)
        return Limits(**values)


def _as_float_array(value, name: str) -> np.ndarray:
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise InvalidInput(f"Limits: {name} must be a number or a list of numbers, got {value!r}.") from err
    if array.ndim > 1:
        raise InvalidInput(f"Limits: {name} must be a scalar or a 1-D per-joint list, got shape {array.shape}.")
    array.setflags(write=False)
    return array


def _broadcast(array: np.ndarray, n_joints: int, name: str) -> np.ndarray:
    if array.ndim == 0:
        return np.full(n_joints, float(array))
    if array.shape[0] != n_joints:
        raise InvalidInput(f"Limits: {name} has {array.shape[0]} values but the path has {n_joints} "
                           f"joints; give one value per joint or a single number for all.")
    return array.copy()


def _check_sign(array: np.ndarray, name: str, positive: bool) -> np.ndarray:
    unit = UNITS[name.removeprefix("min_")]
    for j, value in enumerate(array):
        if not np.isfinite(value):
            raise InvalidInput(f"Limits: {name} of joint {j + 1} is {value}; give a finite number in {unit} "
                               f"(leave the limit out, None, to not impose it).")
        if positive and value <= 0:
            raise InvalidInput(f"Limits: {name} of joint {j + 1} is {value:g} {unit}; it must be > 0 "
                               f"(lower bounds go in min_{name}).")
        if not positive and value >= 0:
            raise InvalidInput(f"Limits: {name} of joint {j + 1} is {value:g} {unit}; a lower bound must be "
                               f"< 0 so that standing still is allowed.")
    return array
