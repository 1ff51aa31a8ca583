"""Old import path of plan.json reading and writing, now `foldenv.planning.plan_io`."""

from foldenv.planning.plan_io import *  # noqa: F401,F403
from foldenv.planning.plan_io import read_plan  # noqa: F401
