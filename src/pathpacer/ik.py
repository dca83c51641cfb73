"""Inverse kinematics along a TCP path: a joint path q(s) whose q', q'', q''' follow the tool's geometry.

Method. The tool path is sampled at nodes a few millimetres apart. From a seed configuration, each
node is solved by damped-least-squares (Levenberg–Marquardt) Newton steps on the pose of the frame
(default ``ee_link``), starting from a third-order Taylor prediction from the previous node, so the
solution stays continuous and on the seed's branch. At every node the s-derivatives come from the
differential kinematics with the frame Jacobian J (LOCAL_WORLD_ALIGNED: linear rate of the frame
origin and angular rate, both in world axes):

    J q'   = V'                          V' = (p', ω)          [m, rad per unit s]
    J q''  = V'' − A(q, q', 0)           A(q, v, a) = J a + J̇ v: the frame's classical acceleration
    J q''' = V''' − d/dε A(q + ε q', q' + ε q'', q'')|ε=0     (a five-point central difference)

and the joint path is the piecewise degree-7 polynomial that matches q, q', q'', q''' at every node
(Hermite interpolation: q''' is continuous, the path is C³). Its accuracy is then measured where it
is weakest, between the nodes: the largest position and orientation error of the frame against the
tool path (``IKResult.max_position_error_m``, ``max_orientation_error_rad``).

``solve_path`` does all this; ``solve_pose`` solves one pose (e.g. to find a seed); ``frame_pose`` is the
forward kinematics of many configurations. Failures name where they happen (s and the TCP point): a
point out of reach (``OutOfReach``), a pose near a singularity (``SingularPose``: the Jacobian's
smallest singular value falls below ``IKOptions.min_singular_value``, or the solution jumps), a joint
beyond its range (``OutsideJointRange``). All derive from ``InvalidInput``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio
from scipy.interpolate import PPoly

from .errors import InvalidInput
from .path import JointPath
from .robot import Robot
from .taskspace import ToolPath

_WORLD_ALIGNED = pinocchio.ReferenceFrame.LOCAL_WORLD_ALIGNED


# ------------------------------------------------------------------------------------------ errors

class KinematicsError(InvalidInput):
    """The tool path cannot be followed by the arm; ``s`` and ``tcp_position_m`` (3,) [m] say where."""

    def __init__(self, message: str, *, s: float, tcp_position_m, joint: int | None = None):
        super().__init__(message)
        self.s = float(s)
        self.tcp_position_m = np.asarray(tcp_position_m, dtype=float)
        self.joint = joint


class OutOfReach(KinematicsError):
    """A point of the tool path lies outside the arm's reachable workspace (for the tool's orientation)."""


class SingularPose(KinematicsError):
    """The path reaches or crosses a kinematic singularity. ``singular_value``: the Jacobian's smallest."""

    def __init__(self, message: str, *, s: float, tcp_position_m, singular_value: float):
        super().__init__(message, s=s, tcp_position_m=tcp_position_m)
        self.singular_value = float(singular_value)


class OutsideJointRange(KinematicsError):
    """The solution leaves a joint's range (``joint``, 1-based)."""


# ------------------------------------------------------------------------------------------ inputs

