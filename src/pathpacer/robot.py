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


# batches this large run on all cores (at most 4); below it, threads cost more than they save
_THREADS = max(1, min(4, os.cpu_count() or 1))
_PARALLEL_FROM = 256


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


@dataclass(frozen=True, eq=False)
class Robot:
    """A rigid-body model with its joint limits and friction; never mutated after construction.

    Friction per joint: ``coulomb_friction`` [N·m] and ``viscous_friction`` [N·m·s/rad], so that the
    joint torque is τ = M q̈ + C q̇ + g + F_c sign(q̇) + F_v q̇.
    """

    model: pinocchio.Model
    joint_names: tuple[str, ...]
    velocity_limit: np.ndarray          # (n,) [rad/s], from the URDF
    effort_limit: np.ndarray            # (n,) [N·m], from the URDF
    position_lower: np.ndarray          # (n,) [rad]
    position_upper: np.ndarray          # (n,) [rad]
    coulomb_friction: np.ndarray        # (n,) [N·m]
    viscous_friction: np.ndarray        # (n,) [N·m·s/rad]
    acceleration_limit: np.ndarray | None = None   # (n,) [rad/s²], documented default, not in URDF
    jerk_limit: np.ndarray | None = None           # (n,) [rad/s³], documented default, not in URDF
    name: str = "robot"
    _pool: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        n = self.n_joints
        for attr in ("velocity_limit", "effort_limit", "position_lower", "position_upper",
                     "coulomb_friction", "viscous_friction", "acceleration_limit", "jerk_limit"):
            value = getattr(self, attr)
            if value is None:
                continue
            array = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy() \
                if np.ndim(value) == 0 else np.asarray(value, dtype=float)
            if array.shape != (n,):
                raise InvalidInput(f"Robot {self.name}: {attr} has {array.size} values for {n} joints; "
                                   f"give one per joint or a single number.")
            if not np.all(np.isfinite(array)):
                j = int(np.flatnonzero(~np.isfinite(array))[0])
                raise InvalidInput(f"Robot {self.name}: {attr} of joint {j + 1} ({self.joint_names[j]}) is "
                                   f"{array[j]}; give a finite number.")
            if attr.endswith("friction") and np.any(array < 0):
                j = int(np.flatnonzero(array < 0)[0])
                raise InvalidInput(f"Robot {self.name}: {attr} of joint {j + 1} ({self.joint_names[j]}) is "
                                   f"{array[j]:g}; friction coefficients must be ≥ 0.")
            array.setflags(write=False)
            object.__setattr__(self, attr, array)
        object.__setattr__(self, "_pool", pinocchio.ModelPool(self.model, _THREADS))

    @classmethod
    def from_urdf(cls, urdf_path, *, coulomb_friction=0.0, viscous_friction=0.0,
                  acceleration_limit=None, jerk_limit=None, name: str | None = None) -> "Robot":
        """Load a URDF with Pinocchio; velocity and effort limits and joint ranges come from the file.

        Only 1-DOF joints (revolute, prismatic) are supported; a continuous joint has no angle
        coordinate of its own in Pinocchio, so give it finite limits (type revolute) in the URDF.
        """
        path = Path(os.fspath(urdf_path))
        if not path.is_file():
            raise InvalidInput(f"Robot.from_urdf: no file at {str(path)!r}; give the path of a URDF file "
                               f"(or a built-in robot name such as 'racer3').")
        try:
            model = pinocchio.buildModelFromUrdf(str(path))
        except (RuntimeError, ValueError) as err:
            raise InvalidInput(f"Robot.from_urdf: {path} is not a URDF Pinocchio can read: {err}") from err
        if model.nq != model.nv:
            raise InvalidInput(f"Robot.from_urdf: {path} has joints with more coordinates than velocities "
                               f"(nq={model.nq}, nv={model.nv}), e.g. a 'continuous' joint; pathpacer "
                               f"supports revolute and prismatic joints: give them finite limits.")
        names = tuple(model.names[1:])
        return cls(model=model, joint_names=names,
                   velocity_limit=np.array(model.velocityLimit, dtype=float),
                   effort_limit=np.array(model.effortLimit, dtype=float),
                   position_lower=np.array(model.lowerPositionLimit, dtype=float),
                   position_upper=np.array(model.upperPositionLimit, dtype=float),
                   coulomb_friction=coulomb_friction, viscous_friction=viscous_friction,
                   acceleration_limit=acceleration_limit, jerk_limit=jerk_limit,
                   name=name or path.stem)

    @property
    def n_joints(self) -> int:
        return int(self.model.nv)

    def with_friction(self, coulomb=None, viscous=None) -> "Robot":
        """A copy with other friction coefficients (Coulomb [N·m], viscous [N·m·s/rad])."""
        return replace(self, coulomb_friction=self.coulomb_friction if coulomb is None else coulomb,
                       viscous_friction=self.viscous_friction if viscous is None else viscous, _pool=None)

    def limits(self) -> Limits:
        """The robot's own limits: URDF velocity and effort, plus the documented acceleration and jerk defaults.

        A quantity is left out when the URDF leaves it unset (0) for any joint.
        """
        def usable(values):
            return values if values is not None and np.all(values > 0) else None
        return Limits(velocity=usable(self.velocity_limit), torque=usable(self.effort_limit),
                      acceleration=usable(self.acceleration_limit), jerk=usable(self.jerk_limit))

    def rnea(self, q, v, a) -> np.ndarray:
        """M(q) a + C(q, v) v + g(q) for M states at once; arrays (M, n) in, (M, n) [N·m] out. No friction."""
        q, v, a = (np.asfortranarray(np.asarray(x, dtype=float).T) for x in (q, v, a))
        threads = _THREADS if q.shape[1] >= _PARALLEL_FROM else 1
        return np.asarray(pinocchio.rneaInParallel(threads, self._pool, q, v, a)).T

    def inverse_dynamics(self, q, qd, qdd, motion_direction=None) -> np.ndarray:
        """Joint torque (M, n) [N·m] including Coulomb and viscous friction, for states (M, n).

        Coulomb friction acts against sign(``motion_direction``), by default sign(qd). Along a path pass q'
        (the direction of travel), which keeps it defined where the motion starts or stops (q̇ = 0).
        """
        qd = np.asarray(qd, dtype=float)
        direction = np.sign(qd if motion_direction is None else np.asarray(motion_direction, dtype=float))
        return self.rnea(q, qd, qdd) + self.coulomb_friction * direction + self.viscous_friction * qd

    def project(self, samples: PathSamples) -> ProjectedDynamics:
        """The path-projected dynamics at every sample, from three batched RNEA passes."""
        q, dq, ddq = samples.q, samples.dq, samples.ddq
        zero = np.zeros_like(q)
        stacked = self.rnea(np.concatenate([q, q, q]), np.concatenate([zero, zero, dq]),
                            np.concatenate([zero, dq, ddq]))
        g, g_plus_mdq, b_plus_g = np.split(stacked, 3)
        return ProjectedDynamics(a=0.5 * (g_plus_mdq - g), b=b_plus_g - g,
                                 c=g + self.coulomb_friction * np.sign(dq), d=self.viscous_friction * dq)
