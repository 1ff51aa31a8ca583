"""The validator: a real plan passes; each tampered copy fails with the rule it breaks.

The plan is of the default chair and placement with the seat folded to 1.0 rad and the rear
legs to 2.0 (seat, back, fold, release, regrasp the legs, fold: every kind of step). Its
grasps and release are clear of the chair with the grippers open; the default task's full
seat fold is not yet (its release drives the open fingers into the back frame's tube).
Malformed files go through `foldenv validate` and must give exit 2 with one line naming the
file and the field.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from foldenv.cli.main import main
from foldenv.model.grasps import grasp_entries
from foldenv.model.robots import load_robot
from foldenv.model.task import DEFAULT_TASK, load_task
from foldenv.planning.plan_io import plan_document
from foldenv.planning.plan_task import plan_task

PR2 = load_robot()
HOME = {arm: PR2.arm(arm).home for arm in PR2.arm_names}
from foldenv.validate.replay import validate_plan

RIGHT, LEFT = slice(0, 7), slice(7, 14)


@pytest.fixture(scope="module")
def task_file(tmp_path_factory):
    data = yaml.safe_load(DEFAULT_TASK.read_text())
    data["goal"] = {"seat_hinge": 1.0, "rear_leg_hinge": 2.0}
    data["object"]["dims"] = {"rear_fold": 2.0}  # a stop at 2.0: the rear legs' upper limit
    data["name"] = "fold_seat_halfway"
    path = tmp_path_factory.mktemp("task") / "task.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="module")
def plan(task_file):
    result = plan_task(load_task(task_file), time_limit=120)
    assert result.solved, result.search.reason
    doc = json.loads(json.dumps(plan_document(result)))  # as read back from plan.json
    kinds = [s["kind"] for s in doc["steps"]]
    # MALFORMED below edits steps by index: 0 a move, 1 the right arm's grasp, 4 a fold.
    assert kinds[:5] == ["move", "grasp", "move", "grasp", "fold"] and "release" in kinds, kinds
    assert doc["steps"][1]["arm"] == "right"
    return doc


@pytest.fixture
def doc(plan):
    return copy.deepcopy(plan)


def first(doc, kind, arm=None, after=0):
    return next(i for i, s in enumerate(doc["steps"])
                if s["kind"] == kind and (arm is None or s["arm"] == arm) and i >= after)


def insert_waypoint(step, k, q):
    """A robot waypoint inserted at k, the fingers held as they were at k (they move with the robot)."""
    step["robot_waypoints"].insert(k, q)
    step["finger_waypoints"].insert(k, list(step["finger_waypoints"][min(k, len(step["finger_waypoints"]) - 1)]))


def broken(doc, world, **kw):
    v = validate_plan(doc, world=world, **kw)
    assert v, "the tampered plan passed"
    return v[0]


def test_the_plan_is_valid(plan, world):
    assert validate_plan(copy.deepcopy(plan), world=world) == []


def test_a_plan_written_before_robot_files_still_validates(doc, world):
    """Plans written before robots were files name no robot file: their task's robot is the PR2,
    `torso` its torso joint."""
    assert doc["task"]["robot"]["file"].endswith("configs/robots/pr2.yaml")
    doc["task"]["robot"] = {"base": doc["task"]["robot"]["base"], "torso": 0.15}
    assert validate_plan(doc, world=world) == []


def test_a_plan_for_another_robot_is_refused(doc, world):
    other = copy.deepcopy(doc)
    other["robot_joints"] = [f"arm_{k}" for k in range(14)]
    assert "are not pr2's arm joints" in broken(other, world).what
    rename = {"right": "port", "left": "starboard"}
    for s in doc["steps"]:
        for key in ("stance_before", "stance_after", "gripper_before", "gripper_after"):
            s[key] = {rename[a]: v for a, v in s[key].items()}
        s["arm"] = rename.get(s["arm"])
    v = broken(doc, world)
    assert v.step == 0 and "stance_before names arms ['port', 'starboard'], pr2's are ['right', 'left']" in v.what


# Numbers and shape -----------------------------------------------------------------
def test_nan_in_object_waypoints(doc, world):
    i = first(doc, "fold")
    doc["steps"][i]["object_waypoints"][5][1] = float("nan")
    v = broken(doc, world)
    assert v.step == i and f"steps[{i}].object_waypoints[5][1] is nan" in v.what and "finite" in v.what


def test_inf_anywhere_even_in_stats(doc, world):
    doc["stats"]["wall_s"] = float("inf")
    assert "stats.wall_s is inf" in broken(doc, world).what


def test_grasp_step_without_arm(doc, world):
    i = first(doc, "grasp")
    doc["steps"][i]["arm"] = None
    v = broken(doc, world)
    assert v.step == i and f"steps[{i}].arm must be one of" in v.what


# Start and continuity --------------------------------------------------------------
def test_first_steps_deleted_starts_holding(doc, world):
    i = first(doc, "grasp")
    doc["steps"] = doc["steps"][i + 1:]
    v = broken(doc, world)
    assert v.step == 0 and "is not right:free left:free, the task's start" in v.what


def test_first_move_deleted_robot_not_home(doc, world):
    doc["steps"] = doc["steps"][1:]
    v = broken(doc, world)
    assert v.step == 0 and "the robot does not start at the robot's home pose" in v.what


def test_object_not_at_the_tasks_start(doc, world, task_file):
    moved = yaml.safe_load(task_file.read_text())
    moved["start"] = {"seat_hinge": 0.2, "rear_leg_hinge": 0.0}
    task_file.with_name("start.yaml").write_text(yaml.safe_dump(moved))
    v = broken(doc, world, task=load_task(task_file.with_name("start.yaml")))
    assert v.step == 0 and "the object does not start at the task's start: seat_hinge" in v.what


def test_robot_discontinuity(doc, world):
    i = first(doc, "grasp", after=2)
    doc["steps"][i]["robot_waypoints"][0][9] += 0.01
    v = broken(doc, world)
    assert v.step == i and "the robot does not start where the previous step ended: l_upper_arm_roll_joint" in v.what


def test_object_discontinuity(doc, world):
    i = first(doc, "release")
    for q in doc["steps"][i]["object_waypoints"]:
        q[1] += 0.01
    v = broken(doc, world)
    assert v.step == i and "the object does not start where the previous step ended: seat_hinge" in v.what


# Stances -----------------------------------------------------------------------------
def test_stance_relabelled_free_hides_a_slip(doc, world):
    """The right gripper, holding the seat, moves 3 cm while its stance is relabelled free."""
    i = first(doc, "move", "left")
    assert doc["steps"][i]["stance_before"]["right"] is not None
    s = doc["steps"][i]
    s["stance_before"]["right"] = s["stance_after"]["right"] = None
    insert_waypoint(s, 1, list(s["robot_waypoints"][0]))
    s["robot_waypoints"][1][1] += 0.05  # right shoulder lift: the gripper leaves the seat
    v = broken(doc, world)
    assert v.step == i and "is not right:seat_right_edge_12 left:free, where the previous step ended" in v.what


def test_release_relabelled_as_a_move(doc, world):
    i = first(doc, "release")
    doc["steps"][i]["kind"] = "move"
    v = broken(doc, world)
    assert v.step == i and "the stance changes in a move step" in v.what


def test_grasp_step_with_the_wrong_arm(doc, world):
    i = first(doc, "grasp", "right")
    doc["steps"][i]["arm"] = "left"
    v = broken(doc, world)
    assert v.step == i and "a grasp step of the left gripper must change that gripper's grasp only" in v.what


def test_grasp_that_does_not_close_the_gripper(doc, world):
    i = first(doc, "grasp", "right")
    doc["steps"][i]["gripper_after"]["right"] = "open"
    v = broken(doc, world)
    assert v.step == i and "gripper_after: the right gripper is open while it holds" in v.what


def test_finger_angles_are_replayed_and_checked(doc, world):
    i = first(doc, "grasp", "right")
    fingers = doc["steps"][i]["finger_waypoints"]
    closed = fingers[-1][0]
    assert fingers[0][0] > closed  # the plan closes the right gripper in its grasp step
    fingers[-1][0] = fingers[0][0]
    v = broken(copy.deepcopy(doc), world)
    assert v.step == i and "the right gripper does not close in its grasp step" in v.what
    fingers[-1][0] = closed + 0.05  # closes, but not onto the part: the gripper would not hold it
    v = broken(doc, world)
    assert v.step == i and f"the right gripper holds {doc['steps'][i]['stance_after']['right']} with its " \
                           "fingers at" in v.what and "not closed on the part" in v.what


def test_fingers_closed_past_the_part_collide(doc, world):
    i = first(doc, "fold")
    for f in doc["steps"][i]["finger_waypoints"]:
        f[0] -= 0.004  # within the holding tolerance, but the pads are then ~1 mm inside the part
    for s in doc["steps"][i + 1:]:
        if "finger_waypoints" in s and s["stance_before"]["right"]:
            break
    v = broken(doc, world)
    assert v.step == i and ("collision" in v.what or "do not start where" in v.what), v


def test_fingers_jump_between_steps(doc, world):
    i = first(doc, "fold")
    for f in doc["steps"][i]["finger_waypoints"]:
        f[1] -= 0.002
    v = broken(doc, world)
    assert v.step in (i, i + 1), v


def test_a_plan_without_finger_angles_replays_closed_on_each_part(doc, world):
    for s in doc["steps"]:
        del s["finger_waypoints"]
    assert validate_plan(doc, world=world) == []


def test_all_stances_free(doc, world):
    for s in doc["steps"]:
        s["stance_before"] = s["stance_after"] = {"right": None, "left": None}
    v = broken(doc, world)
    assert v.step == first(doc, "grasp") and "must change that gripper's grasp only" in v.what


def test_move_of_a_holding_arm(doc, world):
    i = first(doc, "move", "left")
    doc["steps"][i]["arm"] = "right"
    v = broken(doc, world)
    assert v.step == i and "a move step moves the right arm while it holds seat_right_edge_12" in v.what


def test_other_arm_moves_during_a_grasp(doc, world):
    i = first(doc, "grasp", "left")
    doc["steps"][i]["robot_waypoints"][-1][3] += 0.01  # right elbow
    v = broken(doc, world)
    assert v.step == i and "the right arm moves during the left gripper's grasp step" in v.what


# Grasp approach and release retreat --------------------------------------------------
def _pushed(reach, doc, i, depth):
    """The step's gripper at its grasp point pushed `depth` m on along its approach axis."""
    s = doc["steps"][i]
    arm = s["arm"]
    g = s["stance_after"][arm] or s["stance_before"][arm]
    push = np.eye(4)
    push[0, 3] = depth
    at_grasp = s["robot_waypoints"][-1 if s["kind"] == "grasp" else 0]
    slot = RIGHT if arm == "right" else LEFT
    q = reach.ik(arm, reach.grasp_target(g, s["object_waypoints"][0]) @ push, np.array(at_grasp[slot]),
                 np.random.default_rng(0))
    assert q is not None
    pushed = list(at_grasp)
    pushed[slot] = q.tolist()
    return pushed


