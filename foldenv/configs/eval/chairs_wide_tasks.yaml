# Wide chair placements, both sides: base +-10 cm, +-0.2 rad about each task's own, the torso over its joint's range; full and partial folds.
# Written by `foldenv suite --spec configs/eval/suites.yaml --only chairs_wide` (training/suite.py): the first 8
# valid tasks of training/tasks.py's draw with seed 3200 (training draws with seed 0)
# over configs/tasks/fold_chair.yaml, configs/eval/bases/fold_chair_left.yaml, in turn; ranges: base_dx [-0.1, 0.1], base_dy [-0.1, 0.1], base_dyaw [-0.2, 0.2], torso_over_limits True, problems 4 (start, goal) pairs of the spec.
# Families: folding_chair 8. Dropped by training.suite.invalid_task (0): none
tasks:
- name: chairs_wide_3200_000
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4621
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4189
      rear_leg_spread: 0.4079
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.1364
      y: -0.6214
      yaw: 1.5865
    joints:
      torso_lift_joint: 0.1449
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 0.0
    seat_hinge: 1.0
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_wide_3200_001
  object:
    grasps: configs/grasps/folding_chair_left.yaml
    urdf: null
    dims:
      seat_height: 0.4503
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4265
      rear_leg_spread: 0.4038
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.1313
      y: 0.7656
      yaw: -1.5762
    joints:
      torso_lift_joint: 0.1298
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
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_wide_3200_002
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4424
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4281
      rear_leg_spread: 0.394
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.1494
      y: -0.7942
      yaw: 1.6503
    joints:
      torso_lift_joint: 0.1763
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.35769
    seat_hinge: 1.8308
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_wide_3200_003
  object:
    grasps: configs/grasps/folding_chair_left.yaml
    urdf: null
    dims:
      seat_height: 0.4556
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.425
      rear_leg_spread: 0.3912
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.1382
      y: 0.7962
      yaw: -1.7496
    joints:
      torso_lift_joint: 0.2579
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.35802
    seat_hinge: 1.8308
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_wide_3200_004
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4447
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4243
      rear_leg_spread: 0.3851
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.0953
      y: -0.813
      yaw: 1.4214
    joints:
      torso_lift_joint: 0.1394
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 0.0
    seat_hinge: 1.0
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_wide_3200_005
  object:
    grasps: configs/grasps/folding_chair_left.yaml
    urdf: null
    dims:
      seat_height: 0.4524
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4201
      rear_leg_spread: 0.4004
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.1605
      y: 0.7353
      yaw: -1.7587
    joints:
      torso_lift_joint: 0.232
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 0.0
    seat_hinge: 1.0
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_wide_3200_006
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4613
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4259
      rear_leg_spread: 0.3858
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.1165
      y: -0.6236
      yaw: 1.7524
    joints:
      torso_lift_joint: 0.0057
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.36927
    seat_hinge: 1.8308
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_wide_3200_007
  object:
    grasps: configs/grasps/folding_chair_left.yaml
    urdf: null
    dims:
      seat_height: 0.4412
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4256
      rear_leg_spread: 0.3817
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.0943
      y: 0.8183
      yaw: -1.395
    joints:
      torso_lift_joint: 0.1097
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
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
