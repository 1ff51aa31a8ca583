"""The planner's state checks: is the robot, as one arm moves, free of collision?

The sphere model (foldenv.sim.sphere_model) answers where it is sure, once an exact check of the
whole scene in the same context has vouched for the pairs that stand still; pybullet's check of
the whole scene answers everywhere else, so every answer is the one pybullet alone would give.
Every check is counted in the world's work: `collision_checks` (all), `collision_checks_fast`
(answered by the model).
"""

from __future__ import annotations

import time

import numpy as np

from foldenv.model.kinematics import arm_kinematics
from foldenv.model.task import load_task
from foldenv.sim.sphere_model import CLEAR, HIT, Context, sphere_model
from foldenv.sim.world import World
from planners.ik import solve_ik
from planners.serial_chain import tool_pose


class StateChecks:
    """State checks in one World, for the arm that moves while the rest of the scene stands."""

    def __init__(self, world: World, grasps: dict):
        self.world = world
        self.work = world.work
        self.grasps = grasps
        self.robot = world.robot_model
        # None where the scene has shapes the model cannot fit: then every state goes to pybullet.
        self.spheres = sphere_model(world)
        self._contexts: dict = {}
        self._bodies = world.body_count()  # the bodies the model knows: with any other, pybullet answers

    def _modelled(self) -> bool:
        return self.spheres is not None and self.world.body_count() == self._bodies

    def context(self, arm: str) -> Context | None:
        """The sphere model's context for `arm` moving in the world as it stands now (cached)."""
        if not self._modelled():
            return None
        w = self.world
        robot_q = w.get_robot()
        slot = self.robot.slot(arm)
        held = {a: (self.grasps[h].link if h in self.grasps else h) for a, h in w.grasped.items()}
        pads = frozenset((pad, link) for a, link in held.items() for pad in self.robot.arm(a).gripper.pad_links)
        others = tuple(sorted((a, v) for a, v in w.fingers.items() if a != arm))  # its own are a check's
        key = (arm, robot_q[:slot.start] + robot_q[slot.stop:], w.get_object(), others, pads)
        ctx = self._contexts.get(key)
        if ctx is None:
            if len(self._contexts) >= 512:
                self._contexts.clear()
            ctx = self._contexts[key] = self.spheres.context(arm, robot_q, w.get_object(), dict(w.fingers), pads)
        ctx.finger = w.fingers[arm]
        return ctx

    def _fast(self, free: bool) -> bool:
        self.work["collision_checks"] += 1
        self.work["collision_checks_fast"] += 1
        return free

    def free(self, ctx: Context | None, arm: str, q, margin: float = 0.0) -> bool:
        """No collision with `arm` at q (the other arms, the object and the fingers as in the context)."""
        if ctx is not None:
            v = ctx.check(q, margin)
            if v == HIT or (v == CLEAR and margin <= ctx.static_margin):
                return self._fast(v == CLEAR)
        return self.collision(ctx, arm, q, margin, sure=False) is None

    def collision(self, ctx: Context | None, arm: str, q, margin: float = 0.0, finger: float | None = None,
                  sure: bool = True) -> str | None:
        """What `arm` at q (its gripper at `finger`, default as it is) hits, in pybullet's words, or None.

        A state the model is sure is clear costs no pybullet call; any other is pybullet's whole
        scene check (so a collision is always named), which vouches for the context when clear."""
        if sure and ctx is not None and margin <= ctx.static_margin and ctx.check(q, margin, finger) == CLEAR:
            self._fast(True)
            return None
        if finger is not None:
            self.world.set_fingers(arm, finger)
        self.world.set_arm(arm, q)
        reason = self.world.collision(margin=margin)
        if reason is None and ctx is not None:
            ctx.static_margin = max(ctx.static_margin, margin)  # the standing pairs are clear at this margin
        return reason

    def scene_collision(self, held: dict[str, str], robot_q, object_q) -> str | None:
        """What the world state (robot_q, the object at object_q, `held`: arm -> grasp id) hits,
        in pybullet's words, or None: the whole scene at margin 0, as World.collision after
        placing it. The sphere model answers CLEAR for the holding arms and the object moving
        together (a fold's waypoint); anything else is pybullet's check, which is left placed."""
        ctx = self._scene_context(held, robot_q, object_q)
        if ctx is not None and ctx.static_margin >= 0.0:
            row = [x for arm in ctx.arms for x in (*self.robot.arm_q(robot_q, arm), ctx.fingers[arm])]
            if ctx.check(np.array(row + list(object_q), float), 0.0) == CLEAR:
                self._fast(True)
                return None
        w = self.world
        w.set_object(object_q)
        w.set_robot(robot_q)
        w.set_grasped(held)
        reason = w.collision()
        if reason is None and ctx is not None:
            ctx.static_margin = max(ctx.static_margin, 0.0)
        return reason

    def _scene_context(self, held: dict[str, str], robot_q, object_q) -> Context | None:
        """The context of the holding arms and the object moving (cached per stance and the
        standing arms' joints)."""
        if not held or not self._modelled():
            return None
        w, rm = self.world, self.robot
        arms = tuple(a for a in rm.arm_names if a in held)
        fingers = {a: w.holding_angle(a, held.get(a)) for a in rm.arm_names}
        standing = tuple(v for a in rm.arm_names if a not in held for v in rm.arm_q(robot_q, a))
        key = ("scene", tuple(sorted(held.items())), standing)
        ctx = self._contexts.get(key)
        if ctx is None:
            if len(self._contexts) >= 512:
                self._contexts.clear()
            pads = frozenset((pad, self.grasps[g].link) for a, g in held.items() for pad in rm.arm(a).gripper.pad_links)
            ctx = self._contexts[key] = self.spheres.context(arms, robot_q, object_q, fingers, pads, object_moves=True)
            ctx.fingers = fingers
        return ctx

    def sure_many(self, ctx: Context | None, Q: np.ndarray, margin: float) -> np.ndarray:
        """The model's sure answers for rows of Q: 1 free, 0 collides, -1 not sure (or not vouched)."""
        if ctx is None or margin > ctx.static_margin:
            return np.full(len(Q), -1)
        v = ctx.check_many(Q, margin)
        return np.where(v == CLEAR, 1, np.where(v == HIT, 0, -1))


def warm_up() -> float:
    """Compile the planner's numba kernels (sphere model, arm chains) into numba's on-disk cache by
    running each once on the default task; returns the seconds it took. Without it the first
    planning process on a machine spends about 20 s compiling (`make setup` runs this)."""
    t = time.perf_counter()
    task = load_task()
    world = World(task.scene)
    try:
        checks = StateChecks(world, task.scene.grasps)
        arm = world.robot_model.arm_names[0]
        k = world.robot_model.arm(arm)
        world.set_object(task.start)
        ctx = checks.context(arm)
        q = np.array(k.home, float)
        if ctx is not None:
            ctx.check(q, 0.0)
            ctx.check_many(np.stack([q, q]), 0.0)
        chain = arm_kinematics(world.robot_model, arm, task.scene.robot)
        solve_ik(chain, chain.base @ tool_pose(chain.chain, q), q, np.random.default_rng(0))
    finally:
        world.close()
    return time.perf_counter() - t
