"""A URDF as pathpacer plans it: the chosen joints, the rest locked, with Pinocchio's reduced models.

``load_urdf`` builds the whole model (mimic joints modelled where the installed Pinocchio can), locks every
joint that is not planned at a given or default position (``pinocchio.buildReducedModel``: a locked joint's
links stay in the model as fixed bodies, so their weight still loads the planned joints), and reads each
planned joint's URDF limits, leaving a limit unset (inf) where the file gives 0, nothing, or a non-finite value.
"""

from __future__ import annotations

import difflib
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio

from .errors import InvalidInput
from .limits import unit

#: Pinocchio joint models by the kind pathpacer plans them as (continuous: a (cos, sin) pair in the model)
_KINDS = {"JointModelRX": "revolute", "JointModelRY": "revolute", "JointModelRZ": "revolute",
          "JointModelRevoluteUnaligned": "revolute",
          "JointModelRUBX": "continuous", "JointModelRUBY": "continuous", "JointModelRUBZ": "continuous",
          "JointModelRevoluteUnboundedUnaligned": "continuous",
          "JointModelPX": "prismatic", "JointModelPY": "prismatic", "JointModelPZ": "prismatic",
          "JointModelPrismaticUnaligned": "prismatic", "JointModelMimic": "mimic"}


def joint_kind(joint_model) -> str:
    """revolute, continuous, prismatic, mimic (a follower modelled by Pinocchio), or other (several DOF)."""
    return _KINDS.get(joint_model.shortname(), "other")


@dataclass(frozen=True)
class LockedJoint:
    """A joint held still at ``position`` [rad, or m if prismatic]; ``reason`` says why it is locked."""

    name: str
    kind: str
    position: float
    reason: str = "not planned"

    def describe(self) -> str:
        where = "" if self.kind == "other" else f" = {self.position:.6g} {unit('position', self.kind)}"
        return f"{self.name}{where}" + ("" if self.reason == "not planned" else f" ({self.reason})")


@dataclass(frozen=True)
class MimicJoint:
    """A URDF mimic joint: q = ``multiplier`` q_leader + ``offset``; ``modelled`` if Pinocchio makes it follow."""

    name: str
    leader: str
    multiplier: float
    offset: float
    modelled: bool


@dataclass(frozen=True)
class LoadedUrdf:
    """The planned model and what was read: planned joints' names, kinds and URDF limits (inf: unset)."""

    model: pinocchio.Model
    joint_names: tuple[str, ...]
    kinds: tuple[str, ...]
    velocity: np.ndarray
    effort: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    locked: tuple[LockedJoint, ...]
    mimic: tuple[MimicJoint, ...]
    notes: tuple[str, ...]


