"""The articulated object as a kinematic tree: links, joints, limits, FK.

Read from any URDF with pinocchio, so nothing here is specific to one object. The root
link is fixed in the world at `pose` (the task's `object.pose`; the identity by default).

Joint values are one number per joint in the object's joint order: radians for revolute
and continuous joints, metres for prismatic ones. Pinocchio stores a continuous joint as
(cos, sin); `pin_q` maps explicitly. A continuous joint has no limits in its URDF: its
range for planning is one turn, [-pi, pi] (no wrap-around).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

JOINT_TYPES = ("revolute", "continuous", "prismatic")  # what may move; fixed joints join links


class ObjectError(ValueError):
    """A fact about the object is wrong; `field` is the object section's field (urdf, on_floor[1], hold.x)."""

    def __init__(self, field: str, message: str):
        super().__init__(f"{field}: {message}")
        self.field, self.message = field, message


@dataclass(frozen=True)
class ObjectJoint:
    name: str
    parent: str  # link names
    child: str
    lower: float
    upper: float
    type: str = "revolute"  # revolute | continuous | prismatic
    hold: str = "both_links"  # what must be held for it to move (foldenv.model.rules)
    fold_step: float | None = None  # its fold lattice step; None: the planner's for its type

    @property
    def prismatic(self) -> bool:
        return self.type == "prismatic"


def _urdf_joints(urdf_text: str) -> dict[str, tuple[str, tuple[float, float] | None]]:
    """Joint name -> (type, (lower, upper) or None) as the URDF writes them; ValueError names the joint."""
    try:
        root = ET.fromstring(urdf_text)
    except ET.ParseError as exc:
        raise ObjectError("urdf", f"not valid URDF XML: {exc}") from None
    out = {}
    for j in root.iter("joint"):
        name, kind = j.get("name"), j.get("type")
        if kind == "fixed":
            continue
        if kind not in JOINT_TYPES:
            raise ObjectError("urdf", f"joint {name!r}: type {kind!r} is not supported (use {', '.join(JOINT_TYPES)} or fixed)")
        if j.find("mimic") is not None:
            raise ObjectError("urdf", f"joint {name!r}: mimic joints are not supported")
        limits = None
        if kind != "continuous":
            lim = j.find("limit")
            try:
                limits = (float(lim.get("lower")), float(lim.get("upper")))  # type: ignore[union-attr, arg-type]
            except (AttributeError, TypeError, ValueError):
                raise ObjectError("urdf", f"joint {name!r} ({kind}) has no limits: give it <limit lower=... upper=...>") from None
            if not (math.isfinite(limits[0]) and math.isfinite(limits[1]) and limits[0] < limits[1]):
                raise ObjectError("urdf", f"joint {name!r} ({kind}): limits must be finite with lower < upper, got {limits}")
        out[name] = (kind, limits)
    return out


