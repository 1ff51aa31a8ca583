"""Objects from any URDF: the task's object section, joint types, self-collision, the floor,
the hold rules, and the shipped object families planned and validated."""

from __future__ import annotations

import copy
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from foldenv.core.assets import CONFIG_DIR, REPO_ROOT
from foldenv.core.bullet import pybullet as p
from foldenv.graph.stance_graph import StanceGraph
from foldenv.model.task import ConfigError, load_task, load_tasks
from foldenv.sim.world import World
from foldenv.validate.replay import validate_plan

TABLE = CONFIG_DIR / "tasks" / "drop_leaf_table.yaml"
CHEST = CONFIG_DIR / "tasks" / "chest_of_drawers.yaml"
OBJECT_TASKS = [CONFIG_DIR / "tasks" / "fold_chair.yaml", CHEST, TABLE]


def one_line_error(path) -> str:
    with pytest.raises(ConfigError) as info:
        load_task(path)
    msg = str(info.value)
    assert "\n" not in msg, msg
    return msg


def _link(name: str, size="0.1 0.1 0.1", xyz="0 0 0") -> str:
    geo = f'<origin xyz="{xyz}"/><geometry><box size="{size}"/></geometry>'
    return (f'<link name="{name}"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" '
            f'ixz="0" iyz="0"/></inertial><visual>{geo}</visual><collision>{geo}</collision></link>')


def _joint(name, kind, parent, child, xyz, axis, limit='<limit lower="0" upper="1" effort="1" velocity="1"/>'):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}"/><axis xyz="{axis}"/>{limit}</joint>')


# base on the floor; `arm` on a continuous joint about z; `slider` on a prismatic joint along x;
# `flap` on a revolute joint about -x above the slider: level at 0, hanging through the slider at 1.5.
TOY = ('<?xml version="1.0"?><robot name="toy">'
       + _link("base", "0.2 0.2 0.1", "0 0 0.05") + _link("arm", "0.3 0.04 0.04", "0.15 0 0")
       + _link("slider", "0.1 0.3 0.05") + _link("flap", "0.05 0.3 0.02", "0 0.15 0")
       + _joint("spin", "continuous", "base", "arm", "0 0 0.2", "0 0 1", "")
       + _joint("slide", "prismatic", "base", "slider", "0.5 0 0.3", "1 0 0",
                '<limit lower="0" upper="0.4" effort="1" velocity="1"/>')
       + _joint("flap_hinge", "revolute", "base", "flap", "0.5 0.1 0.45", "-1 0 0",
                '<limit lower="0" upper="1.5" effort="1" velocity="1"/>')
       + "</robot>")
TOY_GRASPS = "grasps:\n  - {id: arm_tip, link: arm, xyz: [0.28, 0, 0], rpy: [0, 0, 0]}\n"


def toy_task(tmp_path: Path, urdf: str = TOY, extra: str = "") -> Path:
    (tmp_path / "toy.urdf").write_text(urdf)
    (tmp_path / "grasps.yaml").write_text(TOY_GRASPS)
    path = tmp_path / "task.yaml"
    path.write_text("object:\n  urdf: toy.urdf\n  grasps: grasps.yaml\n" + extra
                    + "start: {spin: 0.0}\ngoal: {spin: 1.0}\n")
    return path


def steps(task) -> dict[str, float]:
    return dict(zip(task.scene.articulated.joint_names, task.fold_steps()))


def q(obj, **values) -> tuple[float, ...]:
    """Joint values in the object's joint order (others 0)."""
    return obj.values(values)


# The schema ---------------------------------------------------------------------------
def test_todays_task_files_and_suites_load_unchanged():
    task = load_task()
    assert task.scene.object.urdf_file is None and task.scene.object.pose == (0.0, 0.0, 0.0, 0.0)
    obj = task.scene.articulated
    # The chair generator's facts: both links held to fold, seat and legs on the floor, every pair checked.
    assert {j.hold for j in obj.joints} == {"both_links"}
    assert obj.on_floor == obj.link_names - {obj.base_link} and obj.may_touch == frozenset()
    assert task.fold_steps() == (1.0, 1.0)  # the default task's planner.fold_step (the full fold's regrasps)
    for suite in ("smoke", "heldout"):
        assert load_tasks(CONFIG_DIR / "eval" / f"{suite}.yaml")


