# Baxter folds a bar-height folding chair, standing at its right side.
# Baxter's shoulders stand 1.33 m above the floor on its pedestal: the default chair's seat
# (0.45 m) and rear legs lie below what its grippers reach side-on (IK from every placement
# tried found only back-frame grasps with the chair unfolded: benchmarks/baxter_reach.py).
# A bar-height chair (seat 0.76 m, a real everyday size) puts the grasps in its reach.
name: baxter_bar_chair
object:
  grasps: configs/grasps/bar_chair.yaml
  dims: {seat_height: 0.76, back_height: 1.10, rear_hinge_height: 0.72}
robot:
  file: configs/robots/baxter.yaml
  base: {x: 0.0, y: -0.95, yaw: 1.5708}   # the base link in the chair frame (m, rad); it stands on its pedestal
start: unfolded
goal: folded
planner:
  seed: 0
  time_limit: 120
  max_expansions: 5000
