"""Baxter, the second robot, from its file alone: its tool frame between the pads (a fixed
offset in the URDF's gripper frame), its prismatic fingers measured on the meshes, its
pedestal standing on the floor, bad Baxter files, and a short fold planned and validated."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from foldenv.core.assets import REPO_ROOT
from foldenv.core.bullet import pybullet as p
from foldenv.graph.reachability import Reachability
from foldenv.model.robots import load_robot
from foldenv.model.task import load_task
from foldenv.planning.plan_io import plan_document
from foldenv.planning.plan_task import plan_task
from foldenv.sim.world import World
from foldenv.validate.replay import DENSE_STEP, DENSE_STEP_PRISMATIC, dense_steps, validate_plan

BAXTER_FILE = REPO_ROOT / "configs" / "robots" / "baxter.yaml"
TASK_FILE = REPO_ROOT / "configs" / "tasks" / "baxter_bar_chair.yaml"


@pytest.fixture(scope="module")
def task():
    return load_task(TASK_FILE)


@pytest.fixture(scope="module")
def world(task):
    w = World(task.scene)
    yield w
    w.close()


def test_the_baxter_file():
    b = load_robot(BAXTER_FILE)
    assert b.name == "baxter" and b.arm_names == ("right", "left") and b.dof == 14
    assert b.joint_names[7] == "left_s0" and b.arm("left").continuous == (), "Baxter's joints all have limits"
    g = b.arm("right").gripper
    assert (g.lower, g.upper) == (0.0, 0.020833) and g.followers == (("r_gripper_r_finger_joint", -1.0, 0.0),)
    assert b.base_height == 0.926 and b.locked == {"head_pan": 0.0} and b.torso_joint is None
    assert len(b.disabled_pairs) > 300


def test_tool_frame_and_base_agree_between_pinocchio_and_pybullet(world, task):
    """pinocchio's added tool frame and pybullet's link pose times the offset are one frame; the
    pedestal's underside rests on the floor (base_height), not under or above it."""
    reach = Reachability(world)
    rng = np.random.default_rng(0)
    for arm in world.arms:
        k = reach.arms[arm]
        for _ in range(5):
            q = k.sample(rng)
            world.set_arm(arm, q)
            assert np.abs(k.fk(q) - world.tool_pose(arm)).max() < 1e-6
    world.set_robot(world.robot_model.home_q())
    lowest = min(p.getAABB(world.robot, i, physicsClientId=world.client)[0][2] for i in world.robot_links.values())
    assert abs(lowest) < 2e-3, f"the robot's lowest point is {lowest:.4f} m, not on the floor"
    assert world.collision() is None, "home is clear of the chair, the floor and the robot itself"


def test_prismatic_fingers_measured_on_the_meshes(world):
    """Both fingers slide: the pad gap grows by twice the driven joint's travel. The right hand
    carries half-round tips, the left flat paddles (this URDF's choice), so they differ; the
    tool frame lies between the pads along the approach axis."""
    for arm in world.arms:
        c = world.calibration[arm]
        assert c.theta[0] == 0.0 and c.open == pytest.approx(0.020833)
        slope = np.diff(2 * c.half_gap) / np.diff(c.theta)
        assert np.allclose(slope, 2.0, atol=0.05), f"{arm}: gap per metre of finger travel {slope.min():.2f}..{slope.max():.2f}"
        (x0, x1), (z0, z1) = c.pad(c.open)
        assert x0 < -0.015 and x1 > 0.015, f"{arm}: pads span {x0:.3f}..{x1:.3f} m along the approach"
        assert abs(x0 + x1) < 0.003, f"{arm}: the tool frame is off the pads' middle by {(x0 + x1) / 2:.4f} m"
    right, left = world.calibration["right"], world.calibration["left"]
    assert left.gap(left.open) - right.gap(right.open) == pytest.approx(0.0115, abs=0.001)
    (_, _), (rz0, rz1) = right.pad(right.open)
    (_, _), (lz0, lz1) = left.pad(left.open)
    assert rz1 - rz0 < 0.01 < lz1 - lz0, "a half-round tip touches along a line, a paddle over its width"
    fit = world.fits["left"]["back_right_tube_86"]  # a 25 mm tube
    assert fit.width == pytest.approx(0.025, abs=1e-4) and not fit.problems
    assert left.gap(fit.closed) == pytest.approx(0.025, abs=2e-4)


def test_baxter_folds_the_seat_part_way_and_the_plan_validates(tmp_path):
    """The shipped Baxter task with a nearer goal (the seat to 1.0 rad): both arms grasp,
    the closed chain folds, and foldenv's validator accepts the plan as read back from JSON."""
    data = yaml.safe_load(TASK_FILE.read_text())
    data["goal"] = {"rear_leg_hinge": 0.0, "seat_hinge": 1.0}
    for key in ("grasps",):
        data["object"][key] = str(REPO_ROOT / data["object"][key])
    data["robot"]["file"] = str(BAXTER_FILE)
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data))
    result = plan_task(load_task(path), time_limit=60)
    assert result.solved, result.search.reason
    doc = json.loads(json.dumps(plan_document(result)))
    kinds = [s["kind"] for s in doc["steps"]]
    assert kinds.count("grasp") >= 2 and kinds[-1] == "fold", kinds
    assert doc["robot_joints"][0] == "right_s0"
    violations = validate_plan(doc)
    assert not violations, violations
    # Sliding fingers are checked in metres: replayed every 1 mm, and closed on the part within
    # 1 mm of pad gap (3 mm of finger travel short, 6 mm of gap, passed a 0.005 "rad" tolerance).
    task = load_task(path)
    steps = dense_steps(task.scene.robot_model, task.scene.articulated)
    assert list(steps[14:16]) == [DENSE_STEP_PRISMATIC] * 2 and set(steps[:14]) | set(steps[16:]) == {DENSE_STEP}
    i = kinds.index("grasp")
    k = task.scene.robot_model.arm_names.index(doc["steps"][i]["arm"])
    doc["steps"][i]["finger_waypoints"][-1][k] += 0.003
    v = validate_plan(doc)
    assert v and v[0].step == i and "not closed on the part" in v[0].what, v
