"""Object state estimation: joint angles from observed link poses.

The object is perceived like another robot: markers fixed to its links at known offsets
give the links' world poses, and each revolute joint's angle is read off the rotation
between its two links (a prismatic joint's travel off their offset along its axis, below).
That rotation, taken relative to the joint frame at zero angle,

    R_rel = R_origin^T R_parent^T R_child,

is a rotation about the joint axis `a` only if the observation is perfect. As a unit
quaternion q = (w, v), the rotations the joint allows are {(cos t/2, sin t/2 a)}: the
unit circle in the plane spanned by (1, 0) and (0, a). Projecting q onto that plane,
w' = w and s' = v.a, gives the angle 2 atan2(s', w'); the component of q orthogonal to
the plane, v - (v.a) a, is what no joint angle explains (the residual).

A prismatic joint (a drawer) allows the child only a translation d a in the joint frame at
zero: d = a . p_rel, p_rel the child origin there; the rotation between the links and the
part of p_rel off the axis are what no travel explains (its residuals).

Joint axes, links and origins come from the URDF through `ArticulatedObject`, so
nothing here is chair-specific. Simulated markers read the truth from pybullet, a
kinematics engine independent of the pinocchio model the estimate uses.
"""

from __future__ import annotations

import math
import numbers
import tempfile
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from foldenv.core.assets import CONFIG_DIR, suppress_stdout
from foldenv.core.bullet import BulletClient, body_names
from foldenv.core.bullet import pybullet as p
from foldenv.core.loader import FORBID, ConfigError, Float, load
from foldenv.core.transforms import (  # noqa: F401  (perception's names for them, kept)
    UNIT_TOL,
    AxisProjection,
    PoseError,
    RotationError,
    bullet_pose,
    check_axis,
    check_pose,
    check_quaternion,
    check_rotation,
    pose_from_quaternion,
    project_onto_axis,
    quaternion_from_rotation,
    rotation_about,
    rotation_from_quaternion,
    wrap_angle,
)
from foldenv.model.articulated import ArticulatedObject
from foldenv.model.grasps import pose_matrix

LIMIT_TOL = 1e-6  # rad: an estimate this close outside a limit is within it (simulator rounding)


# Perception input or model is wrong; the message names what. One base with the pose checks of
# foldenv.core.transforms (RotationError, a bad axis), which perception raises on its input.
PerceptionError = PoseError


class UnknownLinkError(PerceptionError):
    """A link name the object does not have."""


class UnobservedJointError(PerceptionError):
    """A joint whose parent or child link was not observed; its angle is not guessed."""

    def __init__(self, message: str, report: ObservationReport | None = None):
        super().__init__(message)
        self.report = report


# The object's joints, as the estimate needs them -------------------------------------
@dataclass(frozen=True, eq=False)
class JointFrame:
    """A joint from the URDF: where its frame sits on the parent and its axis there."""

    name: str
    parent: str
    child: str
    origin: np.ndarray  # 4x4: joint frame at zero angle, in the parent link frame
    axis: np.ndarray  # unit axis in the joint frame (the URDF <axis>)
    offset: np.ndarray  # 4x4: child link frame in the joint frame (identity for URDF links)
    lower: float
    upper: float
    prismatic: bool = False  # its value is a travel in m along the axis, not an angle


def _joint_axis_in_joint_frame(obj: ArticulatedObject, jid: int, name: str) -> np.ndarray:
    # ArticulatedObject.joint_axis returns the axis rotated into the parent joint's
    # frame (jointPlacement.rotation @ axis); R_rel is in the joint's own frame, so undo it.
    R = obj.model.jointPlacements[jid].rotation
    a = R.T @ obj.joint_axis(name)
    return a / np.linalg.norm(a)


def joint_frames(obj: ArticulatedObject) -> tuple[JointFrame, ...]:
    """Every joint of `obj` (revolute or prismatic), in `obj.joint_names` order."""
    model = obj.model
    out = []
    for j in obj.joints:
        jid = model.getJointId(j.name)
        short = model.joints[jid].shortname()
        prismatic = "Prismatic" in short or short.startswith("JointModelP")
        if not prismatic and not ("Revolute" in short or short.startswith("JointModelR")):
            raise PerceptionError(f"joint {j.name!r} is {short}; only revolute and prismatic joints are estimated")
        parent_frame = model.frames[model.getFrameId(j.parent, pin.BODY)]
        child_frame = model.frames[model.getFrameId(j.child, pin.BODY)]
        # The parent link may sit on its pinocchio joint at an offset (merged fixed joints).
        origin = parent_frame.placement.inverse() * model.jointPlacements[jid]
        if parent_frame.parentJoint != model.parents[jid]:
            raise PerceptionError(f"joint {j.name!r}: link {j.parent!r} is not on its parent joint")
        out.append(JointFrame(
            j.name, j.parent, j.child, origin.homogeneous.copy(),
            _joint_axis_in_joint_frame(obj, jid, j.name), child_frame.placement.homogeneous.copy(),
            j.lower, j.upper, prismatic,
        ))
    return tuple(out)