@dataclass(frozen=True)
class IKOptions:
    """Settings of ``solve_path``.

    frame: the robot frame that follows the tool path. node_spacing_m [m]: largest arc length between
    IK nodes (at least ``min_nodes`` intervals). tolerance: residual each node is solved to [m and rad].
    damping: the Levenberg–Marquardt damping λ (step J^T (J J^T + λ² I)^-1 e). max_iterations: Newton
    steps per node (``seed_iterations`` for the first, from the seed). min_singular_value: smallest
    allowed singular value of the 6×6 frame Jacobian [m/rad for its linear rows]. max_correction_rad:
    largest allowed distance between a node's solution and its prediction (a larger one means the
    solution jumped, i.e. left its branch). check_points: points checked inside each node interval.
    """

    frame: str = "ee_link"
    node_spacing_m: float = 0.002
    min_nodes: int = 200
    tolerance: float = 1e-12
    damping: float = 1e-8
    max_iterations: int = 30
    seed_iterations: int = 500
    min_singular_value: float = 0.01
    max_correction_rad: float = 0.01
    check_points: int = 3

    def __post_init__(self):
        for name in ("node_spacing_m", "tolerance", "min_singular_value", "max_correction_rad"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise InvalidInput(f"IKOptions: {name} must be > 0 and finite, got {value!r}.")
        for name in ("min_nodes", "max_iterations", "seed_iterations", "check_points"):
            if int(getattr(self, name)) < 1:
                raise InvalidInput(f"IKOptions: {name} must be ≥ 1, got {getattr(self, name)!r}.")
        if not (np.isfinite(self.damping) and self.damping >= 0):
            raise InvalidInput(f"IKOptions: damping must be ≥ 0, got {self.damping!r}.")


# ------------------------------------------------------------------------------------------ result

@dataclass(frozen=True, eq=False)
class IKResult:
    """The joint path and how well it follows the tool path.

    ``joint_path``: the C³ joint path on s ∈ [0, 1] (same s as the tool path). ``s_nodes`` (K+1,) and
    ``q_nodes``, ``dq_nodes``, ``ddq_nodes``, ``dddq_nodes`` (K+1, n) the IK nodes and their exact
    derivatives. ``max_position_error_m`` [m] and ``max_orientation_error_rad`` [rad]: largest frame
    error of ``joint_path`` over the nodes and ``check_points`` points inside every node interval, at
    ``worst_position_s`` / ``worst_orientation_s``. ``min_singular_value`` of the frame Jacobian over the
    nodes, at ``min_singular_value_s``. ``iterations``: Newton steps in all.
    """

    joint_path: JointPath
    tool_path: ToolPath
    frame: str
    s_nodes: np.ndarray
    q_nodes: np.ndarray
    dq_nodes: np.ndarray
    ddq_nodes: np.ndarray
    dddq_nodes: np.ndarray
    max_position_error_m: float
    worst_position_s: float
    max_orientation_error_rad: float
    worst_orientation_s: float
    min_singular_value: float
    min_singular_value_s: float
    iterations: int

    def summary(self) -> str:
        return (f"IK along {self.tool_path.length_m:.4f} m of tool path ({self.s_nodes.size} nodes, frame "
                f"{self.frame!r}): largest position error {self.max_position_error_m:.2e} m at s = "
                f"{self.worst_position_s:.4f}, orientation {self.max_orientation_error_rad:.2e} rad at s = "
                f"{self.worst_orientation_s:.4f}; smallest Jacobian singular value {self.min_singular_value:.4f} "
                f"at s = {self.min_singular_value_s:.4f}")


# ------------------------------------------------------------------------------------------ solver

def solve_path(robot: Robot, tool_path: ToolPath, seed_q, options: IKOptions = IKOptions()) -> IKResult:
    """The joint path that moves ``options.frame`` along ``tool_path`` (position and orientation), on the
    branch of ``seed_q`` (n,) [rad] (solved first at s = 0, starting from the seed)."""
    if not isinstance(tool_path, ToolPath):
        raise InvalidInput(f"solve_path: tool_path must be a ToolPath, got {type(tool_path).__name__}.")
    kin = _Kinematics(robot, options.frame)
    seed = np.asarray(seed_q, dtype=float)
    if seed.shape != (kin.n,) or not np.all(np.isfinite(seed)):
        raise InvalidInput(f"solve_path: seed_q must be {kin.n} finite joint angles [rad], got {seed_q!r}.")
    n_intervals = max(int(options.min_nodes), int(np.ceil(tool_path.length_m / options.node_spacing_m)))
    s_nodes = np.linspace(0.0, 1.0, n_intervals + 1)
    target = tool_path.evaluate(s_nodes)
    derivatives = np.zeros((4, s_nodes.size, kin.n))
    iterations, sigma_min = 0, np.empty(s_nodes.size)
    q_guess = seed
    for k, s in enumerate(s_nodes):
        budget = options.seed_iterations if k == 0 else options.max_iterations
        q, residual, steps = kin.solve_pose(target.position_m[k], target.rotation[k], q_guess, options, budget)
        iterations += steps
        point = target.position_m[k]
        if residual > options.tolerance:
            if k == 0:
                raise OutOfReach(f"IK: the start of the tool path (s = 0, TCP at {_fmt(point)} m) is not reached from "
                                 f"the seed (residual {residual:.3g} after {steps} steps); it is out of reach, or "
                                 f"give a seed closer to it.", s=0.0, tcp_position_m=point)
            raise _stalled(kin, target, s_nodes, k, q_guess, options, residual)
        if k and np.abs(q - q_guess).max() > options.max_correction_rad:
            j = int(np.argmax(np.abs(q - q_guess)))
            raise SingularPose(f"IK: the solution jumps at s = {s:.4f} (TCP at {_fmt(point)} m): joint {j + 1} moves "
                               f"{q[j] - q_guess[j]:+.3g} rad away from its continuation; the path passes through or "
                               f"near a singularity there.", s=s, tcp_position_m=point,
                               singular_value=kin.singular_values(q)[-1])
        jac = kin.jacobian(q)
        sigma_min[k] = np.linalg.svd(jac, compute_uv=False)[-1]
        if sigma_min[k] < options.min_singular_value:
            raise _singular_or_unreachable(kin, target, s_nodes, k, q, sigma_min[k], options)
        derivatives[:, k] = kin.path_derivatives(q, jac, target, k)
        if k + 1 < s_nodes.size:
            h = s_nodes[k + 1] - s
            q_guess = q + h * derivatives[1, k] + h**2 / 2 * derivatives[2, k] + h**3 / 6 * derivatives[3, k]
    spline = _hermite_septic(s_nodes, derivatives)
    joint_path = JointPath(spline, joint_names=list(robot.joint_names))
    _check_ranges(robot, joint_path, tool_path, s_nodes, options.check_points)
    pos, pos_s, ori, ori_s = _tracking_error(kin, joint_path, tool_path, s_nodes, options.check_points)
    worst = int(np.argmin(sigma_min))
    return IKResult(joint_path, tool_path, options.frame, s_nodes, *derivatives, pos, pos_s, ori, ori_s,
                    float(sigma_min[worst]), float(s_nodes[worst]), iterations)


def solve_pose(robot: Robot, position_m, rotation, seed_q, options: IKOptions = IKOptions()) -> np.ndarray:
    """One configuration (n,) [rad] that puts ``options.frame`` at ``position_m`` (3,) [m] with ``rotation``
    (3, 3), found by damped Newton steps from ``seed_q`` (so on the seed's branch when close to it).
    Raises OutOfReach (s = nan) when the residual stays above ``options.tolerance``."""
    kin = _Kinematics(robot, options.frame)
    position, rotation = np.asarray(position_m, dtype=float), np.asarray(rotation, dtype=float)
    q, residual, steps = kin.solve_pose(position, rotation, np.asarray(seed_q, dtype=float), options,
                                        options.seed_iterations)
    if residual > options.tolerance:
        raise OutOfReach(f"IK: no pose reaches {_fmt(position)} m with the given rotation from this seed "
                         f"(residual {residual:.3g} after {steps} steps).", s=float("nan"), tcp_position_m=position)
    return q


def frame_pose(robot: Robot, q, frame: str = "ee_link") -> tuple[np.ndarray, np.ndarray]:
    """Positions (M, 3) [m] and rotations (M, 3, 3) of ``frame`` at configurations ``q`` (M, n) [rad]."""
    kin = _Kinematics(robot, frame)
    q = np.atleast_2d(np.asarray(q, dtype=float))
    poses = [kin.pose(row) for row in q]
    return np.array([p for p, _ in poses]), np.array([r for _, r in poses])


class _Kinematics:
    """Pinocchio model (never modified) with its own data, for one frame."""

    def __init__(self, robot: Robot, frame: str):
        if not isinstance(robot, Robot):
            raise InvalidInput(f"IK: robot must be a pathpacer Robot, got {type(robot).__name__}.")
        self.model = robot.model
        if not self.model.existFrame(frame):
            names = ", ".join(f.name for f in self.model.frames)
            raise InvalidInput(f"IK: the robot {robot.name!r} has no frame {frame!r}; its frames are: {names}.")
        self.frame_id = self.model.getFrameId(frame)
        self.data = self.model.createData()
        self.n = robot.n_joints
        self.robot = robot  # its planned joints' coordinates map to the model's (continuous joints, order)

    def pose(self, q):
        pinocchio.framesForwardKinematics(self.model, self.data, self.robot.configuration(q))
        placement = self.data.oMf[self.frame_id]
        return placement.translation.copy(), placement.rotation.copy()

    def jacobian(self, q):
        return pinocchio.computeFrameJacobian(self.model, self.data, self.robot.configuration(q), self.frame_id,
                                              _WORLD_ALIGNED)[:, self.robot.velocity_index]

    def singular_values(self, q):
        return np.linalg.svd(self.jacobian(q), compute_uv=False)

    def error(self, q, position, rotation):
        """(position error, orientation error) in world axes, (6,) [m, rad]."""
        p, r = self.pose(q)
        return np.concatenate([position - p, pinocchio.log3(rotation @ r.T)])

    def solve_pose(self, position, rotation, q, options: IKOptions, budget: int):
        """Levenberg–Marquardt Newton steps from ``q``; returns (q, residual, steps)."""
        q = q.copy()
        for step in range(budget + 1):
            err = self.error(q, position, rotation)
            residual = float(np.abs(err).max())
            if residual <= options.tolerance or step == budget:
                return q, residual, step
            jac = self.jacobian(q)
            # a little more damping when far from the solution keeps the first steps from the seed sane
            lam2 = options.damping**2 + min(residual, 1.0) * 1e-4
            delta = jac.T @ np.linalg.solve(jac @ jac.T + lam2 * np.eye(6), err)
            largest = np.abs(delta).max()
            q = q + (delta if largest <= 0.3 else delta * (0.3 / largest))
        return q, residual, budget

    def classical_acceleration(self, q, v, a):
        """The frame's classical acceleration (p̈, ω̇) in world axes for joint state (q, v, a)."""
        robot = self.robot
        pinocchio.forwardKinematics(self.model, self.data, robot.configuration(q), robot.model_velocity(v),
                                    robot.model_velocity(a))
        return pinocchio.getFrameClassicalAcceleration(self.model, self.data, self.frame_id, _WORLD_ALIGNED).vector

    def path_derivatives(self, q, jac, target, k):
        """q, q', q'', q''' at node ``k`` from the differential kinematics (see the module docstring)."""
        rate1 = np.concatenate([target.dp[k], target.omega[k]])
        rate2 = np.concatenate([target.ddp[k], target.domega[k]])
        rate3 = np.concatenate([target.dddp[k], target.ddomega[k]])
        dq = np.linalg.solve(jac, rate1)
        ddq = np.linalg.solve(jac, rate2 - self.classical_acceleration(q, dq, np.zeros(self.n)))
        eps = 1e-3 / max(1.0, np.abs(dq).max(), np.abs(ddq).max())
        f = [self.classical_acceleration(q + m * eps * dq, dq + m * eps * ddq, ddq) for m in (-2, -1, 1, 2)]
        drift = (f[0] - 8 * f[1] + 8 * f[2] - f[3]) / (12 * eps)
        dddq = np.linalg.solve(jac, rate3 - drift)
        return q, dq, ddq, dddq


def _stalled(kin, target, s_nodes, k, q_guess, options, residual):
    s, point = s_nodes[k], target.position_m[k]
    q, residual_far, _ = kin.solve_pose(point, target.rotation[k], q_guess, options, options.seed_iterations)
    if residual_far > options.tolerance:
        return OutOfReach(f"IK: the tool path leaves the reachable workspace at s = {s:.4f} (TCP at {_fmt(point)} m): "
                          f"the closest pose misses it by {residual_far:.3g} m/rad.", s=s, tcp_position_m=point)
    sigma = kin.singular_values(q)[-1]
    return SingularPose(f"IK: no continuous solution at s = {s:.4f} (TCP at {_fmt(point)} m; residual {residual:.3g}); "
                        f"the path passes near a singularity there (smallest singular value {sigma:.3g}).",
                        s=s, tcp_position_m=point, singular_value=sigma)


def _singular_or_unreachable(kin, target, s_nodes, k, q, sigma, options, look_ahead_s=0.05):
    """Near a singularity: if the path goes on to leave the workspace within ``look_ahead_s``, say so."""
    ahead = np.flatnonzero((s_nodes > s_nodes[k]) & (s_nodes <= s_nodes[k] + look_ahead_s))
    for i in ahead[::2]:
        _, residual, _ = kin.solve_pose(target.position_m[i], target.rotation[i], q, options, options.seed_iterations)
        if residual > 1e-6:
            point = target.position_m[i]
            return OutOfReach(f"IK: the tool path leaves the reachable workspace at s ≈ {s_nodes[i]:.4f} (TCP at "
                              f"{_fmt(point)} m; the closest pose misses it by {residual:.3g} m/rad); the arm is "
                              f"stretched to a singular pose from s = {s_nodes[k]:.4f} on.",
                              s=s_nodes[i], tcp_position_m=point)
    point = target.position_m[k]
    return SingularPose(f"IK: the path reaches a singular pose at s = {s_nodes[k]:.4f} (TCP at {_fmt(point)} m): the "
                        f"Jacobian's smallest singular value is {sigma:.3g} < {options.min_singular_value:g}; move the "
                        f"path away from it.", s=s_nodes[k], tcp_position_m=point, singular_value=sigma)


# d_k = c_k h^k (k = 4..7) of one interval: the right node's value and three derivatives give this system
_HERMITE_END = np.linalg.inv(np.array([[1.0, 1, 1, 1], [4, 5, 6, 7], [12, 20, 30, 42], [24, 60, 120, 210]]))


def _hermite_septic(s_nodes, derivatives) -> PPoly:
    """The piecewise degree-7 polynomial that matches q, q', q'', q''' (``derivatives``, (4, K+1, n)) at every node.

    Built in each interval's own coordinate u = s - s_k (length h): c0..c3 are the left node's Taylor
    coefficients, c4..c7 follow from the right node's four conditions. (Going through scipy's Bernstein
    form and its conversion to powers loses about 30 times more in q''' at the interval ends.)
    """
    q, dq, ddq, dddq = derivatives
    h = np.diff(s_nodes)[:, None]
    c0, c1, c2, c3 = q[:-1], dq[:-1], ddq[:-1] / 2, dddq[:-1] / 6
    r0 = q[1:] - (c0 + h * (c1 + h * (c2 + h * c3)))
    r1 = (dq[1:] - (c1 + h * (2 * c2 + 3 * h * c3))) * h
    r2 = (ddq[1:] - (2 * c2 + 6 * h * c3)) * h**2
    r3 = (dddq[1:] - 6 * c3) * h**3
    d = np.einsum("ij,jkn->ikn", _HERMITE_END, np.stack([r0, r1, r2, r3]))
    high = d / h[None] ** np.arange(4, 8)[:, None, None]          # c4..c7
    return PPoly(np.concatenate([high[::-1], np.stack([c3, c2, c1, c0])]), s_nodes)


def _dense_s(s_nodes, per_interval):
    u = np.linspace(0.0, 1.0, per_interval + 2)[:-1]
    return np.concatenate([(s_nodes[:-1, None] + np.diff(s_nodes)[:, None] * u).ravel(), s_nodes[-1:]])


def _check_ranges(robot, joint_path, tool_path, s_nodes, per_interval):
    s = _dense_s(s_nodes, per_interval)
    q = joint_path(s)
    below, above = q < robot.position_lower, q > robot.position_upper
    if below.any() or above.any():
        i, j = np.argwhere(below | above)[0]
        point = tool_path(s[i : i + 1])[0]
        side, bound = ("below", robot.position_lower[j]) if below[i, j] else ("above", robot.position_upper[j])
        raise OutsideJointRange(f"IK: joint {j + 1} ({robot.joint_names[j]}) goes {side} its range at s = {s[i]:.4f} "
                                f"(TCP at {_fmt(point)} m): {q[i, j]:.4f} rad against {bound:.4f} rad; choose another "
                                f"seed (branch) or move the path.", s=s[i], tcp_position_m=point, joint=int(j + 1))


def _tracking_error(kin, joint_path, tool_path, s_nodes, per_interval):
    s = _dense_s(s_nodes, per_interval)
    q = joint_path(s)
    target = tool_path.evaluate(s)
    pos, ori = np.empty(s.size), np.empty(s.size)
    for i in range(s.size):
        p, r = kin.pose(q[i])
        pos[i] = np.linalg.norm(p - target.position_m[i])
        ori[i] = np.linalg.norm(pinocchio.log3(target.rotation[i].T @ r))
    return float(pos.max()), float(s[np.argmax(pos)]), float(ori.max()), float(s[np.argmax(ori)])


def _fmt(point) -> str:
    return "(" + ", ".join(f"{x:.4f}" for x in point) + ")"
