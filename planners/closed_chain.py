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
    prismatic_step: float = 0.01  # m, the same for a prismatic joint (scaled in by the caller)
    max_joint_step: float = 0.2  # rad, largest change of any arm joint between waypoints


@dataclass
class ChainPath:
    """Waypoints the chain followed; `failure` says why it stopped short, if it did.

    `reached` counts the stops (see `interpolate_closed_chain`) fully passed.
    """

    objects: list[np.ndarray]
    robots: list[np.ndarray]
    reached: int
    failure: Failure | None = None
    stop_index: list[int] | None = None  # waypoint index of each stop passed


def interpolate_closed_chain(
    stops: list[np.ndarray],
    robot_from: np.ndarray,
    solve: Callable[[np.ndarray, np.ndarray], "np.ndarray | Failure"],
    check: Callable[[np.ndarray, np.ndarray], str | None],
    settings: ClosedChainSettings = ClosedChainSettings(),
    scale: np.ndarray | None = None,
) -> ChainPath:
    """Follow the object through `stops` (stops[0] is where it is now) with the robot attached.

    solve(object_q, robot_seed) -> robot_q or Failure; check(object_q, robot_q) -> reason or None.
    `scale` (per object joint, default 1) multiplies a joint's change before it is measured
    against `object_step`: joints of any type (rad, m) are interpolated at their own step.
    On failure the path so far is kept, so a caller can stop at the last stop passed.
    """
    scale = np.ones(len(stops[0])) if scale is None else np.asarray(scale, float)
    robots = [np.asarray(robot_from, float)]
    objects = [np.asarray(stops[0], float)]
    passed = [0]
    for a, b in zip(stops, stops[1:]):
        a, b = np.asarray(a, float), np.asarray(b, float)
        n = max(1, int(np.ceil((np.abs(b - a) * scale).max() / settings.object_step)))
        for k in range(1, n + 1):
            q = a + (b - a) * (k / n)
            failure = _waypoint(q, robots[-1], solve, check, settings)
            if isinstance(failure, Failure):
                return ChainPath(objects, robots, len(passed) - 1, failure, passed)
            objects.append(q)
            robots.append(failure)
        passed.append(len(objects) - 1)
    return ChainPath(objects, robots, len(passed) - 1, None, passed)


def _waypoint(q, seed, solve, check, settings) -> "np.ndarray | Failure":
    r = solve(q, seed)
    if isinstance(r, Failure):
        return Failure(f"fold stops at {_fmt(q)}: {r.reason}", r.kind)
    jump = float(np.abs(r - seed).max())
    if jump > settings.max_joint_step:
        return Failure(f"fold stops at {_fmt(q)}: arm joints jump {jump:.2f} rad (IK branch switch)", "fold")
    reason = check(q, r)
    if reason is not None:
        return Failure(f"fold stops at {_fmt(q)}: {reason}", "collision")
    return r


def _fmt(q: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.2f}" for v in q) + "]"
