"""The ``pathpacer`` command: plan, check, plot, batch, demo.

``pathpacer plan [JOB.yaml ...] [flags]`` runs job files (docs/job-file.md); every flag sets one key of
the job and overrides the file. Without a job file the flags alone describe the job.

Exit codes: 0 success, 1 check failed, 2 invalid input (bad arguments, missing or unreadable files),
3 infeasible (no motion satisfies the limits), 4 solver or verification failure.
"""

from __future__ import annotations

import argparse
import io
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from . import __version__, robots
from .batch_cli import add_batch_parser
from .check import DEFAULT_CONSISTENCY_TOLERANCE, DEFAULT_TOLERANCE, check_plan_samples, check_samples, \
    format_findings, name_width, passed
from .errors import Infeasible, InvalidInput, PathpacerError, SolverFailed, VerificationFailed
from .export import GOAL_SUFFIX, ROS_FORMATS, TRAJECTORY_FORMATS  # noqa: F401  (cli.TRAJECTORY_FORMATS, as before)
from .inputs import (EXAMPLE_ROBOT_DATA, Naming, RobotSpec, Validator, limits_over_robot, load_robot, load_trajectory,
                     parse_frame_spec, parse_limit, read_waypoints, resolve_limits)
from .job import JOB_FORMATS, Job, robot_spec
from .kinds import FRAME_KINDS, JOINT_KINDS
from .limits import UNITS, Limits, against, joint_label
from .path import WAYPOINT_SHAPES
from .planner import METHODS, ROW_RULES
from .solvers import BACKENDS
from .progress import Progress

__all__ = ["main", "check_samples", "read_waypoints", "load_robot", "load_trajectory", "format_findings",
           "FLAG_KEYS"]

EXIT_OK, EXIT_CHECK_FAILED, EXIT_INVALID, EXIT_INFEASIBLE, EXIT_SOLVER = 0, 1, 2, 3, 4
#: the joint limit kinds' flags by name (their spelling: kinds.JOINT_KINDS), the job key limits.<name>
LIMIT_FLAGS = {name: kind.spelling.flag for name, kind in JOINT_KINDS.items()}
#: the flags of the tool frame's Cartesian limits: the frame kinds that have one (kinds.FRAME_KINDS), by their
#: FrameLimits field, the job key limits.tool.<field>; and the frame they are of, and the point in it (a tool tip)
TOOL_FLAGS = {name: kind.spelling.flag for name, kind in FRAME_KINDS.items() if kind.spelling.flag} | \
    {"frame": "--tool-frame", "point": "--tool-point"}
#: the tool flags that say where the limits apply, not what they are
TOOL_PLACE = ("frame", "point")
#: The job-file key each `pathpacer plan` flag sets (docs/job-file.md lists them too). A new flag of `plan`
#: needs an entry here and its key in job.py (a limit kind's come from its spelling); its value reaches the job
#: as the text given (the job validates it).
FLAG_KEYS = {"--robot": "robot.model", "--waypoints": "path.waypoints_file", "--path": "path.paper",
             "--paper-path": "path.paper",
             "--method": "method", "--solver": "solver", "--grid": "grid", "--row-rule": "row_rule", "--tolerance": "tolerance",
             "--start-speed": "start_speed", "--end-speed": "end_speed",
             "--start-acceleration": "start_acceleration", "--end-acceleration": "end_acceleration",
             "--stop-at": "stops", "--stop-at-waypoint": "stops", "--dwell": "dwell_s",
             **{flag: f"limits.{name}" for name, flag in LIMIT_FLAGS.items()},
             **{flag: f"limits.tool.{name}" for name, flag in TOOL_FLAGS.items()},
             "--dt": "output.dt_s", "--rate-hz": "output.rate_hz",
             "--out": "output.trajectory", "--plot": "output.plot", "--frame-id": "output.frame_id",
             "--with-effort": "output.with_effort",
             "--shape": "path.shape",
             **{flag: f"robot.{key}" for flag, key in (("--joints", "joints"), ("--lock", "locked"),
                                                        ("--joint-limits", "joint_limits"), ("--payload", "payload"),
                                                        ("--gravity", "gravity"), ("--base-rpy", "base_rpy"))}}
#: the robot flags of `plan` that `check` and `plot` take too
ROBOT_FLAGS = ("--joints", "--lock", "--joint-limits", "--payload", "--gravity", "--base-rpy")
#: flags whose value is a file name: made absolute from the working directory (a job file's folder must
#: not change their meaning)
FILE_FLAGS = ("--waypoints", "--out", "--plot", "--joint-limits")
SOLVER_HELP = {"reachability": "linear's default, compiled, O(N), within 0.14 %% of the LP's optimum at N = 100",
               "highs": "bspline's default; for linear the LP's exact optimum",
               "clarabel": "socp's default"}
METHOD_HELP = {"linear": "the paper's max-speed LP, piecewise-linear z (reachability; --solver highs: HiGHS)",
               "socp": "the min-time SOCP baseline (Clarabel)",
               "bspline": "B-spline z, smooth: the method for jerk limits"}
#: Linux's limit on one command-line argument (MAX_ARG_STRLEN): `ros2 topic pub ... "$(cat file.yaml)"` fails beyond
ARGUMENT_LIMIT_BYTES = 128 * 1024
JOB_OF_FILE_HELP = ("the job file (.yaml, .yml, .json) that planned FILE: its robot and its limits apply, the "
                     "Cartesian limits of every frame in limits.tool and limits.frames too (docs/job-file.md); the "
                     "flags override its keys")
TRAJECTORY_FILE_HELP = ("trajectory file: .csv (pathpacer's, or another tool's with a time column and positions, "
                        "optionally velocities and accelerations), .json, .npz, .yaml (ROS 2 JointTrajectory), "
                        ".goal.yaml (FollowJointTrajectory goal); docs/file-formats.md")


# ---------------------------------------------------------------------------------------------- inputs

