"""Grasp points: gripper tool-frame poses fixed in a link's frame, listed in YAML.

Because a pose is stored in its link's frame it stays valid as the object moves.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

import numpy as np
import yaml
from pydantic import Field

from foldenv.core.loader import FORBID, ConfigError, Float, Name, Str, load, validate
from foldenv.core.transforms import pose_matrix  # noqa: F401  (grasps.pose_matrix, the old path)

__all__ = ["ConfigError", "GraspPoint", "grasp_entries", "load_grasps", "parse_grasps", "pose_matrix", "write_grasps"]


@dataclass(frozen=True)
class GraspPoint:
    id: str
    link: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]

    def pose(self) -> np.ndarray:
        """4x4 tool-frame pose in the link frame."""
        return pose_matrix(self.xyz, self.rpy)


Vector3 = Annotated[list[Float], Field(min_length=3, max_length=3)]


@dataclass(frozen=True)
class GraspEntry:
    """One grasp as written in a grasp file."""

    __pydantic_config__ = FORBID
    id: Name
    link: Name
    xyz: Vector3
    rpy: Vector3
    note: Str | None = None


@dataclass(frozen=True)
class GraspFile:
    __pydantic_config__ = FORBID
    grasps: Annotated[list[GraspEntry], Field(min_length=1)]
    object: Str | None = None  # what the list is for (a comment the loader keeps)


def load_grasps(path: str | Path, link_names: set[str] | frozenset[str],
                object_names: tuple[str, ...] = (), task: str = "") -> dict[str, GraspPoint]:
    """Read and validate a grasp list. Raises ConfigError naming the file and the entry.

    `object_names`: the names the file's `object:` may give (the object's URDF `<robot name>`, the
    task's name, as `foldenv grasps` wrote it before); its text before a " (" is the name, the rest a
    note (`folding_chair (robot on its left)`). A file naming another object is refused, naming
    `task` (the task file) too; a file without `object:` is not checked."""
    data = load(path, GraspFile)
    if object_names and data.object is not None:
        name = data.object.split(" (")[0].strip()
        if name not in object_names:
            raise ConfigError(f"{path}: object: {name!r} is not the object of {task or 'the task'} "
                              f"({object_names[0]!r}): a grasp list for another object")
    return _grasps(data, link_names, str(path))


def parse_grasps(entries, link_names: set[str] | frozenset[str], where: str) -> dict[str, GraspPoint]:
    """A grasp list given as data (a grasp file's `grasps:` entries, e.g. embedded in a plan),
    validated as a grasp file is. Raises ConfigError naming `where` and the entry."""
    return _grasps(validate(GraspFile, {"grasps": entries}, where), link_names, where)


def grasp_entries(grasps: dict[str, GraspPoint]) -> list[dict]:
    """Grasps as a grasp file's entries (JSON- and YAML-safe), the inverse of `parse_grasps`."""
    return [{"id": g.id, "link": g.link, "xyz": [float(v) for v in g.xyz], "rpy": [float(v) for v in g.rpy]}
            for g in grasps.values()]


def _grasps(data: GraspFile, link_names, path: str) -> dict[str, GraspPoint]:
    grasps: dict[str, GraspPoint] = {}
    for i, e in enumerate(data.grasps):
        where = f"{path}: grasps[{i}] (id {e.id!r})"
        if e.id in grasps:
            raise ConfigError(f"{where}: duplicate id")
        if e.link not in link_names:
            raise ConfigError(f"{where}: link: unknown link {e.link!r}; the object's links are {sorted(link_names)}")
        grasps[e.id] = GraspPoint(e.id, e.link, tuple(e.xyz), tuple(e.rpy))
    return grasps


def write_grasps(path: str | Path, grasps: list[tuple[GraspPoint, str]], object_name: str | None = None,
                 header: str = "") -> Path:
    """Write a grasp file that `load_grasps` (and a task's `object.grasps:`) reads back.

    `grasps`: each grasp with a note (kept in the file). `header`: comment lines for the top.
    """

    path = Path(path)
    lines = [f"# {h}" for h in header.splitlines()]
    if object_name:
        lines.append(f"object: {yaml.safe_dump(object_name, default_style=None).splitlines()[0]}")
    lines.append("grasps:")
    for g, note in grasps:
        entry = grasp_entries({g.id: g})[0]
        if note:
            entry["note"] = note
        lines.append("  - " + yaml.safe_dump(entry, default_flow_style=True, sort_keys=False, width=10**6).strip())
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path
