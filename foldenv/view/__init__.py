"""`foldenv view`: a plan, an execution's results or a task's grasps in 3-D, in the browser (viser).

The scene is the validator's: a `World` (foldenv.sim.world) of the plan's embedded task (the
plan's own grasp list, foldenv.model.embedded_task.task_of_plan) is put in each waypoint's state with
the calls the replay makes (`set_robot`, `set_object`, `set_fingers`), and every link is drawn
where pybullet puts it, with the meshes pybullet loaded (no second kinematics).

- `timeline`: a plan as one Frame per robot waypoint of every step (object, fingers, grasps
  held), and `foldenv execute`'s results (`Trace`) placed on it;
- `scene`: pybullet's bodies and the grasps drawn into a viser scene, the starting camera;
- `app`: the server, its GUI (timeline slider, play, step and stance text, the drawn robot
  joints) and `open_viewer`.

foldenv.view sits above foldenv.planning and below foldenv.execution and the CLI
(foldenv.cli.view is the subcommand). viser is imported only when a Viewer starts.
"""

from foldenv.view.app import DEFAULT_PORT, Viewer, grasp_validity, open_viewer  # noqa: F401
from foldenv.view.timeline import Frame, Trace, plan_frames, read_trace  # noqa: F401
