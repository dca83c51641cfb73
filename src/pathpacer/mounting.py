"""Payloads and mountings: a copy of a Pinocchio model with a rigid body welded to a frame, or other gravity.

A payload of ``mass_kg`` with its centre of mass ``com_m`` (x, y, z) [m] and rotational inertia about it
(3 × 3, or (ixx, ixy, ixz, iyy, iyz, izz) [kg·m²]; default a point mass), both in a model frame, is added to
the body of the joint that frame moves (``pinocchio.Model.appendBodyToJoint``). Gravity is the model's
(default (0, 0, −9.81) m/s² in the base frame); a robot on a wall or a ceiling sees it rotated: give the base's
orientation in the world as roll, pitch, yaw [rad] (``gravity_in_base``), or the vector itself.
"""

from __future__ import annotations

import numpy as np
import pinocchio

from .errors import InvalidInput

WORLD_GRAVITY = np.array([0.0, 0.0, -9.81])  # [m/s²], Pinocchio's default


def _vector(value, size: int, name: str) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        array = np.empty(0)
    if array.size != size or not np.all(np.isfinite(array)):
        raise InvalidInput(f"{name} must be {size} finite numbers, got {value!r}.")
    return array


def inertia_matrix(inertia, name: str = "with_payload: inertia") -> np.ndarray:
    """A rotational inertia [kg·m²] from a 3 × 3 matrix or the URDF's six (ixx, ixy, ixz, iyy, iyz, izz);
    symmetric and positive semi-definite, or InvalidInput."""
    if inertia is None:
        return np.zeros((3, 3))
    array = np.asarray(inertia, dtype=float)
    if array.shape == (6,):
        ixx, ixy, ixz, iyy, iyz, izz = array
        array = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    if array.shape != (3, 3) or not np.all(np.isfinite(array)):
        raise InvalidInput(f"{name} must be a 3 × 3 matrix or six numbers (ixx, ixy, ixz, iyy, iyz, izz) "
                           f"[kg·m²], got {inertia!r}.")
    if not np.allclose(array, array.T, atol=1e-12 * max(1.0, np.abs(array).max())):
        raise InvalidInput(f"{name} must be symmetric, got {array.tolist()}.")
    if np.any(np.diag(array) < 0):
        axis = "xyz"[int(np.argmin(np.diag(array)))]
        raise InvalidInput(f"{name}: i{axis}{axis} of {_six(array)} kg·m² is {np.diag(array).min():g}; a moment of "
                           f"inertia is ≥ 0.")
    if np.linalg.eigvalsh(array).min() < -1e-12 * max(1.0, np.abs(array).max()):
        raise InvalidInput(f"{name} must be positive semi-definite (an inertia about the centre of mass), but "
                           f"{_six(array)} kg·m² has the eigenvalues {np.linalg.eigvalsh(array).round(9).tolist()}; "
                           f"ixx, iyy, izz are ≥ 0 and large against ixy, ixz, iyz (a body's principal moments).")
    return array


def _six(matrix) -> str:
    """A symmetric 3 × 3 inertia as (ixx, ixy, ixz, iyy, iyz, izz), the URDF's order."""
    return "(" + ", ".join(f"{matrix[i, j]:g}" for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))) + ")"


def with_payload(model: pinocchio.Model, frame: str, mass_kg: float, com_m=(0.0, 0.0, 0.0), inertia=None):
    """A copy of ``model`` carrying the payload, rigidly attached to ``frame``."""
    if isinstance(mass_kg, bool) or not isinstance(mass_kg, (int, float, np.integer, np.floating)) \
            or not (np.isfinite(mass_kg) and mass_kg > 0):
        raise InvalidInput(f"with_payload: mass_kg must be a number > 0 [kg], got {mass_kg!r}.")
    com = _vector(com_m, 3, "with_payload: com_m (the centre of mass in the frame, x, y, z [m])")
    rotational = inertia_matrix(inertia)
    if not model.existFrame(frame):
        names = ", ".join(f.name for f in model.frames if f.type == pinocchio.FrameType.BODY)
        raise InvalidInput(f"with_payload: the robot has no frame {frame!r}; its links are: {names}.")
    placed = model.frames[model.getFrameId(frame)]
    out = pinocchio.Model(model)
    body = pinocchio.Inertia(float(mass_kg), com, rotational)
    out.appendBodyToJoint(placed.parentJoint, body, placed.placement)
    return out


def with_gravity(model: pinocchio.Model, gravity_m_s2) -> pinocchio.Model:
    """A copy of ``model`` whose gravity is ``gravity_m_s2`` (x, y, z) [m/s²] in its base frame."""
    g = _vector(gravity_m_s2, 3, "gravity (x, y, z in the robot's base frame [m/s²])")
    out = pinocchio.Model(model)
    out.gravity = pinocchio.Motion(g, np.zeros(3))
    return out


def gravity_in_base(base_rpy) -> np.ndarray:
    """Gravity (x, y, z) [m/s²] in the base frame of a robot whose base has roll, pitch, yaw ``base_rpy`` [rad]
    in the world (z up): (0, 0, 0) on the floor, (π, 0, 0) on the ceiling, (±π/2, 0, 0) or (0, ±π/2, 0) on a
    wall."""
    rpy = _vector(base_rpy, 3, "base orientation (roll, pitch, yaw [rad])")
    rotation = pinocchio.rpy.rpyToMatrix(*rpy)
    return rotation.T @ WORLD_GRAVITY
