# The default task: fold the default chair, the PR2 standing at its right side.
name: fold_chair
object:
  grasps: configs/grasps/folding_chair.yaml
  dims: {}            # ChairDims defaults; any field of foldenv.model.chair.ChairDims may be set
robot:
  base: {x: -0.1, y: -0.72, yaw: 1.5708}   # base_footprint in the chair frame (m, rad)
  torso: 0.15
start: unfolded       # a named configuration, or a map of joint name -> value
goal: folded
planner:
  seed: 0
  time_limit: 120
  max_expansions: 5000
  # Folds stop for a regrasp at 1 rad steps (and at the limits): no single stance folds the
  # chair all the way, and a coarser lattice leaves the search fewer configurations to visit.
  fold_step: 1.0
