# Issue 11's evaluation on the chairs_wide suite (configs/eval/chairs_wide_tasks.yaml, drawn by
# `foldenv suite --spec configs/eval/suites.yaml --only chairs_wide`): BFS, the hand-written heuristic and the learned frontier.
# A later run with --planners learned --resume runs/eval/chairs_wide adds the learned rows beside the baselines'.
tasks: configs/eval/chairs_wide_tasks.yaml
planners: [bfs, hand, learned]
model: null           # the shipped model
time_limit: 180       # s of wall time per plan (the machine shared: BFS's longest plan here, times 2 or more)
out: runs/eval/chairs_wide