@pytest.mark.parametrize("depth", [0.06, 0.10])
def test_gripper_pushed_through_the_seat_while_approaching(doc, world, reach, depth):
    i = first(doc, "grasp", "right")
    insert_waypoint(doc["steps"][i], 1, _pushed(reach, doc, i, depth))
    v = broken(doc, world)
    assert v.step == i and v.what.startswith("collision: robot r_gripper") and "hits object seat" in v.what


def test_gripper_pushed_through_the_seat_while_retreating(doc, world, reach):
    i = first(doc, "release", "right")
    insert_waypoint(doc["steps"][i], 1, _pushed(reach, doc, i, 0.06))
    v = broken(doc, world)
    assert v.step == i and v.what.startswith("collision: robot r_gripper") and "hits object seat" in v.what


def test_grasp_closing_away_from_its_grasp_point(doc, world):
    i = first(doc, "grasp", "right")
    # The pre-grasp pose is 8 cm short of the grasp point: stop there and close.
    s = doc["steps"][i]
    s["robot_waypoints"] = s["robot_waypoints"][:1] * 2
    s["finger_waypoints"] = [s["finger_waypoints"][0], s["finger_waypoints"][-1]]
    v = broken(doc, world)
    assert v.step == i and "right gripper closes away from seat_right_edge_12: 80." in v.what


