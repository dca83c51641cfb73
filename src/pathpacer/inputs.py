"""The entry layer: what a user hands to pathpacer, read in one place for the command line and job files.

- **naming**: ``Naming`` says each input the way the user wrote it: by the flag that set it on the command
  line, else by its key in the job file (``job.yaml: limits.velocity[3]``);
- **values**: ``Validator`` checks numbers, per-joint lists, choices and file names, and every failure is an
  ``InvalidJob`` (an ``InvalidInput``) naming the input, what belongs there and what was found;
- **robots**: ``RobotSpec`` and ``load_robot`` (a built-in name or a URDF file, with the URDF parser's own
  reason when the file is malformed);
- **limits**: ``LimitSpec`` (a number, a per-joint list, ``{max, min}``, or a share such as ``"80%"`` of the
  robot's own limit, for every limit the robot has), ``parse_limit`` and ``resolve_limits``;
- **frame limits and tool paths**: ``FrameSpec`` (a job's ``limits.frames``), ``ToolPathSpec`` (its
  ``path.task_space``: lines through points, blended corners, followed through the inverse kinematics);
- **files**: ``read_waypoints`` (waypoint CSV files), ``paper_path`` (the paper's named paths) and
  ``load_trajectory`` (any trajectory file ``pathpacer check`` and ``plot`` read).

The layer imports the core (robots, limits, paths, trajectories) and nothing above it: the CLI and job files
import it, never the other way round.
"""

from __future__ import annotations

import difflib
import os
import re
import sys
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from .errors import InvalidInput, SolverNotFound
from .export import is_number
from .frame_kinematics import default_frame, frame_names
from .frame_limits import FrameLimits, PathTable
from .kinds import FRAME_KINDS, JOINT_KINDS
from .limits import Limits, units
from .path import JointPath
from .planner import MAX_GRID
from .solvers import BACKENDS, load

#: Largest number of grid intervals a job may ask for: far beyond any useful grid (N = 1000 is already fine),
#: small enough that the problem fits in memory.
MAX_GRID_INTERVALS = MAX_GRID   # plan()'s own bound: a job says it in the flag's or key's terms


class InvalidJob(InvalidInput):
    """An input (a job key, a CLI flag, a file) holds a value that cannot be used.

    ``key`` is the job key path (``limits.velocity[3]``), ``expected`` what belongs there, ``value`` what was found.
    """

    def __init__(self, message: str, *, key: str, expected: str = "", value: Any = None):
        super().__init__(message)
        self.key = key
        self.expected = expected
        self.value = value


# ------------------------------------------------------------------------------------------- naming

@dataclass(frozen=True)
class Naming:
    """How messages name an input: ``flags`` maps job keys to the CLI flag that sets them (a key inside a
    flag's section, ``limits.velocity[2]``, takes the flag too), or to another source's name (``sweep``: then
    ``job.yaml: sweep (limits.torque)``); any other key is named as it is, after the job ``file`` it comes from."""

    file: Path | None = None
    flags: Mapping[str, str] = field(default_factory=dict)

    def flag(self, key: str) -> str | None:
        for dotted, flag in self.flags.items():
            if key == dotted or key.startswith(dotted + ".") or key.startswith(dotted + "["):
                return flag
        return None

    def __call__(self, key: str) -> str:
        """The input as the user wrote it: ``--max-velocity`` (``--max-velocity, item 2`` for one value of a
        list), ``job.yaml: limits.velocity`` or ``limits.velocity``."""
        flag = self.flag(key)
        if flag is not None and flag.startswith("-"):
            item = re.search(r"\[(\d+)\]", key)
            return f"{flag}, item {int(item.group(1)) + 1}" if item else flag
        label = f"{flag} ({key})" if flag is not None else key or "the job"     # e.g. "sweep (limits.torque)"
        return f"{self.file}: {label}" if self.file is not None else label

    def ask(self, key: str, form: str = "") -> str:
        """How to give ``key``: ``--robot NAME`` (the flag and ``form``) or ``robot.model: NAME`` (the key)."""
        flag = self.flag(key)
        if flag is not None:
            return f"{flag} {form}".rstrip()
        return f"{key}: {form}" if form else f"the key {key}"


# ------------------------------------------------------------------------------------------- values

