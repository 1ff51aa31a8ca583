"""The shared vocabulary every layer speaks, with no simulator or planner inside.

foldenv.core owns where files live (assets), the one YAML loader and its ConfigError (loader),
the quiet pybullet import (bullet), the paper's frozen values (stance, configuration, world
state: stance), pose and quaternion math in one convention (transforms) and the typed plan
that the planner writes and the validator, the executor and the viewer read (plan). It imports
nothing else of foldenv.
"""