# Estimation -----------------------------------------------------------------------
@dataclass(frozen=True)
class JointEstimate:
    joint: str
    # rad: the projected angle, the 2pi-turn nearest the limits, not clipped; for a prismatic
    # joint its travel in m (the name stays: callers read every joint's value from it)
    angle: float
    residual: float  # rad: rotation between the observation and the nearest allowed one
    position_residual: float  # m: observed child origin vs. where the joint puts it
    lower: float
    upper: float

    @property
    def within_limits(self) -> bool:
        return self.lower - LIMIT_TOL <= self.angle <= self.upper + LIMIT_TOL

    @property
    def clipped(self) -> float:
        """The angle held to the joint limits: what a planner can use."""
        return min(max(self.angle, self.lower), self.upper)


def _nearest_turn(angle: float, lower: float, upper: float) -> float:
    """Of angle + 2 pi k, the one inside [lower, upper], else the nearest to it (k = 0 on ties)."""
    def gap(a):
        return max(lower - a, 0.0, a - upper)

    candidates = [angle + 2 * math.pi * k for k in (0, -1, 1, -2, 2)]
    return min(candidates, key=gap)


def check_link_poses(obj: ArticulatedObject, link_poses: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    out = {}
    for link, T in link_poses.items():
        if link not in obj.link_names:
            raise UnknownLinkError(f"unknown link {link!r}; the object's links are {sorted(obj.link_names)}")
        out[link] = check_pose(T, f"pose of link {link!r}")
    return out


def estimate_joint(frame: JointFrame, link_poses: Mapping[str, np.ndarray]) -> JointEstimate:
    """One joint's angle from its parent's and child's world poses (validated 4x4)."""
    for role, link in (("parent", frame.parent), ("child", frame.child)):
        if link not in link_poses:
            raise UnobservedJointError(f"joint {frame.name!r} is unobserved: no pose for its {role} link {link!r}")
    Tp, Tc = link_poses[frame.parent], link_poses[frame.child]
    # Child link relative to the joint frame at zero angle, its URDF offset taken off.
    T_joint0 = Tp @ frame.origin
    if frame.prismatic:
        T_rel = np.linalg.inv(T_joint0) @ Tc @ np.linalg.inv(frame.offset)
        d = float(frame.axis @ T_rel[:3, 3])
        turn = math.acos(min(1.0, max(-1.0, (np.trace(_orthonormalize(T_rel[:3, :3])) - 1) / 2)))
        return JointEstimate(frame.name, d, turn, float(np.linalg.norm(T_rel[:3, 3] - d * frame.axis)),
                             frame.lower, frame.upper)
    R_rel = T_joint0[:3, :3].T @ Tc[:3, :3] @ frame.offset[:3, :3].T
    R_rel = _orthonormalize(R_rel)
    proj = project_onto_axis(quaternion_from_rotation(R_rel), frame.axis)
    angle = _nearest_turn(proj.angle, frame.lower, frame.upper)
    predicted = T_joint0[:3, 3] + T_joint0[:3, :3] @ rotation_about(frame.axis, angle) @ frame.offset[:3, 3]
    return JointEstimate(frame.name, angle, proj.residual, float(np.linalg.norm(Tc[:3, 3] - predicted)),
                         frame.lower, frame.upper)


def _orthonormalize(R: np.ndarray) -> np.ndarray:
    # Products of valid inputs drift only by rounding; snap back so the check stays strict.
    U, _, Vt = np.linalg.svd(R)
    return U @ Vt


def estimate_joints(obj: ArticulatedObject, link_poses: Mapping[str, np.ndarray],
                    frames: tuple[JointFrame, ...] | None = None) -> dict[str, JointEstimate | None]:
    """Every joint's estimate in joint order; None for a joint with a link not observed."""
    poses = check_link_poses(obj, link_poses)
    frames = joint_frames(obj) if frames is None else frames
    return {f.name: estimate_joint(f, poses) if f.parent in poses and f.child in poses else None
            for f in frames}


# Markers ----------------------------------------------------------------------------
@dataclass(frozen=True)
class Marker:
    """A fiducial fixed to a link: its pose in the link frame."""

    link: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]

    def pose(self) -> np.ndarray:
        return pose_matrix(self.xyz, self.rpy)


MARKER_DIR = CONFIG_DIR / "markers"
GENERIC_MARKER = ((0.03, 0.02, 0.01), (0.4, -0.3, 0.7))  # for links no marker file places


