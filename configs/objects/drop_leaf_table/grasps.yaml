# Grasp points of the drop-leaf table (configs/objects/drop_leaf_table): the leaf's front edge
# pinched across its 22 mm thickness (approach along -x, the hinge's axis, so the approach stays
# level as the leaf swings), and the drawer's ledge pull pinched from the front. Both finger orders.
# Tool frame: x the approach, y the closing axis, z along the part; xyz in m, rpy in rad.
object: drop_leaf_table
grasps:
  - {id: leaf_edge_16_a, link: leaf, xyz: [0.37, -0.16, 0.0], rpy: [1.5708, 0.0, 3.1416]}
  - {id: leaf_edge_16_b, link: leaf, xyz: [0.37, -0.16, 0.0], rpy: [-1.5708, 0.0, 3.1416]}
  - {id: drawer_pull_up, link: drawer, xyz: [0.026, 0.0, -0.01], rpy: [1.5708, 0.0, 3.1416]}
  - {id: drawer_pull_down, link: drawer, xyz: [0.026, 0.0, -0.01], rpy: [-1.5708, 0.0, 3.1416]}
