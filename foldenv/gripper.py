"""The PR2's parallel gripper: finger angle <-> pad gap, the pads, and how a grasp fits.

The finger joints move together as the URDF's mimic tags say (the real gripper's linkage):
one angle `theta` sets them all. What `theta` means in metres is measured once per process
from the real meshes in pybullet (rays from the tool frame's centre line onto the
fingertips), not taken from a constant.

A grasp fits when the pads close flat on a face of the held link: `fit_grasp` measures the
part between the pads from the link's collision shapes (foldenv.geometry) (along the closing axis, tool y) and
gives the closing angle (pads on the part's surface), the opening that clears the part,
and what is wrong with the grasp (shallow, across a tube's diagonal, wider than the
gripper opens, off-centre).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from foldenv import geometry
from foldenv.geometry import Box, Shape
from foldenv.grasps import GraspPoint
from foldenv.robot import PREFIX

MIN_COVERAGE = 0.5  # the part must lie between the pads over at least this share of their area
FACE_TOL = math.radians(10.0)  # pads closing more than this off a face's normal meet its edges
CENTRE_TOL = 2e-3  # m: a part further off the tool frame's centre is pushed by one pad first
CLEARANCE = 0.01  # m each side between pad and part when approaching or retreating
DRIVER = "l_finger_joint"  # the joint the others mimic


def pad_links(arm: str) -> tuple[str, str]:
    """The two links whose inner faces are the pads: the only ones allowed to touch what is held."""
    return (f"{PREFIX[arm]}_gripper_l_finger_tip_link", f"{PREFIX[arm]}_gripper_r_finger_tip_link")


@lru_cache(maxsize=1)
def finger_linkage() -> dict[str, tuple[str, float, float]]:
    """Per arm, finger joint name -> (arm, multiplier, offset) of the driving angle, from the URDF."""
    from foldenv.assets import pr2_urdf

    root = ET.parse(pr2_urdf()).getroot()
    out = {}
    for arm, pre in PREFIX.items():
        driver = f"{pre}_gripper_{DRIVER}"
        out[driver] = (arm, 1.0, 0.0)
        for j in root.iter("joint"):
            m = j.find("mimic")
            if m is not None and m.get("joint") == driver:
                out[j.get("name")] = (arm, float(m.get("multiplier", 1)), float(m.get("offset", 0)))
    return out


@dataclass(frozen=True)
class Calibration:
    """Measured on the meshes: for each finger angle, the pads' half-gap and their extent in the tool frame."""

    theta: np.ndarray  # rad, increasing
    half_gap: np.ndarray  # m from the tool frame's centre line to each pad's face
    pad_x: np.ndarray  # (n, 2) m: the flat pad's span along the approach axis
    pad_z: np.ndarray  # (n, 2) m: its span along tool z

    @property
    def open(self) -> float:
        return float(self.theta[-1])

    def gap(self, theta: float) -> float:
        return 2.0 * float(np.interp(theta, self.theta, self.half_gap))

    def angle_for_gap(self, gap: float) -> float:
        """The finger angle at which the pads are `gap` apart (clipped to the joint's range)."""
        return float(np.interp(gap / 2.0, self.half_gap, self.theta))

    def pad(self, theta: float) -> tuple[tuple[float, float], tuple[float, float]]:
        x = tuple(float(np.interp(theta, self.theta, self.pad_x[:, k])) for k in range(2))
        z = tuple(float(np.interp(theta, self.theta, self.pad_z[:, k])) for k in range(2))
        return x, z  # type: ignore[return-value]


