"""The planner solves the default task; its plan passes validation; tampered plans fail;
`foldenv plan` validates what it writes and leaves no stale output."""

import copy
import json
from dataclasses import replace

import numpy as np
import pytest
import yaml

from foldenv.cli.main import main
from foldenv.core.assets import CONFIG_DIR
from foldenv.model.task import load_task, load_tasks
from foldenv.planning.plan_io import plan_document
from foldenv.planning.plan_task import plan_task
from foldenv.validate.replay import validate_plan
from planners.arm_motion import ArmMotionPlanner


@pytest.fixture(scope="module")
def solved(default_plan):
    return default_plan, plan_document(default_plan)


def _seat_task(tmp_path, seat: float = 1.0) -> str:
    """The default task with the seat's fold as its goal (a few seconds to plan)."""
    data = yaml.safe_load((CONFIG_DIR / "tasks" / "fold_chair.yaml").read_text())
    data["goal"] = {"seat_hinge": seat}
    data["object"]["grasps"] = str(CONFIG_DIR / "grasps" / "folding_chair.yaml")
    path = tmp_path / "seat.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


@pytest.mark.slow
def test_default_task_needs_a_regrasp_between_two_folds(solved):
    result, doc = solved
    kinds = [s["kind"] for s in doc["steps"]]
    assert set(kinds) <= {"grasp", "release", "move", "fold"}
    folds = [i for i, k in enumerate(kinds) if k == "fold"]
    assert len(folds) >= 2
    between = kinds[folds[0] + 1:folds[-1]]
    assert "release" in between and "grasp" in between
    assert np.allclose(doc["steps"][-1]["object_waypoints"][-1], load_task().goal, atol=1e-3)
    # No single stance folds the chair all the way: some joint is folded part way, the grippers
    # change their grasps, and a later fold of the same joint finishes it.
    joint_of = {i: s["label"].split()[1] for i, s in enumerate(doc["steps"]) if s["kind"] == "fold"}
    assert any(joint_of[a] == joint_of[b] and "grasp" in kinds[a + 1:b]
               for a in joint_of for b in joint_of if a < b), [s["label"] for s in doc["steps"]]
    assert doc["stats"]["reachability_checks"] > 0 and doc["stats"]["ik_solves"] > 0
    assert doc["stats"]["collision_checks"] > 0 and doc["stats"]["motion_plans"] > 0


# The validator now replays a release with the gripper open and no longer holding: the
# default plan's release after the full seat fold drives the open fingers into the back
# frame's tube (issue 9). Strict: once the planner's releases are fixed this passes, and the
# mark must go.
@pytest.mark.slow
def test_plan_passes_validation(solved):
    _, doc = solved
    assert validate_plan(json.loads(json.dumps(doc))) == []


@pytest.mark.slow
def test_grasp_moved_fails_validation(solved):
    _, doc = solved
    bad = copy.deepcopy(doc)
    fold = next(s for s in bad["steps"] if s["kind"] == "fold")
    mid = len(fold["robot_waypoints"]) // 2
    fold["robot_waypoints"][mid][3] += 0.3  # right elbow: the gripper leaves its grasp point
    v = validate_plan(bad)
    # Held at the part's real width, a pad pushes into the part before the gripper has slipped 5 mm.
    assert v and v[0].step == fold["index"] and ("slips off" in v[0].what or "finger_tip_link hits object" in v[0].what), v


@pytest.mark.slow
def test_step_edited_into_collision_fails_validation(solved):
    _, doc = solved
    bad = copy.deepcopy(doc)
    move = next(s for s in bad["steps"] if s["kind"] == "move")
    arm = move["arm"]
    k = len(move["robot_waypoints"]) // 2
    q = move["robot_waypoints"][k]
    # Fold the moving arm's upper arm into the robot's own body.
    base = 0 if arm == "right" else 7
    q[base:base + 7] = [0.0, 1.3963, 0.0, -2.3, 0.0, -2.0, 0.0]
    v = validate_plan(bad)
    assert v and "collision" in v[0].what, v


