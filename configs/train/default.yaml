# The shipped model (models/fold_chair_policy.zip): BFS solutions of 40 training tasks
# (chair variants, robot placements, start/goal pairs from training/tasks.py, seed 0)
# cloned into a MaskablePPO policy on foldenv/FoldChair-v0. ppo.timesteps > 0 would
# fine-tune the clone with MaskablePPO on the environment afterwards.
seed: 0
net_arch: [64, 64]
tasks:
  n: 40
  ranges: {}          # training/tasks.py TaskRanges defaults
expert:               # each BFS plan is bounded by work, so any machine trains the same model
  max_checks: 4000    # reachability checks per plan
  max_expansions: 5000
  time_limit: 900     # s per plan: only a guard, far above what the work budget takes
bc:
  epochs: 300
  batch_size: 256
  learning_rate: 0.001
  vf_coef: 0.5
ppo:
  timesteps: 0
  n_envs: 1
  n_steps: 64
  batch_size: 64
  n_epochs: 4
  learning_rate: 0.0003
  gamma: 0.99
  ent_coef: 0.0
  max_episode_steps: 40
checkpoint_every: 1000
out: runs/train/default