@pytest.mark.parametrize("path", OBJECT_TASKS, ids=lambda p: p.stem)
def test_shipped_tasks_load_and_their_documents_round_trip(path):
    from foldenv.model.task import task_from_dict

    task = load_task(path)
    again = task_from_dict(task.to_dict(), "round trip")
    assert again.scene.object == task.scene.object and again.start == task.start and again.goal == task.goal
    assert again.scene.articulated.may_touch == task.scene.articulated.may_touch


def test_new_object_section_defaults_and_facts(tmp_path):
    task = load_task(toy_task(tmp_path))
    obj = task.scene.articulated
    kinds = {j.name: j.type for j in obj.joints}
    assert kinds == {"spin": "continuous", "slide": "prismatic", "flap_hinge": "revolute"}
    assert obj.on_floor == {"arm", "slider", "flap"}  # every link but the root
    assert obj.may_touch == {frozenset(("base", n)) for n in ("arm", "slider", "flap")}  # joined by a joint
    assert steps(task) == {"spin": 0.5, "slide": 0.1, "flap_hinge": 0.5}  # rad, m, rad
    task = load_task(toy_task(tmp_path, extra=(
        "  pose: {x: 1.0, y: -2.0, z: 0.5, yaw: 1.5708}\n  on_floor: [flap]\n  hold: {slide: child}\n"
        "  may_touch: [[arm, flap]]\n  fold_step: {slide: 0.05, spin: 0.25}\n")))
    obj = task.scene.articulated
    assert obj.on_floor == {"flap"} and obj.may_touch == {frozenset(("arm", "flap"))}
    assert {j.name: j.hold for j in obj.joints} == {"spin": "both_links", "slide": "child", "flap_hinge": "both_links"}
    assert steps(task) == {"spin": 0.25, "slide": 0.05, "flap_hinge": 0.5}
    # The root stands at the pose: its frame turned a quarter turn, at (1, -2, 0.5).
    T = obj.link_pose(task.start, "base")
    assert np.allclose(T[:3, 3], [1.0, -2.0, 0.5]) and np.allclose(T[:3, 0], [0, 1, 0], atol=1e-4)


@pytest.mark.parametrize("extra, field, what", [
    ("  on_floor: [seat]\n", "object.on_floor[0]", "unknown link 'seat'; the object's links are ['arm', 'base'"),
    ("  hold: {hinge: child}\n", "object.hold.hinge", "unknown joint; the object's joints are ['flap_hinge', 'slide', 'spin']"),
    ("  hold: {slide: parent}\n", "object.hold.slide", "must be one of 'both_links' or 'child'"),
    ("  may_touch: [[arm, lid]]\n", "object.may_touch[0]", "unknown link 'lid'"),
    ("  may_touch: [[arm]]\n", "object.may_touch[0][1]", "required"),
    ("  fold_step: {slide: 0}\n", "object.fold_step.slide", "must be > 0, got 0"),
    ("  fold_step: {door: 0.1}\n", "object.fold_step.door", "unknown joint"),
    ("  pose: {x: 1.0, yaw: 9.0}\n", "object.pose.yaw", "must be <= 6.28319, got 9.0"),
    ("  pose: {x: near}\n", "object.pose.x", "must be a number, got 'near'"),
    ("  pose: {x: 0, pitch: 1}\n", "object.pose.pitch", "unknown field; known: x, y, yaw, z"),
    ("  pose: [0, 0]\n", "object.pose", "must be a mapping"),
    ("  named: {open: {slide: 0.9}}\n", "object.named.open", "slide=0.9000 is outside its limits [0.0000, 0.4000]"),
    ("  dims: {seat_height: 0.4}\n", "object.dims", "only for the generated chair"),
])
def test_bad_object_facts_are_one_line_errors_naming_file_and_field(tmp_path, extra, field, what):
    path = toy_task(tmp_path, extra=extra)
    msg = one_line_error(path)
    assert msg.startswith(f"{path}: {field}"), msg
    assert what in msg, msg


