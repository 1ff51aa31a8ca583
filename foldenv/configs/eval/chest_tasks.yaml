# A training family, for in-distribution figures: the chest of drawers (three prismatic drawers, hold: child), other draws.
# Written by `foldenv suite --spec configs/eval/suites.yaml --only chest` (training/suite.py): the first 8
# valid tasks of training/tasks.py's draw with seed 3300 (training draws with seed 0)
# over configs/eval/bases/chest_of_drawers.yaml, in turn; ranges: the defaults.
# Families: chest_of_drawers 8. Dropped by training.suite.invalid_task (0): none
tasks:
- name: chest_3300_000
  object:
    grasps: configs/objects/chest_of_drawers/grasps.yaml
    urdf: configs/objects/chest_of_drawers/chest_of_drawers.urdf
    hold:
      bottom_drawer_slide: child
      middle_drawer_slide: child
      top_drawer_slide: child
    named:
      closed: &id001
        top_drawer_slide: 0.0
        middle_drawer_slide: 0.0
        bottom_drawer_slide: 0.0
      open: &id002
        top_drawer_slide: 0.2
        middle_drawer_slide: 0.2
        bottom_drawer_slide: 0.2
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 0.9714
      y: 0.0154
      yaw: 3.124
    joints:
      torso_lift_joint: 0.1415
  start:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.0
  goal:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.1
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chest_3300_001
  object:
    grasps: configs/objects/chest_of_drawers/grasps.yaml
    urdf: configs/objects/chest_of_drawers/chest_of_drawers.urdf
    hold:
      bottom_drawer_slide: child
      middle_drawer_slide: child
      top_drawer_slide: child
    named:
      closed: *id001
      open: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 0.9211
      y: -0.015
      yaw: 3.1578
    joints:
      torso_lift_joint: 0.1475
  start:
    bottom_drawer_slide: 0.2
    middle_drawer_slide: 0.2
    top_drawer_slide: 0.2
  goal:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chest_3300_002
  object:
    grasps: configs/objects/chest_of_drawers/grasps.yaml
    urdf: configs/objects/chest_of_drawers/chest_of_drawers.urdf
    hold:
      bottom_drawer_slide: child
      middle_drawer_slide: child
      top_drawer_slide: child
    named:
      closed: *id001
      open: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 0.9368
      y: -0.0103
      yaw: 3.1607
    joints:
      torso_lift_joint: 0.1504
  start:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.0
  goal:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.1
    top_drawer_slide: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chest_3300_003
  object:
    grasps: configs/objects/chest_of_drawers/grasps.yaml
    urdf: configs/objects/chest_of_drawers/chest_of_drawers.urdf
    hold:
      bottom_drawer_slide: child
      middle_drawer_slide: child
      top_drawer_slide: child
    named:
      closed: *id001
      open: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 0.9885
      y: 0.0194
      yaw: 3.1229
    joints:
      torso_lift_joint: 0.1567
  start:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.0
  goal:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.1
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chest_3300_004
  object:
    grasps: configs/objects/chest_of_drawers/grasps.yaml
    urdf: configs/objects/chest_of_drawers/chest_of_drawers.urdf
    hold:
      bottom_drawer_slide: child
      middle_drawer_slide: child
      top_drawer_slide: child
    named:
      closed: *id001
      open: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 0.9483
      y: 0.0234
      yaw: 3.1379
    joints:
      torso_lift_joint: 0.136
  start:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.0
  goal:
    bottom_drawer_slide: 0.1
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chest_3300_005
  object:
    grasps: configs/objects/chest_of_drawers/grasps.yaml
    urdf: configs/objects/chest_of_drawers/chest_of_drawers.urdf
    hold:
      bottom_drawer_slide: child
      middle_drawer_slide: child
      top_drawer_slide: child
    named:
      closed: *id001
      open: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 0.9158
      y: -0.0153
      yaw: 3.088
    joints:
      torso_lift_joint: 0.1642
  start:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.0
  goal:
    bottom_drawer_slide: 0.1
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chest_3300_006
  object:
    grasps: configs/objects/chest_of_drawers/grasps.yaml
    urdf: configs/objects/chest_of_drawers/chest_of_drawers.urdf
    hold:
      bottom_drawer_slide: child
      middle_drawer_slide: child
      top_drawer_slide: child
    named:
      closed: *id001
      open: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 0.9488
      y: 0.0205
      yaw: 3.17
    joints:
      torso_lift_joint: 0.1689
  start:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.0
  goal:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.1
    top_drawer_slide: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: chest_3300_007
  object:
    grasps: configs/objects/chest_of_drawers/grasps.yaml
    urdf: configs/objects/chest_of_drawers/chest_of_drawers.urdf
    hold:
      bottom_drawer_slide: child
      middle_drawer_slide: child
      top_drawer_slide: child
    named:
      closed: *id001
      open: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 0.9229
      y: 0.0213
      yaw: 3.1375
    joints:
      torso_lift_joint: 0.1575
  start:
    bottom_drawer_slide: 0.0
    middle_drawer_slide: 0.0
    top_drawer_slide: 0.0
  goal:
    bottom_drawer_slide: 0.2
    middle_drawer_slide: 0.2
    top_drawer_slide: 0.2
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