def read_mimic_tags(path: Path) -> dict[str, tuple[str, float, float]]:
    """follower → (leader, multiplier, offset) of every ``<mimic>`` in the URDF."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError):
        return {}
    out = {}
    for joint in root.iter("joint"):
        tag = joint.find("mimic")
        if tag is not None and tag.get("joint"):
            out[joint.get("name")] = (tag.get("joint"), float(tag.get("multiplier", 1.0)), float(tag.get("offset", 0.0)))
    return out


def _build(path: Path):
    """The whole model, mimic joints modelled if this Pinocchio can; (model, modelled, note)."""
    try:
        return pinocchio.buildModelFromUrdf(str(path), mimic=True), True, ""
    except TypeError:  # a Pinocchio without mimic joints
        note = f"Pinocchio {pinocchio.__version__} does not model mimic joints"
    except (RuntimeError, ValueError) as err:
        note = f"Pinocchio could not model the mimic joints of {path.name} ({err})"
    try:
        return pinocchio.buildModelFromUrdf(str(path)), False, note
    except (RuntimeError, ValueError) as err:
        raise InvalidInput(f"Robot.from_urdf: {path} is not a URDF Pinocchio can read: {err}") from err


def _suggest(name: str, known) -> str:
    close = difflib.get_close_matches(name, list(known), n=3)
    return f" (did you mean {', '.join(close)}?)" if close else ""


def load_urdf(urdf_path, joints=None, locked=None) -> LoadedUrdf:
    """The URDF's model with ``joints`` (names, in the order given; default every 1-DOF joint) planned and
    every other joint locked at ``locked[name]`` [rad or m] or by default at its neutral position (the
    middle of its range if the neutral position lies outside it). A mimic joint follows its leader, planned
    or locked; where Pinocchio cannot model it, it is locked and a note says so."""
    path = Path(os.fspath(urdf_path))
    if not path.is_file():
        raise InvalidInput(f"Robot.from_urdf: no file at {str(path)!r}; give the path of a URDF file "
                           f"(or a built-in robot name such as 'racer3').")
    full, modelled, mimic_note = _build(path)
    tags = read_mimic_tags(path)
    names = list(full.names)[1:]
    kinds = {name: joint_kind(full.joints[full.getJointId(name)]) for name in names}
    if not modelled:  # followers are ordinary joints of the model: lock them below
        kinds.update({name: "mimic-unmodelled" for name in tags if name in kinds})
    independent = [n for n in names if kinds[n] in ("revolute", "continuous", "prismatic")]
    planned = _planned(joints, names, kinds, tags, independent, path)
    fixed = _locked_positions(locked, planned, names, kinds, tags, full, path)
    notes = []
    mimic = []
    for follower, (leader, multiplier, offset) in tags.items():
        if follower not in kinds:
            continue
        mimic.append(MimicJoint(follower, leader, multiplier, offset, modelled))
        if leader not in kinds:  # it mimics a fixed joint, or one Pinocchio left out: nothing to follow
            position = offset if kinds[follower] != "mimic" else None
            if position is not None:
                fixed[follower] = LockedJoint(follower, _kind_of(full, follower), position,
                                              f"mimics {leader}, not a movable joint")
            continue
        if not modelled:
            base = fixed[leader].position if leader in fixed else _default_position(full, leader)[0]
            fixed[follower] = LockedJoint(follower, _kind_of(full, follower), multiplier * base + offset,
                                          f"mimics {leader}")
            if leader in planned:
                notes.append(f"{follower} mimics the planned joint {leader}, but {mimic_note}: it is locked at "
                             f"{multiplier * base + offset:.6g} instead of following it (its weight still counts).")
        elif leader in fixed:
            fixed[follower] = LockedJoint(follower, kinds[leader], multiplier * fixed[leader].position + offset,
                                          f"mimics {leader}")
    moved = [f"{name} = {joint.position:.6g} {unit('position', joint.kind)}" for name, joint in fixed.items()
             if joint.reason.startswith("neutral outside")]
    if moved:
        notes.append(f"locked at the middle of their ranges, since their neutral positions lie outside them: "
                     f"{', '.join(moved)} (give locked=... for other positions).")
    reference = pinocchio.neutral(full)
    for name, joint in fixed.items():
        if kinds[name] not in ("mimic", "other"):
            _set_coordinate(full, reference, name, joint.position)
    lock_ids = sorted(full.getJointId(name) for name in fixed)
    model = pinocchio.buildReducedModel(full, lock_ids, reference) if lock_ids else pinocchio.Model(full)
    ids = [full.getJointId(name) for name in planned]
    v_index = np.array([full.joints[i].idx_v for i in ids], dtype=int)
    q_index = np.array([full.joints[i].idx_q for i in ids], dtype=int)
    planned_kinds = tuple(kinds[name] for name in planned)
    continuous = np.array([k == "continuous" for k in planned_kinds], dtype=bool)
    lower = np.where(continuous, -np.inf, np.asarray(full.lowerPositionLimit)[q_index])
    upper = np.where(continuous, np.inf, np.asarray(full.upperPositionLimit)[q_index])
    no_range = ~continuous & ~((lower < upper) & np.isfinite(lower) & np.isfinite(upper))
    for j in np.flatnonzero(no_range):
        notes.append(f"{planned[j]} has no usable range in the URDF ([{lower[j]:g}, {upper[j]:g}] "
                     f"{unit('position', planned_kinds[j])}): its positions are not limited.")
    lower, upper = np.where(no_range, -np.inf, lower), np.where(no_range, np.inf, upper)
    return LoadedUrdf(model, tuple(planned), planned_kinds, usable(np.asarray(full.velocityLimit)[v_index]),
                      usable(np.asarray(full.effortLimit)[v_index]), lower, upper,
                      tuple(sorted(fixed.values(), key=lambda j: names.index(j.name))), tuple(mimic), tuple(notes))


def _kind_of(model, name):
    return joint_kind(model.joints[model.getJointId(name)])


def usable(values) -> np.ndarray:
    """Limits with every unusable entry (≤ 0, nan, inf: what URDFs write for "none") set to inf, i.e. unset."""
    values = np.asarray(values, dtype=float)
    return np.where(np.isfinite(values) & (values > 0), values, np.inf)


def _planned(joints, names, kinds, tags, independent, path) -> list[str]:
    if joints is None:
        other = [n for n in names if kinds[n] == "other"]
        if other:
            raise InvalidInput(f"Robot.from_urdf: {path.name} has joints with several degrees of freedom "
                               f"({', '.join(other)}); give joints=[...] (CLI --joints) with the 1-DOF joints to "
                               f"plan, the others are then locked.")
        return independent
    if isinstance(joints, str):
        joints = [j.strip() for j in joints.split(",") if j.strip()]
    joints = list(joints)
    if not joints or not all(isinstance(j, str) for j in joints):
        raise InvalidInput(f"Robot.from_urdf: joints must be a list of joint names of {path.name}, e.g. "
                           f"{independent[:3]}, got {joints!r}.")
    for name in joints:
        if name not in kinds:
            raise InvalidInput(f"Robot.from_urdf: {path.name} has no joint {name!r}{_suggest(name, independent)}; "
                               f"its movable joints are {', '.join(independent)}.")
        if name in tags:
            raise InvalidInput(f"Robot.from_urdf: {name} mimics {tags[name][0]} (it follows it); plan "
                               f"{tags[name][0]} instead.")
        if kinds[name] == "other":
            raise InvalidInput(f"Robot.from_urdf: {name} has several degrees of freedom; pathpacer plans "
                               f"revolute, continuous and prismatic joints (leave {name} out: it is locked).")
    repeated = sorted({n for n in joints if joints.count(n) > 1})
    if repeated:
        raise InvalidInput(f"Robot.from_urdf: joints names {', '.join(repeated)} more than once; name each once.")
    return joints


def _default_position(model, name) -> tuple[float, str]:
    """A joint's default locked position: its neutral one, or the middle of its range if that lies outside."""
    joint = model.joints[model.getJointId(name)]
    kind = joint_kind(joint)
    if kind in ("other", "mimic", "continuous"):
        return 0.0, "not planned"
    lower, upper = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
    neutral = float(pinocchio.neutral(model)[joint.idx_q])
    if np.isfinite(lower) and np.isfinite(upper) and lower <= upper and not lower <= neutral <= upper:
        return 0.5 * float(lower + upper), "neutral outside its range"
    return neutral, "not planned"


