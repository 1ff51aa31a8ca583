"""`grasps: auto` for a task's scene: candidates generated once per object, robot and side.

The generation itself is foldenv.model.grasp_generation; this keeps a process's lists (a suite
or the tests plan the same object many times) and picks the list for the robot's side.
"""

from __future__ import annotations

import numpy as np

from foldenv.model.grasp_generation import generate, gripper_geometry, robot_gripper
from foldenv.model.grasps import GraspPoint
from foldenv.model.gripper import calibration_of


def auto_grasps(scene) -> dict[str, GraspPoint]:
    """`grasps: auto`: the grasp points `generated_grasps` gives."""
    return {g.grasp.id: g.grasp for g in generated_grasps(scene)}


def generated_grasps(scene, fresh: bool = False) -> list:
    """`grasps: auto`: candidates generated from the links' collision geometry for the robot's
    gripper, the list the robot's side of a symmetric object calls for, as
    `foldenv.model.grasp_generation.Generated`.
    `fresh`: generate again, not from this process's cache (to time it)."""
    spec = scene.object
    base = scene.robot_base_position()
    # The robot matters only by its side of the root link's planes (and its gripper): spec's
    # equality leaves out `named`.
    side = tuple(np.sign(np.round(np.linalg.solve(spec.pose_matrix(), [*base, 1.0])[:3], 9)))
    key = (spec, repr(spec.named), scene.robot.file, side)
    if fresh or key not in _AUTO_CACHE:

        gripper = robot_gripper(scene.robot_model)
        _AUTO_CACHE[key] = generate(spec.urdf_text(), gripper_geometry(gripper), spec.generation, obj=scene.articulated,
                                    base=spec.urdf_dir, calib=calibration_of(gripper), toward=base)
    return list(_AUTO_CACHE[key])


# Generated lists per (object section, robot file, robot's side): the same object in many tasks
# of a process (a suite, the tests) is generated once per side.
_AUTO_CACHE: dict = {}


