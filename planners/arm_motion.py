"""Free-arm paths: OMPL's RRTConnect in one arm's 7-D joint space.

The planner knows nothing of the simulator: it takes joint bounds and a state-validity
function (the world's collision check is plugged in from outside).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

ou.setLogLevel(ou.LOG_NONE)  # OMPL logs every query at INFO; failures come back as values


@dataclass(frozen=True)
class ArmMotionSettings:
    time_limit: float = 1.0  # s per query
    # Longest joint-space step (rad, Euclidean over the 7 joints) between validity checks
    # along an edge. Dense enough that a recheck at 1/10 of it finds no collision.
    check_step: float = 0.02
    # Off in search: feasibility is what a reachability check needs, and shortcutting
    # costs several times the plan itself.
    simplify: bool = False
    simplify_time: float = 0.2  # s


class ArmMotionPlanner:
    def __init__(self, lower: np.ndarray, upper: np.ndarray, is_valid: Callable[[np.ndarray], bool],
                 settings: ArmMotionSettings = ArmMotionSettings()):
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        self.is_valid = is_valid
        self.settings = settings
        self.dim = len(self.lower)

    def plan(self, start: np.ndarray, goal: np.ndarray, seed: int) -> tuple[list[np.ndarray] | None, str]:
        """A collision-free path from start to goal (list of waypoints), or None and why."""
        for name, q in (("start", start), ("goal", goal)):
            if not self.is_valid(np.asarray(q, float)):
                return None, f"{name} state is in collision"
        ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)  # per query, so the same seed replays the same path
        space = ob.RealVectorStateSpace(self.dim)
        bounds = ob.RealVectorBounds(self.dim)
        for i in range(self.dim):
            bounds.setLow(i, float(self.lower[i]))
            bounds.setHigh(i, float(self.upper[i]))
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        buf = np.empty(self.dim)

        def valid(state) -> bool:
            for i in range(self.dim):
                buf[i] = state[i]
            return bool(self.is_valid(buf))

        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(self.settings.check_step / space.getMaximumExtent())
        s, g = space.allocState(), space.allocState()
        for i in range(self.dim):
            s[i] = float(np.clip(start[i], self.lower[i], self.upper[i]))
            g[i] = float(np.clip(goal[i], self.lower[i], self.upper[i]))
        ss.setStartAndGoalStates(s, g)
        ss.setPlanner(og.RRTConnect(si))
        status = ss.solve(self.settings.time_limit)
        if not ss.haveExactSolutionPath():
            return None, f"no path in {self.settings.time_limit:g} s ({status})"
        if self.settings.simplify:
            ss.simplifySolution(self.settings.simplify_time)
        path = ss.getSolutionPath()
        return [np.array([path.getState(k)[i] for i in range(self.dim)]) for k in range(path.getStateCount())], "ok"


def densify(path: list[np.ndarray], step: float) -> list[np.ndarray]:
    """Waypoints no farther apart than `step` (Euclidean), for execution and rechecks."""
    out = [np.asarray(path[0], float)]
    for a, b in zip(path, path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(np.asarray(b) - a) / step)))
        out += [a + (np.asarray(b) - a) * (k / n) for k in range(1, n + 1)]
    return out
