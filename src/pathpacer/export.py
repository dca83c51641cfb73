"""Trajectory files: one table from a file's extension to its writer and reader.

| extension | what |
|---|---|
| ``.csv`` | header ``t,s,q_<joint>...,qd_<joint>...,qdd_<joint>...,qddd_<joint>...,tau_<joint>...`` (tau with a robot) |
| ``.json`` | ``{joint_names, units, t, s, q, qd, qdd, qddd, tau}`` |
| ``.npz`` | numpy arrays of the same names |
| ``.yaml``, ``.yml`` | the ROS 2 ``trajectory_msgs/msg/JointTrajectory`` message |
| ``.goal.yaml`` | a ROS 2 ``control_msgs/action/FollowJointTrajectory`` goal holding that message |

Writers take any object with the attributes of a ``SampledTrajectory`` (``t``, ``s``, ``q``, ``qd``, ``qdd``,
``qddd``, ``tau``, ``joint_names``); readers return a plain mapping of those fields (``s`` NaN and ``qddd``
None where a file has none; ``derived`` lists the fields computed from the positions because the file has
no column for them), which ``SampledTrajectory.load`` turns into samples. So this module imports no other
part of pathpacer but its errors, and trajectory.py imports it, not the other way round.

The CSV reader also takes other tools' exports: a time column (``t``, ``time``, ``time_s``,
``time_from_start``, ``timestamp``) and position columns, optionally velocities and accelerations
(docs/file-formats.md lists the column names it knows).

Each format records the robot the plan was for (``SampledTrajectory.robot``: locked joints, payloads, gravity
…, ``Robot.setup()``): a ``# pathpacer robot: {JSON}`` comment line, the last line of a CSV file (the header
stays the first; ``numpy.loadtxt`` skips it, pandas with ``comment="#"``) and below the title comment of a ROS
YAML file, a ``robot`` entry in JSON and NPZ files; readers return it as ``robot`` (None without it).

ROS messages: ``time_from_start`` is t rounded to the nearest nanosecond; the last point is the end of the
motion; a zero header stamp means "start on receipt" to ros2_control's joint trajectory controller.
``effort`` is written only when asked for (``with_effort``): the joint trajectory controller refuses
trajectories with effort unless it commands effort.
"""

from __future__ import annotations

import csv
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from .errors import InvalidInput
from .limits import unit, units

ROS_FORMATS = (".yaml", ".yml")
GOAL_SUFFIX = ".goal.yaml"
TRAJECTORY_FORMATS = (".csv", ".json", ".npz") + ROS_FORMATS
FIELDS = ("q", "qd", "qdd", "qddd", "tau")
UNITS = {"t": "s", "q": "rad", "qd": "rad/s", "qdd": "rad/s^2", "qddd": "rad/s^3", "tau": "N*m"}
NANOSECONDS = 1_000_000_000
#: the comment line that records the plan's robot in CSV and ROS YAML files
ROBOT_COMMENT = "# pathpacer robot:"


@dataclass(frozen=True)
class Format:
    """One file format: ``write(samples, file, **options)`` and ``read(file) -> fields``."""

    name: str
    write: Callable
    read: Callable


def file_format(file) -> Format:
    """The format of ``file`` by its extension (``.goal.yaml`` before ``.yaml``)."""
    name = Path(file).name.lower()
    if name.endswith(GOAL_SUFFIX):
        return FORMATS[GOAL_SUFFIX]
    suffix = Path(file).suffix.lower()
    if suffix not in FORMATS:
        raise InvalidInput(f"trajectory file {str(file)!r}: unknown extension {Path(file).suffix!r}; use "
                           f"{', '.join(TRAJECTORY_FORMATS)} (or {GOAL_SUFFIX} for a FollowJointTrajectory goal).")
    return FORMATS[suffix]


def write_trajectory(samples, file, *, frame_id: str = "", with_effort: bool = False) -> Path:
    """Write ``samples`` in the format of ``file``'s extension; ``frame_id`` and ``with_effort`` concern the ROS
    formats only."""
    file = Path(file)
    form = file_format(file)
    if form.name in ("ros", "goal"):
        form.write(samples, file, frame_id=frame_id, with_effort=with_effort)
    else:
        form.write(samples, file)
    return file


def read_trajectory(file) -> dict:
    """The fields of the trajectory in ``file`` (see the module's docstring)."""
    return file_format(file).read(Path(file))


def robot_comment(samples) -> str:
    """The comment line recording the samples' robot (``ROBOT_COMMENT`` {JSON}), or "" without one."""
    robot = getattr(samples, "robot", None)
    return f"{ROBOT_COMMENT} {json.dumps(robot)}\n" if robot else ""


