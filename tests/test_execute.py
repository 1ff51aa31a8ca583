"""foldenv.execution: a plan run in pybullet dynamics, the chair watched through markers, replans."""

import math

import numpy as np
import pytest

from foldenv.execution import (
    ExecSettings,
    Observation,
    Perturbation,
    estimated_task,
    plan_actions,
    plan_grasp_seeds,
    run_trial,
)
from foldenv.graph.stance_graph import Action, StanceGraph
from foldenv.model.robot import base_transform
from foldenv.model.task import task_from_dict
from foldenv.planning.plan_io import plan_document
from foldenv.planning.plan_task import plan_task, repair_plan


@pytest.fixture(scope="module")
def short():
    """Fold the seat part way: a grasp on each side and one fold, the PR2 at the chair's right."""
    task = task_from_dict({"name": "seat_part_way", "goal": {"seat_hinge": 0.5, "rear_leg_hinge": 0.0},
                           "robot": {"base": {"x": -0.1, "y": -0.72, "yaw": 1.5708}}, "planner": {"time_limit": 60}})
    result = plan_task(task)
    assert result.solved, result.search.reason
    return task, plan_document(result), result


@pytest.mark.slow
def test_unperturbed_execution_tracks_the_plan(short):
    task, doc, _ = short
    r = run_trial(task, doc, Perturbation(), seed=0)
    assert r.success, r.reason
    assert r.replans == 0
    assert r.track_error_deg < 1.0  # the chair follows the plan's object waypoints in physics
    assert r.final_error_deg < 1.0
    assert r.sim_s >= r.plan_s  # every step ran to its end


@pytest.mark.slow
def test_joint_offset_beyond_tolerance_replans_and_succeeds(short):
    task, doc, _ = short
    r = run_trial(task, doc, Perturbation(joint_offset=6.0, noise_deg=1.0), seed=3)
    assert r.replans >= 1
    assert "deg off the plan" in r.replan_log[0] and "after step 0" in r.replan_log[0]  # seen at the start
    assert r.success, r.reason
    # Blind, the same offset leaves the seat grasp 4 cm off its edge: the grasp cannot close.
    blind = run_trial(task, doc, Perturbation(joint_offset=6.0, noise_deg=1.0), seed=3,
                      settings=ExecSettings(replan=False))
    assert not blind.success and blind.replans == 0


@pytest.mark.slow
def test_chair_base_off_drives_the_base_and_the_chair_tracks_the_plan(short):
    task, doc, _ = short
    r = run_trial(task, doc, Perturbation(base_offset=0.02, base_yaw=3.0, noise_deg=2.0), seed=0)
    assert r.success, r.reason
    assert r.replans == 1 and "object base 20 mm" in r.replan_log[0] and "the base drives" in r.replan_log[0]
    assert r.track_error_deg < 1.0  # from 300 frames the base is seen to about 0.1 deg of yaw


@pytest.mark.parametrize("argv, flag, what", [
    (["--push", "-1"], "--push", "must be a finite number >= 0, got '-1'"),
    (["--base-offset", "nan"], "--base-offset", "must be a finite number >= 0, got 'nan'"),
    (["--noise-deg", "two"], "--noise-deg", "must be a number of degrees, got 'two'"),
    (["--trials", "0"], "--trials", "must be an integer > 0, got '0'"),
    (["--record", "{file}/run.gif"], "--record", "is a file, not a folder"),
])
def test_bad_execute_flags_are_usage_errors(tmp_path, capsys, argv, flag, what):
    from foldenv.cli.main import main

    file = tmp_path / "a_file"
    file.write_text("x")
    with pytest.raises(SystemExit) as info:
        main(["execute", *[a.format(file=file) for a in argv]])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert f"argument {flag}: " in err and what in err, err


