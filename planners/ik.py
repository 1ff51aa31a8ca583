"""Inverse kinematics: damped least squares within joint limits, with restarts.

The iterations run compiled (planners.serial_chain) on the arm's chain read from pinocchio
once: a solve costs tens of microseconds instead of milliseconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from foldenv.model.robot import ArmKinematics
from planners.serial_chain import descend


@dataclass(frozen=True)
class IKSettings:
    max_iters: int = 40  # from a random start, 40 iterations succeed as often as 60 here
    pos_tol: float = 1e-4  # m
    rot_tol: float = 1e-3  # rad
    damping: float = 1e-2
    max_step: float = 0.3  # rad per iteration, keeps DLS from overshooting limits
    restarts: int = 8


def _wrap(theta: np.ndarray, continuous, near: np.ndarray | None = None) -> np.ndarray:
    """Continuous joints: the equivalent angle nearest `near` (or nearest 0)."""
    for k in continuous:
        c = 0.0 if near is None else near[k]
        theta[k] = c + (theta[k] - c + np.pi) % (2 * np.pi) - np.pi
    return theta


def solve_ik(
    arm: ArmKinematics,
    target: np.ndarray,
    seed: np.ndarray | None,
    rng: np.random.Generator,
    settings: IKSettings = IKSettings(),
) -> np.ndarray | None:
    """Joint angles putting the tool frame at `target` (4x4, world), or None.

    Tries the seed first, then `settings.restarts` random starts drawn from `rng`.
    """
    target = np.asarray(target, dtype=float)
    if target.shape != (4, 4):
        raise ValueError(f"IK target must be a 4x4 pose, got shape {target.shape}")
    if seed is not None and np.shape(seed) != (arm.dof,):
        raise ValueError(f"IK seed must have {arm.dof} joint values, got shape {np.shape(seed)}")
    if np.linalg.norm(target[:3, 3] - arm.shoulder) > arm.reach:
        return None
    goal = arm.base_inv @ target
    starts = [] if seed is None else [np.asarray(seed, dtype=float)]
    starts += [arm.sample(rng) for _ in range(settings.restarts + (seed is None))]
    for start in starts:
        theta = _descend(arm, goal, np.clip(start, arm.lower, arm.upper), settings)
        if theta is not None:
            # Nearest the seed, so a chain of seeded solves moves continuously.
            theta = _wrap(theta, arm.continuous, None if seed is None else np.asarray(seed, float))
            for k in arm.continuous:  # nearest the seed may lie past the range: a turn back is the same pose
                if theta[k] > arm.upper[k]:
                    theta[k] -= 2 * np.pi
                elif theta[k] < arm.lower[k]:
                    theta[k] += 2 * np.pi
            return np.clip(theta, arm.lower, arm.upper)
    return None


def _descend(arm: ArmKinematics, goal: np.ndarray, theta: np.ndarray, s: IKSettings) -> np.ndarray | None:
    placements, axes, prismatic, tool = arm.chain
    ok, theta = descend(placements, axes, prismatic, tool, goal, np.asarray(theta, float), arm.lower, arm.upper,
                        s.max_iters, s.pos_tol, s.rot_tol, s.damping, s.max_step)
    return theta if ok else None
