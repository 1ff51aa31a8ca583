"""Inverse kinematics: damped least squares within joint limits, with restarts.

The iterations run compiled (planners.serial_chain) on the arm's chain read from pinocchio
once: a solve costs tens of microseconds instead of milliseconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from foldenv.model.robot import ArmKinematics
from planners.serial_chain import descend, tool_pose


@dataclass(frozen=True)
class IKSettings:
    max_iters: int = 40  # from a random start, 40 iterations succeed as often as 60 here
    pos_tol: float = 1e-4  # m
    rot_tol: float = 1e-3  # rad
    damping: float = 1e-2
    max_step: float = 0.3  # rad per iteration, keeps DLS from overshooting limits
    restarts: int = 8


class SeedMemo:
    """What the descent from a seed gave, per (target, seed, settings, position_tol): a solution,
    a miss, or a solution off the position tolerance.

    The descent from a seed is deterministic, so a repeat of the same query (the search asks
    most of its IK queries again, from other stances) is answered without descending; random
    restarts depend on the draws and are never memoised. Keys are the exact values (no
    rounding): an answer is the one the descent would give. Bounded: cleared when full."""

    MISS = np.empty(0)  # the seed's descent fails: on to the restarts
    OFF = np.empty((0, 0))  # it converges but off `position_tol` once limited: no solution

    def __init__(self, cap: int = 200_000):
        self.cap = cap
        self.hits = 0
        self._table: dict = {}

    def get(self, key):
        out = self._table.get(key)
        if out is not None:
            self.hits += 1
        return out

    def put(self, key, value) -> None:
        if len(self._table) >= self.cap:
            self._table.clear()
        self._table[key] = value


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
    memo: SeedMemo | None = None,
    position_tol: float | None = None,
) -> np.ndarray | None:
    """Joint angles putting the tool frame at `target` (4x4, world), or None.

    Tries the seed first, then `settings.restarts` random starts drawn from `rng` (drawn
    whatever happens, so that `rng` moves on alike). `memo` answers a repeated seed's descent.
    `position_tol`: the first solution found (wrapped and clipped to the limits) must put the
    tool within it of the target, else None (no further restarts); memoised with the solution.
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
    starts += list(arm.sample(rng, settings.restarts + (seed is None)))  # in one call: a solve is microseconds
    key = None  # the memo's key while the seed's descent is still to be made
    if memo is not None and seed is not None:
        key = (target.tobytes(), starts[0].tobytes(), settings, position_tol)
        known = memo.get(key)
        if known is not None:
            if known is SeedMemo.OFF:
                return None
            if len(known):
                return known.copy()
            starts, key = starts[1:], None  # the seed's descent fails: on to the restarts
    for start in starts:
        theta = _descend(arm, goal, np.clip(start, arm.lower, arm.upper), settings)
        if key is not None and theta is None:
            memo.put(key, SeedMemo.MISS)
        if theta is not None:
            # Nearest the seed, so a chain of seeded solves moves continuously.
            theta = _wrap(theta, arm.continuous, None if seed is None else np.asarray(seed, float))
            for k in arm.continuous:  # nearest the seed may lie past the range: a turn back is the same pose
                if theta[k] > arm.upper[k]:
                    theta[k] -= 2 * np.pi
                elif theta[k] < arm.lower[k]:
                    theta[k] += 2 * np.pi
            theta = np.clip(theta, arm.lower, arm.upper)
            if position_tol is not None:
                err = np.linalg.norm((arm.base @ tool_pose(arm.chain, theta))[:3, 3] - target[:3, 3])
                if err > position_tol:
                    if key is not None:
                        memo.put(key, SeedMemo.OFF)  # the seed's answer is off target: None again
                    return None
            if key is not None:
                memo.put(key, theta.copy())
            return theta
        key = None  # past the seed: restarts depend on the draws
    return None


def _descend(arm: ArmKinematics, goal: np.ndarray, theta: np.ndarray, s: IKSettings) -> np.ndarray | None:
    placements, axes, prismatic, tool = arm.chain
    ok, theta = descend(placements, axes, prismatic, tool, goal, np.asarray(theta, float), arm.lower, arm.upper,
                        s.max_iters, s.pos_tol, s.rot_tol, s.damping, s.max_step)
    return theta if ok else None
