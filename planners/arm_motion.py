"""Free-arm paths: OMPL's RRTConnect in one arm's joint space (as many dimensions as the arm has joints).

The planner knows nothing of the simulator: it takes joint bounds and a state-validity
function (the world's collision check is plugged in from outside).

A query is bounded by work, not time: RRTConnect stops after `max_checks` validity checks,
so the same seed gives the same path (or the same failure) and the same counts on a fast or
a loaded machine. Time is only an outer guard (`time_limit`) and the caller's `deadline`;
a query they stop says so in its reason and is counted in `work["motion_plan_time_stops"]`
(non-zero: that run's result depended on the machine's speed).

Edges are checked every `check_step`, so a path can graze an obstacle between two
checks (here by up to ~0.6 mm beyond the checker's 1 mm tolerance, in 1-3% of paths;
shortcut paths, which hug obstacles, more often). Give `is_clear`, a stricter check (the
world's `collision(margin=PLAN_MARGIN)`), and planning requires it everywhere except within
`near_end` of the start and goal (a pre-grasp pose may be close to the chair), where
`is_valid` is enough: in 560 test paths a recheck with `is_valid` every 0.002 rad then
found nothing, against 2-4 grazes per 140 paths without it.
"""

from __future__ import annotations

import time
from collections import Counter, deque
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

ou.setLogLevel(ou.LOG_NONE)  # OMPL logs every query at INFO; failures come back as values


# A task's `arm_time_limit` (s per query) buys this many validity checks per second: about
# half of what the 2-core reference machine does under load (9000/s). Successful queries of the
# default plan need at most ~1700. The clock only guards, at GUARD_FACTOR times the limit.
CHECKS_PER_S = 4000
GUARD_FACTOR = 10


@dataclass(frozen=True)
class ArmMotionSettings:
    max_checks: int = CHECKS_PER_S  # validity checks per query: the bound that decides a query
    time_limit: float = GUARD_FACTOR * 1.0  # s per query: a guard against a machine far slower than expected
    deadline: float | None = None  # time.monotonic() after which no query runs (the search's budget)
    # Longest joint-space step (rad, Euclidean over the arm's joints) between validity checks
    # along an edge, while planning and simplifying.
    check_step: float = 0.02
    # Off in search: feasibility is what a reachability check needs. Simplifying costs
    # about as much as the plan itself (OMPL's simplifySolution, with its B-spline pass,
    # cost several times the plan and grazed obstacles between checks more often).
    simplify: bool = False
    # Rounds of vertex reduction + partial shortcutting: bounded by steps, not by time,
    # so the same seed gives the same path on any machine.
    simplify_rounds: int = 5
    # A shortened path replaces the raw one only if it passes the planning checks this densely
    # (rad, Euclidean: at least as dense per joint as the validator's replay).
    recheck_step: float = 0.005
    near_end: float = 0.1  # rad: with is_clear, states this close to start or goal need only be valid
    # Joints with more than a turn of range (the continuous rolls, +-2 pi) are searched within
    # pi beyond the start and goal values: every pose and both ways round stay possible, and
    # RRTConnect does not wander through extra turns (paths 25% shorter, plans 25% faster).
    turn_window: bool = True

    @classmethod
    def for_time_limit(cls, seconds: float, **kw) -> "ArmMotionSettings":
        """Settings for a task's `arm_time_limit`: its work on the reference machine, time as a guard."""
        return cls(max_checks=max(1, round(seconds * CHECKS_PER_S)), time_limit=GUARD_FACTOR * seconds, **kw)


