"""Gymnasium environments over the stance graph (registered in `foldenv/__init__.py`)."""

from foldenv.envs.fold_candidates import FoldCandidatesEnv
from foldenv.envs.fold_chair import FoldChairEnv, TaskDistribution

__all__ = ["FoldCandidatesEnv", "FoldChairEnv", "TaskDistribution"]
