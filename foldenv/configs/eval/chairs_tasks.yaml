# Chairs from both sides (fold_chair, fold_chair_left): chair dimensions and placements as training varies them, other draws; full and partial folds.
# Written by `foldenv suite --spec configs/eval/suites.yaml --only chairs` (training/suite.py): the first 8
# valid tasks of training/tasks.py's draw with seed 3100 (training draws with seed 0)
# over configs/tasks/fold_chair.yaml, configs/eval/bases/fold_chair_left.yaml, in turn; ranges: problems 4 (start, goal) pairs of the spec.
# Families: folding_chair 8. Dropped by training.suite.invalid_task (0): none
tasks:
- name: chairs_3100_000
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4647
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4171
      rear_leg_spread: 0.4049
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.0684
      y: -0.7118
      yaw: 1.5139
    joints:
      torso_lift_joint: 0.1503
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
- name: chairs_3100_001
  object:
    grasps: configs/grasps/folding_chair_left.yaml
    urdf: null
    dims:
      seat_height: 0.4672
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4144
      rear_leg_spread: 0.3934
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.1352
      y: 0.7011
      yaw: -1.5914
    joints:
      torso_lift_joint: 0.1474
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.33748
    seat_hinge: 1.8308
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_3100_002
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4454
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4139
      rear_leg_spread: 0.4145
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.1195
      y: -0.6914
      yaw: 1.6181
    joints:
      torso_lift_joint: 0.1602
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
- name: chairs_3100_003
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
      rear_hinge_height: 0.4208
      rear_leg_spread: 0.4158
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.0716
      y: 0.7405
      yaw: -1.5993
    joints:
      torso_lift_joint: 0.1515
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.30787
    seat_hinge: 1.8308
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_3100_004
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4648
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4125
      rear_leg_spread: 0.3809
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.0652
      y: -0.7077
      yaw: 1.5463
    joints:
      torso_lift_joint: 0.1431
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.35757
    seat_hinge: 1.8308
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_3100_005
  object:
    grasps: configs/grasps/folding_chair_left.yaml
    urdf: null
    dims:
      seat_height: 0.4615
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4286
      rear_leg_spread: 0.3985
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.129
      y: 0.7141
      yaw: -1.5873
    joints:
      torso_lift_joint: 0.1471
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 1.0
    seat_hinge: 0.0
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_3100_006
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4514
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.412
      rear_leg_spread: 0.4189
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.1066
      y: -0.7496
      yaw: 1.5871
    joints:
      torso_lift_joint: 0.138
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.28847
    seat_hinge: 1.8308
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 1.0
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chairs_3100_007
  object:
    grasps: configs/grasps/folding_chair_left.yaml
    urdf: null
    dims:
      seat_height: 0.432
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4137
      rear_leg_spread: 0.4129
      rear_fold: 3.141592653589793
      rear_width: 0.52
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: -0.1216
      y: 0.7163
      yaw: -1.5816
    joints:
      torso_lift_joint: 0.1463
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