class ArticulatedObject:
    def __init__(self, urdf_text: str, named: dict[str, dict[str, float]] | None = None,
                 pose: np.ndarray | None = None, *, on_floor=None, hold: dict[str, str] | None = None,
                 may_touch=None, fold_step: dict[str, float] | None = None):
        """`on_floor`: links kept at or above the floor (None: every link but the root);
        `hold`: joint -> rule (foldenv.model.rules; both_links when not given); `may_touch`: link
        pairs allowed to touch (None: links joined by a joint); `fold_step`: joint -> step."""
        urdf = _urdf_joints(urdf_text)
        try:
            self.model = pin.buildModelFromXML(urdf_text)
        except (RuntimeError, ValueError) as exc:
            raise ObjectError("urdf", f"pinocchio cannot read it: {exc}") from None
        self.data = self.model.createData()
        self.pose = np.eye(4) if pose is None else np.asarray(pose, float)  # the root link in the world
        self._pose = pin.SE3(self.pose)
        self.joints: list[ObjectJoint] = []
        frames = self.model.frames
        # A joint's frame hangs from its parent link's frame (through any fixed joints), and
        # its child link is the body frame hanging from the joint frame.
        def body_above(fid: int) -> str:
            while frames[fid].type != pin.FrameType.BODY and fid != 0:
                fid = frames[fid].parentFrame
            return frames[fid].name
        self.base_link = next(f.name for f in frames if f.type == pin.FrameType.BODY)
        self.link_names = frozenset(f.name for f in frames if f.type == pin.FrameType.BODY)
        self._continuous: list[bool] = []
        for j in range(1, self.model.njoints):
            name = self.model.names[j]
            kind, limits = urdf[name]
            jf = self.model.getFrameId(name, pin.FrameType.JOINT)
            child = next(f.name for f in frames if f.type == pin.FrameType.BODY and f.parentFrame == jf)
            lower, upper = limits if limits is not None else (-math.pi, math.pi)
            self.joints.append(ObjectJoint(name, body_above(frames[jf].parentFrame), child, lower, upper, kind))
            self._continuous.append(self.model.joints[j].nq == 2)
        self.joint_names = [j.name for j in self.joints]
        self._frame = {name: self.model.getFrameId(name, pin.BODY) for name in self.link_names}
        self._facts(hold or {}, fold_step or {}, on_floor, may_touch)
        self.named = {}
        for k, v in (named or {}).items():
            try:
                self.named[k] = self.values(v, "")
            except ValueError as exc:
                raise ObjectError(f"named.{k}", str(exc).removeprefix(": ")) from None

    def _facts(self, hold: dict, fold_step: dict, on_floor, may_touch) -> None:
        """Check the task's facts against the URDF's links and joints and attach them."""
        for key, given in (("hold", hold), ("fold_step", fold_step)):
            for name in sorted(given):
                if name not in self.joint_names:
                    raise ObjectError(f"{key}.{name}", f"unknown joint; the object's joints are {self.joint_names}")
        self.joints = [replace(j, hold=hold.get(j.name, j.hold), fold_step=fold_step.get(j.name)) for j in self.joints]
        links = sorted(self.link_names)

        def link(name, where):
            if name not in self.link_names:
                raise ObjectError(where, f"unknown link {name!r}; the object's links are {links}")
            return name
        if on_floor is None:
            self.on_floor = frozenset(self.link_names - {self.base_link})
        else:
            self.on_floor = frozenset(link(n, f"on_floor[{i}]") for i, n in enumerate(on_floor))
        if may_touch is None:
            self.may_touch = frozenset(self.adjacent_pairs())
        else:
            self.may_touch = frozenset(frozenset((link(a, f"may_touch[{i}]"), link(b, f"may_touch[{i}]")))
                                       for i, (a, b) in enumerate(may_touch))

    @property
    def lower(self) -> np.ndarray:
        return np.array([j.lower for j in self.joints])

    @property
    def upper(self) -> np.ndarray:
        return np.array([j.upper for j in self.joints])

    def adjacent_pairs(self) -> set[frozenset[str]]:
        """Links joined by a joint (moving or fixed): these may touch where they meet."""
        frames = self.model.frames
        pairs = {frozenset((j.parent, j.child)) for j in self.joints}
        for f in frames:
            if f.type == pin.FrameType.BODY and frames[f.parentFrame].type == pin.FrameType.FIXED_JOINT \
                    and f.parentFrame != 0:
                above = frames[frames[f.parentFrame].parentFrame]
                if above.type == pin.FrameType.BODY:
                    pairs.add(frozenset((above.name, f.name)))
        return pairs

    def values(self, spec: dict[str, float] | str, where: str = "joint values") -> tuple[float, ...]:
        """Joint values in joint order from a name->value map (or a named configuration).

        A joint the map does not name is at 0, or at its limit nearest 0."""
        if isinstance(spec, str):
            if spec not in getattr(self, "named", {}):
                raise ValueError(f"{where}: unknown named configuration {spec!r}; known: {sorted(self.named)}")
            return self.named[spec]
        if not isinstance(spec, dict):
            raise ValueError(f"{where}: expected a map of joint name to value or a configuration name, got {spec!r}")
        unknown = sorted(set(spec) - set(self.joint_names))
        if unknown:
            raise ValueError(f"{where}: unknown joint(s) {unknown}; the object's joints are {self.joint_names}")
        out = []
        for j in self.joints:
            v = spec.get(j.name, min(max(0.0, j.lower), j.upper))
            try:
                v = float(v)
            except (TypeError, ValueError):
                raise ValueError(f"{where}: {j.name} must be a number, got {v!r}") from None
            if not (j.lower - 1e-9 <= v <= j.upper + 1e-9):
                raise ValueError(f"{where}: {j.name}={v:.4f} is outside its limits [{j.lower:.4f}, {j.upper:.4f}]")
            out.append(min(max(v, j.lower), j.upper))
        return tuple(out)

    def as_dict(self, q) -> dict[str, float]:
        return {name: float(v) for name, v in zip(self.joint_names, q)}

    def pin_q(self, q) -> np.ndarray:
        """Pinocchio's configuration vector for joint values q (a continuous joint is cos, sin)."""
        out = []
        for v, cont in zip(q, self._continuous):
            out += [math.cos(v), math.sin(v)] if cont else [float(v)]
        return np.array(out, dtype=float)

    def link_poses(self, q) -> dict[str, np.ndarray]:
        """World pose (4x4) of every link for joint values q."""
        pin.framesForwardKinematics(self.model, self.data, self.pin_q(q))
        return {name: (self._pose * self.data.oMf[fid]).homogeneous for name, fid in self._frame.items()}

    def link_pose(self, q, link: str) -> np.ndarray:
        pin.framesForwardKinematics(self.model, self.data, self.pin_q(q))
        return (self._pose * self.data.oMf[self._frame[link]]).homogeneous

    def joint_axis(self, name: str) -> np.ndarray:
        """The joint's axis in its parent link frame (URDF axis through the joint origin)."""
        j = self.model.getJointId(name)
        jm = self.model.joints[j]
        short = jm.shortname()
        if short.endswith(("RX", "PX", "RUBX")):
            axis = np.array([1.0, 0, 0])
        elif short.endswith(("RY", "PY", "RUBY")):
            axis = np.array([0, 1.0, 0])
        elif short.endswith(("RZ", "PZ", "RUBZ")):
            axis = np.array([0, 0, 1.0])
        else:
            axis = np.array(jm.extract().axis, dtype=float)
        return self.model.jointPlacements[j].rotation @ axis

    def moving_joint(self, a, b, tol: float = 1e-9) -> list[int]:
        return [i for i, (x, y) in enumerate(zip(a, b)) if abs(x - y) > tol]