def flag_naming(given=None) -> dict[str, str]:
    """Job key -> flag: of the ``given`` flags only (a job file names the rest by key), or of all flags."""
    names = {}
    for flag, key in FLAG_KEYS.items():
        if (given is None or flag in given) and key not in names:
            names[key] = flag
    return names


def flag_limits(args, n_joints: int, robot=None, names=tuple(LIMIT_FLAGS)) -> Limits | None:
    """The limits the --max-* flags of `check` and `plot` give (None if none), shares of the robot's own
    limits applied; messages name the flags."""
    naming = Naming(flags={f"limits.{name}": flag for name, flag in LIMIT_FLAGS.items()} |
                    {"robot.model": "--robot"})
    validator = Validator(naming)
    given = {name: getattr(args, _dest(LIMIT_FLAGS[name]), None) for name in names}
    specs = {name: parse_limit(value, name, validator) for name, value in given.items() if value is not None}
    limits = resolve_limits(specs, robot, n_joints, naming)
    tool = tool_flags(args)
    if tool is None:
        return limits
    naming = Naming(flags={f"limits.tool.{name}": flag for name, flag in TOOL_FLAGS.items()})
    if robot is None:
        flags = ", ".join(TOOL_FLAGS[name] for name in tool if name not in TOOL_PLACE)
        raise InvalidInput(f"{flags}: a frame limit needs the robot model; give --robot NAME_OR_URDF.")
    frame = parse_frame_spec(tool, "limits.tool", Validator(naming)).resolve(robot, naming)
    return (limits or Limits()).replace(frames=(frame,))


def tool_flags(args) -> dict | None:
    """The --max-tool-*, --tool-frame and --tool-point flags given, by FrameLimits field (None if none);
    --tool-frame or --tool-point alone is refused (they say where those limits apply)."""
    given = {name: getattr(args, _dest(flag), None) for name, flag in TOOL_FLAGS.items()}
    given = {name: value for name, value in given.items() if value is not None}
    if not given:
        return None
    if set(given) <= set(TOOL_PLACE):
        forms = [f"{kind.spelling.flag} {kind.spelling.metavar} ({kind.unit})" for name, kind in FRAME_KINDS.items()
                 if name in TOOL_FLAGS]
        place = " and ".join(TOOL_FLAGS[name] for name in TOOL_PLACE if name in given)
        raise InvalidInput(f"{place} {'say' if ' and ' in place else 'says'} where the tool limits apply: give "
                           f"{', '.join(forms[:-1])} or {forms[-1]} too.")
    return given


def _dest(flag: str) -> str:
    """The argparse attribute of ``flag``: --max-tool-speed is max_tool_speed."""
    return flag[2:].replace("-", "_")


def _fraction(text):
    """argparse type of check's tolerances: a number in [0, 1)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0 <= value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a fraction in [0, 1) (0.001 = 0.1 %)")
    return value


def _absolute_unless_builtin(name: str) -> str:
    """A URDF file name made absolute (the job file's folder must not change its meaning); a name kept."""
    if name.startswith(EXAMPLE_ROBOT_DATA):
        return name
    return os.path.abspath(name) if Path(name).is_file() or name.lower().endswith(".urdf") or "/" in name \
        or os.sep in name else name


# ---------------------------------------------------------------------------------------------- output

def _stderr(message):
    print(message, file=sys.stderr)


class _QuietOnBrokenPipe(io.TextIOBase):
    """stdout that goes silent when its reader leaves (``pathpacer plan ... | head -1``): the command carries
    on, writes its files and ends with its own exit code."""

    def __init__(self, stream):
        self.stream = stream
        self.broken = False

    def write(self, text):
        if not self.broken:
            try:
                self.stream.write(text)
            except BrokenPipeError:
                self._silence()
        return len(text)

    def flush(self):
        if not self.broken:
            try:
                self.stream.flush()
            except BrokenPipeError:
                self._silence()

    def _silence(self):
        self.broken = True
        try:        # also for the interpreter's own flush at exit
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self.stream.fileno())
            os.close(devnull)
        except (OSError, ValueError, io.UnsupportedOperation):
            pass


# ---------------------------------------------------------------------------------------------- commands

def plan_overrides(args) -> tuple[dict, dict]:
    """The job keys the `plan` flags set (file names made absolute from the working directory), and the
    flag that set each key (named in messages)."""
    overrides, given = {}, set()
    for flag, key in FLAG_KEYS.items():
        value = getattr(args, _dest(flag), None)
        if value is None or flag in given or (flag == "--paper-path" and "--path" in given):
            continue
        if flag == "--robot":
            value = _absolute_unless_builtin(value)
        elif flag in FILE_FLAGS:
            value = [os.path.abspath(f) for f in value] if isinstance(value, list) else os.path.abspath(value)
        if key in ("path.waypoints_file", "path.paper"):          # a path flag replaces the file's whole path
            overrides["path"] = {key.split(".", 1)[1]: value}
        elif key == "stops":  # --stop-at and --stop-at-waypoint together replace the file's stops
            stops = value if flag == "--stop-at" else [{"waypoint": v} for v in value]
            overrides["stops"] = overrides.get("stops", []) + stops
        else:
            overrides[key] = value
        given.add(flag)
    tool_flags(args)  # --tool-frame alone is refused
    if args.dt is not None:
        overrides["output.rate_hz"] = None
    if args.rate_hz is not None:
        overrides["output.dt_s"] = None
    return overrides, given


