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
from foldenv.sim.sphere_kernels import CLEAR, HIT, UNSURE, moving_poses, place_parts, verdicts
from foldenv.sim.world import PENETRATION_TOL

__all__ = ["CLEAR", "CLEAR_PAD", "EXACT_HIT_PAD", "EXACT_PAD", "HIT", "HIT_PAD", "UNSURE", "Context", "SphereModel", "sphere_model"]

CLEAR_PAD = 3e-3  # m added to the outer spheres: pybullet's 1 mm hull margin and a safety buffer
EXACT_PAD = 0.25e-3  # m beyond the threshold the convex pieces must be apart: pybullet's rounding
# m within the threshold the pieces must come for a certain collision: pybullet's distances run up
# to 0.7 mm above the pieces' (measured), never more than 4 um below.
EXACT_HIT_PAD = 1e-3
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
        self.obj_urdf = scene_object.urdf_text()
        self.obj_may_touch = {frozenset(pair) for pair in articulated.may_touch}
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
        self.joint_order = _parents_first(self.root, self.joints)
        self._chain = _chain_arrays(self.joint_order)
        self._structures: dict = {}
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
        # The exact stage's convex pieces (foldenv.sim.convex_distance), in their links' frames.
        pieces = [pc for p in parts for pc in p.pieces]
        self.pp = np.cumsum([0] + [len(p.pieces) for p in parts]).astype(np.int64)
        self.pv = stack([pc.verts for pc in pieces], (-1, 3))
        self.pvs = np.cumsum([0] + [len(pc.verts) for pc in pieces]).astype(np.int64)
        self.prad = np.array([pc.radius for pc in pieces], float)
        self.pax = stack([pc.axes for pc in pieces], (-1, 3))
        self.paxs = np.cumsum([0] + [len(pc.axes) for pc in pieces]).astype(np.int64)

    def robot_link_poses(self, values: dict[str, float]) -> dict[str, np.ndarray]:
        """World pose of every robot link for joint values by name (others at 0), compiled: a
        context needs them all."""
        order = self.joint_order
        poses = np.empty((len(order) + 1, 4, 4))
        poses[0] = self.base
        moving_poses(poses, *self._chain, np.array([values.get(j.name, 0.0) for j in order], float))
        out = {j.child: poses[k + 1] for k, j in enumerate(order)}
        out[self.root] = poses[0]
        return out

    def structure(self, arms: tuple[str, ...], pads_on: frozenset, object_moves: bool) -> _Structure:
        """What a Context of these moving arms (and object) shares whatever the joint values:
        its moving chain, state row layout and pairs (built once per arms, pads and object)."""
        key = (arms, pads_on, object_moves)
        st = self._structures.get(key)
        if st is None:
            if len(self._structures) >= 256:
                self._structures.clear()
            st = self._structures[key] = _Structure(self, arms, pads_on, object_moves)
        return st

    def context(self, arms, robot_q, object_q, fingers: dict[str, float], pads_on: frozenset[tuple[str, str]],
                object_moves: bool = False):
        return Context(self, arms, robot_q, object_q, fingers, pads_on, object_moves)


def _chain_arrays(order: list) -> tuple:
    """moving_poses' arrays for joints in parents-first order: joint k places pose slot k + 1
    from its parent's slot (slot 0, the root, is given), at value k of a state."""
    slot = {j.child: k for k, j in enumerate(order)}
    n = len(order)
    part = np.arange(1, n + 1, dtype=np.int64)
    parent = np.array([slot[j.parent] if j.parent in slot else -1 for j in order], np.int64)
    moves = [j.type in ("revolute", "continuous", "prismatic") for j in order]
    return (part, parent, np.array([j.origin for j in order], float).reshape(-1, 4, 4),
            np.array([j.type in ("revolute", "continuous") for j in order], bool),
            np.array([j.axis for j in order], float).reshape(-1, 3),
            np.array([k if m else -1 for k, m in enumerate(moves)], np.int64), np.ones(n), np.zeros(n))


def _parents_first(root: str, joints) -> list:
    """The joints reachable from the root link, parents first (URDF joints need not be)."""
    known, order, pending = {root}, [], list(joints)
    while pending:
        rest = []
        for j in pending:
            if j.parent in known:
                order.append(j)
                known.add(j.child)
            else:
                rest.append(j)
        if len(rest) == len(pending):
            break
        pending = rest
    return order


def _moving_order(joints, moving_set):
    """The joints that carry the moving links, parents first, and each link's child joints."""
    children: dict[str, list] = {}
    for j in joints:
        children.setdefault(j.parent, []).append(j)
    order = []
    frontier = [j for j in joints if j.child in moving_set and j.parent not in moving_set]
    while frontier:
        j = frontier.pop(0)
        order.append(j)
        frontier += [c for c in children.get(j.child, []) if c.child in moving_set]
    return order, children


