"""Run a plan in pybullet dynamics, perceive the object, judge deviations and recover.

foldenv.execution owns the executor's jobs, one module each, and marker perception. It sits
above foldenv.planning (recovery replans).
"""