def cmd_plan(args) -> int:
    if args.quiet and args.verbose:
        raise InvalidInput("--quiet and --verbose contradict each other; give one of them.")
    overrides, given = plan_overrides(args)
    files = list(args.jobs)
    for file in files:
        _check_job_file_name(file)
    if len(files) > 1:
        shared = [flag for flag in ("--out", "--plot") if flag in given]
        if shared:
            raise InvalidInput(f"{' and '.join(shared)} with {len(files)} job files would write every job to the "
                               f"same file; give the outputs in each job file (output.trajectory, output.plot).")
    echo = (lambda *_: None) if args.quiet else print
    warn = (lambda *_: None) if args.quiet else _stderr
    if not files:
        job = Job.from_dict({}, overrides=overrides, flag_names=flag_naming())
        return _run_job(job, args, echo, warn)
    flags = flag_naming(given)
    if len(files) == 1:
        return _run_job(Job.load(files[0], overrides, flags), args, echo, warn)
    # many jobs: each runs on its own; a failing job is reported and the others still run
    codes = []
    enabled = False if args.quiet else (True if args.progress else None)
    with Progress(len(files), "planning", enabled=enabled, delay_s=0.0 if args.progress else 0.5) as bar:
        for file in files:
            echo(f"== {file}")
            try:
                codes.append(_run_job(Job.load(file, overrides, flags), args, echo, warn))
            except PathpacerError as err:
                code, message = _exit_code(err)
                _stderr(f"error: {message}")
                codes.append(code)
            bar.advance(Path(file).name)
    failed = [(file, code) for file, code in zip(files, codes) if code != EXIT_OK]
    echo(f"{len(files) - len(failed)} of {len(files)} jobs planned"
         + (f"; failed: {', '.join(f'{f} (exit {c})' for f, c in failed)}" if failed else ""))
    return failed[0][1] if failed else EXIT_OK


def _check_job_file_name(file: str):
    suffix = Path(file).suffix.lower()
    if suffix in JOB_FORMATS:
        return
    if suffix == ".csv":
        raise InvalidInput(f"{file}: a CSV file is not a job file; to plan through its waypoints, give them with "
                           f"--waypoints: pathpacer plan --robot NAME_OR_URDF --waypoints {file} --out FILE.")
    raise InvalidInput(f"{file}: a job file is YAML or JSON ({', '.join(JOB_FORMATS)}), see docs/job-file.md; "
                       f"waypoints go with --waypoints FILE.csv.")


def _run_job(job: Job, args, echo, warn) -> int:
    started = time.perf_counter()
    # a plan that takes more than a second shows what it does (on a terminal, or always with --progress)
    enabled = False if args.quiet else (True if getattr(args, "progress", False) else None)
    with Progress(0, "planning", enabled=enabled, delay_s=1.0) as bar:
        result = job.plan(warn, progress=bar.status)
    robot = result.trajectory.robot
    names = robot.joint_names if robot is not None else result.trajectory.path.joint_names
    robot_text = robot.name if robot is not None else "no robot"
    echo(f"{robot_text}: {job.path.describe()}, {result.method} method ({result.row_rule} rows), grid "
         f"{result.grid.size - 1}")
    if robot is not None and (robot.locked or robot.mimic or args.verbose):
        echo(robot.describe())
    echo(f"duration: {result.duration_s:.6f} s")
    echo(f"plan time: {1e3 * result.total_time_s:.2f} ms (solve {1e3 * result.solve_time_s:.2f} ms)")
    report = result.report
    echo(f"largest utilisation of each limit (dense check, tolerance {100 * report.tolerance:g} %: "
         f"{'passed' if report.passed else 'FAILED'}):")
    utilisation = report.utilisation()
    width = name_width(check.quantity or name for name, check in utilisation.items())
    for name, check in utilisation.items():
        echo(f"  {check.quantity or name:<{width}}{100 * check.ratio:8.2f} %  "
             f"{check.label or joint_label(check.joint - 1, names)} at t = "
             f"{check.t_s:.4f} s, s = {check.s:.4f}: {against(check.value, check.bound, check.unit or UNITS[name])}")
    for repair in report.repairs:
        echo(f"repair: {repair}")
    for note in result.notes:
        echo(f"note: {note}")
    if args.verbose:
        echo("solver details:")
        echo(f"  status {result.status.value}, {result.solver_iterations} solver iterations, build "
             f"{1e3 * result.build_time_s:.2f} ms, solve {1e3 * result.solve_time_s:.2f} ms, verify "
             f"{1e3 * result.verify_time_s:.2f} ms")
        for step, iterate in enumerate(result.scp_history, start=1):
            echo(f"  SCP step {step}: objective {iterate.objective:.9g}, duration {iterate.duration_s:.9f} s")
        echo(result.summary())
    samples = job.sample(result) if job.output.trajectory or robot is not None else None
    if samples is not None and job.output.trajectory and job.output.dt_s >= result.duration_s:
        warn(f"note: the sampling step {job.output.dt_s:g} s is not shorter than the motion "
             f"({result.duration_s:.4g} s): the trajectory files hold its start and end only.")
    findings = _checked(result, samples, names, args, echo) if job.output.trajectory else None
    for file in job.write_outputs(result, samples, findings):
        echo(f"wrote {file}" + (f": {_describe_file(file, samples, job)}" if file in job.output.trajectory else ""))
        if file.suffix.lower() in ROS_FORMATS and file.stat().st_size > ARGUMENT_LIMIT_BYTES:
            echo(f"note: {file.name} is {file.stat().st_size / 1024:.0f} KiB, more than one shell argument may hold "
                 f"({ARGUMENT_LIMIT_BYTES // 1024} KiB): send it with examples/send_trajectory.py, which takes any "
                 f"length, or sample coarser for `ros2 ... \"$(cat {file.name})\"` (docs/ros2.md)")
    if not job.output.trajectory:
        echo("no trajectory file written (give --out FILE or output.trajectory in the job file)")
    if args.verbose:
        echo(f"job done in {time.perf_counter() - started:.3f} s")
    return EXIT_OK