def robot_of_comments(lines, file) -> dict | None:
    """The robot a ``ROBOT_COMMENT`` line among ``lines`` records, or None."""
    for line in lines:
        if line.lstrip().startswith(ROBOT_COMMENT):
            return _robot_record(line.lstrip()[len(ROBOT_COMMENT):], file)
    return None


def _robot_record(text, file) -> dict | None:
    try:
        record = json.loads(text) if isinstance(text, str) else text
    except json.JSONDecodeError as err:
        raise InvalidInput(f"{file}: its robot record ({ROBOT_COMMENT} ...) is not valid JSON: {err}; remove that "
                           f"line to check the file against the robot you give.") from None
    if record is not None and not isinstance(record, dict):
        raise InvalidInput(f"{file}: its robot record is not a mapping; remove it to check the file against the "
                           f"robot you give.")
    return record or None


def joint_names_of(samples) -> list[str]:
    n = samples.q.shape[1]
    names = list(samples.joint_names or [f"joint_{j + 1}" for j in range(n)])
    if len(names) != n:
        raise InvalidInput(f"export: {len(names)} joint names for a trajectory of {n} joints.")
    return names


# ------------------------------------------------------------------------------------------- CSV

def columns(samples) -> list[str]:
    """``t, s, q_<name>..., qd_<name>..., ...`` for the fields the samples have (tau only with a robot)."""
    names = joint_names_of(samples)
    present = [f for f in FIELDS if getattr(samples, f) is not None]
    return ["t", "s"] + [f"{f}_{name}" for f in present for name in names]


def write_csv(samples, file):
    present = [getattr(samples, f) for f in FIELDS if getattr(samples, f) is not None]
    table = np.column_stack([samples.t, samples.s, *present])
    with open(file, "w", newline="") as handle:
        csv.writer(handle).writerow(columns(samples))
        np.savetxt(handle, table, delimiter=",", fmt="%.17g")
        handle.write(robot_comment(samples))  # last: the header stays the first line, as other readers expect


#: column names of other tools' exports, lower case: time; the prefix (``q_...``, ``position_...``) or
#: suffix (``..._pos``, ``.../position``) of each field
TIME_COLUMNS = ("t", "time", "time_s", "t_s", "time_from_start", "timestamp")
_FIELD_WORDS = {"qddd": ("qddd", "jerk"),
                "qdd": ("qdd", "ddq", "acc", "accel", "acceleration", "accelerations"),
                "qd": ("qd", "dq", "qdot", "vel", "velocity", "velocities"),
                "q": ("q", "pos", "position", "positions"),
                "tau": ("tau", "effort", "efforts", "torque", "torques")}
_SEPARATORS = r"[_./\[\s:]"


def _field_of(column: str) -> tuple[str | None, str]:
    """(field, joint) of a column name: ``qd_elbow`` -> (qd, elbow), ``elbow/velocity`` -> (qd, elbow),
    ``q3`` -> (q, 3); (None, name) for a plain joint name. Prefixes are tried before suffixes, longer words
    before shorter ones (``qdd_1`` is an acceleration, not a velocity of joint "d_1")."""
    name = column.strip()
    low = name.lower()
    for field, words in _FIELD_WORDS.items():
        for word in words:
            if low.startswith(word):
                rest = name[len(word):]
                joint = re.sub(rf"^{_SEPARATORS}+", "", rest).rstrip("]")
                # q3 and q_3 are joint 3's position; "qx" without a separator may be a joint's own name
                if joint and (joint != rest or rest[0].isdigit()):
                    return field, joint
    for field, words in _FIELD_WORDS.items():
        for word in words:
            if len(word) > 2 and low.endswith(word):
                head = name[:len(name) - len(word)]
                joint = re.sub(rf"{_SEPARATORS}+$", "", head)
                if joint and joint != head:
                    return field, joint
    return None, name