class ArmMotionPlanner:
    def __init__(self, lower: np.ndarray, upper: np.ndarray, is_valid: Callable[[np.ndarray], bool],
                 settings: ArmMotionSettings = ArmMotionSettings(),
                 is_clear: Callable[[np.ndarray], bool] | None = None, work: Counter | None = None,
                 sure: Callable[[np.ndarray], np.ndarray] | None = None):
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        if self.lower.ndim != 1 or self.upper.shape != self.lower.shape or not np.all(self.upper > self.lower):
            raise ValueError(f"joint bounds: need 1-D lower < upper of one length, got {lower!r}, {upper!r}")
        for name in ("check_step", "recheck_step", "time_limit", "max_checks"):
            if not getattr(settings, name) > 0:
                raise ValueError(f"ArmMotionSettings.{name} must be > 0, got {getattr(settings, name)}")
        self.is_valid = is_valid
        self.is_clear = is_clear
        # Sure answers of the strict check (is_clear if given, else is_valid) for many states
        # at once: 1 passes, 0 fails, -1 unknown. Motions are then checked in one call each
        # (`_SureMotions`), with the same states in the same order as OMPL's own validator.
        self.sure = sure
        self.settings = settings
        self.dim = len(self.lower)
        self.work = Counter() if work is None else work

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
        return self._solve(start, goal, seed, self._check(start, goal))

    def _near_end(self, start, goal):
        """Whether a state lies within `near_end` of start or goal (None without is_clear)."""
        if self.is_clear is None:
            return None
        near = self.settings.near_end
        return lambda q: min(np.linalg.norm(q - start), np.linalg.norm(q - goal)) <= near

    def _check(self, start, goal):
        if self.is_clear is None:
            return self.is_valid
        near = self._near_end(start, goal)
        clear, valid = self.is_clear, self.is_valid

        def check(q) -> bool:  # clear, or at least valid close to an end (a pre-grasp pose can be close)
            if clear(q):
                return True
            return near(q) and valid(q)

        return check

    def shorten(self, path: list[np.ndarray], seed: int, rounds: int | None = None) -> list[np.ndarray]:
        """A shortcut version of a valid path (the search plans unsimplified; the final plan is
        shortened once), or the path unchanged if nothing helps or the shortcut fails its recheck.

        The shortcut is checked by OMPL every `check_step` and then again, before it replaces
        the raw path, every `recheck_step` with the same checks: a shortcut is a long straight
        line close to obstacles, where a missed check would hide a collision."""
        path = [np.asarray(q, float) for q in path]
        check = self._check(path[0], path[-1])
        ss, space = self._setup(path[0], path[-1], seed, check)
        geo = og.PathGeometric(ss.getSpaceInformation())
        for q in path:
            geo.append(self._state(space, q))
        self._simplify(ss, geo, self.settings.simplify_rounds if rounds is None else rounds)
        short = self._waypoints(geo)
        if len(short) == len(path) and all(np.array_equal(a, b) for a, b in zip(short, path)):
            return path
        if not all(check(q) for q in densify(short, self.settings.recheck_step)):
            self.work["shortcuts_rejected"] += 1
            return path
        return short

    def _simplify(self, ss, path, rounds: int) -> None:
        ps = og.PathSimplifier(ss.getSpaceInformation())
        ps.reduceVertices(path)
        ps.collapseCloseVertices(path)
        for _ in range(rounds):
            # Each call tries as many times as the path has states; stop once neither helps.
            if not (ps.reduceVertices(path) | ps.partialShortcutPath(path)):
                break

    def _solve(self, start, goal, seed: int, check) -> tuple[list[np.ndarray] | None, str]:
        st = self.settings
        now = time.monotonic()
        stop_at = now + st.time_limit if st.deadline is None else min(now + st.time_limit, st.deadline)
        if now >= stop_at:
            self.work["motion_plan_time_stops"] += 1
            return None, "no path: the search's time budget ran out before this query"
        checks = [0]

        def counted(q) -> bool:
            checks[0] += 1
            return check(q)

        def tick(n: int = 1) -> None:  # n states answered without a call to check
            checks[0] += n

        ss, space = self._setup(start, goal, seed, counted, tick)
        ss.setStartAndGoalStates(self._state(space, start), self._state(space, goal))
        ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
        # The work bound decides; the clock only guards (RRTConnect evaluates this once per
        # iteration, so a query may overrun max_checks by one extension, the same on every run).
        stop = ob.PlannerTerminationCondition(lambda: checks[0] >= st.max_checks or time.monotonic() >= stop_at)
        ss.solve(stop)
        if not ss.haveExactSolutionPath():
            if checks[0] >= st.max_checks:
                return None, f"no path in {st.max_checks} validity checks"
            self.work["motion_plan_time_stops"] += 1
            if st.deadline is not None and time.monotonic() >= st.deadline:
                return None, f"no path before the search's time budget ran out ({checks[0]} validity checks)"
            return None, f"no path in {st.time_limit:g} s (time guard, {checks[0]} of {st.max_checks} validity checks)"
        path = ss.getSolutionPath()
        if st.simplify:
            self._simplify(ss, path, st.simplify_rounds)
        return self._waypoints(path), "ok"

    def _state(self, space, q):
        st = space.allocState()
        for i in range(self.dim):
            st[i] = float(q[i])
        return st

    def _waypoints(self, path) -> list[np.ndarray]:
        return [np.array([path.getState(k)[i] for i in range(self.dim)]) for k in range(path.getStateCount())]

    def _setup(self, start, goal, seed: int, check, tick=None):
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
        if self.sure is not None:
            si.setMotionValidator(_SureMotions(si, space, self, check, self._near_end(start, goal), tick))
        # Without setup() the motion validator's segment length is unset and checkMotion checks
        # no state between a motion's ends: a shortcut then passes straight through obstacles
        # (solve() sets up on its own; shortening a given path does not).
        si.setup()
        return ss, space


