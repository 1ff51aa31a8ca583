"""Where Baxter can fold a chair: its shoulder height and reach, its grippers' pad gaps, and
which of a chair's grasp points IK reaches from a row of base placements.

For each placement (the base on the chair's right, facing it) and each chair task given, the
count of grasp points that each arm reaches by IK (pinocchio, the project's solver; no
collision checks), with the chair unfolded (start) and folded (goal). A grasp point that no
arm reaches in the start cannot be held when the fold begins.

Last line: one JSON object {shoulder_height_m, shoulder_pitch_height_m, reach_m, gap_mm: {arm: [closed, open]},
reachable: {task: {placement: {start, goal}}}}.
Run: python benchmarks/baxter_reach.py [--tasks T1.yaml,T2.yaml]   (about 20 s)
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace

import numpy as np

from foldenv.model.gripper import calibration_of
from foldenv.model.kinematics import arm_kinematics
from foldenv.model.robots import load_robot
from foldenv.model.task import load_task
from planners.ik import IKSettings, solve_ik

ROBOT = "configs/robots/baxter.yaml"
TASKS = "configs/tasks/fold_chair.yaml,configs/tasks/baxter_bar_chair.yaml"
PLACEMENTS = [(x, y) for y in (-0.7, -0.8, -0.9) for x in (-0.35, -0.2, -0.05, 0.1, 0.25)]


def reachable_counts(task, pose, rng) -> dict[str, int]:
    """Grasp points that some arm reaches by IK, in the start and in the goal configuration."""
    model = load_robot(ROBOT)
    arms = [arm_kinematics(model, a, pose) for a in model.arm_names]
    obj = task.scene.articulated
    out = {}
    for name, q in (("start", task.start), ("goal", task.goal)):
        n = 0
        for g in task.scene.grasps.values():
            T = obj.link_pose(q, g.link) @ g.pose()
            n += any(solve_ik(k, T, None, rng, IKSettings(restarts=6)) is not None for k in arms)
        out[name] = n
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", default=TASKS)
    args = ap.parse_args()
    model = load_robot(ROBOT)
    base = load_task(args.tasks.split(",")[-1]).scene.robot
    k = arm_kinematics(model, model.arm_names[0], base)
    shoulder = float(k.shoulder[2])
    # The second joint (the shoulder's pitch) is where the arm's height is decided.
    pitch = model.urdf_joints[model.arm(model.arm_names[0]).joints[1]].child
    k.fk(np.zeros(k.dof))
    pitch_z = float((k.base @ k.data.oMf[k.model.getFrameId(pitch)].homogeneous)[2, 3])
    print(f"{model.name}: first arm joint's link {shoulder:.3f} m above the floor, second's {pitch_z:.3f} m; "
          f"reach {k.reach:.3f} m from the first to the tool frame")
    gaps = {}
    for arm in model.arm_names:
        c = calibration_of(model.arm(arm).gripper)
        gaps[arm] = [round(c.gap(float(c.theta[0])) * 1000, 1), round(c.gap(c.open) * 1000, 1)]
        (x0, x1), (z0, z1) = c.pad(c.open)
        print(f"{arm} gripper: pads {gaps[arm][0]:.1f} mm apart at {c.theta[0]:.4f}, {gaps[arm][1]:.1f} mm at "
              f"{c.open:.4f} (open); pad {(x1 - x0) * 1000:.0f} x {(z1 - z0) * 1000:.0f} mm")
    reach: dict = {}
    for path in args.tasks.split(","):
        task = load_task(path)
        rng = np.random.default_rng(0)
        reach[task.name] = {}
        print(f"{task.name}: {len(task.scene.grasps)} grasp points; reached by some arm (start / goal):")
        for x, y in PLACEMENTS:
            pose = replace(base, x=x, y=y)
            counts = reachable_counts(task, pose, rng)
            reach[task.name][f"{x:+.2f},{y:+.2f}"] = counts
            print(f"  base at x={x:+.2f} y={y:+.2f}: {counts['start']:2d} / {counts['goal']:2d}")
    print(json.dumps({"shoulder_height_m": round(shoulder, 3), "shoulder_pitch_height_m": round(pitch_z, 3),
                      "reach_m": round(float(k.reach), 3),
                      "gap_mm": gaps, "reachable": reach}))


if __name__ == "__main__":
    main()