@lru_cache(maxsize=1)
def calibration() -> Calibration:
    """Measure the right gripper (the left is the same mesh) in a pybullet client of its own."""
    import pybullet as p

    from foldenv.assets import pr2_urdf, suppress_stdout
    from foldenv.world import bullet_pose

    c = p.connect(p.DIRECT)
    try:
        with suppress_stdout():
            robot = p.loadURDF(str(pr2_urdf()), useFixedBase=True, physicsClientId=c)
        joints = {p.getJointInfo(robot, j, physicsClientId=c)[1].decode(): j for j in range(p.getNumJoints(robot, physicsClientId=c))}
        links = {p.getJointInfo(robot, j, physicsClientId=c)[12].decode(): j for j in joints.values()}
        drive = [(joints[n], m, o) for n, (arm, m, o) in finger_linkage().items() if arm == "right"]
        upper = p.getJointInfo(robot, joints[f"r_gripper_{DRIVER}"], physicsClientId=c)[9]
        pad = links[pad_links("right")[0]]  # the +y pad
        tool = links["r_gripper_tool_frame"]
        xs = np.arange(-0.045, 0.045, 0.0005)
        zs = np.arange(-0.025, 0.025, 0.0005)
        thetas = np.linspace(0.0, upper, 56)
        half, px, pz = [], [], []
        for th in thetas:
            for j, m, o in drive:
                p.resetJointState(robot, j, m * th + o, physicsClientId=c)
            s = p.getLinkState(robot, tool, computeForwardKinematics=True, physicsClientId=c)
            T = bullet_pose(s[4], s[5])

            def cast(points):
                pts = np.array([[x, 0.0, z, 1.0] for x, z in points])
                ends = pts.copy()
                ends[:, 1] = 0.08
                hits = p.rayTestBatch((pts @ T.T)[:, :3].tolist(), (ends @ T.T)[:, :3].tolist(), physicsClientId=c)
                return np.array([h[2] * 0.08 if h[0] == robot and h[1] == pad and h[2] > 0 else np.inf for h in hits])

            y = cast([(x, 0.0) for x in xs])
            face = y.min()
            on = np.abs(y - face) < 3e-4  # the flat face, not the rounded ends
            x0, x1 = xs[on].min(), xs[on].max()
            yz = cast([((x0 + x1) / 2, z) for z in zs])
            onz = np.abs(yz - face) < 3e-4
            half.append(face)
            px.append((x0, x1))
            pz.append((zs[onz].min(), zs[onz].max()))
    finally:
        p.disconnect(c)
    half = np.array(half)
    # Nearly shut, the fingertip meshes pass through each other and a ray from the centre line
    # starts inside one: keep the range where the gap grows with the angle.
    bad = np.nonzero(np.diff(half) <= 0)[0]
    keep = slice(int(bad[-1]) + 1 if len(bad) else 0, None)
    return Calibration(thetas[keep], half[keep], np.array(px)[keep], np.array(pz)[keep])


# What grasp generation needs beyond the calibration (foldenv.grasp_generation.gripper_geometry).
# The hand behind the pads, a box (lo, hi) in the tool frame: the palm (gripper_palm.stl spans
# x -0.151..-0.055, y +-0.05, z +-0.024 there) and the wrist behind it, to 0.30 m back.
HAND = ((-0.30, -0.05, -0.024), (-0.055, 0.05, 0.024))
# The fingers are mirror images and wrist_roll is continuous: a grasp turned half a turn
# about the approach is the same grasp.
FLIP_EQUIVALENT = True


# The part between the pads --------------------------------------------------------------
def link_shapes(urdf_text: str, base: Path | None = None) -> dict[str, list[Shape]]:
    """Each link's collision shapes (foldenv.geometry): what the pads can close on."""
    return geometry.link_shapes(urdf_text, base)


@dataclass(frozen=True)
class GraspFit:
    """How the gripper holds a grasp: closing angle (pads on the part), clearing angle, problems."""

    grasp: str
    width: float  # m: the pads' gap when they touch the part
    closed: float  # rad
    clear: float  # rad: the part plus CLEARANCE each side
    coverage: float  # share of the pad area with the part between the pads
    problems: tuple[str, ...] = field(default=())


