# The default task with generated grasps: fold the default chair, the PR2 standing at its
# right side, grasping wherever the chair's collision geometry offers the gripper a hold
# (`grasps: auto`, foldenv/grasp_generation.py; `foldenv grasps --task` lists and draws them).
name: fold_chair_auto
object:
  grasps: auto
  dims: {}
robot:
  base: {x: -0.1, y: -0.72, yaw: 1.5708}   # base_footprint in the chair frame (m, rad)
  torso: 0.15
start: unfolded
goal: folded
planner:
  seed: 0
  time_limit: 300   # the full fold with generated grasps: 9987 checks, about 180 s with the machine shared
  max_expansions: 5000