class Validator:
    """Checks single values; every failure names the input (``naming``), the expectation and the value."""

    def __init__(self, naming: Naming | None = None):
        self.naming = naming or Naming()

    def fail(self, key: str, expected: str, value, hint: str = ""):
        shown = value.strip() if isinstance(value, str) and self.naming.flag(key) else repr(value)
        if len(shown) > 80:
            shown = shown[:77] + "..."
        raise InvalidJob(f"{self.naming(key)}: expected {expected}, got {shown}{hint}.", key=key,
                         expected=expected, value=value)

    def keys(self, mapping: Mapping, allowed: tuple[str, ...], prefix: str):
        """Every key of ``mapping`` must be one of ``allowed``; an unknown one gets a did-you-mean."""
        for key in mapping:
            if key not in allowed:
                close = difflib.get_close_matches(str(key), allowed, n=1)
                full = f"{prefix}{key}"
                suggestion = f"; did you mean {prefix}{close[0]!r}?" if close else ""
                raise InvalidJob(f"{self.naming(full)}: unknown key{suggestion} (known keys here: "
                                 f"{', '.join(allowed)}).", key=full, expected=f"one of {', '.join(allowed)}",
                                 value=key)

    def number(self, value, key: str, expected: str, low=None, high=None, low_open=False, high_open=False,
               hint: str = ""):
        given = value
        if isinstance(value, bool) or value is None:
            self.fail(key, expected, given, hint)
        if isinstance(value, str):
            try:
                value = float(value.strip())
            except ValueError:
                self.fail(key, expected, given, hint)
        if not isinstance(value, (int, float, np.integer, np.floating)):
            self.fail(key, expected, given, hint)
        try:
            number = float(value)
        except OverflowError:          # an int beyond the floats
            self.fail(key, expected, given, hint)
        if not np.isfinite(number):
            self.fail(key, expected, given, hint)
        if low is not None and (number < low or (low_open and number == low)):
            self.fail(key, expected, given, hint)
        if high is not None and (number > high or (high_open and number == high)):
            self.fail(key, expected, given, hint)
        return number

    def integer(self, value, key: str, expected: str, low: int, high: int) -> int:
        number = self.number(value, key, expected, low=low, high=high)
        if not number.is_integer():
            self.fail(key, expected, value)
        return int(number)

    def boolean(self, value, key: str, expected: str) -> bool:
        """A yes/no value: a boolean, or (from the command line) the flag's presence."""
        if not isinstance(value, bool):
            self.fail(key, expected, value)
        return value

    def text(self, value, key: str, expected: str) -> str:
        if not isinstance(value, str) or not value.strip():
            self.fail(key, expected, value)
        return value.strip()

    def choice(self, value, key: str, allowed) -> str:
        if not isinstance(value, str) or value not in allowed:
            self.fail(key, f"one of {', '.join(map(repr, allowed))}", value)
        return value

    def solver(self, value, key: str, method: str) -> str:
        """The name of a solver backend (pathpacer.solvers.BACKENDS) that serves ``method`` and is installed."""
        serving = tuple(name for name, backend in BACKENDS.items() if method in backend.methods)
        if not isinstance(value, str) or value not in BACKENDS:
            self.fail(key, f"a solver: one of {', '.join(map(repr, BACKENDS))}", value)
        if value not in serving:
            self.fail(key, f"a solver of method {method!r}: {' or '.join(map(repr, serving))}", value)
        try:
            load(value)
        except SolverNotFound as err:
            raise InvalidJob(f"{self.naming(key)}: {err}", key=key, expected="an installed solver", value=value) \
                from err
        return value

    def file(self, value, key: str, base: Path, formats=None) -> Path:
        name = self.text(value, key, "a file name (a string)")
        file = Path(os.path.expanduser(name))
        if not file.is_absolute():
            file = base / file
        if formats is not None and file.suffix.lower() not in formats:
            self.fail(key, f"a file name ending in {', '.join(formats)}", value)
        return file

    def per_joint(self, value, key: str, expected: str, **bounds):
        """A number, or a list of numbers (one per joint), or such a list as comma-separated text
        ("2,3.5"): a float or a tuple of floats."""
        if isinstance(value, str) and "," in value:
            value = [item.strip() for item in value.split(",")]
        if isinstance(value, (list, tuple)):
            if not value:
                self.fail(key, f"{expected}, or a non-empty list of them (one per joint)", value)
            return tuple(self.number(item, f"{key}[{i}]", expected, **bounds) for i, item in enumerate(value))
        return self.number(value, key, f"{expected} (or a list of them, one per joint)", **bounds)


def check_joint_count(value, n: int, key: str, owner: str, naming: Naming):
    """A per-joint tuple must have one value per joint of ``owner`` (a robot or a path)."""
    if isinstance(value, tuple) and len(value) != n:
        raise InvalidJob(f"{naming(key)}: {len(value)} values given, but {owner} has {n} joints; give one value "
                         f"per joint or a single number for all.", key=key, expected=f"1 or {n} values",
                         value=list(value))


# ------------------------------------------------------------------------------------------- robots

@dataclass(frozen=True)
class PayloadSpec:
    """A payload (``Robot.with_payload``): ``mass_kg``, centre of mass ``com_m`` (x, y, z) [m] and rotational
    ``inertia`` (six numbers ixx, ixy, ixz, iyy, iyz, izz [kg·m²], or None: a point mass) in ``frame`` (None:
    the link of the last planned joint)."""

    mass_kg: float
    com_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[float, ...] | None = None
    frame: str | None = None

    def plain(self):
        out = {"mass_kg": self.mass_kg, "com_m": list(self.com_m)}
        if self.inertia is not None:
            out["inertia"] = list(self.inertia)
        if self.frame is not None:
            out["frame"] = self.frame
        return out


@dataclass(frozen=True)
class RobotSpec:
    """``model``: a built-in robot name or a URDF file; friction overrides per joint (None: the model's own).

    ``coulomb_friction`` [N·m], ``viscous_friction`` [N·m·s/rad]: a number for all joints or one per joint.
    URDF files only: ``joints`` the joints to plan (the rest locked), ``locked`` ((name, position), ...) [rad or
    m], ``joint_limits`` a MoveIt joint_limits.yaml (``Robot.from_urdf``). Any robot: ``payload``, and
    ``gravity`` (x, y, z) [m/s²] in the base frame or ``base_rpy`` (roll, pitch, yaw) [rad] of the base in the
    world, for wall or ceiling mountings."""

    model: str
    coulomb_friction: float | tuple[float, ...] | None = None
    viscous_friction: float | tuple[float, ...] | None = None
    joints: tuple[str, ...] | None = None
    locked: tuple[tuple[str, float], ...] | None = None
    joint_limits: str | None = None
    payload: PayloadSpec | None = None
    gravity: tuple[float, float, float] | None = None
    base_rpy: tuple[float, float, float] | None = None

    def plain(self):
        """The spec as job-file data: the model's name alone, or a mapping."""
        out: dict[str, Any] = {"model": self.model}
        for name in ("coulomb_friction", "viscous_friction", "gravity", "base_rpy"):
            if getattr(self, name) is not None:
                out[name] = plain(getattr(self, name))
        if self.joints is not None:
            out["joints"] = list(self.joints)
        if self.locked is not None:
            out["locked"] = dict(self.locked)
        if self.joint_limits is not None:
            out["joint_limits"] = self.joint_limits
        if self.payload is not None:
            out["payload"] = self.payload.plain()
        return out if len(out) > 1 else self.model


