"""The planner solves the default task; its plan passes validation; tampered plans fail."""

import copy
import json

import numpy as np
import pytest

from foldenv.cli import main
from foldenv.config import load_task
from foldenv.plan_io import plan_document
from foldenv.planning import plan_task
from foldenv.validate import validate_plan


@pytest.fixture(scope="module")
def solved():
    result = plan_task(load_task(), time_limit=240)
    assert result.solved, result.search.reason
    return result, plan_document(result)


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
    assert doc["stats"]["reachability_checks"] > 0 and doc["stats"]["ik_solves"] > 0
    assert doc["stats"]["collision_checks"] > 0 and doc["stats"]["motion_plans"] > 0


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
    assert v and v[0].step == fold["index"] and ("slips off" in v[0].what or "finger_tip_link hits chair" in v[0].what), v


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
def test_same_seed_same_plan(solved):
    result, doc = solved
    again = plan_document(plan_task(load_task(), time_limit=240))
    assert [s["robot_waypoints"] for s in again["steps"]] == [s["robot_waypoints"] for s in doc["steps"]]
    assert again["stats"]["reachability_checks"] == doc["stats"]["reachability_checks"]


def test_bad_task_fails_before_search(tmp_path, capsys):
    bad = tmp_path / "task.yaml"
    bad.write_text("start: {no_such_joint: 0.1}\n")
    assert main(["plan", "--task", str(bad), "--no-render", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "no_such_joint" in err and "start" in err


def test_exhausted_budget_exits_2_with_stats(tmp_path, capsys):
    assert main(["plan", "--time-limit", "0.5", "--no-render", "--out", str(tmp_path)]) == 2
    out = capsys.readouterr().out
    assert "budget" in out and "reachability checks" in out


def test_validate_missing_file(capsys):
    assert main(["validate", "/nonexistent/plan.json"]) == 2
    assert "not found" in capsys.readouterr().err


@pytest.mark.slow
def test_plan_cli_writes_plan_and_gif(tmp_path):
    assert main(["plan", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "plan.json").is_file() and (tmp_path / "plan.gif").stat().st_size > 10_000
    assert main(["validate", str(tmp_path / "plan.json")]) == 0
