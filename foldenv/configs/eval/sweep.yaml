# A large drawn sweep (`foldenv suite` then `foldenv eval --config configs/eval/sweep.yaml --tasks SUITE`):
# both planners, a shorter per-plan budget than the held-out evaluation, two plans at a time on Ray.
tasks: runs/suite.yaml
planners: [bfs, learned]
time_limit: 20        # s per plan
workers: 2
out: runs/sweep
