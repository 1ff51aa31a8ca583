# Issue 11's evaluation on the chairs suite (configs/eval/chairs_tasks.yaml, drawn by
# `foldenv suite --spec configs/eval/suites.yaml --only chairs`): BFS, the hand-written heuristic and the learned frontier.
# A later run with --planners learned --resume runs/eval/chairs adds the learned rows beside the baselines'.
tasks: configs/eval/chairs_tasks.yaml
planners: [bfs, hand, learned]
model: null           # the shipped model
max_checks: 4000      # reachability checks per plan: the budget, so solved counts do not depend on the machine's load
time_limit: 900      # s per plan: only a guard, far above what the check budget takes
out: runs/eval/chairs
