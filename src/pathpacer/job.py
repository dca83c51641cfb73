"""Job files: one planning job as plain data (YAML or JSON) that the CLI and the Python API both run.

``Job.load("job.yaml").run()`` plans, writes the job's outputs and returns the PlanResult;
``pathpacer plan job.yaml`` does the same from the command line, with flags overriding keys. The
schema, with an example per path kind, is in docs/job-file.md. Every validation error is an
``InvalidJob`` (an ``InvalidInput``) naming the key path (``limits.velocity[3]``), what is expected
there (type, range, unit) and the value found.

Relative file names in a job file are taken from the job file's folder; in a mapping given to
``Job.from_dict`` (and in CLI flags), from ``base_dir`` (default: the working directory).
"""

from __future__ import annotations

import difflib
import inspect
import json
import os
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from .errors import InvalidInput
from .export import TRAJECTORY_FORMATS
from .limits import QUANTITIES, UNITS, Limits
from .path import JointPath

JOB_FORMATS = (".yaml", ".yml", ".json")
PLOT_FORMATS = (".png", ".pdf", ".svg")
PATH_KINDS = ("waypoints_file", "waypoints", "paper", "task_space")
DEFAULT_DT_S = 1e-3

_TOP_KEYS = ("robot", "path", "limits", "method", "grid", "row_rule", "tolerance", "start_speed", "end_speed",
             "options", "output")
_ROBOT_KEYS = ("model", "coulomb_friction", "viscous_friction")
_PATH_KEYS = PATH_KINDS + ("s",)
_LIMIT_FORM_KEYS = ("max", "min", "scale")
_OUTPUT_KEYS = ("dt_s", "rate_hz", "trajectory", "plot", "frame_id")
#: the plan() arguments with a key of their own; ``options`` passes any other keyword of plan() through
_OWN_PLAN_ARGUMENTS = ("path", "limits", "robot", "method", "grid", "start_speed", "end_speed", "row_rule",
                       "tolerance")


class InvalidJob(InvalidInput):
    """A job file (or mapping, or CLI flag) holds a value that cannot be used.

    ``key`` is the key path (``limits.velocity[3]``), ``expected`` what belongs there, ``value`` what was found.
    """

    def __init__(self, message: str, *, key: str, expected: str = "", value: Any = None):
        super().__init__(message)
        self.key = key
        self.expected = expected
        self.value = value


# ------------------------------------------------------------------------------------------- the job

@dataclass(frozen=True)
class RobotSpec:
    """``model``: a built-in robot name or a URDF file; friction overrides per joint (None: the model's own).

    ``coulomb_friction`` [N·m], ``viscous_friction`` [N·m·s/rad]: a number for all joints or one per joint."""

    model: str
    coulomb_friction: float | tuple[float, ...] | None = None
    viscous_friction: float | tuple[float, ...] | None = None


@dataclass(frozen=True)
class PathSpec:
    """One of: ``waypoints_file`` (CSV, one row per waypoint), ``waypoints`` (m, n) [rad] inline, ``paper``
    (a named path of ``pathpacer.paths.paper``). ``s``: the waypoints' path parameters (default: chord length)."""

    kind: str
    waypoints_file: Path | None = None
    waypoints: tuple[tuple[float, ...], ...] | None = None
    paper: str | None = None
    s: tuple[float, ...] | None = None

    def describe(self) -> str:
        if self.kind == "waypoints_file":
            return f"waypoints from {self.waypoints_file}"
        if self.kind == "waypoints":
            return f"{len(self.waypoints)} inline waypoints"
        return f"paper path {self.paper!r}"


@dataclass(frozen=True)
class LimitSpec:
    """One quantity's limit: ``upper`` (number or per-joint tuple), optional ``lower`` (negative), or
    ``scale`` (number or per-joint tuple) times the robot's own limit of that quantity."""

    upper: float | tuple[float, ...] | None = None
    lower: float | tuple[float, ...] | None = None
    scale: float | tuple[float, ...] | None = None


@dataclass(frozen=True)
class OutputSpec:
    """``dt_s`` sampling step [s] of the exported trajectory; ``trajectory`` files (format by extension: .csv,
    .json, .npz, .yaml = ROS 2 JointTrajectory); ``plot`` file (.png, .pdf, .svg); ``frame_id`` of the ROS header."""

    dt_s: float = DEFAULT_DT_S
    trajectory: tuple[Path, ...] = ()
    plot: Path | None = None
    frame_id: str = ""

    @property
    def rate_hz(self) -> float:
        return 1.0 / self.dt_s


