"""Training configs: every hyperparameter, the seed, the task distribution and the budget, typed."""

from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass
from pathlib import Path

import yaml

from foldenv.grasps import ConfigError
from training.tasks import TaskRanges


@dataclass(frozen=True)
class TaskSpec:
    n: int = 40  # training tasks drawn from the ranges
    ranges: TaskRanges = TaskRanges()


@dataclass(frozen=True)
class ExpertSpec:
    """Planner experience as supervision: BFS solutions of the training tasks.

    Each solve is bounded by work (reachability checks, expansions), so the same seed gives
    the same solutions, and the same model, on a fast or a slow machine; the time limit is
    only an outer guard, set well above what the work budget takes.
    """

    max_checks: int = 4000  # reachability checks per BFS plan
    max_expansions: int = 5000
    time_limit: float = 900.0  # s per BFS plan: a guard, not the budget


@dataclass(frozen=True)
class BCSpec:
    """Behaviour cloning of the BFS solutions into the SB3 policy (and its value head)."""

    epochs: int = 300
    batch_size: int = 256
    learning_rate: float = 1e-3
    vf_coef: float = 0.5


@dataclass(frozen=True)
class PPOSpec:
    """MaskablePPO fine-tuning on foldenv/FoldChair-v0 after cloning (timesteps 0: none)."""

    timesteps: int = 0
    n_envs: int = 1
    n_steps: int = 64
    batch_size: int = 64
    n_epochs: int = 4
    learning_rate: float = 3e-4
    gamma: float = 0.99
    ent_coef: float = 0.0
    max_episode_steps: int = 40


@dataclass(frozen=True)
class TrainConfig:
    seed: int = 0
    net_arch: tuple[int, ...] = (64, 64)
    tasks: TaskSpec = TaskSpec()
    expert: ExpertSpec = ExpertSpec()
    bc: BCSpec = BCSpec()
    ppo: PPOSpec = PPOSpec()
    checkpoint_every: int = 1000  # PPO timesteps between checkpoints
    out: str = "runs/train/default"

    def to_dict(self) -> dict:
        def conv(x):
            if is_dataclass(x):
                return {f.name: conv(getattr(x, f.name)) for f in fields(x)}
            if isinstance(x, tuple):
                return [conv(v) for v in x]
            return x
        return conv(self)


def _build(cls, data, where: str):
    if data is None:
        return cls()
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping")
    if cls is TaskRanges:
        return TaskRanges.from_dict(data, where)
    known = {f.name: f for f in fields(cls)}
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise ConfigError(f"{where}: unknown field(s) {unknown}; known: {sorted(known)}")
    kw = {}
    for name, value in data.items():
        default = getattr(cls(), name)
        sub = f"{where}.{name}"
        if is_dataclass(default):
            kw[name] = _build(type(default), value, sub)
        elif isinstance(default, tuple):
            kw[name] = tuple(int(v) for v in value)
        elif isinstance(default, bool) or isinstance(default, str):
            kw[name] = type(default)(value)
        else:
            try:
                kw[name] = type(default)(value)
            except (TypeError, ValueError):
                raise ConfigError(f"{sub} must be a {type(default).__name__}, got {value!r}") from None
            if isinstance(default, (int, float)) and kw[name] < 0:
                raise ConfigError(f"{sub} must be >= 0, got {value!r}")
    return cls(**kw)


def load_train_config(path: str | Path) -> TrainConfig:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"training config not found: {path}")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({exc})") from None
    return _build(TrainConfig, data, str(path))
