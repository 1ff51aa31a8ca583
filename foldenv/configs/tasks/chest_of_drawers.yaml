# Open the three drawers of a chest of drawers (configs/objects/chest_of_drawers), the PR2
# standing in front of it. The carcass stands on the floor, fixed; a drawer slides while its
# pull is held (hold: child).
name: chest_of_drawers
object:
  urdf: configs/objects/chest_of_drawers/chest_of_drawers.urdf
  # Generated from the collision geometry, at most 4 per link: 14, 10 on the drawers (the top
  # drawer's pull, front and side; 3 on each other pull); the carcass's are never used (hold:
  # child). With the default 12 per link (30, 18 on the drawers) BFS needs 3064 checks, with 4
  # 1157. The hand list, configs/objects/chest_of_drawers/grasps.yaml (each pull pinched from
  # the front), still loads as `object.grasps:` (566 checks).
  grasps: auto
  grasp_generation: {max_per_link: 4}
  pose: {x: 0.0, y: 0.0, z: 0.0, yaw: 0.0}
  hold: {top_drawer_slide: child, middle_drawer_slide: child, bottom_drawer_slide: child}
  named:
    closed: {top_drawer_slide: 0.0, middle_drawer_slide: 0.0, bottom_drawer_slide: 0.0}
    open: {top_drawer_slide: 0.2, middle_drawer_slide: 0.2, bottom_drawer_slide: 0.2}
robot:
  base: {x: 0.95, y: 0.0, yaw: 3.1416}   # facing the chest's front, 0.725 m from it
  torso: 0.15
start: closed
goal: open
planner:
  seed: 0
  time_limit: 120   # 1157 checks: about 13 s of CPU (a shared machine took 69 s of wall)
