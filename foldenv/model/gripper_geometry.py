"""A gripper as grasp generation sees it: opening, pads, hand and axes, from its robot file and
its calibration on the meshes (foldenv.model.gripper)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from foldenv.model.gripper import CLEARANCE, calibration_of
from foldenv.model.robots import load_robot


@dataclass(frozen=True)
class GripperGeometry:
    """What the generator needs to know of a parallel-jaw gripper, all in its tool frame.

    The pads' spans depend on how far the fingers are open (a rotary finger's pads slide along
    the approach as it closes), so they are given per part width and interpolated.
    """

    max_opening: float  # m between the pads fully open
    clearance: float  # m each side between pad and part on the approach
    widths: tuple[float, ...]  # m, increasing: part widths the spans below are given at
    pad_x: tuple[tuple[float, float], ...]  # the flat pads' span along the approach axis, per width
    pad_z: tuple[tuple[float, float], ...]  # and along the part (the third tool axis)
    # The hand behind the pads (palm, wrist), a box (lo, hi) in the tool frame that must be
    # clear of the object: the arm reaches in through it (None: not checked).
    hand: tuple[tuple[float, float, float], tuple[float, float, float]] | None
    approach_axis: tuple[float, float, float] = (1.0, 0.0, 0.0)
    closing_axis: tuple[float, float, float] = (0.0, 1.0, 0.0)
    # A half-turn about the approach gives the same grasp: the jaw is symmetric and the wrist
    # turns freely (then one finger order is enough).
    flip_equivalent: bool = False

    def __post_init__(self):
        a, c = np.array(self.approach_axis, float), np.array(self.closing_axis, float)
        if abs(np.linalg.norm(a) - 1) > 1e-6 or abs(np.linalg.norm(c) - 1) > 1e-6 or abs(a @ c) > 1e-6:
            raise ValueError("gripper: approach_axis and closing_axis must be orthogonal unit vectors")
        if not self.max_opening > 2 * self.clearance:
            raise ValueError(f"gripper: max_opening {self.max_opening} m leaves no room inside its clearance")
        if not (len(self.widths) == len(self.pad_x) == len(self.pad_z) >= 1):
            raise ValueError("gripper: widths, pad_x and pad_z must have one entry each per width")

    def pad(self, width: float) -> tuple[tuple[float, float], tuple[float, float]]:
        w = np.asarray(self.widths)
        px, pz = np.asarray(self.pad_x), np.asarray(self.pad_z)
        x = (float(np.interp(width, w, px[:, 0])), float(np.interp(width, w, px[:, 1])))
        z = (float(np.interp(width, w, pz[:, 0])), float(np.interp(width, w, pz[:, 1])))
        return x, z

    def tool_rotation(self, approach: np.ndarray, closing: np.ndarray) -> np.ndarray:
        """The tool frame's rotation that points its approach and closing axes along these (link frame)."""
        A, C = np.array(self.approach_axis, float), np.array(self.closing_axis, float)
        tool = np.column_stack([A, C, np.cross(A, C)])
        want = np.column_stack([approach, closing, np.cross(approach, closing)])
        return want @ tool.T


    @classmethod
    def from_calibration(cls, calib, hand, clearance: float, flip_equivalent: bool = False,
                         approach_axis=(1.0, 0.0, 0.0), closing_axis=(0.0, 1.0, 0.0)) -> GripperGeometry:
        """From a `foldenv.model.gripper.Calibration` (pad gap and spans per finger value, measured on the meshes)."""
        widths = 2 * np.asarray(calib.half_gap, float)
        return cls(max_opening=float(widths[-1]), clearance=float(clearance), widths=tuple(float(w) for w in widths),
                   pad_x=tuple((float(a), float(b)) for a, b in calib.pad_x),
                   pad_z=tuple((float(a), float(b)) for a, b in calib.pad_z),
                   hand=hand, approach_axis=tuple(float(v) for v in approach_axis),
                   closing_axis=tuple(float(v) for v in closing_axis),
                   flip_equivalent=flip_equivalent)


def robot_gripper(robot=None):
    """The gripper grasps are generated for: the robot's first arm's (`foldenv.model.robots.Gripper`;
    default robot: configs/robots/pr2.yaml). Both shipped robots carry one gripper model."""

    robot = robot or load_robot()
    return robot.arm(robot.arm_names[0]).gripper


def gripper_geometry(gripper=None) -> GripperGeometry:
    """A robot's gripper (a `foldenv.model.robots.Gripper`, default `robot_gripper()`) as its robot file
    describes it and foldenv.model.gripper measures it on the meshes."""

    gripper = gripper or robot_gripper()
    axis = np.eye(3)
    return GripperGeometry.from_calibration(calibration_of(gripper), gripper.hand, CLEARANCE, gripper.flip_equivalent,
                                            axis[gripper.approach_axis], axis[gripper.closing_axis])


def _axis_index(v) -> int:
    """Which tool axis (0, 1, 2) a unit vector along it is."""
    return int(np.argmax(np.abs(np.asarray(v, float))))
