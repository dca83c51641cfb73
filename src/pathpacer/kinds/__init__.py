"""Limit kinds, one module each (``base.py`` says what a kind holds), and the registry of them.

``JOINT_KINDS``: the joint limits by their ``Limits`` field (velocity, acceleration, jerk, torque);
``FRAME_KINDS``: the frame limits by their ``FrameLimits`` field. ``resolve`` turns both into the dict of
imposed limits, in this order, that rows, the dense check, diagnosis, plots and ``pathpacer check`` iterate
over. Adding a kind: docs/adding-a-limit.md.
"""

from __future__ import annotations

from .base import (AtPoints, LimitKind, Motion, Spelling, axis_caps, combined_caps, norm_caps, ratio,
                   require_path_parameter)
from .frame import AXES, PathBound
from .frame_acceleration import FrameAcceleration
from .frame_acceleration_axes import FrameAccelerationAxes
from .frame_jerk_axes import FrameJerkAxes
from .frame_speed import FrameAngularSpeed, FrameSpeed
from .frame_velocity import FrameVelocity
from .joint_acceleration import JointAcceleration
from .joint_jerk import JointJerk
from .joint_torque import JointTorque
from .joint_velocity import JointVelocity

JOINT_KINDS = {"velocity": JointVelocity, "acceleration": JointAcceleration, "jerk": JointJerk,
               "torque": JointTorque}
FRAME_KINDS = {kind.field: kind for kind in (FrameSpeed, FrameAngularSpeed, FrameVelocity, FrameAcceleration,
                                             FrameAccelerationAxes, FrameJerkAxes)}


def as_kinds(bounds: dict) -> dict:
    """``bounds`` with any plain ``limits.JointBounds`` of a joint quantity made its limit kind (same fields)."""
    from dataclasses import fields

    from ..limits import JointBounds
    out = {}
    for name, limit in bounds.items():
        kind = JOINT_KINDS.get(name)
        if kind is not None and isinstance(limit, JointBounds) and not isinstance(limit, kind):
            limit = kind(**{f.name: getattr(limit, f.name) for f in fields(JointBounds)})
        out[name] = limit
    return out


def is_joint_limit(name: str, limit) -> bool:
    """True for one of the four joint limits under its own name (what the compiled check and the joint panels
    know)."""
    return type(limit) is JOINT_KINDS.get(name)


def frame_kinds(limits, robot) -> list:
    """The kinds of one ``FrameLimits`` on ``robot``, sharing one FrameKinematics."""
    from ..frame_kinematics import FrameKinematics
    derivatives = max(FRAME_KINDS[field].derivatives for field in limits.imposed())
    kinematics = FrameKinematics(robot, limits.frame, limits.point, derivatives)
    out = []
    for field in limits.imposed():
        kind = FRAME_KINDS[field](kinematics, None)
        lower = getattr(limits, "min_" + field, None)
        kind.bound = PathBound(f"{kind.quantity} of {kind.where}", kind.unit, kind.components,
                               getattr(limits, field), lower)
        out.append(kind)
    return out


__all__ = ["as_kinds", "is_joint_limit", "LimitKind", "AtPoints", "Motion", "Spelling", "axis_caps", "combined_caps",
           "norm_caps", "ratio", "JOINT_KINDS", "FRAME_KINDS", "frame_kinds", "AXES", "PathBound",
           "JointVelocity", "JointAcceleration", "JointJerk", "JointTorque", "FrameSpeed", "FrameAngularSpeed",
           "FrameVelocity", "FrameAcceleration", "FrameAccelerationAxes", "FrameJerkAxes"]
