"""Fitting the sphere collision model: each link's collision shapes as spheres and planes.

Every collision element of a URDF link (meshes as pybullet sees them: their convex hulls;
boxes, cylinders, spheres) is fitted once: *outer* spheres whose union contains the hull
exactly (slab pieces of it, not samples), *inner* spheres inside it, and around all of a link's
shapes a 26-DOP, an oriented box and the hull's face planes. Boxes of an object stay boxes.
Used by foldenv.sim.sphere_model; the kernels that check states are foldenv.sim.sphere_kernels.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from foldenv.core.transforms import pose_matrix, rotation_about

_CYLINDER_SIDES = 16
# A 26-DOP: the polytope bounded by planes normal to these directions, each as far out as the
# link's shape reaches. It contains the shape, so the largest of a point's distances beyond
# its planes is a lower bound of the point's distance to the shape.
DOP_DIRECTIONS = np.array([d for d in np.ndindex(3, 3, 3) if d != (1, 1, 1)], float) - 1.0
DOP_DIRECTIONS /= np.linalg.norm(DOP_DIRECTIONS, axis=1, keepdims=True)


def _origin(el) -> np.ndarray:
    """The pose of an element's <origin> (identity without one)."""
    o = None if el is None else el.find("origin")
    if o is None:
        return np.eye(4)
    return pose_matrix([float(v) for v in o.get("xyz", "0 0 0").split()],
                       [float(v) for v in o.get("rpy", "0 0 0").split()])


def _stl_points(data: bytes) -> np.ndarray | None:
    """The vertices of an STL file (binary or ASCII), or None if it is neither."""
    if len(data) >= 84:
        n = int.from_bytes(data[80:84], "little")
        if len(data) == 84 + 50 * n:  # binary: 50 bytes a triangle
            rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                                count=n, offset=84)
            return rec["v"].reshape(-1, 3).astype(float)
    if data.lstrip()[:5].lower() == b"solid":
        words = data.split()
        pts = [words[i + 1:i + 4] for i, w in enumerate(words) if w == b"vertex"]
        return np.array(pts, float).reshape(-1, 3) if pts else None
    return None


@lru_cache(maxsize=256)
def _mesh_points(path: str, scale: tuple[float, float, float]) -> np.ndarray:
    pts = _stl_points(Path(path).read_bytes()) if path.lower().endswith(".stl") else None
    if pts is None:
        import trimesh  # other mesh formats (OBJ, DAE); slow to import, so only where needed

        pts = np.asarray(trimesh.load(path, force="mesh", process=False).vertices, float)
    return pts * np.asarray(scale)


