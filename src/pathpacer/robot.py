"""Robot model (Pinocchio) and the path-projected dynamics τ = a z' + b z + c + d √z."""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pinocchio

from .errors import InvalidInput
from .limits import Limits
from .path import PathSamples


# rneaInParallel on a shared 2-core machine (benchmarks/peers.py, docs/benchmarks.md): 1 thread ~0.7-2 µs per
# state (UR5); 2 threads a flat ~11 ms per call at times (at 1000 states: 11.3 ms against 0.73 ms), ahead only
# from ~10⁴ states (11.8 against 21 ms) and behind there too when the machine is loaded: one thread there;
# with more cores, all of them (at most 4) for batches this large
_THREADS = max(1, min(4, os.cpu_count() or 1)) if (os.cpu_count() or 1) > 2 else 1
_PARALLEL_FROM = 4096


@dataclass(frozen=True)
class ProjectedDynamics:
    """Coefficients of τ(s) = a z' + b z + c + d √z at M path samples, each (M, n_joints).

    a = ½ M q', b = M q'' + C(q, q') q', c = g + F_c sign(q'), d = F_v q'   [N·m per unit of z', z, 1, √z].
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray

    def torque(self, z, dz) -> np.ndarray:
        """τ (M, n_joints) [N·m] for squared path speed ``z`` (M,) and its s-derivative ``dz`` (M,)."""
        z = np.asarray(z)[:, None]
        dz = np.asarray(dz)[:, None]
        return self.a * dz + self.b * z + self.c + self.d * np.sqrt(np.maximum(z, 0.0))


@dataclass(frozen=True)
class JointCoordinates:
    """Where the planned joints (in the robot's order) sit in the model's q and v: a continuous joint is a
    (cos θ, sin θ) pair in q, every other planned joint one coordinate; mimic joints have none of their own."""

    v_index: np.ndarray        # (n,) model velocity index of each planned joint
    q_index: np.ndarray        # (n,) model configuration index (the cos of a continuous joint)
    continuous: np.ndarray     # (n,) bool
    nq: int
    identity: bool             # q and v are the planned coordinates themselves, in order

    @classmethod
    def of(cls, model: pinocchio.Model, joint_names) -> "JointCoordinates":
        ids = []
        for name in joint_names:
            if not model.existJointName(name):
                raise InvalidInput(f"Robot: the model has no joint {name!r}; its joints are "
                                   f"{', '.join(list(model.names)[1:])}.")
            ids.append(model.getJointId(name))
        joints = [model.joints[i] for i in ids]
        for joint, name in zip(joints, joint_names):
            if joint.nv != 1 or joint.nq not in (1, 2):
                raise InvalidInput(f"Robot: joint {name} has {joint.nq} coordinates and {joint.nv} velocities; "
                                   f"pathpacer plans 1-DOF joints (revolute, continuous, prismatic).")
        if sum(j.nv for j in joints) != model.nv:
            missing = [model.names[i] for i in range(1, model.njoints) if model.joints[i].nv and i not in ids]
            raise InvalidInput(f"Robot: joint_names leave out the model's joints {', '.join(missing)}; name every "
                               f"joint with a velocity, or lock it (Robot.from_urdf(..., joints=...)).")
        v_index = np.array([j.idx_v for j in joints], dtype=int)
        q_index = np.array([j.idx_q for j in joints], dtype=int)
        continuous = np.array([j.nq == 2 for j in joints], dtype=bool)
        identity = (not continuous.any()) and np.array_equal(v_index, np.arange(v_index.size)) \
            and np.array_equal(q_index, v_index)
        return cls(v_index, q_index, continuous, int(model.nq), bool(identity))

    def configuration(self, theta: np.ndarray) -> np.ndarray:
        """Model configurations (nq, M) for planned coordinates ``theta`` (M, n) [rad or m]."""
        if self.identity:
            return np.asfortranarray(theta.T)
        q = np.zeros((self.nq, theta.shape[0]), order="F")
        plain = ~self.continuous
        q[self.q_index[plain]] = theta[:, plain].T
        q[self.q_index[self.continuous]] = np.cos(theta[:, self.continuous]).T
        q[self.q_index[self.continuous] + 1] = np.sin(theta[:, self.continuous]).T
        return q

    def tangent(self, values: np.ndarray) -> np.ndarray:
        """Model velocities (or accelerations) (nv, M) for the planned joints' (M, n)."""
        if self.identity:
            return np.asfortranarray(values.T)
        out = np.zeros((self.v_index.size, values.shape[0]), order="F")
        out[self.v_index] = values.T
        return out

    def planned(self, model_values: np.ndarray) -> np.ndarray:
        """The planned joints' columns (M, n) of model-ordered values (nv, M) (torques)."""
        return model_values.T if self.identity else model_values[self.v_index].T


@dataclass(frozen=True)
class Payload:
    """A rigid payload (``Robot.with_payload``): ``mass_kg`` [kg], centre of mass ``com_m`` (x, y, z) [m] and
    rotational ``inertia`` about it (ixx, ixy, ixz, iyy, iyz, izz [kg·m²]; zeros: a point mass) in ``frame``."""

    mass_kg: float
    com_m: tuple[float, float, float]
    inertia: tuple[float, ...]
    frame: str

    @classmethod
    def of(cls, mass_kg, com_m, inertia, frame: str) -> "Payload":
        from .mounting import inertia_matrix
        matrix = inertia_matrix(inertia)
        return cls(float(mass_kg), tuple(float(c) for c in np.asarray(com_m, dtype=float)),
                   tuple(float(matrix[i, j]) for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))), frame)

    def plain(self) -> dict:
        return {"mass_kg": self.mass_kg, "com_m": list(self.com_m), "inertia": list(self.inertia), "frame": self.frame}

    def describe(self) -> str:
        com = ", ".join(f"{c:g}" for c in self.com_m)
        inertia = "" if not any(self.inertia) else f", inertia ({', '.join(f'{i:g}' for i in self.inertia)}) kg·m²"
        return f"payload {self.mass_kg:g} kg at ({com}) m in {self.frame}{inertia}"


