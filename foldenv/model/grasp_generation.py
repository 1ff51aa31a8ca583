"""Grasp generation: parallel-jaw grasp candidates from each link's collision geometry.

For every collision shape of every link (boxes, cylinders, spheres; meshes by sampling
their surface) the generator proposes antipodal pairs: two opposite faces (or surface
points with opposite normals) the pads can close on, no wider than the gripper opens with
its clearance. Around each pair it sets the approach directions the pads allow (the faces'
in-plane directions, turned about the closing axis by the settings' tilts), puts the tool
frame so the part fills the pads (centred on a thin part, an edge pushed `edge_fill` into
the pads on a deep one), and steps along long parts at `spacing`. Both finger orders are
kept unless the gripper says a half-turn about the approach gives the same grasp.

Then it keeps what can really be held and approached, knowing nothing of where the robot
stands (IK and collision checks at planning time filter the rest, as for hand-listed
grasps): each candidate must pass `foldenv.model.gripper.fit_grasp` (pads flat on the part, the
part between them over half their area, centred, not too wide), and the hand behind the
pads (the palm and wrist corridor) must be clear of the object and the floor in at least
one of the object's named configurations. Near-duplicates are dropped, and at most
`max_per_link` per link stay, the most different ones. The one thing it asks of the robot is
which side of a mirror-symmetric object it stands on (`toward`): the chair from its left
gets the mirror image of the list its right side gets. Deterministic: no randomness but the
mesh surface samples, drawn from a seed fixed per shape.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated

import numpy as np
from pydantic import Field, Strict

from foldenv.core.loader import (
    FORBID,
    Bool,
    Float,
    Fraction,
    NonNegativeFloat,
    NonNegativeInt,
    positive_int,
)
from foldenv.core.transforms import rpy_of
from foldenv.model.articulated import ArticulatedObject
from foldenv.model.geometry import Box, Cylinder, Mesh, Shape, Sphere, link_shapes
from foldenv.model.grasps import GraspPoint
from foldenv.model.gripper import FACE_TOL, fit_grasp
from foldenv.model.gripper_geometry import GripperGeometry, _axis_index, gripper_geometry, robot_gripper  # noqa: F401  (re-exported)

__all__ = ["GenerationSettings", "Generated", "GripperGeometry", "NoGraspError", "generate", "generate_grasps",
           "gripper_geometry", "robot_gripper",
           "rpy_of"]


class NoGraspError(ValueError):
    """No part of the object fits the gripper: the message says why."""


# Bounds on the candidate count (docs/tasks.md, "Bad input"): positions along a part x tilts x
# directions around, each compared with the kept ones; far above the defaults (0.25 m, 3, 4, 200).
MIN_SPACING = 0.01  # m
MAX_TILTS = 8
MAX_AROUND = 16
MAX_MESH_SAMPLES = 10_000


@dataclass(frozen=True)
class GenerationSettings:
    """How candidates are laid out; a task file may set any of these in `object.grasp_generation`."""

    __pydantic_config__ = FORBID
    # m between grasps along a long part; at least 1 cm (finer ones only give near-duplicates, and
    # a 1e-9 spacing asked for 1e9 candidates)
    spacing: Annotated[float, Strict(), Field(ge=MIN_SPACING, allow_inf_nan=False)] = 0.25
    # rad: approaches square to the part and turned about the closing axis toward either end of
    # it (a wrist turned along a leg follows it further as it swings)
    tilts: Annotated[tuple[Float, ...], Field(max_length=MAX_TILTS)] = (0.0, math.pi / 4, -math.pi / 4)
    around: positive_int(MAX_AROUND) = 4  # approach directions around a cylinder's or a mesh pair's closing axis
    edge_fill: Fraction = 0.75  # share of the pads' depth a deep part (an edge) fills
    mesh_samples: positive_int(MAX_MESH_SAMPLES) = 200  # surface points drawn per mesh
    dedupe_distance: NonNegativeFloat = 0.02  # m: grasps closer than this ...
    dedupe_angle: NonNegativeFloat = math.radians(20.0)  # ... and turned less than this (rad) are the same
    end_grasps: Bool = False  # also grasp long parts end-on (from along their length)
    # At most this many grasps per link, the most different ones (farthest-point order over
    # position and turn): every grasp multiplies the stance graph's branching. 0: no cap.
    max_per_link: NonNegativeInt = 12
    turn_weight: NonNegativeFloat = 0.1  # m per rad of turn when comparing two grasps of a link


@dataclass(frozen=True)
class Generated:
    """One generated grasp: the grasp point, how it was made, and the part's width between the pads."""

    grasp: GraspPoint
    note: str
    width: float  # m


