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
The kernels are compiled with numba: a check costs a few microseconds.
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from numba import njit
from scipy.spatial import ConvexHull, QhullError

from foldenv.core.assets import erd_share
from foldenv.sim.world import PENETRATION_TOL
from planners.serial_chain import mul4

CLEAR_PAD = 3e-3  # m added to the outer spheres: pybullet's 1 mm hull margin and a safety buffer
HIT_PAD = 2e-3  # m an inner sphere must penetrate beyond the threshold to be a certain collision
CLEAR, HIT, UNSURE = 0, 1, 2
_CYLINDER_SIDES = 16
# A 26-DOP: the polytope bounded by planes normal to these directions, each as far out as the
# link's shape reaches. It contains the shape, so the largest of a point's distances beyond
# its planes is a lower bound of the point's distance to the shape.
DOP_DIRECTIONS = np.array([d for d in np.ndindex(3, 3, 3) if d != (1, 1, 1)], float) - 1.0
DOP_DIRECTIONS /= np.linalg.norm(DOP_DIRECTIONS, axis=1, keepdims=True)


# Geometry -------------------------------------------------------------------------------
def _rpy(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _origin(el) -> np.ndarray:
    T = np.eye(4)
    o = None if el is None else el.find("origin")
    if o is not None:
        T[:3, :3] = _rpy(*[float(v) for v in o.get("rpy", "0 0 0").split()])
        T[:3, 3] = [float(v) for v in o.get("xyz", "0 0 0").split()]
    return T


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


def _hull_planes(hull_pts: list[np.ndarray], box_T: list[np.ndarray], box_h: list[np.ndarray], shapes: int):
    """The faces of the convex hull around a link's shapes, coplanar ones merged."""
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    pts = np.vstack(list(hull_pts) + [corners * h @ T[:3, :3].T + T[:3, 3] for T, h in zip(box_T, box_h)])
    try:
        eq = ConvexHull(pts).equations
    except (QhullError, ValueError):
        return np.zeros((0, 4)), False
    eq = np.unique(np.round(eq, 7), axis=0)
    eq[:, 3] = [float((pts @ n).max()) * -1 for n in eq[:, :3]]  # each plane through its farthest point
    return eq, shapes == 1 and len(box_T) == 0


def _link_parts(urdf_text: str, resolve, boxes_exact: bool) -> dict[str, Part]:
    """Each link's collision elements as a Part; `resolve(filename)` gives a mesh's path."""
    root = ET.fromstring(urdf_text)
    out = {}
    for link in root.iter("link"):
        oc, orr, ic, ir, bT, bh, hull_pts = [], [], [], [], [], [], []
        for col in link.findall("collision"):
            T = _origin(col)
            g = col.find("geometry")
            if g is None or len(g) == 0:
                continue
            shape = g[0]
            if shape.tag == "box":
                h = np.array([float(v) for v in shape.get("size").split()]) / 2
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
                _dop(hull_pts, bT, bh), *_obb(hull_pts, bT, bh), *_hull_planes(hull_pts, bT, bh, len(oc) + len(bT)))
    return out


@dataclass(frozen=True)
class _Joint:
    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray


def _joints(urdf_text: str) -> list[_Joint]:
    root = ET.fromstring(urdf_text)
    out = []
    for j in root.iter("joint"):
        if j.find("parent") is None:
            continue
        ax = j.find("axis")
        axis = np.array([float(v) for v in ax.get("xyz").split()]) if ax is not None else np.array([1.0, 0, 0])
        out.append(_Joint(j.get("name"), j.get("type"), j.find("parent").get("link"), j.find("child").get("link"),
                          _origin(j), axis / np.linalg.norm(axis)))
    return out


