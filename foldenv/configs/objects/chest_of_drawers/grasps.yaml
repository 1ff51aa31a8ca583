# Grasp points of the chest of drawers (configs/objects/chest_of_drawers): each drawer's ledge pull,
# pinched from the front (approach along the drawer's -x, fingers closing vertically on the 15 mm
# pull, both finger orders), in the middle and 5 cm to either side. Tool frame as in every grasp
# file: x the approach, y the closing axis, z along the part; xyz in m, rpy in rad (URDF convention).
object: chest_of_drawers
grasps:
  - {id: top_drawer_pull_up, link: top_drawer, xyz: [0.026, 0.0, 0.074], rpy: [1.5708, 0.0, 3.1416]}
  - {id: top_drawer_pull_down, link: top_drawer, xyz: [0.026, 0.0, 0.074], rpy: [-1.5708, 0.0, 3.1416]}
  - {id: middle_drawer_pull_up, link: middle_drawer, xyz: [0.026, 0.0, 0.074], rpy: [1.5708, 0.0, 3.1416]}
  - {id: middle_drawer_pull_down, link: middle_drawer, xyz: [0.026, 0.0, 0.074], rpy: [-1.5708, 0.0, 3.1416]}
  - {id: bottom_drawer_pull_up, link: bottom_drawer, xyz: [0.026, 0.0, 0.074], rpy: [1.5708, 0.0, 3.1416]}
  - {id: bottom_drawer_pull_down, link: bottom_drawer, xyz: [0.026, 0.0, 0.074], rpy: [-1.5708, 0.0, 3.1416]}