def _checked(result, samples, names, args, echo):
    """The findings of the check `pathpacer check FILE` makes of the samples about to be written (their limits,
    torque by inverse dynamics, jerk with rest padded where asked, positions, q against qd and qdd), said in one
    line when they pass (every finding with --verbose); ``Job.write_outputs`` refuses samples that fail it."""
    findings = check_plan_samples(result, samples)
    if not passed(findings):
        return findings
    consistency = next((f for f in findings if f.name == "consistency" and f.checked), None)
    worst = max((f for f in findings if f.checked and f.name not in ("consistency", "position", "robot")),
                key=lambda f: f.ratio, default=None)
    echo("check of the samples (as `pathpacer check FILE` makes it): passed"
         + (f", largest use {100 * worst.ratio:.2f} % ({worst.name} of "
            f"{worst.of(names)})" if worst is not None else "")
         + (f", q follows qd and qdd to {100 * consistency.ratio:.2g} % of the velocity limit"
            if consistency is not None else ""))
    if args.verbose:
        echo(format_findings(findings, names))
    return findings


def _describe_file(file: Path, samples, job: Job) -> str:
    every = f"{samples.t.size} samples every {job.output.dt_s:g} s"
    if file.name.lower().endswith(GOAL_SUFFIX):
        what = "ROS 2 control_msgs/action/FollowJointTrajectory goal"
    elif file.suffix.lower() in ROS_FORMATS:
        what = "ROS 2 trajectory_msgs/JointTrajectory"
    else:
        fields = "t, s, q, qd, qdd, qddd" + (", tau" if samples.tau is not None else "")
        return f"{every} ({fields} of {samples.n_joints} joints)"
    effort = "with effort" if job.output.with_effort else "effort empty (--with-effort fills it)"
    return f"{what}, {every}, {effort}, frame_id {job.output.frame_id!r}"


def _robot_of_flags(args, file=None):
    """The robot of `check` or `plot`: --robot with the robot flags. Where the trajectory file records the robot it
    was planned for (``SampledTrajectory.robot``), what no flag gives is taken from it: the planned joints, the
    locked joints' positions, payloads, gravity and friction; without a record, a URDF's joints named by the file
    (when it names fewer than the URDF has) are the planned ones, the rest locked at their defaults."""
    given = {flag: getattr(args, _dest(flag)) for flag in ROBOT_FLAGS}
    given = {flag: value for flag, value in given.items() if value is not None}
    if args.robot is None:
        if given:
            raise InvalidInput(f"{', '.join(given)} describe the robot: give --robot NAME_OR_URDF too.")
        return None
    value = {"model": args.robot, **{FLAG_KEYS[flag].split(".", 1)[1]: v for flag, v in given.items()}}
    naming = Naming(flags={FLAG_KEYS[flag]: flag for flag in ROBOT_FLAGS} | {"robot.model": "--robot"})
    spec = robot_spec(value, naming)
    if file is None or not Path(spec.model).is_file():
        robot = load_robot(spec, naming)
        if file is None:
            return robot
        samples = load_trajectory(file)
    else:
        whole = load_robot(RobotSpec(spec.model), naming)   # every joint planned: the URDF's joint names
        samples = load_trajectory(file)
        changes = _joints_of_the_file(spec, whole, samples)
        robot = load_robot(replace(spec, **changes), naming)
        if "joints" in changes and not samples.robot:
            _stderr(f"note: {file} names the joints {', '.join(changes['joints'])}: those are planned, the other "
                    f"joints of {robot.name!r} locked (give --joints to choose others).")
    planned = samples.robot
    if not planned:
        _stderr(f"note: {file} does not record the robot it was planned for (another tool's file, or an older "
                f"pathpacer's): it is checked against {robot.name!r} as given (locked joints at their defaults, "
                f"no payload, gravity ({', '.join(f'{g:g}' for g in robot.model.gravity.linear)}) m/s²); give "
                f"--lock, --payload and --gravity or --base-rpy if the plan used others.")
        return robot
    return _as_planned(robot, planned, given, file)


def _joints_of_the_file(spec, whole, samples) -> dict:
    """The planned and locked joints a trajectory file gives where ``spec`` (of the URDF whose every joint
    ``whole`` plans) does not: the file's joint names (if they are the URDF's) and its record's locked positions."""
    known = set(whole.joint_names) | {j.name for j in whole.locked}
    names, planned = samples.joint_names, samples.robot
    changes = {}
    if spec.joints is None and names and tuple(names) != whole.joint_names and set(names) <= known:
        changes["joints"] = tuple(names)
    if spec.locked is None and planned and planned.get("locked"):
        planning = changes.get("joints", spec.joints or whole.joint_names)
        locked = tuple((name, position) for name, position in planned["locked"].items()
                       if name in known and name not in planning)
        if locked:
            changes["locked"] = locked
    return changes


def _as_planned(robot, planned: dict, given: dict, file):
    """``robot`` with what the file's record gives and no flag did: payloads, gravity, friction (the locked
    positions were applied when loading)."""
    taken = []
    if "--payload" not in given and planned.get("payloads") and not robot.payloads \
            and all(robot.model.existFrame(str(payload.get("frame"))) for payload in planned["payloads"]):
        for payload in planned["payloads"]:   # (where a frame is missing, the robot finding says so)
            robot = robot.with_payload(payload["mass_kg"], payload["com_m"], payload.get("inertia"),
                                       payload.get("frame"))
        taken.append("payload")
    gravity = planned.get("gravity_m_s2")
    if not ({"--gravity", "--base-rpy"} & set(given)) and gravity is not None \
            and not np.allclose(gravity, robot.model.gravity.linear, rtol=0, atol=1e-12):
        robot = robot.with_gravity(gravity)
        taken.append("gravity")
    friction = {name: planned[name] for name in ("coulomb_friction", "viscous_friction")
                if planned.get(name) is not None and len(planned[name]) == robot.n_joints}
    if friction:
        robot = robot.with_friction(coulomb=friction.get("coulomb_friction"), viscous=friction.get("viscous_friction"))
        taken.append("friction")
    if planned.get("locked") and "--lock" not in given:
        taken.insert(0, "locked joints")
    own = [flag for flag in given if flag != "--joint-limits"]
    what = ", ".join(taken[:-1]) + " and " + taken[-1] if len(taken) > 1 else taken[0] if taken else "planned joints"
    _stderr(f"note: {file} records the robot it was planned for ({planned.get('name', '?')!r}, "
            f"{len(planned.get('joints') or ())} joints planned): checked with its {what}"
            + (f" and the flags' {', '.join(own)}" if own else "") + ".")
    for quantity in ("acceleration", "jerk"):
        if planned.get(f"{quantity}_limit") and getattr(robot, f"{quantity}_limit") is None:
            _stderr(f"note: the plan's robot had {quantity} limits that {robot.name!r} as given has not (a URDF "
                    f"has none): its {quantity} is checked only against --max-{quantity}; give the plan's "
                    f"--joint-limits FILE.yaml to check it.")
    return robot


