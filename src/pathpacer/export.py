"""Trajectory files for controllers: the ROS 2 ``trajectory_msgs/msg/JointTrajectory`` document (YAML).

The document holds exactly the message's fields, so a ROS user can publish it as it is, e.g.
``ros2 topic pub --once /joint_trajectory_controller/joint_trajectory trajectory_msgs/msg/JointTrajectory
"$(cat trajectory.yaml)"``:

    header: {stamp: {sec: 0, nanosec: 0}, frame_id: ''}
    joint_names: [joint_1, ...]
    points:
    - positions: [...]          # [rad]
      velocities: [...]         # [rad/s]
      accelerations: [...]      # [rad/s²]
      effort: [...]             # [N·m], empty without a robot model
      time_from_start: {sec: 0, nanosec: 1000000}

``time_from_start`` is t rounded to the nearest nanosecond; the last point is the end of the motion. A zero
header stamp means "start on receipt" to ros2_control's joint trajectory controller. CSV, JSON and NPZ
files are written by ``SampledTrajectory.save`` itself (trajectory.py).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .errors import InvalidInput

ROS_FORMATS = (".yaml", ".yml")
TRAJECTORY_FORMATS = (".csv", ".json", ".npz") + ROS_FORMATS
NANOSECONDS = 1_000_000_000


def _yaml():
    import yaml
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml, dumper, loader


def split_time(t) -> tuple[np.ndarray, np.ndarray]:
    """Times ``t`` (M,) [s] ≥ 0 as whole seconds and nanoseconds (builtin_interfaces/Duration), rounded to 1 ns."""
    total = np.round(np.asarray(t, dtype=float) * NANOSECONDS).astype(np.int64)
    return total // NANOSECONDS, total % NANOSECONDS


def joint_trajectory_message(samples, frame_id: str = "", joint_names=None) -> dict:
    """The ``trajectory_msgs/msg/JointTrajectory`` of ``samples`` as plain Python data (lists, ints, floats).

    ``joint_names`` default to the samples' own, else ``joint_1`` … ``joint_n``."""
    n = samples.n_joints
    names = list(joint_names or samples.joint_names or [f"joint_{j + 1}" for j in range(n)])
    if len(names) != n:
        raise InvalidInput(f"ROS export: {len(names)} joint names for a trajectory of {n} joints.")
    t = np.asarray(samples.t, dtype=float)
    if t.size and (t[0] < 0 or np.any(np.diff(t) <= 0)):
        raise InvalidInput("ROS export: the sample times must start at ≥ 0 s and increase.")
    sec, nanosec = split_time(t)
    columns = {"positions": samples.q, "velocities": samples.qd, "accelerations": samples.qdd,
               "effort": samples.tau}
    rows = {key: (np.asarray(value, dtype=float).tolist() if value is not None else [[] for _ in t])
            for key, value in columns.items()}
    points = [{"positions": rows["positions"][i], "velocities": rows["velocities"][i],
               "accelerations": rows["accelerations"][i], "effort": rows["effort"][i],
               "time_from_start": {"sec": int(sec[i]), "nanosec": int(nanosec[i])}} for i in range(t.size)]
    return {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": str(frame_id)},
            "joint_names": names, "points": points}


def write_joint_trajectory(samples, file, frame_id: str = "") -> Path:
    """Write the JointTrajectory document of ``samples`` as YAML (floats at full precision)."""
    yaml, dumper, _ = _yaml()
    file = Path(file)
    message = joint_trajectory_message(samples, frame_id)
    with open(file, "w") as handle:
        handle.write("# trajectory_msgs/msg/JointTrajectory written by pathpacer: positions [rad], velocities "
                     "[rad/s], accelerations [rad/s^2], effort [N*m]\n")
        yaml.dump(message, handle, Dumper=dumper, sort_keys=False, default_flow_style=None, width=1 << 16)
    return file


def read_joint_trajectory(file):
    """A SampledTrajectory from a JointTrajectory YAML document (``s`` is unknown there: NaN; no qddd)."""
    from .trajectory import SampledTrajectory

    yaml, _, loader = _yaml()
    file = Path(file)
    try:
        with open(file) as handle:
            message = yaml.load(handle, Loader=loader)
    except yaml.YAMLError as err:
        raise InvalidInput(f"{file}: not valid YAML: {getattr(err, 'problem', None) or err}.") from None
    if not isinstance(message, dict) or not isinstance(message.get("points"), list) or not message["points"]:
        raise InvalidInput(f"{file}: not a JointTrajectory document (it needs a non-empty list of points).")
    points = message["points"]
    try:
        t = np.array([p["time_from_start"]["sec"] + p["time_from_start"]["nanosec"] / NANOSECONDS
                      for p in points], dtype=float)
        arrays = {}
        for key, name in (("positions", "q"), ("velocities", "qd"), ("accelerations", "qdd"), ("effort", "tau")):
            rows = [p.get(key) or [] for p in points]
            arrays[name] = np.array(rows, dtype=float) if all(rows) else None
    except (KeyError, TypeError, ValueError) as err:
        raise InvalidInput(f"{file}: not a JointTrajectory document ({type(err).__name__}: {err}).") from None
    for name in ("q", "qd", "qdd"):
        if arrays[name] is None or arrays[name].ndim != 2:
            raise InvalidInput(f"{file}: every point needs positions, velocities and accelerations of all joints.")
    names = message.get("joint_names")
    return SampledTrajectory(t=t, s=np.full(t.size, np.nan), q=arrays["q"], qd=arrays["qd"], qdd=arrays["qdd"],
                             qddd=None, tau=arrays["tau"], joint_names=tuple(names) if names else None)
