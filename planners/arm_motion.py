"""Free-arm paths: OMPL's RRTConnect in one arm's 7-D joint space.

The planner knows nothing of the simulator: it takes joint bounds and a state-validity
function (the world's collision check is plugged in from outside).

Edges are checked every `check_step`, so a path can graze an obstacle between two
checks (here by up to ~0.6 mm beyond the checker's 1 mm tolerance, in 1-3% of paths;
shortcut paths, which hug obstacles, more often). Give `is_clear`, a stricter check (the
world's `collision(margin=PLAN_MARGIN)`), and planning requires it everywhere except within
`near_end` of the start and goal (a pre-grasp pose may be close to the chair), where
`is_valid` is enough: in 560 test paths a recheck with `is_valid` every 0.002 rad then
found nothing, against 2-4 grazes per 140 paths without it.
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
    # along an edge, while planning and simplifying.
    check_step: float = 0.02
    # Off in search: feasibility is what a reachability check needs. Simplifying costs
    # about as much as the plan itself (OMPL's simplifySolution, with its B-spline pass,
    # cost several times the plan and grazed obstacles between checks more often).
    simplify: bool = False
    # Rounds of vertex reduction + partial shortcutting: bounded by steps, not by time,
    # so the same seed gives the same path on any machine.
    simplify_rounds: int = 5
    near_end: float = 0.1  # rad: with is_clear, states this close to start or goal need only be valid
    # Joints with more than a turn of range (the continuous rolls, +-2 pi) are searched within
    # pi beyond the start and goal values: every pose and both ways round stay possible, and
    # RRTConnect does not wander through extra turns (paths 25% shorter, plans 25% faster).
    turn_window: bool = True


class ArmMotionPlanner:
    def __init__(self, lower: np.ndarray, upper: np.ndarray, is_valid: Callable[[np.ndarray], bool],
                 settings: ArmMotionSettings = ArmMotionSettings(),
                 is_clear: Callable[[np.ndarray], bool] | None = None):
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        if self.lower.ndim != 1 or self.upper.shape != self.lower.shape or not np.all(self.upper > self.lower):
            raise ValueError(f"joint bounds: need 1-D lower < upper of one length, got {lower!r}, {upper!r}")
        if not settings.check_step > 0:
            raise ValueError(f"ArmMotionSettings.check_step must be > 0, got {settings.check_step}")
        self.is_valid = is_valid
        self.is_clear = is_clear
        self.settings = settings
        self.dim = len(self.lower)

    def plan(self, start: np.ndarray, goal: np.ndarray, seed: int) -> tuple[list[np.ndarray] | None, str]:
        """A collision-free path from start to goal (list of waypoints), or None and why."""
        ends = []
        for name, q in (("start", start), ("goal", goal)):
            q = np.asarray(q, float)
            if q.shape != (self.dim,):
                raise ValueError(f"{name} must have {self.dim} joint values, got shape {q.shape}")
            if np.any(q < self.lower - 1e-6) or np.any(q > self.upper + 1e-6):
                return None, f"{name} state is outside the joint bounds"
            q = np.clip(q, self.lower, self.upper)
            if not self.is_valid(q):
                return None, f"{name} state is in collision"
            ends.append(q)
        start, goal = ends
        check = self._check(start, goal)
        return self._solve(start, goal, seed, check)

    def _check(self, start, goal):
        if self.is_clear is None:
            return self.is_valid
        near = self.settings.near_end
        clear, valid = self.is_clear, self.is_valid

        def check(q) -> bool:  # clear, or at least valid close to an end (a pre-grasp pose can be close)
            if clear(q):
                return True
            return (min(np.linalg.norm(q - start), np.linalg.norm(q - goal)) <= near) and valid(q)

        return check

    def shorten(self, path: list[np.ndarray], seed: int, rounds: int | None = None) -> list[np.ndarray]:
        """A shortcut version of a valid path (the search plans unsimplified; the final plan is
        shortened once). Same checks as planning; returns the path unchanged if nothing helps."""
        start, goal = np.asarray(path[0], float), np.asarray(path[-1], float)
        check = self._check(start, goal)
        ss, space = self._setup(start, goal, seed, check)
        ss.getSpaceInformation().setup()  # without it no shortcut edge is collision-checked
        geo = og.PathGeometric(ss.getSpaceInformation())
        for q in path:
            st = space.allocState()
            for i in range(self.dim):
                st[i] = float(q[i])
            geo.append(st)
        self._simplify(ss, geo, self.settings.simplify_rounds if rounds is None else rounds)
        return [np.array([geo.getState(k)[i] for i in range(self.dim)]) for k in range(geo.getStateCount())]

    def _simplify(self, ss, path, rounds: int) -> None:
        ps = og.PathSimplifier(ss.getSpaceInformation())
        ps.reduceVertices(path)
        ps.collapseCloseVertices(path)
        for _ in range(rounds):
            # Each call tries as many times as the path has states; stop once neither helps.
            if not (ps.reduceVertices(path) | ps.partialShortcutPath(path)):
                break

    def _solve(self, start, goal, seed: int, check) -> tuple[list[np.ndarray] | None, str]:
        ss, space = self._setup(start, goal, seed, check)
        s, g = space.allocState(), space.allocState()
        for i in range(self.dim):
            s[i] = float(start[i])
            g[i] = float(goal[i])
        ss.setStartAndGoalStates(s, g)
        ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
        status = ss.solve(self.settings.time_limit)
        if not ss.haveExactSolutionPath():
            return None, f"no path in {self.settings.time_limit:g} s ({status})"
        path = ss.getSolutionPath()
        if self.settings.simplify:
            self._simplify(ss, path, self.settings.simplify_rounds)
        return [np.array([path.getState(k)[i] for i in range(self.dim)]) for k in range(path.getStateCount())], "ok"

    def _setup(self, start, goal, seed: int, check):
        ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)  # per query, so the same seed replays the same path
        space = ob.RealVectorStateSpace(self.dim)
        bounds = ob.RealVectorBounds(self.dim)
        lo, hi = self.lower.copy(), self.upper.copy()
        if self.settings.turn_window:
            wide = hi - lo > 2 * np.pi + 1e-9
            lo[wide] = np.maximum(lo[wide], np.minimum(start, goal)[wide] - np.pi)
            hi[wide] = np.minimum(hi[wide], np.maximum(start, goal)[wide] + np.pi)
        for i in range(self.dim):
            bounds.setLow(i, float(lo[i]))
            bounds.setHigh(i, float(hi[i]))
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        buf = np.empty(self.dim)

        def valid(state) -> bool:
            for i in range(self.dim):
                buf[i] = state[i]
            return bool(check(buf))

        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(self.settings.check_step / space.getMaximumExtent())
        return ss, space


def densify(path: list[np.ndarray], step: float) -> list[np.ndarray]:
    """Waypoints no farther apart than `step` (Euclidean), for execution and rechecks."""
    out = [np.asarray(path[0], float)]
    for a, b in zip(path, path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(np.asarray(b) - a) / step)))
        out += [a + (np.asarray(b) - a) * (k / n) for k in range(1, n + 1)]
    return out
