"""Poses and rotations in one convention, for every layer.

- A pose is a 4x4 homogeneous transform (numpy), `T_a_b` mapping points of frame b into a.
- A quaternion at a pybullet call is (x, y, z, w), as pybullet takes and returns it
  (`bullet_pose`); everywhere else (perception, marker files) it is (w, x, y, z), scalar first,
  unit norm.
- Euler angles are URDF roll-pitch-yaw: R = Rz(yaw) @ Ry(pitch) @ Rx(roll) (fixed axes x, y, z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from foldenv.core.bullet import pybullet as p

UNIT_TOL = 1e-6  # how far from unit norm / orthonormal an input may be


class PoseError(ValueError):
    """A pose, rotation or axis given as input is not valid; the message names what."""


class RotationError(PoseError):
    """A quaternion, rotation matrix or pose is not a valid rotation."""


# Euler angles (URDF) -----------------------------------------------------------------


# pybullet poses ------------------------------------------------------------------------
def bullet_pose(pos, orn_xyzw) -> np.ndarray:
    """4x4 transform from a pybullet position and (x, y, z, w) quaternion."""
    T = np.eye(4)
    T[:3, :3] = np.array(p.getMatrixFromQuaternion(orn_xyzw)).reshape(3, 3)
    T[:3, 3] = pos
    return T


def pose_matrix(xyz, rpy) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    T = np.eye(4)
    # URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)
    T[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    T[:3, 3] = xyz
    return T


def rpy_of(R: np.ndarray) -> tuple[float, float, float]:
    """URDF roll, pitch, yaw of a rotation (R = Rz(yaw) Ry(pitch) Rx(roll))."""
    pitch = math.asin(max(-1.0, min(1.0, -float(R[2, 0]))))
    if abs(math.cos(pitch)) > 1e-9:
        roll = math.atan2(float(R[2, 1]), float(R[2, 2]))
        yaw = math.atan2(float(R[1, 0]), float(R[0, 0]))
    else:  # gimbal lock: put it all in yaw
        roll = 0.0
        yaw = math.atan2(-float(R[0, 1]), float(R[1, 1]))
    return roll, pitch, yaw


# pybullet's order (x, y, z, w) ---------------------------------------------------------
def bullet_quaternion(R: np.ndarray) -> list[float]:
    """pybullet's (x, y, z, w) quaternion of a rotation matrix."""
    q = pin.Quaternion(R)
    return [q.x, q.y, q.z, q.w]


# Quaternions (w, x, y, z), checked input ------------------------------------------------
def check_quaternion(q, what: str = "quaternion") -> np.ndarray:
    """A unit quaternion (w, x, y, z) as an array, or RotationError."""
    try:
        q = np.asarray(q, dtype=float)
    except (TypeError, ValueError):
        raise RotationError(f"{what} must be 4 numbers (w, x, y, z), got {q!r}") from None
    if q.shape != (4,):
        raise RotationError(f"{what} must be 4 numbers (w, x, y, z), got shape {q.shape}")
    if not np.all(np.isfinite(q)):
        raise RotationError(f"{what} has a non-finite entry: {q.tolist()}")
    n = float(np.linalg.norm(q))
    if abs(n - 1.0) > UNIT_TOL:
        raise RotationError(f"{what} must have unit norm, got |q| = {n:.6g}")
    return q


def check_rotation(R, what: str = "rotation matrix") -> np.ndarray:
    """A proper rotation matrix as a 3x3 array, or RotationError."""
    try:
        R = np.asarray(R, dtype=float)
    except (TypeError, ValueError):
        raise RotationError(f"{what} must be a 3x3 matrix of numbers") from None
    if R.shape != (3, 3):
        raise RotationError(f"{what} must be 3x3, got shape {R.shape}")
    if not np.all(np.isfinite(R)):
        raise RotationError(f"{what} has a non-finite entry")
    off = float(np.abs(R.T @ R - np.eye(3)).max())
    if off > UNIT_TOL:
        raise RotationError(f"{what} is not orthonormal (max |R^T R - I| = {off:.3g})")
    if np.linalg.det(R) < 0:
        raise RotationError(f"{what} is a reflection (det = -1), not a rotation")
    return R


