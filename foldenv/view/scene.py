"""pybullet's bodies drawn into a viser scene: a node per link, the meshes pybullet loaded under it.

No second kinematics: the meshes are the ones pybullet loaded from the robot's and the object's
URDFs (`getVisualShapeData`, package:// paths already resolved by foldenv.sim.visuals), each
placed at its link's frame as pybullet computes it. `server` is a `viser.ViserServer` (only its
`scene` is used here).
"""

from __future__ import annotations

import re

import numpy as np

from foldenv.core.bullet import pybullet as p
from foldenv.core.transforms import bullet_pose, quaternion_from_rotation
from foldenv.graph.grasp_validity import world_view_yaw
from foldenv.sim.world import World

GRASP_AXES = 0.035  # m: a candidate grasp's frame
HELD_AXES = 0.09  # m: a held grasp's frame
GREEN = (30, 190, 50)
RED = (215, 30, 30)


def node_name(name: str) -> str:
    """A link or grasp name as one segment of a viser scene path."""
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name)


def place(node, T: np.ndarray) -> None:
    """Put a viser scene node at a 4x4 world pose."""
    node.position = T[:3, 3]
    node.wxyz = quaternion_from_rotation(T[:3, :3])


def visual_mesh(shape) -> tuple[np.ndarray, np.ndarray] | None:
    """Vertices and faces of one pybullet visual shape (getVisualShapeData's row), in its link's
    frame; None for what cannot be drawn (a plane, a mesh file trimesh cannot read)."""
    import trimesh  # slow to import: only when a scene is drawn

    kind, dims, file = shape[2], shape[3], shape[4].decode(errors="replace")
    if kind == p.GEOM_MESH:
        try:
            mesh = trimesh.load(file, force="mesh")
        except Exception:  # any mesh format trimesh cannot read: the link goes undrawn
            return None
        v = np.asarray(mesh.vertices, float) * np.asarray(dims, float)
    elif kind == p.GEOM_BOX:
        mesh = trimesh.creation.box(extents=dims)
        v = np.asarray(mesh.vertices, float)
    elif kind == p.GEOM_SPHERE:
        mesh = trimesh.creation.icosphere(2, radius=dims[0])
        v = np.asarray(mesh.vertices, float)
    elif kind == p.GEOM_CYLINDER:
        mesh = trimesh.creation.cylinder(radius=dims[1], height=dims[0])
        v = np.asarray(mesh.vertices, float)
    elif kind == p.GEOM_CAPSULE:
        mesh = trimesh.creation.capsule(height=dims[0], radius=dims[1])
        v = np.asarray(mesh.vertices, float)
    else:
        return None
    if len(mesh.faces) == 0:
        return None
    L = bullet_pose(shape[5], shape[6])  # the visual's frame in its link's URDF frame
    return v @ L[:3, :3].T + L[:3, 3], np.asarray(mesh.faces, np.int32)