#: a robot model named inside the example-robot-data package: "example-robot-data:panda_description/urdf/panda.urdf"
EXAMPLE_ROBOT_DATA = "example-robot-data:"


def robot_model(name: str, base: Path) -> str:
    """A built-in robot name as it is (lower case), a URDF of example-robot-data ("example-robot-data:RELATIVE")
    as its file, anything else that looks like a file relative to ``base``."""
    from . import robots
    if name.lower() in robots.BUILT_IN:
        return name.lower()
    if name.startswith(EXAMPLE_ROBOT_DATA):
        return str(robots.example_robot_data(name.removeprefix(EXAMPLE_ROBOT_DATA)))
    file = Path(os.path.expanduser(name))
    file = file if file.is_absolute() else Path(base) / file
    looks_like_a_file = name.lower().endswith(".urdf") or "/" in name or os.sep in name
    return str(file) if file.is_file() or looks_like_a_file else name


def load_robot(spec: RobotSpec | str, naming: Naming | None = None, key: str = "robot.model"):
    """The Robot of ``spec`` (a RobotSpec, a built-in name or a URDF file), with its friction overrides."""
    from . import robots
    from .robot import Robot

    naming = naming or Naming(flags={"robot.model": "--robot"})
    spec = spec if isinstance(spec, RobotSpec) else RobotSpec(str(spec).strip())
    name = spec.model
    known = ", ".join(robots.BUILT_IN)
    urdf_only = [key for key in ("joints", "locked", "joint_limits") if getattr(spec, key) is not None]
    if name.lower() in robots.BUILT_IN:
        if urdf_only:
            raise InvalidJob(f"{naming(f'robot.{urdf_only[0]}')}: the built-in robot {name!r} plans all its joints "
                             f"with its own limits; joints, locked and joint_limits apply to URDF files.",
                             key=f"robot.{urdf_only[0]}", expected="a URDF robot", value=name)
        robot = robots.BUILT_IN[name.lower()]()
    elif Path(name).is_file():
        options = {"joints": spec.joints, "locked": dict(spec.locked) if spec.locked is not None else None,
                   "joint_limits": spec.joint_limits}
        with _native_stderr() as captured:
            try:
                robot, error = Robot.from_urdf(name, **options), None
            except InvalidInput as err:
                robot, error = None, err
        if error is not None and urdf_only and "is not a URDF" not in str(error):
            key = _robot_key_of(str(error), spec)
            raise InvalidJob(f"{naming(key)}: {str(error).removeprefix('Robot.from_urdf: ')}", key=key,
                             expected="joints of the URDF", value=getattr(spec, key.split('.')[-1], None)) from None
        if error is not None:
            reason = _urdf_reason(captured())
            raise InvalidJob(f"{naming(key)}: {name} is not a URDF file pathpacer can read"
                             f"{f': {reason}' if reason else f' ({error})'}; fix the file or give a built-in "
                             f"robot ({known}).", key=key, expected="a readable URDF file", value=name) from None
    elif name.lower().endswith(".urdf") or os.sep in name or "/" in name:
        raise InvalidJob(f"{naming(key)}: no URDF file at {name!r}; give the path of a URDF file or a built-in "
                         f"robot name ({known}).", key=key, expected="a URDF file", value=name)
    else:
        raise InvalidJob(f"{naming(key)}: unknown robot {name!r}; give a built-in name ({known}) or the path of a "
                         f"URDF file.", key=key, expected=f"one of {known} or a URDF file", value=name)
    if spec.coulomb_friction is not None or spec.viscous_friction is not None:
        for attribute in ("coulomb_friction", "viscous_friction"):
            check_joint_count(getattr(spec, attribute), robot.n_joints, f"robot.{attribute}",
                              f"the robot {robot.name!r}", naming)
        robot = robot.with_friction(coulomb=spec.coulomb_friction, viscous=spec.viscous_friction)
    try:
        if spec.payload is not None:
            robot = robot.with_payload(spec.payload.mass_kg, spec.payload.com_m, spec.payload.inertia,
                                       spec.payload.frame)
        if spec.gravity is not None:
            robot = robot.with_gravity(spec.gravity)
        if spec.base_rpy is not None:
            robot = robot.mounted(spec.base_rpy)
    except InvalidInput as err:
        key = "robot.payload" if "payload" in str(err) else "robot.gravity" if spec.gravity else "robot.base_rpy"
        raise InvalidJob(f"{naming(key)}: {err}", key=key, expected="a payload or mounting the robot takes",
                         value=None) from None
    return robot


def _robot_key_of(message: str, spec: RobotSpec) -> str:
    """The robot key a loading error is about (joints, locked or joint_limits)."""
    if spec.joint_limits is not None and (Path(spec.joint_limits).name in message or message.startswith("joint limits")):
        return "robot.joint_limits"
    if spec.locked is not None and ("locked" in message or "lock " in message):
        return "robot.locked"
    return "robot.joints"


@contextmanager
def _native_stderr():
    """Capture what native code (urdfdom, through console_bridge) writes to the process's stderr, so that its
    reason can be put into pathpacer's own message instead of appearing above it; yields a function that
    returns the captured text."""
    text = {"value": ""}
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError, AttributeError):     # no real stderr (some embedded interpreters)
        yield lambda: ""
        return
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield lambda: text["value"]
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            text["value"] = sink.read().decode("utf-8", "replace")


def _urdf_reason(native_output: str) -> str:
    lines = [re.sub(r"\x1b\[[0-9;]*m", "", line).strip() for line in native_output.splitlines()]
    lines = [line.removeprefix("Error:").strip() for line in lines if line]
    lines = [line for line in lines if not line.startswith("at line")]
    return "; ".join(dict.fromkeys(lines))


# ------------------------------------------------------------------------------------------- limits

