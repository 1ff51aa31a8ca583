"""How fast does foldenv/FoldChair-v0 step, with and without the transition cache?

Replays one scripted episode of the default task (grasps that succeed and fail, folds,
a fold past the reachable range, releases, a few illegal actions) through `gym.make`:

- uncached: `cache=False`, so every allowed step is one `StanceGraph.step` (IK, collision
  checks, OMPL); the stance graph still reuses the grasp solutions it sampled before;
- cached: a fresh environment loading the transition file the uncached pass wrote. Its
  World is never built: the benchmark fails if a cached step touches pybullet.

Last line: one JSON object {"steps_per_s_cached": ..., "steps_per_s_uncached": ...}.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import gymnasium as gym

import foldenv  # noqa: F401  registers the environment
from foldenv.graph.transition_cache import TransitionCache

SCRIPT = (
    ["left gripper: grasp back_right_tube_55"]  # unreachable from the start
    + ["right gripper: grasp seat_right_edge_12", "left gripper: grasp backrest_top_right"]
    + ["fold seat_hinge up one step"] * 4  # the last one stops short
    + ["fold rear_leg_hinge up one step"]  # illegal in this stance
    + ["fold seat_hinge down one step"] * 2
    + ["right gripper: release", "left gripper: release", "right gripper: release"]
    + ["right gripper: grasp rear_leg_diag_06", "left gripper: grasp backrest_top_right"]
    + ["fold rear_leg_hinge up one step"] * 2
    + ["left gripper: release", "right gripper: release"]
)


def run_episodes(env, actions: list[int], steps: int) -> tuple[int, float, dict]:
    work = {"reachability_checks": 0, "cache_hits": 0}
    done = 0
    t0 = time.perf_counter()
    while done < steps:
        env.reset(seed=0)
        for a in actions:
            _, _, terminated, truncated, info = env.step(a)
            done += 1
            for k in work:
                work[k] += info["work"][k]
            if terminated or truncated or done >= steps:
                break
    return done, time.perf_counter() - t0, work


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--uncached-episodes", type=int, default=3)
    ap.add_argument("--cached-steps", type=int, default=20000)
    args = ap.parse_args(argv)

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "transitions.jsonl"
        env = gym.make("foldenv/FoldChair-v0", cache=False)
        names = env.unwrapped.action_names
        actions = [names.index(n) for n in SCRIPT]
        writer = TransitionCache(path)
        # Warm-up outside the clock: the first episode builds the World and samples grasps.
        env.reset(seed=0)
        env.unwrapped.cache = writer
        run_episodes(env, actions, len(actions))
        env.unwrapped.cache = None
        writer.close()
        n_u, t_u, work_u = run_episodes(env, actions, args.uncached_episodes * len(actions))
        env.close()
        print(f"uncached: {n_u} steps in {t_u:.2f} s = {n_u / t_u:.1f} steps/s "
              f"({work_u['reachability_checks']} reachability checks)")

        env = gym.make("foldenv/FoldChair-v0", cache_file=str(path))
        n_c, t_c, work_c = run_episodes(env, actions, args.cached_steps)
        built = env.unwrapped._world is not None
        env.close()
        print(f"cached:   {n_c} steps in {t_c:.2f} s = {n_c / t_c:.0f} steps/s "
              f"({work_c['cache_hits']} cache hits, {work_c['reachability_checks']} reachability checks, "
              f"world built: {built})")
        if built or work_c["reachability_checks"]:
            raise SystemExit("cached steps touched pybullet: the transition cache missed")
    print(json.dumps({"steps_per_s_cached": round(n_c / t_c, 1), "steps_per_s_uncached": round(n_u / t_u, 2)}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
