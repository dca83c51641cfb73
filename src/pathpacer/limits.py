"""Joint limits: velocity [rad/s], acceleration [rad/s²], jerk [rad/s³], torque [N·m] (prismatic joints: m/s,
m/s², m/s³, N).

Each limit is a scalar (all joints) or one value per joint; lower bounds default to the negative
of the upper ones. ``None`` means "not imposed"; inside a per-joint list, ``None`` or ``inf`` leaves that
joint's limit unset while the others hold.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .errors import InvalidInput

QUANTITIES = ("velocity", "acceleration", "jerk", "torque")
#: joint kinds: a continuous joint is a revolute one without a range
JOINT_KINDS = ("revolute", "continuous", "prismatic")
_ANGULAR = {"position": "rad", "velocity": "rad/s", "acceleration": "rad/s²", "jerk": "rad/s³", "torque": "N·m"}
_LINEAR = {"position": "m", "velocity": "m/s", "acceleration": "m/s²", "jerk": "m/s³", "torque": "N"}
#: units of a revolute joint's quantities (``unit`` gives any joint's)
UNITS = {name: _ANGULAR[name] for name in QUANTITIES}


def unit(quantity: str, kind: str | None = "revolute") -> str:
    """The SI unit of ``quantity`` (position, velocity, acceleration, jerk, torque) for a joint of ``kind``
    (revolute, continuous, prismatic; None: revolute): rad … N·m, or m … N for a prismatic joint."""
    return (_LINEAR if kind == "prismatic" else _ANGULAR)[quantity.removeprefix("min_")]


def units(quantity: str, kinds=None) -> str:
    """The unit of ``quantity`` for a set of joints: one unit, or both joined ("rad/s or m/s") when they differ."""
    found = dict.fromkeys(unit(quantity, kind) for kind in (kinds or (None,)))
    return " or ".join(found)

ArrayLike = float | list | tuple | np.ndarray | None


@dataclass(frozen=True)
class JointBounds:
    """Resolved bounds of one quantity: ``lower`` < 0 < ``upper``, each of shape (n_joints,); ±inf where a joint's
    limit is unset. ``kinds`` (n_joints,) the joints' kinds (revolute, continuous, prismatic) for their units."""

    name: str
    lower: np.ndarray
    upper: np.ndarray
    kinds: tuple[str, ...] | None = None
    joint_names: tuple[str, ...] | None = None

    def ratio(self, values: np.ndarray) -> np.ndarray:
        """|value| / limit on the side of the value's sign; > 1 means exceeded. ``values``: (..., n_joints)."""
        return np.where(values >= 0, values / self.upper, values / self.lower)

    def unit(self, joint: int) -> str:
        """The unit of this quantity for joint ``joint`` (0-based)."""
        return unit(self.name, self.kinds[joint] if self.kinds else None)

    def label(self, joint: int) -> str:
        """"joint 3 (panda_joint3)" for joint ``joint`` (0-based)."""
        return joint_label(joint, self.joint_names)

    @property
    def unset(self) -> np.ndarray:
        """The joints (0-based) whose limit is unset (infinite on both sides)."""
        return np.flatnonzero(np.isinf(self.upper) & np.isinf(self.lower))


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

    def bounds(self, n_joints: int, kinds=None, joint_names=None, robot=None) -> dict:
        """Every imposed limit as its limit kind (``pathpacer.kinds``), by name: the joint limits, validated and
        broadcast to ``n_joints`` (JointBounds; a quantity unset for every joint is left out; ``kinds`` and
        ``joint_names`` (n_joints,) name units and joints in messages), then the frame limits on ``robot``'s
        model, then the ``extra`` ones."""
        from .kinds import JOINT_KINDS, frame_kinds
        out = {}
        kinds = tuple(kinds) if kinds is not None else None
        for name in self.imposed():
            upper = _broadcast(getattr(self, name), n_joints, name)
            minimum = getattr(self, "min_" + name)
            lower = -upper if minimum is None else _broadcast(minimum, n_joints, "min_" + name)
            _check_sign(upper, name, positive=True, kinds=kinds, joint_names=joint_names)
            _check_sign(lower, "min_" + name, positive=False, kinds=kinds, joint_names=joint_names)
            lower = np.where(np.isinf(upper), -np.inf, lower)  # an unset joint has no lower bound either
            if np.all(np.isinf(upper)):
                continue
            out[name] = JOINT_KINDS[name](name, lower, upper, kinds, None if joint_names is None else tuple(joint_names))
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

    def scaled(self, share, quantity: str) -> "Limits":
        """These limits with ``quantity`` (both sides) multiplied by ``share`` (a number or one per joint,
        e.g. 0.8 for 80 %); an unset joint stays unset."""
        upper = getattr(self, quantity)
        if upper is None:
            raise InvalidInput(f"Limits: there is no {quantity} limit to take a share of; give the limit itself.")
        share = np.asarray(share, dtype=float)
        lower = getattr(self, "min_" + quantity)
        return self.replace(**{quantity: upper * share, "min_" + quantity: None if lower is None else lower * share})

    def merged_over(self, base: "Limits") -> "Limits":
        """These limits where set, ``base``'s elsewhere (used to lay user limits over a robot's own)."""
        values = {}
        for name in QUANTITIES:
            mine = getattr(self, name)
            values[name] = mine if mine is not None else getattr(base, name)
            values["min_" + name] = getattr(self, "min_" + name) if mine is not None else getattr(base, "min_" + name)
        return Limits(**values, frames=self.frames + base.frames, extra=self.extra + base.extra)


