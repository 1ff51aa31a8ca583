"""The stance graph as a Gymnasium environment whose actions are its candidate transitions.

Where `foldenv/FoldChair-v0` numbers actions by grasp index (one object, one grasp list),
this environment offers the candidate set the search pushes (`StanceGraph.candidates`),
each candidate described by `foldenv.envs.candidates` features, as a padded, masked array; the
action picks a slot. Any object, grasp list and robot fit the same spaces.
"""

from __future__ import annotations

import operator
from collections import Counter
from collections.abc import Sequence

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from foldenv.core.loader import ConfigError
from foldenv.core.stance import WorldState
from foldenv.envs.candidates import FEATURE_BOUND, N_FEATURES, CandidateFeatures, CheckHistory, as_rows
from foldenv.envs.fold_chair import WorldOwner, _LazyReachability, resolve_tasks
from foldenv.graph.stance_graph import StanceGraph
from foldenv.model.task import Task
from planners.search import Failure

DEFAULT_MAX_CANDIDATES = 128


class FoldCandidatesEnv(gym.Env, WorldOwner):
    """
    ## Description

    A robot must bring an articulated object (a folding chair, a chest of drawers, a
    drop-leaf table: any task file) from its start to its goal configuration, one stance
    change or one fold at a time, by choosing among the candidate transitions of its
    stance graph. A chosen transition is checked with the planner's own
    `StanceGraph.reachable` (IK, motion planning, closed-chain folds; counted in
    `env.unwrapped.work`); outcomes are kept per state and action, so a repeated choice is
    free (and `info` stays the same for the same seed and actions, as Gymnasium's checker asks).

    ## Action Space

    `Discrete(max_candidates)`: slot i is the i-th candidate of the current state, in the
    search's order (`StanceGraph.candidates`). `action_masks()` marks the real candidates;
    choosing an empty slot leaves the state unchanged and is penalised like an unreachable
    candidate (MaskablePPO never does). An index outside the space raises ValueError.

    ## Observation Space

    `Box(-10, 10, (max_candidates, 1 + F), float32)`, F = `len(foldenv.envs.candidates.FEATURES)`:

    | column  | meaning                                                                 |
    |---------|-------------------------------------------------------------------------|
    | 0       | 1 for a real candidate, 0 for padding (padding rows are all 0)          |
    | 1 + f   | feature f of `foldenv.envs.candidates.FEATURES` (clipped to +-10)            |

    The search depth feature counts the transitions taken in this episode (as the search
    counts them from its start), not the attempts; the history features (`refused_here`,
    `refused_before`, `passed_before`) count this episode's attempts, as a search counts its checks.

    ## Rewards

    `-step_cost` (1) per step, `-unreachable_penalty` (1) more when the candidate was not
    reachable, and `+goal_bonus` (50) on the step that reaches the goal.

    ## Starting State

    Every gripper free, the arms at home, the object at the start of a task drawn uniformly
    from `tasks` with `self.np_random`; `reset(options={"task": Task or path})` fixes it.

    ## Episode End

    - Termination: every object joint at its goal value (`StanceGraph.is_goal`).
    - Truncation: `max_episode_steps` in the registered spec (40).

    ## Arguments

    - `tasks` ("fold_chair"): task files, suite files, config names, Tasks, or a list of
      those (objects, grasp lists and robots may differ between them).
    - `max_candidates` (128): the slots; a state with more candidates raises ConfigError
      naming the task.
    - `step_cost`, `unreachable_penalty`, `goal_bonus`: see Rewards.

    ## Version History

    - v0: initial version.

    ## Example

    ```python
    import gymnasium as gym
    import foldenv  # registers foldenv/FoldCandidates-v0

    env = gym.make("foldenv/FoldCandidates-v0", tasks=["fold_chair", "chest_of_drawers"])
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(int(env.unwrapped.action_masks().nonzero()[0][0]))
    ```
    """

    metadata = {"render_modes": []}

    def __init__(self, tasks: str | Task | Sequence[str | Task] = "fold_chair", *,
                 max_candidates: int = DEFAULT_MAX_CANDIDATES, step_cost: float = 1.0,
                 unreachable_penalty: float = 1.0, goal_bonus: float = 50.0):
        self.tasks = resolve_tasks(tasks)
        if int(max_candidates) < 1:
            raise ValueError(f"max_candidates={max_candidates!r} must be a positive number of slots")
        self.max_candidates = int(max_candidates)
        self.step_cost, self.unreachable_penalty, self.goal_bonus = \
            float(step_cost), float(unreachable_penalty), float(goal_bonus)
        self.action_space = spaces.Discrete(self.max_candidates)
        self.observation_space = spaces.Box(-FEATURE_BOUND, FEATURE_BOUND, (self.max_candidates, 1 + N_FEATURES),
                                            np.float32)
        self._world, self._reaches = None, {}
        self._contexts: dict[Task, tuple[StanceGraph, CandidateFeatures, dict]] = {}
        self._task: Task | None = None
        self._state: WorldState | None = None
        self._depth = 0
        self._history = CheckHistory()
        self._cands: list = []
        self._obs: np.ndarray | None = None
        self.work: Counter = Counter()  # reachability checks made and answers reused, since construction

    # For planners and training -----------------------------------------------------------
    def context(self, task: Task) -> tuple[StanceGraph, CandidateFeatures]:
        """The task's stance graph (its checks build the world on demand) and its features."""
        if task not in self._contexts:
            if len(self._contexts) >= 256:
                self._contexts.pop(next(iter(self._contexts)))
            graph = StanceGraph(task, _LazyReachability(self, task))
            self._contexts[task] = (graph, CandidateFeatures(graph), {})
        graph, feats, _ = self._contexts[task]
        return graph, feats

    def encode(self, features: np.ndarray, task: Task | None = None) -> np.ndarray:
        """Candidate features (n, F) as an observation: padded to the slots, flagged, clipped."""
        n = len(features)
        if n > self.max_candidates:
            where = f"task {task.name} ({task.source})" if task is not None else "a state"
            raise ConfigError(f"{where} offers {n} candidate transitions, more than max_candidates="
                              f"{self.max_candidates}: raise max_candidates")
        obs = np.zeros(self.observation_space.shape, np.float32)
        obs[:n] = as_rows(features)
        return obs

    def observation_of(self, task: Task, state: WorldState, depth: int = 0,
                       history: CheckHistory | None = None) -> tuple[list, np.ndarray]:
        """The candidates of `state` in `task` and the observation that offers them."""
        cands, feats = self.context(task)[1].describe(state, depth, history=history)
        return cands, self.encode(feats, task)

    # Gymnasium API --------------------------------------------------------------------------
    @property
    def state(self) -> WorldState | None:
        return self._state

    @property
    def task(self) -> Task | None:
        return self._task

    def action_masks(self) -> np.ndarray:
        if self._state is None:
            raise RuntimeError("call reset() before step() or action_masks()")
        mask = np.zeros(self.max_candidates, bool)
        mask[:len(self._cands)] = True
        return mask

    def _observe(self) -> np.ndarray:
        self._cands, self._obs = self.observation_of(self._task, self._state, self._depth, self._history)
        return self._obs.copy()

    def _info(self, **extra) -> dict:
        graph = self.context(self._task)[0]
        info = {"stance": self._state.stance.label(graph.arms), "object_q": self._state.object_q,
                "candidates": len(self._cands), **extra}
        return info

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        task = (options or {}).get("task")
        if task is None:
            task = self.tasks[int(self.np_random.integers(len(self.tasks)))]
        elif not isinstance(task, Task):
            task = resolve_tasks(task)[0]
        self._task = task
        self._state = self.context(task)[0].start()
        self._depth = 0
        self._history = CheckHistory()
        obs = self._observe()
        return obs, self._info(task=task.name, is_success=False)

    def step(self, action):
        try:
            if isinstance(action, (bool, np.bool_)):
                raise TypeError
            i = operator.index(action)
        except TypeError:
            raise ValueError(f"action {action!r} is not in {self.action_space}: give a slot index") from None
        if not 0 <= i < self.max_candidates:
            raise ValueError(f"action {i} is not in {self.action_space}: give a slot index 0..{self.max_candidates - 1}")
        if self._state is None:
            raise RuntimeError("call reset() before step() or action_masks()")
        graph, _, outcomes = self._contexts[self._task]
        reward = -self.step_cost
        failure, transition = None, None
        if i >= len(self._cands):
            failure = f"slot {i} is empty: this state has {len(self._cands)} candidates"
        else:
            action_i, nxt = self._cands[i]
            key = (self._state.key(), action_i)
            out = outcomes.get(key)
            if out is not None:
                self.work["cache_hits"] += 1
            else:
                out = graph.reachable(self._state, action_i, nxt)
                self.work["reachability_checks"] += 1
                out = out if isinstance(out, Failure) else (out.state if out.state is not None else nxt)
                outcomes[key] = out
            self._history.record(self._state, action_i, not isinstance(out, Failure))
            if isinstance(out, Failure):
                failure = out.reason
            else:
                self._state, transition = out, action_i.kind
                self._depth += 1
        if failure is not None:
            reward -= self.unreachable_penalty
        terminated = graph.is_goal(self._state)
        if terminated:
            reward += self.goal_bonus
        obs = self._observe()
        return obs, reward, terminated, False, self._info(failure=failure, transition=transition,
                                                          is_success=terminated)

    def close(self):
        self._close_world()
        super().close()
