"""Grasp points: gripper tool-frame poses fixed in a link's frame, listed in YAML.

Because a pose is stored in its link's frame it stays valid as the object moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml


class ConfigError(ValueError):
    """A config file is wrong; the message names the file and the field."""


@dataclass(frozen=True)
class GraspPoint:
    id: str
    link: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]

    def pose(self) -> np.ndarray:
        """4x4 tool-frame pose in the link frame."""
        return pose_matrix(self.xyz, self.rpy)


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


def _vector(entry: dict, key: str, where: str) -> tuple[float, float, float]:
    value = entry.get(key)
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise ConfigError(f"{where}: '{key}' must be a list of 3 numbers, got {value!r}")
    try:
        out = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ConfigError(f"{where}: '{key}' must be a list of 3 numbers, got {value!r}") from None
    if not all(math.isfinite(v) for v in out):
        raise ConfigError(f"{where}: '{key}' has a non-finite number: {value!r}")
    return out  # type: ignore[return-value]


def load_grasps(path: str | Path, link_names: set[str] | frozenset[str]) -> dict[str, GraspPoint]:
    """Read and validate a grasp list. Raises ConfigError naming the file and the entry."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"grasp list not found: {path}")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({exc})") from None
    entries = data.get("grasps") if isinstance(data, dict) else None
    if not isinstance(entries, list) or not entries:
        raise ConfigError(f"{path}: expected a non-empty list under 'grasps'")
    grasps: dict[str, GraspPoint] = {}
    for i, entry in enumerate(entries):
        where = f"{path}: grasps[{i}]"
        if not isinstance(entry, dict):
            raise ConfigError(f"{where}: expected a mapping with id, link, xyz, rpy")
        gid = entry.get("id")
        if not isinstance(gid, str) or not gid:
            raise ConfigError(f"{where}: 'id' must be a non-empty string")
        where = f"{path}: grasp '{gid}'"
        unknown = sorted(set(entry) - {"id", "link", "xyz", "rpy", "note"})
        if unknown:
            raise ConfigError(f"{where}: unknown field(s) {unknown}")
        if gid in grasps:
            raise ConfigError(f"{where}: duplicate id")
        link = entry.get("link")
        if link not in link_names:
            raise ConfigError(f"{where}: unknown link {link!r}; the object's links are {sorted(link_names)}")
        grasps[gid] = GraspPoint(gid, link, _vector(entry, "xyz", where), _vector(entry, "rpy", where))
    return grasps
