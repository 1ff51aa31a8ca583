"""The stance graph of one task: its transitions (regrasps and fold motions) as actions.

The planner searches it (it is a `planners.search.SearchProblem`) and the Gymnasium
environment steps it: both go through `StanceGraph.step`, so there is one copy of the
transition logic.

- Regrasps change one gripper at a time: release, or grasp a point the other gripper is
  not holding, on a link some joint's hold rule needs (`foldenv.model.rules.links_to_hold`).
  World states valid in both stances of a regrasp are sampled (IK for the
  new grasp, the rest of the robot unchanged) and kept in an `IntersectionIndex`.
- Fold motions move one object joint while it is held as its rule says (`foldenv.model.rules`:
  both its links, or its child link). Object values live on a lattice of the joint's
  fold step (`Task.fold_steps`: rad or m by joint type) from the start that also holds the
  goal and the limits; a fold goes toward a target and stops at the last lattice value it can reach.
- Sampling is capped (`samples_per_intersection`), so a refused grasp is refused only as
  far as its samples went: it comes back as a capped Failure, and `relax()` doubles the
  cap when the search runs out of other edges (`planners.search`). A grasp point beyond
  the arm's reach is refused outright: no number of samples helps there.
- Base moves (a mobile robot with several placements, `foldenv.graph.base_moves`): when no
  gripper holds the object the base may drive to another placement; a state's
  `Configuration.base` says where it stands, and its transitions are checked there.
- A plan being repaired (an executor replanning in a world a little off the plan's) gives the
  arm joints where it took each grasp (`grasp_seeds`): a grasp's first IK sample starts there,
  so it lands on the plan's arm solution (one it knows is collision-free) rather than on the
  nearest one to wherever the arm is; `max_cap` bounds how far `relax()` raises the cap.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Iterator
from dataclasses import dataclass, replace

import numpy as np

from foldenv.core.stance import Configuration, Stance, WorldState
from foldenv.graph.base_moves import BaseMoves
from foldenv.graph.reachability import Reachability, Transition
from foldenv.model.rules import links_to_hold, may_move
from foldenv.model.task import Task
from planners.search import Failure, SearchStats, Success, summarize_failures


@dataclass(frozen=True)
class Action:
    """A transition of the stance graph. Fold actions carry a target value of their joint."""

    kind: str  # grasp | release | fold | drive
    arm: str | None = None
    grasp: str | None = None
    joint: str | None = None
    target: float | None = None
    base: int | None = None  # a drive's placement

    def label(self) -> str:
        if self.kind == "drive":
            return f"drive the base to placement {self.base}"
        if self.kind == "grasp":
            return f"{self.arm} gripper: grasp {self.grasp}"
        if self.kind == "release":
            return f"{self.arm} gripper: release"
        return f"fold {self.joint} to {self.target:.3f}"


@dataclass(frozen=True)
class GraspSeed:
    """Where a plan had `arm`'s joints when it held `grasp` with the object at `object_q`."""

    arm: str
    grasp: str
    object_q: tuple[float, ...]
    arm_q: tuple[float, ...]


def _seed(*parts) -> int:
    return int.from_bytes(hashlib.sha1(repr(parts).encode()).digest()[:8], "little")


class IntersectionIndex:
    """Sampled grasp solutions that world states in two adjacent stances share.

    A regrasp from stance S to stance T (one gripper takes grasp g) passes through a
    world state valid in both: the object at its configuration, the arm at an IK
    solution for g, the rest of the robot as it is. The arm's joints depend only on
    (arm, g, object configuration), so they are indexed by that: every pair of stances
    whose intersection holds that grasp reuses them. At most `limit` samples are drawn
    per key, so revisiting an intersection does not sample again.
    """

    def __init__(self, limit: int):
        self.limit = max(1, int(limit))
        self._samples: dict[tuple, list[tuple[float, ...]]] = {}
        self._tries: dict[tuple, int] = {}
        self.last_failure: dict[tuple, Failure] = {}

    def samples(self, key: tuple) -> list[tuple[float, ...]]:
        return self._samples.get(key, [])

    def tries(self, key: tuple) -> int:
        return self._tries.get(key, 0)

    def full(self, key: tuple) -> bool:
        return self._tries.get(key, 0) >= self.limit

    def add(self, key: tuple, arm_q: tuple[float, ...] | Failure) -> None:
        """Record one sampling attempt: the arm's joints, or why it produced none."""
        self._tries[key] = self._tries.get(key, 0) + 1
        if isinstance(arm_q, Failure):
            self.last_failure[key] = arm_q
        else:
            self._samples.setdefault(key, []).append(tuple(arm_q))

    def __len__(self) -> int:
        return sum(len(v) for v in self._samples.values())


