"""Free-arm OMPL paths, and Reachability.reachable(): grasps, folds, failures, work, determinism."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from foldenv.graph.reachability import Reachability, Transition
from foldenv.model.chair import REAR_LEG_JOINT, SEAT_JOINT
from foldenv.model.robots import load_robot
from foldenv.model.task import Scene

PR2 = load_robot()
HOME = {arm: PR2.arm(arm).home for arm in PR2.arm_names}
from foldenv.core.stance import Configuration, Stance, WorldState
from foldenv.model.robot import RobotPose
from foldenv.sim.world import PLAN_MARGIN, World
from planners.arm_motion import ArmMotionPlanner, ArmMotionSettings, densify
from planners.ik import solve_ik
from planners.search import Failure

HOME_Q = HOME["right"] + HOME["left"]
TUBE, SEAT_EDGE = "back_right_tube_55", "seat_right_edge_38"
BOTH = Stance(right=SEAT_EDGE, left=TUBE)


def target(stance: Stance, object_q) -> WorldState:
    """A target state whose robot joints are left to the planner."""
    return WorldState(Configuration(stance, tuple(object_q)))


# Free-arm paths around an obstacle ---------------------------------------------------
@pytest.fixture(scope="module")
def boxed(task):
    """A world with a 12 cm box on the straight joint-space line between two free right-arm poses."""
    w = World(task.scene)
    w.set_robot(HOME_Q)
    w.set_object(task.start)
    r = Reachability(w)
    k = r.arms["right"]
    start = np.array(HOME["right"])
    T = k.fk(start)
    T[:3, 3] = [0.35, -0.55, 0.75]
    goal = solve_ik(k, T, start, np.random.default_rng(1))
    assert goal is not None
    line = densify([start, goal], 0.01)
    w.set_arm("right", line[len(line) // 2])
    mid = w.tool_pose("right")[:3, 3]
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.06] * 3, physicsClientId=w.client)
    p.createMultiBody(0, col, -1, list(mid), physicsClientId=w.client)

    def valid(q) -> bool:
        w.set_arm("right", q)
        return w.collision() is None

    def clear(q) -> bool:
        w.set_arm("right", q)
        return w.collision(margin=PLAN_MARGIN) is None

    yield w, k, start, goal, line, valid, clear
    w.close()


def test_obstacle_blocks_the_straight_line(boxed):
    w, k, start, goal, line, valid, clear = boxed
    assert valid(start) and valid(goal)
    blocked = [q for q in line if not valid(q)]
    assert len(blocked) > len(line) // 3
    w.set_arm("right", blocked[0])
    assert "hits body" in w.collision()


@pytest.mark.parametrize("simplify", [False, True])
def test_arm_plan_around_obstacle_rechecks_clean(boxed, simplify):
    w, k, start, goal, line, valid, clear = boxed
    planner = ArmMotionPlanner(k.lower, k.upper, valid, ArmMotionSettings(simplify=simplify), is_clear=clear)
    n = w.work["collision_checks"]
    path, why = planner.plan(start, goal, seed=5)
    assert path is not None, why
    assert why == "ok" and w.work["collision_checks"] > n
    assert np.allclose(path[0], start) and np.allclose(path[-1], goal)
    assert all(k.within_limits(q, 1e-9) for q in path)
    dense = densify(path, 0.002)
    bad = [i for i, q in enumerate(dense) if not valid(q)]
    assert not bad, f"{len(bad)} of {len(dense)} states collide along the returned path"


def test_arm_plans_recheck_clean_over_seeds(boxed):
    """Twelve seeds, simplified paths: none grazes the box between the planner's checks."""
    w, k, start, goal, line, valid, clear = boxed
    planner = ArmMotionPlanner(k.lower, k.upper, valid, ArmMotionSettings(simplify=True), is_clear=clear)
    for seed in range(1, 13):
        path, why = planner.plan(start, goal, seed=seed)
        assert path is not None, why
        assert all(valid(q) for q in densify(path, 0.002)), f"seed {seed} grazes"


def test_simplified_path_is_shorter(boxed):
    w, k, start, goal, line, valid, clear = boxed
    length = lambda path: sum(np.linalg.norm(b - a) for a, b in zip(path, path[1:]))  # noqa: E731
    raw, _ = ArmMotionPlanner(k.lower, k.upper, valid, ArmMotionSettings(simplify=False), clear).plan(start, goal, 9)
    short, _ = ArmMotionPlanner(k.lower, k.upper, valid, ArmMotionSettings(simplify=True), clear).plan(start, goal, 9)
    assert length(short) <= length(raw) + 1e-9
    assert length(short) >= np.linalg.norm(goal - start) - 1e-9


