seed: 0
net_arch:
- 64
- 64
tasks:
  n: 40
  ranges:
    seat_height:
    - 0.43
    - 0.47
    rear_hinge_height:
    - 0.41
    - 0.43
    rear_leg_spread:
    - 0.38
    - 0.42
    base_dx:
    - -0.04
    - 0.04
    base_dy:
    - -0.03
    - 0.03
    base_dyaw:
    - -0.06
    - 0.06
    torso:
    - 0.13
    - 0.17
    problems:
    - - unfolded
      - folded
    - - unfolded
      - folded
    - - folded
      - unfolded
    - - seat_hinge: 0.5
      - folded
    - - unfolded
      - seat_hinge: 1.0
    - - unfolded
      - rear_leg_hinge: 1.0
    - - rear_leg_hinge: 1.0
      - seat_hinge: 1.0
        rear_leg_hinge: 1.0
expert:
  max_checks: 4000
  max_expansions: 5000
  time_limit: 900.0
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
