"""The stance graph of a chair-folding task as a Gymnasium environment.

Every step goes through `StanceGraph.step`, the planner's one copy of the transition
logic, so the environment and the planner agree on what is reachable.
"""

from __future__ import annotations

import operator
from collections import Counter
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from foldenv.core.loader import ConfigError
from foldenv.core.stance import WorldState
from foldenv.envs.fold_chair_encoding import FoldChairEncoding
from foldenv.envs.task_distribution import (
    DEFAULT_MAX_EPISODE_STEPS,
    MASK_KINDS,
    DistributionOptions,  # noqa: F401  (re-exported)
    TaskDistribution,
    render_modes,
    resolve_tasks,
)
from foldenv.envs.world_owner import WorldOwner, _LazyReachability, _TaskContext
from foldenv.graph.reachability import Reachability
from foldenv.graph.stance_graph import Action, StanceGraph
from foldenv.graph.transition_cache import CachedTransition, TransitionCache, entry_problem, reach_identity
from foldenv.model.task import Task
from foldenv.sim.world import World
from planners.search import Failure


# The environment ---------------------------------------------------------------------
class FoldChairEnv(FoldChairEncoding, gym.Env, WorldOwner):
    """
    ## Description

    A two-armed robot (the PR2 by default; any robot file's arms) stands beside a folding chair
    and must fold it, one stance change or one fold
    step at a time. The environment is the planner's stance graph (`foldenv.graph.stance_graph`):
    a stance says which grasp point each gripper holds; a fold moves one object joint
    while the two grippers hold its two links. Whether an action is reachable (IK, motion
    planning, a collision-free closed-chain fold) is decided by the same
    `StanceGraph.step` the planner searches with; answers are kept in a transition cache,
    so a revisited transition costs a dictionary lookup.

    ## Action Space

    `Discrete(A * (1 + G) + 2 * J)`, A the robot's arms (its robot file's order; the PR2's
    are right, left), G the grasp points (the task's grasp list in file order, or the
    `grasps` argument), J the object joints (in the object's joint order).

    | index                 | action                                                  |
    |-----------------------|---------------------------------------------------------|
    | a (1 + G)             | arm a's gripper: release                                |
    | a (1 + G) + 1 + k     | arm a's gripper: grasp point k                          |
    | A (1 + G) + 2 j       | joint j one lattice step up (+`fold_step`, or to a limit or the goal) |
    | A (1 + G) + 2 j + 1   | joint j one lattice step down                           |

    `env.unwrapped.action_names` lists them by name. An action the current state does not
    allow (releasing a free gripper, folding while not holding both links of the joint, a
    step past a limit) or cannot reach (IK fails, no collision-free path) leaves the state
    unchanged, costs `unreachable_penalty` more and says why in `info["failure"]`; it
    never raises. An index outside the space is a programming error: it raises ValueError.

    `env.unwrapped.action_masks()` (read by sb3-contrib's MaskablePPO) gives the actions
    reachable from the current state, checked with `StanceGraph.step`, computed on first
    call and cached per state; the checked transitions go into the transition cache, so
    stepping a masked action afterwards is free. A full mask costs one reachability check
    per allowed action (a grasp with an OMPL plan takes 10-200 ms: about 1 s for the
    start state of the default chair, where every grasp of both arms is allowed). `mask="legal"` gives the cheap mask of actions the stance
    allows, unchecked. `mask_in_info=True` also puts the mask into every `info` (each new
    state then pays for its mask in `step`, even when nobody reads it).

    ## Observation Space

    `Box(0, 1, (4 J + A (G + 1) + D + 1,), float32)`, D the robot's arm joints (14 for the PR2):

    | slice                          | meaning                                                     |
    |--------------------------------|-------------------------------------------------------------|
    | [0, J)                         | object joint values, (q - lower) / (upper - lower)          |
    | [J, 2J)                        | goal values, normalized the same way                        |
    | [2J, 3J)                       | 1 where the joint is at its goal value                      |
    | [3J, 4J)                       | 1 where both grippers hold the joint's two links (it can fold) |
    | [4J + a (G + 1), 4J + (a + 1) (G + 1)) | arm a's grasp, one-hot over the G grasps, then free |
    | next D                         | arm joints (arm by arm), normalized by the URDF limits (continuous joints by two turns) |
    | last                           | steps taken / `horizon`, capped at 1                        |

    ## Rewards

    `-step_cost` (1) per step, `-unreachable_penalty` (1) more when the action was not
    allowed or not reachable, and `+goal_bonus` (50) on the step that reaches the goal.

    ## Starting State

    Every gripper free, the arms at their home pose (the robot file's), the object at the start
    values of a task drawn from the task distribution with `self.np_random` (the default
    distribution is the single default task: the chair unfolded).
    `reset(options={"task": Task or path})` fixes the task for that episode.

    ## Episode End

    - Termination: every object joint is at its goal value (`StanceGraph.is_goal`).
    - Truncation: the time limit, `max_episode_steps` in the registered spec (60).

    ## Arguments

    - `tasks` ("fold_chair"): a task file, a task-suite file, a config name from
      configs/tasks, or a list of those; with `start_steps`, `goal_steps`, `base_jitter`
      and `chair_variants` these form the `TaskDistribution` (see its docstring), or pass
      `distribution=` a TaskDistribution directly.
    - `grasps` (None: all): grasp ids the action space offers, a subset of the task's list.
    - `mask` ("reachable"), `mask_in_info` (False): see Action Space.
    - `cache` (None): a `TransitionCache` to share between environments, or False to check
      every step afresh; `cache_file` (None): a JSON-lines file the cache loads and appends to.
    - `step_cost`, `unreachable_penalty`, `goal_bonus`: see Rewards.
    - `horizon` (None: the registered `max_episode_steps`, 60): the step count the
      observation's last entry is divided by. `gym.make(..., max_episode_steps=N)` does not
      tell the environment about N: pass `horizon=N` with it.
    - `render_mode`: None, "rgb_array" (pybullet's TinyRenderer, headless, 480x360) or
      "human" (pybullet's GUI; needs a display: without DISPLAY it raises RuntimeError, and
      the instance's `metadata["render_modes"]` leaves it out).

    Outcomes are a function of the environment's history of checks as well as of the
    seed: the stance graph samples each grasp solution once per intersection and the cache
    keeps the first answer for a transition. The same seed and the same calls (including
    `action_masks`) give the same rollout.

    `info` holds `action` (its name), `failure` and `failure_kind` (None when it went
    through), `transition` (grasp, release, fold or None), `stance`, `object_q`,
    `is_success`, and `work`: the reachability checks made since the last step, the cache
    hits, and the world's work counters' increase (IK solves, collision checks, ...).

    ## Version History

    - v0: initial version.

    ## Example

    ```python
    import gymnasium as gym
    import foldenv  # registers foldenv/FoldChair-v0

    env = gym.make("foldenv/FoldChair-v0", render_mode="rgb_array")
    obs, info = env.reset(seed=0)
    mask = env.unwrapped.action_masks()
    obs, reward, terminated, truncated, info = env.step(int(mask.nonzero()[0][0]))
    ```
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 4}

    def __init__(self, tasks: str | Sequence[str] = "fold_chair", *,
                 start_steps: int = 0, goal_steps: int = 0,
                 base_jitter: Sequence[float] | None = None,
                 chair_variants: Sequence[dict] | None = None,
                 distribution: TaskDistribution | None = None,
                 grasps: Sequence[str] | None = None,
                 mask: str = "reachable", mask_in_info: bool = False,
                 cache: TransitionCache | bool | None = None, cache_file: str | None = None,
                 step_cost: float = 1.0, unreachable_penalty: float = 1.0, goal_bonus: float = 50.0,
                 horizon: int | None = None, render_mode: str | None = None):
        # The class lists every mode; an instance lists those this machine can show, so a
        # checker trying each mode (gymnasium's check_env) skips 'human' on a headless machine.
        self.metadata = {**type(self).metadata, "render_modes": render_modes()}
        if render_mode == "human" and "human" not in self.metadata["render_modes"]:
            raise RuntimeError("render_mode='human' opens pybullet's GUI, which needs a display, but DISPLAY is "
                               "not set; use render_mode='rgb_array' (headless) instead")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r}; choose one of {self.metadata['render_modes']} or None")
        if mask not in MASK_KINDS:
            raise ValueError(f"mask={mask!r}; choose one of {MASK_KINDS}")
        self.render_mode = render_mode
        self.distribution = distribution or TaskDistribution(tasks, start_steps, goal_steps, base_jitter,
                                                             chair_variants)
        self.mask_kind = mask
        self.mask_in_info = bool(mask_in_info)
        self.step_cost = float(step_cost)
        self.unreachable_penalty = float(unreachable_penalty)
        self.goal_bonus = float(goal_bonus)
        if horizon is not None and int(horizon) < 1:
            raise ValueError(f"horizon={horizon!r} must be a positive number of steps")
        self.horizon = None if horizon is None else int(horizon)
        if isinstance(cache, TransitionCache) and cache_file is not None:
            raise ValueError("give cache (a TransitionCache) or cache_file, not both")
        if cache is False:
            self.cache = None
        elif isinstance(cache, TransitionCache):
            self.cache = cache
        else:
            self.cache = TransitionCache(cache_file)
        self._own_cache = self.cache is not None and not isinstance(cache, TransitionCache)

        all_grasps = self.distribution.grasp_ids
        if grasps is None:
            self.grasp_ids = list(all_grasps)
        else:
            unknown = sorted(set(grasps) - set(all_grasps))
            if unknown:
                raise ConfigError(f"grasps: unknown grasp id(s) {unknown}; the task's are {all_grasps}")
            self.grasp_ids = [g for g in all_grasps if g in set(grasps)]  # file order
        self.joint_names = list(self.distribution.joint_names)
        G, J = len(self.grasp_ids), len(self.joint_names)
        self._grasp_slot = {g: k for k, g in enumerate(self.grasp_ids)}

        # (kind, arm or joint index, grasp id or direction) per action index.
        self._table: list[tuple] = []
        self.robot = self.distribution.robot
        A = len(self.robot.arm_names)
        for arm in self.robot.arm_names:
            self._table.append(("release", arm, None))
            self._table += [("grasp", arm, g) for g in self.grasp_ids]
        for j in range(J):
            self._table += [("fold", j, +1), ("fold", j, -1)]
        self._index_of = {entry: i for i, entry in enumerate(self._table)}
        self.action_names = [self._name(i) for i in range(len(self._table))]
        self.action_space = spaces.Discrete(len(self._table))
        self._n_obs = 4 * J + A * (G + 1) + self.robot.dof + 1
        self.observation_space = spaces.Box(0.0, 1.0, (self._n_obs,), np.float32)
        self._arm_lo, self._arm_hi = self.robot.limits()
        self._arm_span = self._arm_hi - self._arm_lo

        self._contexts: dict[Task, _TaskContext] = {}
        self._identities: dict[Task, str] = {}
        self._indexes: dict[str, Any] = {}  # reach identity -> IntersectionIndex shared by its graphs
        self._world: World | None = None
        self._reaches: dict[int, Reachability] = {}  # seed -> Reachability on self._world
        self._ctx: _TaskContext | None = None
        self._state: WorldState | None = None
        self._steps = 0
        self._pending: Counter = Counter()
        self._world_work: Counter = Counter()

    # Names ---------------------------------------------------------------------------
    def _name(self, i: int) -> str:
        kind, a, b = self._table[i]
        if kind == "release":
            return f"{a} gripper: release"
        if kind == "grasp":
            return f"{a} gripper: grasp {b}"
        return f"fold {self.joint_names[a]} {'up' if b > 0 else 'down'} one step"

    def describe_action(self, i: int) -> str:
        """The action's name, with where a fold step would go from the current state."""
        kind, a, b = self._table[self._index(i)]
        if kind != "fold" or self._state is None:
            return self.action_names[i]
        v = self._state.object_q[a]
        t = self._ctx.graph.step_value(a, v, b)
        where = "at its limit" if t is None else f"{v:.3f} -> {t:.3f}"
        return f"{self.action_names[i]} ({where})"

    @property
    def task(self) -> Task | None:
        return None if self._ctx is None else self._ctx.task

    @property
    def state(self) -> WorldState | None:
        """The current world state (stance, object and robot joint values)."""
        return self._state

    @property
    def steps(self) -> int:
        """Steps taken in this episode."""
        return self._steps

    @property
    def graph(self) -> StanceGraph | None:
        return None if self._ctx is None else self._ctx.graph

    # World and graph -----------------------------------------------------------------
    def _identity(self, task: Task) -> str:
        if task not in self._identities:
            self._identities[task] = reach_identity(task)
        return self._identities[task]

    def _context(self, task: Task) -> _TaskContext:
        ctx = self._contexts.get(task)
        if ctx is not None:
            return ctx
        missing = [g for g in self.grasp_ids if g not in task.scene.grasps]
        if list(task.scene.articulated.joint_names) != self.joint_names or missing:
            raise ConfigError(f"task {task.name} ({task.source}) does not fit this environment's action space: "
                              f"joints {task.scene.articulated.joint_names} vs {self.joint_names}, "
                              f"missing grasps {missing}")
        identity = self._identity(task)
        graph = StanceGraph(task, _LazyReachability(self, task))
        graph.index = self._indexes.setdefault(identity, graph.index)
        obj = task.scene.articulated
        lower, upper = obj.lower, obj.upper
        span = np.where(upper - lower > 0, upper - lower, 1.0)
        goal = np.array(task.goal)
        if len(self._contexts) >= 256:  # a wide distribution: drop the oldest
            self._contexts.pop(next(iter(self._contexts)))
        ctx = _TaskContext(task, identity, graph, lower, span, np.clip((goal - lower) / span, 0, 1))
        self._contexts[task] = ctx
        return ctx

    # Actions -------------------------------------------------------------------------
    def _index(self, action) -> int:
        try:
            if isinstance(action, (bool, np.bool_)):
                raise TypeError
            i = operator.index(action)
        except TypeError:
            raise ValueError(f"action {action!r} is not in {self.action_space}: give an integer index "
                             f"0..{self.action_space.n - 1}") from None
        if not 0 <= i < self.action_space.n:
            raise ValueError(f"action {i} is not in {self.action_space}: give an integer index "
                             f"0..{self.action_space.n - 1}")
        return i

    def _graph_action(self, ctx: _TaskContext, state: WorldState, i: int) -> Action | Failure:
        """The stance-graph Action for index i in `state`, or why the stance does not allow it."""
        kind, a, b = self._table[i]
        graph = ctx.graph
        if kind == "release":
            action = Action("release", a)
        elif kind == "grasp":
            action = Action("grasp", a, b)
        else:
            joint = graph.obj.joints[a]
            if not graph.may_move(state.stance, a):
                return Failure(f"not allowed in stance {state.stance}: {joint.name} folds only while the grippers "
                               f"hold {joint.parent} and {joint.child}", "illegal")
            target = graph.step_value(a, state.object_q[a], b)
            if target is None:
                return Failure(f"{joint.name} is at its {'upper' if b > 0 else 'lower'} limit", "illegal")
            return Action("fold", joint=joint.name, target=target)
        if graph.target(state, action) is None:
            return graph.step(state, action)  # the graph's own "not allowed" Failure; no check is made
        return action

    def _check(self, ctx: _TaskContext, state: WorldState, action: Action):
        """The action's outcome from state: from the cache, else one StanceGraph.step (counted)."""
        key = None
        if self.cache is not None:
            key = TransitionCache.key(ctx.identity, state, action)
            out = self.cache.get(key, lambda o: entry_problem(ctx.graph, state, action, o))
            if out is not None:
                self._pending["cache_hits"] += 1
                return out
        before = Counter(self._world.work) if self._world is not None else Counter()
        out = ctx.graph.step(state, action)
        self._pending["reachability_checks"] += 1
        self._world_work.update(Counter(self._world.work) - before)
        if not isinstance(out, Failure):
            out = CachedTransition(out.kind, out.end)
        if self.cache is not None:
            out = self.cache.put(key, out)
        return out

    def plan_actions(self, plan) -> list[int]:
        """Action indices that replay a planner's plan (`planners.search.PlanStep`s) in this env.

        Call after `reset` with the plan's task. A fold from v to v' becomes one index per
        lattice step between them (to where the planner's fold really ended).
        """
        self._require_reset()
        graph = self._ctx.graph
        out = []
        for step in plan:
            a = step.action
            if a.kind != "fold":
                entry = (a.kind, a.arm, a.grasp if a.kind == "grasp" else None)
                if entry not in self._index_of:
                    raise ValueError(f"{a.label()} is not in this environment's action space")
                out.append(self._index_of[entry])
                continue
            j = graph.obj.joint_names.index(a.joint)
            v, end = step.state_before.object_q[j], step.state_after.object_q[j]
            d = 1 if end > v else -1
            while abs(v - end) > graph.resolution / 2:
                v = graph.step_value(j, v, d)
                if v is None or (v - end) * d > graph.resolution / 2:
                    raise ValueError(f"{a.label()}: {end:.3f} is not on {a.joint}'s lattice")
                out.append(self._index_of[("fold", j, d)])
        return out

    def _horizon(self) -> int:
        if self.horizon is not None:
            return self.horizon
        spec = self.spec  # the registered spec: gym.make(max_episode_steps=...) does not update it
        return int(spec.max_episode_steps) if spec is not None and spec.max_episode_steps else DEFAULT_MAX_EPISODE_STEPS

    def _info(self, **extra) -> dict:
        info = {"stance": self._state.stance.label(self.robot.arm_names), "object_q": self._state.object_q, **extra}
        if self.mask_in_info:
            info["action_mask"] = self.action_masks()
        # The work since the last step: this step's check and any masks computed in between.
        info["work"] = {"reachability_checks": self._pending["reachability_checks"],
                        "cache_hits": self._pending["cache_hits"], "world": dict(self._world_work)}
        self._pending.clear()
        self._world_work = Counter()
        return info

    # Gymnasium API -------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        task = (options or {}).get("task")
        if task is None:
            task = self.distribution.sample(self.np_random)
        elif not isinstance(task, Task):
            task = resolve_tasks(task)[0]
        self._ctx = self._context(task)
        self._state = self._ctx.graph.start()
        self._steps = 0
        info = self._info(task=task.name, is_success=False)
        if self.render_mode == "human":
            self.render()
        return self._obs(), info

    def step(self, action):
        i = self._index(action)
        self._require_reset()
        ctx, state = self._ctx, self._state
        out = self._graph_action(ctx, state, i)
        if not isinstance(out, Failure):
            out = self._check(ctx, state, out)
        reward = -self.step_cost
        if isinstance(out, Failure):
            reward -= self.unreachable_penalty
            failure, kind, transition = out.reason, out.kind, None
        else:
            self._state = out.end
            failure, kind, transition = None, None, out.kind
        self._steps += 1
        terminated = ctx.graph.is_goal(self._state)
        if terminated:
            reward += self.goal_bonus
        info = self._info(action=self.action_names[i], failure=failure, failure_kind=kind,
                          transition=transition, is_success=terminated)
        if self.render_mode == "human":
            self.render()
        return self._obs(), reward, terminated, False, info

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() was called without a render_mode; pass render_mode='rgb_array' "
                            "(or 'human') to the environment")
            return None
        self._require_reset()
        reach = self._reachability(self._ctx.task)
        world = self._world
        if self.render_mode == "human":
            reach.place(self._state)  # left in place: the GUI shows it
            return None
        with world.saved():
            reach.place(self._state)
            return world.render()

    def close(self):
        self._close_world()
        if self._own_cache and self.cache is not None:
            self.cache.close()
        super().close()
