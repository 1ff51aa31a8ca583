"""The hand planner's variants compared: A*, weighted A* and greedy best-first (and BFS).

    python benchmarks/hand.py [--tasks F] [--max-tasks N] [--variants astar,astar_deep,w2,greedy,bfs]

Each (task, variant) plans with a cold reachability cache; prints reachability checks, plan
steps and wall time per plan, then medians per variant over the tasks every variant solved.
Last line: JSON.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from foldenv.core.loader import read_yaml
from foldenv.model.task import DEFAULT_TASK, load_task, load_tasks
from foldenv.planning.plan_task import plan_task

# (g_weight, h_weight) of planners.best_first.heuristic_frontier; "_deep": ties go to the deeper edge.
VARIANTS = {"astar": (1.0, 1.0), "astar_deep": (0.999, 1.0), "w15_deep": (0.999, 1.5), "w05": (1.0, 0.5),
            "w2": (1.0, 2.0), "w4": (1.0, 4.0), "greedy": (0.0, 1.0)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", default=str(DEFAULT_TASK), help="a task file or suite (default: %(default)s)")
    ap.add_argument("--max-tasks", type=int, default=None)
    ap.add_argument("--variants", default="astar,astar_deep,w2,greedy,bfs", help=f"of {','.join(VARIANTS)},bfs")
    args = ap.parse_args()
    suite = isinstance(read_yaml(args.tasks), list) or "tasks" in read_yaml(args.tasks)
    tasks = (load_tasks(args.tasks) if suite else [load_task(args.tasks)])[:args.max_tasks]
    names = args.variants.split(",")
    rows = []
    for task in tasks:
        for v in names:
            r = plan_task(task, "bfs" if v == "bfs" else "hand", hand_weights=VARIANTS.get(v, (1.0, 1.0)))
            s = r.stats()
            row = {"task": task.name, "variant": v, "solved": r.solved, "checks": s["reachability_checks"],
                   "steps": s["steps"], "wall_s": s["wall_s"]}
            rows.append(row)
            print(json.dumps(row), flush=True)
    both = [t.name for t in tasks if all(r["solved"] for r in rows if r["task"] == t.name)]
    out = {}
    for v in names:
        rs = [r for r in rows if r["variant"] == v and r["task"] in both]
        out[v] = {"solved": sum(r["solved"] for r in rows if r["variant"] == v), "tasks": len(tasks),
                  **{f"median_{m}": float(np.median([r[m] for r in rs])) if rs else None
                     for m in ("checks", "steps", "wall_s")}}
        print(f"{v:7s} solved {out[v]['solved']}/{len(tasks)}  median over {len(both)} tasks all solve: "
              f"checks {out[v]['median_checks']}  steps {out[v]['median_steps']}  wall {out[v]['median_wall_s']} s")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
