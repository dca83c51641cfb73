"""The ``pathpacer`` command: plan, check, plot, demo.

Exit codes: 0 success, 1 check failed, 2 invalid input (bad arguments, missing or unreadable files),
3 infeasible (no motion satisfies the limits), 4 solver or verification failure.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
import zipfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from . import __version__, robots
from .check import DEFAULT_CONSISTENCY_TOLERANCE, DEFAULT_TOLERANCE, Finding, check_samples
from .errors import Infeasible, InvalidInput, PathpacerError, SolverFailed, VerificationFailed
from .limits import UNITS, Limits
from .path import JointPath
from .planner import METHODS, ROW_RULES, plan
from .robot import Robot
from .trajectory import SampledTrajectory

__all__ = ["main", "check_samples", "read_waypoints", "load_robot", "load_trajectory", "format_findings"]

EXIT_OK, EXIT_CHECK_FAILED, EXIT_INVALID, EXIT_INFEASIBLE, EXIT_SOLVER = 0, 1, 2, 3, 4
TRAJECTORY_FORMATS = (".csv", ".json", ".npz")
LIMIT_FLAGS = {"velocity": "--max-velocity", "acceleration": "--max-acceleration", "torque": "--max-torque",
               "jerk": "--max-jerk"}


# ---------------------------------------------------------------------------------------------- inputs

def parse_limit(text: str):
    """A positive number or a comma-separated per-joint list of them (argparse type of the --max-* flags)."""
    items = [item.strip() for item in str(text).split(",")]
    values = []
    for item in items:
        try:
            value = float(item)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{item!r} is not a number; expected a positive number for all joints or a comma-separated "
                f"list of one per joint, e.g. 3 or 3,3.5,4") from None
        if not (np.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(
                f"{item!r} must be a positive finite number (a limit applies as ± that value); expected a "
                f"positive number or a comma-separated list of one per joint, e.g. 3 or 3,3.5,4")
        values.append(value)
    return values[0] if len(values) == 1 else values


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


def load_robot(spec: str) -> Robot:
    """A built-in robot by name (``pathpacer.robots.BUILT_IN``) or a URDF file by path."""
    name = str(spec).strip()
    if name.lower() in robots.BUILT_IN:
        return robots.BUILT_IN[name.lower()]()
    if Path(name).is_file():
        return Robot.from_urdf(name)
    known = ", ".join(robots.BUILT_IN)
    if name.lower().endswith(".urdf") or os.sep in name or "/" in name:
        raise InvalidInput(f"--robot: no URDF file at {name!r}; give the path of a URDF file or a built-in robot "
                           f"name ({known}).")
    raise InvalidInput(f"--robot: unknown robot {name!r}; give a built-in name ({known}) or the path of a "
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


def read_waypoints(file) -> tuple[np.ndarray, list[str] | None]:
    """Waypoints (m, n) [rad] from a CSV file, one row per waypoint and one column per joint, and the joint
    names of its header line (a first line that does not parse as numbers), or None without a header.

    Blank lines and lines starting with '#' are skipped; cells are separated by commas (or semicolons,
    or white space)."""
    file = Path(file)
    if not file.is_file():
        problem = "is not a file" if file.exists() else "does not exist"
        raise InvalidInput(f"--waypoints: the waypoint file {str(file)!r} {problem}.")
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
                               f"column per joint on every line.")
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


def _match_columns(waypoints, names, robot: Robot, file, warn):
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


def user_limits(args, n_joints: int, names=("velocity", "acceleration", "torque")) -> Limits | None:
    """Limits with only the flags that were given, each checked against the number of joints."""
    given = {}
    for name in names:
        value = getattr(args, f"max_{name}", None)
        if value is None:
            continue
        if isinstance(value, list) and len(value) != n_joints:
            raise InvalidInput(f"{LIMIT_FLAGS[name]}: {len(value)} values given, but the robot has {n_joints} "
                               f"joints; give one value per joint (comma-separated) or a single number for all.")
        given[name] = value
    return Limits(**given) if given else None


def _check_limits(args, robot: Robot, n_joints: int) -> Limits:
    """The limits `check` and `plot` use: the robot's own (without its jerk) under the user's flags."""
    user = user_limits(args, n_joints, ("velocity", "acceleration", "torque", "jerk"))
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


def _output_file(file, formats, flag) -> Path:
    file = Path(file)
    if file.suffix.lower() not in formats:
        raise InvalidInput(f"{flag}: {str(file)!r} has the extension {file.suffix!r}; use {', '.join(formats)}.")
    if file.parent and not file.parent.is_dir():
        raise InvalidInput(f"{flag}: the folder {str(file.parent)!r} of {str(file)!r} does not exist.")
    return file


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
                f"by {finding.value:.3g} rad/s, relative to the {finding.detail} (allowed "
                f"{100 * finding.allowed:g} %)  {verdict}")
    unit = UNITS[finding.name]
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

def cmd_plan(args) -> int:
    robot = load_robot(args.robot)
    out = _output_file(args.out, TRAJECTORY_FORMATS, "--out")
    if args.plot is not None:
        from .plot import check_plot_file
        check_plot_file(args.plot)
    waypoints, names = read_waypoints(args.waypoints)
    waypoints = _match_columns(waypoints, names, robot, args.waypoints, _stderr)
    limits = user_limits(args, robot.n_joints)
    path = JointPath.from_waypoints(waypoints, joint_names=list(robot.joint_names))
    result = plan(path, limits, robot=robot, method=args.method, grid=args.grid, start_speed=args.start_speed,
                  end_speed=args.end_speed, row_rule=args.row_rule)
    samples = result.sample(args.dt)
    samples.save(out)
    grid_text = f"grid {result.grid.size - 1}"
    print(f"{robot.name}: {waypoints.shape[0]} waypoints from {args.waypoints}, {result.method} method "
          f"({result.row_rule} rows), {grid_text}")
    print(f"duration: {result.duration_s:.6f} s")
    print(f"plan time: {1e3 * result.total_time_s:.2f} ms (solve {1e3 * result.solve_time_s:.2f} ms)")
    report = result.report
    print(f"largest utilisation of each limit (dense check, tolerance {100 * report.tolerance:g} %: "
          f"{'passed' if report.passed else 'FAILED'}):")
    for name, check in report.utilisation().items():
        unit = UNITS[name]
        print(f"  {name:<13}{100 * check.ratio:8.2f} %  {_joint_label(robot, check.joint)} at t = {check.t_s:.4f} s, "
              f"s = {check.s:.4f}: {check.value:.6g} {unit} against {check.bound:.6g} {unit}")
    for repair in report.repairs:
        print(f"repair: {repair}")
    for note in result.notes:
        print(f"note: {note}")
    if args.verbose:
        print(result.summary())
    _range_warnings(samples, robot, _stderr)
    fields = "t, s, q, qd, qdd, qddd" + (", tau" if samples.tau is not None else "")
    print(f"wrote {out}: {samples.t.size} samples every {args.dt:g} s ({fields} of {samples.n_joints} joints)")
    if args.plot is not None:
        from .plot import plot_result
        print(f"wrote {plot_result(result, args.plot, dt_s=min(args.dt, result.duration_s / 1000))}")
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
    _range_warnings(samples, robot, _stderr)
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


# ---------------------------------------------------------------------------------------------- parser

def _add_limit_flags(parser, jerk=False):
    group = parser.add_argument_group("limits (a number for all joints, or a comma-separated per-joint list)")
    group.add_argument("--max-velocity", type=parse_limit, metavar="V",
                       help="joint velocity limit [rad/s] (default: the robot's URDF velocity limits)")
    group.add_argument("--max-acceleration", type=parse_limit, metavar="A",
                       help="joint acceleration limit [rad/s²] (default: the robot's documented defaults, if any)")
    group.add_argument("--max-torque", type=parse_limit, metavar="T",
                       help="joint torque limit [N·m] (default: the robot's URDF effort limits)")
    if jerk:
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

    p = commands.add_parser("plan", help="plan the time-optimal motion through CSV waypoints and export it",
                            description="Plan the time-optimal motion along the quintic spline through the "
                                        "waypoints, check it densely and export it sampled every --dt seconds.")
    p.add_argument("--robot", required=True, help=robot_help)
    p.add_argument("--waypoints", required=True, metavar="FILE.csv",
                   help="one row per waypoint, one column per joint [rad]; optional header line of joint names")
    p.add_argument("--method", choices=METHODS, default="linear",
                   help="linear: the max-speed LP (HiGHS); socp: the min-time SOCP (Clarabel) (default: linear)")
    p.add_argument("--grid", type=_positive(int), default=100, metavar="N",
                   help="number of grid intervals along the path (default: 100)")
    _add_limit_flags(p)
    p.add_argument("--start-speed", type=_non_negative, default=0.0, metavar="S0",
                   help="path speed ṡ at the start [1/s]; the path parameter runs from 0 to 1 (default: 0, rest)")
    p.add_argument("--end-speed", type=_non_negative, default=0.0, metavar="ST",
                   help="path speed ṡ at the end [1/s] (default: 0, rest)")
    p.add_argument("--row-rule", choices=ROW_RULES, default="safe",
                   help="safe: acceleration and torque rows at both ends of each interval; midpoint: the "
                        "paper's rule (default: safe)")
    p.add_argument("--dt", type=_positive(float), default=1e-3, metavar="DT",
                   help="sampling step of the exported trajectory [s] (default: 0.001)")
    p.add_argument("--out", required=True, metavar="FILE", help="exported trajectory: .csv, .json or .npz")
    p.add_argument("--plot", metavar="FILE.png", help="also write a plot of the plan")
    p.add_argument("--verbose", "-v", action="store_true", help="also print the planner's full summary")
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
    _add_limit_flags(g, jerk=False)
    g.add_argument("--out", metavar="FILE.png", help="plot file (default: FILE with the extension .png)")
    g.set_defaults(run=cmd_plot)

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
    except InvalidInput as err:
        code, message = EXIT_INVALID, str(err)
    except Infeasible as err:
        code, message = EXIT_INFEASIBLE, str(err)
    except (SolverFailed, VerificationFailed) as err:
        code, message = EXIT_SOLVER, str(err)
    except PathpacerError as err:
        code, message = EXIT_INVALID, str(err)
    except OSError as err:
        code = EXIT_INVALID
        message = f"{err.filename}: {err.strerror or err}" if err.filename is not None else str(err)
    except KeyboardInterrupt:
        _stderr("interrupted")
        return 130
    _stderr(f"error: {message}")
    return code

if __name__ == "__main__":
    sys.exit(main())
