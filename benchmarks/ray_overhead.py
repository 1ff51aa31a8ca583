"""What a Ray task costs over calling the function here: trivial jobs through training.sweep.

Starts a local Ray instance (its start-up time is printed), then runs sweeps of a job that does
nothing: the median round trip of one job alone (submit, run on a worker, result back), and the
time per job of a sweep of many kept `--workers` in flight. Last line: one JSON object.
Run: python benchmarks/ray_overhead.py [--jobs 500] [--workers 2]
"""

import argparse
import json
import logging
import time

import numpy as np
import ray

from training.sweep import run_jobs


def nothing(x):
    return x


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", type=int, default=500, help="trivial jobs in the sweep")
    ap.add_argument("--workers", type=int, default=2, help="local Ray CPUs, and jobs in flight")
    args = ap.parse_args()
    t0 = time.perf_counter()
    ray.init(num_cpus=args.workers, include_dashboard=False, log_to_driver=False, logging_level=logging.ERROR)
    start_s = time.perf_counter() - t0
    try:
        run_jobs(nothing, list(range(4 * args.workers)), workers=args.workers)  # warm the workers
        alone = []
        for i in range(50):
            t = time.perf_counter()
            run_jobs(nothing, [i], workers=args.workers)
            alone.append(time.perf_counter() - t)
        t = time.perf_counter()
        out = run_jobs(nothing, list(range(args.jobs)), workers=args.workers)
        sweep_s = time.perf_counter() - t
        assert out == list(range(args.jobs))
    finally:
        ray.shutdown()
    here = []
    for i in range(50):
        t = time.perf_counter()
        run_jobs(nothing, [i])
        here.append(time.perf_counter() - t)
    fig = {"ray_start_s": round(start_s, 2), "round_trip_ms_median": round(1e3 * float(np.median(alone)), 3),
           "sweep_ms_per_job": round(1e3 * sweep_s / args.jobs, 3), "jobs": args.jobs, "workers": args.workers,
           "in_process_ms_median": round(1e3 * float(np.median(here)), 4)}
    print(f"Ray start {fig['ray_start_s']} s; one trivial job alone {fig['round_trip_ms_median']} ms (median of 50); "
          f"{args.jobs} jobs, {args.workers} in flight: {fig['sweep_ms_per_job']} ms per job; "
          f"in-process {fig['in_process_ms_median']} ms")
    print(json.dumps(fig))


if __name__ == "__main__":
    main()
