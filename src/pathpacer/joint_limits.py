"""MoveIt's ``joint_limits.yaml``: the acceleration, jerk (and velocity, effort, position) limits a URDF lacks.

The format (MoveIt 1 and 2, e.g. ``config/joint_limits.yaml`` of a ``*_moveit_config`` package)::

    joint_limits:
      panda_joint1:
        has_velocity_limits: true
        max_velocity: 2.175          # [rad/s] (prismatic: m/s)
        has_acceleration_limits: true
        max_acceleration: 15.0       # [rad/s²]
        has_jerk_limits: true
        max_jerk: 7500.0             # [rad/s³]
        has_effort_limits: true
        max_effort: 87.0             # [N·m] (prismatic: N)
        has_position_limits: true    # optional (MoveIt 2)
        min_position: -2.8973
        max_position: 2.8973

A value counts only where its ``has_*_limits`` flag is true, as in MoveIt; it then overrides the URDF's.
``default_velocity_scaling_factor`` and ``default_acceleration_scaling_factor`` are MoveIt's defaults for
motion requests, not limits: pathpacer ignores them (use shares such as ``--max-acceleration 80%``).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import InvalidInput

#: file key → the quantity it limits in pathpacer
FILE_KEYS = {"velocity": "velocity", "acceleration": "acceleration", "jerk": "jerk", "effort": "torque"}
_JOINT_KEYS = tuple(f"max_{name}" for name in FILE_KEYS) + tuple(f"has_{name}_limits" for name in FILE_KEYS) + (
    "has_position_limits", "min_position", "max_position", "angle_wraparound")
_TOP_KEYS = ("joint_limits", "default_velocity_scaling_factor", "default_acceleration_scaling_factor", "cartesian_limits")


@dataclass(frozen=True)
class JointLimitsFile:
    """Per joint name, the limits the file sets: ``values[quantity][name]`` (velocity, acceleration, jerk,
    torque) and ``positions[name]`` = (min, max); ``notes`` on what was ignored."""

    source: str
    values: dict[str, dict[str, float]] = field(default_factory=dict)
    positions: dict[str, tuple[float, float]] = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    @property
    def joint_names(self) -> set[str]:
        return set(self.positions).union(*self.values.values())

    def per_joint(self, quantity: str, joint_names, base=None) -> np.ndarray | None:
        """``quantity``'s limit for ``joint_names`` (n,): the file's value where it has one, ``base``'s (n,)
        elsewhere (inf: unset); None if neither has any."""
        given = self.values.get(quantity, {})
        n = len(joint_names)
        base = np.full(n, np.inf) if base is None else np.asarray(base, dtype=float)
        out = np.array([given.get(name, base[j]) for j, name in enumerate(joint_names)], dtype=float)
        return None if np.all(np.isinf(out)) else out


def _yaml_load(path: Path):
    import yaml
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as err:
        raise InvalidInput(f"joint limits {path}: not valid YAML: {err}") from err


def read_joint_limits(source) -> JointLimitsFile:
    """Read a MoveIt ``joint_limits.yaml`` (a path) or its content already parsed (a mapping)."""
    if isinstance(source, JointLimitsFile):
        return source
    if isinstance(source, Mapping):
        data, label = source, "joint_limits"
    else:
        path = Path(os.fspath(source))
        if not path.is_file():
            raise InvalidInput(f"joint limits: no file at {str(path)!r}; give the path of a MoveIt "
                               f"joint_limits.yaml.")
        data, label = _yaml_load(path), str(path)
    if not isinstance(data, Mapping) or not isinstance(data.get("joint_limits"), Mapping):
        raise InvalidInput(f"{label}: a MoveIt joint_limits.yaml has a mapping 'joint_limits:' of joint names, "
                           f"each with has_velocity_limits, max_velocity, has_acceleration_limits, "
                           f"max_acceleration, ...; found {type(data).__name__} without it.")
    notes = []
    unknown = [key for key in data if key not in _TOP_KEYS]
    if unknown:
        raise InvalidInput(f"{label}: unknown key(s) {', '.join(map(str, unknown))}; a joint_limits.yaml has "
                           f"{', '.join(_TOP_KEYS)}.")
    scaling = [key for key in data if key.startswith("default_")]
    if scaling:
        notes.append(f"{label}: {', '.join(scaling)} ignored (MoveIt's defaults for motion requests, not limits; "
                     f"give shares such as --max-velocity 80% instead).")
    values = {quantity: {} for quantity in FILE_KEYS.values()}
    positions = {}
    for joint, entry in data["joint_limits"].items():
        where = f"{label}: joint_limits.{joint}"
        if not isinstance(entry, Mapping):
            raise InvalidInput(f"{where} must be a mapping (has_velocity_limits: true, max_velocity: ...), got "
                               f"{entry!r}.")
        bad = [key for key in entry if key not in _JOINT_KEYS]
        if bad:
            raise InvalidInput(f"{where}: unknown key(s) {', '.join(map(str, bad))}; expected has_<q>_limits and "
                               f"max_<q> for q in velocity, acceleration, jerk, effort, and has_position_limits, "
                               f"min_position, max_position.")
        for name, quantity in FILE_KEYS.items():
            flag, key = f"has_{name}_limits", f"max_{name}"
            enabled = _flag(entry.get(flag, False), f"{where}.{flag}")
            if enabled:
                if key not in entry:
                    raise InvalidInput(f"{where}: {flag} is true but {key} is missing; give {key} or set {flag} "
                                       f"to false.")
                values[quantity][str(joint)] = _positive(entry[key], f"{where}.{key}")
            elif entry.get(key) not in (None, 0, 0.0):
                notes.append(f"{where}.{key} = {entry[key]} ignored: {flag} is not true.")
        if _flag(entry.get("has_position_limits", False), f"{where}.has_position_limits"):
            low, high = (_number(entry.get(k), f"{where}.{k}") for k in ("min_position", "max_position"))
            if not low < high:
                raise InvalidInput(f"{where}: min_position {low:g} must be below max_position {high:g}.")
            positions[str(joint)] = (low, high)
    return JointLimitsFile(label, values, positions, tuple(notes))


def _flag(value, key: str) -> bool:
    if isinstance(value, bool):
        return value
    raise InvalidInput(f"{key} must be true or false, got {value!r}.")


def _number(value, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
        raise InvalidInput(f"{key} must be a finite number, got {value!r}.")
    return float(value)


def _positive(value, key: str) -> float:
    number = _number(value, key)
    if number <= 0:
        raise InvalidInput(f"{key} must be > 0, got {value!r}; set its has_*_limits flag to false to leave the "
                           f"limit out.")
    return number
