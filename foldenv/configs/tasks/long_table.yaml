# Raise both end leaves of a long table (configs/objects/long_table: 2.0 m long, a 0.30 m leaf
# hinged at each end). No robot.base: the planner places the PR2, and since no one placement
# reaches both leaves it chooses a second one and drives there between the two folds (docs/tasks.md,
# Base moves). The table stands fixed on the floor; each leaf swings while held on its own link.
name: long_table
object:
  urdf: configs/objects/long_table/long_table.urdf
  grasps: auto        # generated from the links' collision boxes
  grasp_generation: {end_grasps: true, tilts: [0.0]}  # the leaves' end edges too: their approach stays level as they swing
  hold: {right_leaf_hinge: child, left_leaf_hinge: child}
  named:
    folded: {right_leaf_hinge: 1.5708, left_leaf_hinge: 1.5708}
    unfolded: {right_leaf_hinge: 0.0, left_leaf_hinge: 0.0}
robot:
  torso: 0.1
start: folded
goal: unfolded
planner:
  seed: 0
  time_limit: 300
