"""Cartesian limits of one point of a robot frame (``FrameLimits``), one field per frame limit kind of the
registry (``kinds.FRAME_KINDS``: speed, angular speed, velocity and acceleration per axis, acceleration norm).
Each is a number or a function of the path parameter s (a speed that varies along the path); axes are the
robot base's.
"""

from __future__ import annotations

from dataclasses import field, make_dataclass
from typing import Callable

import numpy as np

from .errors import InvalidInput
from .kinds import AXES, FRAME_KINDS, PathBound  # noqa: F401  (frame_limits.AXES, .PathBound, as before)

LimitValue = float | Callable | None
#: the per-axis kinds' fields, each with its lower bounds in min_<field>
_PER_AXIS = tuple(name for name, kind in FRAME_KINDS.items() if kind.axes)


def _post_init(self):
    if not isinstance(self.frame, str) or not self.frame:
        raise InvalidInput(f"FrameLimits: frame must be the name of a frame of the robot model, got "
                           f"{self.frame!r}.")
    for name in _PER_AXIS:
        if getattr(self, name) is None and getattr(self, "min_" + name) is not None:
            raise InvalidInput(f"FrameLimits of {self.frame!r}: min_{name} is given without {name}; give the "
                               f"upper bounds too.")
    for name in (*FRAME_KINDS, *(f"min_{name}" for name in _PER_AXIS)):
        value = getattr(self, name)
        if value is not None and not callable(value):
            object.__setattr__(self, name, _frozen(value, name, self.frame))
    if not self.imposed():
        given = ", ".join(f"{name} [{kind.unit}]" for name, kind in FRAME_KINDS.items())
        raise InvalidInput(f"FrameLimits of {self.frame!r}: no limit is given; set one of {given}.")


def _imposed(self) -> tuple[str, ...]:
    """The fields (kinds) given, in the registry's order."""
    return tuple(name for name in FRAME_KINDS if getattr(self, name) is not None)


def _docstring() -> str:
    limits = "\n    ".join(f"{name} [{kind.unit}]: {kind.doc}." for name, kind in FRAME_KINDS.items())
    return f"""Limits on the point ``point`` [m] (in the frame's own axes; default its origin) of frame ``frame``.

    {limits}
    Each limit may be a function of s instead: called with an array s (M,) of path parameters in [0, 1], it
    returns (M,) values (or (M, 3) for the per-axis limits). The fields are the frame limit kinds'
    (``kinds.FRAME_KINDS``, docs/adding-a-limit.md).
    """


#: FrameLimits(frame, linear_speed=None, angular_speed=None, linear_velocity=None, linear_acceleration=None,
#: linear_acceleration_axes=None, point=(0, 0, 0), min_linear_velocity=None, min_linear_acceleration_axes=None):
#: a frozen dataclass whose limit fields are the registry's
FrameLimits = make_dataclass(
    "FrameLimits",
    [("frame", str), *((name, LimitValue, field(default=None)) for name in FRAME_KINDS),
     ("point", tuple, field(default=(0.0, 0.0, 0.0))),
     *((f"min_{name}", LimitValue, field(default=None)) for name in _PER_AXIS)],
    frozen=True, namespace={"__post_init__": _post_init, "imposed": _imposed, "__doc__": _docstring(),
                            "__module__": __name__})


def _frozen(value, name: str, frame: str) -> np.ndarray:
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise InvalidInput(f"FrameLimits of {frame!r}: {name} must be a number, three numbers (one per axis) or "
                           f"a function of s, got {value!r}.") from err
    per_axis = name.removeprefix("min_") in _PER_AXIS
    if array.shape not in ((), (3,)) or (array.shape == (3,) and not per_axis):
        raise InvalidInput(f"FrameLimits of {frame!r}: {name} must be " +
                           ("a number or three numbers (x, y, z)" if per_axis else "a single number") +
                           f", got shape {array.shape}.")
    array.setflags(write=False)
    return array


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
