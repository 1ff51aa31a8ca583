"""Task files: the object, the robot's placement, start and goal, and the planner budget.

One schema serves `foldenv plan`, the environment and `foldenv eval` (a list of tasks).
Every file is validated into typed objects on load; errors name the file and the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any

import yaml

from foldenv.articulated import ArticulatedObject
from foldenv.assets import CONFIG_DIR, REPO_ROOT
from foldenv.chair import ChairDims, chair_urdf, named_configurations
from foldenv.grasps import ConfigError, GraspPoint, load_grasps
from foldenv.robot import RobotPose

DEFAULT_TASK = CONFIG_DIR / "tasks" / "fold_chair.yaml"
DEFAULT_GRASPS = CONFIG_DIR / "grasps" / "folding_chair.yaml"


@dataclass(frozen=True)
class PlannerBudget:
    time_limit: float = 120.0  # s
    max_expansions: int = 5000
    seed: int = 0
    fold_step: float = 0.5  # rad between object values a fold may stop at
    samples_per_intersection: int = 1
    arm_time_limit: float = 1.0  # s per OMPL query


@dataclass(frozen=True)
class ObjectSpec:
    grasps_file: Path
    dims: ChairDims = ChairDims()
    urdf_file: Path | None = None  # None: the chair built from `dims`
    named: dict = field(default_factory=dict, hash=False, compare=False)

    def urdf_text(self) -> str:
        if self.urdf_file is None:
            return chair_urdf(self.dims)
        return self.urdf_file.read_text()


@dataclass(frozen=True)
class Scene:
    """What the world is made of: the object, its grasp points and where the robot stands."""

    object: ObjectSpec
    robot: RobotPose = RobotPose()

    def robot_base_position(self) -> list[float]:
        return [self.robot.x, self.robot.y, 0.0]

    def robot_base_orientation(self) -> list[float]:
        return [0.0, 0.0, math.sin(self.robot.yaw / 2), math.cos(self.robot.yaw / 2)]

    @cached_property
    def articulated(self) -> ArticulatedObject:
        named = named_configurations(self.object.dims) if self.object.urdf_file is None else {}
        named.update(self.object.named)
        return ArticulatedObject(self.object.urdf_text(), named)

    @cached_property
    def grasps(self) -> dict[str, GraspPoint]:
        return load_grasps(self.object.grasps_file, self.articulated.link_names)


@dataclass(frozen=True)
class Task:
    name: str
    scene: Scene
    start: tuple[float, ...]
    goal: tuple[float, ...]
    budget: PlannerBudget = PlannerBudget()
    source: str = "<memory>"

    def with_seed(self, seed: int) -> "Task":
        return replace(self, budget=replace(self.budget, seed=seed))

    def to_dict(self) -> dict[str, Any]:
        obj = self.scene.articulated
        spec = self.scene.object
        return {
            "name": self.name,
            "object": {
                "grasps": str(spec.grasps_file),
                "urdf": None if spec.urdf_file is None else str(spec.urdf_file),
                "dims": spec.dims.to_dict(),
            },
            "robot": {"base": {"x": self.scene.robot.x, "y": self.scene.robot.y, "yaw": self.scene.robot.yaw},
                      "torso": self.scene.robot.torso},
            "start": obj.as_dict(self.start),
            "goal": obj.as_dict(self.goal),
            "planner": self.budget.__dict__.copy(),
        }


def _resolve(path: str, base: Path) -> Path:
    p = Path(path)
    if p.is_absolute():
        return p
    for root in (base, REPO_ROOT):
        if (root / p).exists():
            return root / p
    return REPO_ROOT / p


def _section(data: dict, key: str, where: str, allowed: set[str]) -> dict:
    value = data.get(key) or {}
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: '{key}' must be a mapping")
    unknown = sorted(set(value) - allowed)
    if unknown:
        raise ConfigError(f"{where}: unknown field(s) {unknown} in '{key}'; allowed: {sorted(allowed)}")
    return value


def _number(value, where: str) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{where} must be a number, got {value!r}") from None
    if not math.isfinite(out):
        raise ConfigError(f"{where} must be finite, got {value!r}")
    return out


def task_from_dict(data: dict, where: str = "<task>", base: Path = REPO_ROOT) -> Task:
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: a task must be a mapping")
    unknown = sorted(set(data) - {"name", "object", "robot", "start", "goal", "planner"})
    if unknown:
        raise ConfigError(f"{where}: unknown field(s) {unknown}")
    o = _section(data, "object", where, {"grasps", "urdf", "dims", "named"})
    urdf = None
    if o.get("urdf"):
        urdf = _resolve(o["urdf"], base)
        if not urdf.is_file():
            raise ConfigError(f"{where}: object.urdf: file not found: {urdf}")
    grasps = _resolve(o.get("grasps") or str(DEFAULT_GRASPS), base)
    if not grasps.is_file():
        raise ConfigError(f"{where}: object.grasps: file not found: {grasps}")
    try:
        dims = ChairDims.from_dict(o.get("dims"), f"{where}: object.dims")
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    spec = ObjectSpec(grasps, dims, urdf, dict(o.get("named") or {}))

    r = _section(data, "robot", where, {"base", "torso"})
    b = r.get("base") or {}
    if not isinstance(b, dict) or set(b) - {"x", "y", "yaw"}:
        raise ConfigError(f"{where}: robot.base must be a mapping with x, y, yaw")
    default = RobotPose()
    pose = RobotPose(
        _number(b.get("x", default.x), f"{where}: robot.base.x"),
        _number(b.get("y", default.y), f"{where}: robot.base.y"),
        _number(b.get("yaw", default.yaw), f"{where}: robot.base.yaw"),
        _number(r.get("torso", default.torso), f"{where}: robot.torso"),
    )
    if not 0.0 <= pose.torso <= 0.31:
        raise ConfigError(f"{where}: robot.torso={pose.torso} is outside the PR2's torso range [0, 0.31]")
    scene = Scene(spec, pose)
    try:
        obj = scene.articulated
    except ValueError as exc:
        raise ConfigError(f"{where}: object: {exc}") from None
    try:
        scene.grasps  # validate now, not mid-search
        start = obj.values(data.get("start", "unfolded"), f"{where}: start")
        goal = obj.values(data.get("goal", "folded"), f"{where}: goal")
    except ValueError as exc:
        raise ConfigError(str(exc)) from None

    p = _section(data, "planner", where, set(PlannerBudget.__dataclass_fields__))
    kw = {}
    for k, v in p.items():
        kind = PlannerBudget.__dataclass_fields__[k].type
        kw[k] = int(_number(v, f"{where}: planner.{k}")) if kind == "int" else _number(v, f"{where}: planner.{k}")
    budget = PlannerBudget(**kw)
    return Task(str(data.get("name", Path(where).stem)), scene, start, goal, budget, where)


def _read_yaml(path: Path) -> Any:
    if not path.is_file():
        raise ConfigError(f"file not found: {path}")
    try:
        return yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({exc})") from None


def load_task(path: str | Path = DEFAULT_TASK) -> Task:
    path = Path(path)
    return task_from_dict(_read_yaml(path), str(path), path.parent)


def load_tasks(path: str | Path) -> list[Task]:
    """A task suite: a YAML list of tasks (or a mapping with a 'tasks' list)."""
    path = Path(path)
    data = _read_yaml(path)
    if isinstance(data, dict):
        data = data.get("tasks")
    if not isinstance(data, list) or not data:
        raise ConfigError(f"{path}: expected a non-empty list of tasks")
    return [task_from_dict(t, f"{path}: tasks[{i}]", path.parent) for i, t in enumerate(data)]
