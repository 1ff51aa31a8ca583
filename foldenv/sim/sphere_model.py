"""A collision model made for checking many states fast: links as spheres, the object as boxes.

Every collision element of the robot's URDF (meshes as pybullet sees them: their convex hulls)
is fitted once with two sets of spheres: *outer* spheres whose union contains the hull, and
*inner* spheres inside it. The object's boxes stay boxes (the exact shape); its other
elements get spheres the same way. A state check with a moving arm then gives one of:

- CLEAR: every outer sphere of every pair that can collide is farther apart than the
  contact threshold plus CLEAR_PAD. The true shapes lie inside the outer spheres, so pybullet
  finds no contact either: this answer is conservative.
- HIT: an inner sphere penetrates beyond the threshold by HIT_PAD: the shapes overlap at
  least that much, so the state truly collides.
- UNSURE: neither; the caller asks the exact check (pybullet, the meshes' hulls).

Only pairs with a moving link are looked at: the rest of the scene does not move within a
`Context` and is vouched for by an exact check made in that context (see `Context`).
The pairs are a superset of pybullet's: every pair of robot links but the SRDF's disabled
pairs and parent/child links (pybullet's rule without URDF_USE_SELF_COLLISION_INCLUDE_PARENT),
the arm's links against the floor, every robot link against every object link.
Fitting: foldenv.sim.sphere_fit; kernels (numba, a few microseconds a state): foldenv.sim.sphere_kernels.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from foldenv.core.assets import erd_share
from foldenv.sim.sphere_fit import DOP_DIRECTIONS, Part, link_parts, motion, urdf_joints
from foldenv.sim.sphere_kernels import CLEAR, HIT, UNSURE, place_parts, verdicts
from foldenv.sim.world import PENETRATION_TOL

__all__ = ["CLEAR", "CLEAR_PAD", "HIT", "HIT_PAD", "UNSURE", "Context", "SphereModel", "sphere_model"]

CLEAR_PAD = 3e-3  # m added to the outer spheres: pybullet's 1 mm hull margin and a safety buffer
HIT_PAD = 2e-3  # m an inner sphere must penetrate beyond the threshold to be a certain collision


# The model ------------------------------------------------------------------------------
class SphereModel:
    """The robot and the object of one scene as parts for the kernels above.

    Part indices: the robot's links with collision shapes first, then the object's. Robot
    link frames are the URDF's (as pybullet's link frames are)."""

    def __init__(self, robot_model, robot_pose, scene_object, articulated):
        urdf = Path(robot_model.urdf)

        def resolve_robot(name: str) -> Path:
            if name.startswith("package://"):
                return erd_share() / name[len("package://"):]
            return urdf.parent / name

        def resolve_object(name: str) -> Path:
            base = scene_object.urdf_dir
            p = Path(name.replace("package://", ""))
            return p if p.is_absolute() else base / p

        self.robot_model = robot_model
        self.obj = articulated
        robot_parts = link_parts(robot_model.urdf_text, resolve_robot, boxes_exact=True)
        object_parts = link_parts(scene_object.urdf_text(), resolve_object, boxes_exact=True)
        self.robot_links = list(robot_parts)
        self.object_links = list(object_parts)
        parts = [robot_parts[n] for n in self.robot_links] + [object_parts[n] for n in self.object_links]
        self.n_robot = len(self.robot_links)
        self.index = {("robot", n): i for i, n in enumerate(self.robot_links)}
        self.index.update({("object", n): self.n_robot + i for i, n in enumerate(self.object_links)})
        self._arrays(parts)
        self.joints = urdf_joints(robot_model.urdf_text)
        self.child_joint = {j.child: j for j in self.joints}
        self.root = next(iter({j.parent for j in self.joints} - {j.child for j in self.joints}))
        self.base = robot_pose.transform()
        # Every robot link with a collision shape may touch every other but these.
        disabled = set(robot_model.disabled_pairs) | {frozenset((j.parent, j.child)) for j in self.joints}
        self.robot_pairs = [(a, b) for ia, a in enumerate(self.robot_links) for b in self.robot_links[ia + 1:]
                            if frozenset((a, b)) not in disabled]
        self.floor_links = [n for n in self.robot_links if n in robot_model.arm_links()]
        self._locked = robot_model.locked_values(robot_pose)

    def _arrays(self, parts: list[Part]) -> None:
        def stack(xs, shape):
            return np.vstack(xs).reshape(shape) if xs else np.zeros(shape)

        self.oc = stack([p.outer_c for p in parts], (-1, 3))
        self.orr = np.concatenate([p.outer_r for p in parts])
        self.os = np.cumsum([0] + [len(p.outer_r) for p in parts]).astype(np.int64)
        self.ic = stack([p.inner_c for p in parts], (-1, 3))
        self.irr = np.concatenate([p.inner_r for p in parts])
        self.is_ = np.cumsum([0] + [len(p.inner_r) for p in parts]).astype(np.int64)
        self.bT = stack([p.box_T for p in parts], (-1, 4, 4))
        self.bh = stack([p.box_h for p in parts], (-1, 3))
        self.bs = np.cumsum([0] + [len(p.box_h) for p in parts]).astype(np.int64)
        self.dop = np.array([p.dop for p in parts]).reshape(-1, len(DOP_DIRECTIONS))
        self.obb_T = np.array([p.obb_T for p in parts]).reshape(-1, 4, 4)
        self.obb_h = np.array([p.obb_h for p in parts]).reshape(-1, 3)
        self.planes = np.vstack([p.planes for p in parts]).reshape(-1, 4)
        self.hs = np.cumsum([0] + [len(p.planes) for p in parts]).astype(np.int64)
        self.solid = np.array([p.solid for p in parts], bool)
        bounds = [p.bound() for p in parts]
        self.bound_c = np.array([b[0] for b in bounds]).reshape(-1, 3)
        self.bound_r = np.array([b[1] for b in bounds])
        self.n_parts = len(parts)

    def robot_link_poses(self, values: dict[str, float]) -> dict[str, np.ndarray]:
        """World pose of every robot link for joint values by name (others at 0)."""
        poses = {self.root: self.base}
        pending = list(self.joints)
        while pending:  # URDF joints need not be listed parent first
            rest = []
            for j in pending:
                if j.parent in poses:
                    poses[j.child] = poses[j.parent] @ j.origin @ motion(j, values.get(j.name, 0.0))
                else:
                    rest.append(j)
            if len(rest) == len(pending):
                break
            pending = rest
        return poses

    def context(self, arm: str, robot_q, object_q, fingers: dict[str, float], pads_on: frozenset[tuple[str, str]]):
        return Context(self, arm, robot_q, object_q, fingers, pads_on)


class Context:
    """One arm moves, everything else stands: the fixed parts' poses and the pairs to check.

    `check(q, margin)` answers CLEAR, HIT or UNSURE for the pairs with a moving link. The pairs
    without one are the same in every state of the context; `static_margin` is the largest margin
    at which an exact check in this context found the whole scene clear, which vouches for them.
    """

    def __init__(self, model: SphereModel, arm: str, robot_q, object_q, fingers, pads_on):
        rm = model.robot_model
        spec = rm.arm(arm)
        values = dict(model._locked)
        for a in rm.arm_names:
            for name, v in zip(rm.arm(a).joints, rm.arm_q(robot_q, a)):
                values[name] = float(v)
            for name, m, o in rm.arm(a).gripper.linkage():
                values[name] = m * fingers[a] + o
        link_pose = model.robot_link_poses(values)
        poses = np.zeros((model.n_parts + 1, 4, 4))
        for i, n in enumerate(model.robot_links):
            poses[i] = link_pose[n]
        obj = model.obj.link_poses(object_q)
        for i, n in enumerate(model.object_links):
            poses[model.n_robot + i] = obj[n]
        moving = [n for n in spec.links]
        moving_set = set(moving)
        # The moving links in topological order, with the joint that carries each.
        order = []
        frontier = [j for j in model.joints if j.child in moving_set and j.parent not in moving_set]
        children = {}
        for j in model.joints:
            children.setdefault(j.parent, []).append(j)
        while frontier:
            j = frontier.pop(0)
            order.append(j)
            frontier += [c for c in children.get(j.child, []) if c.child in moving_set]
        # Links that carry no shape and hold none further out need no pose.
        shaped = {n for n in moving_set if ("robot", n) in model.index}
        needed = set()
        for j in reversed(order):
            if j.child in shaped or any(c.child in needed for c in children.get(j.child, [])):
                needed.add(j.child)
        order = [j for j in order if j.child in needed]
        arm_index = {name: k for k, name in enumerate(spec.joints)}
        # Poses of links that have no collision shape (and fixed parents) get their own slots.
        extra = {}
        slot = {}
        fingers_of = {name: (m, o) for name, m, o in spec.gripper.linkage()}
        mov_part, mov_parent, mov_origin, mov_rev, mov_axis, mov_qi, mov_scale, mov_offset = [], [], [], [], [], [], [], []
        for k, j in enumerate(order):
            if ("robot", j.child) in model.index:
                part = model.index[("robot", j.child)]
            else:
                part = model.n_parts + len(extra)
                extra[j.child] = part
            slot[j.child] = k
            if j.parent in slot:
                mov_parent.append(slot[j.parent])
            else:
                fixed = model.index.get(("robot", j.parent))
                if fixed is None:
                    fixed = model.n_parts + len(extra)
                    extra[j.parent] = fixed
                mov_parent.append(-1 - fixed)
            mov_part.append(part)
            scale, offset = fingers_of.get(j.name, (1.0, 0.0))
            if j.name in arm_index or j.name in fingers_of:  # the arm's joints, then its finger value
                mov_origin.append(j.origin)
                mov_qi.append(arm_index.get(j.name, spec.dof))
            else:  # a fixed joint, or one no state changes
                mov_origin.append(j.origin @ motion(j, values.get(j.name, 0.0)))
                mov_qi.append(-1)
            mov_scale.append(scale)
            mov_offset.append(offset)
            mov_rev.append(j.type in ("revolute", "continuous"))
            mov_axis.append(j.axis)
        all_poses = np.zeros((model.n_parts + len(extra), 4, 4))
        all_poses[:model.n_parts] = poses[:model.n_parts]
        for name, i in extra.items():
            all_poses[i] = link_pose[name]
        self.poses = all_poses
        self.mov = (np.array(mov_part, np.int64), np.array(mov_parent, np.int64), np.array(mov_origin).reshape(-1, 4, 4),
                    np.array(mov_rev, bool), np.array(mov_axis, float).reshape(-1, 3), np.array(mov_qi, np.int64),
                    np.array(mov_scale, float), np.array(mov_offset, float))
        self.finger = float(fingers[arm])  # the moving gripper's value where a check gives none
        robot_moving = {model.index[("robot", n)] for n in moving if ("robot", n) in model.index}
        pairs = []
        for a, b in model.robot_pairs:
            ia, ib = model.index[("robot", a)], model.index[("robot", b)]
            if ia in robot_moving or ib in robot_moving:
                pairs.append((ia, ib, 0) if ia in robot_moving else (ib, ia, 0))
        for n in model.robot_links:
            ia = model.index[("robot", n)]
            if ia not in robot_moving:
                continue
            for o in model.object_links:
                pairs.append((ia, model.index[("object", o)], 1 if (n, o) in pads_on else 0))
            if n in model.floor_links:
                pairs.append((ia, ia, 2))
        self.pairs = np.array(pairs, np.int64).reshape(-1, 3)
        self.model = model
        P = model.n_parts
        self.fixed = np.ones(P, bool)
        self.fixed[list(robot_moving)] = False
        self.oc, self.ic = np.empty_like(model.oc), np.empty_like(model.ic)
        self.bT, self.bc = np.empty_like(model.bT), np.empty_like(model.bound_c)
        place_parts(all_poses, np.arange(P), model.oc, model.os, model.ic, model.is_, model.bT, model.bs,
                    model.bound_c, self.oc, self.ic, self.bT, self.bc)
        self.obbT = np.einsum("pij,pjk->pik", all_poses[:P], model.obb_T)
        # Each part's world box (around its oriented box): the broad phase's.
        spread = np.abs(self.obbT[:, :3, :3]) @ model.obb_h[:, :, None]
        self.aabb_lo = self.obbT[:, :3, 3] - spread[:, :, 0]
        self.aabb_hi = self.obbT[:, :3, 3] + spread[:, :, 0]
        # The hull planes in the world: n' = R n, d' = d - n'.t
        owner = np.repeat(np.arange(P), np.diff(model.hs))
        Rw, tw = all_poses[owner, :3, :3], all_poses[owner, :3, 3]
        nw = np.einsum("kij,kj->ki", Rw, model.planes[:, :3])
        self.hull = np.hstack([nw, (model.planes[:, 3] - np.einsum("ki,ki->k", nw, tw))[:, None]])
        self._out = np.empty(1, np.int64)
        R, t = all_poses[:P, :3, :3], all_poses[:P, :3, 3]
        self.dop_n = np.einsum("pij,kj->pki", R, DOP_DIRECTIONS)  # the planes' normals in the world
        self.dop_o = model.dop + np.einsum("pki,pi->pk", self.dop_n, t)
        self.static_margin = -np.inf  # the largest margin at which an exact check here found all clear

    def check(self, q, margin: float, finger: float | None = None) -> int:
        """The verdict for the moving arm at q, its gripper at `finger` (default: the context's)."""
        out = self._out
        self.check_many(np.asarray(q, float)[None], margin, out, finger)
        return int(out[0])

    def check_many(self, Q: np.ndarray, margin: float, out: np.ndarray | None = None,
                   finger: float | None = None) -> np.ndarray:
        """Verdicts for many arm configurations (rows of Q) in one call."""
        m = self.model
        out = np.empty(len(Q), np.int64) if out is None else out
        Q = np.hstack([np.asarray(Q, float), np.full((len(Q), 1), self.finger if finger is None else finger)])
        verdicts(Q, self.poses, *self.mov, m.oc, m.orr, m.os, m.ic, m.irr, m.is_, m.bT, m.bh, m.bs,
                 m.bound_c, m.bound_r, self.oc, self.ic, self.bT, self.bc, self.pairs,
                 margin - PENETRATION_TOL, -PENETRATION_TOL, CLEAR_PAD, HIT_PAD, self.dop_n, self.dop_o,
                 self.fixed, m.obb_T, m.obb_h, self.obbT, self.aabb_lo, self.aabb_hi, self.hull, m.hs, m.solid, out)
        return out



_MODELS: dict = {}


def sphere_model(world) -> SphereModel | None:
    """The sphere model of a World's scene, built once per robot, placement and object."""
    scene = world.scene
    key = (str(world.robot_model.file), scene.robot, scene.object.urdf_text(), scene.object.urdf_dir)
    if key not in _MODELS:
        try:
            _MODELS[key] = SphereModel(world.robot_model, scene.robot, scene.object, world.obj)
        except (ValueError, OSError, ImportError) as exc:  # a shape it cannot fit or read: pybullet checks all
            warnings.warn(f"sphere collision model unavailable ({exc}); checking states with pybullet only",
                          stacklevel=2)
            _MODELS[key] = None
    return _MODELS[key]
