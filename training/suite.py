"""`foldenv suite`: a task suite drawn over objects, robot placements and start/goal pairs.

Each object is given by a task file (its object, grasps and robot placement are the base that
training.tasks' ranges vary); the tasks go round the objects in turn, so every object gets
its share of a suite, and the same n, seed and objects give the same file.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Annotated

import numpy as np
from pydantic import Field

from foldenv.core.assets import input_path
from foldenv.core.loader import FORBID, ConfigError, Name, Seed, Str, load, positive_int
from foldenv.core.stance import Configuration, Stance
from foldenv.model.task import Task, load_task
from foldenv.sim.world import World
from training.tasks import TaskRanges, draw_task, family, write_suite

# A suite's size (docs/tasks.md, "Bad input"): 10 000 tasks are a 7 MB file that loads in a few
# minutes; --n 100000000 drew without end.
MAX_SUITE_TASKS = 10_000


def draw_suite(n: int, seed: int, bases: list[Task], ranges: TaskRanges = TaskRanges(),
               prefix: str = "suite") -> list[Task]:
    if n < 1 or not bases:
        raise ConfigError(f"a suite needs n >= 1 and at least one object, got n={n}, {len(bases)} objects")
    if n > MAX_SUITE_TASKS:
        raise ConfigError(f"--n: at most {MAX_SUITE_TASKS} tasks in a suite, got {n}")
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


# Suites for evaluation, drawn from a spec file (configs/eval/suites.yaml) -----------------------

@dataclass(frozen=True)
class SuiteSpec:
    """One evaluation suite: `n` valid tasks drawn with `seed` over the task files in `objects`."""

    __pydantic_config__ = FORBID
    seed: Seed
    n: positive_int(MAX_SUITE_TASKS)
    objects: Annotated[tuple[Name, ...], Field(min_length=1)]  # task files, taken in turn
    tasks: Name  # the suite file to write
    about: Str = ""  # one line for the suite file's header
    ranges: TaskRanges = TaskRanges()
    max_draws: positive_int(100 * MAX_SUITE_TASKS) | None = None  # draws before giving up on n valid tasks (default 4n)


@dataclass(frozen=True)
class SuiteSpecs:
    __pydantic_config__ = FORBID
    suites: Annotated[dict[Name, SuiteSpec], Field(min_length=1)]


# Seeds that training (seed 0 and up by episode), the old held-out suite (1000) and the smoke
# suite (2000) use: a spec drawing with one of them would test on what training saw.
RESERVED_SEEDS = frozenset({0, 1000, 2000})


def load_suite_specs(path: str | Path) -> SuiteSpecs:
    """The specs; each suite's `objects:` found as foldenv.core.assets.input_path says (beside the
    spec, then among the package's data); its `tasks:`, a file to write, is relative to the current folder."""
    specs = load(path, SuiteSpecs)
    specs = replace(specs, suites={name: replace(s, objects=tuple(str(input_path(o, Path(path).parent)) for o in s.objects))
                                   for name, s in specs.suites.items()})
    for name, s in specs.suites.items():
        if s.seed in RESERVED_SEEDS:
            raise ConfigError(f"{path}: suites.{name}.seed: {s.seed} is a seed training or another suite "
                              f"draws with ({sorted(RESERVED_SEEDS)}); pick another")
    seeds = [s.seed for s in specs.suites.values()]
    if len(set(seeds)) != len(seeds):
        raise ConfigError(f"{path}: suites: two suites draw with the same seed ({seeds}): their tasks would repeat")
    return specs


def invalid_task(task: Task, world=None) -> str | None:
    """Why a drawn task is no fair test, or None: its start already at its goal, or the robot at
    home (nothing held) in collision at the start (with the object, itself or the floor), which
    no plan could leave (`foldenv validate` replays from there)."""

    if np.all(np.abs(np.subtract(task.start, task.goal)) <= Configuration(Stance(), task.start).resolution / 2):
        return "its start is its goal"
    own = world is None
    world = world or World(task.scene)
    try:
        world.set_robot(task.scene.robot_model.home_q())
        world.set_object(task.start)
        why = world.collision()
    finally:
        if own:
            world.close()
    return f"in collision at the start: {why}" if why else None


def draw_valid_suite(spec: SuiteSpec, prefix: str, log=print) -> tuple[list[Task], list[str]]:
    """The first `spec.n` valid tasks of the seeded draw, named by their draw index (a dropped
    task leaves a gap), and a line per dropped task saying why."""
    bases = [load_task(f) for f in spec.objects]
    rng = np.random.default_rng(spec.seed)
    kept, dropped = [], []
    for i in range(spec.max_draws or 4 * spec.n):
        if len(kept) == spec.n:
            break
        try:
            task = draw_task(bases[i % len(bases)], spec.ranges, rng, f"{prefix}_{spec.seed}_{i:03d}")
        except ValueError as exc:  # a start/goal pair naming joints or configurations an object lacks
            raise ConfigError(f"{prefix}: objects: {exc}") from None
        why = invalid_task(task)
        if why:
            dropped.append(f"{task.name}: {why}")
            log(f"  dropped {task.name}: {why}")
        else:
            kept.append(task)
    if len(kept) < spec.n:
        raise ConfigError(f"{prefix}: only {len(kept)} of {spec.n} tasks valid in {i + 1} draws; "
                          f"narrow its ranges or raise max_draws")
    return kept, dropped


def write_spec_suites(path: str | Path, only: list[str] | None = None, log=print) -> list[Path]:
    """Draw and write the suites of a spec file (`only`: these by name)."""
    specs = load_suite_specs(path)
    unknown = sorted(set(only or ()) - set(specs.suites))
    if unknown:
        raise ConfigError(f"--only: unknown suite(s) {unknown}; {path} has {sorted(specs.suites)}")
    written = []
    for name, spec in specs.suites.items():
        if only and name not in only:
            continue
        log(f"{name}: drawing {spec.n} tasks with seed {spec.seed} over {', '.join(spec.objects)}")
        tasks, dropped = draw_valid_suite(spec, name, log)
        counts = ", ".join(f"{f} {n}" for f, n in sorted(Counter(family(t) for t in tasks).items()))
        comment = (f"{spec.about}\n" if spec.about else "") + (
            f"Written by `foldenv suite --spec {path} --only {name}` (training/suite.py): the first {spec.n}\n"
            f"valid tasks of training/tasks.py's draw with seed {spec.seed} (training draws with seed 0)\n"
            f"over {', '.join(spec.objects)}, in turn; ranges: {_ranges_line(spec.ranges)}.\n"
            f"Families: {counts}. Dropped by training.suite.invalid_task ({len(dropped)}):"
            + "".join(f"\n  {d}" for d in dropped) + ("" if dropped else " none"))
        out = Path(spec.tasks)
        try:
            write_suite(tasks, out, comment=comment)
        except OSError as exc:
            raise ConfigError(f"{path}: suites.{name}.tasks: cannot write {out} ({exc.strerror})") from None
        log(f"wrote {out}: {len(tasks)} tasks ({len(dropped)} dropped)")
        written.append(out)
    return written


def _ranges_line(r: TaskRanges) -> str:
    default = TaskRanges()
    changed = {f.name: getattr(r, f.name) for f in fields(r) if getattr(r, f.name) != getattr(default, f.name)}
    if "problems" in changed:
        changed["problems"] = f"{len(r.problems)} (start, goal) pairs of the spec"
    return ", ".join(f"{k} {list(v) if isinstance(v, tuple) else v}" for k, v in changed.items()) or "the defaults"
