"""plan.json: the task, the search stats and the steps, with every robot waypoint."""

from __future__ import annotations

import json
from pathlib import Path

from foldenv.planning import PlanResult
from foldenv.robot import ARMS, arm_joint_names
from foldenv.stance import Stance

STEP_KINDS = ("grasp", "release", "move", "fold")


def _stance(held: dict[str, str]) -> dict:
    return Stance(held.get("right"), held.get("left")).to_dict()


def _gripper(held: dict[str, str]) -> dict:
    return {arm: "closed" if arm in held else "open" for arm in ARMS}


def plan_steps(result: PlanResult) -> list[dict]:
    """The plan's transitions cut into steps (move, grasp, release, fold), in order."""
    steps = []
    for t, plan_step in enumerate(result.plan):
        transition = plan_step.path
        for seg in transition.segments:
            before, after = _stance(seg.grasped_before), _stance(seg.grasped_after)
            if seg.kind == "grasp":
                action = "close"
            elif seg.kind == "release":
                action = "open"
            else:
                action = None
            steps.append({
                "index": len(steps),
                "transition": t,
                "kind": seg.kind,
                "label": plan_step.action.label() if seg.kind != "move" else f"{seg.arm} gripper: move to pre-grasp",
                "arm": seg.arm,
                "stance_before": before,
                "stance_after": after,
                # The gripper opens before a release's retreat and closes at the end of a grasp's approach.
                "gripper_action": action,
                "gripper_before": _gripper(seg.grasped_before),
                "gripper_after": _gripper(seg.grasped_after),
                "object_waypoints": [list(q) for q in seg.object],
                "robot_waypoints": [list(q) for q in seg.robot],
                # Each gripper's finger angle (rad, [right, left]) at each robot waypoint: the
                # fingers move with the robot between waypoints, open to clear a part before an
                # approach or retreat and close on its surface.
                "finger_waypoints": [list(f) for f in seg.finger_waypoints()],
            })
    return steps


def plan_document(result: PlanResult) -> dict:
    return {
        "task": result.task.to_dict(),
        "object_joints": result.task.scene.articulated.joint_names,
        "robot_joints": arm_joint_names("right") + arm_joint_names("left"),
        "stats": result.stats(),
        "steps": plan_steps(result),
    }


def write_plan(result: PlanResult, path: Path) -> dict:
    doc = plan_document(result)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1))
    return doc


class PlanFileError(ValueError):
    pass


def read_plan(path: str | Path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise PlanFileError(f"plan file not found: {path}")
    try:
        doc = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise PlanFileError(f"{path}: not valid JSON ({exc})") from None
    for key in ("task", "steps", "object_joints", "robot_joints"):
        if key not in doc:
            raise PlanFileError(f"{path}: missing '{key}'")
    for i, s in enumerate(doc["steps"]):
        if s.get("kind") not in STEP_KINDS:
            raise PlanFileError(f"{path}: steps[{i}].kind is {s.get('kind')!r}, expected one of {STEP_KINDS}")
        for k in ("robot_waypoints", "object_waypoints", "stance_before", "stance_after"):
            if k not in s:
                raise PlanFileError(f"{path}: steps[{i}] has no '{k}'")
    return doc