class _Structure:
    """The part of a Context that depends on which parts move, not on where they are."""

    def __init__(self, model: SphereModel, arms: tuple[str, ...], pads_on: frozenset, object_moves: bool):
        rm = model.robot_model
        values = model._locked  # joints no state sets keep these (or 0)
        # Where each moving joint reads its value in a state's row, with its scale and offset.
        column: dict[str, tuple[int, float, float]] = {}
        width = 0
        for a in arms:
            spec = rm.arm(a)
            for k, name in enumerate(spec.joints):
                column[name] = (width + k, 1.0, 0.0)
            for name, m, o in spec.gripper.linkage():
                column[name] = (width + spec.dof, m, o)
            width += spec.dof + 1
        moving = {n for a in arms for n in rm.arm(a).links}
        chains = [(model.joints, "robot", moving)]
        if object_moves:
            ojoints = urdf_joints(model.obj_urdf)
            for k, name in enumerate(model.obj.joint_names):
                column[name] = (width + k, 1.0, 0.0)
            width += len(model.obj.joint_names)
            chains.append((ojoints, "object", {j.child for j in ojoints}))
        self.width = width
        extra: dict[tuple[str, str], int] = {}  # slots for the poses of links without a shape
        n_slots = model.n_parts
        mov = [[] for _ in range(8)]
        for joints, body, moving_set in chains:
            order, children = _moving_order(joints, moving_set)
            shaped = {n for n in moving_set if (body, n) in model.index}
            needed = set()
            for j in reversed(order):  # links that carry no shape and hold none further out need no pose
                if j.child in shaped or any(c.child in needed for c in children.get(j.child, [])):
                    needed.add(j.child)
            slot = {}
            for j in [j for j in order if j.child in needed]:
                part = model.index.get((body, j.child))
                if part is None:
                    part = extra.setdefault((body, j.child), n_slots + len(extra))
                slot[j.child] = len(mov[0])
                if j.parent in slot:
                    parent = slot[j.parent]
                else:
                    fixed = model.index.get((body, j.parent))
                    if fixed is None:
                        fixed = extra.setdefault((body, j.parent), n_slots + len(extra))
                    parent = -1 - fixed
                col = column.get(j.name)
                mov[0].append(part)
                mov[1].append(parent)
                if col is not None:  # a joint a state sets
                    mov[2].append(j.origin)
                    mov[5].append(col[0])
                else:  # a fixed joint, or one no state changes
                    mov[2].append(j.origin @ motion(j, values.get(j.name, 0.0)))
                    mov[5].append(-1)
                mov[3].append(j.type in ("revolute", "continuous"))
                mov[4].append(j.axis)
                mov[6].append(col[1] if col else 1.0)
                mov[7].append(col[2] if col else 0.0)
        self.mov = (np.array(mov[0], np.int64), np.array(mov[1], np.int64), np.array(mov[2]).reshape(-1, 4, 4),
                    np.array(mov[3], bool), np.array(mov[4], float).reshape(-1, 3), np.array(mov[5], np.int64),
                    np.array(mov[6], float), np.array(mov[7], float))
        robot_moving = {model.index[("robot", n)] for n in moving if ("robot", n) in model.index}
        object_moving = ({model.index[("object", n)] for n in model.object_links if n != model.obj.base_link}
                         if object_moves else set())
        pairs = []
        for a, b in model.robot_pairs:
            ia, ib = model.index[("robot", a)], model.index[("robot", b)]
            if ia in robot_moving or ib in robot_moving:
                pairs.append((ia, ib, 0) if ia in robot_moving else (ib, ia, 0))
        for n in model.robot_links:
            ia = model.index[("robot", n)]
            for o in model.object_links:
                io = model.index[("object", o)]
                if ia in robot_moving:
                    pairs.append((ia, io, 1 if (n, o) in pads_on else 0))
                elif io in object_moving:  # the standing body against a moving link of the object
                    pairs.append((io, ia, 0))
            if ia in robot_moving and n in model.floor_links:
                pairs.append((ia, ia, 2))
        if object_moves:  # the object's own contacts: its links with each other and the floor
            olinks = model.object_links
            for i, a in enumerate(olinks):
                ia = model.index[("object", a)]
                for b in olinks[i + 1:]:
                    ib = model.index[("object", b)]
                    if frozenset((a, b)) in model.obj_may_touch or not ({ia, ib} & object_moving):
                        continue
                    pairs.append((ia, ib, 1) if ia in object_moving else (ib, ia, 1))
                if ia in object_moving and a in model.obj.on_floor:
                    pairs.append((ia, ia, 3))
        self.pairs = np.array(pairs, np.int64).reshape(-1, 3)
        self.fixed = np.ones(model.n_parts, bool)
        self.fixed[list(robot_moving | object_moving)] = False
        self.n_slots = n_slots + len(extra)
        self.extra = extra


