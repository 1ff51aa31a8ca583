"""Training configs: every hyperparameter, the seed, the task distribution and the budget, typed."""

from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass, replace
from pathlib import Path
from typing import Annotated

from pydantic import Field

from foldenv.core.assets import input_path
from foldenv.core.loader import (
    FORBID,
    Bool,
    ConfigError,
    Fraction,
    Name,
    NonNegativeFloat,
    PositiveFloat,
    PositiveInt,
    Seed,
    non_negative_int,
    positive_int,
    read_yaml,
    validate,
)
from foldenv.envs.candidates import N_FEATURES
from training.tasks import TaskRanges

# Bounds on sizes (documented in docs/tasks.md, "Bad input"): each far above any run made, and
# below what would allocate GBs (a 2048-wide layer is 4M weights; 16 of them with Adam's state
# about 1 GB) or plan and train for weeks.
MAX_TASKS = 10_000  # training tasks drawn (each solved by BFS first)
MAX_WIDTH, MAX_LAYERS = 2048, 16  # net_arch
MAX_CANDIDATES = 4096  # candidate slots of the env: the observation is slots x features
MAX_TIMESTEPS = 100_000_000
MAX_EPOCHS = 100_000
MAX_ENVS = 64  # environments stepped in one process, each its own pybullet world
MAX_ROLLOUT = 1_000_000  # ppo.n_steps, ppo.n_envs: each alone
MAX_ROLLOUT_BYTES = 2 * 2**30  # the rollout buffer: n_steps x n_envs observations of max_candidates slots


@dataclass(frozen=True)
class TaskSpec:
    """`n` training tasks drawn from `ranges` about a base task file (default: the chair)."""

    __pydantic_config__ = FORBID
    n: positive_int(MAX_TASKS) = 40  # training tasks drawn from the ranges
    ranges: TaskRanges = TaskRanges()
    base: Name | None = None  # a task file; None: configs/tasks/fold_chair.yaml


@dataclass(frozen=True)
class ExpertSpec:
    """Planner experience as supervision: BFS solutions of the training tasks.

    Each solve is bounded by work (reachability checks, expansions), so the same seed gives
    the same solutions, and the same model, on a fast or a slow machine; the time limit is
    only an outer guard, set well above what the work budget takes.
    """

    __pydantic_config__ = FORBID
    max_checks: PositiveInt = 4000  # reachability checks per BFS plan
    max_expansions: PositiveInt = 5000
    time_limit: PositiveFloat = 900.0  # s per BFS plan: a guard, not the budget
    workers: PositiveInt = 1  # plans at once (Ray tasks when more than 1); `foldenv train --workers` overrides


@dataclass(frozen=True)
class BCSpec:
    """Behaviour cloning of the BFS solutions into the SB3 policy (and its value head)."""

    __pydantic_config__ = FORBID
    epochs: non_negative_int(MAX_EPOCHS) = 300
    batch_size: PositiveInt = 256
    learning_rate: PositiveFloat = 1e-3
    vf_coef: NonNegativeFloat = 0.5
    check_weight: NonNegativeFloat = 1.0  # the feasibility head's loss on the expert's checks (0: not trained)
    check_batch_size: PositiveInt = 512  # checks per batch of plan steps


@dataclass(frozen=True)
class PPOSpec:
    """MaskablePPO fine-tuning on foldenv/FoldCandidates-v0 after cloning (timesteps 0: none)."""

    __pydantic_config__ = FORBID
    timesteps: non_negative_int(MAX_TIMESTEPS) = 0
    n_envs: positive_int(MAX_ENVS) = 1
    n_steps: positive_int(MAX_ROLLOUT) = 64
    batch_size: PositiveInt = 64
    n_epochs: positive_int(MAX_EPOCHS) = 4
    learning_rate: PositiveFloat = 3e-4
    gamma: Fraction = 0.99
    ent_coef: NonNegativeFloat = 0.0
    max_episode_steps: positive_int(100_000) = 40


@dataclass(frozen=True)
class TrainConfig:
    __pydantic_config__ = FORBID
    seed: Seed = 0
    # the set scorer's hidden sizes
    net_arch: Annotated[tuple[positive_int(MAX_WIDTH), ...], Field(min_length=1, max_length=MAX_LAYERS)] = (64, 64)
    feasibility: Bool = True  # a head that scores each candidate's chance of passing its check (foldenv.learning.set_policy)
    tasks: TaskSpec = TaskSpec()  # one base task (the older form); TrainConfigList: a list
    max_candidates: positive_int(MAX_CANDIDATES) = 128  # the candidate env's slots (foldenv/FoldCandidates-v0)
    expert: ExpertSpec = ExpertSpec()
    bc: BCSpec = BCSpec()
    ppo: PPOSpec = PPOSpec()
    checkpoint_every: PositiveInt = 1000  # PPO timesteps between checkpoints
    out: Name = "runs/train/default"

    @property
    def task_specs(self) -> tuple[TaskSpec, ...]:
        return self.tasks if isinstance(self.tasks, tuple) else (self.tasks,)

    def to_dict(self) -> dict:
        def conv(x):
            if is_dataclass(x):
                return {f.name: conv(getattr(x, f.name)) for f in fields(x)}
            if isinstance(x, tuple):
                return [conv(v) for v in x]
            return x
        return conv(self)


@dataclass(frozen=True)
class TrainConfigList(TrainConfig):
    """A TrainConfig whose `tasks:` is a list of specs, one per base task (several object families)."""

    __pydantic_config__ = FORBID
    tasks: Annotated[tuple[TaskSpec, ...], Field(min_length=1, max_length=100)] = (TaskSpec(),)


def load_train_config(path: str | Path) -> TrainConfig:
    """The config; `tasks:` a mapping (one base task) or a list of them (errors name tasks[i].field)."""
    data = read_yaml(path)
    listed = isinstance(data, dict) and isinstance(data.get("tasks"), list)
    cfg = validate(TrainConfigList if listed else TrainConfig, {} if data is None else data, str(path))
    rollout = cfg.ppo.n_steps * cfg.ppo.n_envs * cfg.max_candidates * (1 + N_FEATURES) * 4  # float32
    if cfg.ppo.timesteps and rollout > MAX_ROLLOUT_BYTES:
        raise ConfigError(f"{path}: ppo.n_steps: a rollout buffer of n_steps x n_envs x max_candidates observations "
                          f"({cfg.ppo.n_steps} x {cfg.ppo.n_envs} x {cfg.max_candidates}) takes {rollout / 2**30:.1f} GB; "
                          f"at most {MAX_ROLLOUT_BYTES // 2**30} GB")
    # Base task files found as foldenv.core.assets.input_path says (beside the config, then the package's data).
    specs = tuple(replace(s, base=str(input_path(s.base, Path(path).parent))) if s.base else s for s in cfg.task_specs)
    return replace(cfg, tasks=specs if listed else specs[0])
