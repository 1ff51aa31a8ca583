# Issue 11's evaluation on the chairs_wide suite (configs/eval/chairs_wide_tasks.yaml, drawn by
# `foldenv suite --spec configs/eval/suites.yaml --only chairs_wide`): BFS, the hand-written heuristic and the learned frontier.
# A later run with --planners learned --resume runs/eval/chairs_wide adds the learned rows beside the baselines'.
tasks: configs/eval/chairs_wide_tasks.yaml
planners: [bfs, hand, learned]
model: null           # the shipped model
time_limit: 240      # s of wall time per plan: BFS folds the chair fully in 24-43 s idle, past 180 s with the machine shared
out: runs/eval/chairs_wide