def fit_grasp(g: GraspPoint, shapes: list[Shape] | None, calib: Calibration | None = None) -> GraspFit:
    """How the gripper holds grasp g on a link made of `shapes` (foldenv.geometry, in the link's frame)."""
    calib = calib or calibration()
    if not shapes:
        return GraspFit(g.id, calib.gap(calib.open), calib.open, calib.open, 0.0,
                        (f"link {g.link} has no collision geometry: its width cannot be measured",))
    G = g.pose()
    y = G[:3, 1]
    max_half = calib.half_gap[-1]
    theta = calib.angle_for_gap(0.03)
    for _ in range(3):  # the pads slide along x as they close: settle their span
        (x0, x1), (z0, z1) = calib.pad(theta)
        xs = np.linspace(x0, x1, 33)
        zs = np.linspace(z0, z1, 5)
        pts = np.array([[x, 0.0, z, 1.0] for x in xs for z in zs]) @ G.T
        touched = []
        for b in shapes:
            s = b.spans(pts[:, :3], y)
            hit = ~np.isnan(s[:, 0]) & (s[:, 1] > -max_half) & (s[:, 0] < max_half)
            if hit.any():
                touched.append((b, s, hit))
        if not touched:
            return GraspFit(g.id, 0.0, calib.open, calib.open, 0.0, (f"no part of {g.link} lies between the pads",))
        lo = np.nanmin(np.where(np.stack([h for _, _, h in touched]), np.stack([s[:, 0] for _, s, _ in touched]), np.inf), axis=0)
        hi = np.nanmax(np.where(np.stack([h for _, _, h in touched]), np.stack([s[:, 1] for _, s, _ in touched]), -np.inf), axis=0)
        between = np.isfinite(lo)
        reach = np.maximum(-lo[between], hi[between])
        half = float(reach.max())
        theta = calib.angle_for_gap(2 * half)
    problems = []
    coverage = float(between.mean())
    if coverage < MIN_COVERAGE:
        problems.append(f"shallow: the part lies between the pads over {coverage:.0%} of their area "
                        f"(at least {MIN_COVERAGE:.0%} needed)")
    if half > max_half:
        problems.append(f"the part is {2 * half * 1000:.0f} mm wide, more than the gripper opens "
                        f"({2 * max_half * 1000:.0f} mm)")
    off = (float(hi[between].max()) + float(lo[between].min())) / 2
    if abs(off) > CENTRE_TOL:
        problems.append(f"off-centre: the part's middle is {off * 1000:.1f} mm from the tool frame along the closing axis")
    for b, _, hit in touched:
        tilt = b.tilt(pts[hit, :3].mean(axis=0), y)  # where the pads meet this shape, on average
        if tilt > FACE_TOL:
            what = "at an angle to"
            if isinstance(b, Box):
                square = np.sort(b.half)
                if abs(square[0] - square[1]) < 1e-6 and tilt > math.radians(35):
                    what = "across the diagonal of"
            problems.append(f"closes {what} {b.name} ({math.degrees(tilt):.0f} deg off its faces): the pads meet its edges")
    width = 2 * half
    return GraspFit(g.id, width, calib.angle_for_gap(width), calib.angle_for_gap(width + 2 * CLEARANCE),
                    coverage, tuple(problems))


def fit_grasps(grasps: dict[str, GraspPoint], urdf_text: str, calib: Calibration | None = None, *,
               base: Path | None = None) -> dict[str, GraspFit]:
    """Each grasp's fit; `base` is the URDF's folder (for relative mesh files)."""
    shapes = link_shapes(urdf_text, base)
    return {gid: fit_grasp(g, shapes.get(g.link), calib) for gid, g in grasps.items()}


def grasp_problems(grasps: dict[str, GraspPoint], urdf_text: str, calib: Calibration | None = None, *,
                   base: Path | None = None) -> list[str]:
    """One line per grasp that the gripper cannot hold honestly (empty when all fit)."""
    return [f"grasp {gid}: {'; '.join(f.problems)}" for gid, f in fit_grasps(grasps, urdf_text, calib, base=base).items()
            if f.problems]
