"""The time-parameterised result: query it at times, sample it at a controller's rate, export it."""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import InvalidInput
from .path import JointPath
from .robot import Robot

FIELDS = ("q", "qd", "qdd", "qddd", "tau")
MAX_SAMPLES = 10_000_000   # about 4 GB for 7 joints: more is a mistake of units or step, not a trajectory


@dataclass(frozen=True)
class SampledTrajectory:
    """Samples of a motion: ``t`` (M,) [s], ``s`` (M,) path parameter, and (M, n_joints) arrays ``q`` [rad],
    ``qd`` [rad/s], ``qdd`` [rad/s²], ``qddd`` [rad/s³], ``tau`` [N·m] (None without a robot)."""

    t: np.ndarray
    s: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    qddd: np.ndarray
    tau: np.ndarray | None = None
    joint_names: tuple[str, ...] | None = None

    @property
    def n_joints(self) -> int:
        return self.q.shape[1]

    @property
    def duration_s(self) -> float:
        return float(self.t[-1] - self.t[0])

    def columns(self) -> list[str]:
        n = self.n_joints
        present = [f for f in FIELDS if getattr(self, f) is not None]
        return ["t", "s"] + [f"{f}_{j + 1}" for f in present for j in range(n)]

    def table(self) -> np.ndarray:
        present = [getattr(self, f) for f in FIELDS if getattr(self, f) is not None]
        return np.column_stack([self.t, self.s, *present])

    def save(self, file, *, frame_id: str = "") -> Path:
        """Write by extension: .csv, .json, .npz, or .yaml/.yml (a ROS 2 trajectory_msgs/JointTrajectory
        document, whose header carries ``frame_id``; see pathpacer.export)."""
        from .export import ROS_FORMATS, TRAJECTORY_FORMATS, write_joint_trajectory

        file = Path(file)
        suffix = file.suffix.lower()
        if suffix in ROS_FORMATS:
            return write_joint_trajectory(self, file, frame_id=frame_id)
        writer = {".csv": self.to_csv, ".json": self.to_json, ".npz": self.to_npz}.get(suffix)
        if writer is None:
            raise InvalidInput(f"output file {str(file)!r}: unknown extension {file.suffix!r}; use "
                               f"{', '.join(TRAJECTORY_FORMATS)}.")
        writer(file)
        return file

    def to_ros_yaml(self, file, frame_id: str = "") -> None:
        """The ROS 2 JointTrajectory document (pathpacer.export.write_joint_trajectory)."""
        from .export import write_joint_trajectory
        write_joint_trajectory(self, file, frame_id=frame_id)

    def to_csv(self, file) -> None:
        """Header ``t,s,q_1..q_n,qd_1..,qdd_1..,qddd_1..,tau_1..`` (tau only with a robot), one row per sample."""
        with open(file, "w", newline="") as handle:
            handle.write(",".join(self.columns()) + "\n")
            np.savetxt(handle, self.table(), delimiter=",", fmt="%.17g")

    def to_json(self, file) -> None:
        document = {"joint_names": list(self.joint_names) if self.joint_names else None,
                    "units": {"t": "s", "q": "rad", "qd": "rad/s", "qdd": "rad/s^2", "qddd": "rad/s^3",
                              "tau": "N*m"},
                    "t": self.t.tolist(), "s": self.s.tolist()}
        for f in FIELDS:
            value = getattr(self, f)
            document[f] = None if value is None else value.tolist()
        Path(file).write_text(json.dumps(document))

    def to_npz(self, file) -> None:
        arrays = {f: getattr(self, f) for f in ("t", "s") + FIELDS if getattr(self, f) is not None}
        if self.joint_names:
            arrays["joint_names"] = np.array(self.joint_names)
        np.savez(file, **arrays)

    @classmethod
    def load(cls, file) -> "SampledTrajectory":
        """Read a trajectory written by ``save`` (.csv, .json, .npz, or a ROS JointTrajectory .yaml/.yml)."""
        file = Path(file)
        if not file.is_file():
            raise InvalidInput(f"trajectory file {str(file)!r} does not exist.")
        try:
            return cls._load(file)
        except (ValueError, KeyError, IndexError, TypeError, AttributeError, OSError) as err:
            raise InvalidInput(f"trajectory file {str(file)!r} cannot be read as a pathpacer trajectory: {err}") from err

    @classmethod
    def _load(cls, file: Path) -> "SampledTrajectory":
        suffix = file.suffix.lower()
        if suffix == ".npz":
            data = np.load(file)
            names = tuple(str(x) for x in data["joint_names"]) if "joint_names" in data else None
            return cls(**{k: data[k] for k in ("t", "s") + FIELDS if k in data}, joint_names=names)
        if suffix == ".json":
            data = json.loads(file.read_text())
            arrays = {k: None if data.get(k) is None else np.asarray(data[k], dtype=float) for k in ("t", "s") + FIELDS}
            missing = [k for k in ("t", "s", "q", "qd", "qdd") if arrays[k] is None]
            if missing:
                raise KeyError(f"no {', '.join(missing)} in the file")
            names = tuple(data["joint_names"]) if data.get("joint_names") else None
            return cls(**arrays, joint_names=names)
        if suffix == ".csv":
            return cls._from_csv(file)
        from .export import ROS_FORMATS, TRAJECTORY_FORMATS, read_joint_trajectory
        if suffix in ROS_FORMATS:
            return read_joint_trajectory(file)
        raise InvalidInput(f"trajectory file {str(file)!r}: unknown extension {file.suffix!r}; use "
                           f"{', '.join(TRAJECTORY_FORMATS)}.")

    @classmethod
    def _from_csv(cls, file: Path) -> "SampledTrajectory":
        with open(file, newline="") as handle:
            header = next(csv.reader(handle), None)
        if not header or header[:2] != ["t", "s"]:
            raise InvalidInput(f"{file}: not a pathpacer trajectory CSV (its header must start with 't,s').")
        try:
            table = np.loadtxt(file, delimiter=",", skiprows=1, ndmin=2)
        except ValueError as err:
            raise InvalidInput(f"{file}: cannot read the numbers: {err}") from err
        if table.shape[0] == 0:
            raise InvalidInput(f"{file}: the file has a header but no samples.")
        columns = {name: i for i, name in enumerate(header)}
        n = sum(1 for name in header if name.startswith("q_"))
        arrays = {"t": table[:, 0], "s": table[:, 1]}
        for f in FIELDS:
            names = [f"{f}_{j + 1}" for j in range(n)]
            if all(name in columns for name in names):
                arrays[f] = table[:, [columns[name] for name in names]]
            elif f not in ("qddd", "tau"):     # qddd is absent from files read from ROS documents
                raise InvalidInput(f"{file}: columns {names[0]}..{names[-1]} are missing.")
        return cls(**arrays)


