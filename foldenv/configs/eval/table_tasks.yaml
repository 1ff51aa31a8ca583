# Held-out family: the drop-leaf table (revolute leaf, prismatic drawer, grasps auto), placements and start/goal pairs varied.
# Written by `foldenv suite --spec configs/eval/suites.yaml --only table` (training/suite.py): the first 10
# valid tasks of training/tasks.py's draw with seed 3000 (training draws with seed 0)
# over configs/tasks/drop_leaf_table.yaml, in turn; ranges: base_dx [-0.05, 0.05], base_dy [-0.05, 0.05], base_dyaw [-0.1, 0.1], problems 5 (start, goal) pairs of the spec.
# Families: drop_leaf_table 10. Dropped by training.suite.invalid_task (0): none
tasks:
- name: table_3000_000
  object:
    grasps: auto
    urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
    grasp_generation:
      spacing: 0.25
      tilts:
      - 0.0
      around: 4
      edge_fill: 0.75
      mesh_samples: 200
      dedupe_distance: 0.02
      dedupe_angle: 0.3490658503988659
      end_grasps: true
      max_per_link: 12
      turn_weight: 0.1
    hold:
      drawer_slide: child
      leaf_hinge: child
    named:
      folded: &id001
        leaf_hinge: 1.5708
        drawer_slide: 0.0
      unfolded: &id002
        leaf_hinge: 0.0
        drawer_slide: 0.0
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 1.0437
      y: -0.1672
      yaw: 3.1258
    joints:
      torso_lift_joint: 0.0878
  start:
    drawer_slide: 0.2
    leaf_hinge: 1.5708
  goal:
    drawer_slide: 0.0
    leaf_hinge: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: table_3000_001
  object:
    grasps: auto
    urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
    grasp_generation:
      spacing: 0.25
      tilts:
      - 0.0
      around: 4
      edge_fill: 0.75
      mesh_samples: 200
      dedupe_distance: 0.02
      dedupe_angle: 0.3490658503988659
      end_grasps: true
      max_per_link: 12
      turn_weight: 0.1
    hold:
      drawer_slide: child
      leaf_hinge: child
    named:
      folded: *id001
      unfolded: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 1.0174
      y: -0.1385
      yaw: 3.2189
    joints:
      torso_lift_joint: 0.1112
  start:
    drawer_slide: 0.0
    leaf_hinge: 0.0
  goal:
    drawer_slide: 0.2
    leaf_hinge: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: table_3000_002
  object:
    grasps: auto
    urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
    grasp_generation:
      spacing: 0.25
      tilts:
      - 0.0
      around: 4
      edge_fill: 0.75
      mesh_samples: 200
      dedupe_distance: 0.02
      dedupe_angle: 0.3490658503988659
      end_grasps: true
      max_per_link: 12
      turn_weight: 0.1
    hold:
      drawer_slide: child
      leaf_hinge: child
    named:
      folded: *id001
      unfolded: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 1.0434
      y: -0.1701
      yaw: 3.2074
    joints:
      torso_lift_joint: 0.082
  start:
    drawer_slide: 0.0
    leaf_hinge: 1.5708
  goal:
    drawer_slide: 0.0
    leaf_hinge: 0.7854
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: table_3000_003
  object:
    grasps: auto
    urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
    grasp_generation:
      spacing: 0.25
      tilts:
      - 0.0
      around: 4
      edge_fill: 0.75
      mesh_samples: 200
      dedupe_distance: 0.02
      dedupe_angle: 0.3490658503988659
      end_grasps: true
      max_per_link: 12
      turn_weight: 0.1
    hold:
      drawer_slide: child
      leaf_hinge: child
    named:
      folded: *id001
      unfolded: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 1.0111
      y: -0.1032
      yaw: 3.0479
    joints:
      torso_lift_joint: 0.11
  start:
    drawer_slide: 0.0
    leaf_hinge: 1.5708
  goal:
    drawer_slide: 0.2
    leaf_hinge: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: table_3000_004
  object:
    grasps: auto
    urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
    grasp_generation:
      spacing: 0.25
      tilts:
      - 0.0
      around: 4
      edge_fill: 0.75
      mesh_samples: 200
      dedupe_distance: 0.02
      dedupe_angle: 0.3490658503988659
      end_grasps: true
      max_per_link: 12
      turn_weight: 0.1
    hold:
      drawer_slide: child
      leaf_hinge: child
    named:
      folded: *id001
      unfolded: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 1.0941
      y: -0.1497
      yaw: 3.1341
    joints:
      torso_lift_joint: 0.0906
  start:
    drawer_slide: 0.0
    leaf_hinge: 0.0
  goal:
    drawer_slide: 0.2
    leaf_hinge: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: table_3000_005
  object:
    grasps: auto
    urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
    grasp_generation:
      spacing: 0.25
      tilts:
      - 0.0
      around: 4
      edge_fill: 0.75
      mesh_samples: 200
      dedupe_distance: 0.02
      dedupe_angle: 0.3490658503988659
      end_grasps: true
      max_per_link: 12
      turn_weight: 0.1
    hold:
      drawer_slide: child
      leaf_hinge: child
    named:
      folded: *id001
      unfolded: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 1.0312
      y: -0.1956
      yaw: 3.1126
    joints:
      torso_lift_joint: 0.1153
  start:
    drawer_slide: 0.0
    leaf_hinge: 1.5708
  goal:
    drawer_slide: 0.2
    leaf_hinge: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: table_3000_006
  object:
    grasps: auto
    urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
    grasp_generation:
      spacing: 0.25
      tilts:
      - 0.0
      around: 4
      edge_fill: 0.75
      mesh_samples: 200
      dedupe_distance: 0.02
      dedupe_angle: 0.3490658503988659
      end_grasps: true
      max_per_link: 12
      turn_weight: 0.1
    hold:
      drawer_slide: child
      leaf_hinge: child
    named:
      folded: *id001
      unfolded: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 1.0139
      y: -0.1276
      yaw: 3.0423
    joints:
      torso_lift_joint: 0.0924
  start:
    drawer_slide: 0.0
    leaf_hinge: 1.5708
  goal:
    drawer_slide: 0.0
    leaf_hinge: 0.7854
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: table_3000_007
  object:
    grasps: auto
    urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
    grasp_generation:
      spacing: 0.25
      tilts:
      - 0.0
      around: 4
      edge_fill: 0.75
      mesh_samples: 200
      dedupe_distance: 0.02
      dedupe_angle: 0.3490658503988659
      end_grasps: true
      max_per_link: 12
      turn_weight: 0.1
    hold:
      drawer_slide: child
      leaf_hinge: child
    named:
      folded: *id001
      unfolded: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 1.0561
      y: -0.1226
      yaw: 3.2153
    joints:
      torso_lift_joint: 0.0982
  start:
    drawer_slide: 0.0
    leaf_hinge: 1.5708
  goal:
    drawer_slide: 0.2
    leaf_hinge: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: table_3000_008
  object:
    grasps: auto
    urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
    grasp_generation:
      spacing: 0.25
      tilts:
      - 0.0
      around: 4
      edge_fill: 0.75
      mesh_samples: 200
      dedupe_distance: 0.02
      dedupe_angle: 0.3490658503988659
      end_grasps: true
      max_per_link: 12
      turn_weight: 0.1
    hold:
      drawer_slide: child
      leaf_hinge: child
    named:
      folded: *id001
      unfolded: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 1.0155
      y: -0.1603
      yaw: 3.2015
    joints:
      torso_lift_joint: 0.0963
  start:
    drawer_slide: 0.2
    leaf_hinge: 1.5708
  goal:
    drawer_slide: 0.0
    leaf_hinge: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
- name: table_3000_009
  object:
    grasps: auto
    urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
    grasp_generation:
      spacing: 0.25
      tilts:
      - 0.0
      around: 4
      edge_fill: 0.75
      mesh_samples: 200
      dedupe_distance: 0.02
      dedupe_angle: 0.3490658503988659
      end_grasps: true
      max_per_link: 12
      turn_weight: 0.1
    hold:
      drawer_slide: child
      leaf_hinge: child
    named:
      folded: *id001
      unfolded: *id002
  robot:
    file: configs/robots/pr2.yaml
    base:
      x: 1.0865
      y: -0.1123
      yaw: 3.0757
    joints:
      torso_lift_joint: 0.1056
  start:
    drawer_slide: 0.0
    leaf_hinge: 0.0
  goal:
    drawer_slide: 0.2
    leaf_hinge: 0.0
  planner:
    time_limit: 60.0
    max_expansions: 5000
    seed: 0
    fold_step: 0.5
    prismatic_fold_step: 0.1
    samples_per_intersection: 1
    arm_time_limit: 1.0