class StanceGraph:
    """The stance graph of a task, with reachability checks by `Reachability`."""

    def __init__(self, task: Task, reach: Reachability, start: WorldState | None = None,
                 grasp_seeds: list[GraspSeed] | None = None, max_cap: int | None = None,
                 moves: BaseMoves | None = None):
        self.task = task
        # The placements the base may drive between (None or one: it stays where the task has it).
        self.moves = moves if moves is not None and len(moves) > 1 else None
        # Where the search starts: the task's start (robot at HOME, nothing held) unless given,
        # e.g. an executor replanning from the stance and joints the robot is in.
        self._start = start
        self.reach = reach
        self.obj = reach.obj
        # Grasps on links no joint's rule needs held (a cabinet's fixed body) are never tried.
        needed = links_to_hold(self.obj.joints)
        self.grasp_ids = [g for g, gp in reach.grasps.items() if gp.link in needed]
        self.robot = reach.robot
        self.arms = self.robot.arm_names
        task.check_lattice()  # a task built in memory (a finer replanning step) is bounded too
        self.steps = task.fold_steps()  # per joint
        self.index = IntersectionIndex(task.budget.samples_per_intersection)
        self.goal = np.array(task.goal)
        self.resolution = Configuration(Stance(), task.start).resolution
        self._lattices = [self._lattice(j) for j in range(len(self.obj.joints))]  # fixed per task
        # (state key, intersection key) -> (samples tried from that state, last failure): a
        # re-check after relax() tries only the samples added since (the rest are deterministic).
        self._tried: dict[tuple, tuple[int, Failure | None]] = {}
        self._capped = False  # a grasp was refused with its intersection at the cap
        # time.monotonic() past which a grasp check samples no more (the search's time budget):
        # at a large cap one check could otherwise sample for many seconds past it.
        self.deadline: float | None = None
        self.grasp_seeds: dict[tuple[str, str], list[GraspSeed]] = {}
        for gs in grasp_seeds or ():
            self.grasp_seeds.setdefault((gs.arm, gs.grasp), []).append(gs)
        self.max_cap = max_cap

    # SearchProblem -------------------------------------------------------------------
    def start(self) -> WorldState:
        if self._start is not None:
            return self._start
        return WorldState(Configuration(Stance(), tuple(self.task.start)), self.robot.home_q())

    def is_goal(self, state: WorldState) -> bool:
        return bool(np.all(np.abs(np.array(state.object_q) - self.goal) <= self.resolution / 2))

    def key(self, state: WorldState):
        return state.config.key()

    def reach_at(self, state: WorldState) -> Reachability:
        """The checks of transitions from `state`: at its placement."""
        return self.reach if self.moves is None else self.moves.reach(state)

    def candidates(self, state: WorldState) -> Iterator[tuple[Action, WorldState]]:
        for action in self.actions(state):
            target = self.target(state, action)
            if target is not None:
                yield action, target

    def reachable(self, state: WorldState, action: Action, target: WorldState) -> Success | Failure:
        out = self.transition(state, action, target)
        return out if isinstance(out, Failure) else Success(out, out.end)

    def relax(self) -> bool:
        """Double the sampling cap if a grasp was refused at it (`planners.search.Relaxable`)."""
        if not self._capped or (self.max_cap is not None and self.index.limit >= self.max_cap):
            return False
        self.index.limit *= 2
        self._capped = False
        return True

    def caps(self) -> str:
        return f"sampling cap {self.index.limit}"

    def explain(self, stats: SearchStats) -> str:
        """Why no goal was reached, in the stance graph's words."""
        if stats.nodes_reached <= 1 and not self.start().stance.held():
            return f"no grasp reachable from this placement: {summarize_failures(stats)}"
        return summarize_failures(stats)

    # Actions -------------------------------------------------------------------------
    def actions(self, state: WorldState) -> list[Action]:
        """The transitions that the stance allows (reachability not yet checked)."""
        out = []
        stance = state.stance
        for arm in self.arms:
            held = stance.grasp(arm)
            if held is not None:
                out.append(Action("release", arm))
            else:  # a grasp point another gripper holds is taken
                out += [Action("grasp", arm, g) for g in self.grasp_ids if not stance.holds(g)]
        for j, joint in enumerate(self.obj.joints):
            if self.may_move(stance, j):
                v = state.object_q[j]
                for target in self.fold_targets(j, v):
                    out.append(Action("fold", joint=joint.name, target=target))
        if self.moves is not None and not stance.held():
            out += [Action("drive", base=k) for k in range(len(self.moves)) if k != state.config.base]
        return out

    def may_move(self, stance: Stance, j: int) -> bool:
        """Whether joint j may fold in this stance (its hold rule, `foldenv.model.rules.may_move`)."""
        return may_move(stance.held(), self.reach.grasps, self.obj.joints[j])

    def lattice(self, j: int) -> np.ndarray:
        """The values joint j may take: start + k*step (its own step), plus its goal value and limits."""
        return self._lattices[j]

    def _lattice(self, j: int) -> np.ndarray:
        joint = self.obj.joints[j]
        s, step = self.task.start[j], self.steps[j]
        ks = np.arange(np.floor((joint.lower - s) / step), np.ceil((joint.upper - s) / step) + 1)
        vals = np.round((s + ks * step) / self.resolution) * self.resolution
        # Rounded first, then clipped: a value rounded past a limit (1.711 > 1.7108) is the limit.
        vals = np.concatenate([vals, [joint.lower, joint.upper, self.goal[j]]])
        return np.unique(np.clip(vals, joint.lower, joint.upper))

    def fold_targets(self, j: int, v: float) -> list[float]:
        """Where a fold of joint j from v heads: toward the goal value, else to a limit."""
        joint = self.obj.joints[j]
        g = self.goal[j]
        eps = self.resolution / 2
        up = g if g > v + eps else joint.upper
        down = g if g < v - eps else joint.lower
        return [float(t) for t in (up, down) if abs(t - v) > eps]

    def step_value(self, j: int, v: float, direction: int) -> float | None:
        """The neighbouring lattice value of joint j from v (direction +1 or -1), or None at a limit."""
        lat = self.lattice(j)
        eps = self.resolution / 2
        nxt = lat[lat > v + eps] if direction > 0 else lat[lat < v - eps][::-1]
        return float(nxt[0]) if len(nxt) else None

    def target(self, state: WorldState, action: Action) -> WorldState | None:
        """The configuration an action heads for (robot joints left open), or None if it is illegal."""
        stance, q, config = state.stance, state.object_q, state.config
        if action.arm is not None and action.arm not in self.robot.arms:
            return None
        if action.kind == "release":
            if stance.grasp(action.arm) is None:
                return None
            return WorldState(replace(config, stance=stance.with_grasp(action.arm, None)))
        if action.kind == "grasp":
            if stance.grasp(action.arm) is not None or stance.holds(action.grasp) or action.grasp not in self.reach.grasps:
                return None
            return WorldState(replace(config, stance=stance.with_grasp(action.arm, action.grasp)))
        if action.kind == "fold":
            j = self.obj.joint_names.index(action.joint)
            new_q = list(q)
            new_q[j] = action.target
            return WorldState(replace(config, object_q=tuple(new_q)))
        if action.kind == "drive":
            if self.moves is None or stance.held() or action.base is None or action.base == config.base \
                    or not 0 <= action.base < len(self.moves):
                return None
            return WorldState(replace(config, base=action.base))
        return None

    # Transitions ---------------------------------------------------------------------
    def transition(self, state: WorldState, action: Action, target: WorldState) -> Transition | Failure:
        if action.kind == "grasp":
            return self._grasp(state, action, target)
        if action.kind == "fold":
            return self._fold(state, action, target)
        if action.kind == "drive":
            return self.moves.drive(state, action.base)
        return self.reach_at(state).reachable(state, target)

    def _grasp(self, state: WorldState, action: Action, target: WorldState) -> Transition | Failure:
        """Try the intersection's sampled grasp solutions, sampling more up to the index's limit."""
        arm = action.arm
        slot = self.robot.slot(arm)
        reach = self.reach_at(state)
        key = (arm, action.grasp, target.config.key()[1]) + ((state.config.base,) if state.config.base else ())
        kin = reach.arms[arm]
        gap = np.linalg.norm(reach.grasp_target(action.grasp, target.object_q)[:3, 3] - kin.shoulder)
        if gap > kin.reach:  # IK rejects it too: sampling more would never help
            return Failure(f"out of reach: grasp {action.grasp} is {gap:.2f} m from the {arm} shoulder "
                           f"(reach {kin.reach:.2f} m)", "ik")
        memo = (state.key(), key)
        tried, last = self._tried.get(memo, (0, None))
        while True:
            samples = self.index.samples(key)
            if tried < len(samples):
                robot = list(state.robot_q)
                robot[slot] = samples[tried]
                tried += 1
                out = reach.reachable(state, WorldState(target.config, tuple(robot)))
                if not isinstance(out, Failure):
                    return out
                last = out
                continue
            if self.index.full(key) or (self.deadline is not None and time.monotonic() >= self.deadline):
                break
            n = self.index.tries(key)
            rng = np.random.default_rng([reach.seed, _seed(key, n) % (2**63)])
            # The first sample starts IK from where a plan being repaired took this grasp, else from
            # the arm's current joints; later ones from random ones.
            seed_q = self._first_seed(arm, action.grasp, target.object_q, state) if n == 0 \
                else reach.arms[arm].sample(rng)
            self.index.add(key, reach.grasp_ik(arm, action.grasp, target.object_q, seed_q, rng))
        self._tried[memo] = (tried, last)
        self._capped = True
        out = last or self.index.last_failure.get(key) or Failure(f"no grasp sampled for {action.label()}", "ik")
        return replace(out, capped=True)

    def _first_seed(self, arm: str, grasp: str, object_q, state: WorldState) -> np.ndarray:
        seeds = self.grasp_seeds.get((arm, grasp))
        if not seeds:
            return np.array(state.robot_q[self.robot.slot(arm)])
        near = min(seeds, key=lambda gs: float(np.abs(np.subtract(gs.object_q, object_q)).max()))
        return np.array(near.arm_q)

    def _fold(self, state: WorldState, action: Action, target: WorldState) -> Transition | Failure:
        """Fold toward the target; a chain that cannot get there stops at the last lattice value it passed."""
        j = self.obj.joint_names.index(action.joint)
        v = state.object_q[j]
        direction = 1 if action.target > v else -1
        stops = []
        x = self.step_value(j, v, direction)
        while x is not None and (x - action.target) * direction < -self.resolution / 2:
            q = list(state.object_q)
            q[j] = x
            stops.append(q)
            x = self.step_value(j, x, direction)
        return self.reach_at(state).reachable(state, target, stops=stops)

    # For the environment -------------------------------------------------------------
    def step(self, state: WorldState, action: Action) -> Transition | Failure:
        """One environment step: the action's transition from state, or why not."""
        target = self.target(state, action)
        if target is None:
            return Failure(f"not allowed in stance {state.stance}: {action.label()}", "illegal")
        return self.transition(state, action, target)