@pytest.mark.parametrize("urdf_change, what", [
    (lambda u: u.replace('<limit lower="0" upper="1.5" effort="1" velocity="1"/>', ""),
     "joint 'flap_hinge' (revolute) has no limits"),
    (lambda u: u.replace('<limit lower="0" upper="0.4" effort="1" velocity="1"/>', '<limit effort="1" velocity="1"/>'),
     "joint 'slide' (prismatic) has no limits"),
    (lambda u: u.replace('type="revolute"', 'type="floating"'), "joint 'flap_hinge': type 'floating' is not supported"),
    (lambda u: u.replace("</robot>", ""), "not valid URDF XML"),
])
def test_bad_urdf_joints_name_the_file_and_the_joint(tmp_path, urdf_change, what):
    path = toy_task(tmp_path, urdf=urdf_change(TOY))
    msg = one_line_error(path)
    assert msg.startswith(f"{path}: object.urdf ({tmp_path / 'toy.urdf'}): "), msg
    assert what in msg, msg


def test_the_cli_reports_a_bad_object_in_one_line_with_exit_code_2(tmp_path, capsys):
    from foldenv.cli.main import main

    path = toy_task(tmp_path, extra="  on_floor: [wheel]\n")
    assert main(["plan", "--task", str(path), "--no-render", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "object.on_floor[0]: unknown link 'wheel'" in err, err


# Joint types ---------------------------------------------------------------------------
def test_continuous_and_prismatic_joints_forward_kinematics(tmp_path):
    task = load_task(toy_task(tmp_path, extra="  pose: {x: 0.3, yaw: 0.5}\n"))
    obj = task.scene.articulated
    arm0 = obj.link_pose(q(obj), "arm")
    for angle in (0.7, -2.5, math.pi):  # a continuous joint turns the arm about z by its angle
        arm = obj.link_pose(q(obj, spin=angle), "arm")
        rel = np.linalg.inv(arm0) @ arm
        assert np.allclose(rel[:3, 3], 0, atol=1e-12)
        assert math.atan2(rel[1, 0], rel[0, 0]) == pytest.approx(math.remainder(angle, 2 * math.pi), abs=1e-9)
    s0 = obj.link_pose(q(obj), "slider")
    s1 = obj.link_pose(q(obj, slide=0.25), "slider")  # a prismatic joint slides 0.25 m along its axis (x, turned by yaw)
    assert np.allclose(s1[:3, 3] - s0[:3, 3], [0.25 * math.cos(0.5), 0.25 * math.sin(0.5), 0.0])
    spin = obj.joint_names.index("spin")
    assert (obj.lower[spin], obj.upper[spin]) == (-math.pi, math.pi)  # a continuous joint's range: one turn
    with World(task.scene) as world:  # pybullet agrees, the object at its pose
        for x in (q(obj, spin=0.7, slide=0.25, flap_hinge=1.0), q(obj, spin=-2.5, slide=0.4, flap_hinge=0.3)):
            world.set_object(x)
            for link in obj.link_names:
                assert np.allclose(world.object_link_pose(link), obj.link_pose(x, link), atol=1e-6), (link, x)


def test_the_fold_lattice_steps_by_joint_type_and_per_joint(tmp_path, shared_reach):
    task = load_task(toy_task(tmp_path, extra="  fold_step: {flap_hinge: 0.4}\n"))
    graph = StanceGraph(task, shared_reach)  # the lattice needs only the task's object
    obj = graph.obj = task.scene.articulated
    lattice = {name: graph._lattice(j) for j, name in enumerate(obj.joint_names)}
    assert np.allclose(lattice["slide"], [0.0, 0.1, 0.2, 0.3, 0.4])  # metres
    assert np.allclose(lattice["flap_hinge"], [0.0, 0.4, 0.8, 1.2, 1.5])  # its own step, then the limit
    assert np.allclose(lattice["spin"], [-math.pi, *np.arange(-3.0, 3.01, 0.5), math.pi])  # one turn, rad


# Collisions: the object against itself and the floor -----------------------------------
def test_object_self_collision_between_links_not_joined_is_a_collision(tmp_path):
    task = load_task(toy_task(tmp_path))
    with World(task.scene) as world:
        obj = task.scene.articulated
        world.set_object(q(obj))
        assert world.collision() is None
        # The flap swings down onto the slider: two links not joined by a joint.
        world.set_object(q(obj, flap_hinge=1.5))
        assert world.collision() == "object self-collision flap / slider"


def test_links_joined_by_a_joint_may_touch_unless_the_task_lists_the_pairs(tmp_path):
    # The arm turned into the base's box: the two are joined by `spin`, so they may touch by default.
    urdf = TOY.replace(_link("arm", "0.3 0.04 0.04", "0.15 0 0"), _link("arm", "0.3 0.04 0.04", "0.15 0 -0.1"))
    task = load_task(toy_task(tmp_path, urdf=urdf))
    with World(task.scene) as world:
        world.set_object(task.start)
        assert world.collision() is None
    task = load_task(toy_task(tmp_path, urdf=urdf, extra="  may_touch: []\n"))
    with World(task.scene) as world:
        world.set_object(task.start)
        assert world.collision() == "object self-collision arm / base"


def test_on_floor_links_must_stay_above_the_floor(tmp_path):
    # The object stood 0.35 m lower: the arm (on_floor by default) goes through the floor.
    task = load_task(toy_task(tmp_path, extra="  pose: {z: -0.35}\n"))
    with World(task.scene) as world:
        world.set_object(task.start)
        r = world.collision()
        assert r is not None and r.startswith("object arm below the floor (") and r.endswith("mm)"), r
    task = load_task(toy_task(tmp_path, extra="  pose: {z: -0.35}\n  on_floor: [flap]\n"))
    with World(task.scene) as world:
        world.set_object(task.start)
        assert world.collision() is None  # the arm is not an on_floor link now, and the flap stays above


# The shipped object families ------------------------------------------------------------
@pytest.fixture(scope="module")
def table_plan():
    from foldenv.planning.plan_io import plan_document
    from foldenv.planning.plan_task import plan_task

    task = load_task(TABLE)
    result = plan_task(task, "bfs")
    assert result.solved, result.search.reason
    return task, plan_document(result)


def test_the_drop_leaf_table_is_planned_and_validated(table_plan):
    from foldenv.graph.reachability import Reachability

    task, doc = table_plan
    assert [s["kind"] for s in doc["steps"]].count("fold") == 2
    with World(task.scene) as world:
        assert validate_plan(copy.deepcopy(doc), world) == []
        # Both joints move held on their child (hold: child): the table itself is never grasped.
        graph = StanceGraph(task, Reachability(world))
        assert {task.scene.grasps[g].link for g in task.scene.grasps} == {"table", "leaf", "drawer"}
        assert {task.scene.grasps[g].link for g in graph.grasp_ids} == {"leaf", "drawer"}


def test_the_validator_holds_a_joint_to_its_hold_rule(table_plan):
    """The same plan under the paper's rule (both links held) is refused at its first fold."""
    task, doc = table_plan
    doc = copy.deepcopy(doc)
    doc["task"]["object"]["hold"] = {}
    v = validate_plan(doc)
    fold = next(s for s in doc["steps"] if s["kind"] == "fold")
    assert v and v[0].step == fold["index"], v
    assert "moves only while held on table and" in v[0].what, v


def test_the_validator_finds_an_on_floor_link_below_the_floor(table_plan):
    """The plan's task tampered: the table stands 0.5 m lower, so the hanging leaf goes through the floor."""
    _, doc = table_plan
    doc = copy.deepcopy(doc)
    doc["task"]["object"]["pose"] = {"z": -0.5}
    v = validate_plan(doc)
    assert v and v[0].step == 0 and "object leaf below the floor" in v[0].what, v


def test_no_shipped_object_part_is_named_in_the_code():
    """No link, joint or grasp name of a shipped object in foldenv/, planners/, training/ outside the
    chair generator. Names with an underscore are matched as words anywhere; one-word names
    (seat, leaf) only as string literals, since as words they are plain English."""
    names = set()
    for path in OBJECT_TASKS:
        task = load_task(path)
        spec = task.scene.object
        root = ET.fromstring(spec.urdf_text() if spec.urdf_file is None else spec.urdf_file.read_text())
        names |= {e.get("name") for e in root.iter() if e.tag in ("link", "joint")}
        names |= set(task.scene.grasps)
    assert {"seat_hinge", "top_drawer", "leaf_hinge", "top_drawer_03"} <= names
    # perception.py places the chair's markers by link (owned by the execute work, issue 10 notes it).
    allowed = {REPO_ROOT / "foldenv" / "model" / "chair.py", REPO_ROOT / "foldenv" / "execution" / "perception.py"}
    patterns = [re.compile(rf"\b{re.escape(n)}\b" if "_" in n else rf"[\"']{re.escape(n)}[\"']") for n in sorted(names)]
    hits = []
    for folder in ("foldenv", "planners", "training"):
        for path in sorted((REPO_ROOT / folder).rglob("*.py")):
            if path in allowed or "configs" in path.relative_to(REPO_ROOT).parts:  # the objects' own generator
                continue
            for k, line in enumerate(path.read_text().splitlines(), 1):
                hits += [f"{path.relative_to(REPO_ROOT)}:{k}: {p.pattern}" for p in patterns if p.search(line)]
    assert not hits, hits


def test_a_urdf_is_loaded_where_it_lies_with_meshes_relative_to_it(tmp_path):
    """A mesh beside the URDF (not beside the task file) is found: the URDF is not copied away."""
    from foldenv.core.assets import erd_share

    mesh = erd_share() / "example-robot-data/robots/pr2_description/meshes/gripper_v0/gripper_palm.stl"
    folder = tmp_path / "objects" / "toy"
    (folder / "meshes").mkdir(parents=True)
    (folder / "meshes" / "palm.stl").write_bytes(mesh.read_bytes())
    shell = ('<link name="shell"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" '
             'ixz="0" iyz="0"/></inertial><collision><geometry><mesh filename="meshes/palm.stl"/></geometry>'
             '</collision></link>')
    urdf = TOY.replace("</robot>", shell + _joint("shell_fixed", "fixed", "base", "shell", "0 -0.5 0.5", "0 0 1", "")
                       + "</robot>")
    (folder / "toy.urdf").write_text(urdf)
    (tmp_path / "grasps.yaml").write_text(TOY_GRASPS)
    path = tmp_path / "task.yaml"
    path.write_text("object:\n  urdf: objects/toy/toy.urdf\n  grasps: grasps.yaml\nstart: {spin: 0.0}\ngoal: {spin: 1.0}\n")
    task = load_task(path)
    with World(task.scene) as world:
        lo, hi = (np.array(v) for v in p.getAABB(world.object_body, world.object_links["shell"], physicsClientId=world.client))
        assert 0.05 < (hi - lo).max() < 0.2, (lo, hi)  # the palm mesh's size, not an empty shape
        assert world.collision() is None


def test_task_randomisation_is_generic_for_a_urdf_object_and_unchanged_for_the_chair():
    from foldenv.model.chair import TRAINING_PROBLEMS
    from training.tasks import TaskRanges, default_problems, draw_tasks, problems_for

    chest = load_task(CHEST)
    assert problems_for(load_task(), TaskRanges()) == TRAINING_PROBLEMS
    problems = problems_for(chest, TaskRanges())
    assert problems == default_problems(chest) and len(problems) == 3 + 3  # both ways, and each drawer half open
    obj, model = chest.scene.articulated, chest.scene.robot_model
    torso = model.locked_values(chest.scene.robot)[model.torso_joint]
    tasks = draw_tasks(12, 5, base=chest)
    for t in tasks:
        assert t.scene.object == chest.scene.object  # no chair dimensions drawn for a URDF object
        assert np.all(obj.lower <= t.start) and np.all(t.start <= obj.upper) and t.start != t.goal
        assert abs(t.scene.robot.x - chest.scene.robot.x) <= 0.04
        assert abs(model.locked_values(t.scene.robot)[model.torso_joint] - torso) <= 0.02  # about the task's own
    assert {(t.start, t.goal) for t in tasks} <= {(obj.values(s), obj.values(g)) for s, g in problems}
