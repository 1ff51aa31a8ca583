# Issue 11's evaluation on the chairs suite (configs/eval/chairs_tasks.yaml, drawn by
# `foldenv suite --spec configs/eval/suites.yaml --only chairs`): BFS, the hand-written heuristic and the learned frontier.
# A later run with --planners learned --resume runs/eval/chairs adds the learned rows beside the baselines'.
tasks: configs/eval/chairs_tasks.yaml
planners: [bfs, hand, learned]
model: null           # the shipped model
time_limit: 180       # s of wall time per plan (the machine shared: BFS's longest plan here, times 2 or more)
out: runs/eval/chairs
