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

import inspect
import json
import os
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from .errors import InvalidInput, VerificationFailed
from .export import TRAJECTORY_FORMATS
from .inputs import (MAX_GRID_INTERVALS, InvalidJob, LimitSpec, Naming, PayloadSpec, RobotSpec, ToolPathSpec,
                     Validator, check_joint_count, load_robot, match_columns, paper_path, parse_frame_spec,
                     parse_limit, parse_tool_path, plain, read_waypoints, resolve_limits, robot_model)
from .kinds import JOINT_KINDS
from .limits import Limits
from .path import WAYPOINT_SHAPES, JointPath
from .trajectory import MAX_SAMPLES

__all__ = ["Job", "InvalidJob", "RobotSpec", "PathSpec", "LimitSpec", "OutputSpec", "read_job_file", "load_robot",
           "read_waypoints", "resolve_limits"]

JOB_FORMATS = (".yaml", ".yml", ".json")
PLOT_FORMATS = (".png", ".pdf", ".svg")
PATH_KINDS = ("waypoints_file", "waypoints", "paper", "task_space")
DEFAULT_DT_S = 1e-3
#: The shortest sampling step [s] of a trajectory file: 1 µs, far below any controller's period (ROS time is
#: counted in ns, and a step near 1 ns would be rounded away).
MIN_DT_S = 1e-6

_TOP_KEYS = ("robot", "path", "limits", "method", "solver", "grid", "row_rule", "tolerance", "start_speed", "end_speed",
             "start_acceleration", "end_acceleration", "stops", "dwell_s", "options", "output")
_STOP_KEYS = ("s", "waypoint", "dwell_s")
_ROBOT_KEYS = ("model", "coulomb_friction", "viscous_friction", "joints", "locked", "joint_limits", "payload",
               "gravity", "base_rpy")
_PAYLOAD_KEYS = ("mass_kg", "com_m", "inertia", "frame")
#: the text form of a payload (flag --payload, key robot.payload)
PAYLOAD_FORM = "MASS[,X,Y,Z[,IXX,IXY,IXZ,IYY,IYZ,IZZ]][@LINK]: mass [kg], centre of mass [m], inertia [kg·m²], link"
_PATH_KEYS = PATH_KINDS + ("s", "shape")
_OUTPUT_KEYS = ("dt_s", "rate_hz", "trajectory", "plot", "frame_id", "with_effort")
#: the plan() arguments with a key of their own; ``options`` passes any other keyword of plan() through
_OWN_PLAN_ARGUMENTS = ("path", "limits", "robot", "method", "solver", "grid", "start_speed", "end_speed", "row_rule",
                       "tolerance", "progress", "start_acceleration", "end_acceleration", "stops", "dwell_s")


def _raise_unless_passed(result, samples, findings=None):
    """VerificationFailed, naming the failing findings, unless ``samples`` of ``result`` pass their check."""
    from .check import check_plan_samples, format_findings, passed
    findings = check_plan_samples(result, samples) if findings is None else findings
    if passed(findings):
        return
    robot = result.trajectory.robot
    names = robot.joint_names if robot is not None else result.trajectory.path.joint_names
    raise VerificationFailed("the samples fail the check `pathpacer check FILE` makes of a trajectory file, "
                             "although the plan's dense check passed; nothing written. This is a defect of "
                             "pathpacer: please report it with the job (its flags or job file).\n"
                             + format_findings(findings, names), report=result.report, result=result)


# ------------------------------------------------------------------------------------------- the job

@dataclass(frozen=True)
class PathSpec:
    """One of: ``waypoints_file`` (CSV, one row per waypoint), ``waypoints`` (m, n) [rad] inline, ``paper``
    (a named path of ``pathpacer.paths.paper``), ``task_space`` (a tool path, ``inputs.ToolPathSpec``).
    ``s``: the waypoints' path parameters (default: chord length)."""

    kind: str
    waypoints_file: Path | None = None
    waypoints: tuple[tuple[float, ...], ...] | None = None
    paper: str | None = None
    s: tuple[float, ...] | None = None
    shape: str = "quintic"      # of the interpolant through waypoints: quintic or monotone (JointPath.from_waypoints)
    task_space: ToolPathSpec | None = None   # a tool path: lines through points, blended corners

    def describe(self) -> str:
        if self.kind == "waypoints_file":
            return f"waypoints from {self.waypoints_file}"
        if self.kind == "waypoints":
            return f"{len(self.waypoints)} inline waypoints"
        if self.kind == "task_space":
            return self.task_space.describe()
        return f"paper path {self.paper!r}"


