"""Kinematics of one point of a robot frame (Pinocchio): along a path in s, and along a motion in t.

The point's position p(q) [m] is a function of the joints only, so along a joint path q(s) it traces a path
p(s) with s-derivatives p' = J q' and p'' = J q'' + J̇ q' (J̇ q' the drift at joint rate q'), and the frame
turns with ω/ṡ = J_ω q' [rad per unit s]. Followed with z = ṡ², its velocity is p' √z and its acceleration
p'' z + ½ p' z' — the joint formulas with q replaced by p. Both come from one Pinocchio pass
(``forwardKinematics(q, v, a)``, then the frame's velocity and classical acceleration in world axes): with
(q, q', q'') it gives the path derivatives, with (q, q̇, q̈) the motion's own velocity and acceleration.
The third derivatives (``derivatives=3``: p''' along the path, the jerk p⃛ along a motion) are the rate of
that classical acceleration A(q, v, a) along (v, a, a'): its central difference over ±h of the state, O(h²),
two passes more. Axes are those of the robot's base (Pinocchio's world frame) throughout.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio

from .errors import InvalidInput

_WORLD_ALIGNED = pinocchio.ReferenceFrame.LOCAL_WORLD_ALIGNED


#: the step of the central difference for third derivatives, as the largest change of a joint [rad or m] it
#: makes: its error (h² times a fifth derivative) and its rounding (1e-16 / h) both far below 1e-6 relative
JERK_STEP = 1e-4


@dataclass(frozen=True)
class FramePath:
    """A frame point along a joint path, at M values of ``s``: its s-derivatives ``dp``, ``ddp`` and ``dddp`` [m]
    (``dddp`` (M, 0) unless asked for: ``FrameKinematics(..., derivatives=3)``), and the frame's turn rate
    ``turn`` (ω/ṡ) [rad]; each (M, 3) in base axes. Its positions: ``FrameKinematics.positions`` (rows and checks
    need none, and they cost as much as the rest)."""

    s: np.ndarray
    dp: np.ndarray
    ddp: np.ndarray
    turn: np.ndarray
    dddp: np.ndarray

    def velocity(self, z) -> np.ndarray:
        """The point's velocity p' √z (M, 3) [m/s] for squared path speeds ``z`` (M,) [1/s²]."""
        return self.dp * np.sqrt(np.maximum(np.asarray(z, dtype=float), 0.0))[:, None]

    def angular_velocity(self, z) -> np.ndarray:
        """The frame's angular velocity (ω/ṡ) √z (M, 3) [rad/s]."""
        return self.turn * np.sqrt(np.maximum(np.asarray(z, dtype=float), 0.0))[:, None]

    def acceleration(self, z, dz) -> np.ndarray:
        """The point's acceleration p'' z + ½ p' z' (M, 3) [m/s²] for z (M,) and z' (M,)."""
        return self.ddp * np.asarray(z, dtype=float)[:, None] + 0.5 * self.dp * np.asarray(dz, dtype=float)[:, None]


@dataclass(frozen=True)
class FrameMotion:
    """A frame point along a motion, at M joint states: ``velocity`` [m/s], ``acceleration`` (classical, p̈)
    [m/s²] and ``jerk`` (p⃛) [m/s³] of the point (None unless asked for and q⃛ is known), and the frame's
    ``angular_velocity`` [rad/s]; each (M, 3) in base axes (positions: ``FrameKinematics.positions``)."""

    velocity: np.ndarray
    acceleration: np.ndarray
    angular_velocity: np.ndarray
    jerk: np.ndarray | None = None