def _locked_positions(locked, planned, names, kinds, tags, model, path) -> dict[str, LockedJoint]:
    given = dict(locked or {})
    for name, value in given.items():
        if name not in kinds:
            raise InvalidInput(f"Robot.from_urdf: locked names {name!r}, which {path.name} does not have"
                               f"{_suggest(name, names)}.")
        if name in planned:
            raise InvalidInput(f"Robot.from_urdf: {name} is both planned (joints) and locked; give it in one of them.")
        if name in tags:
            raise InvalidInput(f"Robot.from_urdf: {name} mimics {tags[name][0]}; lock {tags[name][0]} instead (the "
                               f"mimic joint follows it).")
        if kinds[name] == "other":
            raise InvalidInput(f"Robot.from_urdf: {name} has several degrees of freedom and is locked at its "
                               f"neutral configuration; it takes no locked position.")
        if not (isinstance(value, (int, float, np.integer, np.floating)) and np.isfinite(value)):
            raise InvalidInput(f"Robot.from_urdf: the locked position of {name} must be a finite number "
                               f"[{unit('position', kinds[name])}], got {value!r}.")
        if kinds[name] != "continuous":
            joint = model.joints[model.getJointId(name)]
            lower, upper = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
            if lower < upper and not lower <= value <= upper:
                symbol = unit("position", kinds[name])
                raise InvalidInput(f"Robot.from_urdf: the locked position {value:g} {symbol} of {name} is outside "
                                   f"its range [{lower:g}, {upper:g}] {symbol}; give a position inside it.")
    out = {}
    for name in names:
        if name in planned or kinds[name] in ("mimic", "mimic-unmodelled"):
            continue
        if name in given:
            out[name] = LockedJoint(name, kinds[name], float(given[name]))
        else:
            position, reason = _default_position(model, name)
            out[name] = LockedJoint(name, kinds[name], position, reason)
    return out


def _set_coordinate(model, q, name, value):
    joint = model.joints[model.getJointId(name)]
    if joint.nq == 1:
        q[joint.idx_q] = value
    elif joint.nq == 2:
        q[joint.idx_q:joint.idx_q + 2] = np.cos(value), np.sin(value)
