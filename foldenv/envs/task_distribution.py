"""The tasks an environment draws from: task files or names resolved, and a seeded distribution
over scene variants (base jitter, object variants, start and goal steps) on reset."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from foldenv.core.assets import CONFIG_DIR
from foldenv.core.loader import FORBID, ConfigError, NonNegativeFloat, non_negative_int, read_yaml, validate
from foldenv.model.task import Task, chair_dims, load_task, load_tasks, start_is_goal

DEFAULT_MAX_EPISODE_STEPS = 60
MASK_KINDS = ("reachable", "legal")


# Tasks -------------------------------------------------------------------------------
def resolve_tasks(spec: str | Path | Task | Sequence[str | Path | Task]) -> list[Task]:
    """Tasks from a task file, a task-suite file (a YAML list), a config name, or a list of those.

    A config name is a file of configs/tasks/ without its suffix: "fold_chair".
    """
    if isinstance(spec, (str, Path, Task)):
        spec = [spec]
    out: list[Task] = []
    for item in spec:
        if isinstance(item, Task):
            out.append(item)
            continue
        path = Path(item)
        if not path.is_file():
            named = CONFIG_DIR / "tasks" / f"{item}.yaml"
            if not named.is_file():
                known = sorted(p.stem for p in (CONFIG_DIR / "tasks").glob("*.yaml"))
                raise ConfigError(f"task {item!r}: no such file, nor a config name (known: {known})")
            path = named
        data = read_yaml(path)
        suite = isinstance(data, list) or (isinstance(data, dict) and "tasks" in data)
        out += load_tasks(path) if suite else [load_task(path)]
    if not out:
        raise ConfigError("no tasks given")
    return out


def _named_as(task: Task, values: tuple[float, ...]) -> str | None:
    """Which named configuration of the task's object `values` is, if any."""
    for name, q in task.scene.articulated.named.items():
        if np.allclose(q, values, atol=1e-6):
            return name
    return None


MAX_SHIFT = 1000


@dataclass(frozen=True)
class DistributionOptions:
    """The variations a TaskDistribution draws (see its docstring), checked like a config file."""

    __pydantic_config__ = FORBID
    # Lattice steps a start or goal may move (a range of 2n + 1 shifts is listed): a fold is 10-20.
    start_steps: non_negative_int(MAX_SHIFT) = 0
    goal_steps: non_negative_int(MAX_SHIFT) = 0
    base_jitter: tuple[NonNegativeFloat, NonNegativeFloat, NonNegativeFloat] | None = None  # dx, dy, dyaw
    chair_variants: tuple[dict, ...] = ()


