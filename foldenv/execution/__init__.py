"""Execute a plan in pybullet dynamics, watch the object through its markers, replan when it differs.

The executor owns its own pybullet client with gravity on:

- the PR2 (fixed base) at the task's base pose, its arms and fingers under POSITION_CONTROL
  with the URDF's effort limits; the robot's own weight is cancelled each tick (+m g at every
  link's centre of mass), as the real PR2's spring counterbalance does (its arms need 36-42 Nm
  at the shoulder lift joints against a 30 Nm limit);
- the chair with its URDF masses and inertias (from its geometry), its base link fixed at its
  *real* pose (the perturbed one), hinge damping, and Coulomb friction as a velocity motor of
  small force (a real chair's hinges are stiff enough that a part left half-folded stays);
- grasps as fixed constraints, created when the fingers close and removed when they open.
  A friction grasp would need pad contact forces tuned against pybullet's soft contacts and
  would slip at rest; a constraint holds exactly, and its maxForce bounds what it carries, so an
  overloaded grasp slips and a drop is detected (the held link drifts from the gripper).

Each step's waypoints are time-parameterised within the arm joints' URDF velocity limits and an
acceleration limit (toppra) and tracked at 240 Hz. Before the first step and after each step the
chair's base pose and joints are estimated from simulated noisy markers (foldenv.execution.perception's
marker model, on the links' true poses in this simulation) and compared with the plan. Beyond a
tolerance, or when a step fails (a grasp that cannot close at its pose, an arm that cannot track),
the executor replans (`run_trial`): with nothing held, a chair base seen elsewhere is met by
driving the base to the plan's placement relative to it; otherwise `plan_from_here` plans from
the robot's current stance and joints in the estimated world (the plan repaired first: its
remaining actions re-solved with each grasp's IK seeded where the plan took it, a search on from
where that stops; then searches), releasing nothing unless that state is not a valid start there.
Prismatic joints (drawers) are perceived and judged in mm, revolute ones in degrees.

One module per job: settings (what a run is given and gives back), timing (time
parameterisation), physics (the executor's pybullet world and control), recovery (judging
deviations, the state the robot is in, plans from here) and trials (a run, step by step). The
package sits above foldenv.planning (recovery replans); perception lives beside it.
"""

from foldenv.execution.physics import PhysicsExecutor
from foldenv.execution.recovery import (
    _deviation,
    base_off,
    current_state,
    estimated_task,
    joint_errors,
    on_plan,
    plan_actions,
    plan_from_here,
    plan_grasp_seeds,
    recover,
    retreat_from_failed_grasp,
)
from foldenv.execution.settings import (
    GRAVITY,
    SIM_HZ,
    Drawn,
    ExecSettings,
    Observation,
    Perturbation,
    StepOutcome,
    TrialResult,
)
from foldenv.execution.timing import Phase, plan_duration, step_phases
from foldenv.execution.trials import run_step, run_trial

__all__ = ["GRAVITY", "SIM_HZ", "Drawn", "ExecSettings", "Observation", "Perturbation", "Phase", "PhysicsExecutor",
           "StepOutcome", "TrialResult", "_deviation", "base_off", "current_state", "estimated_task", "joint_errors",
           "on_plan", "plan_actions", "plan_duration", "plan_from_here", "plan_grasp_seeds", "recover",
           "retreat_from_failed_grasp", "run_step", "run_trial", "step_phases"]