@dataclass(frozen=True)
class LimitSpec:
    """One quantity's limit: ``upper`` (number or per-joint tuple), optional ``lower`` (negative), or
    ``scale`` (number or per-joint tuple) times the robot's own limit of that quantity."""

    upper: float | tuple[float, ...] | None = None
    lower: float | tuple[float, ...] | None = None
    scale: float | tuple[float, ...] | None = None

    def plain(self):
        """The spec as job-file data: a number or list, ``{max, min}``, or ``{scale}``."""
        if self.scale is not None:
            return {"scale": plain(self.scale)}
        if self.lower is not None:
            return {"max": plain(self.upper), "min": plain(self.lower)}
        return plain(self.upper)


def parse_limit(value, quantity: str, validator: Validator, key: str | None = None) -> LimitSpec:
    """A LimitSpec from a user's value: a positive number; a list of them or comma-separated text ("2,3.5"),
    one per joint; a share of the robot's own limit ("80%", "80%,90%", or ``{scale: 0.8}``); or
    ``{max: ..., min: ...}`` (asymmetric)."""
    key = key or f"limits.{quantity}"
    unit = JOINT_KINDS[quantity].spelling.unit
    positive = f"a positive number [{unit}]"
    forms = f" (a limit is one number for all joints, a comma-separated list with one per joint such as 3,3.5,4, " \
            f"or a share of the robot's own limit such as 80%)"
    items = value.split(",") if isinstance(value, str) else value if isinstance(value, (list, tuple)) else None
    if items is not None and any(isinstance(item, str) and item.strip().endswith("%") for item in items):
        if not all(isinstance(item, str) and item.strip().endswith("%") for item in items):
            validator.fail(key, f"percentages for all joints (80% or 80%,90%,...) or values in {unit} for all, "
                                f"not both", value)
        shares = [validator.number(item.strip()[:-1], key if len(items) == 1 else f"{key}[{i}]",
                                   "a percentage > 0 of the robot's own limit, e.g. 80%", low=0.0, low_open=True)
                  for i, item in enumerate(items)]
        scale = [share / 100.0 for share in shares]
        return LimitSpec(scale=scale[0] if len(scale) == 1 else tuple(scale))
    if isinstance(value, Mapping):
        validator.keys(value, ("max", "min", "scale"), f"{key}.")
        if "scale" in value:
            if len(value) > 1:
                validator.fail(key, "either {scale: ...} or {max: ..., min: ...}, not both", dict(value))
            return LimitSpec(scale=validator.per_joint(value["scale"], f"{key}.scale",
                                                       "a positive factor of the robot's own limit (0.8 = 80 %)",
                                                       low=0.0, low_open=True))
        if "max" not in value:
            validator.fail(f"{key}.max", positive, None)
        upper = validator.per_joint(value["max"], f"{key}.max", positive, low=0.0, low_open=True)
        lower = None
        if value.get("min") is not None:
            lower = validator.per_joint(value["min"], f"{key}.min", f"a negative number [{unit}]", high=0.0,
                                        high_open=True)
        return LimitSpec(upper=upper, lower=lower)
    return LimitSpec(upper=validator.per_joint(value, key, positive, low=0.0, low_open=True, hint=forms))


def resolve_limits(specs: Mapping[str, LimitSpec], robot, n_joints: int, naming: Naming | None = None) \
        -> Limits | None:
    """``Limits`` from per-quantity specs, each checked against the number of joints; a ``scale`` multiplies
    the robot's own limit of that quantity (upper and lower). None when ``specs`` is empty."""
    naming = naming or Naming()
    if not specs:
        return None
    owner = f"the robot {robot.name!r}" if robot is not None else "the path"
    own = robot.limits() if robot is not None else None
    values: dict[str, Any] = {}
    for quantity, spec in specs.items():
        for attribute, suffix in (("upper", ""), ("lower", ".min"), ("scale", "")):
            check_joint_count(getattr(spec, attribute), n_joints, f"limits.{quantity}{suffix}", owner, naming)
        if spec.scale is None:
            values[quantity] = spec.upper
            if spec.lower is not None:
                values[f"min_{quantity}"] = spec.lower
            continue
        key = f"limits.{quantity}"
        base_upper = getattr(own, quantity) if own is not None else None
        if base_upper is None:
            whose = (f"the robot {robot.name!r} has no {quantity} limit of its own" if robot is not None
                     else f"no robot is given ({naming.ask('robot.model', 'NAME_OR_URDF')})")
            share = ",".join(f"{100 * f:g}%" for f in np.atleast_1d(spec.scale))
            file = (f", or a joint_limits.yaml that gives it ({naming.ask('robot.joint_limits', 'FILE.yaml')})"
                    if robot is not None else "")
            raise InvalidJob(f"{naming(key)}: {share} is a share of the robot's own {quantity} limit, but {whose}; "
                             f"give the limit itself in {units(quantity, robot.joint_kinds if robot else None)}"
                             f"{file}.", key=key,
                             expected=f"a {quantity} limit in {JOINT_KINDS[quantity].spelling.unit}",
                             value=plain(spec.scale))
        scale = np.asarray(spec.scale, dtype=float)
        values[quantity] = np.asarray(base_upper, dtype=float) * scale
        base_lower = getattr(own, f"min_{quantity}")
        if base_lower is not None:
            values[f"min_{quantity}"] = np.asarray(base_lower, dtype=float) * scale
    return Limits(**values)


def robot_limits(robot, jerk: bool = False) -> Limits | None:
    """The robot's own limits as a check or a plot applies them: jerk only when asked (``jerk``), since a
    documented jerk default is the planner's business for smooth profiles, not a property of any motion."""
    if robot is None:
        return None
    own = robot.limits()
    return own if jerk else own.replace(jerk=None, min_jerk=None)


def limits_over_robot(user: Limits | None, robot) -> Limits | None:
    """``user`` limits where given, the robot's own (``robot_limits``) elsewhere."""
    own = robot_limits(robot)
    if own is None:
        return user
    return (user or Limits()).merged_over(own)


