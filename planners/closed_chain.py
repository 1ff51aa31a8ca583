"""Fold motions as a closed kinematic chain, by interpolation.

Both grippers hold the object, one on each side of the moving joint. The object joint is
interpolated in small steps; at each waypoint IK is solved for both arms, seeded by the
previous waypoint's solution, so the arms follow the object continuously. A jump larger
than `max_joint_step` means IK switched branches (the chain cannot follow): rejected.

Knows nothing of the simulator: IK and validity are plugged in. A constrained OMPL
planner (TangentBundle / Atlas) could be a second solver behind the same call.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from planners.search import Failure


@dataclass(frozen=True)
class ClosedChainSettings:
    object_step: float = 0.02  # rad of the moving object joint between waypoints
    max_joint_step: float = 0.2  # rad, largest change of any arm joint between waypoints


def interpolate_closed_chain(
    q_from: np.ndarray,
    q_to: np.ndarray,
    robot_from: np.ndarray,
    solve: Callable[[np.ndarray, np.ndarray], "np.ndarray | Failure"],
    check: Callable[[np.ndarray, np.ndarray], str | None],
    settings: ClosedChainSettings = ClosedChainSettings(),
) -> "tuple[list[np.ndarray], list[np.ndarray]] | Failure":
    """Object and robot waypoints from (q_from, robot_from) to q_to, or a Failure.

    solve(object_q, robot_seed) -> robot_q or Failure; check(object_q, robot_q) -> reason or None.
    """
    q_from, q_to = np.asarray(q_from, float), np.asarray(q_to, float)
    n = max(1, int(np.ceil(np.abs(q_to - q_from).max() / settings.object_step)))
    objects, robots = [q_from], [np.asarray(robot_from, float)]
    for k in range(1, n + 1):
        q = q_from + (q_to - q_from) * (k / n)
        r = solve(q, robots[-1])
        if isinstance(r, Failure):
            return Failure(f"fold stops at {_fmt(q)}: {r.reason}", r.kind)
        jump = float(np.abs(r - robots[-1]).max())
        if jump > settings.max_joint_step:
            return Failure(f"fold stops at {_fmt(q)}: arm joints jump {jump:.2f} rad (IK branch switch)", "fold")
        reason = check(q, r)
        if reason is not None:
            return Failure(f"fold stops at {_fmt(q)}: {reason}", "collision")
        objects.append(q)
        robots.append(r)
    return objects, robots


def _fmt(q: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.2f}" for v in q) + "]"