@dataclass(frozen=True, eq=False)
class Robot:
    """A rigid-body model with its joint limits and friction; never mutated after construction.

    ``joint_names`` are the planned joints, in the order of the path's columns; ``joint_kinds`` says for each
    whether it is revolute, continuous (an angle without a range) or prismatic: a prismatic joint's position,
    velocity, acceleration, jerk and force are in m, m/s, m/s², m/s³ and N wherever rad … N·m stand below.
    A limit given as inf (or 0, read as "unset" like a URDF's 0) leaves that joint's limit unset.
    Friction per joint: ``coulomb_friction`` [N·m] and ``viscous_friction`` [N·m·s/rad], so that the
    joint torque is τ = M q̈ + C q̇ + g + F_c sign(q̇) + F_v q̇. ``locked`` lists the model's joints held
    still (their bodies are part of ``model``), ``mimic`` the URDF's mimic joints, ``notes`` what loading
    decided for the user, ``payloads`` the payloads ``with_payload`` added (``Payload``, in ``model`` too).
    """

    model: pinocchio.Model
    joint_names: tuple[str, ...]
    velocity_limit: np.ndarray          # (n,) [rad/s], from the URDF (inf: unset)
    effort_limit: np.ndarray            # (n,) [N·m], from the URDF (inf: unset)
    position_lower: np.ndarray          # (n,) [rad] (-inf: none)
    position_upper: np.ndarray          # (n,) [rad] (inf: none)
    coulomb_friction: np.ndarray        # (n,) [N·m]
    viscous_friction: np.ndarray        # (n,) [N·m·s/rad]
    acceleration_limit: np.ndarray | None = None   # (n,) [rad/s²], not in URDF: documented default or joint_limits.yaml
    jerk_limit: np.ndarray | None = None           # (n,) [rad/s³], not in URDF
    name: str = "robot"
    locked: tuple = ()
    mimic: tuple = ()
    notes: tuple[str, ...] = ()
    payloads: tuple = ()
    _pool: object = field(default=None, repr=False, compare=False)
    _coordinates: JointCoordinates = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "joint_names", tuple(self.joint_names))
        object.__setattr__(self, "_coordinates", JointCoordinates.of(self.model, self.joint_names))
        n = self.n_joints
        for attr in ("velocity_limit", "effort_limit", "position_lower", "position_upper",
                     "coulomb_friction", "viscous_friction", "acceleration_limit", "jerk_limit"):
            value = getattr(self, attr)
            if value is None:
                continue
            array = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy() \
                if np.ndim(value) == 0 else np.asarray(value, dtype=float).copy()
            if array.shape != (n,):
                raise InvalidInput(f"Robot {self.name}: {attr} has {array.size} values for {n} joints; "
                                   f"give one per joint or a single number.")
            infinite_allowed = attr.endswith("limit") or attr.startswith("position")
            bad = np.isnan(array) | (np.isinf(array) & (not infinite_allowed))
            if np.any(bad):
                j = int(np.flatnonzero(bad)[0])
                raise InvalidInput(f"Robot {self.name}: {attr} of joint {j + 1} ({self.joint_names[j]}) is "
                                   f"{array[j]}; give a finite number" + (" (inf: unset)." if infinite_allowed else "."))
            if attr.endswith("limit"):
                if np.any(array < 0):
                    j = int(np.flatnonzero(array < 0)[0])
                    raise InvalidInput(f"Robot {self.name}: {attr} of joint {j + 1} ({self.joint_names[j]}) is "
                                       f"{array[j]:g}; a limit is > 0 (0 or inf: unset).")
                array[array == 0] = np.inf
            if attr.endswith("friction") and np.any(array < 0):
                j = int(np.flatnonzero(array < 0)[0])
                raise InvalidInput(f"Robot {self.name}: {attr} of joint {j + 1} ({self.joint_names[j]}) is "
                                   f"{array[j]:g}; friction coefficients must be ≥ 0.")
            array.setflags(write=False)
            object.__setattr__(self, attr, array)
        if (self.acceleration_limit is not None and np.all(np.isinf(self.acceleration_limit))):
            object.__setattr__(self, "acceleration_limit", None)
        if (self.jerk_limit is not None and np.all(np.isinf(self.jerk_limit))):
            object.__setattr__(self, "jerk_limit", None)
        object.__setattr__(self, "_pool", pinocchio.ModelPool(self.model, _THREADS))

    @classmethod
    def from_urdf(cls, urdf_path, *, joints=None, locked=None, joint_limits=None, coulomb_friction=0.0,
                  viscous_friction=0.0, acceleration_limit=None, jerk_limit=None, name: str | None = None) -> "Robot":
        """Load a URDF with Pinocchio: velocity and effort limits and joint ranges come from the file.

        joints: the joints to plan, by name, in the order of the path's columns (default: every revolute,
        continuous and prismatic joint). Every other joint is locked, at ``locked[name]`` [rad or m] or at its
        neutral position (the middle of its range if the neutral position is outside it), with Pinocchio's
        reduced models: its links still weigh on the planned joints. Mimic joints follow their leader.
        Continuous joints are planned as angles [rad] without a range.
        joint_limits: a MoveIt ``joint_limits.yaml`` (path or parsed mapping) whose acceleration, jerk,
        velocity, effort and position limits override the URDF's where the file sets them
        (``pathpacer.joint_limits``). ``acceleration_limit`` and ``jerk_limit`` (one value or one per
        planned joint) override the file in turn.
        A limit the URDF leaves unusable (0, missing, not finite) is unset for that joint alone.
        """
        from .joint_limits import read_joint_limits
        from .urdf import load_urdf

        loaded = load_urdf(urdf_path, joints, locked)
        names = loaded.joint_names
        velocity, effort, lower, upper = loaded.velocity, loaded.effort, loaded.lower, loaded.upper
        acceleration = jerk = None
        notes = list(loaded.notes)
        if joint_limits is not None:
            file = read_joint_limits(joint_limits)
            strangers = sorted(file.joint_names - set(list(loaded.model.names)[1:]) - {j.name for j in loaded.locked}
                               - {m.name for m in loaded.mimic})
            if strangers:
                raise InvalidInput(f"{file.source}: joint(s) {', '.join(strangers)} are not in the URDF "
                                   f"{os.fspath(urdf_path)}; its planned joints are {', '.join(names)}.")
            velocity = file.per_joint("velocity", names, velocity)
            effort = file.per_joint("torque", names, effort)
            acceleration = file.per_joint("acceleration", names)
            jerk = file.per_joint("jerk", names)
            for j, joint in enumerate(names):
                if joint in file.positions:
                    lower, upper = lower.copy(), upper.copy()
                    lower[j], upper[j] = file.positions[joint]
            notes += file.notes
        return cls(model=loaded.model, joint_names=names,
                   velocity_limit=np.inf if velocity is None else velocity,
                   effort_limit=np.inf if effort is None else effort,
                   position_lower=lower, position_upper=upper,
                   coulomb_friction=coulomb_friction, viscous_friction=viscous_friction,
                   acceleration_limit=acceleration if acceleration_limit is None else acceleration_limit,
                   jerk_limit=jerk if jerk_limit is None else jerk_limit,
                   name=name or Path(os.fspath(urdf_path)).stem, locked=loaded.locked, mimic=loaded.mimic,
                   notes=tuple(notes))

    @property
    def n_joints(self) -> int:
        return len(self.joint_names)

    @property
    def joint_kinds(self) -> tuple[str, ...]:
        """revolute, continuous or prismatic, per planned joint."""
        from .urdf import joint_kind
        return tuple(joint_kind(self.model.joints[self.model.getJointId(name)]) for name in self.joint_names)

    def _copy(self, **changes) -> "Robot":
        return replace(self, **changes, _pool=None, _coordinates=None)

    def with_friction(self, coulomb=None, viscous=None) -> "Robot":
        """A copy with other friction coefficients (Coulomb [N·m], viscous [N·m·s/rad])."""
        return self._copy(coulomb_friction=self.coulomb_friction if coulomb is None else coulomb,
                          viscous_friction=self.viscous_friction if viscous is None else viscous)

    def with_payload(self, mass_kg: float, com_m=(0.0, 0.0, 0.0), inertia=None, frame: str | None = None) -> "Robot":
        """A copy carrying a rigid payload of ``mass_kg`` [kg] whose centre of mass is ``com_m`` (x, y, z) [m] in
        ``frame`` (default: the link of the last planned joint), with rotational ``inertia`` about it (3 × 3 or
        ixx, ixy, ixz, iyy, iyz, izz [kg·m²] in the frame's axes; default a point mass)."""
        from .mounting import with_payload
        frame = self.tool_link() if frame is None else frame
        model = with_payload(self.model, frame, mass_kg, com_m, inertia)
        payload = Payload.of(mass_kg, com_m, inertia, frame)
        return self._copy(model=model, notes=self.notes + (payload.describe(),), payloads=self.payloads + (payload,))

    def with_gravity(self, gravity_m_s2) -> "Robot":
        """A copy with gravity ``gravity_m_s2`` (x, y, z) [m/s²] in the robot's base frame (default (0, 0, −9.81))."""
        from .mounting import with_gravity
        model = with_gravity(self.model, gravity_m_s2)
        g = ", ".join(f"{c:.6g}" for c in model.gravity.linear)
        return self._copy(model=model, notes=self.notes + (f"gravity ({g}) m/s² in the base frame",))

    def mounted(self, base_rpy) -> "Robot":
        """A copy mounted with its base at roll, pitch, yaw ``base_rpy`` [rad] in the world (z up): (π, 0, 0)
        hangs it from a ceiling, (π/2, 0, 0) puts it on a wall; gravity follows."""
        from .mounting import gravity_in_base
        return self.with_gravity(gravity_in_base(base_rpy))

    def with_frame(self, name: str, frame: str, offset_m) -> "Robot":
        """A copy whose model has one more frame ``name`` at ``offset_m`` (x, y, z) [m] in the axes of its frame
        ``frame`` (a tool tip, a TCP): for the kinematics of that point; the dynamics do not change."""
        model = pinocchio.Model(self.model)
        parent_id = model.getFrameId(frame)
        parent = model.frames[parent_id]
        placement = parent.placement * pinocchio.SE3(np.eye(3), np.asarray(offset_m, dtype=float))
        model.addFrame(pinocchio.Frame(name, parent.parentJoint, parent_id, placement, pinocchio.FrameType.OP_FRAME))
        return self._copy(model=model)

    def tool_link(self) -> str:
        """The link of the last planned joint in the model's tree order (where a payload goes by default)."""
        last = max(self.model.getJointId(name) for name in self.joint_names)
        return next(f.name for f in self.model.frames
                    if f.parentJoint == last and f.type == pinocchio.FrameType.BODY)

    def setup(self) -> dict:
        """What makes this robot the one a plan was for, as plain data (trajectory files record it, and
        ``pathpacer check`` compares it and loads it back): its ``name``, the mass of its links [kg] without
        payloads (``links_mass_kg``, to tell another robot with the same joint names), the planned ``joints``,
        the ``locked`` joints' positions [rad or m] (mimic followers left out: they follow from their leaders),
        ``payloads``, ``gravity_m_s2`` in the base frame and friction where it is not zero; and, to say so where a
        check lacks them, its acceleration and jerk limits (``acceleration_limit``, ``jerk_limit`` [rad/s², rad/s³]
        per joint, None where unset: a URDF has none), which do not make it another robot."""
        links = sum(inertia.mass for inertia in self.model.inertias) - sum(p.mass_kg for p in self.payloads)
        out = {"name": self.name, "links_mass_kg": round(float(links), 9), "joints": list(self.joint_names),
               "locked": {j.name: j.position for j in self.locked
                          if j.kind != "other" and not j.reason.startswith("mimics")},
               "payloads": [p.plain() for p in self.payloads],
               "gravity_m_s2": [float(g) for g in self.model.gravity.linear]}
        for name in ("coulomb_friction", "viscous_friction"):
            if np.any(getattr(self, name)):
                out[name] = [float(v) for v in getattr(self, name)]
        for name in ("acceleration_limit", "jerk_limit"):
            if getattr(self, name) is not None:
                out[name] = [float(v) if np.isfinite(v) else None for v in getattr(self, name)]
        return out

    def describe(self) -> str:
        """Which joints are planned (in the path's column order) and which are locked, and where."""
        kinds = self.joint_kinds
        planned = ", ".join(name + ("" if kind == "revolute" else f" ({kind})")
                            for name, kind in zip(self.joint_names, kinds))
        lines = [f"{self.name}: {self.n_joints} planned joints, in this order: {planned}"]
        if self.locked:
            lines.append(f"  locked ({len(self.locked)}): " + ", ".join(j.describe() for j in self.locked))
        followers = [m for m in self.mimic if m.modelled and m.leader in self.joint_names]
        if followers:
            lines.append("  following their planned leader: " + ", ".join(
                f"{m.name} = {m.multiplier:g} {m.leader} + {m.offset:g}" for m in followers))
        return "\n".join(lines)

    def limits(self) -> Limits:
        """The robot's own limits: URDF velocity and effort, acceleration and jerk from a joint_limits.yaml
        or the documented defaults; a joint whose limit is unset has inf there, a quantity unset for every
        joint is None."""
        own = self.__dict__.get("_own_limits")
        if own is None:  # the robot never changes (a changed copy is another Robot): made once
            def usable(values):
                return None if values is None or np.all(np.isinf(values)) else values
            own = Limits(velocity=usable(self.velocity_limit), torque=usable(self.effort_limit),
                         acceleration=usable(self.acceleration_limit), jerk=usable(self.jerk_limit))
            object.__setattr__(self, "_own_limits", own)
        return own

    def unset_limits(self) -> dict[str, tuple[str, ...]]:
        """Per quantity, the planned joints whose own limit is unset (inf, or no such limit at all)."""
        out = {}
        for quantity, values in (("velocity", self.velocity_limit), ("acceleration", self.acceleration_limit),
                                 ("jerk", self.jerk_limit), ("torque", self.effort_limit)):
            unset = self.joint_names if values is None else tuple(
                name for name, v in zip(self.joint_names, values) if np.isinf(v))
            if unset:
                out[quantity] = unset
        return out

    def configuration(self, q) -> np.ndarray:
        """The model's configuration vector(s) for planned joint positions ``q`` (n,) or (M, n) [rad, m]:
        (nq,) or (M, nq); a continuous joint's angle becomes its (cos, sin) pair."""
        q = np.asarray(q, dtype=float)
        out = self._coordinates.configuration(np.atleast_2d(q)).T
        return out[0] if q.ndim == 1 else out

    def model_velocity(self, v) -> np.ndarray:
        """The model's velocity vector(s) for planned joint velocities (or accelerations) ``v`` (n,) or (M, n):
        (nv,) or (M, nv), in the model's order."""
        v = np.asarray(v, dtype=float)
        out = self._coordinates.tangent(np.atleast_2d(v))
        return out[:, 0] if v.ndim == 1 else out.T

    @property
    def velocity_index(self) -> np.ndarray:
        """(n,) each planned joint's index in the model's velocity vector (e.g. a Jacobian's columns)."""
        return self._coordinates.v_index

    def rnea(self, q, v, a) -> np.ndarray:
        """M(q) a + C(q, v) v + g(q) for M states at once; arrays (M, n) in, (M, n) [N·m] out. No friction."""
        q, v, a = (np.asarray(x, dtype=float) for x in (q, v, a))
        coordinates = self._coordinates
        q, v, a = coordinates.configuration(q), coordinates.tangent(v), coordinates.tangent(a)
        threads = _THREADS if q.shape[1] >= _PARALLEL_FROM else 1
        tau = np.asarray(pinocchio.rneaInParallel(threads, self._pool, q, v, a)).reshape(v.shape)  # (nv,) for M = 1
        return coordinates.planned(tau)

    def inverse_dynamics(self, q, qd, qdd, motion_direction=None) -> np.ndarray:
        """Joint torque (M, n) [N·m] including Coulomb and viscous friction, for states (M, n).

        Coulomb friction acts against sign(``motion_direction``), by default sign(qd). Along a path pass q'
        (the direction of travel), which keeps it defined where the motion starts or stops (q̇ = 0).
        """
        qd = np.asarray(qd, dtype=float)
        direction = np.sign(qd if motion_direction is None else np.asarray(motion_direction, dtype=float))
        return self.rnea(q, qd, qdd) + self.coulomb_friction * direction + self.viscous_friction * qd

    def project(self, samples: PathSamples, motion_direction=None) -> ProjectedDynamics:
        """The path-projected dynamics at every sample, from three batched RNEA passes; Coulomb friction acts
        against sign(``motion_direction``), by default sign(q')."""
        q, dq, ddq = samples.q, samples.dq, samples.ddq
        direction = np.sign(dq if motion_direction is None else motion_direction)
        zero = np.zeros_like(q)
        stacked = self.rnea(np.concatenate([q, q, q]), np.concatenate([zero, zero, dq]),
                            np.concatenate([zero, dq, ddq]))
        g, g_plus_mdq, b_plus_g = np.split(stacked, 3)
        return ProjectedDynamics(a=0.5 * (g_plus_mdq - g), b=b_plus_g - g,
                                 c=g + self.coulomb_friction * direction, d=self.viscous_friction * dq)


