# Held-out evaluation: BFS, the hand-written heuristic (A*) and the learned frontier on 24 tasks training never saw.
tasks: configs/eval/heldout.yaml
planners: [bfs, hand, learned]
model: null           # the shipped models/candidate_policy.safetensors
time_limit: 120       # s per plan
out: runs/eval