@dataclass(frozen=True)
class _Candidate:
    link: str
    shape: str
    pose: np.ndarray = field(compare=False)  # 4x4 tool frame in the link frame
    note: str = ""
    width: float = 0.0  # m across the part between the pads


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def _axis_label(v: np.ndarray) -> str:
    k = int(np.argmax(np.abs(v)))
    return ("-" if v[k] < 0 else "+") + "xyz"[k] if abs(v[k]) > 0.999 else "(" + " ".join(f"{x:+.2f}" for x in v) + ")"


class _Generator:
    def __init__(self, gripper: GripperGeometry, settings: GenerationSettings):
        self.g = gripper
        self.s = settings

    def _place(self, shape: Shape, link: str, centre, approach, closing, along_len, along, note,
               edge: bool = True, width: float | None = None) -> list[_Candidate]:
        """Candidates with the part's centre (shape frame) between the pads, stepped along `along`.

        `edge`: a part deeper than the pads is held by its edge (a flat face across the approach);
        otherwise (a round part) its middle stays at the pads' middle. `width`: the part's width
        between the pads (default: the whole shape's along the closing axis).
        """
        R_shape, t_shape = shape.pose[:3, :3], shape.pose[:3, 3]
        a, c = R_shape @ approach, R_shape @ closing
        centre = R_shape @ centre + t_shape
        along = R_shape @ along
        width = 2 * shape.extent(c) if width is None else width
        (x0, x1), (z0, z1) = self.g.pad(width)
        depth = 2 * _chord(shape, centre, a)
        if depth <= x1 - x0 or not edge:  # thin along the approach: the part's middle at the pads' middle
            offset = (x0 + x1) / 2
        else:  # deep: an edge, pushed edge_fill into the pads (the palm stays off it)
            offset = depth / 2 + x1 - self.s.edge_fill * (x1 - x0)
        free = along_len / 2 - (z1 - z0) / 2
        n = int(math.floor(2 * free / self.s.spacing)) + 1 if free > 0 else 1
        out = []
        orders = [c] if self.g.flip_equivalent else [c, -c]
        for k in range(n):
            t = (k - (n - 1) / 2) * self.s.spacing
            p = centre - offset * a + t * along
            for cc in orders:
                T = np.eye(4)
                T[:3, :3] = self.g.tool_rotation(a, cc)
                T[:3, 3] = p
                out.append(_Candidate(link, shape.name, T, f"{note}, {t * 1000:+.0f} mm along", width))
        return out

    def box(self, b: Box, link: str) -> list[_Candidate]:
        out = []
        h = b.half
        e = np.eye(3)
        for k in range(3):  # closing across faces +-e_k
            if 2 * h[k] + 2 * self.g.clearance > self.g.max_opening:
                continue
            for m in range(3):  # the part's run (tool z before tilting)
                if m == k:
                    continue
                n = 3 - k - m
                end_on = h[n] > h[m]  # approaching along the longer side is from the part's end
                if end_on and not self.s.end_grasps:
                    continue
                for sign in (1.0, -1.0):
                    a0, c = sign * e[n], e[k]
                    z0 = np.cross(a0, c)
                    for tilt in self.s.tilts:  # turned about the closing axis, toward one end of the run
                        a = math.cos(tilt) * a0 + math.sin(tilt) * z0
                        note = f"{b.name}: across its {'xyz'[k]}, approach {_axis_label(a)}"
                        out += self._place(b, link, np.zeros(3), a, c, 2 * h[m], e[m], note)
        return out

    def cylinder(self, cyl: Cylinder, link: str) -> list[_Candidate]:
        out = []
        zaxis = np.array([0.0, 0.0, 1.0])
        psis = [2 * math.pi * i / self.s.around for i in range(self.s.around)]
        if 2 * cyl.radius + 2 * self.g.clearance <= self.g.max_opening:
            for psi in psis:  # from the side, across the diameter
                a = -np.array([math.cos(psi), math.sin(psi), 0.0])
                c = np.cross(zaxis, a)
                out += self._place(cyl, link, np.zeros(3), a, c, cyl.length, zaxis,
                                   f"{cyl.name}: across the diameter, from {math.degrees(psi):.0f} deg around", edge=False)
        if cyl.length + 2 * self.g.clearance <= self.g.max_opening:
            for psi in psis:  # a disk: across its faces, from its rim
                a = -np.array([math.cos(psi), math.sin(psi), 0.0])
                out += self._place(cyl, link, np.zeros(3), a, zaxis, 0.0, np.cross(a, zaxis),
                                   f"{cyl.name}: across its flat faces, from {math.degrees(psi):.0f} deg around")
        return out

    def sphere(self, sph: Sphere, link: str) -> list[_Candidate]:
        if 2 * sph.radius + 2 * self.g.clearance > self.g.max_opening:
            return []
        out = []
        e = np.eye(3)
        for n in range(3):
            for sign in (1.0, -1.0):
                a, c = sign * e[n], e[(n + 1) % 3]
                out += self._place(sph, link, np.zeros(3), a, c, 0.0, np.cross(a, c),
                                   f"{sph.name}: approach {_axis_label(a)}", edge=False)
        return out

    def mesh(self, mesh: Mesh, link: str) -> list[_Candidate]:
        """Antipodal pairs from surface samples: a point, the first surface across from it along its
        normal, the normals there opposed within the pads' face tolerance."""

        rng = np.random.default_rng(int.from_bytes(hashlib.sha1(f"{link}/{mesh.name}".encode()).digest()[:8], "little"))
        a_, b_, c_ = mesh.corners
        area = np.linalg.norm(np.cross(b_ - a_, c_ - a_), axis=1) / 2
        if area.sum() <= 0:
            return []
        tri = rng.choice(len(area), size=self.s.mesh_samples, p=area / area.sum())
        u, v = rng.random(self.s.mesh_samples), rng.random(self.s.mesh_samples)
        flip = u + v > 1
        u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
        pts = a_[tri] + u[:, None] * (b_[tri] - a_[tri]) + v[:, None] * (c_[tri] - a_[tri])
        # Thin the samples to one per dedupe_distance: nearer ones would only give near-duplicates.
        keep: list[int] = []
        for i in range(len(pts)):
            if not keep or np.min(np.linalg.norm(pts[keep] - pts[i], axis=1)) >= self.s.dedupe_distance:
                keep.append(i)
        pts, tri = pts[keep], tri[keep]
        normals = mesh.normals()
        ident = Mesh(mesh.name, np.eye(4), mesh.vertices, mesh.triangles)  # the mesh in its own frame
        out = []
        for p, ti in zip(pts, tri):
            n = normals[ti]
            for d in (-n, n):  # into the part, whichever way the file winds its triangles
                s, hit = ident._hits((p + 1e-6 * d)[None, :], d)
                row = np.where(hit[0] & (s[0] > 1e-5), s[0], np.inf)
                if np.isfinite(row).sum() % 2 == 0:  # an even number of crossings ahead: d leads outside
                    continue
                j = int(np.argmin(row))
                width = float(row[j])
                if width + 2 * self.g.clearance > self.g.max_opening:
                    break
                if math.acos(min(1.0, abs(float(normals[j] @ d)))) > FACE_TOL:
                    break
                centre = p + d * width / 2
                ref = np.eye(3)[int(np.argmin(np.abs(d)))]
                e1 = _unit(np.cross(d, ref))
                e2 = np.cross(d, e1)
                for i in range(self.s.around):
                    psi = 2 * math.pi * i / self.s.around
                    a = math.cos(psi) * e1 + math.sin(psi) * e2
                    out += self._place(ident, link, centre, a, d, 0.0, np.cross(a, d),
                                       f"{mesh.name}: surface pair {width * 1000:.0f} mm apart", width=width)
                break
        # The candidates were placed in the mesh's own frame: move them into the link's.
        return [_Candidate(c.link, mesh.name, mesh.pose @ c.pose, c.note, c.width) for c in out]