def _limits_of_files(args, robot, n_joints: int) -> Limits | None:
    """The limits `check` and `plot` use: the flags' over the robot's own (without its jerk)."""
    return limits_over_robot(flag_limits(args, n_joints, robot), robot)


#: the flags of `check` and `plot` that set a key of the job file given with --job (as in `plan`)
JOB_FLAGS_OF_FILES = ("--robot", *ROBOT_FLAGS, *LIMIT_FLAGS.values(), *TOOL_FLAGS.values())


def _job_of_files(args) -> Job | None:
    """The job file of `check` or `plot` (--job: its robot and limits, frame limits too), their robot and limit
    flags over its keys; None without --job."""
    if args.job is None:
        return None
    _check_job_file_name(args.job)
    overrides, given = {}, set()
    for flag in JOB_FLAGS_OF_FILES:
        value = getattr(args, _dest(flag), None)
        if value is None:
            continue
        if flag == "--robot":
            value = _absolute_unless_builtin(value)
        elif flag in FILE_FLAGS:
            value = os.path.abspath(value)
        overrides[FLAG_KEYS[flag]] = value
        given.add(flag)
    tool_flags(args)  # --tool-frame alone is refused
    return Job.load(args.job, overrides, flag_naming(given))


def _samples_robot_limits(args, file):
    """The samples of ``file``, the robot and the limits of `check` and `plot`: of the job (--job) with the flags
    over it, or of the flags; in both, the robot's own limits (without its jerk) where neither gives one."""
    job = _job_of_files(args)
    if job is None:
        robot = _robot_of_flags(args, file)
        samples = load_trajectory(file, robot, _stderr)
        return samples, robot, _limits_of_files(args, robot, samples.n_joints), None
    robot = job.load_robot()
    samples = load_trajectory(file, robot, _stderr)
    return samples, robot, limits_over_robot(job.resolve_limits(robot, samples.n_joints), robot), job


def _rest_padded(job: Job | None, free_ends: bool) -> tuple[bool, bool]:
    """Where `check` pads a rest sample at an end at rest (the jerk of a step of acceleration from rest): not with
    --free-ends, and with a job only where it plans zero acceleration there (not "free", not a given one)."""
    if job is None:
        return (not free_ends,) * 2
    return tuple(not free_ends and (value is None or (not isinstance(value, str) and float(value) == 0.0))
                 for value in (job.start_acceleration, job.end_acceleration))


def cmd_check(args) -> int:
    samples, robot, limits, job = _samples_robot_limits(args, args.file)
    if limits is None:
        raise InvalidInput(f"{args.file}: nothing to check it against; give --robot NAME_OR_URDF (its own limits "
                           f"apply), limits (--max-velocity V, --max-acceleration A, ...) or the job that planned "
                           f"it (--job JOB.yaml).")
    findings = check_samples(samples, robot, limits, args.tolerance, args.consistency_tolerance,
                             rest_ends=_rest_padded(job, args.free_ends))
    steps = np.diff(samples.t)
    names = samples.joint_names or (robot.joint_names if robot is not None else None)
    print(f"checking {args.file}: {samples.t.size} samples over {samples.duration_s:.6f} s (dt "
          f"{np.median(steps):.6g} s), {samples.n_joints} joints, "
          f"{f'robot {robot.name!r}' if robot is not None else 'no robot (kinematic limits only)'}, "
          f"{f'limits of {args.job}, ' if job is not None else ''}tolerance {100 * args.tolerance:g} %")
    print(format_findings(findings, names))
    failed = [f for f in findings if not f.passed]
    if failed:
        print(f"check FAILED: {', '.join(_failure(f, names) for f in failed)}")
        if any(f.name == "robot" for f in failed):
            print(f"the robot checked against is not the one {args.file} was planned for: give the URDF it was "
                  f"planned for, and leave out --lock, --payload, --gravity and --base-rpy to take the file's own.")
        return EXIT_CHECK_FAILED
    print("check passed")
    return EXIT_OK


def _failure(finding, names) -> str:
    if finding.name == "robot":
        return "robot (another robot than planned for)"
    return f"{finding.name} ({finding.of(names)}, {100 * finding.ratio:.3g} %)"


def cmd_plot(args) -> int:
    from dataclasses import replace

    from .plot import check_plot_file, plot_samples
    file = Path(args.file)
    out = check_plot_file(args.out if args.out is not None else file.with_suffix(".png"))
    samples, robot, limits, _ = _samples_robot_limits(args, file)
    if robot is not None:
        samples = replace(samples, tau=robot.inverse_dynamics(samples.q, samples.qd, samples.qdd),
                          joint_names=samples.joint_names or robot.joint_names, joint_kinds=robot.joint_kinds)
    plot_samples(samples, limits, out, robot=robot,
                 title=f"{file.name}{f' on {robot.name}' if robot else ''}: duration {samples.duration_s:.4f} s, "
                       f"{samples.t.size} samples")
    print(f"wrote {out}")
    return EXIT_OK


def cmd_demo(args) -> int:
    from .demo import run_demo
    return run_demo(args.out_dir)


