"""Where to stand: the planner chooses the robot's base placement when the task gives none.

Inverse reachability, as in the classical base-placement work: candidate base poses (x, y,
yaw) are drawn in the task's region (by default around the grasps the plan may need), each
scored by how many of those grasp poses, at the object's start and goal configurations, fall
in a reached cell of an arm's reachability map (foldenv.model.reach_map) once moved into the
candidate's base frame. The best are checked for a collision of the robot at home with the
object (it must not stand inside it), the best collision-free few confirmed with the real IK,
and the one whose arms reach the most grasp poses is the placement.

The work is bounded: at most MAX_CANDIDATES map scores (cheap array lookups), MAX_COLLISION_CHECKS
collision checks and CONFIRM IK confirmations (2 x grasps x arms solves each). Every draw
comes from the task's seed, so the choice is the same on every run and machine.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from foldenv.core.loader import ConfigError
from foldenv.model.kinematics import arm_kinematics
from foldenv.model.reach_map import reach_map
from foldenv.model.robot import BaseRegion, RobotPose, base_transform
from foldenv.model.rules import links_to_hold
from foldenv.model.task import Scene, Task
from foldenv.sim.world import World
from planners.ik import IKSettings, solve_ik

__all__ = ["CONFIRM", "MAX_CANDIDATES", "PlacementChoice", "choose_base"]

MAX_CANDIDATES = 2048  # map-scored candidates: half drawn over the region, half about the best of those
SEEDS = 16  # collision-free candidates of the first half the second half is drawn about
MAX_COLLISION_CHECKS = 256  # per stage: candidates checked for a collision at home, best first
CONFIRM = 8  # collision-free candidates confirmed with the real IK
LOCAL = (0.1, 0.1, 0.25)  # m, m, rad: the spread of the second half's draws about a seed
DIGITS = 4  # a chosen pose is rounded to 0.1 mm / 0.1 mrad: the same numbers on any machine
SALT = 0x62617365  # "base": the chooser's stream of the task's seed


@dataclass(frozen=True)
class PlacementChoice:
    """The chosen placement and what it rests on."""

    x: float
    y: float
    yaw: float
    reached: int  # grasp poses (grasp at the start or goal configuration) some arm's IK reaches there
    needed: int  # the grasp poses the plan may need: grasps on links a fold needs held, at start and goal
    candidates: int  # map-scored
    collision_checked: int
    confirmed: int  # IK-confirmed
    wall_s: float

    def line(self) -> str:
        return (f"base: chose x={self.x:.3f} y={self.y:.3f} yaw={self.yaw:.3f} ({self.reached} of {self.needed} "
                f"grasp poses reached; {self.candidates} candidates, {self.confirmed} confirmed by IK, "
                f"{self.wall_s:.1f} s)")

    def as_dict(self) -> dict:
        return dict(self.__dict__, wall_s=round(self.wall_s, 3))


def needed_grasps(task: Task) -> list[str]:
    """The grasps the plan may need: on a link some joint's rule needs held."""
    grasps = task.scene.grasps
    links = links_to_hold(task.scene.articulated.joints)
    return [g for g in sorted(grasps) if grasps[g].link in links] or sorted(grasps)


def configurations(task: Task) -> list[tuple[float, ...]]:
    """The object configurations the plan passes, as far as known before the search: the start,
    the goal, and each joint at its fold stops between its start and goal values (every
    `fold_step`) with the other joints at their start values, then at their goal values."""
    start, goal = np.array(task.start), np.array(task.goal)
    out = [tuple(start), tuple(goal)]
    for j, step in enumerate(task.fold_steps()):
        span = goal[j] - start[j]
        for k in range(1, int(math.ceil(abs(span) / step - 1e-9))):
            for rest in (start, goal):
                q = rest.copy()
                q[j] = start[j] + math.copysign(k * step, span)
                out.append(tuple(q))
    return list(dict.fromkeys(out))


def grasp_poses(task: Task, ids: list[str], configs: list) -> np.ndarray:
    """World poses (configs x grasps, 4, 4) of the grasps, configuration by configuration."""
    obj, grasps = task.scene.articulated, task.scene.grasps
    return np.array([obj.link_pose(q, grasps[g].link) @ grasps[g].pose() for q in configs for g in ids])


def _bounds(region: BaseRegion, targets: np.ndarray, reach: float) -> np.ndarray:
    """(3, 2) lo/hi of x, y, yaw: the region's, a missing x or y the grasps' extent widened by
    the arms' reach, a missing yaw a whole turn."""
    xy = targets[:, :2, 3]
    out = []
    for k, r in enumerate((region.x, region.y)):
        out.append(r if r is not None else (xy[:, k].min() - reach, xy[:, k].max() + reach))
    out.append(region.yaw if region.yaw is not None else (-math.pi, math.pi))
    return np.array(out, float)


def _draw(rng: np.random.Generator, lo: np.ndarray, hi: np.ndarray, n: int) -> np.ndarray:
    return np.round(rng.uniform(lo, hi, size=(n, 3)), DIGITS)