def _chord(shape: Shape, point: np.ndarray, d: np.ndarray) -> float:
    """Half the length of the shape's chord through `point` (link frame) along d, 0 if it misses."""
    s = shape.spans(point[None, :], d)[0]
    return 0.0 if np.isnan(s[0]) else float(s[1] - s[0]) / 2


def _clear(cands: list[_Candidate], gripper: GripperGeometry, obj: ArticulatedObject,
           shapes: dict[str, list[Shape]], configs: list[tuple[float, ...]]) -> np.ndarray:
    """Per candidate: is the hand's corridor clear of the object and the floor in some configuration?"""
    if gripper.hand is None:
        return np.ones(len(cands), dtype=bool)
    (x0, y0, z0), (x1, y1, z1) = gripper.hand
    A, C = np.array(gripper.approach_axis, float), np.array(gripper.closing_axis, float)
    Z = np.cross(A, C)
    # Lines through the hand box, parallel to the approach, from its front face to its back.
    offsets = [y * C + z * Z for y in (y0, (y0 + y1) / 2, y1) for z in (z0, (z0 + z1) / 2, z1)]
    starts_tool = np.array([x1 * A + o for o in offsets])  # (k, 3)
    length = x1 - x0
    clear_any = np.zeros(len(cands), dtype=bool)
    for q in configs:
        poses = obj.link_poses(q)
        T = np.array([poses[c.link] @ c.pose for c in cands])  # (n, 4, 4) tool in world
        starts = np.einsum("nij,kj->nki", T[:, :3, :3], starts_tool) + T[:, None, :3, 3]  # (n, k, 3)
        back = -(T[:, :3, :3] @ A)  # (n, 3): from the pads back toward the arm
        ends = starts + length * back[:, None, :]
        blocked = (ends[..., 2] < 0).any(axis=1) | (starts[..., 2] < 0).any(axis=1)
        n_lines = len(offsets)
        for link, ss in shapes.items():
            W = poses[link]
            o = (starts.reshape(-1, 3) - W[:3, 3]) @ W[:3, :3]  # into the link frame
            dirs = back @ W[:3, :3]
            for i in np.nonzero(~blocked)[0]:
                rows = o[i * n_lines:(i + 1) * n_lines]
                for sh in ss:
                    sp = sh.spans(rows, dirs[i])
                    if np.any(~np.isnan(sp[:, 0]) & (sp[:, 1] > 0) & (sp[:, 0] < length)):
                        blocked[i] = True
                        break
        clear_any |= ~blocked
    return clear_any