@pytest.mark.slow
def test_same_seed_same_plan(tmp_path):
    task = load_task(_seat_task(tmp_path))
    doc = plan_document(plan_task(task, time_limit=240))
    again = plan_document(plan_task(task, time_limit=240))
    assert [s["robot_waypoints"] for s in again["steps"]] == [s["robot_waypoints"] for s in doc["steps"]]
    assert again["stats"]["reachability_checks"] == doc["stats"]["reachability_checks"]
    # Every count too: arm queries end by work, so a failing one does not do more checks on a faster run.
    assert again["stats"]["work"] == doc["stats"]["work"]
    assert doc["stats"]["work"].get("motion_plan_time_stops", 0) == 0  # no query was decided by the clock


@pytest.mark.slow
def test_time_limit_bounds_the_whole_search():
    """60 s allowed per arm query: the default search once ran a full minute past a 5 s budget
    (a failing query in flight); the search's deadline now bounds every query too."""
    task = load_task()
    task = replace(task, budget=replace(task.budget, time_limit=2.0, arm_time_limit=60.0))
    result = plan_task(task)
    assert result.search.status == "budget"
    assert result.wall_s < 2.0 + 3.0  # world set-up, one check in flight


def test_an_arm_query_past_the_search_deadline_does_not_run(world):
    """The deadline reaches the free-arm planner that reachability checks use."""
    import time

    from foldenv.core.stance import Configuration, Stance, WorldState
    from foldenv.graph.reachability import Reachability, ReachSettings
    from planners.arm_motion import ArmMotionSettings

    task = load_task()
    late = ReachSettings(arm=ArmMotionSettings.for_time_limit(60.0, deadline=time.monotonic() - 1.0))
    reach = Reachability(world, seed=0, settings=late)
    start = WorldState(Configuration(Stance(), task.start), tuple(reach_home()))
    target = WorldState(Configuration(Stance(right="seat_right_edge_38"), task.start))
    out = reach.reachable(start, target)
    assert out.kind == "motion" and "time budget ran out" in out.reason, out
    assert world.work["motion_plan_time_stops"] >= 1


def reach_home():
    from foldenv.model.robots import load_robot

    return load_robot().home_q()


def test_bad_task_fails_before_search(tmp_path, capsys):
    bad = tmp_path / "task.yaml"
    bad.write_text("start: {no_such_joint: 0.1}\n")
    assert main(["plan", "--task", str(bad), "--no-render", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "no_such_joint" in err and "start" in err


def test_exhausted_budget_exits_2_with_stats_and_no_stale_plan(tmp_path, capsys):
    for name in ("plan.json", "plan.gif"):
        (tmp_path / name).write_text("from an older run")
    assert main(["plan", "--time-limit", "0.5", "--no-render", "--out", str(tmp_path)]) == 2
    out = capsys.readouterr().out
    assert "budget" in out and "reachability checks" in out
    assert not (tmp_path / "plan.json").exists() and not (tmp_path / "plan.gif").exists()


@pytest.mark.parametrize("where", ["under a file", "/proc/foldenv-plan"])
def test_unusable_out_fails_before_the_search(tmp_path, capsys, where):
    if where == "under a file":
        (tmp_path / "file").write_text("")
        where = str(tmp_path / "file" / "out")
        with pytest.raises(SystemExit) as info:  # refused by the flag's type, as the command line is parsed
            main(["plan", "--no-render", "--out", where])
        assert info.value.code == 2
        assert "is a file, not a folder" in capsys.readouterr().err.splitlines()[-1]
        return
    assert main(["plan", "--no-render", "--out", where]) == 2  # made and test-written before the search
    cap = capsys.readouterr()
    assert cap.err.count("\n") == 1 and f"--out {where}: not a writable folder" in cap.err
    assert "reachability checks" not in cap.out  # no search ran


# Plans that collided: "solved" with a free-arm shortcut that OMPL never checked ----------
@pytest.fixture(scope="module")
def heldout():
    return {t.name: t for t in load_tasks(CONFIG_DIR / "eval" / "heldout.yaml")}


def _task_file(tmp_path, task):
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(task.to_dict()))
    return str(path)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["heldout_1000_003", "heldout_1000_019"])