# The object ----------------------------------------------------------------------------
def test_fold_with_one_link_not_held(doc, world):
    """The left arm's grasp of the back deleted: the seat folds held by the right gripper only."""
    i = first(doc, "move", "left")
    j = first(doc, "fold")
    steps = doc["steps"]
    steps[i:j] = []  # the left arm's move and grasp
    fold = steps[i]
    fold["stance_before"]["left"] = fold["stance_after"]["left"] = None
    fold["gripper_before"]["left"] = fold["gripper_after"]["left"] = "open"
    for q in fold["robot_waypoints"]:
        q[LEFT] = HOME["left"]
    for f in fold["finger_waypoints"]:
        f[1] = world.holding_angle("left", None)  # the left gripper free and open
    v = broken(doc, world)
    assert v.step == i and "seat_hinge moves only while held on back_frame and seat; held: ['seat']" in v.what


def test_object_moves_in_a_move_step(doc, world):
    s = doc["steps"][0]
    n = len(s["robot_waypoints"])
    s["object_waypoints"] = [list(s["object_waypoints"][0])] * (n - 1) + [[0.0, 0.1]]
    v = broken(doc, world)
    assert v.step == 0 and "the object moves (seat_hinge) during a move step" in v.what


def test_object_beyond_its_joint_limit(doc, world):
    i = first(doc, "fold", after=first(doc, "release"))  # the rear legs' fold, to their upper limit 2.0
    doc["steps"][i]["object_waypoints"][-1][0] += 0.01
    v = broken(doc, world)
    assert v.step == i and "object outside its joint limits: rear_leg_hinge = 2.0" in v.what


