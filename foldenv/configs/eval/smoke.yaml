# One-task evaluation for the CI smoke test.
tasks:
- name: smoke_2000_000
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.453
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4231
      rear_leg_spread: 0.3811
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0995
      y: -0.7112
      yaw: 1.5431
    torso: 0.1685
  start:
    rear_leg_hinge: 1.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 1.0
    seat_hinge: 1.0
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
