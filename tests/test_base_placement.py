"""Where to stand: a task without `robot.base` (or with ranges) is placed by the planner
(foldenv.graph.base_placement, on the arms' reachability maps, foldenv.model.reach_map)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from foldenv.core.assets import CONFIG_DIR
from foldenv.core.loader import ConfigError
from foldenv.graph.base_placement import MAX_CANDIDATES, choose_base
from foldenv.model import reach_map as rm
from foldenv.model.embedded_task import plan_source
from foldenv.model.robot import ArmKinematics, BaseRegion, RobotPose
from foldenv.model.robots import load_robot
from foldenv.model.task import load_task, task_from_dict
from foldenv.planning.plan_io import plan_document
from foldenv.planning.plan_task import plan_task
from foldenv.validate.replay import validate_plan

HAND_CHECKS = 1465  # the default task's reachability checks from its hand placement


def _default(tmp_path, base=None, name="no_base.yaml"):
    """The default task's file with its robot.base left out (or replaced by `base`)."""
    data = yaml.safe_load((CONFIG_DIR / "tasks" / "fold_chair.yaml").read_text())
    data["object"]["grasps"] = str(CONFIG_DIR / "grasps" / "folding_chair.yaml")
    data["robot"].pop("base")
    if base is not None:
        data["robot"]["base"] = base
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_task_without_base_holds_a_region_and_round_trips(tmp_path):
    task = load_task(_default(tmp_path))
    assert task.base_region == BaseRegion()
    assert (task.scene.robot.x, task.scene.robot.y, task.scene.robot.yaw) == load_robot().placement  # until chosen
    assert "base" not in task.to_dict()["robot"]
    ranged = load_task(_default(tmp_path, {"x": [-0.3, 0.0], "yaw": 1.5708}, "ranged.yaml"))
    assert ranged.base_region == BaseRegion((-0.3, 0.0), None, (1.5708, 1.5708))
    again = task_from_dict(ranged.to_dict(), "again")
    assert again.base_region == ranged.base_region
    assert load_task(CONFIG_DIR / "tasks" / "fold_chair.yaml").base_region is None  # a pose: placed by hand
    # The robot files say whether the base drives; either way the planner places it once.
    assert load_robot().mobile_base and not load_robot(CONFIG_DIR / "robots" / "baxter.yaml").mobile_base


def test_the_reach_map_agrees_with_ik_and_is_cached_by_the_robot_file(tmp_path, monkeypatch):
    """Cells the map says are reached mostly are (IK), it is stored on disk under the robot
    file's hash and read back the same."""
    monkeypatch.setenv("FOLDENV_CACHE", str(tmp_path))
    robot = load_robot()
    rm._reach_map.cache_clear()
    m = rm.reach_map(robot, "right", (("torso_lift_joint", 0.15),))
    files = list((tmp_path / "reach_maps").glob("pr2-right-*.npz"))
    assert len(files) == 1 and rm.map_key(robot, "right", (("torso_lift_joint", 0.15),)) in files[0].name
    rm._reach_map.cache_clear()
    again = rm.reach_map(robot, "right", (("torso_lift_joint", 0.15),))
    assert np.array_equal(again.cells, m.cells) and np.array_equal(again.origin, m.origin)
    assert rm.map_key(robot, "right", (("torso_lift_joint", 0.10),)) != rm.map_key(robot, "right", (("torso_lift_joint", 0.15),))
    # Tool poses the arm does reach (forward kinematics of random joints) are in reached cells,
    # all but a few (the map's samples are sparse in 7 joints; one cell of slack fills most gaps).
    kin = ArmKinematics(robot, "right", RobotPose(0.0, 0.0, 0.0, (("torso_lift_joint", 0.15),)))
    rng = np.random.default_rng(7)
    poses = np.array([kin.fk_local(kin.sample(rng)).homogeneous for _ in range(400)])
    assert m.reached(poses).mean() > 0.9  # 0.96 measured
    far = np.eye(4)
    far[:3, 3] = (3.0, 0.0, 1.0)
    assert not m.reached(far)


@pytest.mark.slow  # two choices, the maps computed afresh for the second: 20-40 s
def test_placement_is_deterministic(tmp_path, monkeypatch):
    """The same task and seed choose the same base, the map computed afresh or read from disk."""
    task = load_task(_default(tmp_path))
    first, a = choose_base(task)
    monkeypatch.setenv("FOLDENV_CACHE", str(tmp_path / "fresh"))
    rm._reach_map.cache_clear()
    second, b = choose_base(task)
    assert (a.x, a.y, a.yaw, a.reached, a.candidates) == (b.x, b.y, b.yaw, b.reached, b.candidates)
    assert first.scene.robot == second.scene.robot and first.base_region is None
    assert a.candidates <= MAX_CANDIDATES and a.reached > a.needed / 2


def test_a_region_is_respected(tmp_path):
    region = {"x": [-0.3, 0.0], "y": [-0.8, -0.65], "yaw": 1.5708}
    task, choice = choose_base(load_task(_default(tmp_path, region)))
    r = task.scene.robot
    assert -0.3 <= r.x <= 0.0 and -0.8 <= r.y <= -0.65 and r.yaw == 1.5708
    assert (choice.x, choice.y, choice.yaw) == (r.x, r.y, r.yaw)


def test_a_base_inside_the_object_is_refused_in_one_line(tmp_path):
    path = _default(tmp_path, {"x": 0.0, "y": [0.0, 0.0], "yaw": 0.0})
    with pytest.raises(ConfigError) as e:
        choose_base(load_task(path))
    msg = str(e.value)
    assert msg.startswith(f"{path}: robot.base: no placement of the pr2 in the region") and "\n" not in msg
    assert "stands clear of the object" in msg


@pytest.mark.slow
def test_the_default_task_without_base_plans_and_validates(tmp_path):
    """The issue's measure: the planner's own placement, then BFS, within 2x the reachability
    checks of the hand placement; the plan embeds the chosen base and validates against it."""
    path = _default(tmp_path)
    result = plan_task(load_task(path), time_limit=240)
    assert result.solved, result.search.reason
    assert result.base is not None and result.task.base_region is None
    stats = result.stats()
    assert stats["reachability_checks"] <= 2 * HAND_CHECKS, stats["reachability_checks"]
    doc = plan_document(result)
    chosen = {"x": result.base.x, "y": result.base.y, "yaw": result.base.yaw}
    assert doc["task"]["robot"]["base"] == chosen and doc["stats"]["base_choice"]["x"] == result.base.x
    assert validate_plan(doc) == []
    assert plan_source(doc) == ""  # the file leaves the base out: any base the planner chose is its task
    moved = dict(doc, task=dict(doc["task"], robot=dict(doc["task"]["robot"], base=dict(chosen, x=chosen["x"] + 1))))
    ranged = _default(tmp_path, {"x": [chosen["x"] - 0.01, chosen["x"] + 0.01], "y": chosen["y"], "yaw": chosen["yaw"]})
    moved["source"] = dict(doc["source"], task_file=str(ranged))
    with pytest.raises(ConfigError, match=r"task\.robot\.base .* is not a pose within .*robot\.base"):
        plan_source(moved)
    assert math.isfinite(result.base.wall_s)
