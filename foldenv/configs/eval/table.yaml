# Issue 11's evaluation on the table suite (configs/eval/table_tasks.yaml, drawn by
# `foldenv suite --spec configs/eval/suites.yaml --only table`): BFS, the hand-written heuristic and the learned frontier.
# A later run with --planners learned --resume runs/eval/table adds the learned rows beside the baselines'.
tasks: configs/eval/table_tasks.yaml
planners: [bfs, hand, learned]
model: null           # the shipped model
max_checks: 3000      # reachability checks per plan: the budget, so solved counts do not depend on the machine's load
time_limit: 600      # s per plan: only a guard, far above what the check budget takes
out: runs/eval/table
