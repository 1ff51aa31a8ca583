# The base of the evaluation suites (configs/eval/suites.yaml) as they were drawn: configs/tasks/fold_chair_left.yaml
# before it moved to `grasps: auto` (8510cf3), so the suites redraw the same from their seeds.
# The default chair folded from its left side: the PR2 stands where it stands in
# fold_chair.yaml, mirrored across the chair's middle plane.
name: fold_chair_left
object:
  grasps: configs/grasps/folding_chair_left.yaml
  dims: {}
robot:
  base: {x: -0.1, y: 0.72, yaw: -1.5708}   # base_footprint in the chair frame (m, rad)
  torso: 0.15
start: unfolded
goal: folded
planner:
  seed: 0
  time_limit: 120
  max_expansions: 5000
  fold_step: 1.0   # as in fold_chair.yaml
