"""Plan the default task with BFS and print wall time and the work done.

Last line: one JSON object (wall_s, steps, expansions, reachability_checks, ik_solves,
collision_checks, valid: the plan passes foldenv.validate). Run: python benchmarks/plan.py [--profile]
"""

import argparse
import cProfile
import json
import pstats

from foldenv.config import load_task
from foldenv.plan_io import plan_document
from foldenv.planning import plan_task
from foldenv.validate import validate_plan


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--profile", action="store_true", help="print where the time goes")
    args = ap.parse_args()
    prof = cProfile.Profile() if args.profile else None
    if prof:
        prof.enable()
    result = plan_task(load_task())
    if prof:
        prof.disable()
        pstats.Stats(prof).sort_stats("tottime").print_stats(12)
    s = result.stats()
    doc = plan_document(result)
    violations = validate_plan(doc) if result.solved else ["not solved"]
    print(f"{s['status']}: {s['reason']}; {'valid' if not violations else f'INVALID: {violations[0]}'}")
    print(f"transitions {s['steps']}, plan steps {len(doc['steps'])}, checks {s['checks_by_outcome']}")
    print(json.dumps({
        "wall_s": s["wall_s"], "steps": len(doc["steps"]), "expansions": s["expansions"],
        "reachability_checks": s["reachability_checks"], "ik_solves": s["ik_solves"],
        "collision_checks": s["collision_checks"], "valid": not violations,
    }))


if __name__ == "__main__":
    main()