def generate(urdf_text: str, gripper: GripperGeometry, settings: GenerationSettings = GenerationSettings(),
             obj: ArticulatedObject | None = None, base: Path | None = None,
             calib=None, toward=None) -> list[Generated]:
    """Grasp points (each with how it was made and its width) for every link of the URDF that
    the gripper can hold and approach. Ids are `<link>_<nn>`, numbered in generation order.

    `obj` gives the configurations the hand's corridor is checked in (its named ones, else its
    joints at zero within their limits). `toward` (a world point, where the robot stands)
    picks which mirror image of a mirror-symmetric object's list the per-link cap keeps: the
    chair from its left side gets the mirror image of what its right side gets. Raises
    NoGraspError when no grasp fits (its message starts `grasps: auto:`, for the caller to put
    after the file and section).
    """

    obj = obj or ArticulatedObject(urdf_text)
    shapes = link_shapes(urdf_text, base)
    gen = _Generator(gripper, settings)
    cands: list[_Candidate] = []
    for link in sorted(shapes):
        for sh in shapes[link]:
            kind = {Box: gen.box, Cylinder: gen.cylinder, Sphere: gen.sphere, Mesh: gen.mesh}[type(sh)]
            cands += kind(sh, link)
    proposed = len(cands)
    axes = (_axis_index(gripper.approach_axis), _axis_index(gripper.closing_axis))
    held = [c for c in cands if not fit_grasp(GraspPoint("candidate", c.link, tuple(c.pose[:3, 3]),
                                                         rpy_of(c.pose[:3, :3])), shapes[c.link], calib, axes).problems]
    configs = list(obj.named.values()) or [tuple(np.clip(0.0, obj.lower, obj.upper))]
    ok = _clear(held, gripper, obj, shapes, configs) if held else np.zeros(0, dtype=bool)
    kept = [c for c, good in zip(held, ok) if good]
    kept = _dedupe(kept, settings)
    if settings.max_per_link:
        picked = []
        for link in sorted({c.link for c in kept}):
            mine = [i for i, c in enumerate(kept) if c.link == link]
            picked += [mine[j] for j in _most_different([kept[i] for i in mine], settings)]
        if toward is not None and len(picked) < len(kept):  # the cap chose
            # Farthest-point sampling from the first candidate is not mirror-symmetric: where the
            # object is (the chair about its middle), a robot on a plane's positive side gets the
            # mirror image of the list a robot at the mirrored point gets (distances are
            # mirror-invariant, so the mirrored list's picks are these picks' images).
            where = np.linalg.inv(obj.link_poses(configs[0])[obj.base_link]) @ np.append(np.asarray(toward, float), 1.0)
            for match in _mirrors(kept, settings, gripper, obj, configs[0], [k for k in range(3) if where[k] > 1e-9]):
                picked = [int(match[i]) for i in picked]
        kept = [kept[i] for i in sorted(picked)]
    if not kept:
        opening = (f"the gripper opens {gripper.max_opening * 1000:.0f} mm and keeps "
                   f"{gripper.clearance * 1000:.0f} mm clearance each side")
        if not any(shapes.values()):
            why = "no link has collision geometry"
        elif not held:
            why = (f"no part fits between the pads ({proposed} pairs proposed): {opening}, and the "
                   f"thinnest part is {min_part(shapes) * 1000:.0f} mm across")
        else:
            why = (f"{len(held)} fit the gripper, but the hand behind the pads hits the object or the "
                   "floor in every named configuration")
        raise NoGraspError(f"grasps: auto: no grasp generated: {why}")
    out: list[Generated] = []
    count: dict[str, int] = {}
    for c in kept:
        k = count.get(c.link, 0)
        count[c.link] = k + 1
        gid = f"{c.link}_{k:02d}"
        out.append(Generated(GraspPoint(gid, c.link, tuple(round(float(v), 5) for v in c.pose[:3, 3]),
                                        tuple(round(v, 5) for v in rpy_of(c.pose[:3, :3]))), c.note, c.width))
    return out