# ------------------------------------------------------------------------------------------- frame limits

#: a frame entry's limits: the frame kinds' fields (kinds.FRAME_KINDS) and their units; a per-axis one takes one
#: number or three, or {max, min} of them, any other one a number or {s, value} along the path
FRAME_FIELDS = {name: kind.unit for name, kind in FRAME_KINDS.items()}
AXIS_FIELDS = {name: kind.unit for name, kind in FRAME_KINDS.items() if kind.axes}
SPEC_KEYS = ("frame", "point", *FRAME_FIELDS)


@dataclass(frozen=True)
class FrameSpec:
    """One entry of a job's ``limits.frames`` (or ``limits.tool``, which the --max-tool-* flags set), validated:
    ``frame`` None is the last link of the planned chain, ``limits`` (field, value) pairs: a number, a PathTable,
    or for a per-axis limit (upper, lower) with each a number or three (lower None: the negatives)."""

    frame: str | None
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    limits: tuple = ()
    key: str = field(default="", compare=False)    # where it was given (``limits.frames[0]``), for messages

    def resolve(self, robot, naming=None) -> FrameLimits:
        """The FrameLimits on ``robot``'s model; InvalidJob naming the key (or flag) if it has no such frame."""
        if self.frame is not None and not robot.model.existFrame(self.frame):
            key = f"{self.key}.frame"
            where = naming(key) if naming is not None else key
            raise InvalidJob(f"{where}: the robot {robot.name!r} has no frame {self.frame!r}; its frames are: "
                             f"{', '.join(frame_names(robot.model))}.", key=key, expected="a frame of the robot",
                             value=self.frame)
        values = {}
        for name, value in self.limits:
            if name in AXIS_FIELDS:
                values[name], values["min_" + name] = value
            else:
                values[name] = value
        return FrameLimits(self.frame if self.frame is not None else default_frame(robot.model), point=self.point,
                           **values)

    def plain(self) -> dict:
        out: dict = {} if self.frame is None else {"frame": self.frame}
        if any(self.point):
            out["point"] = list(self.point)
        for name, value in self.limits:
            if name in AXIS_FIELDS:
                upper, lower = value
                out[name] = _plain_bound(upper) if lower is None else {"max": _plain_bound(upper), "min": _plain_bound(lower)}
            else:
                out[name] = value.plain() if isinstance(value, PathTable) else value
        return out


def parse_frame_spec(value, key: str, validator, frame_optional: bool = True) -> FrameSpec:
    """A FrameSpec from job-file data (or the flags' text), every failure naming ``key`` (``limits.frames[0]``)."""
    if not isinstance(value, Mapping):
        validator.fail(key, f"a mapping of a frame's limits ({', '.join(SPEC_KEYS)})", value)
    validator.keys(value, SPEC_KEYS, f"{key}.")
    frame = None
    if value.get("frame") is not None or not frame_optional:
        frame = validator.text(value.get("frame"), f"{key}.frame", "the name of a frame of the robot model")
    point = (0.0, 0.0, 0.0)
    if value.get("point") is not None:
        point = _three_axes(value["point"], f"{key}.point", "the point's offset in the frame [m]", validator, sign=0)
    limits = []
    for name, unit in FRAME_FIELDS.items():
        given = value.get(name)
        if given is None:
            continue
        if name not in AXIS_FIELDS:
            limits.append((name, _frame_norm(given, f"{key}.{name}", unit, validator)))
            continue
        if isinstance(given, Mapping):
            validator.keys(given, ("max", "min"), f"{key}.{name}.")
            upper = _three_axes(given.get("max"), f"{key}.{name}.max", f"a positive number [{unit}]", validator, 1)
            lower = None if given.get("min") is None else _three_axes(given["min"], f"{key}.{name}.min",
                                                                 f"a negative number [{unit}]", validator, -1)
        else:
            upper, lower = _three_axes(given, f"{key}.{name}", f"a positive number [{unit}]", validator, 1), None
        limits.append((name, (upper, lower)))
    if not limits:
        validator.fail(key, f"at least one frame limit ({', '.join(FRAME_FIELDS)})", dict(value))
    return FrameSpec(frame, point, tuple(limits), key)


def _frame_norm(value, key, unit, validator):
    """A positive number, or {s: [...], value: [...]}: a limit piecewise linear along the path."""
    if not isinstance(value, Mapping):
        return validator.number(value, key, f"a positive number [{unit}], or {{s: [...], value: [...]}} along the "
                                             f"path", low=0.0, low_open=True)
    validator.keys(value, ("s", "value"), f"{key}.")
    s, values = value.get("s"), value.get("value")
    if not isinstance(s, (list, tuple)) or not isinstance(values, (list, tuple)) or len(s) != len(values) or len(s) < 2:
        validator.fail(key, "s: [...] and value: [...], two lists of equal length ≥ 2", dict(value))
    s = [validator.number(x, f"{key}.s[{i}]", "a path parameter in [0, 1]", low=0.0, high=1.0) for i, x in enumerate(s)]
    for i in range(1, len(s)):
        if s[i] <= s[i - 1]:
            validator.fail(f"{key}.s[{i}]", f"a value > {key}.s[{i - 1}] = {s[i - 1]:g} (increasing)", s[i])
    values = [validator.number(x, f"{key}.value[{i}]", f"a positive number [{unit}]", low=0.0, low_open=True)
              for i, x in enumerate(values)]
    return PathTable(s, values)


