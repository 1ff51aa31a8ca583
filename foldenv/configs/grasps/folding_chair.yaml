# Grasp points of the default folding chair (foldenv.model.chair.ChairDims()).
# Each is a pose of the PR2's gripper tool frame in its link's frame:
# x is the approach direction (out of the palm), the fingers close along y, and the
# tube or edge held runs along z. Every grasp must fit the gripper (foldenv.model.gripper.grasp_problems):
# pads flat on a face, the part between them over at least half their area, centred. xyz in metres, rpy in radians (URDF convention).
# Link frames: back_frame = the chair frame (x forward, y to the chair's left, z up);
# seat = at the seat hinge, x toward the front edge; rear_legs = at the rear-leg hinge,
# the legs run along -z. The robot stands on the chair's right (-y) side.
object: folding_chair
grasps:
  # Back frame: the right tube (near the robot) and the backrest's top edge.
  - {id: back_right_tube_55, link: back_frame, xyz: [-0.1463, -0.2075, 0.5500], rpy: [-0.26, 0.0, 1.5708], note: "right tube at 0.55 m, from the robot's side"}
  - {id: back_right_tube_70, link: back_frame, xyz: [-0.1862, -0.2075, 0.7000], rpy: [-0.26, 0.0, 1.5708], note: "right tube at 0.70 m, from the robot's side"}
  - {id: backrest_top_right, link: back_frame, xyz: [-0.2036, -0.1200, 0.7655], rpy: [-1.5708, 1.3108, 0.0], note: "backrest top edge, from above, 15 mm down over it (pads on the panel)"}
  - {id: backrest_top_center, link: back_frame, xyz: [-0.2036, 0.0000, 0.7655], rpy: [-1.5708, 1.3108, 0.0], note: "backrest top edge, from above, 15 mm down over it (pads on the panel)"}
  # Seat: its right edge (fingers above and below the panel) and its front edge.
  - {id: seat_right_edge_12, link: seat, xyz: [0.1300, -0.1900, -0.0150], rpy: [1.5708, 0.0, 1.5708], note: "seat's right edge near the hinge"}
  - {id: seat_right_edge_26, link: seat, xyz: [0.2700, -0.1900, -0.0150], rpy: [1.5708, 0.0, 1.5708], note: "seat's right edge, middle"}
  - {id: seat_right_edge_38, link: seat, xyz: [0.3900, -0.1900, -0.0150], rpy: [1.5708, 0.0, 1.5708], note: "seat's right edge near the front"}
  - {id: seat_front_right, link: seat, xyz: [0.4000, -0.1200, -0.0150], rpy: [1.5708, 0.0, 3.1416], note: "seat's front edge, right"}
  # Rear legs (outside the back frame): the right leg from the robot's side, and from behind.
  - {id: rear_right_leg_06, link: rear_legs, xyz: [0.0, -0.2475, -0.06], rpy: [3.1416, 0.0, 1.5708], note: "right rear leg, 6 cm below the hinge"}
  - {id: rear_right_leg_16, link: rear_legs, xyz: [0.0, -0.2475, -0.16], rpy: [3.1416, 0.0, 1.5708], note: "right rear leg, 16 cm below the hinge"}
  - {id: rear_leg_diag_06, link: rear_legs, xyz: [0.0, -0.2475, -0.06], rpy: [3.1416, 0.7854, 1.5708], note: "right rear leg from the robot's side, tilted 45 deg along the leg toward the foot (pads on its front and back faces), 6 cm below the hinge"}
  - {id: rear_leg_diag_16, link: rear_legs, xyz: [0.0, -0.2475, -0.16], rpy: [3.1416, 0.7854, 1.5708], note: "right rear leg from the robot's side, tilted 45 deg along the leg toward the foot (pads on its front and back faces), 16 cm below the hinge"}
  - {id: rear_leg_diag_26, link: rear_legs, xyz: [0.0, -0.2475, -0.26], rpy: [3.1416, 0.7854, 1.5708], note: "right rear leg from the robot's side, tilted 45 deg along the leg toward the foot (pads on its front and back faces), 26 cm below the hinge"}
  - {id: rear_right_leg_36, link: rear_legs, xyz: [0.0, -0.2475, -0.36], rpy: [3.1416, 0.0, 1.5708], note: "right rear leg near the foot, from the robot's side: high once the legs swing up"}
  - {id: rear_leg_diag_36, link: rear_legs, xyz: [0.0, -0.2475, -0.36], rpy: [3.1416, 0.7854, 1.5708], note: "right rear leg near the foot, from behind and the robot's side"}
  # Appended for the full fold (never reorder: the shipped policy's actions index this list).
  # The folded rear legs lie beside the back frame from the rear hinge (0.42 m) up and their
  # foot bar over the backrest's top: the grasps above leave no room for the fingers then.
  # Below the hinge the tube is free, and from the side and above (44 deg) the forearm clears the base.
  - {id: back_right_tube_28_low, link: back_frame, xyz: [-0.0745, -0.2075, 0.2800], rpy: [-0.3647, 0.7660, 1.3120], note: "right tube at 0.28 m, below the rear hinge, from the robot's side and above: free when the rear legs are folded"}