def _motion(joint: _Joint, value: float) -> np.ndarray:
    M = np.eye(4)
    if joint.type in ("revolute", "continuous"):
        x, y, z = joint.axis
        c, s = math.cos(value), math.sin(value)
        t = 1 - c
        M[:3, :3] = [[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
                     [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
                     [t * x * z - s * y, t * y * z + s * x, t * z * z + c]]
    elif joint.type == "prismatic":
        M[:3, 3] = joint.axis * value
    return M


# Kernels --------------------------------------------------------------------------------
@njit(cache=True)
def _box_sd(p, T, h):
    """Signed distance from point p (world) to a box at pose T with half extents h."""
    dx, dy, dz = p[0] - T[0, 3], p[1] - T[1, 3], p[2] - T[2, 3]
    qx = abs(T[0, 0] * dx + T[1, 0] * dy + T[2, 0] * dz) - h[0]
    qy = abs(T[0, 1] * dx + T[1, 1] * dy + T[2, 1] * dz) - h[1]
    qz = abs(T[0, 2] * dx + T[1, 2] * dy + T[2, 2] * dz) - h[2]
    out = math.sqrt(max(qx, 0.0) ** 2 + max(qy, 0.0) ** 2 + max(qz, 0.0) ** 2)
    return out + min(max(qx, max(qy, qz)), 0.0)


@njit(cache=True)
def _pair_sd(a, b, oc, orr, os_, ic, irr, is_, bT, bh, bs, inner):
    """Smallest signed distance between part a's spheres and part b's spheres and boxes
    (outer spheres, or inner ones when `inner`); boxes are exact in both."""
    best = 1e9
    c, r, st = (ic, irr, is_) if inner else (oc, orr, os_)
    for i in range(st[a], st[a + 1]):
        for j in range(st[b], st[b + 1]):
            d = math.sqrt((c[i, 0] - c[j, 0]) ** 2 + (c[i, 1] - c[j, 1]) ** 2 + (c[i, 2] - c[j, 2]) ** 2) - r[i] - r[j]
            if d < best:
                best = d
        for j in range(bs[b], bs[b + 1]):
            d = _box_sd(c[i], bT[j], bh[j]) - r[i]
            if d < best:
                best = d
    return best


@njit(cache=True)
def _dop_gap(c, b, dop_n, dop_o):
    """How far point c lies beyond part b's DOP (a lower bound of its distance to b's shapes)."""
    best = -1e9
    for j in range(dop_n.shape[1]):
        d = dop_n[b, j, 0] * c[0] + dop_n[b, j, 1] * c[1] + dop_n[b, j, 2] * c[2] - dop_o[b, j]
        if d > best:
            best = d
    return best


@njit(cache=True)
def _obb_dop_gap(T, h, b, dop_n, dop_o):
    """How far an oriented box (pose T, half extents h) lies beyond one of part b's DOP planes."""
    best = -1e9
    for j in range(dop_n.shape[1]):
        n0, n1, n2 = dop_n[b, j, 0], dop_n[b, j, 1], dop_n[b, j, 2]
        d = n0 * T[0, 3] + n1 * T[1, 3] + n2 * T[2, 3] - dop_o[b, j]
        for k in range(3):
            d -= h[k] * abs(n0 * T[0, k] + n1 * T[1, k] + n2 * T[2, k])
        if d > best:
            best = d
    return best


@njit(cache=True)
def _obb_gap(Ta, ha, Tb, hb):
    """A lower bound of the distance between two oriented boxes: their largest gap along the
    15 separating axes (faces of each, cross products of edges); <= 0 where they may touch."""
    best = -1e9
    d0, d1, d2 = Tb[0, 3] - Ta[0, 3], Tb[1, 3] - Ta[1, 3], Tb[2, 3] - Ta[2, 3]
    for k in range(15):
        if k < 3:
            l0, l1, l2 = Ta[0, k], Ta[1, k], Ta[2, k]
        elif k < 6:
            l0, l1, l2 = Tb[0, k - 3], Tb[1, k - 3], Tb[2, k - 3]
        else:
            i, j = (k - 6) // 3, (k - 6) % 3
            a0, a1, a2 = Ta[0, i], Ta[1, i], Ta[2, i]
            b0, b1, b2 = Tb[0, j], Tb[1, j], Tb[2, j]
            l0, l1, l2 = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0
        norm = math.sqrt(l0 * l0 + l1 * l1 + l2 * l2)
        if norm < 1e-9:
            continue
        l0, l1, l2 = l0 / norm, l1 / norm, l2 / norm
        ra = 0.0
        rb = 0.0
        for m in range(3):
            ra += ha[m] * abs(l0 * Ta[0, m] + l1 * Ta[1, m] + l2 * Ta[2, m])
            rb += hb[m] * abs(l0 * Tb[0, m] + l1 * Tb[1, m] + l2 * Tb[2, m])
        gap = abs(l0 * d0 + l1 * d1 + l2 * d2) - ra - rb
        if gap > best:
            best = gap
    return best


@njit(cache=True)
def _hull_gap(c, b, hp, hs):
    """The largest distance of point c beyond part b's hull planes (exact inside the hull,
    a lower bound of the distance outside it)."""
    best = -1e9
    for j in range(hs[b], hs[b + 1]):
        d = hp[j, 0] * c[0] + hp[j, 1] * c[1] + hp[j, 2] * c[2] + hp[j, 3]
        if d > best:
            best = d
    return best


@njit(cache=True)
def _hull_clear(a, b, oc, orr, os_, hp, hs, limit):
    if hs[b + 1] == hs[b]:
        return False
    for i in range(os_[a], os_[a + 1]):
        if _hull_gap(oc[i], b, hp, hs) - orr[i] <= limit:
            return False
    return True


@njit(cache=True)
def _hull_hit(a, b, ic, irr, is_, hp, hs, limit):
    """An inner sphere of a whose centre lies inside b's hull and reaches deeper than limit."""
    for i in range(is_[a], is_[a + 1]):
        g = _hull_gap(ic[i], b, hp, hs)
        if g <= 0.0 and g - irr[i] < limit:
            return True
    return False


@njit(cache=True)
def _dop_clear(a, b, oc, orr, os_, bc, bound_r, dop_n, dop_o, limit):
    """Every outer sphere of part a lies beyond one of part b's DOP planes by more than limit."""
    if _dop_gap(bc[a], b, dop_n, dop_o) - bound_r[a] > limit:
        return True
    for i in range(os_[a], os_[a + 1]):
        best = -1e9
        for j in range(dop_n.shape[1]):
            d = dop_n[b, j, 0] * oc[i, 0] + dop_n[b, j, 1] * oc[i, 1] + dop_n[b, j, 2] * oc[i, 2] - dop_o[b, j]
            if d > best:
                best = d
        if best - orr[i] <= limit:
            return False
    return True


@njit(cache=True)
def _place_part(p, T, oc_l, os_, ic_l, is_, bT_l, bs, bound_c, oc, ic, bT, bc):
    """World copies of part p's spheres, boxes and bounding centre at link pose T."""
    for i in range(os_[p], os_[p + 1]):
        for r in range(3):
            oc[i, r] = T[r, 0] * oc_l[i, 0] + T[r, 1] * oc_l[i, 1] + T[r, 2] * oc_l[i, 2] + T[r, 3]
    for i in range(is_[p], is_[p + 1]):
        for r in range(3):
            ic[i, r] = T[r, 0] * ic_l[i, 0] + T[r, 1] * ic_l[i, 1] + T[r, 2] * ic_l[i, 2] + T[r, 3]
    for k in range(bs[p], bs[p + 1]):
        mul4(T, bT_l[k], bT[k])
    for r in range(3):
        bc[p, r] = T[r, 0] * bound_c[p, 0] + T[r, 1] * bound_c[p, 1] + T[r, 2] * bound_c[p, 2] + T[r, 3]


@njit(cache=True)
def place_parts(poses, parts, oc_l, os_, ic_l, is_, bT_l, bs, bound_c, oc, ic, bT, bc):
    for p in parts:
        _place_part(p, poses[p], oc_l, os_, ic_l, is_, bT_l, bs, bound_c, oc, ic, bT, bc)


@njit(cache=True)
def _box_gap(c, lo, hi):
    """Distance from point c to the axis-aligned box [lo, hi] (0 inside)."""
    d = 0.0
    for k in range(3):
        e = max(lo[k] - c[k], c[k] - hi[k], 0.0)
        d += e * e
    return math.sqrt(d)


@njit(cache=True)
def _verdict(oc, orr, os_, ic, irr, is_, bT, bh, bs, bc, bound_r, pairs, thr, pad_thr, clear_pad, hit_pad,
             dop_n, dop_o, fixed, obbT, obb_h, aabb_lo, aabb_hi, near, hp, hs, solid, unsure_out):
    """CLEAR, HIT or UNSURE for the part pairs (a, b, kind), the parts already placed.

    kind 0: a pair that collides closer than `thr`; kind 1: a pad on the link it holds
    (closer than `pad_thr`); kind 2: part a against the floor (z = 0), closer than `thr`.
    The unsure pairs' indices go to unsure_out[1:], their number to unsure_out[0].
    """
    unsure = False
    unsure_out[0] = 0
    for p in range(pairs.shape[0]):
        a, b, kind = pairs[p, 0], pairs[p, 1], pairs[p, 2]
        if kind == 2:
            for i in range(os_[a], os_[a + 1]):
                if oc[i, 2] - orr[i] <= thr + clear_pad:
                    for k in range(is_[a], is_[a + 1]):
                        if ic[k, 2] - irr[k] < thr - hit_pad:
                            return HIT
                    unsure = True
                    unsure_out[0] += 1
                    unsure_out[unsure_out[0]] = p
                    break
            continue
        t = thr if kind == 0 else pad_thr
        if fixed[b]:  # the moving link's bounding sphere against the fixed part's box, by index (no views)
            if not near[b]:
                continue
            g = 0.0
            for r in range(3):
                e = max(aabb_lo[b, r] - bc[a, r], bc[a, r] - aabb_hi[b, r], 0.0)
                g += e * e
            if math.sqrt(g) - bound_r[a] > t + clear_pad:
                continue
        d = math.sqrt((bc[a, 0] - bc[b, 0]) ** 2 + (bc[a, 1] - bc[b, 1]) ** 2 + (bc[a, 2] - bc[b, 2]) ** 2)
        if d - bound_r[a] - bound_r[b] > t + clear_pad:
            continue
        if fixed[b]:
            if _obb_dop_gap(obbT[a], obb_h[a], b, dop_n, dop_o) > t + clear_pad:
                continue
        elif _obb_gap(obbT[a], obb_h[a], obbT[b], obb_h[b]) > t + clear_pad:
            continue
        if bs[b + 1] > bs[b]:  # boxes: the oriented box against each of them
            apart = True
            for j in range(bs[b], bs[b + 1]):
                if _obb_gap(obbT[a], obb_h[a], bT[j], bh[j]) <= t + clear_pad:
                    apart = False
                    break
            if apart and os_[b + 1] == os_[b]:
                continue
        if fixed[b] and _dop_clear(a, b, oc, orr, os_, bc, bound_r, dop_n, dop_o, t + clear_pad):
            continue
        if fixed[b] and _hull_clear(a, b, oc, orr, os_, hp, hs, t + clear_pad):
            continue
        if _pair_sd(a, b, oc, orr, os_, ic, irr, is_, bT, bh, bs, False) > t + clear_pad:
            continue
        if _pair_sd(a, b, oc, orr, os_, ic, irr, is_, bT, bh, bs, True) < t - hit_pad:
            return HIT
        if fixed[b] and solid[b] and _hull_hit(a, b, ic, irr, is_, hp, hs, t - hit_pad):
            return HIT
        unsure = True
        unsure_out[0] += 1
        unsure_out[unsure_out[0]] = p
    return UNSURE if unsure else CLEAR


@njit(cache=True)
def verdicts(Q, poses, mov_part, mov_parent, mov_origin, mov_revolute, mov_axis, mov_qi, mov_scale, mov_offset,
             oc_l, orr, os_, ic_l, irr, is_, bT_l, bh, bs, bound_c, bound_r, oc, ic, bT, bc,
             pairs, thr, pad_thr, clear_pad, hit_pad, dop_n, dop_o, fixed, obbT_l, obb_h, obbT,
             aabb_lo, aabb_hi, hp, hs, solid, out, unsure_out):
    """out[k]: the verdict for the moving arm at Q[k] (the fixed parts placed beforehand).

    A fixed part is looked at only where the box around the moving parts' bounding spheres
    comes near its own box (the broad phase)."""
    n_parts = bound_c.shape[0]
    near = np.zeros(n_parts, np.bool_)
    lo = np.empty(3)
    hi = np.empty(3)
    reach = max(thr, pad_thr) + clear_pad
    for k in range(Q.shape[0]):
        moving_poses(poses, mov_part, mov_parent, mov_origin, mov_revolute, mov_axis, mov_qi, mov_scale, mov_offset,
                     Q[k])
        for p in mov_part:
            if p < bound_c.shape[0]:  # the rest carry no shape (their slots only chain poses)
                _place_part(p, poses[p], oc_l, os_, ic_l, is_, bT_l, bs, bound_c, oc, ic, bT, bc)
                mul4(poses[p], obbT_l[p], obbT[p])
        lo[:] = 1e9
        hi[:] = -1e9
        for p in mov_part:
            if p < n_parts:
                for r in range(3):
                    lo[r] = min(lo[r], bc[p, r] - bound_r[p])
                    hi[r] = max(hi[r], bc[p, r] + bound_r[p])
        for b in range(n_parts):
            gap = 0.0
            for r in range(3):
                e = max(aabb_lo[b, r] - hi[r], lo[r] - aabb_hi[b, r], 0.0)
                gap += e * e
            near[b] = math.sqrt(gap) <= reach
        out[k] = _verdict(oc, orr, os_, ic, irr, is_, bT, bh, bs, bc, bound_r, pairs, thr, pad_thr,
                          clear_pad, hit_pad, dop_n, dop_o, fixed, obbT, obb_h, aabb_lo, aabb_hi, near, hp, hs, solid,
                          unsure_out)


@njit(cache=True)
def moving_poses(poses, mov_part, mov_parent, mov_origin, mov_revolute, mov_axis, mov_qi, mov_scale, mov_offset, q):
    """Fill poses[mov_part[k]] for the moving links, in topological order: each is its parent's
    pose (a moving link's, or a fixed pose's index when mov_parent < 0: -1 - index) times its
    joint's origin and motion, at q[mov_qi[k]] * mov_scale[k] + mov_offset[k] (mov_qi < 0: none)."""
    M = np.eye(4)
    T = np.empty((4, 4))
    for k in range(mov_part.shape[0]):
        par = mov_parent[k]
        P = poses[mov_part[par]] if par >= 0 else poses[-1 - par]
        mul4(P, mov_origin[k], T)
        j = mov_qi[k]
        if j >= 0:
            v = q[j] * mov_scale[k] + mov_offset[k]
            x, y, z = mov_axis[k, 0], mov_axis[k, 1], mov_axis[k, 2]
            if mov_revolute[k]:
                c, s = math.cos(v), math.sin(v)
                t = 1.0 - c
                M[0, 0], M[0, 1], M[0, 2] = t * x * x + c, t * x * y - s * z, t * x * z + s * y
                M[1, 0], M[1, 1], M[1, 2] = t * x * y + s * z, t * y * y + c, t * y * z - s * x
                M[2, 0], M[2, 1], M[2, 2] = t * x * z - s * y, t * y * z + s * x, t * z * z + c
                M[0, 3], M[1, 3], M[2, 3] = 0.0, 0.0, 0.0
            else:
                M[:3, :3] = np.eye(3)
                M[0, 3], M[1, 3], M[2, 3] = x * v, y * v, z * v
            mul4(T, M, poses[mov_part[k]])
        else:
            poses[mov_part[k]] = T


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
        robot_parts = _link_parts(robot_model.urdf_text, resolve_robot, boxes_exact=True)
        object_parts = _link_parts(scene_object.urdf_text(), resolve_object, boxes_exact=True)
        self.robot_links = list(robot_parts)
        self.object_links = list(object_parts)
        parts = [robot_parts[n] for n in self.robot_links] + [object_parts[n] for n in self.object_links]
        self.n_robot = len(self.robot_links)
        self.index = {("robot", n): i for i, n in enumerate(self.robot_links)}
        self.index.update({("object", n): self.n_robot + i for i, n in enumerate(self.object_links)})
        self._arrays(parts)
        self.joints = _joints(robot_model.urdf_text)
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
                    poses[j.child] = poses[j.parent] @ j.origin @ _motion(j, values.get(j.name, 0.0))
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
                mov_origin.append(j.origin @ _motion(j, values.get(j.name, 0.0)))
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
        self._unsure = np.zeros(len(self.pairs) + 1, np.int64)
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
                 self.fixed, m.obb_T, m.obb_h, self.obbT, self.aabb_lo, self.aabb_hi, self.hull, m.hs, m.solid, out,
                 self._unsure)
        return out

    def unsure_pairs(self, q, margin: float, finger: float | None = None) -> tuple[int, np.ndarray]:
        """The verdict at q and, where it is UNSURE, the pairs (a, b, kind) it was unsure of."""
        v = self.check(q, margin, finger)
        u = self._unsure
        return v, self.pairs[u[1:1 + u[0]]] if v == UNSURE else self.pairs[:0]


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