def check_pose(T, what: str = "pose") -> np.ndarray:
    """A rigid transform as a 4x4 array, or RotationError."""
    try:
        T = np.asarray(T, dtype=float)
    except (TypeError, ValueError):
        raise RotationError(f"{what} must be a 4x4 matrix of numbers") from None
    if T.shape != (4, 4):
        raise RotationError(f"{what} must be a 4x4 homogeneous transform, got shape {T.shape}")
    if not np.all(np.isfinite(T)):
        raise RotationError(f"{what} has a non-finite entry")
    if np.abs(T[3] - [0, 0, 0, 1]).max() > UNIT_TOL:
        raise RotationError(f"{what}: last row must be [0, 0, 0, 1], got {T[3].tolist()}")
    check_rotation(T[:3, :3], f"{what}: rotation")
    return T


def check_axis(axis, what: str = "joint axis") -> np.ndarray:
    try:
        a = np.asarray(axis, dtype=float)
    except (TypeError, ValueError):
        raise PoseError(f"{what} must be 3 numbers, got {axis!r}") from None
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise PoseError(f"{what} must be 3 finite numbers, got {a.tolist()}")
    n = float(np.linalg.norm(a))
    if abs(n - 1.0) > UNIT_TOL:
        raise PoseError(f"{what} must be a unit vector, got |a| = {n:.6g}")
    return a


def quaternion_from_rotation(R) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix, w >= 0."""
    R = check_rotation(R)
    # Work from the largest of the four squared components so no division is by a small number.
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    sq = np.array([1 + tr, 1 + 2 * R[0, 0] - tr, 1 + 2 * R[1, 1] - tr, 1 + 2 * R[2, 2] - tr])
    i = int(np.argmax(sq))
    s = 2.0 * math.sqrt(max(sq[i], 0.0))
    if i == 0:
        q = [s / 4, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif i == 1:
        q = [(R[2, 1] - R[1, 2]) / s, s / 4, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif i == 2:
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, s / 4, (R[1, 2] + R[2, 1]) / s]
    else:
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, s / 4]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def rotation_from_quaternion(q) -> np.ndarray:
    w, x, y, z = check_quaternion(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rotation_about(axis, angle: float) -> np.ndarray:
    """Rotation by `angle` about the unit vector `axis` (Rodrigues)."""
    a = np.asarray(axis, dtype=float)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)


def pose_from_quaternion(position, quaternion) -> np.ndarray:
    """4x4 pose from a position and a unit quaternion (w, x, y, z); pybullet's order is (x, y, z, w)."""
    pos = np.asarray(position, dtype=float)
    if pos.shape != (3,) or not np.all(np.isfinite(pos)):
        raise RotationError(f"position must be 3 finite numbers, got {np.asarray(position).tolist()}")
    T = np.eye(4)
    T[:3, :3] = rotation_from_quaternion(check_quaternion(quaternion))
    T[:3, 3] = pos
    return T


def wrap_angle(angle: float) -> float:
    """The same angle in (-pi, pi]."""
    return float(angle - 2 * math.pi * math.ceil((angle - math.pi) / (2 * math.pi)))


def wrap_turn(angle: float) -> float:
    """The same angle in [-pi, pi): the base's turn, as the base planner and the validator take it."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class AxisProjection:
    angle: float  # rad in (-pi, pi]: the rotation about the axis closest to the observation
    residual: float  # rad in [0, pi]: the rotation left over, which no angle about the axis explains
    nearest: tuple[float, float, float, float]  # the allowed quaternion (w, x, y, z) closest to q


def project_onto_axis(q, axis) -> AxisProjection:
    """Project a unit quaternion onto the rotations about `axis` (unit, same frame as q)."""
    q, a = check_quaternion(q), check_axis(axis)
    w, v = q[0], q[1:]
    s = float(v @ a)
    off = v - s * a  # the part of q orthogonal to span{(1,0), (0,a)}
    along = math.hypot(w, s)
    # q and -q are the same rotation: 2 atan2 spans (-2pi, 2pi], so wrap once.
    angle = wrap_angle(2.0 * math.atan2(s, w))
    # Geodesic distance from q to the plane's unit circle; atan2 keeps it exact near 0 and pi.
    residual = 2.0 * math.atan2(float(np.linalg.norm(off)), along)
    if along > 0:
        nearest = (w / along, *(s / along * a))
    else:  # a half turn about an axis perpendicular to a: every angle is equally far
        nearest = (1.0, 0.0, 0.0, 0.0)
    return AxisProjection(angle, residual, tuple(float(x) for x in nearest))
