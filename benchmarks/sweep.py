"""The sweep figures: an evaluation with 1 and with N workers, and a large drawn suite.

  python benchmarks/sweep.py scaling [--tasks configs/eval/heldout.yaml] [--workers 2]
      `foldenv eval` on the suite with --workers 1, then --workers N (Ray start-up included),
      in one run: both wall times, the speedup, and whether the two gave the same results
      (every column but wall_s).
  python benchmarks/sweep.py suite [--n 200] [--seed 3000] [--workers 2]
      `foldenv suite --n N` then `foldenv eval --config configs/eval/sweep.yaml --workers N` on it
      (20 s per plan): wall time and summary table.

Needs an idle machine for meaningful times. Last line: one JSON object.
"""

import argparse
import csv
import json
import time
from pathlib import Path

from foldenv.cli.main import main as foldenv


def timed_eval(tasks: str, planners: str, workers: int, out: Path, config: str) -> float:
    t = time.monotonic()
    code = foldenv(["eval", "--config", config, "--tasks", tasks, "--planners", planners, "--workers", str(workers),
                    "--out", str(out)])
    if code not in (0, 2):
        raise SystemExit(f"foldenv eval exited {code}")
    return time.monotonic() - t


def rows(out: Path) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(open(out / "results.csv"))]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=["scaling", "suite"])
    ap.add_argument("--tasks", default="configs/eval/heldout.yaml", help="suite for `scaling`")
    ap.add_argument("--planners", default="bfs,learned")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--n", type=int, default=200, help="tasks drawn for `suite`")
    ap.add_argument("--seed", type=int, default=3000, help="seed of the draw for `suite`")
    ap.add_argument("--config", default=None,
                    help="eval config (default: configs/eval/default.yaml for scaling, configs/eval/sweep.yaml for suite)")
    ap.add_argument("--out", default="runs/bench_sweep")
    args = ap.parse_args()
    out = Path(args.out)
    if args.what == "scaling":
        config = args.config or "configs/eval/default.yaml"
        serial = timed_eval(args.tasks, args.planners, 1, out / "workers_1", config)
        parallel = timed_eval(args.tasks, args.planners, args.workers, out / f"workers_{args.workers}", config)
        same = rows(out / "workers_1") == rows(out / f"workers_{args.workers}")
        print(f"{args.tasks}: --workers 1 {serial:.0f} s, --workers {args.workers} {parallel:.0f} s, "
              f"speedup {serial / parallel:.2f}x; same results: {same}")
        print(json.dumps({"tasks": args.tasks, "workers_1_s": round(serial, 1), "workers": args.workers,
                          "workers_n_s": round(parallel, 1), "speedup": round(serial / parallel, 2),
                          "same_results": same}))
    else:
        suite = out / f"suite_{args.n}.yaml"
        if foldenv(["suite", "--n", str(args.n), "--seed", str(args.seed), "--out", str(suite)]) != 0:
            raise SystemExit("foldenv suite failed")
        wall = timed_eval(str(suite), args.planners, args.workers, out / f"suite_{args.n}",
                          args.config or "configs/eval/sweep.yaml")
        done = len(rows(out / f"suite_{args.n}"))
        print(f"{args.n} tasks x {args.planners}: {done} plans recorded in {wall:.0f} s with --workers {args.workers}")
        print(json.dumps({"tasks": args.n, "plans": done, "workers": args.workers, "wall_s": round(wall, 1)}))


if __name__ == "__main__":
    main()