class Trajectory:
    """A path followed with a speed profile: query at any time, sample at a rate.

    Piecewise-linear z: s̈ is constant within each interval, so the samples are exact; B-spline z: s(t) from
    the profile's time law, inverted to machine precision. ``path`` is the path as planned: on a stretched
    parameter σ (``pathpacer.rest_points``) the samples' ``s`` is the user's path parameter φ(σ).
    ``dwells``: (profile time [s] at which the motion is at rest, how long it stays there [s]) for each stop;
    the samples hold still for that long (q̇ = q̈ = q⃛ = 0) and the motion goes on after it.
    """

    def __init__(self, path: JointPath, profile, robot: Robot | None = None, dwells=()):
        self.path = path
        self.profile = profile
        self.robot = robot
        dwells = sorted((float(at), float(length)) for at, length in dwells if length > 0)
        self._dwell_at = np.array([at for at, _ in dwells])
        self._dwell_length = np.array([length for _, length in dwells])
        # the real time at which each dwell begins: its profile time plus the dwells before it
        self._dwell_start = self._dwell_at + np.concatenate([[0.0], np.cumsum(self._dwell_length)[:-1]])

    @property
    def duration_s(self) -> float:
        """The motion's duration [s], dwells included."""
        return self.profile.duration_s + float(self._dwell_length.sum())

    def _profile_time(self, t):
        """The profile's own time at real times ``t``, and where the motion dwells (M,) bool."""
        if not self._dwell_at.size:
            return t, np.zeros(t.shape, dtype=bool)
        k = np.searchsorted(self._dwell_start, t, side="right") - 1   # the last dwell begun by t
        before = np.concatenate([[0.0], np.cumsum(self._dwell_length)])
        started = k >= 0
        into = np.where(started, t - self._dwell_start[np.maximum(k, 0)], 0.0)
        holding = started & (into < self._dwell_length[np.maximum(k, 0)])
        shifted = t - before[np.maximum(k, 0) + started.astype(int)]
        return np.where(holding, self._dwell_at[np.maximum(k, 0)], np.where(started, shifted, t)), holding

    def at_time(self, t) -> SampledTrajectory:
        """The motion at times ``t`` (M,) [s], clipped to [0, duration]."""
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration_s)
        tau, holding = self._profile_time(t)
        x, xd, xdd, xddd = self.profile.at_time(tau)
        xd, xdd, xddd = (np.where(holding, 0.0, v) for v in (xd, xdd, xddd))
        p = self.path.evaluate(x)
        sd, sdd, sddd = xd[:, None], xdd[:, None], xddd[:, None]
        qd = p.dq * sd
        qdd = p.ddq * sd**2 + p.dq * sdd
        qddd = p.dddq * sd**3 + 3 * p.ddq * sd * sdd + p.dq * sddd
        tau_joint = self.robot.inverse_dynamics(p.q, qd, qdd, p.dq) if self.robot is not None else None
        names = tuple(self.path.joint_names) if self.path.joint_names else (
            self.robot.joint_names if self.robot is not None else None)
        s = self.path.path_parameter(x) if hasattr(self.path, "path_parameter") else x
        return SampledTrajectory(t, s, p.q, qd, qdd, qddd, tau_joint, names)

    def path_motion(self, x, speed, acceleration):
        """s, ṡ [1/s], s̈ [1/s²] in the user's path parameter from the planned parameter ``x`` (M,) and its
        first two time derivatives."""
        if hasattr(self.path, "path_motion"):
            return self.path.path_motion(x, speed, acceleration, np.zeros_like(speed))[:3]
        return np.asarray(x, dtype=float), speed, acceleration

    def sample(self, dt_s: float) -> SampledTrajectory:
        """Samples every ``dt_s`` [s] from 0; the last sample lands exactly on the end of the motion."""
        if not (np.isfinite(dt_s) and dt_s > 0):
            raise InvalidInput(f"sample: dt_s must be a positive number of seconds, got {dt_s!r} "
                               f"(e.g. 0.001 for 1 kHz).")
        duration = self.duration_s
        if duration / dt_s > MAX_SAMPLES:
            raise InvalidInput(f"sample: the motion lasts {duration:.6g} s, so a sample every {dt_s:g} s gives "
                               f"{duration / dt_s:.3g} samples, more than {MAX_SAMPLES:.0e} (memory); sample coarser "
                               f"(dt_s ≥ {duration / MAX_SAMPLES:.3g} s) or check the limits: are they in rad/s, "
                               f"rad/s², N·m?")
        count = int(np.floor(duration / dt_s + 1e-9))
        t = dt_s * np.arange(count + 1)
        if duration - t[-1] > 1e-9 * max(dt_s, 1.0):
            t = np.append(t, duration)
        else:
            t[-1] = duration
        return self.at_time(t)