def test_missing_plan_file_is_one_line(tmp_path, capsys):
    from foldenv.cli.main import main

    assert main(["execute", "--plan", str(tmp_path / "nope.json"), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"foldenv execute: error: plan file not found: {tmp_path / 'nope.json'}", err


def test_replanning_from_a_held_stance_releases_nothing(short):
    """The executor's replan starts where the robot is: both grippers holding, mid-task."""
    task, _, result = short
    assert [s.action.kind for s in result.plan] == ["grasp", "grasp", "fold"]
    held = result.plan[1].state_after
    searched = plan_task(task, start=held, max_checks=300)
    assert searched.solved, searched.search.reason
    assert [s.action.kind for s in searched.plan] == ["fold"]  # on from here: no release, no regrasp
    assert searched.plan[0].state_before.robot_q == held.robot_q
    # The plan's own remaining actions, checked again (plan repair): one check, the same fold.
    repaired = plan_task(task, start=held, actions=[result.plan[2].action], max_checks=10)
    assert repaired.solved and repaired.planner == "replay" and repaired.search.stats.reachability_checks == 1
    # An action that no longer gets there is said so, for a search to take over.
    released = plan_task(task, start=held, actions=[Action("release", "right")], max_checks=10)
    assert not released.solved and released.search.reason == "the replayed actions end short of the goal"


def _seen_off(task, seed: int, offset: float = 0.02, yaw_deg: float = 3.0):
    """The task as the executor estimates it with the chair base drawn off as trial `seed` draws it
    (the base seen where it really is), the robot's base where the task has it."""
    rng = np.random.default_rng(seed)
    d = Perturbation(offset, yaw_deg).draw(task, rng)
    x, y, _, yaw = task.scene.object.pose
    T = base_transform(x, y, yaw) @ base_transform(d.dx, d.dy, d.dyaw)
    seen = Observation(tuple(task.start), (T[0, 3], T[1, 3], math.atan2(T[1, 0], T[0, 0])))
    return estimated_task(task, seen, task.scene.robot.transform()).with_seed(int(rng.integers(0, 2**31 - 1)))


@pytest.mark.slow
def test_the_full_fold_plan_is_repaired_for_a_chair_2cm_3deg_off(task, default_plan):
    """Pure replanning (the base stays): the plan's own actions, checked again where the chair is."""
    doc = plan_document(default_plan)
    names = task.scene.articulated.joint_names
    actions = plan_actions(doc["steps"], names)
    # The plan's folds stop short at 1 rad (regrasps part way): replayed as folds to 1 rad, which no
    # fold candidate names; skipped, they left every later grasp tried on an unfolded chair.
    assert [a.target for a in actions if a.kind == "fold"][:2] == [1.0, 1.0]
    est = _seen_off(task, seed=3)
    r = repair_plan(est, actions, max_checks=50, grasp_seeds=plan_grasp_seeds(doc["steps"], task.scene.robot_model),
                    max_cap=4)
    assert r.solved and r.planner == "replay", r.search.reason
    # The same stances and chair configurations, the arms' paths and fold chains re-solved.
    assert [s.state_after.config.key() for s in r.plan] == [s.state_after.config.key() for s in default_plan.plan]
    assert r.search.stats.reachability_checks <= len(actions) + 3
    # Each grasp's IK seeded from where the arm is instead: the left gripper takes rear_leg_diag_26 on
    # another arm solution and the last fold cannot follow it.
    unseeded = plan_task(est, actions=actions, max_checks=50, max_cap=4)
    assert not unseeded.solved and "fold rear_leg_hinge" in unseeded.search.reason, unseeded.search.reason


def test_a_failed_replay_is_repaired_by_a_search_from_the_last_state_it_reached(short):
    from foldenv.validate.replay import validate_plan

    task, _, result = short
    grasps = result.plan[:2]
    # The right gripper lets go before the fold: the fold is illegal then, and the hand planner
    # goes on from the state after the release rather than from the start.
    actions = [s.action for s in grasps] + [Action("release", "right"), result.plan[2].action]
    r = repair_plan(task, actions, max_checks=60)
    assert r.solved and r.planner == "repair", r.search.reason
    assert r.search.reason.startswith("3 steps replayed (replayed action fold seat_hinge to 0.500 fails: illegal")
    assert [s.action for s in r.plan[:3]] == actions[:3]
    assert [s.action.kind for s in r.plan[3:]] == ["grasp", "fold"]
    assert r.search.stats.reachability_checks <= 60
    assert validate_plan(plan_document(r), task=task) == []


def test_replans_bound_the_sampling_cap(task, shared_reach):
    graph = StanceGraph(task, shared_reach, max_cap=2)
    graph._capped = True  # a grasp was refused at its cap
    assert graph.relax() and graph.index.limit == 2
    graph._capped = True
    assert not graph.relax() and graph.index.limit == 2  # a search then says the caps cannot be raised


@pytest.mark.slow
def test_a_fixed_base_replans_for_where_the_robot_stands(short):
    task, doc, _ = short
    r = run_trial(task, doc, Perturbation(base_offset=0.02, base_yaw=3.0, noise_deg=2.0), seed=0,
                  settings=ExecSettings(move_base=False))
    assert r.success, r.reason
    assert r.replans == 1 and "object base 20 mm" in r.replan_log[0] and "the base drives" not in r.replan_log[0]
    assert "replay: goal reached in 3 replayed steps" in r.replan_log[0], r.replan_log[0]
    assert r.final_error_deg < 1.0


def test_a_drawer_is_judged_in_millimetres_and_a_hinge_in_degrees():
    from foldenv.execution import _deviation, on_plan
    from foldenv.model.task import load_task

    s, plan_T = ExecSettings(), np.eye(4)
    table = load_task("configs/tasks/drop_leaf_table.yaml").scene.articulated.joints  # a drawer and a leaf hinge
    names = [j.name for j in table]
    drawer, leaf = names.index("drawer_slide"), names.index("leaf_hinge")

    def seen(d_drawer, d_leaf):
        q = [0.0, 0.0]
        q[drawer], q[leaf] = 0.1 + d_drawer, 1.0 + d_leaf
        return Observation(tuple(q), (0.0, 0.0, 0.0))

    planned = [0.0, 0.0]
    planned[drawer], planned[leaf] = 0.1, 1.0
    assert _deviation(seen(0.006, math.radians(1.0)), planned, plan_T, s, table) is None
    assert _deviation(seen(0.010, 0.0), planned, plan_T, s, table) == "drawer_slide seen 10.0 mm off the plan"
    assert _deviation(seen(0.0, math.radians(2.0)), planned, plan_T, s, table) == "leaf_hinge seen 2.0 deg off the plan"
    # Within the tolerances a replan starts from the plan's values; beyond them, from what is seen.
    assert on_plan(seen(0.006, math.radians(1.0)), planned, s, table).joints == tuple(planned)
    assert on_plan(seen(0.010, 0.0), planned, s, table).joints[drawer] == pytest.approx(0.11)


def test_execute_reads_the_plans_embedded_grasps(short, tmp_path):
    """A plan carries the grasp list it was made with: execution runs against that list, not
    against whatever the task's grasp file says today (here: only the grasps the plan holds)."""
    import argparse
    import json

    from foldenv.cli.execute import _load

    _, doc, _ = short
    held = {g for s in doc["steps"] for g in s["stance_after"].values() if g}
    doc = {**doc, "grasps": [g for g in doc["grasps"] if g["id"] in held]}
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(doc))
    task, _ = _load(argparse.Namespace(plan=path, task=None))
    assert set(task.scene.grasps) == held and len(held) == 2
