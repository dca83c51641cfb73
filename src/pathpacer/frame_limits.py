"""Cartesian limits of one point of a robot frame: speed, angular speed, velocity and acceleration per axis,
acceleration norm. Each is a number or a function of the path parameter s (a speed that varies along the
path); axes are the robot base's.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Callable

import numpy as np

from .errors import InvalidInput

AXES = ("x", "y", "z")

LimitValue = float | Callable | None


@dataclass(frozen=True)
class FrameLimits:
    """Limits on the point ``point`` [m] (in the frame's own axes; default its origin) of frame ``frame``.

    linear_speed [m/s]: ‖v‖ of the point. angular_speed [rad/s]: ‖ω‖ of the frame.
    linear_velocity [m/s]: each axis of v within [min_linear_velocity, linear_velocity] (a number for all
    three axes, three numbers, inf for an axis left free; the lower bounds default to the negatives).
    linear_acceleration [m/s²]: ‖a‖ of the point (a = p̈, the classical acceleration, gravity not included).
    linear_acceleration_axes [m/s²]: each axis of a within [min_linear_acceleration_axes,
    linear_acceleration_axes].
    Each limit may be a function of s instead: called with an array s (M,) of path parameters in [0, 1], it
    returns (M,) values (or (M, 3) for the per-axis limits).
    """

    frame: str
    linear_speed: LimitValue = None
    angular_speed: LimitValue = None
    linear_velocity: LimitValue = None
    linear_acceleration: LimitValue = None
    linear_acceleration_axes: LimitValue = None
    point: tuple = (0.0, 0.0, 0.0)
    min_linear_velocity: LimitValue = None
    min_linear_acceleration_axes: LimitValue = None

    def __post_init__(self):
        if not isinstance(self.frame, str) or not self.frame:
            raise InvalidInput(f"FrameLimits: frame must be the name of a frame of the robot model, got "
                               f"{self.frame!r}.")
        for name, lower in (("linear_velocity", "min_linear_velocity"),
                            ("linear_acceleration_axes", "min_linear_acceleration_axes")):
            if getattr(self, name) is None and getattr(self, lower) is not None:
                raise InvalidInput(f"FrameLimits of {self.frame!r}: {lower} is given without {name}; give the "
                                   f"upper bounds too.")
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name not in ("frame", "point") and value is not None and not callable(value):
                object.__setattr__(self, f.name, _frozen(value, f.name, self.frame))
        if not self.imposed():
            raise InvalidInput(f"FrameLimits of {self.frame!r}: no limit is given; set linear_speed [m/s], "
                               f"angular_speed [rad/s], linear_velocity [m/s], linear_acceleration [m/s²] or "
                               f"linear_acceleration_axes [m/s²].")

    def imposed(self) -> tuple[str, ...]:
        return tuple(name for name in ("linear_speed", "angular_speed", "linear_velocity", "linear_acceleration",
                                       "linear_acceleration_axes") if getattr(self, name) is not None)


def _frozen(value, name: str, frame: str) -> np.ndarray:
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise InvalidInput(f"FrameLimits of {frame!r}: {name} must be a number, three numbers (one per axis) or "
                           f"a function of s, got {value!r}.") from err
    per_axis = name in ("linear_velocity", "min_linear_velocity", "linear_acceleration_axes",
                        "min_linear_acceleration_axes")
    if array.shape not in ((), (3,)) or (array.shape == (3,) and not per_axis):
        raise InvalidInput(f"FrameLimits of {frame!r}: {name} must be " +
                           ("a number or three numbers (x, y, z)" if per_axis else "a single number") +
                           f", got shape {array.shape}.")
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class PathBound:
    """One limit of a frame along the path: its upper and lower bounds at any s, validated where evaluated.

    ``upper`` and ``lower``: numbers, (c,) arrays, or functions of s; ``components`` c values each (1 for a
    norm, 3 for axes); ``lower`` None for a norm (bounded by 0 below)."""

    what: str          # e.g. "linear speed of frame 'tool0'"
    unit: str
    components: int
    upper: object
    lower: object = None

    def at(self, s) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) (M, c) at ``s`` (M,): upper > 0 > lower (inf where an axis is free; a norm's lower
        bound is −inf: a norm is never negative)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        upper = self._checked(self._evaluate(self.upper, s, ""), s, "upper", 1.0)
        if self.lower is not None:
            lower = self._checked(self._evaluate(self.lower, s, "lower bound of the "), s, "lower", -1.0)
        else:
            lower = -upper if self.components > 1 else np.full_like(upper, -np.inf)
        return lower, upper

    def _checked(self, values, s, side: str, sign: float) -> np.ndarray:
        bad = ~(sign * values > 0)  # NaN too
        if bad.any():
            i, j = np.argwhere(bad)[0]
            axis = f" along {AXES[j]}" if self.components == 3 else ""
            raise InvalidInput(f"frame limits: the {side} bound of the {self.what}{axis} is {values[i, j]:g} "
                               f"{self.unit} at s = {s[i]:.4g}; it must be {'> 0' if sign > 0 else '< 0'} so that "
                               f"standing still is allowed (inf leaves an axis free).")
        return values

    def _evaluate(self, value, s, label) -> np.ndarray:
        shape = (s.size, self.components)
        if callable(value):
            try:
                out = np.asarray(value(s), dtype=float)
            except Exception as err:  # noqa: BLE001 — the user's function: say whose it was
                raise InvalidInput(f"frame limits: the {label}{self.what}, a function of s, failed on an array "
                                   f"of {s.size} path parameters: {err!r}; it must take an array s and "
                                   f"return one value per s.") from err
            if out.ndim == 1 and out.size == s.size:
                out = out[:, None]
            try:
                return np.broadcast_to(out, shape).astype(float)
            except ValueError as err:
                raise InvalidInput(f"frame limits: the {label}{self.what}, a function of s, returned shape "
                                   f"{out.shape} for {s.size} values of s; return ({s.size},)" +
                                   (f" or ({s.size}, 3)" if self.components == 3 else "") + ".") from err
        return np.broadcast_to(np.asarray(value, dtype=float), shape).astype(float)


class PathTable:
    """A limit that varies along the path, as a job file gives it: piecewise linear through the points
    (s_i, value_i), constant beyond the first and last."""

    def __init__(self, s, values):
        self.s, self.values = np.asarray(s, dtype=float), np.asarray(values, dtype=float)

    def __call__(self, s):
        return np.interp(s, self.s, self.values)

    def plain(self) -> dict:
        return {"s": self.s.tolist(), "value": self.values.tolist()}

    def __eq__(self, other) -> bool:
        return isinstance(other, PathTable) and np.array_equal(self.s, other.s) and \
            np.array_equal(self.values, other.values)

    __hash__ = None