@dataclass(frozen=True)
class Job:
    """A validated planning job. Build it with ``Job.load(file)`` or ``Job.from_dict(mapping)``;
    ``run()`` plans and writes the outputs; ``to_dict()`` gives back a mapping that loads to the same job."""

    path: PathSpec
    robot: RobotSpec | None = None
    limits: Mapping[str, LimitSpec] = field(default_factory=dict)
    method: str = "linear"
    grid: int | tuple[float, ...] = 100
    row_rule: str = "safe"
    tolerance: float = 1e-3
    start_speed: float = 0.0
    end_speed: float = 0.0
    options: Mapping[str, Any] = field(default_factory=dict)
    output: OutputSpec = field(default_factory=OutputSpec)
    source: Path | None = None
    #: the CLI flag that set each key (named in errors), e.g. {"limits.torque": "--max-torque"}
    flag_names: Mapping[str, str] = field(default_factory=dict, compare=False, repr=False)

    # ----------------------------------------------------------------------------------- reading

    @classmethod
    def load(cls, file, overrides: Mapping[str, Any] | None = None,
             flag_names: Mapping[str, str] | None = None) -> "Job":
        """Read a job file (.yaml, .yml or .json) and validate it; ``overrides`` (see ``from_dict``) win."""
        file = Path(file)
        if not file.is_file():
            problem = "is not a file" if file.exists() else "does not exist"
            raise InvalidInput(f"job file {str(file)!r} {problem}.")
        data = read_job_file(file)
        return cls.from_dict(data, base_dir=file.resolve().parent, source=file, overrides=overrides,
                             flag_names=flag_names)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any] | None, base_dir=None, source=None,
                  overrides: Mapping[str, Any] | None = None,
                  flag_names: Mapping[str, str] | None = None) -> "Job":
        """Validate a job mapping (the content of a job file).

        ``base_dir``: folder of relative file names (default: the working directory). ``overrides``: dotted
        key paths to set before validation (``{"limits.velocity": 2.0, "output.rate_hz": None}``; None
        removes the key); ``flag_names``: the CLI flag of each overridden key, named in its errors."""
        reader = _Reader(source, flag_names or {})
        if data is None:
            data = {}
        if not isinstance(data, Mapping):
            reader.fail("", "a mapping of keys (robot, path, limits, ...)", data)
        data = _with_overrides(dict(data), overrides or {})
        base = Path(base_dir) if base_dir is not None else Path.cwd()
        job = reader.job(data, base, Path(source) if source is not None else None)
        return replace(job, flag_names=dict(flag_names or {}))

    # ----------------------------------------------------------------------------------- running

    def load_robot(self):
        """The robot of the job (with its friction overrides), or None."""
        if self.robot is None:
            return None
        robot = load_robot(self.robot.model, key=self._label("robot.model"))
        if self.robot.coulomb_friction is None and self.robot.viscous_friction is None:
            return robot
        for name in ("coulomb_friction", "viscous_friction"):
            _check_joint_count(getattr(self.robot, name), robot.n_joints, f"robot.{name}",
                               f"the robot {robot.name!r}", self._where(), self._label(f"robot.{name}"))
        return robot.with_friction(coulomb=self.robot.coulomb_friction, viscous=self.robot.viscous_friction)

    def build_path(self, robot=None, warn: Callable[[str], None] | None = None) -> JointPath:
        """The JointPath of the job (waypoints matched to the robot's joints when there is one)."""
        warn = warn or _warn
        spec = self.path
        names = list(robot.joint_names) if robot is not None else None
        if spec.kind == "paper":
            return _paper_path(spec.paper, robot, self._where(), self._label("path.paper"))
        if spec.kind == "waypoints_file":
            waypoints, header = read_waypoints(spec.waypoints_file, key=self._label("path.waypoints_file"))
            if robot is not None:
                waypoints = match_columns(waypoints, header, robot, spec.waypoints_file, warn)
            elif header is not None:
                names = header
            label = str(spec.waypoints_file)
        else:
            waypoints = np.array(spec.waypoints, dtype=float)
            label = f"{self._where()}path.waypoints"
            if robot is not None and waypoints.shape[1] != robot.n_joints:
                raise InvalidJob(f"{label}: {waypoints.shape[1]} values per waypoint, but the robot "
                                 f"{robot.name!r} has {robot.n_joints} joints ({', '.join(robot.joint_names)}); "
                                 f"give one value per joint [rad].", key="path.waypoints",
                                 expected=f"{robot.n_joints} values per row", value=waypoints.shape[1])
        if spec.s is not None and len(spec.s) != waypoints.shape[0]:
            raise InvalidJob(f"{self._where()}path.s: {len(spec.s)} values, but there are {waypoints.shape[0]} "
                             f"waypoints in {label}; give one path parameter per waypoint.", key="path.s",
                             expected=f"{waypoints.shape[0]} values", value=list(spec.s))
        return JointPath.from_waypoints(waypoints, s=spec.s, joint_names=names)

    def resolve_limits(self, robot=None) -> Limits | None:
        """The job's limits as ``Limits`` (scales applied to the robot's own); None when the job sets none."""
        return resolve_limits(self.limits, robot, self._where(), self._label)

    def plan(self, warn: Callable[[str], None] | None = None):
        """Plan the job without writing anything; returns the PlanResult."""
        from .planner import plan

        self.check_outputs()
        robot = self.load_robot()
        path = self.build_path(robot, warn)
        n = path.n_joints
        for quantity, spec in self.limits.items():
            for attribute in ("upper", "lower", "scale"):
                suffix = {"upper": "", "lower": ".min", "scale": ".scale"}[attribute]
                key = f"limits.{quantity}{suffix}"
                _check_joint_count(getattr(spec, attribute), n, key,
                                   f"the robot {robot.name!r}" if robot is not None else "the path",
                                   self._where(), self._label(key))
        limits = self.resolve_limits(robot)
        return plan(path, limits, robot=robot, method=self.method, grid=_grid_argument(self.grid),
                    start_speed=self.start_speed, end_speed=self.end_speed, row_rule=self.row_rule,
                    tolerance=self.tolerance, **dict(self.options))

    def run(self, write: bool = True, warn: Callable[[str], None] | None = None):
        """Plan the job and (``write``) write its trajectory files and plot; returns the PlanResult."""
        result = self.plan(warn)
        if write:
            self.write_outputs(result)
        return result

    def sample(self, result):
        """The result sampled at the job's output rate (last sample exactly at the end of the motion)."""
        return result.sample(self.output.dt_s)

    def write_outputs(self, result, samples=None) -> list[Path]:
        """Write the trajectory files and the plot of ``result``; returns the files written."""
        written = []
        if self.output.trajectory:
            samples = samples if samples is not None else self.sample(result)
            for file in self.output.trajectory:
                written.append(samples.save(file, frame_id=self.output.frame_id))
        if self.output.plot is not None:
            from .plot import plot_result
            written.append(plot_result(result, self.output.plot,
                                       dt_s=min(self.output.dt_s, result.duration_s / 1000)))
        return written

    def check_outputs(self):
        """Fail before planning if an output folder does not exist."""
        files = [("output.trajectory", f) for f in self.output.trajectory]
        if self.output.plot is not None:
            files.append(("output.plot", self.output.plot))
        for key, file in files:
            if not file.parent.is_dir():
                raise InvalidJob(f"{self._where()}{self._label(key)}: the folder {str(file.parent)!r} of "
                                 f"{str(file)!r} does not exist; create it or write elsewhere.", key=key,
                                 expected="a file in an existing folder", value=str(file))

    # ----------------------------------------------------------------------------------- writing the job

    def to_dict(self) -> dict:
        """A plain mapping (file names absolute) that ``Job.from_dict`` turns back into this job."""
        out: dict[str, Any] = {}
        if self.robot is not None:
            robot = {"model": self.robot.model}
            for name in ("coulomb_friction", "viscous_friction"):
                if getattr(self.robot, name) is not None:
                    robot[name] = _plain(getattr(self.robot, name))
            out["robot"] = robot if len(robot) > 1 else self.robot.model
        path: dict[str, Any] = {}
        if self.path.kind == "waypoints_file":
            path["waypoints_file"] = str(self.path.waypoints_file)
        elif self.path.kind == "waypoints":
            path["waypoints"] = [list(row) for row in self.path.waypoints]
        else:
            path["paper"] = self.path.paper
        if self.path.s is not None:
            path["s"] = list(self.path.s)
        out["path"] = path
        limits = {}
        for quantity, spec in self.limits.items():
            if spec.scale is not None:
                limits[quantity] = {"scale": _plain(spec.scale)}
            elif spec.lower is not None:
                limits[quantity] = {"max": _plain(spec.upper), "min": _plain(spec.lower)}
            else:
                limits[quantity] = _plain(spec.upper)
        if limits:
            out["limits"] = limits
        out.update(method=self.method, grid=_plain(self.grid), row_rule=self.row_rule, tolerance=self.tolerance,
                   start_speed=self.start_speed, end_speed=self.end_speed)
        if self.options:
            out["options"] = dict(self.options)
        output: dict[str, Any] = {"dt_s": self.output.dt_s}
        if self.output.trajectory:
            output["trajectory"] = [str(f) for f in self.output.trajectory]
        if self.output.plot is not None:
            output["plot"] = str(self.output.plot)
        if self.output.frame_id:
            output["frame_id"] = self.output.frame_id
        out["output"] = output
        return out

    def save(self, file) -> Path:
        """Write ``to_dict()`` as YAML (.yaml, .yml) or JSON (.json), to replay the job later."""
        file = Path(file)
        if file.suffix.lower() not in JOB_FORMATS:
            raise InvalidInput(f"job file {str(file)!r}: unknown extension {file.suffix!r}; use "
                               f"{', '.join(JOB_FORMATS)}.")
        if file.suffix.lower() == ".json":
            file.write_text(json.dumps(self.to_dict(), indent=2) + "\n")
        else:
            import yaml
            file.write_text(yaml.safe_dump(self.to_dict(), sort_keys=False, default_flow_style=None))
        return file

    def replace(self, **changes) -> "Job":
        return replace(self, **changes)

    def _where(self) -> str:
        return f"{self.source}: " if self.source is not None else ""

    def _label(self, key: str) -> str:
        return _flag_label(key, self.flag_names)