def read_csv(file: Path) -> dict:
    """The fields of a CSV trajectory: a header line naming the columns, then one row of numbers per sample
    (blank lines and lines starting with '#' are skipped; a ``ROBOT_COMMENT`` line among them gives ``robot``)."""
    with open(file, newline="", encoding="utf-8-sig") as handle:
        everything = list(handle)
    lines = [line for line in everything if line.strip() and not line.lstrip().startswith("#")]
    header = [cell.strip() for cell in next(csv.reader(lines[:1]), [])]
    if not header or all(is_number(cell) for cell in header):
        raise InvalidInput(f"{file}: a trajectory CSV needs a header line naming its columns: a time column "
                           f"({', '.join(TIME_COLUMNS)}) and one position column per joint (docs/file-formats.md).")
    if header[0].lower() not in TIME_COLUMNS:
        raise InvalidInput(f"{file}: the first column {header[0]!r} is not a time column; name it t (or "
                           f"{', '.join(TIME_COLUMNS[1:])}), in s.")
    table = _numbers(file, lines[1:], len(header))
    rest = list(enumerate(header))[1:]
    fields: dict = {"t": table[:, 0], "s": np.full(table.shape[0], np.nan), "joint_names": None}
    if rest and rest[0][1].lower() == "s":
        fields["s"] = table[:, rest[0][0]]
        rest = rest[1:]
    groups: dict[str, list[tuple[int, str]]] = {}
    for index, name in rest:
        field, joint = _field_of(name)
        groups.setdefault(field or "plain", []).append((index, joint))
    if "q" not in groups and "plain" in groups:
        groups["q"] = groups.pop("plain")       # time, then joint names: positions
    if "plain" in groups:
        raise InvalidInput(f"{file}: columns {', '.join(repr(n) for _, n in groups['plain'])} are neither "
                           f"positions, velocities, accelerations, jerks nor torques (docs/file-formats.md).")
    if "q" not in groups:
        raise InvalidInput(f"{file}: no position columns (q_<joint>, or the joint names after the time column).")
    n = len(groups["q"])
    for field, members in groups.items():
        if len(members) != n:
            raise InvalidInput(f"{file}: {len(members)} {field} columns but {n} position columns; give one "
                               f"column per joint for each quantity.")
        fields[field] = table[:, [index for index, _ in members]]
    names = [joint for _, joint in groups["q"]]
    fields["joint_names"] = tuple(names) if names != [str(j + 1) for j in range(n)] else None
    fields["robot"] = robot_of_comments(everything, file)
    return _complete(fields, file)


def _numbers(file: Path, rows: list[str], width: int) -> np.ndarray:
    if not rows:
        raise InvalidInput(f"{file}: the file has a header but no samples.")
    try:
        table = np.loadtxt(rows, delimiter=",", ndmin=2)
    except ValueError as err:
        raise InvalidInput(f"{file}: cannot read the numbers: {err}") from None
    if table.shape[1] != width:
        raise InvalidInput(f"{file}: {table.shape[1]} values per row, but the header names {width} columns.")
    if not np.all(np.isfinite(table)):
        row, column = np.argwhere(~np.isfinite(table))[0]
        raise InvalidInput(f"{file}: sample {row + 1}, column {column + 1} is {table[row, column]}; every value must "
                           f"be a finite number.")
    return table


def is_number(cell: str) -> bool:
    """Whether a CSV cell is a number (``float`` reads it)."""
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _complete(fields: dict, file) -> dict:
    """Fill the velocities and accelerations a file lacks by differentiating what it has (second-order
    finite differences in t), and list them in ``derived``."""
    t = np.asarray(fields["t"], dtype=float)
    derived = []
    for field, source in (("qd", "q"), ("qdd", "qd")):
        if fields.get(field) is None:
            if t.size < 3 or np.any(np.diff(t) <= 0):
                raise InvalidInput(f"{file}: no {field} in the file, and it cannot be derived from {source} "
                                   f"(that needs at least 3 samples at increasing times).")
            fields[field] = np.gradient(fields[source], t, axis=0, edge_order=2)
            derived.append(field)
    for field in ("qddd", "tau"):
        fields.setdefault(field, None)
    fields["derived"] = tuple(derived)
    return fields


# ------------------------------------------------------------------------------------------- JSON, NPZ

def field_units(kinds=None) -> dict:
    """The JSON document's units: one per field, or per joint (a list) where prismatic joints (m, N) are among
    revolute ones."""
    if not kinds or "prismatic" not in kinds:
        return dict(UNITS)
    quantities = {"q": "position", "qd": "velocity", "qdd": "acceleration", "qddd": "jerk", "tau": "torque"}
    ascii_unit = {"²": "^2", "³": "^3", "·": "*"}
    out = {"t": "s"}
    for field, quantity in quantities.items():
        per_joint = [unit(quantity, kind).translate(str.maketrans(ascii_unit)) for kind in kinds]
        out[field] = per_joint[0] if len(set(per_joint)) == 1 else per_joint
    return out


