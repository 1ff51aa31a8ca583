"""Plan a task: build its stance graph, pick a frontier order, search, and write the plan.

foldenv.planning owns `plan_task` and `repair_plan` (plan_task) and the plan document the search
result becomes (plan_io). It is what the CLI, the executor and training call to plan.
"""

from foldenv.planning.plan_task import PLANNERS, PlanResult, make_frontier, plan_task, repair_plan  # noqa: F401
