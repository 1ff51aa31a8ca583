"""One cached pinocchio model per (robot, arm, placement): what the planner, validator and features ask for."""

from __future__ import annotations

from functools import lru_cache

from foldenv.model.robot import ArmKinematics, RobotPose
from foldenv.model.robots import RobotModel


@lru_cache(maxsize=64)
def arm_kinematics(model: RobotModel, arm: str, pose: RobotPose) -> ArmKinematics:
    """The arm's pinocchio model (foldenv.model.robot.ArmKinematics) for a placement; cached."""
    return ArmKinematics(model, arm, pose)
