# Fiducial markers on the generated folding chair (foldenv.execution.perception reads the file named after
# the object URDF's robot name). Each: the marker's pose in its link's frame (xyz m, rpy rad),
# roughly on the part and turned to face the camera's side. Any placement works, since the
# estimate only needs it known; non-trivial rotations exercise that. A link not listed carries
# foldenv.execution.perception's generic marker.
back_frame: {xyz: [-0.21, 0.0, 0.62], rpy: [0.0, -1.8307963267948966, 0.0]}   # -pi/2 - 0.26
seat: {xyz: [0.21, 0.0, 0.0], rpy: [0.0, 0.0, 1.5707963267948966]}
rear_legs: {xyz: [0.0, 0.0, -0.15], rpy: [0.3, -1.5707963267948966, 0.0]}
