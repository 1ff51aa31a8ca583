# Grasp points of the bar-height folding chair (configs/tasks/baxter_bar_chair.yaml: seat at
# 0.76 m, back 1.10 m, rear-leg hinge at 0.72 m; other dimensions as foldenv.model.chair.ChairDims()).
# The same points as configs/grasps/folding_chair.yaml, the back frame's moved up with the
# taller frame: seat and rear-leg points are in their own link's frame, so they carry over.
# Each is a pose of the tool frame in its link's frame (x approach, fingers close along y, the
# part held runs along z; xyz in metres, rpy in radians, URDF convention). The robot stands on
# the chair's right (-y) side.
object: folding_chair (bar height, seat 0.76 m, back 1.10 m)
grasps:
  # Back frame: the right tube (x = -tan(back_tilt) * z: on the tube's axis) and the backrest's top edge.
  - {id: back_right_tube_86, link: back_frame, xyz: [-0.2288, -0.2075, 0.8600], rpy: [-0.26, 0.0, 1.5708], note: "right tube at 0.86 m, from the robot's side"}
  - {id: back_right_tube_101, link: back_frame, xyz: [-0.2687, -0.2075, 1.0100], rpy: [-0.26, 0.0, 1.5708], note: "right tube at 1.01 m, from the robot's side"}
  - {id: backrest_top_right, link: back_frame, xyz: [-0.2832, -0.1200, 1.0655], rpy: [-1.5708, 1.3108, 0.0], note: "backrest top edge, from above, 15 mm down over it (pads on the panel)"}
  - {id: backrest_top_center, link: back_frame, xyz: [-0.2832, 0.0000, 1.0655], rpy: [-1.5708, 1.3108, 0.0], note: "backrest top edge, from above, 15 mm down over it (pads on the panel)"}
  # Seat: its right edge (fingers above and below the panel) and its front edge.
  - {id: seat_right_edge_12, link: seat, xyz: [0.1300, -0.1900, -0.0150], rpy: [1.5708, 0.0, 1.5708], note: "seat's right edge near the hinge"}
  - {id: seat_right_edge_26, link: seat, xyz: [0.2700, -0.1900, -0.0150], rpy: [1.5708, 0.0, 1.5708], note: "seat's right edge, middle"}
  - {id: seat_right_edge_38, link: seat, xyz: [0.3900, -0.1900, -0.0150], rpy: [1.5708, 0.0, 1.5708], note: "seat's right edge near the front"}
  - {id: seat_front_right, link: seat, xyz: [0.4000, -0.1200, -0.0150], rpy: [1.5708, 0.0, 3.1416], note: "seat's front edge, right"}
  # Rear legs (outside the back frame): the right leg from the robot's side, and tilted toward the foot.
  - {id: rear_right_leg_06, link: rear_legs, xyz: [0.0, -0.2475, -0.06], rpy: [3.1416, 0.0, 1.5708], note: "right rear leg, 6 cm below the hinge"}
  - {id: rear_right_leg_16, link: rear_legs, xyz: [0.0, -0.2475, -0.16], rpy: [3.1416, 0.0, 1.5708], note: "right rear leg, 16 cm below the hinge"}
  - {id: rear_leg_diag_06, link: rear_legs, xyz: [0.0, -0.2475, -0.06], rpy: [3.1416, 0.7854, 1.5708], note: "right rear leg, tilted 45 deg along the leg toward the foot, 6 cm below the hinge"}
  - {id: rear_leg_diag_16, link: rear_legs, xyz: [0.0, -0.2475, -0.16], rpy: [3.1416, 0.7854, 1.5708], note: "right rear leg, tilted 45 deg along the leg toward the foot, 16 cm below the hinge"}
  - {id: rear_leg_diag_26, link: rear_legs, xyz: [0.0, -0.2475, -0.26], rpy: [3.1416, 0.7854, 1.5708], note: "right rear leg, tilted 45 deg along the leg toward the foot, 26 cm below the hinge"}
  - {id: rear_right_leg_36, link: rear_legs, xyz: [0.0, -0.2475, -0.36], rpy: [3.1416, 0.0, 1.5708], note: "right rear leg, 36 cm below the hinge"}
  - {id: rear_leg_diag_36, link: rear_legs, xyz: [0.0, -0.2475, -0.36], rpy: [3.1416, 0.7854, 1.5708], note: "right rear leg, tilted 45 deg along the leg toward the foot, 36 cm below the hinge"}
