"""plan.json on disk: its shape (types, sizes, finite numbers) and reading it back.

The file holds the task, the grasp list it was planned with, the search stats and the steps,
each with every robot waypoint. Building the document from a search result is
foldenv.planning.plan_io's job; checking the plan against physics is foldenv.validate's.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

STEP_KINDS = ("grasp", "release", "move", "fold")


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