@dataclass(frozen=True)
class StopSpec:
    """A stop along the path: at path parameter ``s`` or at waypoint number ``waypoint`` (1-based, of a waypoint
    path), for ``dwell_s`` [s] (None: the job's ``dwell_s``)."""

    s: float | None = None
    waypoint: int | None = None
    dwell_s: float | None = None

    def plain(self):
        if self.dwell_s is None and self.waypoint is None:
            return self.s
        out = {"s": self.s} if self.waypoint is None else {"waypoint": self.waypoint}
        return out if self.dwell_s is None else {**out, "dwell_s": self.dwell_s}


@dataclass(frozen=True)
class OutputSpec:
    """``dt_s`` sampling step [s] of the exported trajectory; ``trajectory`` files (format by extension: .csv,
    .json, .npz, .yaml = ROS 2 JointTrajectory, .goal.yaml = FollowJointTrajectory goal); ``plot`` file (.png,
    .pdf, .svg); ``frame_id`` of the ROS header; ``with_effort``: fill the ROS messages' effort (torques)."""

    dt_s: float = DEFAULT_DT_S
    trajectory: tuple[Path, ...] = ()
    plot: Path | None = None
    frame_id: str = ""
    with_effort: bool = False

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
    frames: tuple = ()    # FrameSpec of each frame point's Cartesian limits (limits.tool, then limits.frames)
    method: str = "linear"
    solver: str | None = None   # the backend by name (pathpacer.solvers.BACKENDS); None: the method's default
    grid: int | tuple[float, ...] = 100
    row_rule: str = "safe"
    tolerance: float = 1e-3
    start_speed: float = 0.0
    end_speed: float = 0.0
    start_acceleration: float | str | None = None   # s̈ [1/s²] or "free"; None: plan()'s default
    end_acceleration: float | str | None = None
    stops: tuple[StopSpec, ...] = ()
    dwell_s: float = 0.0
    options: Mapping[str, Any] = field(default_factory=dict)
    output: OutputSpec = field(default_factory=OutputSpec)
    source: Path | None = None
    #: the CLI flag of each key (errors name the flag), e.g. {"limits.torque": "--max-torque"}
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
        removes the key); ``flag_names``: the CLI flag of each key, named in its errors instead of the key."""
        reader = _Reader(Naming(Path(source) if source is not None else None, dict(flag_names or {})))
        if data is None:
            data = {}
        if not isinstance(data, Mapping):
            reader.fail("", "a mapping of keys (robot, path, limits, ...)", data)
        data = _with_overrides(dict(data), overrides or {})
        base = Path(base_dir) if base_dir is not None else Path.cwd()
        try:
            job = reader.job(data, base, Path(source) if source is not None else None)
        except RecursionError:
            raise InvalidJob(f"{reader.naming('')}: lists or mappings nested too deeply; a job nests a few levels "
                             f"(docs/job-file.md).", key="", expected="a job mapping") from None
        return replace(job, flag_names=dict(flag_names or {}))

    @property
    def naming(self) -> Naming:
        """How this job's messages name its inputs (by flag where a flag set them, else by key)."""
        return Naming(self.source, self.flag_names)

    # ----------------------------------------------------------------------------------- running

    def load_robot(self):
        """The robot of the job (with its friction overrides), or None."""
        return load_robot(self.robot, self.naming) if self.robot is not None else None

    def build_path(self, robot=None, warn: Callable[[str], None] | None = None) -> JointPath:
        """The JointPath of the job (waypoints matched to the robot's joints when there is one)."""
        warn = warn or _warn
        spec = self.path
        naming = self.naming
        names = list(robot.joint_names) if robot is not None else None
        if spec.kind == "paper":
            return paper_path(spec.paper, robot, naming)
        if spec.kind == "task_space":
            return spec.task_space.build(robot, naming)
        if spec.kind == "waypoints_file":
            waypoints, header = read_waypoints(spec.waypoints_file, naming)
            if robot is not None:
                waypoints = match_columns(waypoints, header, robot, spec.waypoints_file, warn)
            elif header is not None:
                names = header
            label = str(spec.waypoints_file)
        else:
            waypoints = np.array(spec.waypoints, dtype=float)
            label = naming("path.waypoints")
            if robot is not None and waypoints.shape[1] != robot.n_joints:
                raise InvalidJob(f"{label}: {waypoints.shape[1]} values per waypoint, but the robot "
                                 f"{robot.name!r} has {robot.n_joints} joints ({', '.join(robot.joint_names)}); "
                                 f"give one value per joint [rad].", key="path.waypoints",
                                 expected=f"{robot.n_joints} values per row", value=waypoints.shape[1])
        if spec.s is not None and len(spec.s) != waypoints.shape[0]:
            raise InvalidJob(f"{naming('path.s')}: {len(spec.s)} values, but there are {waypoints.shape[0]} "
                             f"waypoints in {label}; give one path parameter per waypoint.", key="path.s",
                             expected=f"{waypoints.shape[0]} values", value=list(spec.s))
        return JointPath.from_waypoints(waypoints, s=spec.s, joint_names=names, shape=spec.shape)

    def resolve_limits(self, robot=None, n_joints: int | None = None) -> Limits | None:
        """The job's limits as ``Limits`` (shares applied to the robot's own, frame limits on its model); None
        when the job sets none."""
        n = n_joints if n_joints is not None else robot.n_joints if robot is not None else None
        if n is None:
            n = self.build_path().n_joints
        limits = resolve_limits(self.limits, robot, n, self.naming)
        if not self.frames:
            return limits
        if robot is None:
            key = "limits.tool" if self.naming.flag("limits.tool") else "limits.frames"
            raise InvalidJob(f"{self.naming(key)}: a frame limit needs a robot model; give "
                             f"{self.naming.ask('robot.model', 'NAME_OR_URDF')}.", key=key, expected="a robot")
        frames = tuple(spec.resolve(robot, self.naming) for spec in self._frames(robot))
        return (limits or Limits()).replace(frames=frames)

    def _frames(self, robot) -> tuple:
        """The frame specs, ``limits.tool`` without a frame of its own limiting what follows a tool path (its frame,
        and its point unless the tool limits give one)."""
        if self.path.kind != "task_space":
            return self.frames
        frame, point = self.path.task_space.tool(robot)
        return tuple(replace(spec, frame=frame, point=spec.point if any(spec.point) else point)
                     if spec.key == "limits.tool" and spec.frame is None else spec for spec in self.frames)

    def plan(self, warn: Callable[[str], None] | None = None, progress: Callable[[str], None] | None = None):
        """Plan the job without writing anything; returns the PlanResult. ``progress``: see ``plan()``."""
        from .planner import plan

        self.check_outputs()
        robot = self.load_robot()
        path = self.build_path(robot, warn)
        limits = self.resolve_limits(robot, path.n_joints)
        self._check_limits_fit(limits, robot)
        stops, dwell = self._stops(path)
        return plan(path, limits, robot=robot, method=self.method, solver=self.solver, grid=_grid_argument(self.grid),
                    start_speed=self.start_speed, end_speed=self.end_speed, row_rule=self.row_rule,
                    tolerance=self.tolerance, start_acceleration=self.start_acceleration,
                    end_acceleration=self.end_acceleration, stops=stops, dwell_s=dwell, **dict(self.options),
                    progress=progress)

    def _stops(self, path: JointPath) -> tuple[list[float], list[float]]:
        """The stops' path parameters (a waypoint's from the path) and dwell times [s]."""
        s, dwell = [], []
        for i, stop in enumerate(self.stops):
            if stop.waypoint is None:
                s.append(stop.s)
            else:
                key = f"stops[{i}].waypoint"
                count = 0 if path.waypoint_s is None else path.waypoint_s.size
                if count == 0:
                    raise InvalidJob(f"{self.naming(key)}: a stop at a waypoint needs a path through waypoints "
                                     f"(path.waypoints_file, path.waypoints or path.task_space), not "
                                     f"{self.path.describe()}; give the stop's path parameter s instead.", key=key,
                                     expected="a waypoint path", value=stop.waypoint)
                if not 1 < stop.waypoint < count:
                    raise InvalidJob(f"{self.naming(key)}: waypoint {stop.waypoint} is not inside the path, whose "
                                     f"waypoints are 1 to {count}; a stop lies between the first and the last (the "
                                     f"ends are at rest with start_speed and end_speed 0).", key=key,
                                     expected=f"an integer from 2 to {count - 1}", value=stop.waypoint)
                s.append(float(path.waypoint_s[stop.waypoint - 1]))
            dwell.append(self.dwell_s if stop.dwell_s is None else stop.dwell_s)
        return s, dwell

    def _check_limits_fit(self, limits: Limits | None, robot):
        """What plan() would refuse, said in the job's (or the command line's) own terms."""
        naming = self.naming
        robot_form = naming.ask("robot.model", "NAME_OR_URDF")
        if limits is None and robot is None:
            raise InvalidJob(f"no limits to plan with: give a robot ({robot_form}), whose own limits apply, or "
                             f"limits ({naming.ask('limits.velocity', 'V')}, "
                             f"{naming.ask('limits.acceleration', 'A')}).", key="limits", expected="limits or a robot")
        for name, kind in JOINT_KINDS.items():
            if limits is None or getattr(limits, name) is None:
                continue
            key = f"limits.{name}"
            if kind.needs_smooth_profile and self.method != "bspline":
                raise InvalidJob(f"{naming(key)}: a {name} limit needs a smooth speed profile, and method "
                                 f"{self.method!r} has a piecewise-linear one; give {naming.ask('method', 'bspline')}.",
                                 key=key, expected="method bspline", value=self.method)
            if kind.needs_robot and robot is None:
                raise InvalidJob(f"{naming(key)}: a {name} limit needs a robot model; give {robot_form}.", key=key,
                                 expected="a robot")

    def run(self, write: bool = True, warn: Callable[[str], None] | None = None):
        """Plan the job and (``write``) write its trajectory files and plot; returns the PlanResult."""
        result = self.plan(warn)
        if write:
            self.write_outputs(result)
        return result

    def sample(self, result):
        """The result sampled at the job's output rate (last sample exactly at the end of the motion)."""
        count = result.duration_s / self.output.dt_s
        if count > MAX_SAMPLES:
            key = "output.dt_s"
            raise InvalidJob(f"{self.naming(key)}: a step of {self.output.dt_s:g} s gives {count:.3g} samples of "
                             f"the {result.duration_s:.4g} s motion, more than the {MAX_SAMPLES:.0e} a trajectory "
                             f"file may hold; give a step of at least {result.duration_s / MAX_SAMPLES:.2g} s "
                             f"(0.001 s is 1 kHz).", key=key, expected=f"at most {MAX_SAMPLES} samples",
                             value=self.output.dt_s)
        return result.sample(self.output.dt_s)

    def write_outputs(self, result, samples=None, findings=None) -> list[Path]:
        """Write the trajectory files and the plot of ``result``; returns the files written. All or none: each
        is written beside its final name first and renamed when all are done, so a failing one leaves no
        other behind (and files there before stay as they were).

        The samples are checked first as `pathpacer check` checks a file (``check.check_plan_samples``, or the
        ``findings`` it gave for them); samples that fail it (the plan's dense check passed: a defect of
        pathpacer's) raise VerificationFailed, and nothing is written."""
        parts: list[tuple[Path, Path]] = []

        def partial(file: Path) -> Path:
            parts.append((file.with_name(f".pathpacer-partial-{file.name}"), file))
            return parts[-1][0]

        if self.output.trajectory:
            samples = samples if samples is not None else self.sample(result)
            _raise_unless_passed(result, samples, findings)
        try:
            if self.output.trajectory:
                for file in self.output.trajectory:
                    samples.save(partial(file), frame_id=self.output.frame_id, with_effort=self.output.with_effort)
            if self.output.plot is not None:
                from .plot import plot_result
                plot_result(result, partial(self.output.plot), dt_s=min(self.output.dt_s, result.duration_s / 1000))
        except BaseException:
            for part, _ in parts:
                part.unlink(missing_ok=True)
            raise
        for part, file in parts:
            os.replace(part, file)
        return [file for _, file in parts]

    def check_outputs(self):
        """Fail before planning if an output folder does not exist, or an output would overwrite one of the job's
        own inputs (the job file, its waypoints, the URDF, the joint_limits.yaml) or another output."""
        files = [("output.trajectory", f) for f in self.output.trajectory]
        if self.output.plot is not None:
            files.append(("output.plot", self.output.plot))
        inputs = self._input_files()
        for i, (key, file) in enumerate(files):
            if file.resolve() in inputs:
                raise InvalidJob(f"{self.naming(key)}: {str(file)!r} is {inputs[file.resolve()]}, which the job reads; "
                                 f"writing the output there would overwrite it: give the output another name.",
                                 key=key, expected="a file name of its own", value=str(file))
            if any(earlier.resolve() == file.resolve() for _, earlier in files[:i]):
                raise InvalidJob(f"{self.naming(key)}: {str(file)!r} is named twice as an output; give each output a "
                                 f"name of its own.", key=key, expected="a file name of its own", value=str(file))
            if file.is_dir():
                raise InvalidJob(f"{self.naming(key)}: {str(file)!r} is a folder; give a file name.", key=key,
                                 expected="a file name", value=str(file))
            if not file.parent.is_dir():
                raise InvalidJob(f"{self.naming(key)}: the folder {str(file.parent)!r} of {str(file)!r} does not "
                                 f"exist; create it or write elsewhere.", key=key,
                                 expected="a file in an existing folder", value=str(file))

    def _input_files(self) -> dict[Path, str]:
        """The files the job reads, resolved, and what each is (for the message of an output that would replace
        one)."""
        given = [(self.source, "the job file"),
                 (self.path.waypoints_file, f"its waypoints file ({self.naming('path.waypoints_file')})")]
        if self.robot is not None:
            given += [(self.robot.model, f"its URDF ({self.naming('robot.model')})"),
                      (self.robot.joint_limits, f"its joint_limits.yaml ({self.naming('robot.joint_limits')})")]
        return {Path(file).resolve(): what for file, what in reversed(given) if file and Path(file).is_file()}

    # ----------------------------------------------------------------------------------- writing the job

    def to_dict(self) -> dict:
        """A plain mapping (file names absolute) that ``Job.from_dict`` turns back into this job."""
        out: dict[str, Any] = {}
        if self.robot is not None:
            out["robot"] = self.robot.plain()
        path: dict[str, Any] = {}
        if self.path.kind == "waypoints_file":
            path["waypoints_file"] = str(self.path.waypoints_file)
        elif self.path.kind == "waypoints":
            path["waypoints"] = [list(row) for row in self.path.waypoints]
        elif self.path.kind == "task_space":
            path["task_space"] = self.path.task_space.plain()
        else:
            path["paper"] = self.path.paper
        if self.path.s is not None:
            path["s"] = list(self.path.s)
        if self.path.shape != "quintic":
            path["shape"] = self.path.shape
        out["path"] = path
        if self.limits or self.frames:
            out["limits"] = {quantity: spec.plain() for quantity, spec in self.limits.items()}
            if self.frames:
                out["limits"]["frames"] = [spec.plain() for spec in self.frames]
        out.update(method=self.method, grid=plain(self.grid), row_rule=self.row_rule, tolerance=self.tolerance,
                   start_speed=self.start_speed, end_speed=self.end_speed)
        if self.solver is not None:
            out["solver"] = self.solver
        for key in ("start_acceleration", "end_acceleration"):
            if getattr(self, key) is not None:
                out[key] = getattr(self, key)
        if self.stops:
            out["stops"] = [stop.plain() for stop in self.stops]
        if self.dwell_s:
            out["dwell_s"] = self.dwell_s
        if self.options:
            out["options"] = dict(self.options)
        output: dict[str, Any] = {"dt_s": self.output.dt_s}
        if self.output.trajectory:
            output["trajectory"] = [str(f) for f in self.output.trajectory]
        if self.output.plot is not None:
            output["plot"] = str(self.output.plot)
        if self.output.frame_id:
            output["frame_id"] = self.output.frame_id
        if self.output.with_effort:
            output["with_effort"] = True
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


