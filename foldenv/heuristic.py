"""A trained Stable-Baselines3 policy as the planner's frontier heuristic.

The policy was trained on `foldenv/FoldChair-v0`; here it scores stance-graph actions in
any world state of a task, through the environment's own observation encoding and action
indexing (one definition of both).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from foldenv.assets import REPO_ROOT
from foldenv.config import Task
from foldenv.grasps import ConfigError

DEFAULT_MODEL = REPO_ROOT / "models" / "fold_chair_policy.zip"


@lru_cache(maxsize=4)
def _load(path: str, mtime: float):
    """A model is loaded once per process (an evaluation plans many tasks with it)."""
    from sb3_contrib import MaskablePPO

    return MaskablePPO.load(path, device="cpu")


class PolicyHeuristic:
    """log pi(action | state) from a MaskablePPO policy, over the actions the stance allows."""

    def __init__(self, task: Task, model_path: str | Path | None = None):
        path = Path(model_path or DEFAULT_MODEL)
        if not path.is_file():
            raise ConfigError(f"model not found: {path} (train one with `foldenv train`, or pass --model)")
        import torch

        from foldenv.envs.fold_chair import FoldChairEnv

        torch.set_num_threads(1)  # small network, many tiny batches: threads only add overhead
        self.model = _load(str(path.resolve()), path.stat().st_mtime)
        self.env = FoldChairEnv(task, mask="legal", cache=False)
        self.env.reset(options={"task": task})
        if self.model.observation_space.shape != self.env.observation_space.shape or \
                self.model.action_space.n != self.env.action_space.n:
            raise ConfigError(f"{path}: the model's spaces {self.model.observation_space.shape}/"
                              f"{self.model.action_space.n} do not fit this task's "
                              f"{self.env.observation_space.shape}/{self.env.action_space.n}")
        self._cache: dict = {}
        self.evaluations = 0

    def distribution(self, state, depth: int = 0) -> np.ndarray:
        """Log-probabilities of every env action in `state` (illegal ones -inf).

        Cached by the observation itself: what the network sees (object values, stance, the
        robot's joints, the step count) is the key, so no two inputs share an answer.
        """
        obs = self.env.observation_of(state, depth)
        k = obs.tobytes()
        out = self._cache.get(k)
        if out is None:
            import torch

            mask = self.env.legal_mask_of(state)
            with torch.no_grad():
                obs_t, _ = self.model.policy.obs_to_tensor(obs[None])
                dist = self.model.policy.get_distribution(obs_t, action_masks=mask[None])
                logits = dist.distribution.logits[0].numpy()
            out = logits - np.logaddexp.reduce(logits[mask]) if mask.any() else logits
            out = np.where(mask, out, -np.inf)
            self._cache[k] = out
            self.evaluations += 1
        return out

    def log_prob(self, state, action) -> float:
        return float(self.distribution(state)[self.env.action_index(state, action)])

    def close(self) -> None:
        self.env.close()
