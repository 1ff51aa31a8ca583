"""The paper's vocabulary: stance, configuration, world state.

- stance: where and if each gripper is attached to the object;
- configuration: a stance plus the object's joint values;
- world state: a configuration plus the robot's joint values.

All three are frozen and hashable. Joint values are compared on a declared resolution
(`RESOLUTION`), so a search can deduplicate states that differ only by float noise.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from foldenv.robot import ARMS, check_arm

RESOLUTION = 1e-3  # rad (or m): values closer than this are the same for dedup


def _quantize(values: tuple[float, ...] | None, resolution: float) -> tuple[int, ...] | None:
    if values is None:
        return None
    return tuple(int(round(v / resolution)) for v in values)


@dataclass(frozen=True)
class Stance:
    """Which grasp point (by id) each gripper holds; None is a free gripper."""

    right: str | None = None
    left: str | None = None

    def grasp(self, arm: str) -> str | None:
        check_arm(arm)
        return self.right if arm == "right" else self.left

    def with_grasp(self, arm: str, grasp: str | None) -> "Stance":
        check_arm(arm)
        return Stance(grasp, self.left) if arm == "right" else Stance(self.right, grasp)

    def held(self) -> dict[str, str]:
        return {arm: g for arm in ARMS if (g := self.grasp(arm)) is not None}

    def changed_arms(self, other: "Stance") -> list[str]:
        return [arm for arm in ARMS if self.grasp(arm) != other.grasp(arm)]

    def __str__(self) -> str:
        return f"R:{self.right or 'free'} L:{self.left or 'free'}"

    def to_dict(self) -> dict:
        return {"right": self.right, "left": self.left}


@dataclass(frozen=True, eq=False)
class Configuration:
    """A stance plus the object's joint values (in the object's joint order)."""

    stance: Stance
    object_q: tuple[float, ...]
    resolution: float = field(default=RESOLUTION, repr=False)

    def key(self) -> tuple:
        return (self.stance, _quantize(self.object_q, self.resolution))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Configuration) and self.key() == other.key()

    def __hash__(self) -> int:
        return hash(self.key())


@dataclass(frozen=True, eq=False)
class WorldState:
    """A configuration plus the robot's joint values: right arm's 7, then left arm's 7.

    `robot_q` may be None for a target whose robot joints are left to the planner.
    """

    config: Configuration
    robot_q: tuple[float, ...] | None = None

    @property
    def stance(self) -> Stance:
        return self.config.stance

    @property
    def object_q(self) -> tuple[float, ...]:
        return self.config.object_q

    def arm_q(self, arm: str) -> tuple[float, ...]:
        check_arm(arm)
        if self.robot_q is None:
            raise ValueError("this world state leaves the robot's joints open")
        return self.robot_q[:7] if arm == "right" else self.robot_q[7:]

    def key(self) -> tuple:
        return (self.config.key(), _quantize(self.robot_q, self.config.resolution))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, WorldState) and self.key() == other.key()

    def __hash__(self) -> int:
        return hash(self.key())
