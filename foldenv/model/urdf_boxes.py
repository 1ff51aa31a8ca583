"""URDF links built from solid boxes: their visuals, collisions, mass and inertia from the geometry.

The chair generator (foldenv.model.chair) and the shipped objects (configs/objects/make_urdfs.py) build
their links from these, so every box-made object gets honest masses and inertias.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from foldenv.core.transforms import pose_matrix


@dataclass(frozen=True)
class Box:
    name: str
    size: tuple[float, float, float]
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    density: float
    rgba: str

    def xml(self) -> str:
        s = " ".join(f"{v:.5f}" for v in self.size)
        o = f'xyz="{" ".join(f"{v:.5f}" for v in self.xyz)}" rpy="{" ".join(f"{v:.5f}" for v in self.rpy)}"'
        geo = f"<origin {o}/><geometry><box size=\"{s}\"/></geometry>"
        return (
            f'    <visual name="{self.name}">{geo}<material name="m_{self.name}"><color rgba="{self.rgba}"/></material></visual>\n'
            f'    <collision name="{self.name}">{geo}</collision>\n'
        )


def rotation(rpy) -> np.ndarray:
    """The URDF rotation of roll, pitch, yaw (foldenv.core.transforms.pose_matrix)."""
    return pose_matrix((0.0, 0.0, 0.0), rpy)[:3, :3]


def inertial(boxes: list[Box]) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass, centre of mass and inertia tensor about it (link frame) of solid boxes."""
    masses = [b.density * float(np.prod(b.size)) for b in boxes]
    m = sum(masses)
    com = sum(mi * np.array(b.xyz) for mi, b in zip(masses, boxes)) / m
    inertia = np.zeros((3, 3))
    for mi, b in zip(masses, boxes):
        x, y, z = b.size
        R = rotation(b.rpy)
        d = np.array(b.xyz) - com
        inertia += R @ np.diag([y * y + z * z, x * x + z * z, x * x + y * y]) * (mi / 12) @ R.T
        inertia += mi * (d @ d * np.eye(3) - np.outer(d, d))  # parallel axes
    return m, com, inertia


def link_xml(name: str, boxes: list[Box]) -> str:
    m, c, i = inertial(boxes)
    tensor = (f'ixx="{i[0, 0]:.6g}" ixy="{i[0, 1]:.6g}" ixz="{i[0, 2]:.6g}" '
              f'iyy="{i[1, 1]:.6g}" iyz="{i[1, 2]:.6g}" izz="{i[2, 2]:.6g}"')
    return (
        f'  <link name="{name}">\n    <inertial><origin xyz="{c[0]:.5f} {c[1]:.5f} {c[2]:.5f}" rpy="0 0 0"/>'
        f'<mass value="{m:.5f}"/><inertia {tensor}/></inertial>\n'
        + "".join(b.xml() for b in boxes) + "  </link>\n"
    )


def joint_xml(name: str, kind: str, parent: str, child: str, xyz, axis, lower: float | None = None,
              upper: float | None = None, rpy=(0.0, 0.0, 0.0), effort: float = 10.0, velocity: float = 1.0) -> str:
    """A URDF joint; `lower`/`upper` in rad or m (none for a fixed or continuous joint)."""
    o = f'xyz="{" ".join(f"{v:.5f}" for v in xyz)}" rpy="{" ".join(f"{v:.5f}" for v in rpy)}"'
    limit = (f'\n    <limit lower="{lower:.5f}" upper="{upper:.5f}" effort="{effort:g}" velocity="{velocity:g}"/>'
             if lower is not None else "")
    ax = f'<axis xyz="{" ".join(f"{v:g}" for v in axis)}"/>' if kind != "fixed" else ""
    return (f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/><child link="{child}"/>\n'
            f'    <origin {o}/>{ax}{limit}\n  </joint>\n')
