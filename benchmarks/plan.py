"""Plan tasks with BFS and print wall time and the work done.

Per task, last line: one JSON object (task, wall_s, steps, expansions, reachability_checks,
ik_solves, collision_checks, valid: the plan passes foldenv.validate.replay).
Run: python benchmarks/plan.py [--task FILE ...] [--all] [--no-base] [--one-placement] [--time-limit S]
[--profile] (default: the default task; --all: every task file in configs/tasks/; --no-base: each
task with its `robot.base` left out, so the planner chooses where the robot stands: the JSON line
then carries `base`; --one-placement: a task the planner places keeps the first placement only,
no drives to others).
"""

import argparse
import cProfile
import json
import pstats
from pathlib import Path

from foldenv.core.assets import CONFIG_DIR
from foldenv.core.loader import read_yaml
from foldenv.graph.base_placement import choose_base
from foldenv.model.task import DEFAULT_TASK, load_task, task_from_dict
from foldenv.planning.plan_io import plan_document
from foldenv.planning.plan_task import plan_task
from foldenv.validate.replay import validate_plan


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--profile", action="store_true", help="print where the time goes")
    ap.add_argument("--task", nargs="+", default=[str(DEFAULT_TASK)], help="task files (default: the default task)")
    ap.add_argument("--all", action="store_true", help="every task file in configs/tasks/")
    ap.add_argument("--no-base", action="store_true", help="leave each task's robot.base out: the planner places the robot")
    ap.add_argument("--one-placement", action="store_true", help="a placed task keeps its first placement: no drives")
    ap.add_argument("--time-limit", type=float, default=None, help="s per search (default: the task file's)")
    args = ap.parse_args()
    for path in sorted((CONFIG_DIR / "tasks").glob("*.yaml")) if args.all else args.task:
        run(str(path), args.profile, args.no_base, args.one_placement, args.time_limit)


def without_base(path: str):
    """The task file's task with its `robot.base` left out (its torso kept)."""
    data = read_yaml(Path(path))
    data.get("robot", {}).pop("base", None)
    return task_from_dict(data, f"{path} (robot.base left out)", Path(path).parent)


def run(path: str, profile: bool, no_base: bool = False, one_placement: bool = False,
        time_limit: float | None = None) -> None:
    prof = cProfile.Profile() if profile else None
    if prof:
        prof.enable()
    task = without_base(path) if no_base else load_task(path)
    if one_placement and task.base_region is not None:
        task, choice = choose_base(task)
        print(f"{choice.line()}: planned from the first placement only")
    result = plan_task(task, time_limit=time_limit, bases=[] if one_placement else None)
    if prof:
        prof.disable()
        pstats.Stats(prof).sort_stats("tottime").print_stats(12)
    s = result.stats()
    doc = plan_document(result)
    violations = validate_plan(doc) if result.solved else ["not solved"]
    if result.base is not None:
        print(result.base.line())
    print(f"{task.name}: {s['status']}: {s['reason']}; {'valid' if not violations else f'INVALID: {violations[0]}'}")
    print(f"transitions {s['steps']}, plan steps {len(doc['steps'])}, checks {s['checks_by_outcome']}")
    print(json.dumps({
        "task": task.name, "wall_s": s["wall_s"], "steps": len(doc["steps"]), "expansions": s["expansions"],
        "reachability_checks": s["reachability_checks"], "ik_solves": s["ik_solves"],
        "collision_checks": s["collision_checks"], "base_moves": s["base_moves"], "valid": not violations,
        **({"base": result.base.as_dict()} if result.base is not None else {}),
    }))


if __name__ == "__main__":
    main()