def write_json(samples, file):
    kinds = getattr(samples, "joint_kinds", None)
    document = {"joint_names": list(samples.joint_names) if samples.joint_names else None,
                "units": field_units(kinds), "joint_kinds": list(kinds) if kinds else None,
                "t": np.asarray(samples.t).tolist(), "s": np.asarray(samples.s).tolist()}
    if getattr(samples, "robot", None):
        document["robot"] = samples.robot
    for f in FIELDS:
        value = getattr(samples, f)
        document[f] = None if value is None else np.asarray(value).tolist()
    Path(file).write_text(json.dumps(document))


def read_json(file: Path) -> dict:
    data = json.loads(file.read_text())
    if not isinstance(data, dict):
        raise InvalidInput(f"{file}: not a pathpacer trajectory (a JSON object with t, q, qd, qdd).")
    fields = {k: None if data.get(k) is None else np.asarray(data[k], dtype=float) for k in ("t", "s") + FIELDS}
    fields["joint_names"] = tuple(data["joint_names"]) if data.get("joint_names") else None
    fields["robot"] = _robot_record(data.get("robot"), file)
    return _with_s(fields, file)


def write_npz(samples, file):
    arrays = {f: getattr(samples, f) for f in ("t", "s") + FIELDS if getattr(samples, f) is not None}
    if samples.joint_names:
        arrays["joint_names"] = np.array(samples.joint_names)
    if getattr(samples, "robot", None):
        arrays["robot"] = np.array(json.dumps(samples.robot))
    np.savez(file, **arrays)


def read_npz(file: Path) -> dict:
    with np.load(file) as data:
        fields = {k: (data[k] if k in data else None) for k in ("t", "s") + FIELDS}
        fields["joint_names"] = tuple(str(x) for x in data["joint_names"]) if "joint_names" in data else None
        fields["robot"] = _robot_record(str(data["robot"]), file) if "robot" in data else None
    return _with_s(fields, file)


def _with_s(fields: dict, file) -> dict:
    if fields.get("t") is None or fields.get("q") is None:
        raise InvalidInput(f"{file}: not a trajectory: it needs t and q.")
    if fields.get("s") is None:
        fields["s"] = np.full(np.shape(fields["t"]), np.nan)
    return _complete(fields, file)


# ------------------------------------------------------------------------------------------- ROS 2

def _yaml():
    import yaml
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml, dumper, loader


def split_time(t) -> tuple[np.ndarray, np.ndarray]:
    """Times ``t`` (M,) [s] ≥ 0 as whole seconds and nanoseconds (builtin_interfaces/Duration), rounded to 1 ns."""
    total = np.round(np.asarray(t, dtype=float) * NANOSECONDS).astype(np.int64)
    return total // NANOSECONDS, total % NANOSECONDS


def joint_trajectory_message(samples, frame_id: str = "", joint_names=None, with_effort: bool = False) -> dict:
    """The ``trajectory_msgs/msg/JointTrajectory`` of ``samples`` as plain Python data (lists, ints, floats).

    ``joint_names`` default to the samples' own, else ``joint_1`` … ``joint_n``; ``effort`` is filled only
    ``with_effort`` (and a robot's torques in the samples)."""
    names = list(joint_names) if joint_names is not None else joint_names_of(samples)
    n = samples.q.shape[1]
    if len(names) != n:
        raise InvalidInput(f"ROS export: {len(names)} joint names for a trajectory of {n} joints.")
    t = np.asarray(samples.t, dtype=float)
    if t.size and (t[0] < 0 or np.any(np.diff(t) <= 0)):
        raise InvalidInput("ROS export: the sample times must start at ≥ 0 s and increase.")
    if with_effort and samples.tau is None:
        raise InvalidInput("ROS export: effort asked for, but the trajectory has no torques (plan it with a "
                           "robot).")
    sec, nanosec = split_time(t)
    columns = {"positions": samples.q, "velocities": samples.qd, "accelerations": samples.qdd,
               "effort": samples.tau if with_effort else None}
    rows = {key: (np.asarray(value, dtype=float).tolist() if value is not None else [[] for _ in t])
            for key, value in columns.items()}
    points = [{"positions": rows["positions"][i], "velocities": rows["velocities"][i],
               "accelerations": rows["accelerations"][i], "effort": rows["effort"][i],
               "time_from_start": {"sec": int(sec[i]), "nanosec": int(nanosec[i])}} for i in range(t.size)]
    return {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": str(frame_id)},
            "joint_names": names, "points": points}


