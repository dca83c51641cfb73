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

    velocity [rad/s], acceleration [rad/s²], jerk [rad/s³], torque [N·m]. ``frames``: Cartesian limits of
    frame points (``FrameLimits``: speed, angular speed, velocity and acceleration), which need a robot model.
    ``extra``: further limits as limit kinds (``pathpacer.kinds.LimitKind`` instances), imposed as they are:
    the way to a limit pathpacer has no kind for (docs/adding-a-limit.md).
    """

    velocity: ArrayLike = None
    acceleration: ArrayLike = None
    jerk: ArrayLike = None
    torque: ArrayLike = None
    min_velocity: ArrayLike = None
    min_acceleration: ArrayLike = None
    min_jerk: ArrayLike = None
    min_torque: ArrayLike = None
    frames: tuple = ()
    extra: tuple = ()

    def __post_init__(self):
        from .frame_limits import FrameLimits
        from .kinds import LimitKind
        for name, kind, what in (("frames", FrameLimits, "pathpacer.FrameLimits"),
                                 ("extra", LimitKind, "limit kinds (pathpacer.kinds.LimitKind)")):
            given = getattr(self, name)
            items = (given,) if isinstance(given, kind) else given
            if not isinstance(items, (list, tuple)) or not all(isinstance(item, kind) for item in items):
                raise InvalidInput(f"Limits: {name} must be a list of {what}, got {given!r}.")
            object.__setattr__(self, name, tuple(items))
        for f in fields(self):
            value = getattr(self, f.name)
            if value is not None and f.name not in ("frames", "extra"):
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

    def bounds(self, n_joints: int, robot=None) -> dict:
        """Every imposed limit as its limit kind (``pathpacer.kinds``), by name: the joint limits, validated and
        broadcast to ``n_joints`` (JointBounds), then the frame limits on ``robot``'s model."""
        from .kinds import JOINT_KINDS, frame_kinds
        out = {}
        for name in self.imposed():
            upper = _broadcast(getattr(self, name), n_joints, name)
            minimum = getattr(self, "min_" + name)
            lower = -upper if minimum is None else _broadcast(minimum, n_joints, "min_" + name)
            _check_sign(upper, name, positive=True)
            _check_sign(lower, "min_" + name, positive=False)
            out[name] = JOINT_KINDS[name](name, lower, upper)
        if self.frames and robot is None:
            raise InvalidInput(f"Limits: frame limits (of {', '.join(repr(f.frame) for f in self.frames)}) need a "
                               f"robot model; pass robot=Robot.from_urdf(...) or a built-in robot.")
        for frame in self.frames:
            for kind in frame_kinds(frame, robot):
                if kind.name in out:
                    raise InvalidInput(f"Limits: the {kind.name} is limited twice; give each frame point's "
                                       f"limits in one FrameLimits.")
                out[kind.name] = kind
        for kind in self.extra:
            if not kind.name or kind.name in out:
                raise InvalidInput(f"Limits: an extra limit needs a name of its own, got {kind.name!r}.")
            out[kind.name] = kind
        return out

    def merged_over(self, base: "Limits") -> "Limits":
        """These limits where set, ``base``'s elsewhere (used to lay user limits over a robot's own)."""
        values = {}
        for name in QUANTITIES:
            mine = getattr(self, name)
            values[name] = mine if mine is not None else getattr(base, name)
            values["min_" + name] = getattr(self, "min_" + name) if mine is not None else getattr(base, "min_" + name)
        return Limits(**values, frames=self.frames + base.frames, extra=self.extra + base.extra)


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
