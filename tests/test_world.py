"""World collision checking, and the hashable state vocabulary (stance, configuration, world state)."""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET

import numpy as np
import pybullet as p
import pytest

from foldenv.core.assets import suppress_stdout
from foldenv.model.robots import load_robot

PR2 = load_robot()
HOME = {arm: PR2.arm(arm).home for arm in PR2.arm_names}
from foldenv.core.stance import RESOLUTION, Configuration, Stance, WorldState
from foldenv.sim.world import PENETRATION_TOL, PLAN_MARGIN
from planners.ik import solve_ik

HOME_Q = HOME["right"] + HOME["left"]


# Stance, Configuration, WorldState ---------------------------------------------------
def test_stance():
    s = Stance(right="seat_right_edge_12")
    assert s.grasp("right") == "seat_right_edge_12" and s.grasp("left") is None
    assert s.held() == {"right": "seat_right_edge_12"}
    t = s.with_grasp("left", "back_right_tube_55")
    arms = ("right", "left")
    assert t.changed_arms(s, arms) == ["left"] and s.changed_arms(s, arms) == []
    assert Stance().changed_arms(t, arms) == ["right", "left"]
    assert str(t) == "left:back_right_tube_55 right:seat_right_edge_12" and str(Stance()) == "free"
    assert t.to_dict(arms) == {"right": "seat_right_edge_12", "left": "back_right_tube_55"}
    assert t.held(arms) == {"right": "seat_right_edge_12", "left": "back_right_tube_55"}, "in the robot's order"
    assert list(t.held(("left", "right"))) == ["left", "right"]
    assert t.spelled(arms) == "Stance(right='seat_right_edge_12', left='back_right_tube_55')"
    assert s.grasp("middle") is None, "a stance knows no robot: an arm it does not name is free"
    with pytest.raises(AttributeError, match="frozen"):
        s.right = None  # type: ignore[misc]
    # Any arm names; the order given and explicit Nones do not matter.
    assert Stance({"a1": "g", "a2": None}) == Stance(a1="g") and Stance(x="1", y="2") == Stance(y="2", x="1")
    assert hash(Stance(x="1", y="2")) == hash(Stance(y="2", x="1")) and Stance(x="1") != Stance(y="1")
    assert t.holds("back_right_tube_55") and not s.holds("back_right_tube_55")
    with pytest.raises(TypeError, match="arm names to grasp ids"):
        Stance(right=3)  # type: ignore[arg-type]
    assert {s, Stance(right="seat_right_edge_12"), t} == {s, t}


def test_configuration_equality_on_the_resolution():
    s = Stance(left="back_right_tube_55")
    base = (0.0, 10 * RESOLUTION)  # on the grid
    c = Configuration(s, base)
    # Closer than RESOLUTION/2 to a grid value: the same configuration.
    for d in (0.0, 0.1, 0.45, -0.45):
        near = Configuration(s, (base[0] + d * RESOLUTION, base[1] - d * RESOLUTION))
        assert near == c and hash(near) == hash(c)
    # Farther than RESOLUTION/2: different.
    for d in (0.55, -0.55, 1.0, 3.0):
        assert Configuration(s, (base[0] + d * RESOLUTION, base[1])) != c
        assert Configuration(s, (base[0], base[1] + d * RESOLUTION)) != c
    assert Configuration(Stance(), base) != c, "the stance is part of the configuration"
    assert c != base and c != "c"
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.object_q = (1.0, 1.0)  # type: ignore[misc]
    # Usable as keys: float noise lands in the same slot.
    table = {c: "x"}
    assert table[Configuration(s, (1e-9, 10 * RESOLUTION + 2e-7))] == "x"
    assert len({c, Configuration(s, base), Configuration(s, (0.0, 11 * RESOLUTION))}) == 2


def test_world_state_equality_and_hash():
    cfg = Configuration(Stance(), (0.0, 0.0))
    a = WorldState(cfg, HOME_Q)
    b = WorldState(Configuration(Stance(), (1e-5, 0.0)), tuple(v + 1e-4 for v in HOME_Q))
    assert a == b and hash(a) == hash(b)
    moved = tuple(v + (0.6 * RESOLUTION if i == 3 else 0.0) for i, v in enumerate(HOME_Q))
    assert WorldState(cfg, moved) != a
    assert WorldState(cfg, None) != a, "a state whose robot joints are open is not one that gives them"
    assert {a: 1}[b] == 1 and len({a, b, WorldState(cfg, None)}) == 2
    assert PR2.arm_q(a.robot_q, "right") == HOME["right"] and PR2.arm_q(a.robot_q, "left") == HOME["left"]
    assert PR2.split(a.robot_q) == HOME
    assert a.stance == Stance() and a.object_q == (0.0, 0.0)
    with pytest.raises(ValueError, match="14 values, got 13"):
        PR2.split(a.robot_q[:-1])
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.robot_q = None  # type: ignore[misc]