def test_arm_beyond_its_joint_limit(doc, world):
    s = doc["steps"][0]
    q = list(s["robot_waypoints"][0])
    q[5] = 0.1  # right wrist flex, upper limit 0
    insert_waypoint(s, 1, q)
    v = broken(doc, world)
    assert v.step == 0 and "right arm outside its joint limits: r_wrist_flex_joint" in v.what


# The goal ------------------------------------------------------------------------------
def test_cut_short_with_its_embedded_goal_rewritten(doc, world, task_file):
    i = first(doc, "fold")
    doc["steps"] = doc["steps"][:i + 1]
    reached = doc["steps"][-1]["object_waypoints"][-1]
    doc["task"]["goal"] = dict(zip(doc["object_joints"], reached))
    assert validate_plan(copy.deepcopy(doc), world=world) == []  # self-consistent: the embedded goal
    v = broken(doc, world, task=load_task(task_file))
    assert v.step == i and "the plan ends at {'rear_leg_hinge': 0.0, 'seat_hinge': 1.0}, not the goal" in v.what


def _edited_grasp_file(doc, tmp_path, grasp: str, dx: float) -> Path:
    grasps = yaml.safe_load(Path(doc["task"]["object"]["grasps"]).read_text())
    entry = next(g for g in grasps["grasps"] if g["id"] == grasp)
    entry["xyz"][0] += dx  # along the seat's edge
    edited = tmp_path / "grasps.yaml"
    edited.write_text(yaml.safe_dump(grasps))
    return edited


def test_the_plan_is_pinned_to_its_embedded_grasps(doc, world, task_file, tmp_path):
    """A plan carries the grasp list it was planned with: a grasp file edited after planning
    changes nothing, and an edited embedded grasp is caught where the gripper closes."""
    assert doc["grasps"] == grasp_entries(load_task(task_file).scene.grasps)
    doc["task"]["object"]["grasps"] = str(_edited_grasp_file(doc, tmp_path, "seat_right_edge_12", 0.01))
    assert validate_plan(copy.deepcopy(doc), world=world) == []
    entry = next(g for g in doc["grasps"] if g["id"] == "seat_right_edge_12")
    entry["xyz"][0] += 0.01  # 1 cm along the seat's edge: it still fits, but the gripper is not there
    v = broken(doc, world)
    assert v.step == first(doc, "grasp") and "right gripper closes away from seat_right_edge_12: 10.0 mm" in v.what
    v = broken(doc, world, task=load_task(task_file))  # a given task does not unpin it
    assert "closes away from seat_right_edge_12" in v.what


def test_a_plan_without_embedded_grasps_uses_its_tasks_grasp_file(doc, world, task_file, tmp_path):
    """Plans written before plans carried their grasps: the grasps are the task's (an edited
    grasp file in the plan is caught; the given task's file replaces it)."""
    del doc["grasps"]
    doc["task"]["object"]["grasps"] = str(_edited_grasp_file(doc, tmp_path, "seat_right_edge_12", 0.01))
    v = broken(copy.deepcopy(doc), world)
    assert v.step == first(doc, "grasp") and "right gripper closes away from seat_right_edge_12: 10.0 mm" in v.what
    assert validate_plan(doc, world=world, task=load_task(task_file)) == []


def test_an_embedded_grasp_the_gripper_cannot_hold(doc, world):
    """Embedded grasps are checked like a grasp file's: one moved off its part is refused."""
    entry = next(g for g in doc["grasps"] if g["id"] == "seat_right_edge_12")
    entry["xyz"][1] -= 0.05  # 5 cm out past the seat's edge
    v = broken(doc, world)
    assert v.step == first(doc, "grasp") and "the right gripper cannot hold seat_right_edge_12: " in v.what, v