def _as_float_array(value, name: str) -> np.ndarray:
    if isinstance(value, np.ndarray) and value.dtype == float and value.ndim <= 1 and not value.flags.writeable:
        return value  # another Limits' own (read-only) array: nothing to convert or check again
    if isinstance(value, (list, tuple)):  # None in a per-joint list: that joint's limit is unset
        value = [(-np.inf if name.startswith("min_") else np.inf) if v is None else v for v in value]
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


def against(value: float, bound: float, unit: str) -> str:
    """``10.47 rad/s against the lower limit 10.47 rad/s``: magnitudes, with the side of the limit."""
    side = "upper" if value >= 0 else "lower"
    return f"{abs(value):.6g} {unit} against the {side} limit {abs(bound):.6g} {unit}"


def joint_label(j: int, joint_names=None) -> str:
    """"joint 3 (panda_joint3)" for 0-based ``j``, or "joint 3" without names (or when the name says no more)."""
    name = joint_names[j] if joint_names is not None and j < len(joint_names) else None
    return f"joint {j + 1}" if not name or name == f"joint_{j + 1}" else f"joint {j + 1} ({name})"


def _check_sign(array: np.ndarray, name: str, positive: bool, kinds=None, joint_names=None) -> np.ndarray:
    if np.all(array > 0) if positive else np.all(array < 0):  # every joint's limit set and of its sign (or inf)
        return array
    for j, value in enumerate(array):
        symbol = unit(name, kinds[j] if kinds else None)
        label = joint_label(j, joint_names)
        if np.isnan(value):
            raise InvalidInput(f"Limits: {name} of {label} is nan; give a number in {symbol} (None or inf in "
                               f"a per-joint list leaves that joint's limit unset).")
        if np.isinf(value) and (value > 0) == positive:
            continue  # that joint's limit is unset
        if positive and value <= 0:
            raise InvalidInput(f"Limits: {name} of {label} is {value:g} {symbol}; it must be > 0 "
                               f"(lower bounds go in min_{name}; None or inf leaves it unset).")
        if not positive and value >= 0:
            raise InvalidInput(f"Limits: {name} of {label} is {value:g} {symbol}; a lower bound must be "
                               f"< 0 so that standing still is allowed.")
    return array
