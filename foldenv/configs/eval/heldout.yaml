# Held-out evaluation suite: 24 tasks drawn by training/tasks.py with seed 1000
# (training draws with seed 0): other chair variants, robot placements and start/goal pairs.
tasks:
- name: heldout_1000_000
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4509
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4221
      rear_leg_spread: 0.3988
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.1237
      y: -0.7183
      yaw: 1.5337
    torso: 0.1413
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_001
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4521
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4273
      rear_leg_spread: 0.4122
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.1201
      y: -0.7386
      yaw: 1.6289
    torso: 0.1568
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
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_002
  object:
    grasps: configs/grasps/folding_chair.yaml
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
      rear_hinge_height: 0.4141
      rear_leg_spread: 0.405
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0878
      y: -0.6961
      yaw: 1.6278
    torso: 0.1362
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
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_003
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4479
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4104
      rear_leg_spread: 0.3916
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.1095
      y: -0.7307
      yaw: 1.6239
    torso: 0.1581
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
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_004
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4355
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4169
      rear_leg_spread: 0.4125
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.1281
      y: -0.7464
      yaw: 1.5485
    torso: 0.1468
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
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_005
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4304
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4191
      rear_leg_spread: 0.4023
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.1398
      y: -0.7321
      yaw: 1.5173
    torso: 0.1527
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
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_006
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4676
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4245
      rear_leg_spread: 0.4143
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0965
      y: -0.7272
      yaw: 1.5833
    torso: 0.1594
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_007
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4657
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4204
      rear_leg_spread: 0.3883
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.1161
      y: -0.6999
      yaw: 1.5329
    torso: 0.1374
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
- name: heldout_1000_008
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4394
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4232
      rear_leg_spread: 0.4007
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0741
      y: -0.7386
      yaw: 1.6285
    torso: 0.1457
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_009
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.441
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4165
      rear_leg_spread: 0.4051
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.1055
      y: -0.7454
      yaw: 1.5226
    torso: 0.1327
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.5
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_010
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4583
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4282
      rear_leg_spread: 0.3961
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0998
      y: -0.7355
      yaw: 1.5946
    torso: 0.1654
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_011
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4377
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4292
      rear_leg_spread: 0.407
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0807
      y: -0.724
      yaw: 1.5852
    torso: 0.1512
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
- name: heldout_1000_012
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4564
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.426
      rear_leg_spread: 0.3853
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0707
      y: -0.7076
      yaw: 1.5525
    torso: 0.1466
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_013
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4485
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4188
      rear_leg_spread: 0.3843
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0946
      y: -0.7369
      yaw: 1.5568
    torso: 0.1621
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_014
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4663
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4167
      rear_leg_spread: 0.3861
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0874
      y: -0.7349
      yaw: 1.6171
    torso: 0.1369
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_015
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4489
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4127
      rear_leg_spread: 0.4019
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.1237
      y: -0.7033
      yaw: 1.5764
    torso: 0.1554
  start:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  goal:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_016
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4328
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4291
      rear_leg_spread: 0.388
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.1173
      y: -0.7282
      yaw: 1.564
    torso: 0.1468
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_017
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4475
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4134
      rear_leg_spread: 0.3944
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0856
      y: -0.709
      yaw: 1.5203
    torso: 0.1334
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_018
  object:
    grasps: configs/grasps/folding_chair.yaml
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
      rear_hinge_height: 0.4124
      rear_leg_spread: 0.4108
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0997
      y: -0.7146
      yaw: 1.5923
    torso: 0.1566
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
- name: heldout_1000_019
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4533
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4194
      rear_leg_spread: 0.4049
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.093
      y: -0.7423
      yaw: 1.6083
    torso: 0.1664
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
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_020
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4453
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4206
      rear_leg_spread: 0.4068
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.1099
      y: -0.7276
      yaw: 1.6166
    torso: 0.1569
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_021
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4536
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4212
      rear_leg_spread: 0.4023
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0758
      y: -0.7382
      yaw: 1.6269
    torso: 0.1328
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_022
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4565
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4175
      rear_leg_spread: 0.3965
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.086
      y: -0.6978
      yaw: 1.5961
    torso: 0.1387
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.5
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: heldout_1000_023
  object:
    grasps: configs/grasps/folding_chair.yaml
    urdf: null
    dims:
      seat_height: 0.4441
      seat_depth: 0.4
      seat_width: 0.4
      seat_thickness: 0.03
      back_height: 0.8
      frame_width: 0.44
      back_tilt: 0.26
      tube: 0.025
      rear_hinge_height: 0.4273
      rear_leg_spread: 0.4
      rear_fold: 2.0
      rear_width: 0.52
  robot:
    base:
      x: -0.0834
      y: -0.7315
      yaw: 1.5279
    torso: 0.1416
  start:
    rear_leg_hinge: 0.0
    seat_hinge: 0.0
  goal:
    rear_leg_hinge: 2.0
    seat_hinge: 1.7107963267948967
  planner:
    time_limit: 120.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    samples_per_intersection: 1
    arm_time_limit: 1.0