# ------------------------------------------------------------------------------------------- file reading

def read_job_file(file) -> Any:
    """The parsed content of a job file: JSON for .json, YAML otherwise (JSON is valid YAML too)."""
    file = Path(file)
    try:
        text = file.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as err:
        raise InvalidInput(f"{file}: not a text (YAML or JSON) file: {err}") from None
    try:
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
    except RecursionError:
        raise InvalidInput(f"{file}: lists or mappings nested too deeply to read; a job file nests a few levels "
                           f"(docs/job-file.md).") from None


def _warn(message: str):
    warnings.warn(message, stacklevel=3)


def _grid_argument(grid):
    return np.asarray(grid, dtype=float) if isinstance(grid, tuple) else grid


def robot_spec(value, naming: Naming | None = None, base_dir=None) -> RobotSpec:
    """A validated RobotSpec from the ``robot`` key's value (a name, or a mapping of the keys in docs/job-file.md);
    relative file names from ``base_dir`` (default: the working directory)."""
    return _Reader(naming or Naming()).robot(value, Path(base_dir) if base_dir is not None else Path.cwd())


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

class _Reader(Validator):
    """Validates a job mapping; every error names the key path (or the flag that set it), the expectation and
    the value."""

    # ------------------------------------------------------------------ sections

    def job(self, data: dict, base: Path, source: Path | None) -> Job:
        if "sweep" in data:
            raise InvalidJob(f"{self.naming('sweep')}: this file is a sweep, a template of several jobs; plan them with "
                             f"`pathpacer batch FILE` (docs/batch.md) or expand them with pathpacer.sweep.expand.",
                             key="sweep", expected="one job (no sweep key)", value=data["sweep"])
        self.keys(data, _TOP_KEYS, "")
        from .planner import METHODS, ROW_RULES, plan

        robot = self.robot(data["robot"], base) if data.get("robot") is not None else None
        if data.get("path") is None:
            self.fail("path", "a path: a mapping with one of waypoints_file, waypoints, paper, task_space (or the "
                      "flag --waypoints FILE.csv)", data.get("path"))
        path = self.path(data["path"], base)
        limits = self.limits(data.get("limits"))
        changes: dict[str, Any] = {"frames": self.frames(data.get("limits"))}
        if "method" in data:
            changes["method"] = self.choice(data["method"], "method", METHODS)
        if data.get("solver") is not None:
            changes["solver"] = self.solver(data["solver"], "solver", changes.get("method", "linear"))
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
        for key in ("start_acceleration", "end_acceleration"):
            if data.get(key) is not None:
                changes[key] = self.end_acceleration(data[key], key)
        if data.get("stops") is not None:
            changes["stops"] = self.stops(data["stops"])
        if data.get("dwell_s") is not None:
            changes["dwell_s"] = self.number(data["dwell_s"], "dwell_s", "a time ≥ 0 [s] at each stop", low=0.0)
        if data.get("options") is not None:
            changes["options"] = self.options(data["options"], plan)
        output = self.output(data.get("output"), base)
        return Job(path=path, robot=robot, limits=limits, output=output, source=source, **changes)

    def robot(self, value, base: Path) -> RobotSpec:
        if isinstance(value, str):
            return RobotSpec(self._model(value, "robot.model", base))
        if not isinstance(value, Mapping):
            self.fail("robot", "a built-in robot name or URDF file (a string), or a mapping with model and "
                      "friction overrides", value)
        self.keys(value, _ROBOT_KEYS, "robot.")
        if "model" not in value:
            self.fail("robot.model", "a built-in robot name or the path of a URDF file", None)
        options = {}
        for name, unit in (("coulomb_friction", "N·m"), ("viscous_friction", "N·m·s/rad")):
            if value.get(name) is not None:
                options[name] = self.per_joint(value[name], f"robot.{name}", f"a number ≥ 0 [{unit}]", low=0.0)
        if value.get("joints") is not None:
            options["joints"] = self.names(value["joints"], "robot.joints")
        if value.get("locked") is not None:
            options["locked"] = self.locked(value["locked"])
        if value.get("joint_limits") is not None:
            file = self.file(value["joint_limits"], "robot.joint_limits", base, (".yaml", ".yml"))
            if not file.is_file():
                self.fail("robot.joint_limits", "an existing MoveIt joint_limits.yaml", str(file))
            options["joint_limits"] = str(file)
        if value.get("payload") is not None:
            options["payload"] = self.payload(value["payload"])
        for name, what in (("gravity", "gravity x, y, z in the robot's base frame [m/s²]"),
                           ("base_rpy", "the base's roll, pitch, yaw in the world [rad]")):
            if value.get(name) is not None:
                options[name] = self.triple(value[name], f"robot.{name}", what)
        if "gravity" in options and "base_rpy" in options:
            self.fail("robot.base_rpy", "either gravity or base_rpy (the mounting gives the gravity)",
                      value["base_rpy"])
        return RobotSpec(self._model(value["model"], "robot.model", base), **options)

    def names(self, value, key: str) -> tuple[str, ...]:
        """Joint names: a list, or comma-separated text."""
        if isinstance(value, str):
            value = [item.strip() for item in value.split(",") if item.strip()]
        if not isinstance(value, (list, tuple)) or not value or not all(isinstance(v, str) and v for v in value):
            self.fail(key, "joint names of the URDF, a list or comma-separated (e.g. panda_joint1,panda_joint2)",
                      value)
        return tuple(value)

    def locked(self, value) -> tuple[tuple[str, float], ...]:
        """Locked positions: a mapping name → position [rad or m], or text "name=0.1,other=0"."""
        if isinstance(value, str):
            pairs = [item.split("=", 1) for item in value.split(",") if item.strip()]
            if not all(len(pair) == 2 for pair in pairs):
                self.fail("robot.locked", "NAME=POSITION pairs, comma-separated (e.g. finger_joint1=0.02)", value)
            value = {name.strip(): position for name, position in pairs}
        if not isinstance(value, Mapping) or not value:
            self.fail("robot.locked", "a mapping of joint names to positions [rad or m]", value)
        return tuple((str(name), self.number(position, f"robot.locked.{name}", "a position [rad or m]"))
                     for name, position in value.items())

    def triple(self, value, key: str, what: str) -> tuple[float, float, float]:
        numbers = self.per_joint(value, key, f"three numbers: {what}")
        if not isinstance(numbers, tuple) or len(numbers) != 3:
            self.fail(key, f"three numbers: {what}", value)
        return numbers

    def payload(self, value) -> PayloadSpec:
        """A payload: its mass [kg] alone, text "MASS,X,Y,Z" (and the centre of mass [m]), "MASS,X,Y,Z,IXX,IXY,IXZ,
        IYY,IYZ,IZZ" (and the inertia about it [kg·m²]), each optionally followed by "@LINK" (its frame), or a
        mapping."""
        if isinstance(value, str) or isinstance(value, (int, float)) and not isinstance(value, bool):
            text, frame = (value.rsplit("@", 1) if isinstance(value, str) and "@" in value else (value, None))
            if frame is not None and not frame.strip():
                self.fail("robot.payload", f"{PAYLOAD_FORM} with a link name after @", value)
            numbers = self.per_joint(text, "robot.payload", f"numbers: {PAYLOAD_FORM}")
            numbers = numbers if isinstance(numbers, tuple) else (numbers,)
            if len(numbers) not in (1, 4, 10):
                self.fail("robot.payload", f"{PAYLOAD_FORM} ({len(numbers)} numbers given: 1, 4 or 10 are "
                          f"needed)", value)
            value = {"mass_kg": numbers[0], "com_m": list(numbers[1:4]) or [0.0, 0.0, 0.0]}
            if len(numbers) == 10:
                value["inertia"] = list(numbers[4:])
            if frame is not None:
                value["frame"] = frame.strip()
        if not isinstance(value, Mapping):
            self.fail("robot.payload", "a mapping with mass_kg, com_m, inertia, frame (or the mass alone)", value)
        self.keys(value, _PAYLOAD_KEYS, "robot.payload.")
        if "mass_kg" not in value:
            self.fail("robot.payload.mass_kg", "the payload's mass > 0 [kg]", None)
        mass = self.number(value["mass_kg"], "robot.payload.mass_kg", "the payload's mass > 0 [kg]", low=0.0,
                           low_open=True)
        com = self.triple(value.get("com_m", [0.0, 0.0, 0.0]), "robot.payload.com_m",
                          "the centre of mass x, y, z in the frame [m]")
        inertia = None
        if value.get("inertia") is not None:
            inertia = self.per_joint(value["inertia"], "robot.payload.inertia",
                                     "six numbers ixx, ixy, ixz, iyy, iyz, izz [kg·m²]")
            if not isinstance(inertia, tuple) or len(inertia) != 6:
                self.fail("robot.payload.inertia", "six numbers ixx, ixy, ixz, iyy, iyz, izz [kg·m²]",
                          value["inertia"])
        frame = self.text(value["frame"], "robot.payload.frame", "a frame (link) name") \
            if value.get("frame") is not None else None
        return PayloadSpec(mass, com, inertia, frame)

    def _model(self, value, key: str, base: Path) -> str:
        return robot_model(self.text(value, key, "a built-in robot name or the path of a URDF file (a string)"), base)

    def path(self, value, base: Path) -> PathSpec:
        if not isinstance(value, Mapping):
            self.fail("path", "a mapping with one of waypoints_file, waypoints, paper, task_space", value)
        self.keys(value, _PATH_KEYS, "path.")
        kinds = [kind for kind in PATH_KINDS if value.get(kind) is not None]
        if len(kinds) != 1:
            self.fail("path", "exactly one of path.waypoints_file, path.waypoints, path.paper, path.task_space",
                      dict(value))
        kind = kinds[0]
        if kind == "task_space":
            for other in ("s", "shape"):
                if value.get(other) is not None:
                    self.fail(f"path.{other}", f"no {other} with a tool path (its s is the tool's arc length)",
                              value[other])
            return PathSpec(kind, task_space=parse_tool_path(value[kind], "path.task_space", self))
        s = self.parameters(value["s"]) if value.get("s") is not None else None
        shape = self.choice(value["shape"], "path.shape", WAYPOINT_SHAPES) if value.get("shape") is not None \
            else "quintic"
        if kind == "paper":
            if s is not None:
                self.fail("path.s", "no s with a named path (it has its own parametrisation)", value["s"])
            if value.get("shape") is not None:
                self.fail("path.shape", "no shape with a named path (it has its own)", value["shape"])
            paper = value["paper"]
            if isinstance(paper, (int, float)) and not isinstance(paper, bool):
                paper = str(paper)
            return PathSpec("paper", paper=self.text(paper, "path.paper", "the name of a path (a string)"))
        if kind == "waypoints_file":
            return PathSpec(kind, waypoints_file=self.file(value[kind], "path.waypoints_file", base), s=s, shape=shape)
        return PathSpec(kind, waypoints=self.waypoints(value[kind]), s=s, shape=shape)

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
            self.fail("limits", f"a mapping of {', '.join(JOINT_KINDS)}, frames, tool", value)
        self.keys(value, (*JOINT_KINDS, "frames", "tool"), "limits.")
        out = {}
        for quantity in JOINT_KINDS:
            if value.get(quantity) is not None:
                out[quantity] = parse_limit(value[quantity], quantity, self)
        return out

    def frames(self, value) -> tuple:
        """``limits.tool`` (one frame point's limits, by default of the last link: what the --max-tool-* flags set)
        and ``limits.frames`` (a list of them) as FrameSpecs."""
        if not isinstance(value, Mapping):
            return ()
        specs = []
        if value.get("tool") is not None:
            specs.append(parse_frame_spec(value["tool"], "limits.tool", self))
        frames = value.get("frames")
        if frames is not None:
            if not isinstance(frames, (list, tuple)):
                self.fail("limits.frames", "a list of frame limits, each a mapping with frame, linear_speed, ...",
                          frames)
            specs += [parse_frame_spec(item, f"limits.frames[{i}]", self) for i, item in enumerate(frames)]
        return tuple(specs)

    def grid(self, value):
        expected = f"a number of intervals (an integer from 2 to {MAX_GRID_INTERVALS}) or a list of grid points"
        if isinstance(value, (list, tuple)):
            if not 3 <= len(value) <= MAX_GRID_INTERVALS + 1:
                self.fail("grid", expected, value)
            points = tuple(self.number(x, f"grid[{i}]", "a grid point (a number)") for i, x in enumerate(value))
            for i in range(1, len(points)):
                if points[i] <= points[i - 1]:
                    self.fail(f"grid[{i}]", f"a value > grid[{i - 1}] = {points[i - 1]:g} (increasing)", value[i])
            return points
        return self.integer(value, "grid", expected, low=2, high=MAX_GRID_INTERVALS)

    def end_acceleration(self, value, key: str):
        """A path acceleration s̈ [1/s²], or "free"."""
        if isinstance(value, str) and value.strip().lower() == "free":
            return "free"
        return self.number(value, key, 'a path acceleration s̈ [1/s²] at that end, or "free" (a step of '
                                       'acceleration at rest; the default under a jerk limit is 0)')

    def stops(self, value) -> tuple[StopSpec, ...]:
        """Stops: a list of path parameters s, or of mappings with s or waypoint (1-based) and dwell_s."""
        expected = ("a list of stops, each a path parameter s in (0, 1) or a mapping with s or waypoint (its "
                    "number, 1-based) and an optional dwell_s [s]")
        if isinstance(value, (int, float, str, Mapping)) and not isinstance(value, bool):
            value = [value]
        if not isinstance(value, (list, tuple)):
            self.fail("stops", expected, value)
        out = []
        for i, item in enumerate(value):
            key = f"stops[{i}]"
            if not isinstance(item, Mapping):
                out.append(StopSpec(s=self.number(item, key, "a path parameter s in (0, 1)", low=0.0, high=1.0,
                                                  low_open=True, high_open=True)))
                continue
            self.keys(item, _STOP_KEYS, f"{key}.")
            if ("s" in item) == ("waypoint" in item):
                self.fail(key, "one of s (a path parameter) or waypoint (a waypoint's number)", dict(item))
            dwell = None if item.get("dwell_s") is None else \
                self.number(item["dwell_s"], f"{key}.dwell_s", "a time ≥ 0 [s]", low=0.0)
            if "s" in item:
                out.append(StopSpec(s=self.number(item["s"], f"{key}.s", "a path parameter s in (0, 1)", low=0.0,
                                                  high=1.0, low_open=True, high_open=True), dwell_s=dwell))
            else:
                out.append(StopSpec(waypoint=self.integer(item["waypoint"], f"{key}.waypoint",
                                                          "a waypoint's number (1-based)", low=1, high=10**9),
                                    dwell_s=dwell))
        return tuple(out)

    def options(self, value, plan) -> dict:
        if not isinstance(value, Mapping):
            self.fail("options", "a mapping of further keyword arguments of pathpacer.plan", value)
        allowed = tuple(name for name, parameter in inspect.signature(plan).parameters.items()
                        if name not in _OWN_PLAN_ARGUMENTS and parameter.kind is not parameter.VAR_KEYWORD)
        for key in value:
            if key in _OWN_PLAN_ARGUMENTS:
                raise InvalidJob(f"{self.naming(f'options.{key}')}: {key} has a key of its own; write "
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
            changes["dt_s"] = self.number(value["dt_s"], "output.dt_s", f"a sampling step ≥ {MIN_DT_S:g} [s], e.g. "
                                          f"0.001", low=MIN_DT_S)
        if value.get("rate_hz") is not None:
            changes["dt_s"] = 1.0 / self.number(value["rate_hz"], "output.rate_hz",
                                                f"a sampling rate > 0 and ≤ {1 / MIN_DT_S:g} [Hz], e.g. 1000",
                                                low=0.0, low_open=True, high=1.0 / MIN_DT_S)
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
        if value.get("with_effort") is not None:
            changes["with_effort"] = self.boolean(value["with_effort"], "output.with_effort",
                                               "true or false (fill the ROS messages' effort with the torques)")
        return OutputSpec(**changes)
