"""The chair at random poses, the robot's base left out: does the planner go to it?

Per pose (x, y uniform in +-1 m, yaw in a whole turn, drawn from numpy's generator seeded with
the pose's seed): the placement the planner chose, the search's outcome, checks, wall, whether
the plan validates. Last line: one JSON object with the counts.
Run: python benchmarks/anywhere.py [--seeds 0-7] [--full] [--time-limit S]
(default: the seat folded to 0.5 rad, 120 s; --full: the default task's full fold, 240 s).
"""

import argparse
import json
import math
import time

import numpy as np

from foldenv.core.loader import read_yaml
from foldenv.model.task import DEFAULT_TASK, task_from_dict
from foldenv.planning.plan_io import plan_document
from foldenv.planning.plan_task import plan_task
from foldenv.validate.replay import validate_plan


def seeds(text: str) -> list[int]:
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def task_at(seed: int, full: bool, time_limit: float):
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(-1, 1, 2)
    yaw = rng.uniform(-math.pi, math.pi)
    if full:  # the default task's file, its base left out (its paths resolve as beside it)
        data = read_yaml(DEFAULT_TASK)
        data["robot"].pop("base", None)
    else:
        data = {"name": "seat_anywhere", "goal": {"seat_hinge": 0.5, "rear_leg_hinge": 0.0}}
    data["object"] = {**data.get("object", {}), "pose": {"x": float(x), "y": float(y), "yaw": float(yaw)}}
    data["planner"] = {**data.get("planner", {}), "time_limit": time_limit}
    return (x, y, yaw), task_from_dict(data, f"pose seed {seed}", DEFAULT_TASK.parent)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", default="0-7", help="pose seeds, a range lo-hi (default 0-7)")
    ap.add_argument("--full", action="store_true", help="the default task's full fold instead of the seat to 0.5 rad")
    ap.add_argument("--time-limit", type=float, default=None, help="s per search (default 120, --full 240)")
    args = ap.parse_args()
    limit = args.time_limit or (240.0 if args.full else 120.0)
    solved = valid = 0
    todo = seeds(args.seeds)
    for seed in todo:
        (x, y, yaw), task = task_at(seed, args.full, limit)
        t0 = time.monotonic()
        result = plan_task(task)
        wall = time.monotonic() - t0
        s = result.stats()
        ok = result.solved and validate_plan(json.loads(json.dumps(plan_document(result)))) == []
        solved += result.solved
        valid += ok
        print(f"seed {seed}: object at x={x:.3f} y={y:.3f} yaw={yaw:.3f}; {result.base.line()}")
        print(f"  {s['status']}: {s['reason']}; checks {s['reachability_checks']}, transitions {s['steps']}, "
              f"base moves {s['base_moves']}, {wall:.1f} s, {'valid' if ok else 'no valid plan'}")
    print(json.dumps({"poses": len(todo), "solved": solved, "valid": valid, "full": args.full, "time_limit": limit}))


if __name__ == "__main__":
    main()