def test_arm_plan_fails_from_collision_with_reason(boxed):
    w, k, start, goal, line, valid, clear = boxed
    inside = next(q for q in line if not valid(q))
    planner = ArmMotionPlanner(k.lower, k.upper, valid)
    assert planner.plan(inside, goal, 1) == (None, "start state is in collision")
    assert planner.plan(start, inside, 1) == (None, "goal state is in collision")
    outside = start.copy()
    outside[0] = k.upper[0] + 0.5
    assert planner.plan(outside, goal, 1) == (None, "start state is outside the joint bounds")
    with pytest.raises(ValueError, match="7 joint values"):
        planner.plan(start[:6], goal, 1)
    with pytest.raises(ValueError, match="lower < upper"):
        ArmMotionPlanner(k.upper, k.lower, valid)


def test_arm_plan_same_seed_same_path(boxed):
    w, k, start, goal, line, valid, clear = boxed
    planner = ArmMotionPlanner(k.lower, k.upper, valid, ArmMotionSettings(simplify=True), is_clear=clear)
    a, _ = planner.plan(start, goal, seed=11)
    planner.plan(start, goal, seed=12)  # another query in between changes nothing
    b, _ = planner.plan(start, goal, seed=11)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))
    others = [planner.plan(start, goal, seed=s)[0] for s in (13, 14)]
    assert any(len(o) != len(a) or not all(np.array_equal(x, y) for x, y in zip(o, a)) for o in others)


def test_arm_plan_gives_up_in_time(boxed):
    """Every state but the two ends invalid: no path, and the planner says so within its time limit."""
    w, k, start, goal, line, valid, clear = boxed
    always_blocked_but_ends = lambda q: bool(np.allclose(q, start) or np.allclose(q, goal))  # noqa: E731
    settings = ArmMotionSettings(time_limit=0.05, max_checks=10**9)  # the clock, not the work bound, stops it
    planner = ArmMotionPlanner(k.lower, k.upper, always_blocked_but_ends, settings)
    path, why = planner.plan(start, goal, 3)
    assert path is None and why.startswith("no path in 0.05 s")


# reachable(): the two-handed grasp and a short fold ----------------------------------
@pytest.fixture(scope="module")
def chain(task, shared_reach):
    r = shared_reach
    obj = r.obj
    s0 = WorldState(Configuration(Stance(), task.start), HOME_Q)
    t1 = r.reachable(s0, target(Stance(left=TUBE), task.start))
    assert isinstance(t1, Transition), t1
    t2 = r.reachable(t1.end, target(BOTH, task.start))
    assert isinstance(t2, Transition), t2
    half = obj.values({SEAT_JOINT: 0.5})
    t3 = r.reachable(t2.end, target(BOTH, half))
    assert isinstance(t3, Transition), t3
    return s0, t1, t2, t3


def test_two_handed_grasp_then_fold(chain, shared_reach):
    s0, t1, t2, t3 = chain
    r = shared_reach
    assert (t1.kind, t2.kind, t3.kind) == ("grasp", "grasp", "fold")
    assert t1.end.stance == Stance(left=TUBE) and t2.end.stance == BOTH and t3.end.stance == BOTH
    assert t3.end.object_q == pytest.approx(r.obj.values({SEAT_JOINT: 0.5}))
    for t in (t1, t2, t3):
        assert r.check_grasps(t.end, tol=0.005) is None
        assert r.state_collision(t.end) is None
        # Segments chain up: each starts where the last ended, from the transition's start.
        assert t.segments[0].robot[0] == pytest.approx(t.start.robot_q)
        assert t.segments[-1].robot[-1] == pytest.approx(t.end.robot_q)
        for a, b in zip(t.segments, t.segments[1:]):
            assert a.robot[-1] == pytest.approx(b.robot[0])
    assert t2.start == t1.end and t3.start == t2.end
    # The free right arm moves while the left holds the tube: the left grasp is kept throughout.
    move = t2.segments[0]
    assert move.kind == "move" and move.arm == "right"
    left_held = Stance(left=TUBE)
    for q in densify([np.array(q) for q in move.robot], 0.05):
        assert r.check_grasps(WorldState(Configuration(left_held, s0.object_q), tuple(q)), tol=0.005) is None
        assert np.array_equal(q[7:], np.array(t1.end.robot_q[7:]))