class SceneDrawing:
    """The world's robot and object in a viser scene: a node per link, its visual meshes under it."""

    def __init__(self, world: World, server):
        self.world, self.server = world, server
        self.skipped: list[str] = []  # the visuals that could not be drawn, for the command line to say
        self.robot_nodes: dict[int, object] = {}  # robot link index -> node
        self.object_nodes: dict[str, object] = {}  # object link name -> node
        for body, names, prefix in ((world.robot, world.robot_link_name, "/robot"),
                                    (world.object_body, world.object_link_name, "/object")):
            is_robot = body == world.robot
            nodes = self.robot_nodes if is_robot else self.object_nodes
            for k, shape in enumerate(p.getVisualShapeData(body, physicsClientId=world.client)):
                link = shape[1]
                name = names.get(link, "base")
                key = link if is_robot else name
                if key not in nodes:
                    nodes[key] = server.scene.add_frame(f"{prefix}/{node_name(name)}", show_axes=False)
                drawn = visual_mesh(shape)
                if drawn is None:
                    self.skipped.append(f"{prefix[1:]} {name} ({shape[4].decode(errors='replace') or shape[2]})")
                    continue
                rgba = [float(x) for x in shape[7]]
                server.scene.add_mesh_simple(
                    f"{prefix}/{node_name(name)}/visual_{k}", drawn[0], drawn[1],
                    color=tuple(int(round(255 * x)) for x in rgba[:3]),
                    opacity=rgba[3] if rgba[3] < 1 else None)
        self._robot_links = sorted(i for i in self.robot_nodes if i >= 0)
        self._base = bullet_pose(world.scene.robot_base_position(), world.scene.robot_base_orientation())

    def update(self, base: np.ndarray | None = None) -> None:
        """Every drawn link where pybullet has it now; `base`: the robot's base pose (4x4) when it
        stands elsewhere than the scene's placement (a plan's drive)."""
        w = self.world
        if -1 in self.robot_nodes:  # the robot's base: where the scene placed its URDF frame, moved with the base
            moved = self._base if base is None else base @ np.linalg.inv(w.scene.robot.transform()) @ self._base
            place(self.robot_nodes[-1], moved)
        states = p.getLinkStates(w.robot, self._robot_links, computeForwardKinematics=True,
                                 physicsClientId=w.client) if self._robot_links else []
        for i, s in zip(self._robot_links, states):
            place(self.robot_nodes[i], bullet_pose(s[4], s[5]))
        for name, node in self.object_nodes.items():
            place(node, w.object_link_pose(name))


class GraspFrames:
    """Every grasp of the scene as a frame where the drawn object has it now; a held one larger and
    labelled with its gripper. `colours` (grasp id -> RGB): a sphere of that colour under each;
    `show_names(True)`: every grasp's name shown too."""

    def __init__(self, world: World, server, colours: dict[str, tuple[int, int, int]] | None = None):
        self.world, self.server = world, server
        self.grasps = world.scene.grasps
        self.names = False
        self.held: dict[str, str] = {}  # grasp id -> the arm holding it
        self.frames, self.held_frames, self.labels = {}, {}, {}
        for gid in self.grasps:
            n = f"/grasps/{node_name(gid)}"
            self.frames[gid] = server.scene.add_frame(n, axes_length=GRASP_AXES, axes_radius=0.0025,
                                                      origin_radius=0.006)
            if colours:
                server.scene.add_icosphere(f"{n}/validity", radius=0.02, color=colours[gid])
            self.held_frames[gid] = server.scene.add_frame(f"{n}/held", axes_length=HELD_AXES, axes_radius=0.006,
                                                           visible=False)
            self.labels[gid] = server.scene.add_label(f"{n}/label", gid, visible=False)

    def update(self, held: dict[str, str]) -> None:
        """Every frame on its link as the world has it now; `held`: arm -> grasp id."""
        self.held = {g: a for a, g in held.items()}
        for gid, g in self.grasps.items():
            place(self.frames[gid], self.world.object_link_pose(g.link) @ g.pose())
        self._labels()

    def show_names(self, on: bool) -> None:
        self.names = bool(on)
        self._labels()

    def _labels(self) -> None:
        for gid in self.grasps:
            arm = self.held.get(gid)
            self.held_frames[gid].visible = arm is not None
            text = gid if arm is None else f"{arm}: {gid}"
            if self.labels[gid].text != text:
                self.labels[gid].text = text
            visible = arm is not None or self.names
            if self.labels[gid].visible != visible:
                self.labels[gid].visible = visible


def camera(world: World) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Where the browser's camera starts (position, target): foldenv.graph.grasp_validity's view of
    the object, from across it, the robot beyond (pybullet's own view matrix, inverted)."""
    x, y = world.scene.object.pose[:2]
    target = (float(x), float(y), 0.42)
    view = np.array(p.computeViewMatrixFromYawPitchRoll(target, 1.7, world_view_yaw(world), -25.0, 0, 2,
                                                        physicsClientId=world.client)).reshape(4, 4).T
    eye = np.linalg.inv(view)[:3, 3]
    return tuple(float(v) for v in eye), target
