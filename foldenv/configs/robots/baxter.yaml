# Baxter (Rethink Robotics), as example-robot-data ships it, with its electric parallel
# grippers: two prismatic fingers each (the right hand has half-round tips, the left flat
# paddle tips, as in this URDF). Measured on the real model (pybullet, pinocchio):
# - the base link `base` is the torso's origin; the pedestal's underside lies 0.926 m below it,
#   so the shoulders (s1) stand 1.33 m above the floor and reach 1.11 m to the pads;
# - the URDF's `right_gripper`/`left_gripper` frames sit at the fingertips' ends with z the
#   approach axis; the pads' centre is 15 mm back along it, hence the tool offset below.
name: baxter
urdf: example-robot-data/robots/baxter_description/urdf/baxter.urdf
srdf: example-robot-data/robots/baxter_description/srdf/baxter_manipulation.srdf   # 398 disabled pairs
base_link: base
base_height: 0.926                 # the base link above the floor: the pedestal stands on it
placement: {x: -0.2, y: -0.95, yaw: 1.5708}
mobile_base: false                 # it stands on its pedestal: placed once, never driven
locked: {head_pan: 0.0}
arms:
  right:
    joints: [right_s0, right_s1, right_e0, right_e1, right_w0, right_w1, right_w2]
    # Between the pads: x out of the palm (the URDF frame's z), fingers close along y.
    tool_frame: right_gripper
    tool_offset: {xyz: [0.0, 0.0, -0.015], rpy: [0.0, -1.5708, 0.0]}
    tool_axes: {approach: x, closing: y}
    # Forearms raised and out to the sides, grippers at shoulder height beside the body.
    home: [-0.8, -1.2, 1.19, 2.2, -0.67, 1.03, 0.5]
    gripper:
      joint: r_gripper_l_finger_joint   # 0 shut, 0.0208 m open; its partner mirrors it (mimic -1)
      pad_links: [r_gripper_l_finger_tip, r_gripper_r_finger_tip]
      # The gripper's body and the wrist behind the fingers (its cylinder starts 89 mm behind the tool frame).
      hand: {lo: [-0.30, -0.06, -0.06], hi: [-0.085, 0.06, 0.06]}
  left:
    joints: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]
    tool_frame: left_gripper
    tool_offset: {xyz: [0.0, 0.0, -0.015], rpy: [0.0, -1.5708, 0.0]}
    tool_axes: {approach: x, closing: y}
    home: [0.8, -1.2, -1.19, 2.2, 0.67, 1.03, -0.5]
    gripper:
      joint: l_gripper_l_finger_joint
      pad_links: [l_gripper_l_finger_tip, l_gripper_r_finger_tip]
      hand: {lo: [-0.30, -0.06, -0.06], hi: [-0.085, 0.06, 0.06]}
