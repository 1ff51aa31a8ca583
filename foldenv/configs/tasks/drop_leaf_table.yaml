# Raise the leaf of a drop-leaf table (configs/objects/drop_leaf_table) and open its drawer,
# the PR2 standing at the table's drawer end. The table stands fixed on the floor; the leaf
# swings and the drawer slides while held on their own link (hold: child).
name: drop_leaf_table
object:
  urdf: configs/objects/drop_leaf_table/drop_leaf_table.urdf
  grasps: auto        # generated from the links' collision boxes
  grasp_generation: {end_grasps: true, tilts: [0.0]}  # the leaf's end edge too: its approach stays level as it swings
  hold: {leaf_hinge: child, drawer_slide: child}
  named:
    folded: {leaf_hinge: 1.5708, drawer_slide: 0.0}
    unfolded: {leaf_hinge: 0.0, drawer_slide: 0.0}
robot:
  base: {x: 1.05, y: -0.15, yaw: 3.1416}   # facing the drawer end, its right arm by the drawer
  torso: 0.1
start: folded
goal: {leaf_hinge: 0.0, drawer_slide: 0.2}
planner:
  seed: 0
  time_limit: 60