def test_fold_path_keeps_both_grasps(chain, shared_reach):
    s0, t1, t2, t3 = chain
    r = shared_reach
    (seg,) = t3.segments
    assert seg.kind == "fold" and len(seg.robot) == len(seg.object) >= 10
    seat = r.obj.joint_names.index(SEAT_JOINT)
    legs = r.obj.joint_names.index(REAR_LEG_JOINT)
    objs = np.array(seg.object)
    assert np.all(np.diff(objs[:, seat]) > 0), "the seat folds monotonically"
    assert np.all(objs[:, legs] == objs[0, legs]), "the rear legs stay put"
    worst = 0.0
    for (ra, oa), (rb, ob) in zip(zip(seg.robot, seg.object), zip(seg.robot[1:], seg.object[1:])):
        for f in (0.0, 0.25, 0.5, 0.75):  # waypoints and the states between them
            robot = tuple((1 - f) * np.array(ra) + f * np.array(rb))
            obj = tuple((1 - f) * np.array(oa) + f * np.array(ob))
            state = WorldState(Configuration(BOTH, obj), robot)
            assert r.check_grasps(state, tol=0.005) is None, (f, obj)
            r.place(state)
            for arm, g in BOTH.held().items():
                worst = max(worst, float(np.linalg.norm(r.world.tool_pose(arm)[:3, 3] - r.grasp_target(g, obj)[:3, 3])))
            assert r.world.collision() is None
    assert worst < 0.005


def test_release_after_grasp(chain, shared_reach, task):
    s0, t1, t2, t3 = chain
    r = shared_reach
    out = r.reachable(t1.end, target(Stance(), task.start))
    assert isinstance(out, Transition) and out.kind == "release", out
    assert out.end.stance == Stance()
    # Backed off along the approach axis by ReachSettings.approach.
    r.place(out.end)
    off = np.linalg.norm(r.world.tool_pose("left")[:3, 3] - r.grasp_target(TUBE, task.start)[:3, 3])
    assert off == pytest.approx(r.settings.approach, abs=0.002)


def _tool_line(r, seg, arm):
    out = []
    for q in seg.robot:
        r.world.set_robot(q)
        out.append(r.world.tool_pose(arm)[:3, 3].copy())
    return np.array(out)


def test_grasp_opens_to_clear_approaches_straight_and_closes_on_the_part(chain, shared_reach, task):
    s0, t1, t2, t3 = chain
    r = shared_reach
    move, grasp = t2.segments
    fit = r.world.fits["right"][SEAT_EDGE]
    opened = r.world.calibration["right"].open
    right = [f[0] for f in grasp.finger_waypoints()]
    assert right[0] == opened and right[-1] == fit.closed, "open at the pre-grasp pose, closed on the part"
    assert set(right[1:-1]) == {fit.clear} and fit.closed < fit.clear < opened
    assert {f[1] for f in grasp.finger_waypoints()} == {r.world.fits["left"][TUBE].closed}, "the left keeps its grip"
    assert move.finger_waypoints() == [(opened, r.world.fits["left"][TUBE].closed)] * len(move.robot)
    with r.world.saved():
        line = _tool_line(r, grasp, "right")
    axis = r.grasp_target(SEAT_EDGE, task.start)[:3, 0]
    along = (line - line[-1]) @ axis
    assert along[0] == pytest.approx(-r.settings.approach, abs=2e-3) and np.all(np.diff(along) >= -1e-4)
    off = (line - line[-1]) - np.outer(along, axis)
    assert np.abs(off).max() < 2e-3, "the tool moves on a straight line along its approach axis"


def test_release_opens_then_retreats_then_opens_fully(chain, shared_reach, task):
    s0, t1, t2, t3 = chain
    r = shared_reach
    out = r.reachable(t2.end, target(Stance(left=TUBE), task.start))
    assert isinstance(out, Transition), out
    rel = out.segments[0]
    right = [f[0] for f in rel.finger_waypoints()]
    fit = r.world.fits["right"][SEAT_EDGE]
    assert right[0] == fit.closed and set(right[1:-1]) == {fit.clear} and right[-1] == r.world.calibration["right"].open
    assert rel.robot[0] == rel.robot[1], "the fingers open before the gripper moves"
    assert rel.grasped_before == {"right": SEAT_EDGE, "left": TUBE} and rel.grasped_after == {"left": TUBE}
    with r.world.saved():
        line = _tool_line(r, rel, "right")
    axis = r.grasp_target(SEAT_EDGE, task.start)[:3, 0]
    back = -(line - line[0]) @ axis
    assert r.settings.min_approach - 1e-3 <= back[-1] <= r.settings.approach + 1e-3
    assert np.abs((line - line[0]) + np.outer(back, axis)).max() < 2e-3, "straight back along the approach axis"


