"""Grasp validity: which grasp candidates the robot can hold from where it stands, and a figure.

In the spirit of the method's figure of grasp validity: every candidate is drawn as a
gripper on the object at several object configurations, green where a gripper reaches it
(IK for the grasp, then the world's collision check, as the planner's `sample_state` does),
red where neither arm can. The checks are the planner's own (`Reachability`), counted in
`world.work`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from foldenv.core.bullet import pybullet as p
from foldenv.core.stance import Configuration, Stance, WorldState
from foldenv.core.transforms import bullet_quaternion
from foldenv.graph.reachability import Reachability
from foldenv.model.grasps import GraspPoint, pose_matrix
from planners.search import Failure

__all__ = ["Verdict", "check_grasps", "validity_figure"]

GREEN = (0.1, 0.75, 0.2, 1.0)
RED = (0.85, 0.1, 0.1, 1.0)


@dataclass(frozen=True)
class Verdict:
    grasp: str
    arm: str | None  # the first arm that holds it, or None
    reason: str  # why no arm does ("" when one does)


def check_grasps(reach: Reachability, object_q, grasp_ids: list[str], seed: int = 0,
                 on_check: Callable[[], None] | None = None) -> dict[str, Verdict]:
    """Per grasp: can an arm hold it (IK and no collision) with the object at `object_q`?"""
    out = {}
    for k, gid in enumerate(grasp_ids):
        reasons = []
        arm_ok = None
        for arm in reach.arms:
            rng = np.random.default_rng([seed, k, len(reasons)])
            state = reach.sample_state(Configuration(Stance().with_grasp(arm, gid), tuple(object_q)), None, rng)
            if isinstance(state, WorldState):
                arm_ok = arm
                break
            reasons.append(f"{arm}: {state.reason}" if isinstance(state, Failure) else arm)
        out[gid] = Verdict(gid, arm_ok, "" if arm_ok else "; ".join(reasons))
        if on_check:
            on_check()
    return out


def _glyph(client, gripper, width: float, rgba) -> int:
    """A gripper drawn as two pads, a palm and a stem back along the approach (visual only)."""

    A = np.array(gripper.approach_axis, float)
    C = np.array(gripper.closing_axis, float)
    Z = np.cross(A, C)
    (x0, x1), (z0, z1) = gripper.pad(width)
    half = width / 2 + 0.004
    depth, pad_z = x1 - x0, max(z1 - z0, 0.01)

    def box(center_xyz, size_acz):
        # a box whose sides run along the tool's approach, closing and third axes
        R = np.column_stack([A, C, Z])
        return dict(halfExtents=(np.abs(R) @ np.asarray(size_acz) / 2).tolist(), center=(R @ center_xyz).tolist())

    parts = [box((x0 + depth / 2, half, 0.0), (depth, 0.006, pad_z)),
             box((x0 + depth / 2, -half, 0.0), (depth, 0.006, pad_z)),
             box((x0 - 0.004, 0.0, 0.0), (0.008, 2 * half + 0.006, pad_z)),
             box((x0 - 0.035, 0.0, 0.0), (0.055, 0.006, 0.006))]
    vis = p.createVisualShapeArray([p.GEOM_BOX] * len(parts), halfExtents=[q["halfExtents"] for q in parts],
                                   visualFramePositions=[q["center"] for q in parts],
                                   rgbaColors=[rgba] * len(parts), physicsClientId=client)
    return p.createMultiBody(0, -1, vis, physicsClientId=client)


def validity_figure(world, gripper, grasps: dict[str, GraspPoint], widths: dict[str, float],
                    panels: list[tuple[str, tuple[float, ...], dict[str, Verdict]]],
                    size=(560, 420)) -> np.ndarray:
    """One image: a panel per object configuration, each candidate a green or red gripper glyph."""
    from PIL import Image, ImageDraw, ImageFont  # rendering only


    c = world.client
    images = []
    for title, q, verdicts in panels:
        world.set_object(q)
        bodies = []
        for gid, g in grasps.items():
            T = world.object_link_pose(g.link) @ pose_matrix(g.xyz, g.rpy)
            body = _glyph(c, gripper, widths.get(gid, 0.03), GREEN if verdicts[gid].arm else RED)
            quat = bullet_quaternion(T[:3, :3])
            p.resetBasePositionAndOrientation(body, T[:3, 3].tolist(), quat, physicsClientId=c)
            bodies.append(body)
        rgb = world.render(*size, yaw=world_view_yaw(world), pitch=-25.0, distance=1.7, target=(0.0, 0.0, 0.42))
        for b in bodies:
            p.removeBody(b, physicsClientId=c)
        img = Image.fromarray(rgb)
        ok = sum(1 for v in verdicts.values() if v.arm)
        draw = ImageDraw.Draw(img)
        text = f"{title}: {ok}/{len(verdicts)} reachable"
        draw.rectangle([0, 0, size[0], 26], fill=(255, 255, 255))
        draw.text((8, 4), text, fill=(0, 0, 0), font=ImageFont.load_default(size=18))
        images.append(np.asarray(img))
    return np.concatenate(images, axis=1)


def world_view_yaw(world) -> float:
    """A camera yaw (deg, pybullet's: the camera sits at angle yaw - 90 about the target) facing the
    robot across the object, turned 40 deg toward the object's front (+x) so the robot hides less."""
    robot = np.degrees(np.arctan2(world.scene.robot.y, world.scene.robot.x))
    angles = [robot + 180 + turn for turn in (40.0, -40.0)]
    camera = max(angles, key=lambda a: np.cos(np.radians(a)))  # the one further to the front
    return float(camera + 90.0)


