"""plan.json: the task, the search stats and the steps, with every robot waypoint."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

from foldenv.model.task import Task, task_from_dict
from foldenv.model.grasps import GraspPoint, grasp_entries, parse_grasps
from foldenv.planning.plan_task import PlanResult
from foldenv.core.stance import Stance

STEP_KINDS = ("grasp", "release", "move", "fold")


def plan_steps(result: PlanResult) -> list[dict]:
    """The plan's transitions cut into steps (move, grasp, release, fold), in order.

    Stances and grippers are mappings keyed by every arm of the robot (its file's names, in
    its order); robot waypoints are the arms' joints in that order, finger waypoints one value
    per arm."""
    arms = result.task.scene.robot_model.arm_names

    def _stance(held: dict[str, str]) -> dict:
        return Stance(held).to_dict(arms)

    def _gripper(held: dict[str, str]) -> dict:
        return {arm: "closed" if arm in held else "open" for arm in arms}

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
                # Each gripper's finger value (rad or m, arm order) at each robot waypoint: the
                # fingers move with the robot between waypoints, open to clear a part before an
                # approach or retreat and close on its surface.
                "finger_waypoints": [list(f) for f in seg.finger_waypoints()],
            })
    return steps


def plan_document(result: PlanResult) -> dict:
    """The plan as JSON-safe data. `grasps` pins the plan to the grasp list it was planned with
    (generated or hand-written): the validator replays against it, not a list regenerated or
    re-read from a file that may have changed since."""
    return {
        "task": result.task.to_dict(),
        "grasps": grasp_entries(result.task.scene.grasps),
        "object_joints": result.task.scene.articulated.joint_names,
        "robot_joints": result.task.scene.robot_model.joint_names,
        "stats": result.stats(),
        "steps": plan_steps(result),
    }


def task_of_plan(doc: dict, where: str = "plan", task: Task | None = None) -> Task:
    """The task a plan is checked against: its embedded task (or `task`), with the plan's
    embedded grasps when it has them (older plans have none: their task's own grasps).
    Raises ConfigError naming `where` and the field."""
    if "grasps" not in doc:
        return task or task_from_dict(doc["task"], f"{where}: task")

    def embedded(link_names) -> dict[str, GraspPoint]:
        return parse_grasps(doc["grasps"], link_names, where)

    if task is None:
        return task_from_dict(doc["task"], f"{where}: task", grasp_list=embedded)
    return replace(task, scene=task.scene.with_grasps(embedded(task.scene.articulated.link_names)))


def write_plan(result: PlanResult, path: Path) -> dict:
    doc = plan_document(result)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1))
    return doc


class PlanFileError(ValueError):
    """A plan file is malformed; the message names the file and the field.

    `step` is the index of the step at fault (None for the plan as a whole), so the
    validator can report a malformed step like any other violation.
    """

    def __init__(self, message: str, step: int | None = None):
        super().__init__(message)
        self.step = step


def _type(x) -> str:
    return "null" if x is None else type(x).__name__


def _nonfinite(x, where: str) -> str | None:
    """The first non-finite number inside x, by its place (NaN compares false with everything)."""
    if isinstance(x, float) and not math.isfinite(x):
        return f"{where} is {x}: numbers must be finite"
    if isinstance(x, int) and not isinstance(x, bool) and abs(x) > 1e300:
        return f"{where} is too large to be a number of a plan"
    if isinstance(x, dict):
        items = ((f"{where}.{k}", v) for k, v in x.items())
    elif isinstance(x, list):
        items = ((f"{where}[{i}]", v) for i, v in enumerate(x))
    else:
        return None
    for w, v in items:
        if (why := _nonfinite(v, w)) is not None:
            return why
    return None


def _vectors(value, where: str, size: int, step: int) -> None:
    if not isinstance(value, list) or not value:
        raise PlanFileError(f"{where} must be a non-empty list of waypoints, got {_type(value)}", step)
    for k, q in enumerate(value):
        if not isinstance(q, list) or len(q) != size:
            got = f"{len(q)} values" if isinstance(q, list) else repr(q)
            raise PlanFileError(f"{where}[{k}] must be a list of {size} numbers, got {got}", step)
        for j, v in enumerate(q):
            if not isinstance(v, (int, float)) or isinstance(v, bool):
                raise PlanFileError(f"{where}[{k}][{j}] must be a number, got {v!r}", step)


def _stance_field(value, where: str, step: int, arms: list[str]) -> None:
    if not isinstance(value, dict) or set(value) != set(arms):
        got = sorted(value) if isinstance(value, dict) else _type(value)
        raise PlanFileError(f"{where} must be a mapping with keys {arms} (a grasp id or null each), got {got}", step)
    for arm, g in value.items():
        if g is not None and (not isinstance(g, str) or not g):
            raise PlanFileError(f"{where}.{arm} must be a grasp id or null, got {g!r}", step)


def _per_arm(value, where: str, step: int, ok, expected: str, arms: list[str]) -> None:
    if not isinstance(value, dict) or set(value) != set(arms) or not all(ok(v) for v in value.values()):
        raise PlanFileError(f"{where} must map {arms} to {expected}, got {value!r}", step)


def check_plan(doc, where: str = "plan") -> None:
    """The plan's shape: types, sizes, finite numbers. Raises PlanFileError naming the field.

    Only structure is checked here; whether the plan obeys physics (and fits its robot) is
    foldenv.validate.replay's job. The arms are the keys of the first step's stance_before; every
    stance and gripper field must name the same arms. Finger fields (`gripper_*`,
    `finger_waypoints`) are optional; when present they are checked.
    """
    if not isinstance(doc, dict):
        raise PlanFileError(f"{where}: a plan must be a JSON object, got {_type(doc)}")
    for key in ("task", "object_joints", "robot_joints", "steps"):
        if key not in doc:
            raise PlanFileError(f"{where}: missing '{key}'")
    if not isinstance(doc["task"], dict):
        raise PlanFileError(f"{where}: task must be a mapping, got {_type(doc['task'])}")
    for key in ("object_joints", "robot_joints"):
        names = doc[key]
        if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
            raise PlanFileError(f"{where}: {key} must be a non-empty list of joint names")
    if not isinstance(doc["steps"], list):
        raise PlanFileError(f"{where}: steps must be a list of steps, got {_type(doc['steps'])}")
    n_obj, n_robot = len(doc["object_joints"]), len(doc["robot_joints"])
    arms: list[str] | None = None
    for i, s in enumerate(doc["steps"]):
        at = f"{where}: steps[{i}]"
        if not isinstance(s, dict):
            raise PlanFileError(f"{at} must be a mapping, got {_type(s)}", i)
        for k in ("kind", "robot_waypoints", "object_waypoints", "stance_before", "stance_after"):
            if k not in s:
                raise PlanFileError(f"{at} has no '{k}'", i)
        if s["kind"] not in STEP_KINDS:
            raise PlanFileError(f"{at}.kind is {s['kind']!r}, expected one of {STEP_KINDS}", i)
        if arms is None:
            first = s["stance_before"]
            if not isinstance(first, dict) or not first or not all(isinstance(a, str) for a in first):
                raise PlanFileError(f"{at}.stance_before must be a mapping of arm name to a grasp id or null, "
                                    f"got {first!r}", i)
            arms = list(first)
        arm = s.get("arm")
        if s["kind"] == "fold" and arm is not None:
            raise PlanFileError(f"{at}.arm must be null in a fold step (both arms take part), got {arm!r}", i)
        if s["kind"] != "fold" and arm not in arms:
            raise PlanFileError(f"{at}.arm must be one of {arms} in a {s['kind']} step, got {arm!r}", i)
        _vectors(s["robot_waypoints"], f"{at}.robot_waypoints", n_robot, i)
        _vectors(s["object_waypoints"], f"{at}.object_waypoints", n_obj, i)
        nr, no = len(s["robot_waypoints"]), len(s["object_waypoints"])
        if no not in (1, nr):
            raise PlanFileError(f"{at}: {no} object waypoints for {nr} robot waypoints (expected 1 or {nr})", i)
        _stance_field(s["stance_before"], f"{at}.stance_before", i, arms)
        _stance_field(s["stance_after"], f"{at}.stance_after", i, arms)
        for k in ("gripper_before", "gripper_after"):
            if k in s:
                _per_arm(s[k], f"{at}.{k}", i, lambda v: v in ("open", "closed"), "'open' or 'closed'", arms)
        if "finger_waypoints" in s:  # each gripper's finger value at each robot waypoint
            _vectors(s["finger_waypoints"], f"{at}.finger_waypoints", len(arms), i)
            if len(s["finger_waypoints"]) != nr:
                raise PlanFileError(f"{at}: {len(s['finger_waypoints'])} finger waypoints for {nr} robot waypoints", i)
        if (why := _nonfinite(s, at)) is not None:
            raise PlanFileError(why, i)
    rest = {k: v for k, v in doc.items() if k != "steps"}
    if (why := _nonfinite(rest, where)) is not None:
        raise PlanFileError(why)


def read_plan(path: str | Path) -> dict:
    """A plan file, parsed and shape-checked; any problem is a PlanFileError naming the file."""
    path = Path(path)
    if not path.is_file():
        raise PlanFileError(f"plan file not found: {path}" + (" (a directory)" if path.is_dir() else ""))
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise PlanFileError(f"{path}: cannot read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise PlanFileError(f"{path}: not a text file (not UTF-8): not a plan") from None
    if not text.strip():
        raise PlanFileError(f"{path}: empty file, not a plan")
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise PlanFileError(f"{path}: not valid JSON ({exc}){' - truncated?' if exc.pos >= len(text.rstrip()) else ''}") from None
    except RecursionError:
        raise PlanFileError(f"{path}: nested too deeply to be a plan") from None
    check_plan(doc, str(path))
    return doc
