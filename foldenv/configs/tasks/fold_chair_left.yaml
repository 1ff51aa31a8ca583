# The default chair folded from its left side: the PR2 stands where it stands in
# fold_chair.yaml, mirrored across the chair's middle plane, and grasps where the chair's
# collision geometry offers the gripper a hold (`grasps: auto`). The chair is symmetric about
# that plane, so the generated list is the mirror image of fold_chair_auto.yaml's (the robot's
# side picks it: foldenv.model.grasp_generation.generate's `toward`). The mirrored hand list,
# configs/grasps/folding_chair_left.yaml, still loads as `object.grasps:`.
name: fold_chair_left
object:
  grasps: auto
  dims: {}
robot:
  base: {x: -0.1, y: 0.72, yaw: -1.5708}   # base_footprint in the chair frame (m, rad)
  torso: 0.15
start: unfolded
goal: folded
planner:
  seed: 0
  time_limit: 300   # as fold_chair_auto.yaml: the full fold with generated grasps, about 10,900 checks
  max_expansions: 5000