def follow_joint_trajectory_goal(samples, frame_id: str = "", with_effort: bool = False) -> dict:
    """The ``control_msgs/action/FollowJointTrajectory`` goal of ``samples``: its JointTrajectory and no
    tolerances of its own (the controller's configured ones apply)."""
    return {"trajectory": joint_trajectory_message(samples, frame_id, with_effort=with_effort),
            "multi_dof_trajectory": {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": str(frame_id)},
                                     "joint_names": [], "points": []},
            "path_tolerance": [], "component_path_tolerance": [], "goal_tolerance": [],
            "component_goal_tolerance": [], "goal_time_tolerance": {"sec": 0, "nanosec": 0}}


def _dump_ros(document: dict, file, title: str, kinds=None, robot=""):
    yaml, dumper, _ = _yaml()
    names = {"position": "positions", "velocity": "velocities", "acceleration": "accelerations", "torque": "effort"}
    text = ", ".join(f"{field} [{units(quantity, kinds).replace('²', '^2').replace('·', '*')}]"
                     for quantity, field in names.items())
    with open(file, "w") as handle:
        handle.write(f"# {title} written by pathpacer: {text}"
                     + (" (m, m/s, m/s^2, N for prismatic joints)" if kinds and "prismatic" in kinds else "") + "\n")
        handle.write(robot)
        yaml.dump(document, handle, Dumper=dumper, sort_keys=False, default_flow_style=None, width=1 << 16)


def write_joint_trajectory(samples, file, frame_id: str = "", with_effort: bool = False) -> Path:
    """Write the JointTrajectory document of ``samples`` as YAML (floats at full precision)."""
    _dump_ros(joint_trajectory_message(samples, frame_id, with_effort=with_effort), file,
              "trajectory_msgs/msg/JointTrajectory", getattr(samples, "joint_kinds", None), robot_comment(samples))
    return Path(file)


def write_goal(samples, file, frame_id: str = "", with_effort: bool = False) -> Path:
    """Write the FollowJointTrajectory goal of ``samples`` as YAML (``examples/send_trajectory.py`` sends it)."""
    _dump_ros(follow_joint_trajectory_goal(samples, frame_id, with_effort), file,
              "control_msgs/action/FollowJointTrajectory goal", getattr(samples, "joint_kinds", None),
              robot_comment(samples))
    return Path(file)


def read_joint_trajectory(file: Path) -> dict:
    """The fields of a JointTrajectory document (or of a FollowJointTrajectory goal, or of a MoveIt
    RobotTrajectory, holding one); ``s`` is unknown there (NaN), and there is no qddd."""
    yaml, _, loader = _yaml()
    try:
        with open(file, encoding="utf-8-sig") as handle:
            text = handle.read()
        message = yaml.load(text, Loader=loader)
    except yaml.YAMLError as err:
        raise InvalidInput(f"{file}: not valid YAML: {getattr(err, 'problem', None) or err}.") from None
    for holder in ("trajectory", "joint_trajectory"):          # a goal, a moveit_msgs/RobotTrajectory
        if isinstance(message, dict) and isinstance(message.get(holder), dict):
            message = message[holder]
    if not isinstance(message, dict) or not isinstance(message.get("points"), list) or not message["points"]:
        raise InvalidInput(f"{file}: not a JointTrajectory document (it needs a non-empty list of points).")
    points = message["points"]
    try:
        t = np.array([p["time_from_start"]["sec"] + p["time_from_start"]["nanosec"] / NANOSECONDS
                      for p in points], dtype=float)
        fields = {"t": t, "s": np.full(t.size, np.nan), "qddd": None}
        for key, name in (("positions", "q"), ("velocities", "qd"), ("accelerations", "qdd"), ("effort", "tau")):
            rows = [p.get(key) or [] for p in points]
            fields[name] = np.array(rows, dtype=float) if all(rows) else None
    except (KeyError, TypeError, ValueError) as err:
        raise InvalidInput(f"{file}: not a JointTrajectory document ({type(err).__name__}: {err}).") from None
    if fields["q"] is None or fields["q"].ndim != 2:
        raise InvalidInput(f"{file}: every point needs the positions of all joints.")
    names = message.get("joint_names")
    fields["joint_names"] = tuple(names) if names else None
    fields["robot"] = robot_of_comments(text.splitlines(), file)
    return _complete(fields, file)


FORMATS = {".csv": Format("csv", write_csv, read_csv), ".json": Format("json", write_json, read_json),
           ".npz": Format("npz", write_npz, read_npz),
           ".yaml": Format("ros", write_joint_trajectory, read_joint_trajectory),
           ".yml": Format("ros", write_joint_trajectory, read_joint_trajectory),
           GOAL_SUFFIX: Format("goal", write_goal, read_joint_trajectory)}