def _clip(points: np.ndarray, axis: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """The vertices of hull(points) cut to lo <= x.axis <= hi (possibly with extra points
    inside it): the points within, and the crossings of the hull's edges with both planes."""
    if len(points) == 0:
        return points
    t = points @ axis
    try:
        simplices = ConvexHull(points).simplices
        pairs = {tuple(sorted((f[i], f[(i + 1) % len(f)]))) for f in simplices for i in range(len(f))}
    except (QhullError, ValueError):  # flat: every pair of points stands in for the edges
        pairs = {(i, j) for i in range(len(points)) for j in range(i + 1, len(points))}
    out = [points[(t >= lo) & (t <= hi)]]
    if pairs:
        ea, eb = np.array([e[0] for e in pairs]), np.array([e[1] for e in pairs])
        for plane in (lo, hi):
            ta, tb = t[ea], t[eb]
            cross = (ta - plane) * (tb - plane) < 0
            if cross.any():
                f = ((plane - ta[cross]) / (tb[cross] - ta[cross]))[:, None]
                out.append(points[ea[cross]] + f * (points[eb[cross]] - points[ea[cross]]))
    return np.vstack(out)


def _slab_spheres(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Outer spheres covering the convex hull of `points`, and inner spheres inside it.

    The hull is cut into slabs along its longest axis, each about half as thick as the hull
    is wide; each slab's piece of the hull is a convex polytope whose vertices (`_clip`) bound
    it, so the sphere around them covers the piece exactly, not by sampling. Each inner sphere
    is the largest ball at a piece's centre inside the hull.
    """
    points = np.unique(np.round(np.asarray(points, float), 9), axis=0)
    centre = points.mean(axis=0)
    try:
        hull = ConvexHull(points)
    except (QhullError, ValueError):  # flat or degenerate: one sphere around the points, no inner one
        r = float(np.linalg.norm(points - centre, axis=1).max())
        return centre[None], np.array([r]), np.zeros((0, 3)), np.zeros(0)
    verts = points[hull.vertices]
    _, _, axes = np.linalg.svd(verts - centre, full_matrices=False)  # rows: principal directions
    local = verts @ axes.T
    lo, hi = local.min(axis=0), local.max(axis=0)
    ext = hi - lo
    n = int(np.clip(math.ceil(ext[0] / (0.5 * max(ext[1], 1e-3))), 1, 16))
    cuts = np.linspace(lo[0], hi[0], n + 1)
    normals, offsets = hull.equations[:, :3], hull.equations[:, 3]  # inside: n.x + d <= 0
    outer_c, outer_r, inner_c, inner_r = [], [], [], []
    for a, b in zip(cuts, cuts[1:]):
        piece = _clip(verts, axes[0], a, b)
        if len(piece) == 0:
            continue
        pl = piece @ axes.T
        c = (0.5 * (pl.min(axis=0) + pl.max(axis=0))) @ axes
        outer_c.append(c)
        outer_r.append(float(np.linalg.norm(piece - c, axis=1).max()))
        depth = float(-(normals @ c + offsets).max())  # distance from c to the nearest hull face
        if depth > 1e-4:
            inner_c.append(c)
            inner_r.append(depth)
    return np.array(outer_c), np.array(outer_r), np.array(inner_c).reshape(-1, 3), np.array(inner_r)


# pybullet grows a mesh's convex hull by a collision margin: the distances it reports between two
# meshes are their hulls' less 2 mm, between a mesh and a box less 1 mm (measured on the PR2's
# links). The exact stage's pieces carry it as their radius, so their distances are pybullet's.
MESH_MARGIN = 1e-3
_MAX_AXES = 48  # face normals kept per piece for overlap_bound (any subset still bounds the depth)


@dataclass(frozen=True)
class Piece:
    """One convex collision shape of a link, in the link's frame: the hull of `verts` grown by
    `radius` contains the shape (equals it for meshes' hulls, boxes and spheres; a cylinder is
    its circumscribed prism), and `axes` are face normals to project on."""

    verts: np.ndarray  # (n, 3)
    radius: float
    axes: np.ndarray  # (k, 3), unit


def _hull_piece(points: np.ndarray) -> Piece:
    points = np.unique(np.round(np.asarray(points, float), 9), axis=0)
    try:
        hull = ConvexHull(points)
    except (QhullError, ValueError):  # flat: every point, no face normals of its own
        return Piece(points, MESH_MARGIN, np.zeros((0, 3)))
    normals = np.unique(np.round(hull.equations[:, :3], 6), axis=0)
    if len(normals) > _MAX_AXES:  # the largest faces' normals carry the tightest bounds; keep an even spread
        normals = normals[np.linspace(0, len(normals) - 1, _MAX_AXES).astype(int)]
    return Piece(points[hull.vertices], MESH_MARGIN, normals / np.linalg.norm(normals, axis=1, keepdims=True))


def _box_piece(T: np.ndarray, h: np.ndarray) -> Piece:
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float) * h
    return Piece(corners @ T[:3, :3].T + T[:3, 3], 0.0, T[:3, :3].T.copy())


@dataclass
class Part:
    """One link's collision shapes in its link frame: outer and inner spheres, and boxes
    (centre, rotation, half extents) that are exact."""

    outer_c: np.ndarray
    outer_r: np.ndarray
    inner_c: np.ndarray
    inner_r: np.ndarray
    box_T: np.ndarray  # (k, 4, 4)
    box_h: np.ndarray  # (k, 3)
    dop: np.ndarray  # (len(DOP_DIRECTIONS),): the shapes' extent along each direction (inf: none)
    obb_T: np.ndarray  # 4x4: an oriented box holding every shape of the link (its frame in the link's)
    obb_h: np.ndarray  # its half extents
    planes: np.ndarray  # (k, 4): the faces n.x + d <= 0 of the convex hull of all the link's shapes
    solid: bool  # the hull is the link's one shape (a point inside it is inside the shape)
    pieces: list = field(default_factory=list)  # Piece per shape: the exact stage's (convex_distance)

    def bound(self) -> tuple[np.ndarray, float]:
        """A sphere around everything (centre in the link frame, radius)."""
        pts = [self.outer_c] + [T[None, :3, 3] for T in self.box_T]
        c = np.vstack(pts).mean(axis=0) if len(pts) > 1 or len(self.outer_c) else np.zeros(3)
        r = 0.0
        if len(self.outer_c):
            r = float((np.linalg.norm(self.outer_c - c, axis=1) + self.outer_r).max())
        for T, h in zip(self.box_T, self.box_h):
            r = max(r, float(np.linalg.norm(T[:3, 3] - c) + np.linalg.norm(h)))
        return c, r


def _dop(hull_pts: list[np.ndarray], box_T: list[np.ndarray], box_h: list[np.ndarray]) -> np.ndarray:
    """The 26-DOP extents of a link's shapes: hull points (meshes, cylinders, sphere
    centres padded below) and boxes' corners."""
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    pts = list(hull_pts) + [corners * h @ T[:3, :3].T + T[:3, 3] for T, h in zip(box_T, box_h)]
    return (np.vstack(pts) @ DOP_DIRECTIONS.T).max(axis=0)


def _obb(hull_pts: list[np.ndarray], box_T: list[np.ndarray], box_h: list[np.ndarray]):
    """An oriented box around a link's shapes (principal axes of their points)."""
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    pts = np.vstack(list(hull_pts) + [corners * h @ T[:3, :3].T + T[:3, 3] for T, h in zip(box_T, box_h)])
    c = pts.mean(axis=0)
    _, _, axes = np.linalg.svd(pts - c, full_matrices=False)
    if np.linalg.det(axes) < 0:
        axes[2] = -axes[2]
    local = (pts - c) @ axes.T
    lo, hi = local.min(axis=0), local.max(axis=0)
    T = np.eye(4)
    T[:3, :3] = axes.T
    T[:3, 3] = c + (0.5 * (lo + hi)) @ axes
    return T, 0.5 * (hi - lo)


def _hull_planes(hull_pts: list[np.ndarray], box_T: list[np.ndarray], box_h: list[np.ndarray], solid: bool):
    """The faces of the convex hull around a link's shapes, coplanar ones merged, and whether
    the hull is the shape itself (`solid`: one mesh or box; a sphere's planes are its bounding
    cube and a cylinder's a prism around it, so a point inside them need not be inside it)."""
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    pts = np.vstack(list(hull_pts) + [corners * h @ T[:3, :3].T + T[:3, 3] for T, h in zip(box_T, box_h)])
    try:
        eq = ConvexHull(pts).equations
    except (QhullError, ValueError):
        return np.zeros((0, 4)), False
    eq = np.unique(np.round(eq, 7), axis=0)
    eq[:, 3] = [float((pts @ n).max()) * -1 for n in eq[:, :3]]  # each plane through its farthest point
    return eq, solid


def link_parts(urdf_text: str, resolve, boxes_exact: bool) -> dict[str, Part]:
    """Each link's collision elements as a Part; `resolve(filename)` gives a mesh's path."""
    root = ET.fromstring(urdf_text)
    out = {}
    for link in root.iter("link"):
        oc, orr, ic, ir, bT, bh, hull_pts, pieces, tags = [], [], [], [], [], [], [], [], []
        for col in link.findall("collision"):
            T = _origin(col)
            g = col.find("geometry")
            if g is None or len(g) == 0:
                continue
            shape = g[0]
            tags.append(shape.tag)
            if shape.tag == "box":
                h = np.array([float(v) for v in shape.get("size").split()]) / 2
                pieces.append(_box_piece(T, h))
                if boxes_exact:
                    bT.append(T)
                    bh.append(h)
                    continue
                pts = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
            elif shape.tag == "sphere":
                r = float(shape.get("radius"))
                oc.append(T[None, :3, 3])
                orr.append([r])
                ic.append(T[None, :3, 3])
                ir.append([r])
                pieces.append(Piece(T[None, :3, 3].copy(), r, np.zeros((0, 3))))
                hull_pts.append(T[None, :3, 3] + r * np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1)
                                                                for sz in (-1, 1)], float))  # its bounding cube
                continue
            elif shape.tag == "cylinder":
                r, half = float(shape.get("radius")) / math.cos(math.pi / _CYLINDER_SIDES), float(shape.get("length")) / 2
                a = np.linspace(0, 2 * math.pi, _CYLINDER_SIDES, endpoint=False)
                ring = np.stack([r * np.cos(a), r * np.sin(a)], axis=1)
                pts = np.vstack([np.hstack([ring, np.full((len(a), 1), z)]) for z in (-half, half)])
            elif shape.tag == "mesh":
                scale = tuple(float(v) for v in shape.get("scale", "1 1 1").split())
                pts = _mesh_points(str(resolve(shape.get("filename"))), scale)
            else:
                raise ValueError(f"unsupported collision geometry <{shape.tag}> in link {link.get('name')}")
            pts = pts @ T[:3, :3].T + T[:3, 3]
            hull_pts.append(pts)
            if shape.tag != "box":
                pieces.append(_hull_piece(pts))
            c, r, cin, rin = _slab_spheres(pts)
            oc.append(c)
            orr.append(r)
            ic.append(cin)
            ir.append(rin)
        if oc or bT:
            out[link.get("name")] = Part(
                np.vstack(oc) if oc else np.zeros((0, 3)), np.concatenate(orr) if orr else np.zeros(0),
                np.vstack(ic) if ic else np.zeros((0, 3)), np.concatenate(ir) if ir else np.zeros(0),
                np.array(bT).reshape(-1, 4, 4), np.array(bh).reshape(-1, 3),
                _dop(hull_pts, bT, bh), *_obb(hull_pts, bT, bh), *_hull_planes(hull_pts, bT, bh, tags in (["mesh"], ["box"]) and not bT),
                pieces)
    return out


@dataclass(frozen=True)
class Joint:
    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray


def urdf_joints(urdf_text: str) -> list[Joint]:
    root = ET.fromstring(urdf_text)
    out = []
    for j in root.iter("joint"):
        if j.find("parent") is None:
            continue
        ax = j.find("axis")
        axis = np.array([float(v) for v in ax.get("xyz").split()]) if ax is not None else np.array([1.0, 0, 0])
        out.append(Joint(j.get("name"), j.get("type"), j.find("parent").get("link"), j.find("child").get("link"),
                          _origin(j), axis / np.linalg.norm(axis)))
    return out


def motion(joint: Joint, value: float) -> np.ndarray:
    """The 4x4 motion of a joint at a value (revolute: about its axis; prismatic: along it)."""
    M = np.eye(4)
    if joint.type in ("revolute", "continuous"):
        M[:3, :3] = rotation_about(joint.axis, value)
    elif joint.type == "prismatic":
        M[:3, 3] = joint.axis * value
    return M