# Collision checking ----------------------------------------------------------------
def test_start_state_is_free(world, task):
    assert world.get_robot() == pytest.approx(HOME_Q)
    assert world.get_object() == pytest.approx(task.start)
    assert world.collision() is None
    assert world.collision(margin=PLAN_MARGIN) is None, "the start keeps the planners' margin too"


def test_every_check_is_counted(world):
    n = world.work["collision_checks"]
    for _ in range(5):
        world.collision()
    world.collision(margin=PLAN_MARGIN)
    assert world.work["collision_checks"] == n + 6


def test_arm_pushed_into_the_chair(world, shared_reach, rng):
    """The right gripper driven 6-10 cm past the seat's edge is inside the seat."""
    target = shared_reach.grasp_target("seat_right_edge_26", world.get_object())
    k = shared_reach.arms["right"]
    reasons = []
    for depth in (0.06, 0.08, 0.10):
        push = np.eye(4)
        push[0, 3] = depth  # along the approach axis, into the seat
        q = solve_ik(k, target @ push, np.array(HOME["right"]), rng)
        assert q is not None
        world.set_arm("right", q)
        reasons.append(world.collision())
    for r in reasons:
        assert r is not None and r.startswith("robot r_gripper_") and r.endswith("hits object seat"), r


def test_self_collision_is_named(world, arms):
    rng = np.random.default_rng(0)
    found = []
    for _ in range(300):
        world.set_arm("right", arms["right"].sample(rng))
        r = world.collision()
        if r and r.startswith("robot self-collision"):
            found.append(r)
    assert len(found) >= 10, "random right-arm poses often hit the robot's own body"
    links = set(world.robot_links)
    for r in found:
        a, b = r.removeprefix("robot self-collision ").split(" / ")
        assert a in links and b in links and a <= b
        assert frozenset((a, b)) not in world.disabled_pairs


def test_both_grippers_meeting_is_a_self_collision(world, arms):
    """Both tool frames sent to the same point in front of the chest."""
    rng = np.random.default_rng(3)
    rot = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1.0]])  # pointing along +y, the way the robot faces
    T = np.eye(4)
    T[:3, :3] = rot
    mid = 0.5 * (arms["right"].shoulder + arms["left"].shoulder)
    T[:3, 3] = mid + [0.0, 0.5, 0.0]  # half a metre in front, between the shoulders
    qr = solve_ik(arms["right"], T, None, rng)
    ql = solve_ik(arms["left"], T, None, rng)
    assert qr is not None and ql is not None
    world.set_arm("right", qr)
    world.set_arm("left", ql)
    r = world.collision()
    assert r is not None and r.startswith("robot self-collision"), r
    assert "l_" in r and "r_" in r, r


def test_srdf_pairs_are_disabled(world, task):
    """Without the SRDF the PR2 at HOME touches itself; the world's check filters exactly those pairs."""
    srdf = {frozenset((d.get("link1"), d.get("link2"))) for d in ET.parse(PR2.srdf).getroot().iter("disable_collisions")}
    assert len(srdf) > 1000
    assert len(world.disabled_pairs) > 1000 and world.disabled_pairs <= srdf
    # The same robot, same pose, no filters.
    c = p.connect(p.DIRECT)
    try:
        with suppress_stdout():
            robot = p.loadURDF(str(PR2.urdf), task.scene.robot_base_position(), task.scene.robot_base_orientation(),
                               useFixedBase=True, flags=p.URDF_USE_SELF_COLLISION, physicsClientId=c)
        names = {p.getJointInfo(robot, j, physicsClientId=c)[1].decode(): j for j in range(p.getNumJoints(robot, physicsClientId=c))}
        link = {j: p.getJointInfo(robot, j, physicsClientId=c)[12].decode() for j in names.values()}
        link[-1] = p.getBodyInfo(robot, physicsClientId=c)[0].decode()
        p.resetJointState(robot, names["torso_lift_joint"], dict(task.scene.robot.joints)["torso_lift_joint"],
                          physicsClientId=c)
        for arm, prefix in (("right", "r"), ("left", "l")):
            for name, v in zip(["shoulder_pan", "shoulder_lift", "upper_arm_roll", "elbow_flex", "forearm_roll",
                                "wrist_flex", "wrist_roll"], HOME[arm]):
                p.resetJointState(robot, names[f"{prefix}_{name}_joint"], v, physicsClientId=c)
        for j in names.values():  # fingers open as in the world
            state = p.getJointState(world.robot, j, physicsClientId=world.client)[0]
            p.resetJointState(robot, j, state, physicsClientId=c)
        p.performCollisionDetection(physicsClientId=c)
        touching = {frozenset((link[pt[3]], link[pt[4]])) for pt in p.getContactPoints(robot, robot, physicsClientId=c)
                    if pt[8] < -PENETRATION_TOL}
    finally:
        p.disconnect(c)
    assert touching, "the unfiltered PR2 penetrates itself at HOME"
    assert touching <= world.disabled_pairs, touching - world.disabled_pairs
    assert world.collision() is None