def test_heldout_plans_that_collided_validate(heldout, name):
    """The two fastest of the nine tasks whose plans went through the chair before the shortcut
    fix (003: a left fingertip through the back frame in step 2; 019: the right forearm, step 0)."""
    result = plan_task(heldout[name])
    assert result.solved, result.search.reason
    assert validate_plan(plan_document(result)) == []


@pytest.mark.slow
def test_plan_with_a_planner_bug_exits_2_and_keeps_the_invalid_plan(tmp_path, heldout, monkeypatch, capsys):
    """The original bug put back (every free-arm move shortcut to one unchecked straight line):
    `plan` must not report success, and keeps the plan under another name for debugging."""
    monkeypatch.setattr(ArmMotionPlanner, "shorten", lambda self, path, seed, rounds=None: [path[0], path[-1]])
    run = tmp_path / "run"  # a folder of foldenv's outputs only: a run may clear it
    run.mkdir()
    (run / "plan.json").write_text("from an older run")
    assert main(["plan", "--task", _task_file(tmp_path, heldout["heldout_1000_003"]), "--no-render",
                 "--out", str(run)]) == 2
    out = capsys.readouterr().out
    assert "INVALID plan" in out and "collision" in out
    assert not (run / "plan.json").exists()
    kept = json.loads((run / "plan.invalid.json").read_text())
    assert validate_plan(kept) and kept["stats"]["status"] == "solved"


@pytest.mark.slow
def test_plan_no_render_writes_a_valid_plan_and_removes_an_old_gif(tmp_path, heldout, capsys):
    run = tmp_path / "run"  # a folder of foldenv's outputs only: a run may clear it
    run.mkdir()
    for name in ("plan.gif", "plan.invalid.json"):
        (run / name).write_text("from an older run")
    assert main(["plan", "--task", _task_file(tmp_path, heldout["heldout_1000_003"]), "--no-render",
                 "--out", str(run)]) == 0
    assert "valid: replayed densely" in capsys.readouterr().out
    assert not (run / "plan.gif").exists() and not (run / "plan.invalid.json").exists()
    assert main(["validate", str(run / "plan.json")]) == 0


def test_chair_from_its_left_side(tmp_path, capsys):
    """The robot at the chair's left (the default placement mirrored) folds the seat with the
    left side's grasps, and the plan file validates (the seat's fold only, to keep it fast)."""
    task = yaml.safe_load((CONFIG_DIR / "tasks" / "fold_chair_left.yaml").read_text())
    assert task["robot"]["base"]["y"] > 0
    task["goal"] = {"seat_hinge": 1.0}
    task["object"]["grasps"] = str(CONFIG_DIR / "grasps" / "folding_chair_left.yaml")
    path = tmp_path / "left.yaml"
    path.write_text(yaml.safe_dump(task))
    assert main(["plan", "--task", str(path), "--no-render", "--out", str(tmp_path)]) == 0
    assert main(["validate", str(tmp_path / "plan.json")]) == 0
    doc = json.loads((tmp_path / "plan.json").read_text())
    grasped = [s["label"].split()[-1] for s in doc["steps"] if s["kind"] == "grasp"]
    assert len(grasped) == 2 and all("right" not in g for g in grasped), grasped
    seat = doc["object_joints"].index("seat_hinge")
    assert doc["steps"][-1]["object_waypoints"][-1][seat] == pytest.approx(1.0, abs=1e-3)


def test_validate_missing_file(capsys):
    assert main(["validate", "/nonexistent/plan.json"]) == 2
    assert "not found" in capsys.readouterr().err


@pytest.mark.slow
def test_plan_cli_writes_plan_and_gif(tmp_path):
    assert main(["plan", "--task", _seat_task(tmp_path), "--out", str(tmp_path)]) == 0
    assert (tmp_path / "plan.json").is_file() and (tmp_path / "plan.gif").stat().st_size > 10_000
    # The CLI gives the validator's verdict (see test_plan_passes_validation for the verdict itself).
    verdict = validate_plan(json.loads((tmp_path / "plan.json").read_text()))
    assert main(["validate", str(tmp_path / "plan.json")]) == (2 if verdict else 0)