class FrameKinematics:
    """The point ``point`` [m] (in the frame's own axes) of frame ``frame`` of ``robot``; ``derivatives`` 3 also
    gives the third ones (along a path, and the jerk along a motion), for two Pinocchio passes more per point.

    The robot's model is never changed: a point off the frame's origin is a frame added to a private copy.
    """

    def __init__(self, robot, frame: str, point=(0.0, 0.0, 0.0), derivatives: int = 2):
        model = robot.model
        if not isinstance(frame, str) or not model.existFrame(frame):
            raise InvalidInput(f"frame limits: the robot {robot.name!r} has no frame {frame!r}; its frames are: "
                               f"{', '.join(frame_names(model))}.")
        point = np.asarray(point, dtype=float)
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise InvalidInput(f"frame limits: point of frame {frame!r} must be three finite numbers (x, y, z) [m] "
                               f"in the frame's axes, got {point!r}.")
        self.frame, self.point, self.derivatives = frame, point, int(derivatives)
        if np.any(point):
            model = robot.with_frame(f"{frame}+point", frame, point).model
            frame = f"{frame}+point"
        self.model, self.frame_id = model, model.getFrameId(frame)
        self.data = model.createData()
        # the planned joints' coordinates in the model's: a continuous joint is a (cos, sin) pair, locked and
        # mimic joints have none of their own
        self._configuration, self._tangent = robot.configuration, robot.model_velocity

    def along_path(self, samples) -> FramePath:
        """The point's path derivatives at the M samples of a joint path (``PathSamples``: q, q', q'')."""
        rate, second = self._states(samples.q, samples.dq, samples.ddq)
        third = self._rate_of_acceleration(samples.q, samples.dq, samples.ddq, samples.dddq) \
            if self.derivatives >= 3 else np.empty((rate.shape[0], 0))
        return FramePath(np.asarray(samples.s, dtype=float), rate[:, :3], second[:, :3], rate[:, 3:], third)

    def of_motion(self, q, qd, qdd, qddd=None) -> FrameMotion:
        """The point's motion at M joint states q [rad], q̇ [rad/s], q̈ [rad/s²] (and q⃛ [rad/s³], for the jerk),
        each (M, n)."""
        velocity, acceleration = self._states(q, qd, qdd)
        jerk = self._rate_of_acceleration(q, qd, qdd, qddd) if self.derivatives >= 3 and qddd is not None else None
        return FrameMotion(velocity[:, :3], acceleration[:, :3], velocity[:, 3:], jerk)

    def positions(self, q) -> np.ndarray:
        """The point's positions (M, 3) [m] at joint positions ``q`` (M, n) [rad]."""
        q = self._configuration(np.asarray(q, dtype=float))
        out = np.empty((q.shape[0], 3))
        for i, row in enumerate(q):
            pinocchio.forwardKinematics(self.model, self.data, row)
            out[i] = pinocchio.updateFramePlacement(self.model, self.data, self.frame_id).translation
        return out

    def _states(self, q, v, a):
        """Spatial velocity (M, 6) and classical acceleration (M, 6) (linear, then angular) of the point for joint
        states (q, v, a), one Pinocchio pass each (the frame's placement is not updated: both read the joint's,
        and updating it took half the time)."""
        q = self._configuration(np.asarray(q, dtype=float))
        v, a = (self._tangent(np.asarray(x, dtype=float)) for x in (v, a))
        M = q.shape[0]
        velocity, acceleration = np.empty((M, 6)), np.empty((M, 6))
        model, data, frame_id = self.model, self.data, self.frame_id
        for i in range(M):
            pinocchio.forwardKinematics(model, data, q[i], v[i], a[i])
            velocity[i] = pinocchio.getFrameVelocity(model, data, frame_id, _WORLD_ALIGNED).vector
            acceleration[i] = pinocchio.getFrameClassicalAcceleration(model, data, frame_id, _WORLD_ALIGNED).vector
        return velocity, acceleration

    def _rate_of_acceleration(self, q, v, a, da) -> np.ndarray:
        """The rate (M, 3) of the point's classical acceleration A(q, v, a) along a curve with q' = v, v' = a,
        a' = da (in s along a path, in t along a motion): [A(q + h v, v + h a, a + h da) − A(q − h v, …)] / 2h,
        with h per state such that h |v|, h² |a| and h³ |da| stay within JERK_STEP."""
        q, v, a, da = (np.asarray(x, dtype=float) for x in (q, v, a, da))
        scale = np.max(np.stack([np.abs(v), np.abs(a) ** 0.5, np.abs(da) ** (1 / 3)]), axis=(0, 2))
        h = (JERK_STEP / np.where(scale > 0, scale, 1.0))[:, None]
        ahead = self._states(q + h * v, v + h * a, a + h * da)[1][:, :3]
        behind = self._states(q - h * v, v - h * a, a - h * da)[1][:, :3]
        return (ahead - behind) / (2.0 * h)


def frame_names(model) -> list[str]:
    """The names of a model's frames, without the universe."""
    return [f.name for f in model.frames][1:]


def default_frame(model) -> str:
    """The last link of the chain: the last body frame carried by the model's last joint."""
    last = model.njoints - 1
    bodies = [f.name for f in model.frames if f.parentJoint == last and f.type == pinocchio.FrameType.BODY]
    return bodies[-1] if bodies else model.frames[-1].name