def cmd_bench(args) -> int:
    from .paper_bench import fresh_folder, write
    grids = tuple(int(g) for g in args.grids.split(",") if g.strip().isdigit())
    if not grids or len(grids) != len(args.grids.split(",")) or min(grids) < 2 or args.repeats < 1:
        raise InvalidInput(f"bench paper: --grids must list grid sizes ≥ 2 (e.g. 100,200), got {args.grids!r}; "
                           f"--repeats ≥ 1, got {args.repeats}.")
    folder = Path(args.out_dir) if args.out_dir is not None else fresh_folder("pathpacer-bench")
    folder.mkdir(parents=True, exist_ok=True)
    command = "pathpacer bench paper" + (f" --grids {args.grids}" if args.grids != "100,200" else "") + \
        (f" --repeats {args.repeats}" if args.repeats != 5 else "")
    figure = folder / "figures" / "paper-fig2.png"
    figure.parent.mkdir(exist_ok=True)
    markdown, data = write(folder / "paper-table.md", folder / "paper-table.json", figure, grids, args.repeats,
                           command, progress=None if args.quiet else lambda step: _stderr(f"  done: {step}"))
    if not args.quiet:
        print(Path(markdown).read_text(encoding="utf-8"))
        print(f"wrote {markdown}, {data}, {figure}")
    return EXIT_OK


# ---------------------------------------------------------------------------------------------- parser

def _add_limit_flags(parser, command: str):
    """The limit kinds' flags (their spelling): the joint limits', then the tool frame's; `plan`'s help gives
    each flag's job key."""
    group = parser.add_argument_group("limits (a number for all joints, a comma-separated per-joint list, or a "
                                      "percentage of the robot's own limit such as 80%)")
    tool = parser.add_argument_group("Cartesian limits of the tool frame (need --robot; docs/frame-limits.md)")

    def key(name):
        return f" [limits.{name}]" if command == "plan" else ""

    for name, kind in JOINT_KINDS.items():
        spelling = kind.spelling
        group.add_argument(spelling.flag, metavar=spelling.metavar, help=spelling.help(command) + key(name))
    for name, kind in FRAME_KINDS.items():
        spelling = kind.spelling
        if spelling.flag:
            tool.add_argument(spelling.flag, metavar=spelling.metavar, help=spelling.help(command) + key(f"tool.{name}"))
    tool.add_argument("--tool-frame", metavar="NAME",
                      help=f"the frame these limits are of (default: the last link of the planned chain, e.g. tool0)"
                           f"{key('tool.frame')}")
    tool.add_argument("--tool-point", metavar="X,Y,Z",
                      help=f"the point these limits are of, in the frame's own axes [m]: a tool tip or TCP (default: "
                           f"the frame's origin, 0,0,0){key('tool.point')}")


