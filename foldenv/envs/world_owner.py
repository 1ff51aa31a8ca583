"""What an environment keeps per task: its World and Reachability (built on first need), the
stance graph and cached masks and observations (`_TaskContext`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from foldenv.graph.reachability import Reachability
from foldenv.graph.stance_graph import StanceGraph
from foldenv.model.task import Task
from foldenv.sim.world import World


# Observation helpers -----------------------------------------------------------------
class _LazyReachability:
    """Stands in for `Reachability` until a check needs pybullet.

    The stance graph's cheap queries (actions, lattice, targets, which links a grasp
    holds) read only `obj`, `grasps`, `robot` and `seed`; anything else builds the world (once per
    scene) and the real `Reachability`, to which every later call goes. A step answered
    from the transition cache therefore never opens a pybullet client.
    """

    def __init__(self, env: WorldOwner, task: Task):
        self.obj = task.scene.articulated
        self.grasps = task.scene.grasps
        self.robot = task.scene.robot_model
        self.seed = int(task.budget.seed)
        self._env = env
        self._task = task

    def real(self) -> Reachability:
        return self._env._reachability(self._task)

    def __getattr__(self, name: str):
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self.real(), name)


@dataclass
class _TaskContext:
    """What one task needs per step, built once: its graph, normalizers and mask cache."""

    task: Task
    identity: str
    graph: StanceGraph
    lower: np.ndarray
    span: np.ndarray
    goal_obs: np.ndarray
    masks: dict = field(default_factory=dict)  # state key -> reachable-action mask
    stance_obs: dict = field(default_factory=dict)  # stance -> its part of the observation


class WorldOwner:
    """One pybullet World at a time, rebuilt when the scene changes, and a Reachability per seed
    on it: what an environment over stance graphs needs to check transitions."""

    _world: World | None = None
    _reaches: dict
    render_mode: str | None = None

    def _reachability(self, task: Task) -> Reachability:
        """The real Reachability for the task's scene; builds the World when the scene changes."""
        if self._world is None or self._world.scene != task.scene:
            self._close_world()
            self._world = World(task.scene, gui=self.render_mode == "human")
        seed = int(task.budget.seed)
        if seed not in self._reaches:
            self._reaches[seed] = Reachability(self._world, seed=seed)
        return self._reaches[seed]

    def _close_world(self) -> None:
        if self._world is not None:
            self._world.close()
        self._world, self._reaches = None, {}
