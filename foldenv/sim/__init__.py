"""pybullet scenes: the robot, the object and the floor in a client of their own.

foldenv.sim owns the scene builder (scene) that the collision-checking World, the validator and
the executor all use, the World itself (world), robot meshes fixed for the renderer (visuals)
and plan animations (animation). It imports foldenv.core, foldenv.model and nothing that plans.
"""
