"""How cheap are the learned heuristic's candidate features and scores?

For each task, the candidates of its start state are described with `foldenv.envs.candidates`
(pinocchio FK only; no pybullet, no reachability check) with cold FK caches, and scored by the
set network (`foldenv.learning.set_policy.SetScorer`, untrained, the shipped size). Prints µs per
candidate for each; last line: one JSON object of the medians.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

TASKS = ("fold_chair", "fold_chair_left", "fold_chair_auto", "chest_of_drawers", "drop_leaf_table")


def main() -> None:
    import torch

    from foldenv.envs.candidates import as_rows
    from foldenv.envs.fold_candidates import FoldCandidatesEnv
    from foldenv.learning.set_policy import SetScorer

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=50)
    args = ap.parse_args()
    torch.set_num_threads(1)
    out = {}
    for name in TASKS:
        env = FoldCandidatesEnv(name)
        env.reset(seed=0)
        graph, feats = env.context(env.task)
        state = graph.start()
        cands, f = feats.describe(state, 0)
        net = SetScorer(128, f.shape[1], (64, 64))
        t_feat, t_net, n = 0.0, 0.0, 0
        for _ in range(args.repeat):
            feats._links.clear()
            feats._tools.clear()  # cold: every FK again
            t0 = time.perf_counter()
            cands, f = feats.describe(state, 0)
            t1 = time.perf_counter()
            with torch.no_grad():
                net.scores(torch.as_tensor(as_rows(f)[None]))
            t_net += time.perf_counter() - t1
            t_feat += t1 - t0
            n += len(cands)
        out[name] = {"candidates": len(cands), "features_us": 1e6 * t_feat / n, "score_us": 1e6 * t_net / n}
        print(f"{name:18s} {len(cands):3d} candidates  features {out[name]['features_us']:6.1f} us/candidate  "
              f"scores {out[name]['score_us']:6.1f} us/candidate")
        env.close()
    print(json.dumps({"features_us_median": round(statistics.median(v["features_us"] for v in out.values()), 1),
                      "score_us_median": round(statistics.median(v["score_us"] for v in out.values()), 1)}))


if __name__ == "__main__":
    np.set_printoptions(precision=3)
    main()