def generate_grasps(urdf_text: str, gripper: GripperGeometry, settings: GenerationSettings = GenerationSettings(),
                    obj: ArticulatedObject | None = None, base: Path | None = None,
                    calib=None, toward=None) -> dict[str, GraspPoint]:
    """Grasp points (id -> GraspPoint) for every link that the gripper can hold and approach (see `generate`)."""
    return {g.grasp.id: g.grasp for g in generate(urdf_text, gripper, settings, obj, base, calib, toward)}


def min_part(shapes: dict[str, list[Shape]]) -> float:
    """The thinnest any shape is along any of its frame's axes (a box's smallest side, ...)."""
    best = math.inf
    for ss in shapes.values():
        for sh in ss:
            R = sh.pose[:3, :3]
            best = min(best, min(2 * sh.extent(R[:, k]) for k in range(3)))
    return best


def _mirrors(cands: list[_Candidate], s: GenerationSettings, gripper: GripperGeometry, obj: ArticulatedObject,
             q, axes) -> list[np.ndarray]:
    """The object's mirror symmetries as its candidates show them: for each plane through the
    root link's origin square to one of its `axes` that maps every candidate (with the object
    at q) onto another of the same link (within the dedupe distance and angle), the index of
    each candidate's mirror image.

    A mirrored tool frame keeps its approach and closing axes reflected and turns its third
    axis round (so it stays a rotation); a gripper whose half-turn about the approach is the
    same grasp matches either finger order."""
    poses = obj.link_poses(q)
    root = np.linalg.inv(poses[obj.base_link])
    W = np.array([root @ poses[c.link] @ c.pose for c in cands])  # in the root link's frame
    P, R = W[:, :3, 3], W[:, :3, :3]
    A, C = np.array(gripper.approach_axis, float), np.array(gripper.closing_axis, float)
    Z = np.cross(A, C)
    F = np.eye(3) - 2 * np.outer(Z, Z)  # the tool's third axis reversed
    turns = [np.eye(3)] + ([2 * np.outer(A, A) - np.eye(3)] if gripper.flip_equivalent else [])
    links = np.array([c.link for c in cands])
    out = []
    for k in axes:
        S = np.eye(3)
        S[k, k] = -1.0
        PM = P @ S
        RM = np.einsum("ij,njk,kl->nil", S, R, F)
        match = np.full(len(cands), -1)
        for i in range(len(cands)):
            near = np.nonzero((np.linalg.norm(P - PM[i], axis=1) <= s.dedupe_distance) & (links == links[i]))[0]
            for j in near:
                if any(math.acos(max(-1.0, min(1.0, (np.trace(R[j].T @ RM[i] @ H) - 1) / 2))) < s.dedupe_angle
                       for H in turns):
                    match[i] = j
                    break
            if match[i] < 0:
                break
        if (match >= 0).all():
            out.append(match)
    return out


