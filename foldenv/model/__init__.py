"""Robots and articulated objects as data: read from files, no scene and no search.

foldenv.model owns the object's kinematic tree read from its URDF (articulated), the URDF
generators (urdf_boxes, the folding chair in chair), grasp points and link geometry (grasps,
geometry), the rules of the manipulation problem (rules), robots from their description files
and their pinocchio kinematics (robots, robot, kinematics), parallel grippers (gripper), grasp
generation from collision shapes (grasp_generation) and task files validated into typed
objects (task). It imports only foldenv.core.
"""
