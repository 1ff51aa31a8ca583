# Grasp points of the default folding chair for a robot at its left (+y) side: the list in
# folding_chair.yaml mirrored across the chair's middle plane (y -> -y; each tool frame
# mirrored, which turns the fingers' closing axis over: a parallel gripper is symmetric).
# Conventions as in folding_chair.yaml.
object: folding_chair (robot on its left)
grasps:
  - {id: back_left_tube_55, link: back_frame, xyz: [-0.1463, 0.2075, 0.5500], rpy: [0.2600, 0.0000, -1.5708], note: "left tube at 0.55 m, from the robot's side"}
  - {id: back_left_tube_70, link: back_frame, xyz: [-0.1862, 0.2075, 0.7000], rpy: [0.2600, 0.0000, -1.5708], note: "left tube at 0.70 m, from the robot's side"}
  - {id: backrest_top_left, link: back_frame, xyz: [-0.2036, 0.1200, 0.7655], rpy: [1.5708, 1.3108, 0.0000], note: "backrest top edge, from above, 15 mm down over it (pads on the panel)"}
  - {id: backrest_top_center, link: back_frame, xyz: [-0.2036, -0.0000, 0.7655], rpy: [1.5708, 1.3108, 0.0000], note: "backrest top edge, from above, 15 mm down over it (pads on the panel)"}
  - {id: seat_left_edge_12, link: seat, xyz: [0.1300, 0.1900, -0.0150], rpy: [-1.5708, 0.0000, -1.5708], note: "seat's left edge near the hinge"}
  - {id: seat_left_edge_26, link: seat, xyz: [0.2700, 0.1900, -0.0150], rpy: [-1.5708, 0.0000, -1.5708], note: "seat's left edge, middle"}
  - {id: seat_left_edge_38, link: seat, xyz: [0.3900, 0.1900, -0.0150], rpy: [-1.5708, 0.0000, -1.5708], note: "seat's left edge near the front"}
  - {id: seat_front_left, link: seat, xyz: [0.4000, 0.1200, -0.0150], rpy: [-1.5708, -0.0000, 3.1416], note: "seat's front edge, left"}
  - {id: rear_left_leg_06, link: rear_legs, xyz: [0.0000, 0.2475, -0.0600], rpy: [3.1416, 0.0000, -1.5708], note: "left rear leg, 6 cm below the hinge"}
  - {id: rear_left_leg_16, link: rear_legs, xyz: [0.0000, 0.2475, -0.1600], rpy: [3.1416, 0.0000, -1.5708], note: "left rear leg, 16 cm below the hinge"}
  - {id: rear_leg_diag_06, link: rear_legs, xyz: [0.0000, 0.2475, -0.0600], rpy: [3.1416, 0.7854, -1.5708], note: "left rear leg from the robot's side, tilted 45 deg along the leg toward the foot (pads on its front and back faces), 6 cm below the hinge"}
  - {id: rear_leg_diag_16, link: rear_legs, xyz: [0.0000, 0.2475, -0.1600], rpy: [3.1416, 0.7854, -1.5708], note: "left rear leg from the robot's side, tilted 45 deg along the leg toward the foot (pads on its front and back faces), 16 cm below the hinge"}
  - {id: rear_leg_diag_26, link: rear_legs, xyz: [0.0000, 0.2475, -0.2600], rpy: [3.1416, 0.7854, -1.5708], note: "left rear leg from the robot's side, tilted 45 deg along the leg toward the foot (pads on its front and back faces), 26 cm below the hinge"}
  - {id: rear_left_leg_36, link: rear_legs, xyz: [0.0000, 0.2475, -0.3600], rpy: [3.1416, 0.0000, -1.5708], note: "left rear leg near the foot, from the robot's side: high once the legs swing up"}
  - {id: rear_leg_diag_36, link: rear_legs, xyz: [0.0000, 0.2475, -0.3600], rpy: [3.1416, 0.7854, -1.5708], note: "left rear leg near the foot, from behind and the robot's side"}
  - {id: back_left_tube_28_low, link: back_frame, xyz: [-0.0745, 0.2075, 0.2800], rpy: [0.3647, 0.7660, -1.3120], note: "left tube at 0.28 m, below the rear hinge, from the robot's side and above: free when the rear legs are folded"}