def _three_axes(value, key, expected, validator, sign):
    """One number for all three axes, or three (x, y, z); ``sign`` 1: each > 0 (inf: that axis free), −1: each
    < 0, 0: any finite number."""
    if isinstance(value, str) and "," in value:
        value = [item.strip() for item in value.split(",")]
    bounds = {1: dict(low=0.0, low_open=True), -1: dict(high=0.0, high_open=True), 0: {}}[sign]
    if isinstance(value, (list, tuple)):
        if len(value) != 3:
            validator.fail(key, f"{expected}: one number, or three (x, y, z)", value)
        return tuple(_one_axis(v, f"{key}[{i}]", expected, validator, sign, bounds) for i, v in enumerate(value))
    if sign == 0:
        validator.fail(key, f"{expected}: three numbers (x, y, z)", value)
    return _one_axis(value, key, expected, validator, sign, bounds)


def _one_axis(value, key, expected, validator, sign, bounds):
    if sign and (value is None or (isinstance(value, str) and value.strip().lower() in ("inf", "-inf", "none"))):
        return sign * np.inf  # that axis left free
    return validator.number(value, key, expected, **bounds)


def _plain_bound(value):
    """A bound as job-file data: a number, or three; a free axis (inf) as null."""
    if isinstance(value, tuple):
        return [_plain_bound(v) for v in value]
    return None if np.isinf(value) else float(value)


# ------------------------------------------------------------------------------------------- path files

def read_waypoints(file, naming: Naming | None = None, key: str = "path.waypoints_file") \
        -> tuple[np.ndarray, list[str] | None]:
    """Waypoints (m, n) [rad] from a CSV file, one row per waypoint and one column per joint, and the joint
    names of its header line (a first line with no number in it), or None without a header.

    Blank lines and lines starting with '#' are skipped; cells are separated by commas (or semicolons, or
    white space); a UTF-8 byte-order mark (as spreadsheet programs write it) is ignored."""
    naming = naming or Naming(flags={key: "--waypoints"})
    file = Path(file)
    if not file.is_file():
        problem = "is not a file" if file.exists() else "does not exist"
        raise InvalidJob(f"{naming(key)}: the waypoint file {str(file)!r} {problem}.", key=key,
                         expected="an existing CSV file", value=str(file))
    try:
        text = file.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as err:
        raise InvalidInput(f"{file}: not a text (CSV) file: {err}") from None
    lines = [(number, line) for number, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise InvalidInput(f"{file}: the waypoint file is empty; give one row per waypoint and one column per "
                           f"joint [rad].")
    names = None
    first = _split(lines[0][1])
    numbers = [is_number(cell) for cell in first]
    if not any(numbers):
        names = first
        lines = lines[1:]
        if any(not name for name in names):
            raise InvalidInput(f"{file}: the header line has an empty joint name: {','.join(names)}.")
        if len(set(names)) < len(names):
            twice = sorted({name for name in names if names.count(name) > 1})
            raise InvalidInput(f"{file}: the header line names {', '.join(twice)} more than once; give each "
                               f"joint's name once.")
    rows = []
    width = len(names) if names else None
    for number, line in lines:
        cells = _split(line)
        if width is None:
            width = len(cells)
        if len(cells) != width:
            what = "the header has" if names else "the first row has"
            raise InvalidInput(f"{file}, line {number}: {len(cells)} values, but {what} {width}; give one "
                               f"value per joint in every row.")
        row = []
        for column, cell in enumerate(cells, start=1):
            value = float(cell) if is_number(cell) else None
            if value is None or not np.isfinite(value):
                header = " (a header line holds joint names only, no numbers)" if number == lines[0][0] \
                    and names is None and any(numbers) else ""
                raise InvalidInput(f"{file}, line {number}, column {column}: {cell!r} is not a finite number; "
                                   f"waypoints are joint angles in rad{header}.")
            row.append(value)
        rows.append(row)
    if len(rows) < 2:
        raise InvalidInput(f"{file}: {len(rows)} waypoint row(s); a path needs at least 2.")
    return np.array(rows, dtype=float), names


def _split(line: str) -> list[str]:
    separator = "," if "," in line else ";" if ";" in line else None
    cells = [cell.strip() for cell in (line.split(separator) if separator else line.split())]
    if len(cells) > 1 and cells[-1] == "":     # a trailing separator
        cells = cells[:-1]
    return cells


def match_columns(waypoints, names, robot, file, warn: Callable[[str], None]):
    """Take the robot's planned joints' columns by the header's names (reordered, other joints' columns left out),
    or the columns in order when the header does not name them."""
    n = robot.n_joints
    if names is not None and set(robot.joint_names) <= set(names) and len(names) > n:
        extra = [name for name in names if name not in robot.joint_names]
        warn(f"note: {file} has columns for joints that are not planned ({', '.join(extra)}); the planned joints' "
             f"columns are taken by name: {', '.join(robot.joint_names)}.")
        return waypoints[:, [list(names).index(name) for name in robot.joint_names]]
    if waypoints.shape[1] != n:
        raise InvalidInput(f"{file}: {waypoints.shape[1]} joint columns, but the robot {robot.name!r} has {n} "
                           f"joints ({', '.join(robot.joint_names)}); give one column per joint.")
    if names is None or list(names) == list(robot.joint_names):
        return waypoints
    if sorted(names) == sorted(robot.joint_names):
        order = [names.index(name) for name in robot.joint_names]
        warn(f"note: the header of {file} lists the robot's joints in another order; columns reordered to "
             f"{', '.join(robot.joint_names)}.")
        return waypoints[:, order]
    warn(f"warning: the header names of {file} ({', '.join(names)}) are not the joint names of "
         f"{robot.name!r} ({', '.join(robot.joint_names)}); columns are taken in order.")
    return waypoints


# ------------------------------------------------------------------------------------------- tool paths

#: a job's tool path (``path.task_space``): straight lines through points with blended corners, followed by one
#: frame of the robot at the orientation it has in a seed configuration, turned into a joint path by ``pathpacer.ik``
#: on the seed's branch; the tool's arc length is the path parameter (s = ℓ / L), so a tool-speed limit gives the
#: constant-speed stretches a weld or a bead needs (docs/job-file.md)
TOOL_PATH_KEYS = ("frame", "point", "seed", "points", "blend_m", "rpy")


@dataclass(frozen=True)
class ToolPathSpec:
    """``points`` (m, 3) [m] in the robot base's axes, joined by straight lines; each interior corner blended by a
    turn that leaves the line ``blend_m`` [m] before the corner and rejoins it as far after (a number, or one per
    interior point; C⁴, ``taskspace.ToolPath.polyline``); ``seed`` (n,) [rad] where the IK starts (and whose
    branch it keeps) and whose orientation of ``frame`` is held along the path; ``frame`` None: the last link of
    the planned chain, as for ``limits.tool``; ``point`` (x, y, z) [m] in the frame's axes: what follows the path
    (a torch tip, a TCP), the frame's origin by default; ``rpy`` (roll, pitch, yaw) [rad] the frame's orientation
    in the base's axes along the path (R = Rz(yaw) Ry(pitch) Rx(roll)), None: the one it has in the seed.
    ``limits.tool`` without a frame of its own limits this point (``tool``)."""

    points: tuple[tuple[float, float, float], ...]
    seed: tuple[float, ...]
    blend_m: float | tuple[float, ...] = 0.0
    frame: str | None = None
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] | None = None

    def tool(self, robot) -> tuple[str, tuple[float, float, float]]:
        """The frame and the point in it that follow the path."""
        return (self.frame if self.frame is not None else default_frame(robot.model)), self.point

    def describe(self) -> str:
        return f"a tool path through {len(self.points)} points" + (f" of frame {self.frame!r}" if self.frame else "")

    def plain(self) -> dict:
        out = {"points": plain(self.points), "seed": plain(self.seed), "blend_m": plain(self.blend_m)}
        if any(self.point):
            out = {"point": plain(self.point), **out}
        if self.rpy is not None:
            out["rpy"] = plain(self.rpy)
        return out if self.frame is None else {"frame": self.frame, **out}

    def build(self, robot, naming: Naming | None = None, key: str = "path.task_space"):
        """The joint path of ``robot`` that moves the frame along the tool path (``ik.solve_path``); every failure
        (no robot, a seed of another length, no such frame, a corner without a blend, a point out of reach, a
        singularity on the way) an InvalidJob naming ``key``."""
        import pinocchio

        from .ik import IKOptions, frame_pose, solve_path
        from .taskspace import ToolOrientation, ToolPath

        naming = naming or Naming()
        if robot is None:
            raise InvalidJob(f"{naming(key)}: a tool path needs a robot model (its inverse kinematics); give "
                             f"{naming.ask('robot.model', 'NAME_OR_URDF')}.", key=key, expected="a robot")
        if len(self.seed) != robot.n_joints:
            raise InvalidJob(f"{naming(key + '.seed')}: {len(self.seed)} joint angles, but the robot {robot.name!r} "
                             f"has {robot.n_joints} joints ({', '.join(robot.joint_names)}); give one angle [rad] "
                             f"per joint.", key=key + ".seed", expected=f"{robot.n_joints} values",
                             value=list(self.seed))
        frame, point = self.tool(robot)
        if not robot.model.existFrame(frame):
            raise InvalidJob(f"{naming(key + '.frame')}: the robot {robot.name!r} has no frame {frame!r}; its frames "
                             f"are: {', '.join(frame_names(robot.model))}.", key=key + ".frame",
                             expected="a frame of the robot", value=frame)
        corner = _first_unblended_corner(np.array(self.points), self.blend_m)
        if corner is not None:
            raise InvalidJob(f"{naming(key + '.blend_m')}: the path turns at points[{corner}] and needs a blend there "
                             f"(a sharp corner stops the tool: its speed must fall to zero); give blend_m [m] > 0, "
                             f"the distance before and after the corner where the blend leaves and rejoins the "
                             f"lines.", key=key + ".blend_m", expected="a corner blend [m] > 0",
                             value=plain(self.blend_m))
        if any(point):    # the IK of the point: a frame of its own on a copy of the model
            robot, frame = robot.with_frame(f"{frame}+point", frame, point), f"{frame}+point"
        try:
            rotation = frame_pose(robot, self.seed, frame)[1][0] if self.rpy is None else \
                pinocchio.rpy.rpyToMatrix(*self.rpy)
            tool_path = ToolPath.polyline(np.array(self.points), self.blend_m, ToolOrientation(start=rotation))
            joint_path = solve_path(robot, tool_path, self.seed, IKOptions(frame=frame)).joint_path
        except InvalidInput as err:
            message = str(err).removeprefix("ToolPath.polyline: ")
            raise InvalidJob(f"{naming(key)}: {message}", key=key, expected="a tool path the robot can follow") \
                from err
        joint_path.waypoint_s = _points_s(tool_path, np.array(self.points))   # stops: [{waypoint: k}] at point k
        return joint_path


