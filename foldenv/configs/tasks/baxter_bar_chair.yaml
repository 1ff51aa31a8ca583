# Baxter folds a bar-height folding chair, standing at its right side.
# Baxter's shoulders stand 1.33 m above the floor on its pedestal: the default chair's seat
# (0.45 m) and rear legs lie below what its grippers reach side-on (IK from the placements
# tried finds at most 3 of its 15 grasp points with the chair unfolded, none on the seat:
# benchmarks/baxter_reach.py). A bar-height chair (seat 0.76 m, a real everyday size) puts
# the grasps within reach; standing 0.95 m from the chair's middle keeps the forearms clear
# of the pedestal as they reach down to the seat.
name: baxter_bar_chair
object:
  grasps: configs/grasps/bar_chair.yaml
  dims: {seat_height: 0.76, back_height: 1.10, rear_hinge_height: 0.72}
robot:
  file: configs/robots/baxter.yaml
  base: {x: -0.2, y: -0.95, yaw: 1.5708}   # the base link in the chair frame (m, rad); it stands on its pedestal
start: unfolded
# The rear legs to 2.0 rad and the seat to 0.12 rad short of the back frame, as the PR2's
# default task folds them (written out, so a change of what `folded` means leaves this task as it is).
goal: {rear_leg_hinge: 2.0, seat_hinge: 1.7107963267948967}
planner:
  seed: 0
  # The search needs about 22 s of CPU (1362 reachability checks); the budget is wall time,
  # which stretches past 120 s when the cores are shared.
  time_limit: 300
  max_expansions: 5000
