"""The PR2's two 7-DoF arms in pinocchio: forward kinematics and Jacobians.

Everything but the planning arm (torso, head, the other arm, fingers) is locked at the
scene's values, so each arm is its own 7-DoF model. Joint values are plain angles;
pinocchio stores continuous joints as (cos, sin), mapped here in one place.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from foldenv.assets import pr2_urdf

ARMS = ("right", "left")
PREFIX = {"right": "r", "left": "l"}
ARM_JOINTS = (
    "shoulder_pan", "shoulder_lift", "upper_arm_roll", "elbow_flex",
    "forearm_roll", "wrist_flex", "wrist_roll",
)
CONTINUOUS = (4, 6)  # forearm and wrist roll: no limits, wrap around
# Continuous joints get two turns of range, so a fold's closed chain can follow a roll past
# +-pi without a 2*pi jump; random samples (IK restarts) stay within one turn.
CONTINUOUS_RANGE = (-2 * math.pi, 2 * math.pi)


def arm_joint_names(arm: str) -> list[str]:
    check_arm(arm)
    return [f"{PREFIX[arm]}_{j}_joint" for j in ARM_JOINTS]


def tool_frame(arm: str) -> str:
    return f"{PREFIX[arm]}_gripper_tool_frame"


def check_arm(arm: str) -> None:
    if arm not in ARMS:
        raise ValueError(f"unknown arm {arm!r}; arms are {ARMS}")


def base_transform(x: float, y: float, yaw: float) -> np.ndarray:
    """4x4 pose of the robot's base_footprint in the world (chair) frame."""
    T = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:2, 3] = [x, y]
    return T


@dataclass(frozen=True)
class RobotPose:
    """Where the robot stands and how its unplanned joints are set."""

    x: float = -0.1
    y: float = -0.72
    yaw: float = math.pi / 2
    torso: float = 0.15  # torso_lift_joint, metres

    def transform(self) -> np.ndarray:
        return base_transform(self.x, self.y, self.yaw)


class ArmKinematics:
    """One arm as a 7-DoF pinocchio model, in the world frame of the scene."""

    def __init__(self, arm: str, pose: RobotPose, full_model: pin.Model | None = None):
        check_arm(arm)
        self.arm = arm
        full = full_model if full_model is not None else pin.buildModelFromUrdf(str(pr2_urdf()))
        keep = set(arm_joint_names(arm))
        q_ref = pin.neutral(full)
        torso = full.getJointId("torso_lift_joint")
        q_ref[full.idx_qs[torso]] = pose.torso
        lock = [i for i in range(1, full.njoints) if full.names[i] not in keep]
        self.model = pin.buildReducedModel(full, lock, q_ref)
        self.data = self.model.createData()
        assert [self.model.names[i] for i in range(1, 8)] == arm_joint_names(arm)
        self.frame_id = self.model.getFrameId(tool_frame(arm))
        self.base = pose.transform()
        self.base_inv = np.linalg.inv(self.base)
        lo = np.array(self.model.lowerPositionLimit, dtype=float)
        hi = np.array(self.model.upperPositionLimit, dtype=float)
        self.lower = np.empty(7)
        self.upper = np.empty(7)
        self._qidx = [self.model.idx_qs[i] for i in range(1, 8)]
        for k, qi in enumerate(self._qidx):
            if k in CONTINUOUS:
                self.lower[k], self.upper[k] = CONTINUOUS_RANGE
            else:
                self.lower[k], self.upper[k] = lo[qi], hi[qi]
        self._q = pin.neutral(self.model)
        # A ball around the shoulder holding every tool position: targets outside it are
        # rejected before any IK iteration (most failed IK calls are out of reach).
        shoulder = self.model.getFrameId(f"{PREFIX[arm]}_shoulder_pan_link")
        pin.framesForwardKinematics(self.model, self.data, self.to_pin(np.zeros(7)))
        self.shoulder = (self.base @ self.data.oMf[shoulder].homogeneous)[:3, 3].copy()
        rng = np.random.default_rng(0)
        self.reach = 1.02 * max(np.linalg.norm(self.fk(self.sample(rng))[:3, 3] - self.shoulder) for _ in range(500))

    def to_pin(self, theta: np.ndarray) -> np.ndarray:
        q = self._q
        for k, qi in enumerate(self._qidx):
            if k in CONTINUOUS:
                q[qi], q[qi + 1] = math.cos(theta[k]), math.sin(theta[k])
            else:
                q[qi] = theta[k]
        return q

    def fk(self, theta: np.ndarray) -> np.ndarray:
        """World pose (4x4) of the tool frame."""
        pin.framesForwardKinematics(self.model, self.data, self.to_pin(theta))
        return self.base @ self.data.oMf[self.frame_id].homogeneous

    def fk_local(self, theta: np.ndarray) -> pin.SE3:
        """Tool pose in the robot base frame (what IK iterates on)."""
        pin.framesForwardKinematics(self.model, self.data, self.to_pin(theta))
        return self.data.oMf[self.frame_id]

    def jacobian_local(self) -> np.ndarray:
        """6x7 Jacobian in the tool frame, at the last `fk_local` configuration."""
        pin.computeJointJacobians(self.model, self.data)
        return pin.getFrameJacobian(self.model, self.data, self.frame_id, pin.LOCAL)

    def within_limits(self, theta: np.ndarray, tol: float = 1e-9) -> bool:
        return bool(np.all(theta >= self.lower - tol) and np.all(theta <= self.upper + tol))

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        lo, hi = self.lower.copy(), self.upper.copy()
        lo[list(CONTINUOUS)], hi[list(CONTINUOUS)] = -math.pi, math.pi
        return rng.uniform(lo, hi)