def _map_scores(maps: dict, pose: RobotPose, candidates: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Per candidate and arm, which targets its map reaches: bool (candidates, arms, targets)."""
    base = np.array([base_transform(x, y, yaw) for x, y, yaw in candidates])
    base[:, 2, 3] = pose.model.base_height
    local = np.linalg.inv(base)[:, None] @ targets[None]  # (candidates, targets, 4, 4) in each base frame
    return np.stack([m.reached(local) for m in maps.values()], axis=1)


def _rank(hits: np.ndarray) -> np.ndarray:
    """Candidates best first: most targets some arm reaches, then most (arm, target) pairs,
    then the earlier drawn (a stable order: the same ranking on any machine)."""
    any_arm, pairs = hits.any(axis=1).sum(axis=1), hits.sum(axis=(1, 2))
    return np.lexsort((np.arange(len(hits)), -pairs, -any_arm))


def _confirm(world: World, pose: RobotPose, c, targets: np.ndarray, ids: list[str], configs: list,
             rng) -> tuple[int, int]:
    """The real check of candidate c: per target, an arm whose IK reaches it with the robot clear
    of the object (the gripper holding that grasp, the other arm at home). Returns the targets
    some arm reaches and the (arm, target) pairs."""
    model = pose.model
    p = replace(pose, x=float(c[0]), y=float(c[1]), yaw=float(c[2]))
    T = p.transform()
    n = len(ids)
    ok = np.zeros((len(model.arm_names), len(targets)), bool)
    with world.base_at(T), world.saved():
        for a, arm in enumerate(model.arm_names):
            kin = arm_kinematics(model, arm, p)
            for j, target in enumerate(targets):
                q = solve_ik(kin, target, None, rng, IKSettings())
                if q is None:
                    continue
                world.set_robot(model.home_q())
                world.set_object(configs[j // n])
                world.set_arm(arm, q)
                world.set_grasped({arm: ids[j % n]})
                ok[a, j] = world.collision() is None
    return int(ok.any(axis=0).sum()), int(ok.sum())


def choose_base(task: Task) -> tuple[Task, PlacementChoice]:
    """The task with its base placed where the arms reach the most of the grasps the plan may
    need (and its region dropped: downstream, the robot is placed), and the choice.

    ConfigError (naming the task and robot.base) when no candidate is free of the object."""
    t0 = time.monotonic()
    region = task.base_region or BaseRegion()
    scene, pose, model = task.scene, task.scene.robot, task.scene.robot_model
    maps = {arm: reach_map(model, arm, pose.joints) for arm in model.arm_names}
    ids, configs = needed_grasps(task), configurations(task)
    targets = grasp_poses(task, ids, configs)
    reach = max(m.horizontal_reach for m in maps.values())
    bounds = _bounds(region, targets, reach)
    lo, hi = bounds[:, 0], bounds[:, 1]
    rng = np.random.default_rng([task.budget.seed, SALT])
    fixed = bool(np.all(hi - lo <= 0))
    collision_checked = 0

    with World(scene) as world:
        def free(c) -> bool:
            nonlocal collision_checked
            collision_checked += 1
            T = base_transform(*c)
            T[2, 3] = model.base_height
            with world.base_at(T), world.saved():
                world.set_robot(model.home_q())
                world.set_grasped({})
                for q in configs:
                    world.set_object(q)
                    if world.collision() is not None:
                        return False
            return True

        def best_free(cands, hits, k) -> list[int]:
            out = []
            for i in _rank(hits)[:MAX_COLLISION_CHECKS]:
                if free(cands[i]):
                    out.append(int(i))
                    if len(out) == k:
                        break
            return out

        if fixed:
            cands = lo[None].copy()
        else:
            first = _draw(rng, lo, hi, MAX_CANDIDATES // 2)
            seeds = best_free(first, _map_scores(maps, pose, first, targets), SEEDS) or list(range(SEEDS))
            spread = np.minimum(np.array(LOCAL), (hi - lo) / 2)
            per = (MAX_CANDIDATES - len(first)) // len(seeds)
            near = [np.clip(np.round(first[i] + rng.uniform(-spread, spread, size=(per, 3)), DIGITS), lo, hi)
                    for i in seeds]
            cands = np.concatenate([first, *near])
        hits = _map_scores(maps, pose, cands, targets)
        chosen = best_free(cands, hits, CONFIRM)
        if not chosen:
            what = "robot.base" if task.base_region is not None and task.base_region != BaseRegion() else \
                "robot.base (left out)"
            raise ConfigError(f"{task.source}: {what}: no placement of the {model.name} in the region "
                              f"x {bounds[0, 0]:.2f}..{bounds[0, 1]:.2f}, y {bounds[1, 0]:.2f}..{bounds[1, 1]:.2f}, "
                              f"yaw {bounds[2, 0]:.2f}..{bounds[2, 1]:.2f} stands clear of the object "
                              f"({collision_checked} candidates checked)")
        scores = {i: _confirm(world, pose, cands[i], targets, ids, configs,
                              np.random.default_rng([task.budget.seed, SALT, i])) for i in chosen}
    best = max(chosen, key=lambda i: (*scores[i], -chosen.index(i)))
    x, y, yaw = (float(v) for v in cands[best])
    placed = replace(pose, x=x, y=y, yaw=yaw)
    # The grasps scored (a generated list stays the one generated for the task as loaded).
    task = replace(task, scene=Scene(scene.object, placed).with_grasps(scene.grasps), base_region=None)
    return task, PlacementChoice(x, y, yaw, scores[best][0], len(targets), len(cands), collision_checked, len(chosen),
                                 time.monotonic() - t0)