class Context:
    """Some parts move, the rest stands: the standing parts' poses and the pairs to check.

    A free-arm context moves one arm (`arms=(arm,)`); a fold's moves every holding arm and the
    object's links but its root (`object_moves`). A state is one row: each moving arm's joints
    then its finger value, in `arms` order, then (if the object moves) the object's joint values.
    `check(q, margin)` answers CLEAR, HIT or UNSURE for the pairs with a moving part. The pairs
    without one are the same in every state of the context; `static_margin` is the largest margin
    at which an exact check in this context found the whole scene clear, which vouches for them.
    """

    def __init__(self, model: SphereModel, arms, robot_q, object_q, fingers, pads_on, object_moves: bool = False):
        rm = model.robot_model
        arms = (arms,) if isinstance(arms, str) else tuple(arms)
        values = dict(model._locked)
        for a in rm.arm_names:
            for name, v in zip(rm.arm(a).joints, rm.arm_q(robot_q, a)):
                values[name] = float(v)
            for name, m, o in rm.arm(a).gripper.linkage():
                values[name] = m * fingers[a] + o
        link_pose = model.robot_link_poses(values)
        obj = model.obj.link_poses(object_q)
        st = model.structure(arms, pads_on, object_moves)
        all_poses = np.zeros((st.n_slots, 4, 4))
        for i, n in enumerate(model.robot_links):
            all_poses[i] = link_pose[n]
        for i, n in enumerate(model.object_links):
            all_poses[model.n_robot + i] = obj[n]
        for (body, name), i in st.extra.items():
            all_poses[i] = (link_pose if body == "robot" else obj)[name]
        self.poses = all_poses
        self.width, self.mov, self.pairs, self.fixed = st.width, st.mov, st.pairs, st.fixed
        self.arms = arms
        self.finger = float(fingers[arms[0]])  # a one-arm context's gripper value where a check gives none
        self.model = model
        P = model.n_parts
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
        self._row = np.empty((1, self.width))
        R, t = all_poses[:P, :3, :3], all_poses[:P, :3, 3]
        self.dop_n = np.einsum("pij,kj->pki", R, DOP_DIRECTIONS)  # the planes' normals in the world
        self.dop_o = model.dop + np.einsum("pki,pi->pk", self.dop_n, t)
        self.exact = (self.poses, model.pp, model.pv, model.pvs, model.prad, model.pax, model.paxs)
        self.static_margin = -np.inf  # the largest margin at which an exact check here found all clear
        # The kernel's arguments but the states and the margin, gathered once (a check is microseconds).
        m = model
        self._head = (self.poses, *self.mov, m.oc, m.orr, m.os, m.ic, m.irr, m.is_, m.bT, m.bh, m.bs,
                      m.bound_c, m.bound_r, self.oc, self.ic, self.bT, self.bc, self.pairs)
        self._tail = (-PENETRATION_TOL, CLEAR_PAD, HIT_PAD, self.dop_n, self.dop_o, self.fixed, m.obb_T, m.obb_h,
                      self.obbT, self.aabb_lo, self.aabb_hi, self.hull, m.hs, m.solid, self.exact, EXACT_PAD,
                      EXACT_HIT_PAD)

    def check(self, q, margin: float, finger: float | None = None) -> int:
        """The verdict for one state (a row of `check_many`)."""
        row = self._row
        n = len(q)
        row[0, :n] = q
        if n < self.width:  # a one-arm context's joints alone: its gripper as given or the context's
            row[0, n] = self.finger if finger is None else finger
        self._verdicts(row, margin, self._out)
        return int(self._out[0])

    def check_many(self, Q: np.ndarray, margin: float, out: np.ndarray | None = None,
                   finger: float | None = None) -> np.ndarray:
        """Verdicts for many states in one call: rows of Q, each a row as the class says, or for a
        one-arm context the arm's joints alone (its gripper at `finger`, default the context's)."""
        out = np.empty(len(Q), np.int64) if out is None else out
        Q = np.asarray(Q, float)
        if Q.shape[1] == self.width - 1 and len(self.arms) == 1:
            Q = np.hstack([Q, np.full((len(Q), 1), self.finger if finger is None else finger)])
        self._verdicts(Q, margin, out)
        return out

    def _verdicts(self, Q: np.ndarray, margin: float, out: np.ndarray) -> None:
        verdicts(Q, *self._head, margin - PENETRATION_TOL, *self._tail, out)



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