def _points_s(tool_path, points: np.ndarray) -> np.ndarray:
    """The s (m,) of each point of a polyline along its tool path: 0 and 1 at the ends, elsewhere where the path
    comes closest to the point (the point itself between collinear lines, a blend's middle at a corner), found
    near the point's share of the chord length, then by Newton steps on (p(s) − point)·p'(s) = 0."""
    chords = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    share = chords / chords[-1]
    s = share.copy()
    for k in range(1, points.shape[0] - 1):
        low, high = 0.5 * (share[k - 1] + share[k]), 0.5 * (share[k] + share[k + 1])
        window = np.linspace(low, high, 201)
        s[k] = window[np.argmin(np.linalg.norm(tool_path(window) - points[k], axis=1))]
        for _ in range(4):
            at = tool_path.evaluate(np.array([s[k]]))
            offset = at.position_m[0] - points[k]
            slope = at.dp[0] @ at.dp[0] + offset @ at.ddp[0]
            s[k] = float(np.clip(s[k] - (offset @ at.dp[0]) / slope, low, high))
    return s


def _first_unblended_corner(points: np.ndarray, blend_m) -> int | None:
    """The index of the first interior point where the lines turn with no blend given (None: there is none)."""
    edges = np.diff(points, axis=0)
    lengths = np.linalg.norm(edges, axis=1)
    if points.shape[0] < 3 or np.any(lengths == 0):
        return None          # ToolPath.polyline says what is wrong with it
    directions = edges / lengths[:, None]
    turns = np.einsum("ij,ij->i", directions[:-1], directions[1:]) <= 1 - 1e-14
    blends = np.broadcast_to(np.asarray(blend_m, dtype=float), turns.shape)
    unblended = np.flatnonzero(turns & (blends <= 0))
    return int(unblended[0]) + 1 if unblended.size else None


