"""Old import path: task files now load from `foldenv.model.task` (kept for `from foldenv.config import load_task`)."""

from foldenv.model.task import *  # noqa: F401,F403
from foldenv.model.task import DEFAULT_TASK, Task, load_task, load_tasks, task_from_dict  # noqa: F401