def test_only_the_pads_may_touch_and_only_the_held_link(world, shared_reach, task):
    rng = np.random.default_rng(0)
    tube = "back_right_tube_55"
    q = shared_reach.grasp_ik("left", tube, task.start, np.array(HOME["left"]), rng)
    assert isinstance(q, np.ndarray)
    world.set_arm("left", q)
    assert world.collision() is None, "open fingers around the tube do not touch it"
    closed = world.fits["left"][tube].closed
    world.set_fingers("left", closed - 0.02)  # a little past the tube's surface, not declared held
    r = world.collision()
    assert r is not None and r.startswith("robot l_gripper_") and r.endswith("hits object back_frame"), r
    world.set_grasped({"left": tube})
    assert world.fingers["left"] == pytest.approx(closed) and world.collision() is None, "pads on the surface"
    world.set_fingers("left", closed - 0.02)
    r = world.collision()
    assert r is not None and "finger_tip_link hits object back_frame" in r and "mm deep" in r, r
    world.set_grasped({"left": "seat_right_edge_12"})  # the wrong link held: the pads may not enter the tube
    world.set_fingers("left", closed - 0.02)
    assert world.collision() is not None
    world.set_grasped({"right": tube})  # the other gripper holding it does not excuse this one
    world.set_fingers("left", closed - 0.02)
    assert world.collision() is not None
    # Held, but pushed 5 cm deeper along the approach: the finger links behind the pads reach the tube.
    world.set_grasped({"left": tube})
    push = np.eye(4)
    push[0, 3] = 0.05
    deep = solve_ik(shared_reach.arms["left"], shared_reach.grasp_target(tube, task.start) @ push, q, rng)
    assert deep is not None
    world.set_arm("left", deep)
    r = world.collision()
    assert r is not None and "hits object back_frame" in r and "finger_tip" not in r, r


def test_set_grasped_takes_grasps_or_links(world):
    world.set_grasped({"right": "seat_right_edge_12", "left": "back_frame"})
    assert world.fingers["right"] == pytest.approx(world.fits["right"]["seat_right_edge_12"].closed)
    assert world.fingers["left"] == pytest.approx(world.calibration["left"].open), "a link alone leaves the fingers be"
    world.set_fingers("left", 0.2)
    world.set_grasped({"left": "back_frame"})
    assert world.fingers == {"right": pytest.approx(world.calibration["right"].open), "left": pytest.approx(0.2)}
    with pytest.raises(ValueError, match="unknown grasp or object link 'armrest'"):
        world.set_grasped({"left": "armrest"})
    with pytest.raises(ValueError, match="unknown arm 'middle'"):
        world.set_grasped({"middle": "seat"})


def test_saved_restores_state(world):
    before = (world.get_robot(), world.get_object(), dict(world.grasped), dict(world.fingers))
    with world.saved():
        world.set_arm("right", np.zeros(7))
        world.set_object((0.5, 0.5))
        world.set_grasped({"right": "seat_right_edge_26"})
        world.set_fingers("left", 0.1)
    assert (world.get_robot(), world.get_object(), dict(world.grasped), dict(world.fingers)) == before


def test_margin_rejects_shallow_contact(fresh_world):
    """A box touching the gripper 0.5 mm deep: allowed by the check, not by the planners' margin."""
    w = fresh_world
    tool = w.tool_pose("right")[:3, 3]
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.05] * 3, physicsClientId=w.client)
    box = p.createMultiBody(0, col, -1, list(tool + [0, 0, 0.3]), physicsClientId=w.client)
    assert w.collision() is None and w.collision(margin=PLAN_MARGIN) is None

    def put(z):
        p.resetBasePositionAndOrientation(box, [tool[0], tool[1], z], [0, 0, 0, 1], physicsClientId=w.client)

    # Lower the box onto the gripper until the check reports it, then lift it 1 mm.
    z = tool[2] + 0.3
    while w.collision() is None:
        z -= 0.0005
        put(z)
        assert z > tool[2], "the box never reached the gripper"
    hit = w.collision()
    assert hit is not None and hit.startswith("robot r_gripper") and "hits body" in hit, hit
    put(z + PENETRATION_TOL)
    assert w.collision() is None
    assert w.collision(margin=PLAN_MARGIN) is not None