def setup_differences(planned: dict, robot: Robot) -> list[str]:
    """How ``robot`` differs from the robot a plan was for (``planned``: a ``Robot.setup()`` record, as a
    trajectory file keeps it), one phrase per difference; [] if it is that robot."""
    here = robot.setup()
    out = []
    mass = planned.get("links_mass_kg")
    if mass is not None and not np.isclose(mass, here["links_mass_kg"], rtol=1e-6, atol=1e-9):
        out.append(f"its links weigh {here['links_mass_kg']:.6g} kg, those of the robot "
                   f"{planned.get('name', '?')!r} it was planned for {mass:.6g} kg: another robot or URDF")
    joints = planned.get("joints")
    if joints is not None and sorted(joints) != sorted(here["joints"]):
        out.append(f"planned joints {', '.join(joints)}; here {', '.join(here['joints'])}")
    locked = planned.get("locked") or {}
    for name in sorted(set(locked) | set(here["locked"])):
        if name in (joints or ()) or name in here["joints"]:
            continue  # a joint planned on one side: said above
        was, now = locked.get(name), here["locked"].get(name)
        if was is None or now is None or not np.isclose(was, now, rtol=0, atol=1e-9):
            out.append(f"{name} locked at {'?' if was is None else f'{was:.6g}'} in the plan, at "
                       f"{'?' if now is None else f'{now:.6g}'} here")
    payloads, mine = planned.get("payloads") or [], here["payloads"]
    if len(payloads) != len(mine) or not all(_same_payload(a, b) for a, b in zip(payloads, mine)):
        out.append(f"payload {_payloads_text(payloads)} in the plan, {_payloads_text(mine)} here")
    gravity = planned.get("gravity_m_s2")
    if gravity is not None and not np.allclose(gravity, here["gravity_m_s2"], rtol=0, atol=1e-9):
        out.append(f"gravity ({', '.join(f'{g:.6g}' for g in gravity)}) m/s² in the plan, "
                   f"({', '.join(f'{g:.6g}' for g in here['gravity_m_s2'])}) here")
    for name in ("coulomb_friction", "viscous_friction"):
        was, now = planned.get(name, [0.0] * robot.n_joints), here.get(name, [0.0] * robot.n_joints)
        if len(was) != len(now) or not np.allclose(was, now, rtol=1e-9, atol=0):
            out.append(f"{name.replace('_', ' ')} {was} in the plan, {now} here")
    return out


def _same_payload(a: dict, b: dict) -> bool:
    numbers = ("mass_kg", "com_m", "inertia")
    return a.get("frame") == b.get("frame") and all(
        np.allclose(a.get(key, 0.0), b.get(key, 0.0), rtol=1e-9, atol=1e-12) for key in numbers)


def _payloads_text(payloads) -> str:
    if not payloads:
        return "none"
    return " and ".join(Payload(p["mass_kg"], tuple(p["com_m"]), tuple(p.get("inertia") or (0.0,) * 6),
                                p.get("frame")).describe().removeprefix("payload ") for p in payloads)
