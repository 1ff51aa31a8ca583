"""Link collision geometry read from a URDF, in each link's frame, and where lines cross it.

A link's shapes are its `<collision>` elements: boxes, cylinders, spheres and meshes (read
with coal's mesh loader, which pinocchio ships). Two questions are asked of them: where
does a line cross a shape (`spans`: how wide a part is between a gripper's pads, whether
an approach is clear), and how far a closing direction is off the surface's normal there
(`tilt`: pads closing at an angle to a face meet its edges). Numpy only: no simulator.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from foldenv.core.assets import erd_share
from foldenv.model.grasps import pose_matrix

__all__ = ["Box", "Cylinder", "Mesh", "Shape", "Sphere", "check_object_meshes", "link_shapes", "resolve_mesh"]

CHUNK = 2_000_000  # line-triangle pairs tested at once on a mesh (~50 MB of temporaries)


@dataclass(frozen=True, eq=False)
class Shape:
    name: str
    pose: np.ndarray  # 4x4 in its link's frame

    def _local(self, origins: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        R, t = self.pose[:3, :3], self.pose[:3, 3]
        return (np.atleast_2d(origins) - t) @ R, R.T @ d

    def spans(self, origins: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Where lines origins + s*d (link frame, d a unit vector) cross the shape: (n, 2)
        [s_in, s_out], NaN where a line misses."""
        raise NotImplementedError

    def _crossings(self, point: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """Where the line `point + s*d` enters and leaves the shape (rows, in its own frame) and d
        there; None where it misses."""
        s = self.spans(point, d)[0]
        if np.isnan(s[0]):
            return None
        o, dd = self._local(point, d)
        return o[0] + s[:, None] * dd, dd

    def tilt(self, point: np.ndarray, d: np.ndarray) -> float:
        """Angle (rad) between the line `point + s*d` and the surface normals where it enters and
        leaves (a right angle where it misses)."""
        hit = self._crossings(point, d)
        return math.pi / 2 if hit is None else self._tilt_at(*hit)

    def _tilt_at(self, points: np.ndarray, dd: np.ndarray) -> float:
        """`tilt` from the entry and exit points and the direction, in the shape's frame."""
        raise NotImplementedError

    def extent(self, d: np.ndarray) -> float:
        """Half the shape's thickness along d (its support function about its centre)."""
        raise NotImplementedError


@dataclass(frozen=True, eq=False)
class Box(Shape):
    half: np.ndarray  # half extents

    def spans(self, origins, d):
        o, dd = self._local(origins, d)
        lo = np.full(len(o), -np.inf)
        hi = np.full(len(o), np.inf)
        for i in range(3):
            if abs(dd[i]) < 1e-12:
                miss = np.abs(o[:, i]) > self.half[i]
                lo[miss], hi[miss] = np.inf, -np.inf
                continue
            a, b = (-self.half[i] - o[:, i]) / dd[i], (self.half[i] - o[:, i]) / dd[i]
            lo, hi = np.maximum(lo, np.minimum(a, b)), np.minimum(hi, np.maximum(a, b))
        out = np.stack([lo, hi], axis=1)
        out[lo > hi] = np.nan
        return out

    def tilt(self, point, d):
        return math.acos(min(1.0, float(np.abs(self.pose[:3, :3].T @ d).max())))

    def extent(self, d):
        return float(np.abs(self.pose[:3, :3].T @ d) @ self.half)


@dataclass(frozen=True, eq=False)
class Cylinder(Shape):
    radius: float
    length: float  # along its frame's z

    def spans(self, origins, d):
        o, dd = self._local(origins, d)
        h = self.length / 2
        # The slab |z| <= h ...
        if abs(dd[2]) < 1e-12:
            lo = np.where(np.abs(o[:, 2]) <= h, -np.inf, np.inf)
            hi = -lo
        else:
            a, b = (-h - o[:, 2]) / dd[2], (h - o[:, 2]) / dd[2]
            lo, hi = np.minimum(a, b), np.maximum(a, b)
        # ... and the infinite cylinder x^2 + y^2 <= r^2.
        A = dd[0] ** 2 + dd[1] ** 2
        B = 2 * (o[:, 0] * dd[0] + o[:, 1] * dd[1])
        C = o[:, 0] ** 2 + o[:, 1] ** 2 - self.radius ** 2
        if A < 1e-12:
            inside = C <= 0
            lo, hi = np.where(inside, lo, np.inf), np.where(inside, hi, -np.inf)
        else:
            disc = B * B - 4 * A * C
            root = np.sqrt(np.maximum(disc, 0.0))
            s0, s1 = (-B - root) / (2 * A), (-B + root) / (2 * A)
            s0, s1 = np.where(disc >= 0, s0, np.inf), np.where(disc >= 0, s1, -np.inf)
            lo, hi = np.maximum(lo, s0), np.minimum(hi, s1)
        out = np.stack([lo, hi], axis=1)
        out[lo > hi] = np.nan
        return out

    def _tilt_at(self, points, dd):
        worst = 0.0
        for p in points:
            if abs(abs(p[2]) - self.length / 2) < 1e-9:  # on an end cap
                n = np.array([0.0, 0.0, 1.0])
            else:
                n = np.array([p[0], p[1], 0.0]) / max(1e-12, math.hypot(p[0], p[1]))
            worst = max(worst, math.acos(min(1.0, abs(float(n @ dd)))))
        return worst

    def extent(self, d):
        dz = abs(float(self.pose[:3, 2] @ d))
        return self.radius * math.sqrt(max(0.0, 1 - dz * dz)) + self.length / 2 * dz


@dataclass(frozen=True, eq=False)
class Sphere(Shape):
    radius: float

    def spans(self, origins, d):
        o, dd = self._local(origins, d)
        B = 2 * (o @ dd)
        C = np.einsum("ij,ij->i", o, o) - self.radius ** 2
        disc = B * B - 4 * C
        root = np.sqrt(np.maximum(disc, 0.0))
        out = np.stack([(-B - root) / 2, (-B + root) / 2], axis=1)
        out[disc < 0] = np.nan
        return out

    def _tilt_at(self, points, dd):
        p = points[0]
        return math.acos(min(1.0, abs(float(p @ dd)) / self.radius))

    def extent(self, d):
        return self.radius


@dataclass(frozen=True, eq=False)
class Mesh(Shape):
    vertices: np.ndarray  # (n, 3) in the shape's frame, scaled
    triangles: np.ndarray  # (m, 3) vertex indices
    file: str = ""
    _cache: dict = field(default_factory=dict, repr=False)

    @property
    def corners(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if "abc" not in self._cache:
            v = self.vertices
            self._cache["abc"] = (v[self.triangles[:, 0]], v[self.triangles[:, 1]], v[self.triangles[:, 2]])
        return self._cache["abc"]

    def normals(self) -> np.ndarray:
        """Unit normals of the triangles in the shape's frame (winding as the file gives it)."""
        a, b, c = self.corners
        n = np.cross(b - a, c - a)
        return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-15)

    def _hits(self, o: np.ndarray, dd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Möller-Trumbore: (n lines, m triangles) line parameters, NaN where a line misses a triangle."""
        a, b, c = self.corners
        # The lines share a direction: only triangles whose shadow on the plane across it meets
        # the lines' can be hit (the rest stay NaN).
        ref = np.eye(3)[int(np.argmin(np.abs(dd)))]
        u = np.cross(dd, ref)
        u /= np.linalg.norm(u)
        w = np.cross(dd, u)
        P = np.stack([u, w], axis=1)  # 3x2
        lo, hi = (o @ P).min(axis=0), (o @ P).max(axis=0)
        ta, tb, tc = a @ P, b @ P, c @ P
        near = np.all((np.maximum(np.maximum(ta, tb), tc) >= lo - 1e-9)
                      & (np.minimum(np.minimum(ta, tb), tc) <= hi + 1e-9), axis=1)
        idx = np.nonzero(near)[0]
        s_all = np.full((len(o), len(a)), np.nan)
        hit_all = np.zeros((len(o), len(a)), dtype=bool)
        if len(idx) == 0:
            return s_all, hit_all
        step = max(1, CHUNK // len(idx))  # lines at a time: bounded memory
        for i in range(0, len(o), step):
            s, hit = self._hits_on(o[i:i + step], dd, idx)
            s_all[i:i + step, idx], hit_all[i:i + step, idx] = s, hit
        return s_all, hit_all

    def _hits_on(self, o: np.ndarray, dd: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a, b, c = (x[idx] for x in self.corners)
        e1, e2 = b - a, c - a
        pv = np.cross(dd, e2)  # (m, 3)
        det = np.einsum("ij,ij->i", e1, pv)
        ok = np.abs(det) > 1e-15
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        tv = o[:, None, :] - a[None, :, :]  # (n, m, 3)
        u = np.einsum("nmk,mk->nm", tv, pv) * inv
        qv = np.cross(tv, e1[None, :, :])
        v = (qv @ dd) * inv
        s = np.einsum("nmk,mk->nm", qv, e2) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1)
        return np.where(hit, s, np.nan), hit

    def spans(self, origins, d):
        o, dd = self._local(origins, d)
        s, hit = self._hits(o, dd)
        out = np.full((len(o), 2), np.nan)
        any_hit = hit.any(axis=1)
        out[any_hit, 0] = np.nanmin(s[any_hit], axis=1)
        out[any_hit, 1] = np.nanmax(s[any_hit], axis=1)
        return out

    def tilt(self, point, d):
        o, dd = self._local(point, d)
        s, hit = self._hits(o, dd)
        if not hit.any():
            return math.pi / 2
        row = s[0]
        n = self.normals()
        ends = [int(np.nanargmin(row)), int(np.nanargmax(row))]
        return max(math.acos(min(1.0, abs(float(n[k] @ dd)))) for k in ends)

    def extent(self, d):
        p = self.vertices @ (self.pose[:3, :3].T @ d)
        return float(p.max() - p.min()) / 2


def resolve_mesh(filename: str, base: Path | None) -> Path:
    """A URDF mesh filename as a file: relative to the URDF's folder, or `package://name/...` found
    by walking up from it (a folder `name` on the way holds the rest)."""
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://"):].partition("/")
        for root in ([base, *base.parents] if base else []):
            for cand in (root / package / rest, root / rest if root.name == package else None):
                if cand is not None and cand.is_file():
                    return cand

        cand = erd_share() / package / rest
        if cand.is_file():
            return cand
        raise ValueError(f"mesh {filename}: package {package!r} not found above {base}")
    path = Path(filename)
    if not path.is_absolute() and base is not None:
        path = base / path
    if not path.is_file():
        raise ValueError(f"mesh file not found: {path}")
    return path


def check_object_meshes(urdf_text: str, folder: Path) -> None:
    """ValueError naming the mesh when an object URDF's mesh (visual or collision) resolves
    outside the URDF's folder: `../../etc/passwd` or a `package://` found by walking up past it.
    Meshes of example-robot-data (`package://example-robot-data/...`) are allowed; a missing
    mesh is left to whoever reads it (it says so)."""
    try:
        root = ET.fromstring(urdf_text)
    except ET.ParseError:
        return  # reported, with its line, where the URDF is parsed
    allowed = [folder.resolve()]
    try:
        allowed.append((erd_share() / "example-robot-data").resolve())
    except FileNotFoundError:
        pass
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename") or ""
        try:
            real = resolve_mesh(filename, folder).resolve()
        except (ValueError, OSError):
            continue
        if not any(real == a or a in real.parents for a in allowed):
            raise ValueError(f"mesh {filename!r} resolves outside the URDF's folder (an object's meshes are "
                             "read only from there or example-robot-data's package://)")


def _load_mesh(path: Path, scale: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    import coal  # optional: only for mesh shapes

    m = coal.MeshLoader().load(str(path), scale)
    vertices = np.asarray(m.vertices(), dtype=float)
    tris = np.array([[m.tri_indices(i)[k] for k in range(3)] for i in range(m.num_tris)], dtype=int)
    return vertices, tris


def _floats(text: str | None, default: str, n: int, where: str) -> list[float]:
    try:
        vals = [float(v) for v in (text if text is not None else default).split()]
    except ValueError:
        raise ValueError(f"{where}: not numbers: {text!r}") from None
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise ValueError(f"{where}: expected {n} finite numbers, got {text!r}")
    return vals


def link_shapes(urdf_text: str, base: Path | None = None) -> dict[str, list[Shape]]:
    """Each link's collision shapes in the link's frame (an empty list for a link with none).

    `base`: the URDF's folder, for mesh filenames relative to it. Raises ValueError naming the
    link for geometry it cannot read.
    """
    out: dict[str, list[Shape]] = {}
    meshes: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
    for link in ET.fromstring(urdf_text).iter("link"):
        lname = link.get("name")
        shapes: list[Shape] = []
        for k, col in enumerate(link.iter("collision")):
            name = col.get("name") or f"collision {k}"
            where = f"link {lname}: {name}"
            o = col.find("origin")
            xyz = _floats(o.get("xyz") if o is not None else None, "0 0 0", 3, f"{where}: origin xyz")
            rpy = _floats(o.get("rpy") if o is not None else None, "0 0 0", 3, f"{where}: origin rpy")
            pose = pose_matrix(xyz, rpy)
            geom = col.find("geometry")
            g = geom[0] if geom is not None and len(geom) else None
            if g is None:
                raise ValueError(f"{where}: no geometry")
            if g.tag == "box":
                shapes.append(Box(name, pose, np.array(_floats(g.get("size"), "", 3, f"{where}: box size")) / 2))
            elif g.tag == "cylinder":
                r = _floats(g.get("radius"), "", 1, f"{where}: cylinder radius")[0]
                length = _floats(g.get("length"), "", 1, f"{where}: cylinder length")[0]
                shapes.append(Cylinder(name, pose, r, length))
            elif g.tag == "sphere":
                shapes.append(Sphere(name, pose, _floats(g.get("radius"), "", 1, f"{where}: sphere radius")[0]))
            elif g.tag == "mesh":
                scale = np.array(_floats(g.get("scale"), "1 1 1", 3, f"{where}: mesh scale"))
                try:
                    path = resolve_mesh(g.get("filename") or "", base)
                    key = (str(path), tuple(scale))
                    if key not in meshes:
                        meshes[key] = _load_mesh(path, scale)
                except (ValueError, RuntimeError, OSError) as exc:
                    raise ValueError(f"{where}: {exc}") from None
                v, t = meshes[key]
                shapes.append(Mesh(name, pose, v, t, str(path)))
            else:
                raise ValueError(f"{where}: unknown geometry <{g.tag}>")
        out[lname] = shapes
    return out
