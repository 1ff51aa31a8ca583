# Issue 11's evaluation on the table suite (configs/eval/table_tasks.yaml, drawn by
# `foldenv suite --spec configs/eval/suites.yaml --only table`): BFS, the hand-written heuristic and the learned frontier.
# A later run with --planners learned --resume runs/eval/table adds the learned rows beside the baselines'.
tasks: configs/eval/table_tasks.yaml
planners: [bfs, hand, learned]
model: null           # the shipped model
time_limit: 60       # s of wall time per plan (the machine shared: BFS's longest plan here, times 2 or more)
out: runs/eval/table
