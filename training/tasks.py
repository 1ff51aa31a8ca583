"""Task distributions for training and evaluation: robot placements, start/goal, object variants.

Tasks are drawn from continuous ranges with a seeded generator, so a held-out suite drawn
with other seeds shares no task with training. A suite is written out as a task list
(the task-file schema) so evaluation does not depend on this code staying the same.

Nothing here names an object's parts: start/goal pairs are the object's named
configurations or joint values given in the config, and the generated chair's dimensions
(and its own training problems, `foldenv.model.chair.TRAINING_PROBLEMS`) apply only to a task whose
object is the generated chair.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Annotated

import numpy as np
import yaml
from pydantic import AfterValidator

from foldenv.core.assets import DATA_ROOT
from foldenv.core.loader import FORBID, Bool, Float
from foldenv.model.chair import TRAINING_PROBLEMS
from foldenv.model.task import JointValues, Task, load_task


def _ordered(r: tuple[float, float]) -> tuple[float, float]:
    if r[0] > r[1]:
        raise ValueError(f"must be [low, high] with low <= high, got {list(r)}")
    return r


Range = Annotated[tuple[Float, Float], AfterValidator(_ordered)]


@dataclass(frozen=True)
class TaskRanges:
    """Ranges (low, high) to draw from; a missing range keeps the base task's value."""

    __pydantic_config__ = FORBID
    # The generated chair's dimensions (ignored for an object from a URDF file).
    seat_height: Range = (0.43, 0.47)
    rear_hinge_height: Range = (0.41, 0.43)
    rear_leg_spread: Range = (0.38, 0.42)
    base_dx: Range = (-0.04, 0.04)
    base_dy: Range = (-0.03, 0.03)
    base_dyaw: Range = (-0.06, 0.06)
    torso: Range = (0.13, 0.17)  # the robot file's torso joint, about the task's own (shifted by the range's middle)
    torso_over_limits: Bool = False  # instead: the torso drawn uniformly over its joint's URDF limits
    # (start, goal) pairs: a named configuration, or {joint: value} (others 0), clipped to limits.
    # Empty: the object's own (the chair's TRAINING_PROBLEMS), else `default_problems`.
    problems: tuple[tuple[JointValues, JointValues], ...] = ()


def default_problems(task: Task) -> tuple:
    """Start/goal pairs for any object: the task's own both ways, and each joint alone moved from
    the start halfway to its goal value (a partial task)."""
    obj = task.scene.articulated
    start, goal = obj.as_dict(task.start), obj.as_dict(task.goal)
    out = [(start, goal), (start, goal), (goal, start)]
    for name in obj.joint_names:
        if abs(goal[name] - start[name]) > 1e-6:
            out.append((start, {**start, name: round((start[name] + goal[name]) / 2, 4)}))
    return tuple(out)


def problems_for(task: Task, ranges: TaskRanges) -> tuple:
    if ranges.problems:
        return ranges.problems
    return TRAINING_PROBLEMS if task.scene.object.urdf_file is None else default_problems(task)


def _joint_values(task: Task, spec) -> tuple[float, ...]:
    """A named configuration of the task's object, or {joint: value} (others 0), within limits."""
    obj = task.scene.articulated
    if isinstance(spec, str):
        return obj.values(spec)
    values = {k: float(v) for k, v in spec.items()}
    obj.values({k: 0.0 for k in values})  # unknown joint names fail here, by name
    return obj.values({j.name: min(max(values.get(j.name, 0.0), j.lower), j.upper) for j in obj.joints})


def draw_task(base: Task, ranges: TaskRanges, rng: np.random.Generator, name: str) -> Task:
    def u(r):
        return float(rng.uniform(*r))

    spec = base.scene.object
    if spec.urdf_file is None:  # the generated chair: its dimensions vary too
        spec = replace(spec, dims=replace(spec.dims, seat_height=round(u(ranges.seat_height), 4),
                                          rear_hinge_height=round(u(ranges.rear_hinge_height), 4),
                                          rear_leg_spread=round(u(ranges.rear_leg_spread), 4)))
    r = base.scene.robot
    robot = replace(r, x=round(r.x + u(ranges.base_dx), 4), y=round(r.y + u(ranges.base_dy), 4),
                    yaw=round(r.yaw + u(ranges.base_dyaw), 4))
    model = base.scene.robot_model
    # One draw whether or not the robot has a torso, so the same draws follow.
    if ranges.torso_over_limits and model.torso_joint is not None:
        limits = model.urdf_joints[model.torso_joint]
        torso = u((limits.lower, limits.upper))
    else:
        shift = u(ranges.torso) - sum(ranges.torso) / 2
        torso = model.locked_values(r)[model.torso_joint] + shift if model.torso_joint is not None else None
    if torso is not None:
        robot = robot.with_joints(**{model.torso_joint: round(torso, 4)})
    scene = replace(base.scene, object=spec, robot=robot)
    task = replace(base, scene=scene, name=name, source=name, source_sha256=None)  # not the base file's task
    problems = problems_for(base, ranges)
    start_spec, goal_spec = problems[int(rng.integers(len(problems)))]
    return replace(task, start=_joint_values(task, start_spec), goal=_joint_values(task, goal_spec))


def draw_tasks(n: int, seed: int, ranges: TaskRanges = TaskRanges(), base: Task | None = None,
               prefix: str = "task") -> list[Task]:
    base = base or load_task()
    rng = np.random.default_rng(seed)
    return [draw_task(base, ranges, rng, f"{prefix}_{seed}_{i:03d}") for i in range(n)]


def task_document(task: Task) -> dict:
    """The task as a task-file mapping, its files inside the repository named relative to it
    (so the same document loads in another checkout, on another machine of a cluster)."""
    d = task.to_dict()
    for section, key in (("object", "grasps"), ("object", "urdf"), ("robot", "file")):
        p = d[section][key]
        if p and Path(p).is_absolute() and DATA_ROOT in Path(p).parents:
            d[section][key] = str(Path(p).relative_to(DATA_ROOT))
    return d


def family(task: Task) -> str:
    """The task's object family: its URDF's robot name (the generated chair's is folding_chair,
    whatever its dimensions or the side the robot stands at)."""
    return ET.fromstring(task.scene.object.urdf_text()).get("name") or "unnamed"


def write_suite(tasks: list[Task], path: Path, comment: str = "") -> None:
    """Write tasks as a suite file; paths inside the repository are written relative to it."""
    docs = [task_document(t) for t in tasks]
    path.parent.mkdir(parents=True, exist_ok=True)
    head = "".join(f"# {line}\n" for line in comment.splitlines())
    path.write_text(head + yaml.safe_dump({"tasks": docs}, sort_keys=False))
