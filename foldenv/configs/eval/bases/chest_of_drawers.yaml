# The base of the evaluation suites (configs/eval/suites.yaml) as they were drawn: configs/tasks/chest_of_drawers.yaml
# before it moved to `grasps: auto` (8510cf3), so the suites redraw the same from their seeds.
# Open the three drawers of a chest of drawers (configs/objects/chest_of_drawers), the PR2
# standing in front of it. The carcass stands on the floor, fixed; a drawer slides while its
# pull is held (hold: child).
name: chest_of_drawers
object:
  urdf: configs/objects/chest_of_drawers/chest_of_drawers.urdf
  # A hand list: `grasps: auto` generates 30 candidates (18 on the drawers), and BFS over the
  # eight transitions this task needs does not finish within 60 s with them.
  grasps: configs/objects/chest_of_drawers/grasps.yaml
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
  time_limit: 60
