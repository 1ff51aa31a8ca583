# Issue 11's evaluation on the chairs suite (configs/eval/chairs_tasks.yaml, drawn by
# `foldenv suite --spec configs/eval/suites.yaml --only chairs`): BFS, the hand-written heuristic and the learned frontier.
# A later run with --planners learned --resume runs/eval/chairs adds the learned rows beside the baselines'.
tasks: configs/eval/chairs_tasks.yaml
planners: [bfs, hand, learned]
model: null           # the shipped model
time_limit: 240      # s of wall time per plan: BFS folds the chair fully in 24-43 s idle, past 180 s with the machine shared
out: runs/eval/chairs
