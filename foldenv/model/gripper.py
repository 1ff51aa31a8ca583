"""A parallel gripper: driven finger value <-> pad gap, the pads, and how a grasp fits.

Which joints, links and axes make a gripper comes from the robot file
(`foldenv.model.robots.Gripper`): one driven finger joint, the joints that follow it (the URDF's
mimic tags: the real gripper's linkage), two pad links and the tool frame's approach and
closing axes. Whether the fingers open toward the driven joint's upper or lower limit, and
whether they turn (the PR2's) or slide, is measured, not assumed. What a value means in metres is measured once per
process from the real meshes in pybullet (rays from the tool frame's centre line along the
closing axis onto the pads), not taken from a constant.

A grasp fits when the pads close flat on a face of the held link: `fit_grasp` measures the
part between the pads from the link's collision shapes (foldenv.model.geometry; along the closing axis) and gives
the closing value (pads on the part's surface), the opening that clears the part, and what
is wrong with the grasp (shallow, across a tube's diagonal, wider than the gripper opens,
off-centre).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from foldenv.core.assets import suppress_stdout
from foldenv.core.bullet import body_names
from foldenv.core.bullet import pybullet as p
from foldenv.core.loader import ConfigError
from foldenv.core.transforms import bullet_pose
from foldenv.model import geometry
from foldenv.model.geometry import Box, Shape
from foldenv.model.grasps import GraspPoint
from foldenv.model.robots import load_robot

MIN_COVERAGE = 0.5  # the part must lie between the pads over at least this share of their area
FACE_TOL = math.radians(10.0)  # pads closing more than this off a face's normal meet its edges
CENTRE_TOL = 2e-3  # m: a part further off the tool frame's centre is pushed by one pad first
CLEARANCE = 0.01  # m each side between pad and part when approaching or retreating
# Where the pads are looked for around the tool frame (m): along the approach axis, the third
# axis, and along the closing axis from the centre line (rays this long).
SEARCH_APPROACH = 0.045
SEARCH_SIDE = 0.025
SEARCH_GAP = 0.08


@dataclass(frozen=True)
class Calibration:
    """Measured on the meshes: per driven finger value, the pads' half-gap and their extent in the tool frame."""

    theta: np.ndarray  # driven joint value (rad or m), from the most closed measured to fully open
    half_gap: np.ndarray  # m from the tool frame's centre line to each pad's face, increasing
    pad_x: np.ndarray  # (n, 2) m: the flat pad's span along the approach axis
    pad_z: np.ndarray  # (n, 2) m: its span along the third axis

    @property
    def open(self) -> float:
        return float(self.theta[-1])

    def _xp(self) -> tuple[np.ndarray, slice]:
        """The values in increasing order (np.interp needs it): reversed when opening lowers the value."""
        return (self.theta, slice(None)) if self.theta[-1] >= self.theta[0] else (self.theta[::-1], slice(None, None, -1))

    def gap(self, theta: float) -> float:
        xp, o = self._xp()
        return 2.0 * float(np.interp(theta, xp, self.half_gap[o]))

    def angle_for_gap(self, gap: float) -> float:
        """The finger value at which the pads are `gap` apart (clipped to the joint's range)."""
        return float(np.interp(gap / 2.0, self.half_gap, self.theta))

    def pad(self, theta: float) -> tuple[tuple[float, float], tuple[float, float]]:
        xp, o = self._xp()
        x = tuple(float(np.interp(theta, xp, self.pad_x[o, k])) for k in range(2))
        z = tuple(float(np.interp(theta, xp, self.pad_z[o, k])) for k in range(2))
        return x, z  # type: ignore[return-value]


def _tool_point(a: float, c: float, t: float, approach: int, closing: int) -> list[float]:
    """A point of the tool frame from its approach, closing and third coordinates."""
    out = [0.0, 0.0, 0.0, 1.0]
    out[approach], out[closing], out[3 - approach - closing] = a, c, t
    return out


