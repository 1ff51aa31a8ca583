"""Replay a plan independently of the planner and check every physical rule.

Densely interpolated collision checks, held grasps kept (gripper within 5 mm and 2
degrees of its grasp point), joint limits, the object moving only when held on both
links of the moving joint, the chair's base (back frame and front legs) staying on the
ground, and each step starting where the last one ended.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from foldenv.config import task_from_dict
from foldenv.robot import ARMS, ArmKinematics
from foldenv.world import World

POS_TOL = 0.005  # m
ROT_TOL = math.radians(2.0)
DENSE_STEP = 0.005  # rad between replayed states
CONTINUITY_TOL = 1e-6


@dataclass(frozen=True)
class Violation:
    step: int
    what: str

    def __str__(self) -> str:
        return f"step {self.step}: {self.what}"


def _rot_err(a: np.ndarray, b: np.ndarray) -> float:
    c = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1) / 2
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def _dense(wps: list[np.ndarray], step: float) -> list[np.ndarray]:
    out = [wps[0]]
    for a, b in zip(wps, wps[1:]):
        n = max(1, int(np.ceil(np.abs(b - a).max() / step)))
        out += [a + (b - a) * (k / n) for k in range(1, n + 1)]
    return out


def validate_plan(doc: dict, world: World | None = None) -> list[Violation]:
    """All violations found (empty when the plan is valid); stops at the first broken step."""
    task = task_from_dict(doc["task"], "plan.json: task")
    obj = task.scene.articulated
    if doc["object_joints"] != obj.joint_names:
        return [Violation(-1, f"object joints {doc['object_joints']} do not match the task's {obj.joint_names}")]
    own = world is None
    world = world or World(task.scene)
    arms = {arm: ArmKinematics(arm, task.scene.robot) for arm in ARMS}
    grasps = task.scene.grasps
    lo, hi = obj.lower, obj.upper
    try:
        prev_robot, prev_obj = None, np.array(task.start)
        for s in doc["steps"]:
            i = s["index"] if "index" in s else doc["steps"].index(s)
            robot = [np.array(q, float) for q in s["robot_waypoints"]]
            objq = [np.array(q, float) for q in s["object_waypoints"]]
            if not robot or not objq:
                return [Violation(i, "no waypoints")]
            if any(len(q) != 14 for q in robot) or any(len(q) != len(lo) for q in objq):
                return [Violation(i, "waypoints of the wrong length")]
            if prev_robot is not None and np.abs(robot[0] - prev_robot).max() > CONTINUITY_TOL:
                return [Violation(i, "robot does not start where the previous step ended")]
            if np.abs(objq[0] - prev_obj).max() > CONTINUITY_TOL:
                return [Violation(i, "object does not start where the previous step left it")]
            before = {a: g for a, g in s["stance_before"].items() if g}
            after = {a: g for a, g in s["stance_after"].items() if g}
            for g in list(before.values()) + list(after.values()):
                if g not in grasps:
                    return [Violation(i, f"unknown grasp {g!r}")]
            # Which grasps must hold throughout, and which contacts are allowed.
            kept = {a: g for a, g in before.items() if after.get(a) == g}
            contact = dict(before, **after)
            moving = [j for j in range(len(lo)) if any(abs(q[j] - objq[0][j]) > 1e-9 for q in objq)]
            if moving:
                if s["kind"] != "fold":
                    return [Violation(i, f"the object moves during a {s['kind']} step")]
                if len(moving) != 1:
                    return [Violation(i, "more than one object joint moves at once")]
                joint = obj.joints[moving[0]]
                links = {grasps[g].link for g in kept.values()}
                if len(kept) != 2 or links != {joint.parent, joint.child}:
                    return [Violation(i, f"{joint.name} moves without both {joint.parent} and {joint.child} held")]
            if len(robot) != len(objq) and len(objq) != 1:
                return [Violation(i, "robot and object waypoints do not pair up")]
            pairs = list(zip(robot, objq)) if len(objq) == len(robot) else [(r, objq[0]) for r in robot]
            # The fingers as the plan records them, moving with the robot (without a record: closed
            # on what the stance holds, open otherwise).
            fingers = s.get("finger_waypoints") or [[world.holding_angle(before.get(a)) for a in ARMS]] * len(robot)
            stacked = [np.concatenate([r, np.array(f, float), o]) for (r, o), f in zip(pairs, fingers)]
            world.set_grasped({a: grasps[g].link for a, g in contact.items()})
            for x in _dense(stacked, DENSE_STEP):
                r, o = x[:14], x[16:]
                for arm, angle in zip(ARMS, x[14:16]):
                    world.set_fingers(arm, angle)
                for arm in ARMS:
                    q = r[:7] if arm == "right" else r[7:]
                    if not arms[arm].within_limits(q, 1e-6):
                        return [Violation(i, f"{arm} arm outside its joint limits")]
                if np.any(o < lo - 1e-6) or np.any(o > hi + 1e-6):
                    return [Violation(i, "object outside its joint limits")]
                world.set_robot(r)
                world.set_object(o)
                reason = world.collision()
                if reason:
                    return [Violation(i, f"collision: {reason}")]
                for arm, g in kept.items():
                    target = obj.link_pose(o, grasps[g].link) @ grasps[g].pose()
                    tool = world.tool_pose(arm)
                    dp = np.linalg.norm(tool[:3, 3] - target[:3, 3])
                    dr = _rot_err(tool, target)
                    if dp > POS_TOL or dr > ROT_TOL:
                        return [Violation(i, f"{arm} gripper slips off {g}: {dp * 1000:.1f} mm, {math.degrees(dr):.1f} deg")]
            base = world.chair_link_pose(obj.base_link)
            if np.abs(base - np.eye(4)).max() > 1e-6:
                return [Violation(i, "the chair's back frame moved (its front legs must stay on the ground)")]
            if s["kind"] == "grasp":
                arm = s["arm"]
                g = after.get(arm)
                target = obj.link_pose(objq[-1], grasps[g].link) @ grasps[g].pose()
                world.set_robot(robot[-1])
                tool = world.tool_pose(arm)
                if np.linalg.norm(tool[:3, 3] - target[:3, 3]) > POS_TOL or _rot_err(tool, target) > ROT_TOL:
                    return [Violation(i, f"{arm} gripper closes away from {g}")]
            prev_robot, prev_obj = robot[-1], objq[-1]
        goal = np.array(task.goal)
        if np.abs(prev_obj - goal).max() > 1e-3:
            return [Violation(len(doc["steps"]), f"the plan ends at {prev_obj.round(3).tolist()}, not the goal {goal.round(3).tolist()}")]
        return []
    finally:
        if own:
            world.close()
