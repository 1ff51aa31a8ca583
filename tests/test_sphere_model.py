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

from foldenv.core.stance import Configuration, Stance, WorldState
from foldenv.sim.sphere_fit import _slab_spheres
from foldenv.sim.sphere_model import CLEAR, HIT, UNSURE, sphere_model
from foldenv.sim.world import PLAN_MARGIN, World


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
