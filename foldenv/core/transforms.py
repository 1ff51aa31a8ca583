"""Poses and rotations in one convention, for every layer.

- A pose is a 4x4 homogeneous transform (numpy), `T_a_b` mapping points of frame b into a.
- A quaternion at a pybullet call is (x, y, z, w), as pybullet takes and returns it
  (`bullet_pose`); everywhere else (perception, marker files) it is (w, x, y, z), scalar first,
  unit norm.
- Euler angles are URDF roll-pitch-yaw: R = Rz(yaw) @ Ry(pitch) @ Rx(roll) (fixed axes x, y, z).
"""

from __future__ import annotations

import numpy as np

from foldenv.core.bullet import pybullet as p


def bullet_pose(pos, orn_xyzw) -> np.ndarray:
    """4x4 transform from a pybullet position and (x, y, z, w) quaternion."""
    T = np.eye(4)
    T[:3, :3] = np.array(p.getMatrixFromQuaternion(orn_xyzw)).reshape(3, 3)
    T[:3, 3] = pos
    return T
