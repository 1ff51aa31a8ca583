"""The articulated object (the chair) as a kinematic tree: links, joints, limits, FK.

Read from any URDF with pinocchio, so nothing here is chair-specific. The base link is
fixed at the world origin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class ObjectJoint:
    name: str
    parent: str  # link names
    child: str
    lower: float
    upper: float


class ArticulatedObject:
    def __init__(self, urdf_text: str, named: dict[str, dict[str, float]] | None = None):
        self.model = pin.buildModelFromXML(urdf_text)
        self.data = self.model.createData()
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
        for j in range(1, self.model.njoints):
            name = self.model.names[j]
            if self.model.joints[j].nq != 1:
                raise ValueError(f"object joint {name!r}: only revolute/prismatic joints are supported")
            jf = self.model.getFrameId(name, pin.FrameType.JOINT)
            child = next(f.name for f in frames if f.type == pin.FrameType.BODY and f.parentFrame == jf)
            q = self.model.idx_qs[j]
            self.joints.append(ObjectJoint(
                name, body_above(frames[jf].parentFrame), child,
                float(self.model.lowerPositionLimit[q]), float(self.model.upperPositionLimit[q]),
            ))
        self.joint_names = [j.name for j in self.joints]
        self._frame = {name: self.model.getFrameId(name, pin.BODY) for name in self.link_names}
        self.named = {k: self.values(v, f"named configuration {k!r}") for k, v in (named or {}).items()}

    @property
    def lower(self) -> np.ndarray:
        return np.array([j.lower for j in self.joints])

    @property
    def upper(self) -> np.ndarray:
        return np.array([j.upper for j in self.joints])

    def values(self, spec: dict[str, float] | str, where: str = "joint values") -> tuple[float, ...]:
        """Joint values in joint order from a name->value map (or a named configuration)."""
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
            v = spec.get(j.name, 0.0)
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

    def link_poses(self, q) -> dict[str, np.ndarray]:
        """World pose (4x4) of every link for joint values q."""
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        return {name: self.data.oMf[fid].homogeneous.copy() for name, fid in self._frame.items()}

    def link_pose(self, q, link: str) -> np.ndarray:
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        return self.data.oMf[self._frame[link]].homogeneous.copy()

    def joint_axis(self, name: str) -> np.ndarray:
        """The joint's axis in its parent link frame (URDF axis through the joint origin)."""
        j = self.model.getJointId(name)
        jm = self.model.joints[j]
        short = jm.shortname()
        if short.endswith(("RX", "PX")):
            axis = np.array([1.0, 0, 0])
        elif short.endswith(("RY", "PY")):
            axis = np.array([0, 1.0, 0])
        elif short.endswith(("RZ", "PZ")):
            axis = np.array([0, 0, 1.0])
        else:
            axis = np.array(jm.extract().axis, dtype=float)
        return self.model.jointPlacements[j].rotation @ axis

    def moving_joint(self, a, b, tol: float = 1e-9) -> list[int]:
        return [i for i, (x, y) in enumerate(zip(a, b)) if abs(x - y) > tol]
