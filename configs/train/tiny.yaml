# A smoke-test training run (CI): two tasks, a few epochs, a few hundred PPO steps.
seed: 1
net_arch: [16, 16]
tasks: {n: 2}
expert: {time_limit: 120}  # BFS solves its two tasks in 15-40 s
bc: {epochs: 5, batch_size: 64}
ppo: {timesteps: 128, n_steps: 32, batch_size: 32, n_epochs: 1}
checkpoint_every: 64
out: runs/train/tiny
