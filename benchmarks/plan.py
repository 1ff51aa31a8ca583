"""Plan tasks with BFS and print wall time and the work done.

Per task, last line: one JSON object (task, wall_s, steps, expansions, reachability_checks,
ik_solves, collision_checks, valid: the plan passes foldenv.validate.replay).
Run: python benchmarks/plan.py [--task FILE ...] [--all] [--no-base] [--profile] (default: the
default task; --all: every task file in configs/tasks/; --no-base: each task with its `robot.base`
left out, so the planner chooses where the robot stands: the JSON line then carries `base`).
"""

import argparse
import cProfile
import json
import pstats
from pathlib import Path

from foldenv.core.assets import CONFIG_DIR
from foldenv.core.loader import read_yaml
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
    args = ap.parse_args()
    for path in sorted((CONFIG_DIR / "tasks").glob("*.yaml")) if args.all else args.task:
        run(str(path), args.profile, args.no_base)


def without_base(path: str):
    """The task file's task with its `robot.base` left out (its torso kept)."""
    data = read_yaml(Path(path))
    data.get("robot", {}).pop("base", None)
    return task_from_dict(data, f"{path} (robot.base left out)", Path(path).parent)


def run(path: str, profile: bool, no_base: bool = False) -> None:
    prof = cProfile.Profile() if profile else None
    if prof:
        prof.enable()
    task = without_base(path) if no_base else load_task(path)
    result = plan_task(task)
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
        "collision_checks": s["collision_checks"], "valid": not violations,
        **({"base": result.base.as_dict()} if result.base is not None else {}),
    }))


if __name__ == "__main__":
    main()
