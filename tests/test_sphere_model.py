"""The sphere collision model: conservative against pybullet's exact check, and covering.

A CLEAR verdict must never be given where pybullet finds a collision of a moving link, and
a HIT never where pybullet finds none; UNSURE goes to pybullet, so the planner's answers
are pybullet's. The model must also be useful: most random states get a sure answer.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import HOME_Q, reset
from scipy.spatial import ConvexHull

from foldenv.core.bullet import pybullet as p
from foldenv.core.stance import Configuration, Stance, WorldState
from foldenv.graph.reachability import Reachability
from foldenv.sim.convex_distance import APART, BETWEEN, CLOSER, classify_gap, overlap_bound
from foldenv.sim.sphere_fit import _box_piece, _slab_spheres, link_parts
from foldenv.sim.sphere_kernels import _exact
from foldenv.sim.sphere_model import CLEAR, EXACT_HIT_PAD, EXACT_PAD, HIT, UNSURE, sphere_model
from foldenv.sim.world import PENETRATION_TOL, PLAN_MARGIN, World


@pytest.fixture
def model(shared_world):
    m = sphere_model(shared_world)
    assert m is not None
    return m


def _moving_hit(reason: str | None, links) -> bool:
    return reason is not None and any(n in reason.replace("/", " ").split() for n in links)


def test_verdicts_agree_with_pybullet(shared_world, shared_reach, model, task):
    w, r = shared_world, shared_reach
    rng = np.random.default_rng(7)
    counts = {CLEAR: 0, HIT: 0, UNSURE: 0}
    try:
        for trial in range(240):
            arm = r.robot.arm_names[trial % 2]
            other = r.robot.arm_names[1 - trial % 2]
            robot_q = np.array(HOME_Q, float)
            if trial % 3 == 0:  # the other arm somewhere else
                robot_q[r.robot.slot(other)] = r.arms[other].sample(rng)
            obj_q = tuple(rng.uniform(w.obj.lower, w.obj.upper)) if trial % 4 == 0 else tuple(task.start)
            w.set_object(obj_q)
            w.set_robot(robot_q)
            w.set_grasped({})
            ctx = r.checks.context(arm)
            links = r.robot.arm(arm).links
            for _ in range(4):
                q = r.arms[arm].sample(rng)
                for margin in (0.0, PLAN_MARGIN):
                    v = ctx.check(q, margin)
                    w.set_arm(arm, q)
                    exact = w.collision(margin=margin)
                    counts[v] += 1
                    if v == CLEAR:
                        assert not _moving_hit(exact, links), f"CLEAR where pybullet finds: {exact}"
                    if v == HIT:
                        assert exact is not None, "HIT where pybullet finds no collision"
    finally:
        reset(w, task)
    n = sum(counts.values())
    assert counts[HIT] > 0.05 * n and counts[CLEAR] > 0.4 * n, counts
    assert counts[UNSURE] < 0.3 * n, counts


def test_outer_spheres_cover_the_hull_and_inner_ones_lie_inside():
    rng = np.random.default_rng(0)
    for shape in range(5):
        pts = rng.normal(size=(60, 3)) * rng.uniform(0.02, 0.3, size=3)
        oc, orr, ic, ir = _slab_spheres(pts)
        hull = ConvexHull(pts)
        verts = pts[hull.vertices]
        # Random points of the hull: convex combinations of its vertices, and the vertices.
        w = rng.dirichlet(np.ones(len(verts)) * 0.3, size=4000)
        inside = np.vstack([w @ verts, verts])
        d = np.linalg.norm(inside[:, None, :] - oc[None], axis=2) - orr[None]
        assert (d.min(axis=1) <= 1e-9).all(), f"shape {shape}: a hull point outside every outer sphere"
        assert len(ic) > 0
        n, off = hull.equations[:, :3], hull.equations[:, 3]
        assert ((ic @ n.T + off) + ir[:, None] <= 1e-9).all(), f"shape {shape}: an inner sphere leaves the hull"


def test_planner_checks_answered_by_the_spheres_are_counted(shared_reach, task, world):
    r = shared_reach
    before = dict(r.work)
    a = WorldState(Configuration(Stance(), tuple(task.start)), tuple(HOME_Q))
    grasp = sorted(r.grasps)[0]
    r.reachable(a, WorldState(Configuration(Stance(right=grasp), tuple(task.start)), None))
    fast = r.work["collision_checks_fast"] - before.get("collision_checks_fast", 0)
    total = r.work["collision_checks"] - before.get("collision_checks", 0)
    assert 0 < fast < total


def test_world_is_not_touched_by_sure_answers(shared_world, shared_reach, task):
    """A sure verdict costs no pybullet call: the arm stays where pybullet last had it."""
    w, r = shared_world, shared_reach
    reset(w, task)
    ctx = r.checks.context("right")
    before = w.get_robot()
    for q in np.random.default_rng(3).uniform(r.arms["right"].lower, r.arms["right"].upper, size=(50, 7)):
        ctx.check(q, 0.0)
    assert w.get_robot() == before
    reset(w, task)


def test_a_scene_it_cannot_fit_falls_back_to_pybullet(tmp_path, task, monkeypatch):
    from foldenv.sim import sphere_model as sm

    def refuse(*a, **k):
        raise ValueError("unsupported collision geometry <capsule>")

    monkeypatch.setattr(sm, "SphereModel", refuse)
    monkeypatch.setattr(sm, "_MODELS", {})
    w = World(task.scene)
    try:
        with pytest.warns(UserWarning, match="pybullet only"):
            assert sm.sphere_model(w) is None
    finally:
        w.close()


def _near_contact_states(w, r, arm, rng, n):
    """Arm configurations from centimetres to fractions of a millimetre from a collision: the
    midpoints of a bisection between a colliding and a free configuration."""
    out = []
    while len(out) < n:
        a, b = r.arms[arm].sample(rng), r.arms[arm].sample(rng)
        w.set_arm(arm, a)
        ca = w.collision() is not None
        w.set_arm(arm, b)
        if ca == (w.collision() is not None):
            continue
        hit, free = (a, b) if ca else (b, a)
        for k in range(12):
            mid = 0.5 * (hit + free)
            w.set_arm(arm, mid)
            if w.collision() is None:
                free = mid
            else:
                hit = mid
            if k >= 4:
                out.append(mid)
    return out


def test_the_exact_stage_agrees_with_pybullet_near_contact(shared_world, shared_reach, task):
    """Near contact the spheres are unsure and the convex pieces (GJK) decide: a CLEAR there is
    clear in pybullet too, at every threshold the planner uses, and most such states get an answer."""
    w, r = shared_world, shared_reach
    rng = np.random.default_rng(11)
    counts = {CLEAR: 0, HIT: 0, UNSURE: 0}
    try:
        reset(w, task)
        for arm in r.robot.arm_names:
            ctx = r.checks.context(arm)
            ctx.static_margin = PLAN_MARGIN  # the scene without the arm is clear (reset puts it so)
            links = r.robot.arm(arm).links
            for q in _near_contact_states(w, r, arm, rng, 40):
                for margin in (0.0, PENETRATION_TOL, PLAN_MARGIN):
                    v = ctx.check(q, margin)
                    counts[v] += 1
                    w.set_arm(arm, q)
                    exact = w.collision(margin=margin)
                    if v == CLEAR:
                        assert not _moving_hit(exact, links), f"CLEAR near contact where pybullet finds: {exact}"
                    if v == HIT:
                        assert exact is not None
    finally:
        reset(w, task)
    n = sum(counts.values())
    assert counts[UNSURE] < 0.5 * n, counts  # the spheres alone leave most of these unsure


def test_piece_distances_are_pybullets(shared_world, shared_reach, task):
    """Each link pair's distance by its fitted pieces (GJK) is pybullet's closest distance: never
    above it by EXACT_PAD (so CLEAR is pybullet's), never below it by EXACT_HIT_PAD (so HIT is)."""
    w, r = shared_world, shared_reach
    m = r.checks.spheres
    rng = np.random.default_rng(5)
    compared = overlapped = 0
    try:
        reset(w, task)
        for trial in range(32):
            arm = r.robot.arm_names[trial % 2]
            ctx = r.checks.context(arm)
            q = r.arms[arm].sample(rng)
            ctx.check(q, 0.0)  # places the moving links' poses
            w.set_arm(arm, q)

            def exact(a, b, apart, closer, ctx=ctx):
                return _exact(a, b, 0, apart, closer, False, *ctx.exact)

            for a, b, kind in ctx.pairs:
                if kind == 2:
                    continue
                on_object = b >= m.n_robot
                la = w.robot_links[m.robot_links[a]]
                lb = w.object_links[m.object_links[b - m.n_robot]] if on_object else w.robot_links[m.robot_links[b]]
                pts = p.getClosestPoints(bodyA=w.robot, bodyB=w.object_body if on_object else w.robot, distance=0.03,
                                         linkIndexA=la, linkIndexB=lb, physicsClientId=w.client)
                if not pts:
                    assert exact(a, b, 0.03 - 1e-3, -1.0) == CLEAR, "GJK closer than pybullet's search radius"
                    continue
                d = min(pt[8] for pt in pts)
                assert exact(a, b, d + EXACT_PAD, -1.0) != CLEAR, f"GJK farther than pybullet ({d:.4f})"
                assert exact(a, b, 1.0, d - EXACT_HIT_PAD) != HIT, f"GJK closer than pybullet ({d:.4f})"
                if d > 0:
                    assert exact(a, b, d - 1e-3, -1.0) == CLEAR, f"GJK much closer than pybullet ({d:.4f})"
                    compared += 1
                else:
                    overlapped += 1
    finally:
        reset(w, task)
    assert compared > 20 and overlapped > 5, (compared, overlapped)


def test_gjk_on_boxes():
    """Two unit boxes a known distance apart, turned about the axis between them."""
    A = np.eye(4)
    for gap in (0.3, 0.01, 0.0005):
        for turn in (0.0, 0.4, np.pi / 4):
            B = np.eye(4)
            c, s = np.cos(turn), np.sin(turn)
            B[:3, :3] = [[1, 0, 0], [0, c, -s], [0, s, c]]
            B[0, 3] = 1.0 + gap
            pa, pb = _box_piece(np.eye(4), np.full(3, 0.5)), _box_piece(np.eye(4), np.full(3, 0.5))
            v = np.vstack([pa.verts, pb.verts])
            args = (v, 0, 8, 0.0, A, v, 8, 16, 0.0, B)
            assert classify_gap(*args, gap - 1e-6, -1.0) == APART
            assert classify_gap(*args, 1.0, gap + 1e-6) == CLOSER
            assert classify_gap(*args, gap + 1e-6, gap - 1e-6) == BETWEEN
            ax = np.vstack([pa.axes, pb.axes])
            assert overlap_bound(*args, ax, 0, 3, ax, 3, 6) == pytest.approx(-gap)
    B = np.eye(4)
    B[0, 3] = 0.99  # 1 cm deep
    pa = _box_piece(np.eye(4), np.full(3, 0.5))
    v = np.vstack([pa.verts, pa.verts])
    args = (v, 0, 8, 0.0, A, v, 8, 16, 0.0, B)
    assert classify_gap(*args, 0.0, -1.0) == BETWEEN  # the raw boxes overlap: no depth from GJK
    assert classify_gap(v, 0, 8, 0.001, A, v, 8, 16, 0.001, B, 0.0, -0.001) == CLOSER  # grown by 1 mm each
    ax = np.vstack([pa.axes, pa.axes])
    assert overlap_bound(v, 0, 8, 0.0, A, v, 8, 16, 0.0, B, ax, 0, 3, ax, 3, 6) == pytest.approx(0.01)


def test_fold_waypoints_checked_by_the_model_are_pybullets(task, default_plan):
    """The scene check of a fold (both arms and the object moving) answers CLEAR only where
    pybullet finds the whole scene clear: on the default plan's fold waypoints, and on the same
    waypoints with the object turned off them (the arms then strain against it, or miss)."""
    w = World(task.scene)
    try:
        checks = Reachability(w, seed=0).checks
        rng = np.random.default_rng(2)
        folds = [seg for step in default_plan.plan for seg in step.path.segments if seg.kind == "fold"]
        assert folds
        fast = total = 0
        for seg in folds:
            for robot, obj in zip(seg.robot, seg.object):
                for off in (0.0, 0.05, -0.05):
                    obj_q = np.array(obj) + off * rng.uniform(-1, 1, len(obj))
                    before = w.work["collision_checks_fast"]
                    reason = checks.scene_collision(seg.grasped_before, robot, obj_q)
                    if off == 0.0:  # the plan's own waypoints: the model should answer them
                        fast += w.work["collision_checks_fast"] - before
                        total += 1
                    w.set_object(obj_q)
                    w.set_robot(robot)
                    w.set_grasped(seg.grasped_before)
                    assert (reason is None) == (w.collision() is None), (reason, off)
        assert fast > 0.8 * total, (fast, total)
    finally:
        w.close()


@pytest.mark.parametrize("tol", [None, 2e-3, -1.0])
def test_the_ik_memo_answers_as_a_fresh_descent(shared_reach, tol):
    """A repeated seed's descent comes from the memo: the same solution (or none, where it is off
    the position tolerance: every one at tol -1), the same draws taken."""
    from planners.ik import SeedMemo, solve_ik
    from planners.serial_chain import tool_pose

    k = shared_reach.arms["right"]
    rng = np.random.default_rng(4)
    queries = [(k.base @ tool_pose(k.chain, k.sample(rng)), k.sample(rng)) for _ in range(30)]
    memo = SeedMemo()
    for _ in range(2):
        for target, seed in queries:
            a, b = np.random.default_rng(9), np.random.default_rng(9)
            with_memo = solve_ik(k, target, seed, a, memo=memo, position_tol=tol)
            plain = solve_ik(k, target, seed, b, position_tol=tol)
            assert (with_memo is None) == (plain is None)
            assert tol != -1.0 or plain is None
            if plain is not None:
                assert np.array_equal(with_memo, plain)
            assert a.random() == b.random()  # the restarts were drawn either way
    assert memo.hits == len(queries)


def test_only_a_mesh_or_box_hull_counts_as_solid():
    """A point inside a link's hull planes proves a collision only where the hull is the shape:
    a sphere's planes are its bounding cube, a cylinder's a prism around it. (Baxter's head
    sphere and elbow cylinder 2 mm apart were called a HIT when the sphere counted as solid.)"""
    def urdf(geometry):
        return (f'<robot name="r"><link name="a"><collision><geometry>{geometry}</geometry></collision></link>'
                '</robot>')

    solid = {tag: link_parts(urdf(g), None, boxes_exact=False)["a"].solid
             for tag, g in [("sphere", '<sphere radius="0.2"/>'), ("cylinder", '<cylinder radius="0.06" length="0.3"/>'),
                            ("box", '<box size="0.1 0.2 0.3"/>')]}
    assert solid == {"sphere": False, "cylinder": False, "box": True}


def test_robot_link_poses_match_the_joint_chain(shared_reach):
    """The compiled pose of every robot link (a context's standing links) is the URDF chain's."""
    from foldenv.sim.sphere_fit import motion

    model = sphere_model(shared_reach.world)
    rng = np.random.default_rng(2)
    for _ in range(5):
        values = {j.name: float(rng.uniform(-1, 1)) for j in model.joint_order}
        got = model.robot_link_poses(values)
        want = {model.root: model.base}
        for j in model.joint_order:
            want[j.child] = want[j.parent] @ j.origin @ motion(j, values[j.name])
        assert got.keys() == want.keys()
        assert max(np.abs(got[n] - want[n]).max() for n in want) < 1e-12
