# A smoke-test training run (CI): two tasks, a few epochs, a few hundred PPO steps.
seed: 1
net_arch: [16, 16]
# Two cheap problems (the default chair's full fold is a 14-transition search, beyond this budget).
tasks: {n: 2, ranges: {problems: [[unfolded, {seat_hinge: 1.0}], [unfolded, {rear_leg_hinge: 1.0}]]}}
expert: {max_checks: 600, max_expansions: 2000, time_limit: 600}  # a work budget; time only a guard
bc: {epochs: 5, batch_size: 64}
ppo: {timesteps: 128, n_steps: 32, batch_size: 32, n_epochs: 1}
checkpoint_every: 64
out: runs/train/tiny
