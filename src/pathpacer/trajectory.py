"""The time-parameterised result: query it at times, sample it at a controller's rate, export it."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import export
from .errors import InvalidInput
from .path import JointPath
from .robot import Robot

FIELDS = export.FIELDS
MAX_SAMPLES = 10_000_000   # about 4 GB for 7 joints: more is a mistake of units or step, not a trajectory


@dataclass(frozen=True)
class SampledTrajectory:
    """Samples of a motion: ``t`` (M,) [s], ``s`` (M,) path parameter, and (M, n_joints) arrays ``q`` [rad],
    ``qd`` [rad/s], ``qdd`` [rad/s²], ``qddd`` [rad/s³], ``tau`` [N·m] (None without a robot; a prismatic joint,
    ``joint_kinds``, in m, m/s, m/s², m/s³, N). At a single
    time (``Trajectory.at_time(0.5)``) ``t`` and ``s`` are numbers and the others (n_joints,) arrays.

    ``derived``: the fields a loaded file had no column for, computed from its positions (finite differences).
    ``robot``: the robot the motion was planned for (``Robot.setup()``: locked joints, payloads, gravity, …), which
    files record and ``pathpacer check`` loads back; None where unknown."""

    t: np.ndarray
    s: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    qddd: np.ndarray | None = None
    tau: np.ndarray | None = None
    joint_names: tuple[str, ...] | None = None
    derived: tuple[str, ...] = ()
    joint_kinds: tuple[str, ...] | None = None   # revolute, continuous, prismatic (m, m/s, …, N); None: revolute
    robot: dict | None = None

    @property
    def n_joints(self) -> int:
        return self.q.shape[-1]

    @property
    def duration_s(self) -> float:
        return float(self.t[-1] - self.t[0])

    def save(self, file, *, frame_id: str = "", with_effort: bool = False) -> Path:
        """Write by extension: .csv, .json, .npz, .yaml/.yml (a ROS 2 trajectory_msgs/JointTrajectory
        document, whose header carries ``frame_id``; ``effort`` only ``with_effort``) or .goal.yaml (a
        control_msgs/action/FollowJointTrajectory goal); see pathpacer.export."""
        return export.write_trajectory(self, file, frame_id=frame_id, with_effort=with_effort)

    @classmethod
    def load(cls, file) -> "SampledTrajectory":
        """Read a trajectory file (any format of ``save``, and the CSV shapes of other tools' exports, see
        pathpacer.export); every problem with the file is an InvalidInput naming it."""
        import zipfile
        file = Path(file)
        if not file.is_file():
            problem = "is not a file" if file.exists() else "does not exist"
            raise InvalidInput(f"trajectory file {str(file)!r} {problem}.")
        try:
            samples = cls(**export.read_trajectory(file))
        except InvalidInput:
            raise
        except (ValueError, KeyError, IndexError, TypeError, AttributeError, OSError, EOFError,
                UnicodeDecodeError, zipfile.BadZipFile) as err:
            raise InvalidInput(f"{file}: not a readable trajectory ({type(err).__name__}: {err}).") from None
        t = np.asarray(samples.t)
        if t.ndim != 1 or t.size < 2 or any(np.shape(getattr(samples, name)) != (t.size, samples.n_joints)
                                            for name in ("q", "qd", "qdd")):
            raise InvalidInput(f"{file}: not a trajectory: it needs at least 2 samples with one row of q, qd, qdd "
                               f"per time t (t has shape {t.shape}, q {np.shape(samples.q)}).")
        return samples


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
        started, last = k >= 0, np.maximum(k, 0)
        holding = started & (t - self._dwell_start[last] < self._dwell_length[last])
        passed = np.concatenate([[0.0], np.cumsum(self._dwell_length)])[last + 1]  # dwells up to and with it
        return np.where(holding, self._dwell_at[last], np.where(started, t - passed, t)), holding

    def real_time(self, profile_time) -> np.ndarray:
        """The motion's time [s] at the profile's own times ``profile_time`` (M,): each dwell that began before
        added (at a stop itself, the time the motion arrives there)."""
        profile_time = np.asarray(profile_time, dtype=float)
        if not self._dwell_at.size:
            return profile_time
        before = np.searchsorted(self._dwell_at, profile_time, side="left")  # dwells strictly before
        return profile_time + np.concatenate([[0.0], np.cumsum(self._dwell_length)])[before]

    @property
    def base_path(self) -> JointPath:
        """The path in the user's own parameter s (``path`` itself, unless that is a stretched one)."""
        return getattr(self.path, "base", self.path)

    def z_at(self, s) -> np.ndarray:
        """The squared path speed z = ṡ² [1/s²] at path parameters ``s`` (M,) of the user's path."""
        return self.z_derivatives(s)[0]

    def z_derivatives(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """z, dz/ds, d²z/ds² at path parameters ``s`` (M,) of the user's path (a B-spline profile). On a stretched
        parameter, z = φ′² w, z′ = 2 φ″ w + φ′ w′ and z″ = (2 φ‴ w + 3 φ″ w′ + φ′ w″) / φ′, which grows without
        bound towards a rest point (there z ∝ s^{4/3}, or s^{3/2} with free end accelerations)."""
        s = np.asarray(s, dtype=float)
        profile = self.profile
        if not hasattr(self.path, "stretch"):
            return profile.z_at(s), profile.dz_at(s), profile.d2z_at(s)
        x = self.path.stretch.parameter(s)
        _, d1, d2, d3 = self.path.stretch.evaluate(x)
        w, dw, d2w = profile.z_at(x), profile.dz_at(x), profile.d2z_at(x)
        with np.errstate(divide="ignore", invalid="ignore"):
            curvature = (2 * d3 * w + 3 * d2 * dw + d1 * d2w) / d1
        return d1**2 * w, 2 * d2 * w + d1 * dw, curvature

    def path_parameter(self, x) -> np.ndarray:
        """The user's path parameter s of planned parameters ``x`` (M,)."""
        return self.path.path_parameter(x) if hasattr(self.path, "path_parameter") else np.asarray(x, dtype=float)

    def path_motion(self, x, speed, acceleration):
        """s, ṡ [1/s], s̈ [1/s²] in the user's path parameter from the planned parameter ``x`` (M,) and its
        first two time derivatives."""
        if hasattr(self.path, "path_motion"):
            return self.path.path_motion(x, speed, acceleration, np.zeros_like(speed))[:3]
        return np.asarray(x, dtype=float), speed, acceleration

    def at_time(self, t, clip: bool = False) -> SampledTrajectory:
        """The motion at times ``t`` [s]: an array (M,) gives (M, n_joints) arrays, a number gives (n_joints,)
        arrays. A time outside [0, duration] raises InvalidInput, unless ``clip`` (then it is moved to the
        nearer end: the robot stands there)."""
        scalar = np.ndim(t) == 0
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if t.ndim != 1 or not np.all(np.isfinite(t)):
            raise InvalidInput(f"at_time: t must be a number or a 1-D array of finite times [s], got shape "
                               f"{t.shape}.")
        duration = self.duration_s
        outside = (t < 0) | (t > duration)
        if outside.any() and not clip:
            first = float(t[np.flatnonzero(outside)[0]])
            raise InvalidInput(f"at_time: t = {first:g} s is outside the motion [0, {duration:g}] s; pass "
                               f"clip=True to get the end states there.")
        t = np.clip(t, 0.0, duration)
        profile_time, holding = self._profile_time(t)
        x, xd, xdd, xddd = self.profile.at_time(profile_time)
        p = self.path.evaluate(x)
        sd, sdd, sddd = (np.where(holding, 0.0, v)[:, None] for v in (xd, xdd, xddd))
        s = self.path_parameter(x)
        qd = p.dq * sd
        qdd = p.ddq * sd**2 + p.dq * sdd
        qddd = p.dddq * sd**3 + 3 * p.ddq * sd * sdd + p.dq * sddd
        tau = self.robot.inverse_dynamics(p.q, qd, qdd, p.dq) if self.robot is not None else None
        names = tuple(self.path.joint_names) if self.path.joint_names else (
            self.robot.joint_names if self.robot is not None else None)
        kinds = self.robot.joint_kinds if self.robot is not None else None
        if scalar:
            return SampledTrajectory(float(t[0]), float(s[0]), p.q[0], qd[0], qdd[0], qddd[0],
                                     None if tau is None else tau[0], names, joint_kinds=kinds)
        return SampledTrajectory(t, s, p.q, qd, qdd, qddd, tau, names, joint_kinds=kinds,
                                 robot=self.robot.setup() if self.robot is not None else None)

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
        if (count == 0 and duration > 0) or duration - t[-1] > 1e-9 * max(dt_s, 1.0):   # count 0: dt > duration
            t = np.append(t, duration)
        else:
            t[-1] = duration
        return self.at_time(t)
