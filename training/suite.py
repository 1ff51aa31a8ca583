"""`foldenv suite`: a task suite drawn over objects, robot placements and start/goal pairs.

Each object is given by a task file (its object, grasps and robot placement are the base that
training.tasks' ranges vary); the tasks go round the objects in turn, so every object gets
its share of a suite, and the same n, seed and objects give the same file.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from foldenv.config import Task, load_task
from foldenv.grasps import ConfigError
from training.tasks import TaskRanges, draw_task, write_suite


def draw_suite(n: int, seed: int, bases: list[Task], ranges: TaskRanges = TaskRanges(),
               prefix: str = "suite") -> list[Task]:
    if n < 1 or not bases:
        raise ConfigError(f"a suite needs n >= 1 and at least one object, got n={n}, {len(bases)} objects")
    rng = np.random.default_rng(seed)
    return [draw_task(bases[i % len(bases)], ranges, rng, f"{prefix}_{seed}_{i:03d}") for i in range(n)]


def write_drawn_suite(n: int, seed: int, objects: list[str], out: str | Path) -> Path:
    """Draw `n` tasks over the objects' task files and write them to `out`."""
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ConfigError(f"--seed must be an integer >= 0, got {seed!r}")
    out = Path(out)
    if out.is_dir():
        raise ConfigError(f"--out {out} is a folder; give the suite file to write")
    bases = [load_task(f) for f in objects]
    try:
        tasks = draw_suite(n, seed, bases)
    except ValueError as exc:  # a start/goal pair naming joints or configurations an object lacks
        raise ConfigError(f"--objects: {exc}") from None
    try:
        write_suite(tasks, out, comment=f"foldenv suite --n {n} --seed {seed} --objects {','.join(objects)}\n"
                                         f"{n} tasks drawn by training/tasks.py's ranges over {len(bases)} object(s).")
    except OSError as exc:
        raise ConfigError(f"--out {out}: cannot write ({exc.strerror})") from None
    return out
