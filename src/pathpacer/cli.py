"""The ``pathpacer`` command: plan, check, plot, batch, demo.

``pathpacer plan [JOB.yaml ...] [flags]`` runs job files (docs/job-file.md); every flag sets one key of
the job and overrides the file. Without a job file the flags alone describe the job.

Exit codes: 0 success, 1 check failed, 2 invalid input (bad arguments, missing or unreadable files),
3 infeasible (no motion satisfies the limits), 4 solver or verification failure.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import warnings
import zipfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from . import __version__, robots
from .batch_cli import add_batch_parser
from .check import DEFAULT_CONSISTENCY_TOLERANCE, DEFAULT_TOLERANCE, Finding, check_samples
from .errors import Infeasible, InvalidInput, PathpacerError, SolverFailed, VerificationFailed
from .export import ROS_FORMATS, TRAJECTORY_FORMATS  # noqa: F401  (cli.TRAJECTORY_FORMATS, as before)
from .job import Job, load_robot, read_waypoints
from .limits import UNITS, Limits
from .planner import METHODS, ROW_RULES
from .progress import Progress
from .robot import Robot
from .trajectory import SampledTrajectory

__all__ = ["main", "check_samples", "read_waypoints", "load_robot", "load_trajectory", "format_findings",
           "FLAG_KEYS"]

EXIT_OK, EXIT_CHECK_FAILED, EXIT_INVALID, EXIT_INFEASIBLE, EXIT_SOLVER = 0, 1, 2, 3, 4
#: The job-file key each `pathpacer plan` flag sets (docs/job-file.md lists them too).
FLAG_KEYS = {"--robot": "robot.model", "--waypoints": "path.waypoints_file", "--path": "path.paper",
             "--paper-path": "path.paper",
             "--method": "method", "--grid": "grid", "--row-rule": "row_rule", "--tolerance": "tolerance",
             "--start-speed": "start_speed", "--end-speed": "end_speed", "--max-velocity": "limits.velocity",
             "--max-acceleration": "limits.acceleration", "--max-torque": "limits.torque",
             "--max-jerk": "limits.jerk", "--dt": "output.dt_s", "--rate-hz": "output.rate_hz",
             "--out": "output.trajectory", "--plot": "output.plot", "--frame-id": "output.frame_id"}
METHOD_HELP = {"linear": "the paper's max-speed LP, piecewise-linear z (HiGHS)",
               "socp": "the min-time SOCP baseline (Clarabel)",
               "bspline": "B-spline z, smooth: the method for jerk limits"}
LIMIT_FLAGS = {"velocity": "--max-velocity", "acceleration": "--max-acceleration", "torque": "--max-torque",
               "jerk": "--max-jerk"}


# ---------------------------------------------------------------------------------------------- inputs

def parse_limit(text: str):
    """A positive number, a comma-separated per-joint list of them, or a percentage of the robot's own limit
    ("80%", or "80%,90%,..." per joint; returned as {"scale": ...}) (argparse type of the --max-* flags)."""
    items = [item.strip() for item in str(text).split(",")]
    percent = [item.endswith("%") for item in items]
    if any(percent) and not all(percent):
        raise argparse.ArgumentTypeError(
            f"{text!r} mixes percentages and values; give values for all joints (e.g. 3,3.5) or percentages of "
            f"the robot's own limits for all (e.g. 80% or 80%,90%)")
    values = []
    for item in items:
        number = item[:-1].strip() if item.endswith("%") else item
        try:
            value = float(number)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{item!r} is not a number; expected a positive number for all joints or a comma-separated "
                f"list of one per joint, e.g. 3 or 3,3.5,4 (or a percentage of the robot's own limit, e.g. "
                f"80%)") from None
        if not (np.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(
                f"{item!r} must be a positive finite number (a limit applies as ± that value); expected a "
                f"positive number or a comma-separated list of one per joint, e.g. 3 or 3,3.5,4")
        values.append(value / 100.0 if item.endswith("%") else value)
    value = values[0] if len(values) == 1 else values
    return {"scale": value} if all(percent) else value


def _positive(kind):
    def convert(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a{'n integer' if kind is int else ' number'}") \
                from None
        if not (np.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(f"{text!r} must be > 0")
        return value
    convert.__name__ = kind.__name__
    return convert


def _non_negative(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (np.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"{text!r} must be ≥ 0 and finite")
    return value


def user_limits(args, n_joints: int, names=("velocity", "acceleration", "torque"), robot: Robot | None = None) \
        -> Limits | None:
    """Limits with only the flags that were given, each checked against the number of joints; a percentage
    ({"scale": f}) is that fraction of the robot's own limit."""
    given = {}
    own = robot.limits() if robot is not None else None
    for name in names:
        value = getattr(args, f"max_{name}", None)
        if value is None:
            continue
        scale = value["scale"] if isinstance(value, dict) else None
        count = scale if scale is not None else value
        if isinstance(count, list) and len(count) != n_joints:
            raise InvalidInput(f"{LIMIT_FLAGS[name]}: {len(count)} values given, but the robot has {n_joints} "
                               f"joints; give one value per joint (comma-separated) or a single number for all.")
        if scale is not None:
            if own is None or getattr(own, name) is None:
                whose = f"the robot {robot.name!r} has no {name} limit of its own" if robot is not None else \
                    "no robot is given"
                raise InvalidInput(f"{LIMIT_FLAGS[name]}: a percentage scales the robot's own {name} limit, but "
                                   f"{whose}; give the limit in {UNITS[name]}.")
            given[name] = np.asarray(getattr(own, name)) * np.asarray(scale)
            if getattr(own, f"min_{name}") is not None:
                given[f"min_{name}"] = np.asarray(getattr(own, f"min_{name}")) * np.asarray(scale)
        else:
            given[name] = value
    return Limits(**given) if given else None