def test_cli_task_flag_catches_the_rewritten_goal(doc, task_file, tmp_path, capsys):
    i = first(doc, "fold")
    doc["steps"] = doc["steps"][:i + 1]
    doc["task"]["goal"] = dict(zip(doc["object_joints"], doc["steps"][-1]["object_waypoints"][-1]))
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(doc))
    # The embedded task differs from the task file the plan records: refused (issue 23), unless trusted.
    assert main(["validate", str(path)]) == 2
    assert "task.goal" in capsys.readouterr().err
    assert main(["validate", str(path), "--trust-plan"]) == 0
    capsys.readouterr()
    assert main(["validate", str(path), "--task", str(task_file)]) == 2
    out = capsys.readouterr().out.strip()
    assert out.startswith(f"INVALID: {path}: step {i}: the plan ends at") and "\n" not in out


# Malformed files through the CLI --------------------------------------------------------
def _edit(edit):
    def write(plan, path):
        doc = copy.deepcopy(plan)
        edit(doc)
        path.write_text(json.dumps(doc))
    return write


def _text(text):
    return lambda plan, path: path.write_text(text)


MALFORMED = {
    "json 5": (_text("5"), "a plan must be a JSON object, got int"),
    "truncated": (lambda plan, path: path.write_text(json.dumps(plan)[:5000]), "not valid JSON"),
    "binary": (lambda plan, path: path.write_bytes(bytes(range(256)) * 4), "not a text file"),
    "missing steps": (_edit(lambda d: d.pop("steps")), "missing 'steps'"),
    "steps 5": (_edit(lambda d: d.update(steps=5)), "steps must be a list of steps, got int"),
    "steps [1, 2]": (_edit(lambda d: d.update(steps=[1, 2])), "steps[0] must be a mapping, got int"),
    "stance as a list": (_edit(lambda d: d["steps"][1].update(stance_after=["seat_right_edge_12", None])),
                         "steps[1].stance_after must be a mapping with keys ['right', 'left']"),
    "waypoint an int": (_edit(lambda d: d["steps"][0]["robot_waypoints"].__setitem__(1, 5)),
                        "steps[0].robot_waypoints[1] must be a list of 14 numbers, got 5"),
    "waypoint short": (_edit(lambda d: d["steps"][0]["object_waypoints"].__setitem__(0, [0.0])),
                       "steps[0].object_waypoints[0] must be a list of 2 numbers, got 1 values"),
    "waypoint inf": (_edit(lambda d: d["steps"][0]["robot_waypoints"][1].__setitem__(0, float("inf"))),
                     "steps[0].robot_waypoints[1][0] is inf: numbers must be finite"),
    "waypoint nan": (_edit(lambda d: d["steps"][4]["robot_waypoints"][3].__setitem__(2, float("nan"))),
                     "steps[4].robot_waypoints[3][2] is nan: numbers must be finite"),
    "grasp without arm": (_edit(lambda d: d["steps"][1].pop("arm")),
                          "steps[1].arm must be one of ['right', 'left'] in a grasp step, got None"),
    "no kind": (_edit(lambda d: d["steps"][2].pop("kind")), "steps[2] has no 'kind'"),
    "embedded grasp's unknown link": (_edit(lambda d: d["grasps"][3].update(link="sofa")),
                                      "grasps[3] (id 'backrest_top_center'): link: unknown link 'sofa'"),
    "embedded grasp short": (_edit(lambda d: d["grasps"][0].update(xyz=[0.0, 0.1])),
                             "grasps[0].xyz: must have at least 3 item(s)"),
    "wrong arm": (_edit(lambda d: d["steps"][1].update(arm="left")),
                  "step 1: a grasp step of the left gripper must change that gripper's grasp only"),
    "all stances free": (_edit(lambda d: [s.update(stance_before={"right": None, "left": None},
                                                   stance_after={"right": None, "left": None}) for s in d["steps"]]),
                         "step 1: a grasp step of the right gripper must change that gripper's grasp only"),
}


@pytest.mark.parametrize("case", list(MALFORMED))
def test_malformed_plan_file(plan, tmp_path, capsys, case):
    write, message = MALFORMED[case]
    path = tmp_path / "plan.json"
    write(plan, path)
    assert main(["validate", str(path)]) == 2
    cap = capsys.readouterr()
    lines = (cap.out + cap.err).strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and message in lines[0], lines


def test_plan_file_is_a_directory(tmp_path, capsys):
    assert main(["validate", str(tmp_path)]) == 2
    assert f"plan file not found: {tmp_path} (a directory)" in capsys.readouterr().err