# One stance cannot fold the chair ------------------------------------------------------
def test_one_stance_cannot_fold_the_chair(chain, shared_reach, task):
    """Holding the back frame and the seat, only seat-only folds are legal, and the seat stops short.

    The chair's two joints have different child links: a stance holds at most one joint's
    two links (back frame + seat, or back frame + rear legs), so folding both needs a regrasp.
    """
    s0, t1, t2, t3 = chain
    r = shared_reach
    obj = r.obj
    seat_hi = obj.upper[obj.joint_names.index(SEAT_JOINT)]
    legs_hi = obj.upper[obj.joint_names.index(REAR_LEG_JOINT)]
    start = t2.end
    n = r.work["fold_checks"]
    checked = 0
    for legs in (0.0, 0.5, 1.0, legs_hi):
        for seat in (0.0, 0.5, 1.0, seat_hi):
            q = obj.values({SEAT_JOINT: seat, REAR_LEG_JOINT: legs})
            if legs == 0.0:
                continue  # seat-only folds: legal; below
            out = r.reachable(start, target(BOTH, q))
            checked += 1
            assert isinstance(out, Failure) and out.kind == "illegal", (q, out)
            if seat == 0.0:
                assert "rear_leg_hinge moves only while held on back_frame and rear_legs" in out.reason
            else:
                assert "one object joint at a time" in out.reason
    assert r.work["fold_checks"] == n + checked
    goal = r.reachable(start, target(BOTH, task.goal))
    assert isinstance(goal, Failure) and goal.kind == "illegal"
    # Folding the seat all the way from this stance fails (the grippers meet): not illegal, infeasible.
    full = r.reachable(start, target(BOTH, obj.values({SEAT_JOINT: seat_hi})))
    assert isinstance(full, Failure) and full.kind in ("collision", "ik", "fold"), full
    assert full.reason.startswith("fold stops at")
    # One gripper on the chair: no fold at all.
    one = r.reachable(t1.end, target(Stance(left=TUBE), obj.values({SEAT_JOINT: 0.3})))
    assert isinstance(one, Failure) and one.kind == "illegal"
    assert "seat_hinge moves only while held on back_frame and seat (held: ['back_frame'])" in one.reason


# Failures of each kind -----------------------------------------------------------------
def test_illegal_transitions(chain, shared_reach, task):
    s0, t1, t2, t3 = chain
    r = shared_reach
    half = r.obj.values({SEAT_JOINT: 0.5})
    cases = [
        (s0, target(Stance(left=TUBE), half), "illegal: the object moves during a regrasp"),
        (s0, target(BOTH, task.start), "illegal: both grippers change at once"),
        (t2.end, target(Stance(), task.start), "illegal: both grippers change at once"),
        (t1.end, target(Stance(left=SEAT_EDGE), task.start), "switches grasps without releasing"),
        (t1.end, target(Stance(left=TUBE), task.start), "no change between the two states"),
        (target(Stance(), task.start), target(Stance(left=TUBE), task.start), "must give the robot's joints"),
        (t1.end, target(Stance(left=TUBE), half), "seat_hinge moves only while held"),
    ]
    n = r.work["unreachable_illegal"]
    for a, b, reason in cases:
        out = r.reachable(a, b)
        assert isinstance(out, Failure) and out.kind == "illegal" and reason in out.reason, (reason, out)
    assert r.work["unreachable_illegal"] == n + len(cases)


def test_collision_failure_of_a_blocked_approach(task):
    """A box across the approach line of the seat grasp: the approach is reported as a collision."""
    with World(task.scene) as w:
        r = Reachability(w)
        s0 = WorldState(Configuration(Stance(), task.start), HOME_Q)
        grasp = r.grasp_target(SEAT_EDGE, task.start)
        back = np.eye(4)
        back[0, 3] = -0.04  # halfway along the 8 cm approach
        # Taller than the open fingers' gap (they close along world z here): no way past it.
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.008, 0.008, 0.03], physicsClientId=w.client)
        p.createMultiBody(0, col, -1, list((grasp @ back)[:3, 3]), physicsClientId=w.client)
        w.set_robot(HOME_Q)
        w.set_object(task.start)
        assert w.collision() is None, "the box touches only the gripper's way in"
        out = r.reachable(s0, target(Stance(right=SEAT_EDGE), task.start))
        assert isinstance(out, Failure) and out.kind == "collision", out
        assert out.reason.startswith(f"collision approaching {SEAT_EDGE} with the right gripper: robot r_")
        assert "hits body" in out.reason
        assert w.work["unreachable_collision"] == 1


