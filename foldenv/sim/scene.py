"""The one pybullet scene builder: the floor, the robot and the object, with their collision filters.

The collision-checking World (foldenv.sim.world, which the planner and the validator use) and
the executor's dynamics world (foldenv.execution.physics) build their scenes here, in the same
order (floor, robot, object: the same body ids), so the two agree on what touches what.
"""

from __future__ import annotations

import contextlib
import math
import tempfile
from pathlib import Path

from foldenv.core.bullet import pybullet as p
from foldenv.model import gripper
from foldenv.model.task import Scene
from foldenv.sim.visuals import renderable_urdf

FLOOR_COLOR = [0.85, 0.85, 0.8, 1]


def add_floor(client: int, thickness: float) -> int:
    """A slab whose top is z = 0 (thick enough that no link passes below it unseen)."""
    half = thickness / 2
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[3, 3, half], physicsClientId=client)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[3, 3, half], rgbaColor=FLOOR_COLOR, physicsClientId=client)
    return p.createMultiBody(0, col, vis, [0, 0, -half], physicsClientId=client)


def load_robot_body(client: int, scene: Scene, flags: int) -> int:
    """The robot at the task's base pose, fixed, with visual meshes the renderer can shade
    (foldenv.sim.visuals). Call inside `suppress_stdout` (pybullet prints while loading)."""
    return p.loadURDF(str(renderable_urdf(scene.robot_model.bullet_urdf())), scene.robot_base_position(),
                      scene.robot_base_orientation(), useFixedBase=True, flags=flags, physicsClientId=client)


def load_object(client: int, scene: Scene, pose: tuple[float, float, float, float] | None = None,
                flags: int = 0) -> int:
    """The object's body, its root fixed at `pose` (x, y, z, yaw; default the task's). A URDF file is
    loaded where it lies (pybullet finds its meshes from there); a generated object through a
    temporary file. `flags` are added to pybullet's (the executor's inertia from the file)."""
    x, y, z, yaw = scene.object.pose if pose is None else pose
    orn = [0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]
    # Every pair of links is checked (parent-child too); object_filters allows the ones that may touch.
    flags |= p.URDF_USE_SELF_COLLISION | p.URDF_USE_SELF_COLLISION_INCLUDE_PARENT
    with contextlib.ExitStack() as stack:
        path = scene.object.urdf_file
        if path is None:
            path = Path(stack.enter_context(tempfile.TemporaryDirectory())) / "object.urdf"
            path.write_text(scene.object.urdf_text())
        try:
            return p.loadURDF(str(path), [x, y, z], orn, useFixedBase=True, flags=flags, physicsClientId=client)
        except p.error as exc:
            raise ValueError(f"pybullet cannot load the object's URDF {path}: {exc}") from None


def object_filters(client: int, body: int, links: dict[str, int], obj, floor: int) -> None:
    """Object contacts that are not collisions: pairs of its links that may touch (the task's
    `may_touch`), and links not in `on_floor` against the floor (the root, by default)."""
    for pair in obj.may_touch:
        a, b = sorted(pair)
        p.setCollisionFilterPair(body, body, links[a], links[b], 0, physicsClientId=client)
    for name, i in links.items():
        if name not in obj.on_floor:
            p.setCollisionFilterPair(body, floor, i, -1, 0, physicsClientId=client)


def robot_floor_filters(client: int, robot: int, floor: int, links: dict[str, int], arm_links) -> None:
    """The base and the body rest on the floor by design: only the arms are checked against it."""
    for i in links.values():
        if i not in arm_links:
            p.setCollisionFilterPair(robot, floor, i, -1, 0, physicsClientId=client)


def set_locked_joints(client: int, robot: int, joints: dict[str, int], scene: Scene) -> None:
    """The robot's locked joints (torso, head, ...) at the task's values or the robot file's."""
    for name, value in scene.robot_model.locked_values(scene.robot).items():
        p.resetJointState(robot, joints[name], value, physicsClientId=client)


def finger_linkages(scene: Scene, joints: dict[str, int]) -> dict[str, list[tuple[int, float, float]]]:
    """Each arm's finger joints as its linkage drives them: (joint index, multiplier, offset) of one value."""
    model = scene.robot_model
    return {arm: [(joints[n], m, o) for n, m, o in model.arm(arm).gripper.linkage()] for arm in model.arm_names}


def gripper_fits(scene: Scene) -> tuple[dict, dict]:
    """Each arm's gripper calibration, and how it holds each grasp (arm -> grasp id -> GraspFit)."""
    model = scene.robot_model
    calibration = {arm: gripper.calibration_of(model.arm(arm).gripper) for arm in model.arm_names}
    urdf_text = scene.object.urdf_text()
    fits = {arm: gripper.fit_grasps(scene.grasps, urdf_text, calibration[arm], model.arm(arm).gripper,
                                    base=scene.object.urdf_dir) for arm in model.arm_names}
    return calibration, fits