def parse_tool_path(value, key: str, validator: Validator) -> ToolPathSpec:
    """A ToolPathSpec from job-file data, every failure naming its key (``path.task_space.points[2]``)."""
    if not isinstance(value, Mapping):
        validator.fail(key, f"a mapping of a tool path ({', '.join(TOOL_PATH_KEYS)})", value)
    validator.keys(value, TOOL_PATH_KEYS, f"{key}.")
    for required in ("points", "seed"):
        if value.get(required) is None:
            validator.fail(f"{key}.{required}", {"points": "a list of at least 2 points [x, y, z] [m]",
                                                 "seed": "the joint angles [rad] where the IK starts"}[required],
                           None)
    points = value["points"]
    if not isinstance(points, (list, tuple)) or len(points) < 2:
        validator.fail(f"{key}.points", "a list of at least 2 points [x, y, z] [m] in the robot base's axes", points)
    rows = []
    for i, point in enumerate(points):
        if not isinstance(point, (list, tuple)) or len(point) != 3:
            validator.fail(f"{key}.points[{i}]", "a point [x, y, z] [m]: three numbers", point)
        rows.append(tuple(validator.number(x, f"{key}.points[{i}][{j}]", "a coordinate [m] (a number)")
                          for j, x in enumerate(point)))
    seed = value["seed"]
    if not isinstance(seed, (list, tuple)) or not seed:
        validator.fail(f"{key}.seed", "a list of joint angles [rad], one per planned joint", seed)
    seed = tuple(validator.number(x, f"{key}.seed[{i}]", "a joint angle [rad] (a number)") for i, x in enumerate(seed))
    blend = 0.0
    given = value.get("blend_m")
    expected = "a corner blend [m] > 0: one number, or a list with one per interior point"
    if isinstance(given, (list, tuple)):
        if len(given) != len(rows) - 2:
            validator.fail(f"{key}.blend_m", f"{expected} ({len(rows) - 2} here)", given)
        blend = tuple(validator.number(b, f"{key}.blend_m[{i}]", expected, low=0.0, low_open=True)
                      for i, b in enumerate(given))
    elif given is not None:
        blend = validator.number(given, f"{key}.blend_m", expected, low=0.0, low_open=True)
    frame = None
    if value.get("frame") is not None:
        frame = validator.text(value["frame"], f"{key}.frame", "the name of a frame of the robot model")
    point = (0.0, 0.0, 0.0)
    if value.get("point") is not None:
        point = _three_axes(value["point"], f"{key}.point", "the point's offset in the frame [m]", validator, sign=0)
    rpy = None
    if value.get("rpy") is not None:
        rpy = _three_axes(value["rpy"], f"{key}.rpy", "the frame's roll, pitch, yaw [rad] in the base's axes",
                          validator, sign=0)
    return ToolPathSpec(tuple(rows), seed, blend, frame, point, rpy)


def paper_path(name: str, robot, naming: Naming | None = None, key: str = "path.paper") -> JointPath:
    """One of the paper's named paths (``pathpacer.paths.paper``), checked against the robot's joints."""
    from . import paths
    naming = naming or Naming()
    if str(name).strip().upper() not in paths.NAMES:
        raise InvalidJob(f"{naming(key)}: no path {name!r}; the paper's paths are {', '.join(paths.NAMES)}.",
                         key=key, expected=f"one of {', '.join(paths.NAMES)}", value=name)
    path = paths.paper(name)
    if robot is not None and path.n_joints != robot.n_joints:
        raise InvalidJob(f"{naming(key)}: the path {name!r} has {path.n_joints} joints but the robot "
                         f"{robot.name!r} has {robot.n_joints}.", key=key,
                         expected=f"a path of {robot.n_joints} joints", value=name)
    return path


def load_trajectory(file, robot=None, warn: Callable[[str], None] | None = None):
    """A trajectory file as SampledTrajectory (``SampledTrajectory.load``), checked against the robot's joints:
    columns that name the robot's joints in another order are put in the robot's order; every problem with the
    file is an InvalidInput naming it."""
    from dataclasses import replace

    from .trajectory import FIELDS, SampledTrajectory

    samples = SampledTrajectory.load(file)
    if robot is None:
        return samples
    if samples.n_joints != robot.n_joints:
        raise InvalidInput(f"{file}: the trajectory has {samples.n_joints} joints but the robot {robot.name!r} "
                           f"has {robot.n_joints}.")
    names, own = list(samples.joint_names or []), list(robot.joint_names)
    if not names or names == own:
        return samples
    if sorted(names) == sorted(own):
        order = [names.index(name) for name in own]
        if warn is not None:
            warn(f"note: {file} lists the robot's joints in another order; its columns are taken in the robot's: "
                 f"{', '.join(own)}.")
        return replace(samples, joint_names=tuple(own),
                       **{f: getattr(samples, f)[:, order] for f in FIELDS if getattr(samples, f) is not None})
    if warn is not None:
        warn(f"note: the joint names of {file} ({', '.join(names)}) are not those of {robot.name!r} "
             f"({', '.join(own)}); its columns are taken in order.")
    return samples


def plain(value):
    """``value`` as job-file data: tuples and arrays as lists."""
    if isinstance(value, tuple):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value