def _most_different(cands: list[_Candidate], s: GenerationSettings) -> list[int]:
    """Which of a link's candidates to keep, at most `s.max_per_link`: farthest-point sampling
    from the first, each pick the candidate furthest (position, plus turn weighted by
    `turn_weight`) from all picked so far. Ties go to the earlier candidate."""
    n = s.max_per_link
    if len(cands) <= n:
        return list(range(len(cands)))
    P = np.array([c.pose[:3, 3] for c in cands])
    R = np.array([c.pose[:3, :3] for c in cands])

    def distance(i: int) -> np.ndarray:
        cos = (np.einsum("kij,ij->k", R, R[i]) - 1) / 2
        return np.linalg.norm(P - P[i], axis=1) + s.turn_weight * np.arccos(np.clip(cos, -1, 1))

    picked = [0]
    nearest = distance(0)
    while len(picked) < n:
        i = int(np.argmax(nearest))
        picked.append(i)
        nearest = np.minimum(nearest, distance(i))
    return picked


def _dedupe(cands: list[_Candidate], s: GenerationSettings) -> list[_Candidate]:
    kept: list[_Candidate] = []
    for c in cands:
        dup = False
        for k in kept:
            if k.link != c.link or np.linalg.norm(k.pose[:3, 3] - c.pose[:3, 3]) > s.dedupe_distance:
                continue
            cos = (np.trace(k.pose[:3, :3].T @ c.pose[:3, :3]) - 1) / 2
            if math.acos(max(-1.0, min(1.0, cos))) < s.dedupe_angle:
                dup = True
                break
        if not dup:
            kept.append(c)
    return kept
