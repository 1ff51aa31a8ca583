"""`foldenv validate`: replay a plan file and check every rule, independently of the planner."""

from __future__ import annotations

import argparse

from foldenv.cli.common import EXIT_FAIL, goal_line, trust_arg
from foldenv.model.embedded_task import plan_source, task_of_plan
from foldenv.model.task import load_task
from foldenv.planning.plan_io import read_plan
from foldenv.validate.replay import validate_plan


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("plan", nargs="?", default="runs/plan/plan.json", help="plan file (default: %(default)s)")
    p.add_argument("--task", default=None,
                   help="validate against this task file (default: the task embedded in the plan, checked against "
                        "the task file the plan records)")
    trust_arg(p)


def run(args) -> int:
    task = load_task(args.task) if args.task else None
    doc = read_plan(args.plan)
    judged = task_of_plan(doc, args.plan, task)  # the embedded grasp list (and task) checked here, naming the field
    if task is None and not args.trust_plan and (note := plan_source(doc, args.plan)):
        print(note)
    goal = goal_line(judged)
    violations = validate_plan(doc, task=task, source=args.plan)
    if violations:
        print(f"INVALID: {args.plan}: {violations[0]}; {goal}")
        return EXIT_FAIL
    against = f"task {args.task}" if args.task else "its embedded task"
    print(f"valid: {len(doc['steps'])} steps replayed densely against {against}; start, stances, "
          f"collisions, grasps, joint limits, object motion and goal all pass; {goal}")
    return 0