def _check_limits(args, robot: Robot, n_joints: int) -> Limits:
    """The limits `check` and `plot` use: the robot's own (without its jerk) under the user's flags."""
    user = user_limits(args, n_joints, ("velocity", "acceleration", "torque", "jerk"), robot)
    if robot is None:
        return user
    own = robot.limits().replace(jerk=None, min_jerk=None)
    return (user or Limits()).merged_over(own)


def load_trajectory(file) -> SampledTrajectory:
    """``SampledTrajectory.load``, with any malformed content reported as InvalidInput (exit 2)."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")      # numpy's "empty input file": reported below instead
            samples = SampledTrajectory.load(file)
    except PathpacerError:
        raise
    except (ValueError, KeyError, IndexError, TypeError, AttributeError, EOFError, zipfile.BadZipFile) as err:
        raise InvalidInput(f"{file}: not a readable pathpacer trajectory ({type(err).__name__}: {err}).") from None
    for name in ("t", "q", "qd", "qdd"):
        if getattr(samples, name, None) is None:
            raise InvalidInput(f"{file}: not a pathpacer trajectory: {name} is missing.")
    t = np.asarray(samples.t)
    if t.ndim != 1 or t.size < 2 or np.ndim(samples.q) != 2 or samples.q.shape[0] != t.size:
        raise InvalidInput(f"{file}: not a pathpacer trajectory: it needs at least 2 samples with one row of q, qd, "
                           f"qdd per time t (t has shape {t.shape}, q {np.shape(samples.q)}).")
    return samples


# ---------------------------------------------------------------------------------------------- output

def _joint_label(robot, joint):
    if robot is not None and 1 <= joint <= robot.n_joints:
        name = robot.joint_names[joint - 1]
        if name != f"joint_{joint}":
            return f"joint {joint} ({name})"
    return f"joint {joint}"


def format_finding(finding: Finding, robot=None) -> str:
    if not finding.checked:
        return f"  {finding.name:<13} not checked: {finding.detail}"
    verdict = "ok" if finding.passed else "EXCEEDED"
    where = f"{_joint_label(robot, finding.joint)} at t = {finding.t_s:.4f} s"
    if finding.name == "consistency":
        return (f"  {finding.name:<13}{100 * finding.ratio:8.3f} %  {where}: qd differs from the derivative of q "
                f"by {finding.value:.3g} {finding.unit or 'rad/s'}, relative to the {finding.detail} (allowed "
                f"{100 * finding.allowed:g} %)  {verdict}")
    unit = finding.unit or UNITS[finding.name]
    source = f" [{finding.detail}]" if finding.detail else ""
    return (f"  {finding.name:<13}{100 * finding.ratio:8.2f} %  {where}: {finding.value:.6g} {unit} against "
            f"{finding.bound:.6g} {unit}{source}  {verdict}")


def format_findings(findings, robot=None) -> str:
    return "\n".join(format_finding(f, robot) for f in findings)


def _range_warnings(samples: SampledTrajectory, robot: Robot, warn):
    lower, upper = robot.position_lower, robot.position_upper
    for j in range(samples.n_joints):
        q = samples.q[:, j]
        for index, outside in ((int(np.argmin(q)), q.min() < lower[j]), (int(np.argmax(q)), q.max() > upper[j])):
            if outside:
                warn(f"warning: {_joint_label(robot, j + 1)} reaches {q[index]:.4f} rad at t = "
                     f"{samples.t[index]:.4f} s, outside its range [{lower[j]:g}, {upper[j]:g}] rad of "
                     f"{robot.name!r} (pathpacer does not limit positions: change the waypoints).")


def _stderr(message):
    print(message, file=sys.stderr)


# ---------------------------------------------------------------------------------------------- commands

def plan_overrides(args) -> tuple[dict, dict]:
    """The job keys the `plan` flags set (file names made absolute from the working directory), and the
    flag that set each key (named in validation errors)."""
    overrides, flags = {}, {}

    def put(key, value, flag):
        overrides[key] = value
        flags[key] = flag

    if args.robot is not None:
        put("robot.model", _absolute_unless_builtin(args.robot), "--robot")
    if args.waypoints is not None:
        put("path", {"waypoints_file": os.path.abspath(args.waypoints)}, "--waypoints")
    if args.paper_path is not None:
        put("path", {"paper": args.paper_path}, "--paper-path")
    for flag in ("--method", "--grid", "--row-rule", "--tolerance", "--start-speed", "--end-speed", "--frame-id"):
        value = getattr(args, flag[2:].replace("-", "_"))
        if value is not None:
            put(FLAG_KEYS[flag], value, flag)
    for name, flag in LIMIT_FLAGS.items():
        value = getattr(args, f"max_{name}", None)
        if value is not None:
            put(f"limits.{name}", value, flag)
    if args.dt is not None:
        put("output.dt_s", args.dt, "--dt")
        overrides["output.rate_hz"] = None
    if args.rate_hz is not None:
        put("output.rate_hz", args.rate_hz, "--rate-hz")
        overrides["output.dt_s"] = None
    if args.out:
        put("output.trajectory", [os.path.abspath(f) for f in args.out], "--out")
    if args.plot is not None:
        put("output.plot", os.path.abspath(args.plot), "--plot")
    return overrides, flags


def _absolute_unless_builtin(name: str) -> str:
    """A URDF file name made absolute (the job file's folder must not change its meaning); a name kept."""
    return os.path.abspath(name) if Path(name).is_file() or name.lower().endswith(".urdf") or "/" in name \
        or os.sep in name else name


def cmd_plan(args) -> int:
    if args.quiet and args.verbose:
        raise InvalidInput("--quiet and --verbose contradict each other; give one of them.")
    overrides, flags = plan_overrides(args)
    files = list(args.jobs)
    if len(files) > 1:
        shared = [flags[key] for key in ("output.trajectory", "output.plot") if key in flags]
        if shared:
            raise InvalidInput(f"{' and '.join(shared)} with {len(files)} job files would write every job to the "
                               f"same file; give the outputs in each job file (output.trajectory, output.plot).")
    echo = (lambda *_: None) if args.quiet else print
    warn = (lambda *_: None) if args.quiet else _stderr
    if len(files) <= 1:
        job = Job.load(files[0], overrides, flags) if files else Job.from_dict({}, overrides=overrides,
                                                                               flag_names=flags)
        return _run_job(job, args, echo, warn)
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


def _run_job(job: Job, args, echo, warn) -> int:
    started = time.perf_counter()
    result = job.plan(warn)
    robot = result.trajectory.robot
    robot_text = robot.name if robot is not None else "no robot"
    echo(f"{robot_text}: {job.path.describe()}, {result.method} method ({result.row_rule} rows), grid "
         f"{result.grid.size - 1}")
    echo(f"duration: {result.duration_s:.6f} s")
    echo(f"plan time: {1e3 * result.total_time_s:.2f} ms (solve {1e3 * result.solve_time_s:.2f} ms)")
    report = result.report
    echo(f"largest utilisation of each limit (dense check, tolerance {100 * report.tolerance:g} %: "
         f"{'passed' if report.passed else 'FAILED'}):")
    for name, check in report.utilisation().items():
        unit = check.unit or UNITS[name]
        echo(f"  {name:<13}{100 * check.ratio:8.2f} %  {_joint_label(robot, check.joint)} at t = {check.t_s:.4f} s, "
             f"s = {check.s:.4f}: {check.value:.6g} {unit} against {check.bound:.6g} {unit}")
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
    if robot is not None:
        _range_warnings(samples, robot, warn)
    for file in job.write_outputs(result, samples):
        if file.suffix.lower() in ROS_FORMATS:
            echo(f"wrote {file}: ROS 2 trajectory_msgs/JointTrajectory, {samples.t.size} points every "
                 f"{job.output.dt_s:g} s (frame_id {job.output.frame_id!r})")
        elif samples is not None and file in job.output.trajectory:
            fields = "t, s, q, qd, qdd, qddd" + (", tau" if samples.tau is not None else "")
            echo(f"wrote {file}: {samples.t.size} samples every {job.output.dt_s:g} s ({fields} of "
                 f"{samples.n_joints} joints)")
        else:
            echo(f"wrote {file}")
    if not job.output.trajectory:
        echo("no trajectory file written (give --out FILE or output.trajectory in the job file)")
    if args.verbose:
        echo(f"job done in {time.perf_counter() - started:.3f} s")
    return EXIT_OK


def cmd_check(args) -> int:
    if not (0 <= args.tolerance < 1):
        raise InvalidInput(f"--tolerance is a fraction (0.001 = 0.1 %) in [0, 1), got {args.tolerance:g}.")
    robot = load_robot(args.robot)
    samples = load_trajectory(args.file)
    if samples.n_joints != robot.n_joints:
        raise InvalidInput(f"{args.file}: the trajectory has {samples.n_joints} joints but the robot "
                           f"{robot.name!r} has {robot.n_joints}.")
    limits = _check_limits(args, robot, samples.n_joints)
    findings = check_samples(samples, robot, limits, args.tolerance, args.consistency_tolerance)
    steps = np.diff(samples.t)
    print(f"checking {args.file}: {samples.t.size} samples over {samples.duration_s:.6f} s (dt "
          f"{np.median(steps):.6g} s), {samples.n_joints} joints, robot {robot.name!r}, tolerance "
          f"{100 * args.tolerance:g} %")
    print(format_findings(findings, robot))
    failed = [f for f in findings if not f.passed]
    if failed:
        print(f"check FAILED: {', '.join(f'{f.name} (joint {f.joint}, {100 * f.ratio:.3g} %)' for f in failed)}")
        return EXIT_CHECK_FAILED
    print("check passed")
    return EXIT_OK


def cmd_plot(args) -> int:
    from .plot import check_plot_file, plot_samples
    file = Path(args.file)
    out = check_plot_file(args.out if args.out is not None else file.with_suffix(".png"))
    robot = load_robot(args.robot) if args.robot is not None else None
    samples = load_trajectory(file)
    if robot is not None:
        if samples.n_joints != robot.n_joints:
            raise InvalidInput(f"{file}: the trajectory has {samples.n_joints} joints but the robot "
                               f"{robot.name!r} has {robot.n_joints}.")
        samples = replace(samples, tau=robot.inverse_dynamics(samples.q, samples.qd, samples.qdd),
                          joint_names=samples.joint_names or robot.joint_names)
    limits = _check_limits(args, robot, samples.n_joints)
    plot_samples(samples, limits, out, title=f"{file.name}{f' on {robot.name}' if robot else ''}: duration "
                                             f"{samples.duration_s:.4f} s, {samples.t.size} samples")
    print(f"wrote {out}")
    return EXIT_OK


def cmd_demo(args) -> int:
    from .demo import run_demo
    return run_demo(args.out_dir)


def cmd_bench(args) -> int:
    from .paper_bench import write
    grids = tuple(int(g) for g in args.grids.split(",") if g.strip())
    if not grids or min(grids) < 2 or args.repeats < 1:
        raise InvalidInput(f"bench paper: --grids must list grid sizes ≥ 2 (e.g. 100,200), got {args.grids!r}; "
                           f"--repeats ≥ 1, got {args.repeats}.")
    command = "pathpacer bench paper" + (f" --grids {args.grids}" if args.grids != "100,200" else "") + \
        (f" --repeats {args.repeats}" if args.repeats != 5 else "")
    markdown, data = write(args.out, args.json, args.figure, grids, args.repeats, command,
                           progress=None if args.quiet else lambda step: _stderr(f"  done: {step}"))
    if not args.quiet:
        print(Path(markdown).read_text(encoding="utf-8"))
        print(f"wrote {markdown}" + (f", {data}" if data else "") + (f", {args.figure}" if args.figure else ""))
    return EXIT_OK


# ---------------------------------------------------------------------------------------------- parser

def _add_limit_flags(parser, jerk=False, keys=False):
    group = parser.add_argument_group("limits (a number for all joints, a comma-separated per-joint list, or a "
                                      "percentage of the robot's own limit such as 80%)")

    def key(name):
        return f" [limits.{name}]" if keys else ""

    group.add_argument("--max-velocity", type=parse_limit, metavar="V",
                       help=f"joint velocity limit [rad/s] (default: the robot's URDF velocity limits){key('velocity')}")
    group.add_argument("--max-acceleration", type=parse_limit, metavar="A",
                       help=f"joint acceleration limit [rad/s²] (default: the robot's documented defaults, if "
                            f"any){key('acceleration')}")
    group.add_argument("--max-torque", type=parse_limit, metavar="T",
                       help=f"joint torque limit [N·m] (default: the robot's URDF effort limits){key('torque')}")
    if jerk and keys:
        group.add_argument("--max-jerk", type=parse_limit, metavar="J",
                           help="joint jerk limit [rad/s³]; needs a method with a smooth speed profile (linear "
                                "and socp refuse it, exit 2) [limits.jerk]")
    elif jerk:
        group.add_argument("--max-jerk", type=parse_limit, metavar="J",
                           help="joint jerk limit [rad/s³] (default: not checked); the jerk is the worse of the "
                                "file's qddd and the finite difference of qdd between samples")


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
                    "--dt seconds. The job is a job file (YAML or JSON, docs/job-file.md) and/or these flags; "
                    "each flag sets one key of the job and overrides the file (the key is given in brackets).",
        epilog="exit codes: 0 success, 2 invalid input, 3 infeasible, 4 solver or verification failure; with "
               "several job files, the code of the first job that failed")
    p.add_argument("jobs", nargs="*", metavar="JOB", help="job files (.yaml, .yml, .json); several run one by one "
                                                          "with a progress bar on a terminal")
    p.add_argument("--robot", help=f"{robot_help} [robot.model]")
    source = p.add_mutually_exclusive_group()
    source.add_argument("--waypoints", metavar="FILE.csv",
                        help="one row per waypoint, one column per joint [rad]; optional header line of joint "
                             "names [path.waypoints_file]")
    source.add_argument("--path", "--paper-path", dest="paper_path", metavar="NAME",
                        help="one of the paper's paths A, B, C, D (pathpacer.paths.paper) instead of --waypoints [path.paper]")
    p.add_argument("--method", choices=METHODS,
                   help="; ".join(f"{m}: {METHOD_HELP.get(m, 'see docs/methods.md')}" for m in METHODS)
                        + " (default: linear) [method]")
    p.add_argument("--grid", type=_positive(int), metavar="N",
                   help="number of grid intervals along the path (default: 100) [grid]")
    _add_limit_flags(p, jerk=True, keys=True)
    p.add_argument("--start-speed", type=_non_negative, metavar="S0",
                   help="path speed ṡ at the start [1/s]; the path parameter runs from 0 to 1 (default: 0, rest) "
                        "[start_speed]")
    p.add_argument("--end-speed", type=_non_negative, metavar="ST",
                   help="path speed ṡ at the end [1/s] (default: 0, rest) [end_speed]")
    p.add_argument("--row-rule", choices=ROW_RULES,
                   help="safe: rows at both ends of each interval and inside it; midpoint: the "
                        "paper's rule (default: safe) [row_rule]")
    p.add_argument("--tolerance", type=_non_negative, metavar="TOL",
                   help="largest relative excess of a limit on the dense check (default: 0.001 = 0.1 %%) "
                        "[tolerance]")
    rate = p.add_mutually_exclusive_group()
    rate.add_argument("--dt", type=_positive(float), metavar="DT",
                      help="sampling step of the exported trajectory [s] (default: 0.001) [output.dt_s]")
    rate.add_argument("--rate-hz", type=_positive(float), metavar="HZ",
                      help="sampling rate of the exported trajectory [Hz], e.g. 250 [output.rate_hz]")
    p.add_argument("--out", action="append", metavar="FILE",
                   help="exported trajectory by extension: .csv, .json, .npz, or .yaml (ROS 2 "
                        "trajectory_msgs/JointTrajectory); repeat for several [output.trajectory]")
    p.add_argument("--frame-id", metavar="FRAME", help="header frame_id of the ROS document (default: '') "
                                                       "[output.frame_id]")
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
                    "torque limits, and the file's consistency: qd against the finite-difference derivative of q "
                    "(trapezoid rule), relative to the velocity limit. Limits default to the robot's own "
                    "(without its jerk). Exit 0 if every limit is within 1 + tolerance and the file is "
                    "consistent, 1 otherwise.")
    c.add_argument("file", metavar="FILE", help="trajectory written by `pathpacer plan` (.csv, .json, .npz)")
    c.add_argument("--robot", required=True, help=robot_help)
    _add_limit_flags(c, jerk=True)
    c.add_argument("--tolerance", type=_non_negative, default=DEFAULT_TOLERANCE, metavar="TOL",
                   help="allowed relative excess of a limit (default: 0.001 = 0.1 %%)")
    c.add_argument("--consistency-tolerance", type=_positive(float), default=DEFAULT_CONSISTENCY_TOLERANCE,
                   metavar="C",
                   help="allowed mismatch of qd and the derivative of q, as a fraction of the velocity limit "
                        "(default: 0.01 = 1 %%). A consistent file sampled at 1 kHz stays near 0.1 %% (the "
                        "mismatch grows like the jump of qdd times dt / 8); a qd column off by more than 1 %% of "
                        "the limit anywhere fails (e.g. scaled by 2 %% where a joint runs at 50 %% of its limit, "
                        "or taken from another motion). Raise it for coarser sampling.")
    c.set_defaults(run=cmd_check)

    g = commands.add_parser("plot", help="plot an exported trajectory (velocity, acceleration, torque over time)")
    g.add_argument("file", metavar="FILE", help="trajectory written by `pathpacer plan` (.csv, .json, .npz)")
    g.add_argument("--robot", help=f"{robot_help}: its limits normalise the plot and its model gives the torque")
    _add_limit_flags(g, jerk=True)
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
    b.add_argument("--out", default="docs/paper-table.md", help="Markdown report (default: docs/paper-table.md)")
    b.add_argument("--json", default="docs/paper-table.json", help="raw figures (default: docs/paper-table.json)")
    b.add_argument("--figure", default="docs/figures/paper-fig2.png",
                   help="Fig. 2 redrawn (default: docs/figures/paper-fig2.png)")
    b.add_argument("--quiet", action="store_true", help="print nothing but errors")
    b.set_defaults(run=cmd_bench)

    add_batch_parser(commands)

    d = commands.add_parser("demo", help="plan, export, plot and check a default Racer3 path")
    d.add_argument("--out-dir", default="pathpacer-demo", metavar="DIR",
                   help="folder for trajectory.csv, waypoints.csv and plot.png (default: pathpacer-demo)")
    d.set_defaults(run=cmd_demo)
    return parser


def main(argv=None) -> int:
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