# ------------------------------------------------------------------------------------------- file reading

def read_job_file(file) -> Any:
    """The parsed content of a job file: JSON for .json, YAML otherwise (JSON is valid YAML too)."""
    file = Path(file)
    try:
        text = file.read_text()
    except UnicodeDecodeError as err:
        raise InvalidInput(f"{file}: not a text (YAML or JSON) file: {err}") from None
    if file.suffix.lower() == ".json":
        try:
            return json.loads(text)
        except json.JSONDecodeError as err:
            raise InvalidInput(f"{file}, line {err.lineno}, column {err.colno}: not valid JSON: {err.msg}.") \
                from None
    import yaml
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f", line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(err, "problem", None) or str(err)
        raise InvalidInput(f"{file}{where}: not valid YAML: {problem}.") from None


def load_robot(spec, key: str = "--robot", base_dir=None):
    """A built-in robot by name (``pathpacer.robots.BUILT_IN``) or a URDF file by path."""
    from . import robots
    from .robot import Robot

    name = str(spec).strip()
    if name.lower() in robots.BUILT_IN:
        return robots.BUILT_IN[name.lower()]()
    file = Path(name) if base_dir is None or Path(name).is_absolute() else Path(base_dir) / name
    if file.is_file():
        return Robot.from_urdf(file)
    known = ", ".join(robots.BUILT_IN)
    if name.lower().endswith(".urdf") or os.sep in name or "/" in name:
        raise InvalidInput(f"{key}: no URDF file at {str(file)!r}; give the path of a URDF file or a built-in robot "
                           f"name ({known}).")
    raise InvalidInput(f"{key}: unknown robot {name!r}; give a built-in name ({known}) or the path of a "
                       f"URDF file.")