@cache
def calibration(robot_file: Path, arm: str) -> Calibration:
    """Measure one arm's gripper in a pybullet client of its own."""

    model = load_robot(robot_file)
    grip = model.arm(arm).gripper
    ax, cl = grip.approach_axis, grip.closing_axis
    c = p.connect(p.DIRECT)
    try:
        with suppress_stdout():
            robot = p.loadURDF(str(model.bullet_urdf()), useFixedBase=True, physicsClientId=c)
        links, joints = body_names(robot, c)
        drive = [(joints[n], m, o) for n, m, o in grip.linkage()]
        pads = {links[n] for n in grip.pad_links}
        tool = links[grip.tool_frame]
        tool_in_link = model.arm(arm).tool_in_link()
        xs = np.arange(-SEARCH_APPROACH, SEARCH_APPROACH, 0.0005)
        zs = np.arange(-SEARCH_SIDE, SEARCH_SIDE, 0.0005)
        thetas = np.linspace(grip.lower, grip.upper, 56)
        half, px, pz = [], [], []
        for th in thetas:
            for j, m, o in drive:
                p.resetJointState(robot, j, m * th + o, physicsClientId=c)
            s = p.getLinkState(robot, tool, computeForwardKinematics=True, physicsClientId=c)
            T = bullet_pose(s[4], s[5]) @ tool_in_link

            def cast(points):
                pts = np.array([_tool_point(x, 0.0, z, ax, cl) for x, z in points])
                ends = pts.copy()
                ends[:, cl] = SEARCH_GAP
                hits = p.rayTestBatch((pts @ T.T)[:, :3].tolist(), (ends @ T.T)[:, :3].tolist(), physicsClientId=c)  # noqa: B023  (called in this iteration)
                return np.array([h[2] * SEARCH_GAP if h[0] == robot and h[1] in pads and h[2] > 0 else np.inf
                                 for h in hits])

            y = cast([(x, 0.0) for x in xs])
            face = y.min()
            if not np.isfinite(face):
                raise ConfigError(f"{robot_file}: arms.{arm}.gripper: no pad found within {SEARCH_GAP * 1000:.0f} mm "
                                 f"of the tool frame along its closing axis at finger value {th:.4f}")
            on = np.abs(y - face) < 3e-4  # the flat face, not the rounded ends
            x0, x1 = xs[on].min(), xs[on].max()
            yz = cast([((x0 + x1) / 2, z) for z in zs])
            onz = np.abs(yz - face) < 3e-4
            half.append(face)
            px.append((x0, x1))
            pz.append((zs[onz].min(), zs[onz].max()))
    finally:
        p.disconnect(c)
    half, px, pz = np.array(half), np.array(px), np.array(pz)
    if half[-1] < half[0]:  # the fingers open toward the joint's lower limit: order from closed to open
        thetas, half, px, pz = thetas[::-1], half[::-1], px[::-1], pz[::-1]
    # Nearly shut, fingertip meshes may pass through each other and a ray from the centre line
    # starts inside one: keep the range where the gap grows toward open.
    bad = np.nonzero(np.diff(half) <= 0)[0]
    keep = slice(int(bad[-1]) + 1 if len(bad) else 0, None)
    return Calibration(thetas[keep], half[keep], px[keep], pz[keep])


def calibration_of(grip) -> Calibration:
    """A robot file's gripper (`foldenv.model.robots.Gripper`) as measured on its meshes; cached."""
    return calibration(grip.robot_file, grip.arm)


def default_calibration() -> Calibration:
    """The default robot's first gripper (for checks that name no robot)."""

    model = load_robot()
    return calibration(model.file, model.arm_names[0])


# The part between the pads --------------------------------------------------------------
def link_shapes(urdf_text: str, base: Path | None = None) -> dict[str, list[Shape]]:
    """Each link's collision shapes (foldenv.model.geometry): what the pads can close on."""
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


def fit_grasp(g: GraspPoint, shapes: list[Shape] | None, calib: Calibration | None = None,
              axes: tuple[int, int] = (0, 1)) -> GraspFit:
    """How a gripper (its calibration; `axes`: the tool frame's approach and closing axes) holds g
    on a link made of `shapes` (foldenv.model.geometry, in the link's frame)."""
    calib = calib or default_calibration()
    ax, cl = axes
    if not shapes:
        return GraspFit(g.id, calib.gap(calib.open), calib.open, calib.open, 0.0,
                        (f"link {g.link} has no collision geometry: its width cannot be measured",))
    G = g.pose()
    y = G[:3, cl]
    max_half = calib.half_gap[-1]
    theta = calib.angle_for_gap(0.03)
    for _ in range(3):  # the pads slide along x as they close: settle their span
        (x0, x1), (z0, z1) = calib.pad(theta)
        xs = np.linspace(x0, x1, 33)
        zs = np.linspace(z0, z1, 5)
        pts = np.array([_tool_point(x, 0.0, z, ax, cl) for x in xs for z in zs]) @ G.T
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


def fit_grasps(grasps: dict[str, GraspPoint], urdf_text: str, calib: Calibration | None = None,
               gripper=None, *, base: Path | None = None) -> dict[str, GraspFit]:
    """Each grasp's fit for one gripper (`gripper`: a foldenv.model.robots.Gripper for its axes);
    `base`: the URDF's folder (for relative mesh files)."""
    shapes = link_shapes(urdf_text, base)
    axes = (0, 1) if gripper is None else (gripper.approach_axis, gripper.closing_axis)
    return {gid: fit_grasp(g, shapes.get(g.link), calib, axes) for gid, g in grasps.items()}


def grasp_problems(grasps: dict[str, GraspPoint], urdf_text: str, calib: Calibration | None = None,
                   gripper=None, *, base: Path | None = None) -> list[str]:
    """One line per grasp that the gripper cannot hold honestly (empty when all fit)."""
    return [f"grasp {gid}: {'; '.join(f.problems)}"
            for gid, f in fit_grasps(grasps, urdf_text, calib, gripper, base=base).items() if f.problems]