def _add_robot_flags(parser, keys=False):
    group = parser.add_argument_group(
        "the robot from a URDF (joints chosen by name, the rest locked; docs/robots.md)", None if keys else
        "What no flag gives is taken from the robot the trajectory file records (its planned and locked joints, "
        "payload, gravity); a check against another robot fails.")

    def key(name):
        return f" [robot.{name}]" if keys else ""

    group.add_argument("--joints", metavar="NAME,NAME,...",
                       help=f"the joints to plan, in the path's column order; every other joint is locked (default: "
                            f"all; `check` and `plot` take the trajectory file's joint names){key('joints')}")
    group.add_argument("--lock", metavar="NAME=POS,...",
                       help=f"positions of locked joints [rad, or m if prismatic] (default: their neutral "
                            f"position){key('locked')}")
    group.add_argument("--joint-limits", metavar="FILE.yaml",
                       help=f"a MoveIt joint_limits.yaml: acceleration and jerk limits (and velocity, effort, "
                            f"positions) over the URDF's{key('joint_limits')}")
    group.add_argument("--payload", metavar="KG[,X,Y,Z[,IXX,IXY,IXZ,IYY,IYZ,IZZ]][@LINK]",
                       help=f"a payload's mass [kg], centre of mass [m] and inertia about it [kg·m²] (default: a "
                            f"point mass) in LINK (default: the link of the last planned joint){key('payload')}")
    mounting = group.add_mutually_exclusive_group()
    mounting.add_argument("--gravity", metavar="GX,GY,GZ",
                          help=f"gravity in the robot's base frame [m/s²] (default 0,0,-9.81){key('gravity')}")
    mounting.add_argument("--base-rpy", metavar="R,P,Y",
                          help=f"the base's roll, pitch, yaw in the world [rad]: 3.14159,0,0 on a ceiling, "
                               f"1.5708,0,0 on a wall{key('base_rpy')}")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="pathpacer", description="Time-optimal, limit-respecting trajectories along a given robot joint path.",
        epilog="exit codes: 0 success, 1 check failed, 2 invalid input, 3 infeasible, 4 solver or verification "
               "failure")
    parser.add_argument("--version", action="version", version=f"pathpacer {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    robot_help = f"a built-in robot ({', '.join(robots.BUILT_IN)}) or the path of a URDF file"

    p = commands.add_parser(
        "plan", help="plan the time-optimal motion of job files or of CSV waypoints, and export it",
        description="Plan the time-optimal motion along a path, check it densely and export it sampled every "
                    "--dt seconds; the samples are checked as `pathpacer check` checks a file before they are "
                    "written. The job is a job file (YAML or JSON, docs/job-file.md) and/or these flags; "
                    "each flag sets one key of the job and overrides the file (the key is given in brackets).",
        epilog="exit codes: 0 success, 2 invalid input, 3 infeasible, 4 solver or verification failure (also: "
               "the samples failed their check, nothing written); with several job files, the code of the first "
               "job that failed")
    p.add_argument("jobs", nargs="*", metavar="JOB", help="job files (.yaml, .yml, .json); several run one by one "
                                                          "with a progress bar on a terminal")
    p.add_argument("--robot", metavar="NAME_OR_URDF", help=f"{robot_help} [robot.model]")
    _add_robot_flags(p, keys=True)
    source = p.add_mutually_exclusive_group()
    source.add_argument("--waypoints", metavar="FILE.csv",
                        help="one row per waypoint, one column per joint [rad]; optional header line of joint "
                             "names [path.waypoints_file]")
    source.add_argument("--path", "--paper-path", dest="paper_path", metavar="NAME",
                        help="one of the paper's paths A, B, C, D (pathpacer.paths.paper) instead of --waypoints [path.paper]")
    p.add_argument("--shape", choices=WAYPOINT_SHAPES,
                   help="the spline through the waypoints: quintic (C⁴, may overshoot between waypoints) or monotone "
                        "(C³, never passes a waypoint, docs/robots.md) (default: quintic) [path.shape]")
    p.add_argument("--method", choices=METHODS,
                   help="; ".join(f"{m}: {METHOD_HELP.get(m, 'see docs/methods.md')}" for m in METHODS)
                        + " (default: linear) [method]")
    p.add_argument("--solver", choices=tuple(BACKENDS),
                   help="the solver backend (pathpacer.solvers): " + "; ".join(
                       f"{name}: {SOLVER_HELP[name]}" for name in BACKENDS) + " [solver]")
    p.add_argument("--grid", metavar="N",
                   help="number of grid intervals along the path (default: 100) [grid]")
    _add_limit_flags(p, "plan")
    p.add_argument("--start-speed", metavar="S0",
                   help="path speed ṡ at the start [1/s]; the path parameter runs from 0 to 1 (default: 0, rest) "
                        "[start_speed]")
    p.add_argument("--end-speed", metavar="ST",
                   help="path speed ṡ at the end [1/s] (default: 0, rest) [end_speed]")
    p.add_argument("--start-acceleration", metavar="A0",
                   help="path acceleration s̈ at the start [1/s²], or free (default: 0 at rest under a jerk limit, "
                        "so that the motion starts with zero acceleration; free otherwise: a step of acceleration "
                        "from rest, which a jerk limit cannot hold); a number needs --method bspline "
                        "[start_acceleration]")
    p.add_argument("--end-acceleration", metavar="AT",
                   help="path acceleration s̈ at the end [1/s²], or free (default: as --start-acceleration) "
                        "[end_acceleration]")
    p.add_argument("--stop-at", action="append", metavar="S",
                   help="come to rest at path parameter S in (0, 1) (the same rule of acceleration as the ends); "
                        "repeat for several [stops]")
    p.add_argument("--stop-at-waypoint", action="append", metavar="K",
                   help="come to rest at waypoint K (1-based row of --waypoints); repeat for several [stops]")
    p.add_argument("--dwell", metavar="T",
                   help="time to stay at each stop [s] (default: 0) [dwell_s]")
    p.add_argument("--row-rule", choices=ROW_RULES,
                   help="safe: rows at both ends of each interval and inside it; midpoint: the "
                        "paper's rule (default: safe) [row_rule]")
    p.add_argument("--tolerance", metavar="TOL",
                   help="largest relative excess of a limit on the dense check (default: 0.001 = 0.1 %%) "
                        "[tolerance]")
    rate = p.add_mutually_exclusive_group()
    rate.add_argument("--dt", metavar="DT",
                      help="sampling step of the exported trajectory [s] (default: 0.001) [output.dt_s]")
    rate.add_argument("--rate-hz", metavar="HZ",
                      help="sampling rate of the exported trajectory [Hz], e.g. 250 [output.rate_hz]")
    p.add_argument("--out", action="append", metavar="FILE",
                   help="exported trajectory by extension: .csv, .json, .npz, or .yaml (ROS 2 "
                        "trajectory_msgs/JointTrajectory); repeat for several [output.trajectory]")
    p.add_argument("--frame-id", metavar="FRAME", help="header frame_id of the ROS document (default: '') "
                                                       "[output.frame_id]")
    p.add_argument("--with-effort", action="store_true", default=None,
                   help="fill the effort of the ROS documents with the planned torques (a joint trajectory controller "
                        "takes effort only if it commands effort; without the flag it stays empty) "
                        "[output.with_effort]")
    p.add_argument("--plot", metavar="FILE.png", help="also write a plot of the plan [output.plot]")
    messages = p.add_argument_group("messages (not job keys: they change what is printed, not the job)")
    messages.add_argument("--verbose", "-v", action="store_true",
                          help="also print the solver details and the planner's full summary")
    messages.add_argument("--quiet", "-q", action="store_true", help="print nothing but errors")
    messages.add_argument("--progress", action="store_true",
                          help="show the progress bar over several job files even when stderr is not a terminal")
    p.set_defaults(run=cmd_plan)

    c = commands.add_parser(
        "check", help="check an exported trajectory against the limits, independently of the planner",
        description="Check a trajectory file on its own samples: qd and qdd against the velocity and acceleration "
                    "limits, torque recomputed by inverse dynamics of q, qd, qdd (friction included) against the "
                    "torque limits, positions against the robot's ranges, with --max-jerk the jerk (the worse of "
                    "qddd and the finite difference of qdd, a rest sample padded before a start and after an end "
                    "at rest), the tool frame's Cartesian limits (--max-tool-*: Pinocchio's kinematics of q, qd, "
                    "qdd, and the speed again from forward kinematics of q alone), and the file's consistency: the "
                    "finite differences of q against qd and qdd (Hermite rule), relative to the velocity limit. "
                    "Limits default to the robot's own (without its jerk); without --robot, the flags' limits are "
                    "checked (no torque); with --job, the job file's robot and limits (every frame's), the flags "
                    "over them. Exit 0 if every limit is within 1 + tolerance and the file is consistent, 1 "
                    "otherwise.")
    c.add_argument("file", metavar="FILE", help=TRAJECTORY_FILE_HELP)
    c.add_argument("--job", metavar="JOB.yaml", help=JOB_OF_FILE_HELP)
    c.add_argument("--robot", metavar="NAME_OR_URDF",
                   help=f"{robot_help}: its own limits apply where no flag gives one, and its model recomputes the "
                        f"torque (without it: kinematic limits only)")
    _add_robot_flags(c)
    _add_limit_flags(c, "check")
    c.add_argument("--tolerance", type=_fraction, default=DEFAULT_TOLERANCE, metavar="TOL",
                   help="allowed relative excess of a limit (default: 0.001 = 0.1 %%)")
    c.add_argument("--consistency-tolerance", type=_fraction, default=DEFAULT_CONSISTENCY_TOLERANCE,
                   metavar="C",
                   help="allowed mismatch of qd and the derivative of q, as a fraction of the velocity limit "
                        "(default: 0.01 = 1 %%). A consistent file sampled at 1 kHz stays near 0.1 %% (the "
                        "mismatch grows like the jump of qdd times dt / 8); a qd column off by more than 1 %% of "
                        "the limit anywhere fails (e.g. scaled by 2 %% where a joint runs at 50 %% of its limit, "
                        "or taken from another motion). Raise it for coarser sampling.")
    c.add_argument("--free-ends", action="store_true",
                   help="with --max-jerk: leave out the step of acceleration at an end at rest (by default a "
                        "rest sample is padded before the start and after the end, one step away, and a step of "
                        "qdd from rest counts as the jerk it is; plans made with --end-acceleration free have one)")
    c.set_defaults(run=cmd_check)

    g = commands.add_parser(
        "plot", help="plot an exported trajectory (velocity, acceleration, torque over time)",
        description="Plot a trajectory file: joint velocity, acceleration (jerk with --max-jerk) and, with a robot, "
                    "the torque recomputed by inverse dynamics, each over time and divided by its limit (the "
                    "robot's own, the job file's with --job, or the flags'), and a panel per Cartesian limit of a "
                    "frame; shaded where a joint is above 99 % of its limit.")
    g.add_argument("file", metavar="FILE", help=TRAJECTORY_FILE_HELP)
    g.add_argument("--job", metavar="JOB.yaml", help=JOB_OF_FILE_HELP)
    g.add_argument("--robot", metavar="NAME_OR_URDF",
                   help=f"{robot_help}: its limits normalise the plot and its model gives the torque")
    _add_robot_flags(g)
    _add_limit_flags(g, "plot")
    g.add_argument("--out", metavar="FILE.png", help="plot file (default: FILE with the extension .png)")
    g.set_defaults(run=cmd_plot)

    b = commands.add_parser("bench", help="regenerate the paper's Table 1 and Fig. 2 on this machine",
                            description="pathpacer bench paper: for the paper's paths A–D and each grid size, the "
                                        "conventional min-time SOCP and the presented max-speed LP with both row "
                                        "rules (median plan times, travel times, dense-check utilisation), and the "
                                        "smooth-trajectory experiment on path A with its figure.")
    b.add_argument("which", choices=["paper"], help="the benchmark to run")
    b.add_argument("--grids", default="100,200", help="comma-separated grid sizes N (default: 100,200)")
    b.add_argument("--repeats", type=int, default=5, help="runs per case; the median is reported (default: 5)")
    b.add_argument("--out-dir", metavar="DIR",
                   help="folder for paper-table.md, paper-table.json and figures/paper-fig2.png (default: a fresh "
                        "folder pathpacer-bench-<date-time>; `--out-dir docs` updates the docs, as `make "
                        "docs-figures` does)")
    b.add_argument("--quiet", action="store_true", help="print nothing but errors")
    b.set_defaults(run=cmd_bench)

    add_batch_parser(commands)

    d = commands.add_parser(
        "demo", help="plan, export, plot and check a default Racer3 path",
        description="Plan the Racer3 through six waypoints with its own limits, as a job file, export it at 1 kHz, "
                    "plot it and check the export as `pathpacer check` does. Writes waypoints.csv, job.yaml "
                    "(`pathpacer plan DIR/job.yaml` replays it), trajectory.csv, trajectory.yaml (ROS 2) and "
                    "plot.png; exit 0 if the check passes.")
    d.add_argument("--out-dir", default="pathpacer-demo", metavar="DIR",
                   help="folder for its 5 files: waypoints.csv, job.yaml, trajectory.csv, trajectory.yaml, plot.png "
                        "(default: pathpacer-demo)")
    d.set_defaults(run=cmd_demo)
    return parser


def main(argv=None) -> int:
    stdout = sys.stdout
    sys.stdout = _QuietOnBrokenPipe(stdout)
    try:
        return _main(argv)
    finally:
        sys.stdout.flush()
        sys.stdout = stdout


def _main(argv) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:   # argparse: --help / --version (0) or a usage error (2), already printed
        return exit_.code if isinstance(exit_.code, int) else EXIT_INVALID
    try:
        return args.run(args)
    except PathpacerError as err:
        code, message = _exit_code(err)
    except OSError as err:
        code = EXIT_INVALID
        message = f"{err.filename}: {err.strerror or err}" if err.filename is not None else str(err)
    except KeyboardInterrupt:
        _stderr("interrupted")
        return 130
    except Exception as err:  # a bug of ours, not the user's: say so, without a traceback, as a solver failure
        code = EXIT_SOLVER
        message = (f"internal error ({type(err).__name__}: {err}); this is a pathpacer bug: please report it with "
                   f"the job file or the command line")
    _stderr(f"error: {message}")
    return code


def _exit_code(err: PathpacerError) -> tuple[int, str]:
    """The exit code of a pathpacer error: 2 invalid input, 3 infeasible, 4 solver or verification failure."""
    if isinstance(err, Infeasible):
        return EXIT_INFEASIBLE, str(err)
    if isinstance(err, (SolverFailed, VerificationFailed)):
        return EXIT_SOLVER, str(err)
    return EXIT_INVALID, str(err)


if __name__ == "__main__":
    sys.exit(main())