def test_ik_failure_of_an_unreachable_grasp(task):
    """The robot standing 3 m from the chair reaches no grasp point."""
    far = Scene(task.scene.object, RobotPose(x=-0.1, y=-3.0, yaw=math.pi / 2))
    with World(far) as w:
        r = Reachability(w)
        s0 = WorldState(Configuration(Stance(), task.start), HOME_Q)
        out = r.reachable(s0, target(Stance(left=TUBE), task.start))
        assert isinstance(out, Failure) and out.kind == "ik", out
        assert out.reason == f"IK failed: left gripper, grasp {TUBE}"
        assert w.work["ik_failures"] >= 1 and w.work["unreachable_ik"] == 1 and w.work["motion_plans"] == 0


def test_motion_failure_from_a_colliding_start(chain, shared_reach, task):
    s0, t1, t2, t3 = chain
    r = Reachability(shared_reach.world, seed=0)  # its own context cache: no verdicts vouched for by earlier tests
    push = np.eye(4)
    push[0, 3] = 0.08  # the right gripper 8 cm into the seat
    q = solve_ik(r.arms["right"], r.grasp_target("seat_right_edge_26", task.start) @ push, np.array(HOME["right"]),
                 np.random.default_rng(0))
    bad = tuple(q) + HOME["left"]
    r.place(WorldState(s0.config, bad))
    assert r.world.collision() is not None
    out = r.reachable(WorldState(s0.config, tuple(bad)), target(Stance(right=SEAT_EDGE), task.start))
    assert isinstance(out, Failure) and out.kind == "motion" and "start state is in collision" in out.reason, out


def test_work_counters(task, shared_world):
    r = Reachability(shared_world, seed=0)
    w = shared_world.work
    before = dict(w)
    s0 = WorldState(Configuration(Stance(), task.start), HOME_Q)
    t1 = r.reachable(s0, target(Stance(left=TUBE), task.start))
    assert isinstance(t1, Transition)
    d = {k: w[k] - before.get(k, 0) for k in w}
    assert d["reachability_queries"] == 1 and d["motion_plans"] == 1 and d["reachable_ok"] == 1
    assert d["ik_solves"] >= 2 and d["collision_checks"] > 20
    t2 = r.reachable(t1.end, target(BOTH, task.start))
    assert isinstance(t2, Transition), t2
    before = dict(w)
    t3 = r.reachable(t2.end, target(BOTH, r.obj.values({SEAT_JOINT: 0.3})))
    assert isinstance(t3, Transition)
    d = {k: w[k] - before.get(k, 0) for k in w}
    assert d["fold_checks"] == 1 and d["reachability_queries"] == 1 and d.get("motion_plans", 0) == 0
    assert d["ik_solves"] >= 2 * 15  # both arms at every waypoint of the fold
    assert d["collision_checks"] >= 15


# Determinism -------------------------------------------------------------------------
def _same(a, b) -> bool:
    if isinstance(a, Failure) or isinstance(b, Failure):
        return a == b
    return a.end == b.end and len(a.segments) == len(b.segments) and all(
        x.kind == y.kind and x.robot == y.robot and x.object == y.object for x, y in zip(a.segments, b.segments))


def test_same_seed_same_result(chain, shared_reach, shared_world, task):
    s0, t1, t2, t3 = chain
    queries = [
        (s0, target(Stance(left=TUBE), task.start)),
        (t1.end, target(BOTH, task.start)),
        (t2.end, target(BOTH, shared_reach.obj.values({SEAT_JOINT: 0.5}))),
        (t2.end, target(BOTH, task.goal)),
    ]
    first = [t1, t2, t3, shared_reach.reachable(*queries[3])]
    again = [shared_reach.reachable(a, b) for a, b in queries]
    other = Reachability(shared_world, seed=0)
    third = [other.reachable(a, b) for a, b in queries]
    for x, y, z in zip(first, again, third):
        assert _same(x, y) and _same(x, z)