@dataclass(frozen=True)
class _Placement:
    __pydantic_config__ = FORBID
    xyz: tuple[Float, Float, Float]
    rpy: tuple[Float, Float, Float]


def load_markers(path: str | Path, obj: ArticulatedObject) -> dict[str, Marker]:
    """Marker placements from a YAML file (link -> {xyz, rpy}); ConfigError naming file and field."""
    placed = load(path, dict[str, _Placement])
    for link in placed:
        if link not in obj.link_names:
            raise ConfigError(f"{path}: {link}: not a link of the object (its links are {sorted(obj.link_names)})")
    return {link: Marker(link, tuple(m.xyz), tuple(m.rpy)) for link, m in placed.items()}


def default_markers(obj: ArticulatedObject) -> dict[str, Marker]:
    """One marker per link: where configs/markers/<the URDF's robot name>.yaml places it, else the
    generic placement (the object's markers are data, as its links and grasps are)."""
    path = MARKER_DIR / f"{obj.model.name}.yaml"
    placed = load_markers(path, obj) if path.is_file() else {}
    return {link: placed.get(link, Marker(link, *GENERIC_MARKER)) for link in sorted(obj.link_names)}


def links_from_markers(markers: Mapping[str, Marker], marker_poses: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Link world poses from marker world poses (keyed by link): T_link = T_marker T_offset^-1."""
    out = {}
    for link, T in marker_poses.items():
        if link not in markers:
            raise UnknownLinkError(f"no marker is known on link {link!r}; markers are on {sorted(markers)}")
        T = check_pose(T, f"pose of the marker on {link!r}")
        out[link] = T @ np.linalg.inv(markers[link].pose())
    return out


def perturb(T: np.ndarray, noise_deg: float, noise_mm: float, rng: np.random.Generator) -> np.ndarray:
    """T turned by noise_deg about a random axis and moved noise_mm in a random direction."""
    def direction():
        d = rng.standard_normal(3)
        return d / np.linalg.norm(d)

    out = T.copy()
    out[:3, :3] = T[:3, :3] @ rotation_about(direction(), math.radians(noise_deg))
    out[:3, 3] = T[:3, 3] + 1e-3 * noise_mm * direction()
    return out


def _check_noise(noise_deg: float, noise_mm: float) -> None:
    for name, v in (("noise_deg", noise_deg), ("noise_mm", noise_mm)):
        if not (isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v) and v >= 0):
            raise PerceptionError(f"{name} must be a finite number >= 0, got {v!r}")


class MarkerSimulator(BulletClient):
    """The object alone in its own pybullet client; reads marker poses for a given state."""

    def __init__(self, obj: ArticulatedObject, urdf_text: str, markers: Mapping[str, Marker] | None = None):
        self.obj = obj
        self.markers = dict(default_markers(obj) if markers is None else markers)
        for link, m in self.markers.items():
            if link not in obj.link_names:
                raise UnknownLinkError(f"marker on unknown link {link!r}; the object's links are {sorted(obj.link_names)}")
            if m.link != link:
                raise PerceptionError(f"the marker listed under {link!r} is on link {m.link!r}")
        self.client = p.connect(p.DIRECT)
        c = self.client
        with suppress_stdout(), tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "object.urdf"
            path.write_text(urdf_text)
            self.body = p.loadURDF(str(path), [0, 0, 0], useFixedBase=True, physicsClientId=c)
        self.link_index, joints = body_names(self.body, c)
        self.joints = [joints[n] for n in obj.joint_names]
        # pybullet reports the base's inertial frame; the URDF link frame is offset from it.
        pos, orn = p.getDynamicsInfo(self.body, -1, physicsClientId=c)[3:5]
        self._base_inertial = bullet_pose(pos, orn)

    def set_state(self, q) -> None:
        p.resetJointStatesMultiDof(self.body, self.joints, [[float(v)] for v in q], physicsClientId=self.client)

    def link_pose(self, link: str) -> np.ndarray:
        """World pose of the URDF link frame in the current state."""
        if link not in self.link_index:
            raise UnknownLinkError(f"unknown link {link!r}; the object's links are {sorted(self.link_index)}")
        i, c = self.link_index[link], self.client
        if i == -1:
            pos, orn = p.getBasePositionAndOrientation(self.body, physicsClientId=c)
            return bullet_pose(pos, orn) @ np.linalg.inv(self._base_inertial)
        s = p.getLinkState(self.body, i, computeForwardKinematics=True, physicsClientId=c)
        return bullet_pose(s[4], s[5])

    def marker_poses(self, q, noise_deg: float = 0.0, noise_mm: float = 0.0,
                     rng: np.random.Generator | None = None, missing: Iterable[str] = ()) -> dict[str, np.ndarray]:
        """The world pose of every marker seen in state q, keyed by its link (rng None: seed 0)."""
        _check_noise(noise_deg, noise_mm)
        missing = check_missing(self.obj, missing)
        rng = np.random.default_rng(0) if rng is None else rng
        self.set_state(q)
        out = {}
        for link, m in self.markers.items():
            if link in missing:
                continue
            out[link] = perturb(self.link_pose(link) @ m.pose(), noise_deg, noise_mm, rng)
        return out


def check_missing(obj: ArticulatedObject, missing: Iterable[str]) -> frozenset[str]:
    if isinstance(missing, str):
        missing = (missing,)
    missing = frozenset(missing)
    unknown = sorted(missing - obj.link_names)
    if unknown:
        raise UnknownLinkError(f"missing marker on unknown link(s) {unknown}; the object's links are {sorted(obj.link_names)}")
    return missing


# Reports --------------------------------------------------------------------------
@dataclass(frozen=True)
class JointObservation:
    joint: str
    true: float  # rad (m for a prismatic joint, here and below)
    estimate: float | None  # rad, held to the limits; None when unobserved
    raw: float | None  # rad, the projected angle before clipping
    error: float | None  # rad, |estimate - true|
    residual: float | None  # rad
    within_limits: bool | None  # was the raw angle inside the limits
    unobserved: str | None = None  # why there is no estimate
    prismatic: bool = False  # values in m


@dataclass(frozen=True)
class ObservationReport:
    task: str
    state: tuple[float, ...]  # the true joint values observed
    noise_deg: float
    noise_mm: float
    seed: int
    missing: tuple[str, ...]
    joints: tuple[JointObservation, ...] = field(default=())

    def errors(self) -> dict[str, float | None]:
        return {j.joint: j.error for j in self.joints}

    @property
    def unobserved(self) -> tuple[str, ...]:
        return tuple(j.joint for j in self.joints if j.estimate is None)


def observe_state(obj: ArticulatedObject, sim: MarkerSimulator, q, noise_deg: float = 2.0, noise_mm: float = 2.0,
                  rng: np.random.Generator | None = None, missing: Iterable[str] = (),
                  frames: tuple[JointFrame, ...] | None = None) -> tuple[JointObservation, ...]:
    """Simulate the markers for true state q, estimate every joint, compare with the truth."""
    q = tuple(float(v) for v in q)
    if len(q) != len(obj.joint_names):
        raise PerceptionError(f"state has {len(q)} values; the object's joints are {obj.joint_names}")
    frames = joint_frames(obj) if frames is None else frames
    seen = sim.marker_poses(q, noise_deg, noise_mm, rng, missing)
    estimates = estimate_joints(obj, links_from_markers(sim.markers, seen), frames)
    out = []
    for f, true in zip(frames, q):
        e = estimates[f.name]
        if e is None:
            gone = [link for link in (f.parent, f.child) if link not in seen]
            why = "no marker seen on " + " or ".join(repr(g) for g in gone)
            out.append(JointObservation(f.name, true, None, None, None, None, None, why, f.prismatic))
        else:
            error = abs(e.clipped - true) if f.prismatic else abs(wrap_angle(e.clipped - true))
            out.append(JointObservation(f.name, true, e.clipped, e.angle, error, e.residual,
                                        e.within_limits, prismatic=f.prismatic))
    return tuple(out)


def observe(task, noise_deg: float = 2.0, noise_mm: float = 2.0, seed: int = 0,
            missing: Iterable[str] = (), markers: Mapping[str, Marker] | None = None) -> ObservationReport:
    """Observe the task's start state through simulated markers and estimate its joints."""
    obj = task.scene.articulated
    missing = tuple(sorted(check_missing(obj, missing)))
    _check_noise(noise_deg, noise_mm)
    with MarkerSimulator(obj, task.scene.object.urdf_text(), markers) as sim:
        joints = observe_state(obj, sim, task.start, noise_deg, noise_mm, np.random.default_rng(seed), missing)
    return ObservationReport(task.name, tuple(task.start), float(noise_deg), float(noise_mm), int(seed), missing, joints)


def estimate_start(task, noise_deg: float = 2.0, noise_mm: float = 2.0, seed: int = 0,
                   missing: Iterable[str] = (), markers: Mapping[str, Marker] | None = None,
                   ) -> tuple[tuple[float, ...], ObservationReport]:
    """The start joint values as perceived (joint_names order, within limits) and the report.

    Raises UnobservedJointError (carrying the report) if a joint was not observed: a
    planner needs every joint, and an unobserved one is not guessed.
    """
    report = observe(task, noise_deg, noise_mm, seed, missing, markers)
    gone = [j for j in report.joints if j.estimate is None]
    if gone:
        what = "; ".join(f"{j.joint} ({j.unobserved})" for j in gone)
        raise UnobservedJointError(f"cannot estimate the start state: unobserved joint(s) {what}", report)
    return tuple(j.estimate for j in report.joints), report