def _split(line: str) -> list[str]:
    separator = "," if "," in line else ";" if ";" in line else None
    cells = [cell.strip() for cell in (line.split(separator) if separator else line.split())]
    if len(cells) > 1 and cells[-1] == "":     # a trailing separator
        cells = cells[:-1]
    return cells


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def read_waypoints(file, key: str = "--waypoints") -> tuple[np.ndarray, list[str] | None]:
    """Waypoints (m, n) [rad] from a CSV file, one row per waypoint and one column per joint, and the joint
    names of its header line (a first line that does not parse as numbers), or None without a header.

    Blank lines and lines starting with '#' are skipped; cells are separated by commas (or semicolons,
    or white space)."""
    file = Path(file)
    if not file.is_file():
        problem = "is not a file" if file.exists() else "does not exist"
        raise InvalidInput(f"{key}: the waypoint file {str(file)!r} {problem}.")
    try:
        text = file.read_text()
    except UnicodeDecodeError as err:
        raise InvalidInput(f"{file}: not a text (CSV) file: {err}") from None
    lines = [(number, line) for number, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise InvalidInput(f"{file}: the waypoint file is empty; give one row per waypoint and one column per "
                           f"joint [rad].")
    names = None
    first = _split(lines[0][1])
    if not all(_is_number(cell) for cell in first):
        names = first
        lines = lines[1:]
        if any(not name for name in names):
            raise InvalidInput(f"{file}: the header line has an empty joint name: {','.join(names)}.")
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
            try:
                row.append(float(cell))
            except ValueError:
                raise InvalidInput(f"{file}, line {number}, column {column}: {cell!r} is not a number; "
                                   f"waypoints are joint angles in rad.") from None
        rows.append(row)
    if len(rows) < 2:
        raise InvalidInput(f"{file}: {len(rows)} waypoint row(s); a path needs at least 2.")
    return np.array(rows, dtype=float), names


def match_columns(waypoints, names, robot, file, warn: Callable[[str], None]):
    """Reorder the columns to the robot's joint order when the header names the robot's joints."""
    n = robot.n_joints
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


def resolve_limits(specs: Mapping[str, LimitSpec], robot, where: str = "",
                   label: Callable[[str], str] = lambda key: key) -> Limits | None:
    """``Limits`` from per-quantity specs; a ``scale`` multiplies the robot's own limit of that quantity."""
    if not specs:
        return None
    own = robot.limits() if robot is not None else None
    values: dict[str, Any] = {}
    for quantity, spec in specs.items():
        if spec.scale is not None:
            key = label(f"limits.{quantity}.scale")
            if robot is None:
                raise InvalidJob(f"{where}{key}: a scale of the robot's own {quantity} limit needs a robot; give "
                                 f"the robot key, or the limit itself in {UNITS[quantity]}.", key=key,
                                 expected="a robot", value=_plain(spec.scale))
            base_upper, base_lower = getattr(own, quantity), getattr(own, f"min_{quantity}")
            if base_upper is None:
                raise InvalidJob(f"{where}{key}: the robot {robot.name!r} has no {quantity} limit of its own to "
                                 f"scale; give the limit itself in {UNITS[quantity]}.", key=key,
                                 expected=f"a {quantity} limit in {UNITS[quantity]}", value=_plain(spec.scale))
            scale = np.asarray(spec.scale, dtype=float)
            values[quantity] = np.asarray(base_upper, dtype=float) * scale
            if base_lower is not None:
                values[f"min_{quantity}"] = np.asarray(base_lower, dtype=float) * scale
        else:
            values[quantity] = spec.upper
            if spec.lower is not None:
                values[f"min_{quantity}"] = spec.lower
    return Limits(**values)


def _warn(message: str):
    warnings.warn(message, stacklevel=3)


def _check_joint_count(value, n: int, key: str, owner: str, where: str, label: str | None = None):
    if isinstance(value, tuple) and len(value) != n:
        label = label or key
        raise InvalidJob(f"{where}{label}: {len(value)} values given, but {owner} has {n} joints; give one value "
                         f"per joint or a single number for all.", key=key, expected=f"1 or {n} values",
                         value=list(value))


def _paper_path(name: str, robot, where: str, label: str = "path.paper") -> JointPath:
    try:
        from . import paths as named_paths
    except ImportError:
        raise InvalidJob(f"{where}{label}: named paths come from pathpacer.paths, which this installation "
                         f"of pathpacer does not have; give waypoints or waypoints_file instead.",
                         key="path.paper", expected="a named path of pathpacer.paths", value=name) from None
    paper = getattr(named_paths, "paper", None)
    if paper is None:
        raise InvalidJob(f"{where}{label}: pathpacer.paths has no paper() function in this version; give "
                         f"waypoints or waypoints_file instead.", key="path.paper",
                         expected="a named path of pathpacer.paths", value=name)
    try:
        accepts_robot = "robot" in inspect.signature(paper).parameters
    except (TypeError, ValueError):
        accepts_robot = False
    try:
        path = paper(name, robot=robot) if accepts_robot and robot is not None else paper(name)
    except (KeyError, ValueError, LookupError) as err:
        known = _known_paper_names(named_paths)
        detail = "" if known else f": {err}"
        raise InvalidJob(f"{where}{label}: pathpacer.paths has no path {name!r}"
                         f"{f' (known: {known})' if known else ''}{detail}.", key="path.paper",
                         expected=f"one of {known}" if known else "a named path", value=name) from None
    if not isinstance(path, JointPath):
        raise InvalidJob(f"{where}{label}: pathpacer.paths.paper({name!r}) gives a {type(path).__name__}, "
                         f"not a JointPath; job files plan joint paths only in this version.", key="path.paper",
                         expected="a named joint path", value=name)
    if robot is not None and path.n_joints != robot.n_joints:
        raise InvalidJob(f"{where}{label}: the path {name!r} has {path.n_joints} joints but the robot "
                         f"{robot.name!r} has {robot.n_joints}.", key="path.paper",
                         expected=f"a path of {robot.n_joints} joints", value=name)
    return path


def _known_paper_names(module) -> str:
    for attribute in ("PAPER_PATHS", "NAMES", "PATHS"):
        names = getattr(module, attribute, None)
        if isinstance(names, (Mapping, tuple, list)):
            return ", ".join(map(str, names))
    return ""


def _grid_argument(grid):
    return np.asarray(grid, dtype=float) if isinstance(grid, tuple) else grid


def _plain(value):
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def _flag_label(key: str, flag_names: Mapping[str, str]) -> str:
    """``key``, or ``--flag (key)`` when a CLI flag set it (or the section holding it)."""
    for dotted, flag in flag_names.items():
        if key == dotted or key.startswith(dotted + ".") or key.startswith(dotted + "["):
            return f"{flag} ({key})"
    return key


def _with_overrides(data: dict, overrides: Mapping[str, Any]) -> dict:
    """``data`` with each dotted key of ``overrides`` set (None removes it); nested mappings are copied."""
    for dotted, value in overrides.items():
        parts = dotted.split(".")
        node = data
        for depth, part in enumerate(parts[:-1]):
            child = node.get(part)
            if part == "robot" and depth == 0 and isinstance(child, str):
                child = {"model": child}
            if not isinstance(child, Mapping):
                if value is None:
                    node = None
                    break
                child = {}
            node[part] = dict(child)
            node = node[part]
        if node is None:
            continue
        if value is None:
            node.pop(parts[-1], None)
        else:
            node[parts[-1]] = value
    return data


# ------------------------------------------------------------------------------------------- validation

class _Reader:
    """Validates a job mapping; every error names the key path, the expectation and the value."""

    def __init__(self, source, flag_names: Mapping[str, str]):
        self.where = f"{source}: " if source is not None else ""
        self.flag_names = dict(flag_names)

    def label(self, key: str) -> str:
        return _flag_label(key, self.flag_names)

    def fail(self, key: str, expected: str, value, hint: str = ""):
        shown = repr(value)
        if len(shown) > 80:
            shown = shown[:77] + "..."
        label = self.label(key) if key else "the job"
        raise InvalidJob(f"{self.where}{label}: expected {expected}, got {shown}{hint}.", key=key,
                         expected=expected, value=value)

    def keys(self, mapping: Mapping, allowed: tuple[str, ...], prefix: str):
        for key in mapping:
            if key not in allowed:
                close = difflib.get_close_matches(str(key), allowed, n=1)
                full = f"{prefix}{key}"
                suggestion = f"; did you mean {prefix}{close[0]!r}?" if close else ""
                raise InvalidJob(f"{self.where}{self.label(full)}: unknown key{suggestion} (known keys here: "
                                 f"{', '.join(allowed)}).", key=full, expected=f"one of {', '.join(allowed)}",
                                 value=key)

    # ------------------------------------------------------------------ scalars

    def number(self, value, key: str, expected: str, low=None, high=None, low_open=False, high_open=False):
        if isinstance(value, bool) or value is None:
            self.fail(key, expected, value)
        if isinstance(value, str):
            try:
                value = float(value.strip())
            except ValueError:
                self.fail(key, expected, value)
        if not isinstance(value, (int, float, np.integer, np.floating)):
            self.fail(key, expected, value)
        number = float(value)
        if not np.isfinite(number):
            self.fail(key, expected, value)
        if low is not None and (number < low or (low_open and number == low)):
            self.fail(key, expected, value)
        if high is not None and (number > high or (high_open and number == high)):
            self.fail(key, expected, value)
        return number

    def text(self, value, key: str, expected: str) -> str:
        if not isinstance(value, str) or not value.strip():
            self.fail(key, expected, value)
        return value.strip()

    def choice(self, value, key: str, allowed) -> str:
        if not isinstance(value, str) or value not in allowed:
            self.fail(key, f"one of {', '.join(map(repr, allowed))}", value)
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
        """A number, or a list of numbers (one per joint): float or tuple of floats."""
        if isinstance(value, (list, tuple)):
            if not value:
                self.fail(key, f"{expected}, or a non-empty list of them (one per joint)", value)
            return tuple(self.number(item, f"{key}[{i}]", expected, **bounds) for i, item in enumerate(value))
        return self.number(value, key, f"{expected} (or a list of them, one per joint)", **bounds)

    # ------------------------------------------------------------------ sections

    def job(self, data: dict, base: Path, source: Path | None) -> Job:
        if "sweep" in data:
            raise InvalidJob(f"{self.where}sweep: this file is a sweep, a template of several jobs; plan them with "
                             f"`pathpacer batch FILE` (docs/batch.md) or expand them with pathpacer.sweep.expand.",
                             key="sweep", expected="one job (no sweep key)", value=data["sweep"])
        self.keys(data, _TOP_KEYS, "")
        from .planner import METHODS, ROW_RULES, plan

        robot = self.robot(data["robot"], base) if data.get("robot") is not None else None
        if data.get("path") is None:
            self.fail("path", "a path: a mapping with one of waypoints_file, waypoints, paper (or the flag "
                      "--waypoints FILE.csv)", data.get("path"))
        path = self.path(data["path"], base)
        limits = self.limits(data.get("limits"))
        changes: dict[str, Any] = {}
        if "method" in data:
            changes["method"] = self.choice(data["method"], "method", METHODS)
        if "grid" in data:
            changes["grid"] = self.grid(data["grid"])
        if "row_rule" in data:
            changes["row_rule"] = self.choice(data["row_rule"], "row_rule", ROW_RULES)
        if "tolerance" in data:
            changes["tolerance"] = self.number(data["tolerance"], "tolerance",
                                               "a fraction in [0, 1) (0.001 = 0.1 %)", low=0.0, high=1.0,
                                               high_open=True)
        for key in ("start_speed", "end_speed"):
            if key in data:
                changes[key] = self.number(data[key], key, "a path speed ṡ ≥ 0 [1/s] (0 = rest)", low=0.0)
        if data.get("options") is not None:
            changes["options"] = self.options(data["options"], plan)
        output = self.output(data.get("output"), base)
        return Job(path=path, robot=robot, limits=limits, output=output, source=source, **changes)

    def robot(self, value, base: Path) -> RobotSpec:
        if isinstance(value, str):
            return RobotSpec(self._model(value, "robot", base))
        if not isinstance(value, Mapping):
            self.fail("robot", "a built-in robot name or URDF file (a string), or a mapping with model and "
                      "friction overrides", value)
        self.keys(value, _ROBOT_KEYS, "robot.")
        if "model" not in value:
            self.fail("robot.model", "a built-in robot name or the path of a URDF file", None)
        friction = {}
        for name, unit in (("coulomb_friction", "N·m"), ("viscous_friction", "N·m·s/rad")):
            if value.get(name) is not None:
                friction[name] = self.per_joint(value[name], f"robot.{name}", f"a number ≥ 0 [{unit}]", low=0.0)
        return RobotSpec(self._model(value["model"], "robot.model", base), **friction)

    def _model(self, value, key: str, base: Path) -> str:
        from . import robots
        name = self.text(value, key, "a built-in robot name or the path of a URDF file (a string)")
        if name.lower() in robots.BUILT_IN:
            return name.lower()
        file = Path(os.path.expanduser(name))
        file = file if file.is_absolute() else base / file
        looks_like_a_file = name.lower().endswith(".urdf") or "/" in name or os.sep in name
        return str(file) if file.is_file() or looks_like_a_file else name

    def path(self, value, base: Path) -> PathSpec:
        if not isinstance(value, Mapping):
            self.fail("path", "a mapping with one of waypoints_file, waypoints, paper", value)
        self.keys(value, _PATH_KEYS, "path.")
        kinds = [kind for kind in PATH_KINDS if value.get(kind) is not None]
        if len(kinds) != 1:
            self.fail("path", "exactly one of path.waypoints_file, path.waypoints, path.paper", dict(value))
        kind = kinds[0]
        if kind == "task_space":
            raise InvalidJob(f"{self.where}path.task_space: task-space paths are not supported by job files yet; "
                             f"give joint waypoints (path.waypoints or path.waypoints_file) or a named path "
                             f"(path.paper).", key="path.task_space", expected="not supported yet",
                             value=value["task_space"])
        s = self.parameters(value["s"]) if value.get("s") is not None else None
        if kind == "paper":
            if s is not None:
                self.fail("path.s", "no s with a named path (it has its own parametrisation)", value["s"])
            paper = value["paper"]
            if isinstance(paper, (int, float)) and not isinstance(paper, bool):
                paper = str(paper)
            return PathSpec("paper", paper=self.text(paper, "path.paper", "the name of a path (a string)"))
        if kind == "waypoints_file":
            return PathSpec(kind, waypoints_file=self.file(value[kind], "path.waypoints_file", base), s=s)
        return PathSpec(kind, waypoints=self.waypoints(value[kind]), s=s)

    def waypoints(self, value) -> tuple[tuple[float, ...], ...]:
        key = "path.waypoints"
        expected = "a list of at least 2 waypoints, each a list of joint angles [rad]"
        if not isinstance(value, (list, tuple)) or len(value) < 2:
            self.fail(key, expected, value)
        rows = []
        for i, row in enumerate(value):
            if not isinstance(row, (list, tuple)) or not row:
                self.fail(f"{key}[{i}]", "a list of joint angles [rad], one per joint", row)
            if rows and len(row) != len(rows[0]):
                self.fail(f"{key}[{i}]", f"{len(rows[0])} joint angles, as in {key}[0]", row)
            rows.append(tuple(self.number(x, f"{key}[{i}][{j}]", "a joint angle [rad] (a number)")
                              for j, x in enumerate(row)))
        return tuple(rows)

    def parameters(self, value) -> tuple[float, ...]:
        key = "path.s"
        if not isinstance(value, (list, tuple)) or len(value) < 2:
            self.fail(key, "a list of increasing path parameters, one per waypoint", value)
        s = tuple(self.number(x, f"{key}[{i}]", "a path parameter (a number)") for i, x in enumerate(value))
        for i in range(1, len(s)):
            if s[i] <= s[i - 1]:
                self.fail(f"{key}[{i}]", f"a value > {key}[{i - 1}] = {s[i - 1]:g} (increasing)", value[i])
        return s

    def limits(self, value) -> dict[str, LimitSpec]:
        if value is None:
            return {}
        if not isinstance(value, Mapping):
            self.fail("limits", f"a mapping of {', '.join(QUANTITIES)}", value)
        self.keys(value, QUANTITIES, "limits.")
        out = {}
        for quantity in QUANTITIES:
            if value.get(quantity) is not None:
                out[quantity] = self.limit(value[quantity], quantity)
        return out

    def limit(self, value, quantity: str) -> LimitSpec:
        key = f"limits.{quantity}"
        unit = UNITS[quantity]
        positive = f"a positive number [{unit}]"
        if isinstance(value, str) and value.strip().endswith("%"):
            percent = self.number(value.strip()[:-1], key, "a percentage of the robot's own limit, e.g. '80%'",
                                  low=0.0, low_open=True)
            return LimitSpec(scale=percent / 100.0)
        if isinstance(value, Mapping):
            self.keys(value, _LIMIT_FORM_KEYS, f"{key}.")
            if "scale" in value:
                if len(value) > 1:
                    self.fail(key, "either {scale: ...} or {max: ..., min: ...}, not both", dict(value))
                return LimitSpec(scale=self.per_joint(value["scale"], f"{key}.scale",
                                                      "a positive factor of the robot's own limit (0.8 = 80 %)",
                                                      low=0.0, low_open=True))
            if "max" not in value:
                self.fail(f"{key}.max", positive, None)
            upper = self.per_joint(value["max"], f"{key}.max", positive, low=0.0, low_open=True)
            lower = None
            if value.get("min") is not None:
                lower = self.per_joint(value["min"], f"{key}.min", f"a negative number [{unit}]", high=0.0,
                                       high_open=True)
            return LimitSpec(upper=upper, lower=lower)
        return LimitSpec(upper=self.per_joint(value, key, positive, low=0.0, low_open=True))

    def grid(self, value):
        if isinstance(value, (list, tuple)):
            points = tuple(self.number(x, f"grid[{i}]", "a grid point (a number)") for i, x in enumerate(value))
            if len(points) < 3:
                self.fail("grid", "a number of intervals ≥ 2, or a list of at least 3 grid points", value)
            for i in range(1, len(points)):
                if points[i] <= points[i - 1]:
                    self.fail(f"grid[{i}]", f"a value > grid[{i - 1}] = {points[i - 1]:g} (increasing)", value[i])
            return points
        number = self.number(value, "grid", "a number of intervals (an integer ≥ 2) or a list of grid points",
                             low=2.0)
        if not number.is_integer():
            self.fail("grid", "a number of intervals (an integer ≥ 2) or a list of grid points", value)
        return int(number)

    def options(self, value, plan) -> dict:
        if not isinstance(value, Mapping):
            self.fail("options", "a mapping of further keyword arguments of pathpacer.plan", value)
        allowed = tuple(name for name, parameter in inspect.signature(plan).parameters.items()
                        if name not in _OWN_PLAN_ARGUMENTS and parameter.kind is not parameter.VAR_KEYWORD)
        for key in value:
            if key in _OWN_PLAN_ARGUMENTS:
                raise InvalidJob(f"{self.where}{self.label(f'options.{key}')}: {key} has a key of its own; write "
                                 f"it as {key}: at the top level of the job.", key=f"options.{key}",
                                 expected=f"one of {', '.join(allowed)}", value=key)
        self.keys(value, allowed, "options.")
        return dict(value)

    def output(self, value, base: Path) -> OutputSpec:
        if value is None:
            return OutputSpec()
        if not isinstance(value, Mapping):
            self.fail("output", f"a mapping of {', '.join(_OUTPUT_KEYS)}", value)
        self.keys(value, _OUTPUT_KEYS, "output.")
        changes: dict[str, Any] = {}
        if value.get("dt_s") is not None and value.get("rate_hz") is not None:
            self.fail("output", "either dt_s or rate_hz, not both",
                      {"dt_s": value["dt_s"], "rate_hz": value["rate_hz"]})
        if value.get("dt_s") is not None:
            changes["dt_s"] = self.number(value["dt_s"], "output.dt_s", "a sampling step > 0 [s], e.g. 0.001",
                                          low=0.0, low_open=True)
        if value.get("rate_hz") is not None:
            changes["dt_s"] = 1.0 / self.number(value["rate_hz"], "output.rate_hz",
                                                "a sampling rate > 0 [Hz], e.g. 1000", low=0.0, low_open=True)
        trajectory = value.get("trajectory")
        if trajectory is not None:
            files = trajectory if isinstance(trajectory, (list, tuple)) else [trajectory]
            key = "output.trajectory"
            changes["trajectory"] = tuple(
                self.file(f, key if len(files) == 1 and not isinstance(trajectory, (list, tuple)) else f"{key}[{i}]",
                          base, TRAJECTORY_FORMATS) for i, f in enumerate(files))
        if value.get("plot") is not None:
            changes["plot"] = self.file(value["plot"], "output.plot", base, PLOT_FORMATS)
        if value.get("frame_id") is not None:
            if not isinstance(value["frame_id"], str):
                self.fail("output.frame_id", "a string (the header frame of the ROS message)", value["frame_id"])
            changes["frame_id"] = value["frame_id"]
        return OutputSpec(**changes)
