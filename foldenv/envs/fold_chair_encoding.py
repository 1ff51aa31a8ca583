"""FoldChair-v0's encoding: observations, action indices and masks of world states.

A mixin of `FoldChairEnv` (foldenv.envs.fold_chair): the observation vector (object joints
against their range and the goal, which joints the stance may move, each arm's grasp slot, the
arm joints, the step count), the index of a stance-graph action, and which actions a state
allows or reaches. `foldenv.learning.heuristic.PolicyHeuristic` reads states through it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from foldenv.core.stance import Stance, WorldState
from foldenv.graph.stance_graph import Action
from planners.search import Failure

if TYPE_CHECKING:  # annotations only
    from foldenv.envs.world_owner import _TaskContext


class FoldChairEncoding:
    """What FoldChairEnv's observations and action indices are (methods of the env)."""

    # For planners that score states with a learned network ---------------------------
    def observation_of(self, state: WorldState, steps: int = 0) -> np.ndarray:
        """The observation this env would give in `state` of the current task after `steps` steps."""
        self._require_reset()
        saved = self._state, self._steps
        self._state, self._steps = state, steps
        try:
            return self._obs()
        finally:
            self._state, self._steps = saved

    def legal_mask_of(self, state: WorldState) -> np.ndarray:
        """`legal_mask` for any world state of the current task (no reachability work)."""
        self._require_reset()
        ctx = self._ctx
        return np.array([not isinstance(self._graph_action(ctx, state, i), Failure)
                         for i in range(self.action_space.n)], dtype=bool)

    def action_index(self, state: WorldState, action: Action) -> int:
        """The index of a stance-graph Action; a fold maps to its first lattice step's direction."""
        if action.kind != "fold":
            return self._index_of[(action.kind, action.arm, action.grasp if action.kind == "grasp" else None)]
        j = self._ctx.graph.obj.joint_names.index(action.joint)
        return self._index_of[("fold", j, 1 if action.target > state.object_q[j] else -1)]

    def legal_mask(self) -> np.ndarray:
        """Actions the current stance allows, unchecked (no reachability work)."""
        self._require_reset()
        ctx, state = self._ctx, self._state
        return np.array([not isinstance(self._graph_action(ctx, state, i), Failure)
                         for i in range(self.action_space.n)], dtype=bool)

    def action_masks(self) -> np.ndarray:
        """Actions reachable from the current state (or only allowed, with mask="legal"); cached per state."""
        self._require_reset()
        ctx, state = self._ctx, self._state
        key = (self.mask_kind, state.key())
        mask = ctx.masks.get(key)
        if mask is None:
            mask = np.zeros(self.action_space.n, dtype=bool)
            for i in range(self.action_space.n):
                action = self._graph_action(ctx, state, i)
                if isinstance(action, Failure):
                    continue
                mask[i] = self.mask_kind == "legal" or not isinstance(self._check(ctx, state, action), Failure)
            ctx.masks[key] = mask
        return mask.copy()

    def _require_reset(self) -> None:
        if self._state is None:
            raise RuntimeError("call reset() before step(), action_masks() or render()")

    # Observation ---------------------------------------------------------------------
    def _stance_obs(self, ctx: _TaskContext, stance: Stance) -> np.ndarray:
        part = ctx.stance_obs.get(stance)
        if part is None:
            J, G = len(self.joint_names), len(self.grasp_ids)
            arms = self.robot.arm_names
            part = np.zeros(J + len(arms) * (G + 1), np.float32)
            for j in range(J):
                part[j] = ctx.graph.may_move(stance, j)
            for k, arm in enumerate(arms):
                g = stance.grasp(arm)
                part[J + k * (G + 1) + self._grasp_slot.get(g, G)] = 1.0
            ctx.stance_obs[stance] = part
        return part

    def _obs(self) -> np.ndarray:
        ctx, state = self._ctx, self._state
        J = len(self.joint_names)
        q = np.asarray(state.object_q)
        obs = np.empty(self._n_obs, np.float32)
        obs[:J] = np.clip((q - ctx.lower) / ctx.span, 0.0, 1.0)
        obs[J:2 * J] = ctx.goal_obs
        obs[2 * J:3 * J] = np.abs(q - ctx.graph.goal) <= ctx.graph.resolution / 2
        n = 4 * J + len(self.robot.arm_names) * (len(self.grasp_ids) + 1)
        obs[3 * J:n] = self._stance_obs(ctx, state.stance)
        obs[n:n + self.robot.dof] = np.clip((np.asarray(state.robot_q) - self._arm_lo) / self._arm_span, 0.0, 1.0)
        obs[-1] = min(1.0, self._steps / self._horizon())
        return obs
