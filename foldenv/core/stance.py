"""The paper's vocabulary: stance, configuration, world state.

- stance: where and if each gripper is attached to the object;
- configuration: a stance plus the object's joint values;
- world state: a configuration plus the robot's joint values.

All three are frozen and hashable. Joint values are compared on a declared resolution
(`RESOLUTION`), so a search can deduplicate states that differ only by float noise.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

RESOLUTION = 1e-3  # rad (or m): values closer than this are the same for dedup


def _quantize(values: tuple[float, ...] | None, resolution: float) -> tuple[int, ...] | None:
    if values is None:
        return None
    return tuple(int(round(v / resolution)) for v in values)


class Stance:
    """Which grasp point (by id) each of the robot's arms holds; an arm not named is free.

    `Stance(right="seat_edge")` or `Stance({"right": "seat_edge"})`: any arm names (the robot
    file's). Frozen and hashable; two stances holding the same grasps with the same arms are
    equal whatever order they were given in. Iterating in the robot's arm order is the caller's
    (`held(arms)`), since a stance does not know which robot it belongs to.
    """

    __slots__ = ("_held",)

    def __init__(self, grasps: Mapping[str, str | None] | None = None, **by_arm: str | None):
        items = {**(grasps or {}), **by_arm}
        for arm, g in items.items():
            if not isinstance(arm, str) or (g is not None and not isinstance(g, str)):
                raise TypeError(f"a stance maps arm names to grasp ids or None, got {arm!r}: {g!r}")
        object.__setattr__(self, "_held", tuple(sorted((a, g) for a, g in items.items() if g is not None)))

    def __setattr__(self, name, value):
        raise AttributeError("Stance is frozen")

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Stance) and self._held == other._held

    def __hash__(self) -> int:
        return hash(self._held)

    def __repr__(self) -> str:
        return f"Stance({', '.join(f'{a}={g!r}' for a, g in self._held)})"

    def __reduce__(self):
        return (Stance, (dict(self._held),))

    def grasp(self, arm: str) -> str | None:
        return dict(self._held).get(arm)

    def with_grasp(self, arm: str, grasp: str | None) -> Stance:
        return Stance({**dict(self._held), arm: grasp})

    def held(self, arms: Iterable[str] | None = None) -> dict[str, str]:
        """arm -> grasp id of the arms that hold something, in `arms`' order (else by name)."""
        held = dict(self._held)
        return held if arms is None else {a: held[a] for a in arms if a in held}

    def holds(self, grasp: str) -> bool:
        return any(g == grasp for _, g in self._held)

    def changed_arms(self, other: Stance, arms: Iterable[str]) -> list[str]:
        return [arm for arm in arms if self.grasp(arm) != other.grasp(arm)]

    def spelled(self, arms: Iterable[str]) -> str:
        """`Stance(right='a', left=None)`: every arm of `arms` in order (what seeds hash)."""
        return f"Stance({', '.join(f'{a}={self.grasp(a)!r}' for a in arms)})"

    def label(self, arms: Iterable[str]) -> str:
        """`right:seat left:free`: every arm of `arms` in order (for messages)."""
        return " ".join(f"{a}:{self.grasp(a) or 'free'}" for a in arms)

    def __str__(self) -> str:
        return " ".join(f"{a}:{g}" for a, g in self._held) or "free"

    def to_dict(self, arms: Iterable[str]) -> dict:
        """Every arm of `arms` -> its grasp id or None (a plan file's stance)."""
        return {arm: self.grasp(arm) for arm in arms}


@dataclass(frozen=True, eq=False)
class Configuration:
    """A stance plus the object's joint values (in the object's joint order), and where the
    robot's base stands: `base` indexes the placements the planner may drive between (0: the
    task's own)."""

    stance: Stance
    object_q: tuple[float, ...]
    resolution: float = field(default=RESOLUTION, repr=False)
    base: int = 0

    def key(self) -> tuple:
        # Placement 0 keys as before bases moved: seeds drawn from keys stay the same.
        q = _quantize(self.object_q, self.resolution)
        return (self.stance, q) if self.base == 0 else (self.stance, q, self.base)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Configuration) and self.key() == other.key()

    def __hash__(self) -> int:
        return hash(self.key())


@dataclass(frozen=True, eq=False)
class WorldState:
    """A configuration plus the robot's joint values: each arm's joints in the robot's arm order
    (`RobotModel.split` / `arm_q` cut them per arm).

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

    def key(self) -> tuple:
        return (self.config.key(), _quantize(self.robot_q, self.config.resolution))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, WorldState) and self.key() == other.key()

    def __hash__(self) -> int:
        return hash(self.key())