class TaskDistribution:
    """Tasks to draw episodes from: a list of base tasks and optional variations of each.

    - `start_steps` / `goal_steps`: each object joint's start (goal) value moves by a
      whole number of fold steps drawn uniformly from [-n, n] among those inside its
      limits, so starts stay on the task's lattice; a draw with start == goal is redrawn;
    - `base_jitter` (dx, dy, dyaw): the robot's base moves by one of {-d, 0, +d} per
      component (a finite set of scenes, so cached transitions are reused across episodes);
    - `chair_variants`: a list of ChairDims overrides ({"seat_depth": 0.38}); one is drawn
      per episode. A start or goal given by name ("unfolded", "folded") follows the
      variant's own configuration of that name.

    All tasks must share the object's joint names and grasp ids, and the robot's arms and
    joints (the action and observation spaces).
    Every draw comes from the `np_random` passed to `sample`.
    """

    def __init__(self, tasks: str | Path | Task | Sequence[str | Path | Task] = "fold_chair",
                 start_steps: int = 0, goal_steps: int = 0,
                 base_jitter: Sequence[float] | None = None,
                 chair_variants: Sequence[dict] | None = None):
        self.tasks = resolve_tasks(tasks)
        opts = validate(DistributionOptions, {"start_steps": start_steps, "goal_steps": goal_steps,
                                              "base_jitter": base_jitter, "chair_variants": chair_variants or ()},
                        "FoldChairEnv")
        self.start_steps, self.goal_steps, self.base_jitter = opts.start_steps, opts.goal_steps, opts.base_jitter
        self.chair_variants = [dict(v) for v in opts.chair_variants]
        first = self.tasks[0]
        self.joint_names = list(first.scene.articulated.joint_names)
        self.grasp_ids = list(first.scene.grasps)
        self.robot = first.scene.robot_model
        for t in self.tasks:
            r = t.scene.robot_model
            if (r.arm_names, r.joint_names) != (self.robot.arm_names, self.robot.joint_names):
                raise ConfigError(f"{t.source}: robot {r.name}'s arms {r.arm_names} differ from {first.source}'s "
                                  f"{self.robot.arm_names}: one environment needs one action space")
            if list(t.scene.articulated.joint_names) != self.joint_names:
                raise ConfigError(f"{t.source}: object joints {t.scene.articulated.joint_names} differ from "
                                  f"{first.source}'s {self.joint_names}: one environment needs one action space")
            if list(t.scene.grasps) != self.grasp_ids:
                raise ConfigError(f"{t.source}: its grasp list differs from {first.source}'s")
            if self.chair_variants and t.scene.object.urdf_file is not None:
                raise ConfigError(f"{t.source}: chair_variants need a chair built from dims, not object.urdf")
        for i, v in enumerate(self.chair_variants):
            chair_dims({**first.scene.object.dims.to_dict(), **v}, "FoldChairEnv", ("chair_variants", i))
        self._memo: dict[tuple, Task] = {}
        if not self.start_steps and not self.goal_steps:
            for t in self.tasks:
                if start_is_goal(t.start, t.goal):
                    raise ConfigError(f"{t.source}: start equals goal: an episode would begin at its end")

    def _scene_variant(self, i: int, variant: int | None, jitter: tuple[int, int, int]) -> Task:
        """Base task i with a chair variant and a base offset; memoized so scenes are reused."""
        key = (i, variant, jitter)
        if key in self._memo:
            return self._memo[key]
        task = self.tasks[i]
        scene = task.scene
        if variant is not None:
            dims = replace(scene.object.dims, **{k: float(v) for k, v in self.chair_variants[variant].items()})
            scene = replace(scene, object=replace(scene.object, dims=dims))
        if any(jitter):
            dx, dy, dyaw = (k * d for k, d in zip(jitter, self.base_jitter))
            r = scene.robot
            scene = replace(scene, robot=replace(r, x=r.x + dx, y=r.y + dy, yaw=r.yaw + dyaw))
        if scene is not task.scene:
            start, goal = task.start, task.goal
            if variant is not None:
                obj = scene.articulated
                lo, hi = obj.lower, obj.upper
                sn, gn = _named_as(task, start), _named_as(task, goal)
                start = obj.named[sn] if sn in obj.named else tuple(np.clip(start, lo, hi))
                goal = obj.named[gn] if gn in obj.named else tuple(np.clip(goal, lo, hi))
            task = replace(task, scene=scene, start=tuple(start), goal=tuple(goal),
                           name=f"{task.name}[chair={variant},base={jitter}]")
        self._memo[key] = task
        return task

    @staticmethod
    def _shift(values, n: int, steps, lower, upper, rng: np.random.Generator) -> tuple[float, ...]:
        out = []
        for v, step, lo, hi in zip(values, steps, lower, upper):
            ks = [k for k in range(-n, n + 1) if lo - 1e-9 <= v + k * step <= hi + 1e-9]
            k = ks[int(rng.integers(len(ks)))] if len(ks) > 1 else 0
            out.append(float(min(max(v + k * step, lo), hi)))
        return tuple(out)

    def sample(self, np_random: np.random.Generator) -> Task:
        i = int(np_random.integers(len(self.tasks))) if len(self.tasks) > 1 else 0
        variant = int(np_random.integers(len(self.chair_variants))) if self.chair_variants else None
        jitter = tuple(int(k) for k in np_random.integers(-1, 2, size=3)) if self.base_jitter else (0, 0, 0)
        task = self._scene_variant(i, variant, jitter)
        if not self.start_steps and not self.goal_steps:
            return task
        obj, steps = task.scene.articulated, task.fold_steps()  # per joint (rad or m)
        for _ in range(100):
            start = self._shift(task.start, self.start_steps, steps, obj.lower, obj.upper, np_random)
            goal = self._shift(task.goal, self.goal_steps, steps, obj.lower, obj.upper, np_random)
            if not np.allclose(start, goal, atol=1e-3):
                return replace(task, start=start, goal=goal)
        raise ConfigError(f"{task.source}: could not draw a start different from the goal")


def render_modes() -> list[str]:
    """The render modes this machine can show: 'human' (pybullet's GUI) needs a display."""
    return ["human", "rgb_array"] if os.environ.get("DISPLAY") else ["rgb_array"]
