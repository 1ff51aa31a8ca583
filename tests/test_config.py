"""Task files: the default task, and each kind of mistake failing with a ConfigError naming the field."""

from __future__ import annotations

import math
import textwrap

import pytest
import yaml

from foldenv.chair import REAR_LEG_JOINT, SEAT_JOINT, ChairDims, write_chair_urdf
from foldenv.config import DEFAULT_GRASPS, DEFAULT_TASK, ConfigError, load_task, load_tasks, task_from_dict


def test_default_task():
    task = load_task()
    assert task.name == "fold_chair"
    obj = task.scene.articulated
    assert task.start == obj.values("unfolded") == (0.0, 0.0)
    assert task.goal == obj.values("folded")
    assert task.scene.robot.torso == 0.15
    assert task.scene.robot.yaw == pytest.approx(math.pi / 2, abs=1e-4)
    assert task.scene.object.dims == ChairDims()
    assert task.budget.seed == 0 and task.budget.max_expansions == 5000
    assert len(task.scene.grasps) >= 12
    assert task.with_seed(3).budget.seed == 3 and task.budget.seed == 0
    again = task_from_dict(yaml.safe_load(DEFAULT_TASK.read_text()), str(DEFAULT_TASK), DEFAULT_TASK.parent)
    assert again.start == task.start and again.goal == task.goal and again.scene.robot == task.scene.robot


def test_to_dict_round_trips(tmp_path):
    task = load_task()
    path = tmp_path / "again.yaml"
    path.write_text(yaml.safe_dump(task.to_dict()))
    again = load_task(path)
    assert again.start == task.start and again.goal == task.goal
    assert again.scene.robot == task.scene.robot and again.budget == task.budget


def write(tmp_path, text: str, name: str = "task.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


BASE = """\
name: t
object:
  grasps: configs/grasps/folding_chair.yaml
robot:
  base: {x: -0.1, y: -0.72, yaw: 1.5708}
  torso: 0.15
"""


def test_small_task_file(tmp_path):
    task = load_task(write(tmp_path, BASE + "start: {seat_hinge: 0.5}\ngoal: folded\nplanner: {seed: 4, time_limit: 10}\n"))
    obj = task.scene.articulated
    assert obj.as_dict(task.start) == {REAR_LEG_JOINT: 0.0, SEAT_JOINT: 0.5}
    assert task.budget.seed == 4 and isinstance(task.budget.seed, int) and task.budget.time_limit == 10.0


@pytest.mark.parametrize("extra, field, match", [
    ("colour: red\n", "colour", r"unknown field\(s\) \['colour'\]"),
    ("planner: {seeds: 3}\n", "seeds", r"unknown field\(s\) \['seeds'\] in 'planner'"),
    ("planner: {seed: many}\n", "planner.seed", "must be a number, got 'many'"),
    ("start: {knee_hinge: 0.3}\n", "start", r"unknown joint\(s\) \['knee_hinge'\]"),
    ("start: {seat_hinge: 2.5}\n", "start", "seat_hinge=2.5000 is outside its limits"),
    ("goal: {rear_leg_hinge: -0.2}\n", "goal", "rear_leg_hinge=-0.2000 is outside its limits"),
    ("goal: {seat_hinge: wide}\n", "goal", "seat_hinge must be a number, got 'wide'"),
    ("start: sideways\n", "start", "unknown named configuration 'sideways'"),
    ("start: [0.1, 0.2]\n", "start", "expected a map of joint name to value"),
])
def test_bad_fields(tmp_path, extra, field, match):
    path = write(tmp_path, BASE + extra)
    with pytest.raises(ConfigError, match=match) as info:
        load_task(path)
    msg = str(info.value)
    assert str(path) in msg and field in msg, msg


@pytest.mark.parametrize("robot, field, match", [
    ("robot: {torso: 0.5}\n", "robot.torso", r"outside the PR2's torso range \[0, 0.31\]"),
    ("robot: {torso: -0.01}\n", "robot.torso", "outside the PR2's torso range"),
    ("robot: {torso: high}\n", "robot.torso", "must be a number, got 'high'"),
    ("robot: {torso: .nan}\n", "robot.torso", "must be finite"),
    ("robot: {base: {x: 0, z: 1}}\n", "robot.base", "must be a mapping with x, y, yaw"),
    ("robot: {base: {x: left}}\n", "robot.base.x", "must be a number"),
    ("robot: {arms: 2}\n", "robot", r"unknown field\(s\) \['arms'\] in 'robot'"),
])
def test_bad_robot(tmp_path, robot, field, match):
    path = write(tmp_path, "object: {grasps: configs/grasps/folding_chair.yaml}\n" + robot)
    with pytest.raises(ConfigError, match=match) as info:
        load_task(path)
    assert field in str(info.value) and str(path) in str(info.value)


def test_missing_files(tmp_path):
    path = write(tmp_path, "object: {urdf: chairs/nowhere.urdf}\n")
    with pytest.raises(ConfigError, match="object.urdf: file not found") as info:
        load_task(path)
    assert "nowhere.urdf" in str(info.value)
    path = write(tmp_path, "object: {grasps: nowhere.yaml}\n")
    with pytest.raises(ConfigError, match="object.grasps: file not found"):
        load_task(path)
    with pytest.raises(ConfigError, match="file not found"):
        load_task(tmp_path / "absent.yaml")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_task(write(tmp_path, "name: [\n", "broken.yaml"))
    with pytest.raises(ConfigError, match="a task must be a mapping"):
        load_task(write(tmp_path, "- 1\n- 2\n", "list.yaml"))


def test_urdf_file_and_named_configurations(tmp_path):
    urdf = write_chair_urdf(ChairDims(seat_height=0.47), tmp_path / "chairs")
    text = f"""\
    object:
      urdf: {urdf}
      grasps: {DEFAULT_GRASPS}
      named: {{half: {{seat_hinge: 0.8}}}}
    start: {{seat_hinge: 0.0}}
    goal: half
    """
    task = load_task(write(tmp_path, text))
    assert task.scene.articulated.as_dict(task.goal)[SEAT_JOINT] == pytest.approx(0.8)
    # A URDF file brings no named configurations of its own: "unfolded" must be defined.
    with pytest.raises(ConfigError, match="unknown named configuration 'unfolded'"):
        load_task(write(tmp_path, text.replace("    start: {seat_hinge: 0.0}\n", ""), "t2.yaml"))


def test_grasps_must_match_the_object_links(tmp_path):
    grasps = tmp_path / "g.yaml"
    grasps.write_text("grasps:\n  - {id: a, link: armrest, xyz: [0, 0, 0], rpy: [0, 0, 0]}\n")
    with pytest.raises(ConfigError, match="unknown link 'armrest'") as info:
        load_task(write(tmp_path, f"object: {{grasps: {grasps}}}\n"))
    assert str(grasps) in str(info.value)


def test_task_suites(tmp_path):
    path = write(tmp_path, "tasks:\n  - {name: a}\n  - {name: b, start: {seat_hinge: 0.3}}\n", "suite.yaml")
    tasks = load_tasks(path)
    assert [t.name for t in tasks] == ["a", "b"]
    bad = write(tmp_path, "- {name: a}\n- {name: b, torso: 1}\n", "bad.yaml")
    with pytest.raises(ConfigError, match=r"tasks\[1\]: unknown field\(s\) \['torso'\]"):
        load_tasks(bad)
    with pytest.raises(ConfigError, match="expected a non-empty list of tasks"):
        load_tasks(write(tmp_path, "tasks: []\n", "empty.yaml"))