@lru_cache(maxsize=1024)
def _discrete_order(nd: int) -> np.ndarray:
    """The states OMPL's DiscreteMotionValidator checks on a motion cut into nd segments, in its
    order: the end (nd), then the middle of [1, nd - 1] and, breadth first, of each half."""
    order, queue = [nd], deque([(1, nd - 1)] if nd >= 2 else [])
    while queue:
        lo, hi = queue.popleft()
        mid = (lo + hi) // 2
        order.append(mid)
        if lo < mid:
            queue.append((lo, mid - 1))
        if hi > mid:
            queue.append((mid + 1, hi))
    return np.array(order, float)


class _SureMotions(ob.MotionValidator):
    """OMPL's discrete motion check (the same states, the same order, the same count), with the
    sure answers for all of a motion's states taken from one `ArmMotionPlanner.sure` call; the
    per-state check runs only where that is unsure."""

    def __init__(self, si, space, planner: "ArmMotionPlanner", check, near, tick):
        super().__init__(si)
        self.space, self.planner, self.check, self.near, self.tick = space, planner, check, near, tick
        self.dim = planner.dim

    def checkMotion(self, s1, s2) -> bool:
        dim = self.dim
        a = np.array([s1[i] for i in range(dim)])
        b = np.array([s2[i] for i in range(dim)])
        nd = self.space.validSegmentCount(s1, s2)
        steps = _discrete_order(nd)
        Q = a + (b - a) * (steps / nd)[:, None]  # OMPL's interpolation: from + (to - from) * t
        Q[0] = b
        verdict = np.empty(len(Q), np.int64)
        k = done = 0
        while k < len(Q):
            if k == done:  # the next chunk: most failing motions fail at their end or near it
                done = min(len(Q), max(1, 4 * done))
                verdict[k:done] = self.planner.sure(Q[k:done])
            unsure = np.flatnonzero(verdict[k:done] != 1)
            j = k + (int(unsure[0]) if len(unsure) else done - k)
            self._fast(j - k)  # the sure-clear run, counted as one state each
            if j == done:
                k = j
                continue
            if verdict[j] == 0 and (self.near is None or not self.near(Q[j])):
                self._fast(1)
                return False
            if not self.check(Q[j]):
                return False
            k = j + 1
        return True

    def _fast(self, n: int) -> None:
        if n:
            if self.tick is not None:
                self.tick(n)
            work = self.planner.work
            work["collision_checks"] += n
            work["collision_checks_fast"] += n


def densify(path: list[np.ndarray], step: float) -> list[np.ndarray]:
    """Waypoints no farther apart than `step` (Euclidean), for execution and rechecks."""
    out = [np.asarray(path[0], float)]
    for a, b in zip(path, path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(np.asarray(b) - a) / step)))
        out += [a + (np.asarray(b) - a) * (k / n) for k in range(1, n + 1)]
    return out
