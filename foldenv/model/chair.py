"""A typical folding chair as a URDF built from its dimensions.

The base link is the back frame with the front legs; it stays fixed with the front
feet on the ground. Two revolute joints fold the chair:

- `seat_hinge` (back_frame -> seat): the seat's front edge swings up until the seat
  lies in front of the back frame;
- `rear_leg_hinge` (back_frame -> rear_legs): the rear legs swing back and up until they
  lie parallel to the back frame, beside it. (An X-fold would drive the rear feet through the
  floor while the back frame stays put, so these legs fold the other way.)

Folded, the seat and the rear legs are parallel to the back frame, about 12 mm and 14 mm
clear of it (the default chair), as a real folding chair closes.

Positive joint values fold. The frame is x forward (the seat's front), y to the chair's
left, z up, origin on the ground below the middle of the back frame's feet.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import asdict, dataclass, fields
from pathlib import Path

from foldenv.model.urdf_boxes import Box, inertial, link_xml  # noqa: F401 (inertial: for the tests)

SEAT_JOINT = "seat_hinge"
REAR_LEG_JOINT = "rear_leg_hinge"


@dataclass(frozen=True)
class ChairDims:
    """Chair dimensions in metres. The default is a typical steel folding chair."""

    seat_height: float = 0.45
    seat_depth: float = 0.40
    seat_width: float = 0.40
    seat_thickness: float = 0.03
    back_height: float = 0.80
    frame_width: float = 0.44  # outer distance between the back frame's tubes
    back_tilt: float = 0.26  # back frame's lean from vertical, rad
    tube: float = 0.025  # square tube side
    rear_hinge_height: float = 0.42
    rear_leg_spread: float = 0.40  # how far behind the front feet the rear feet stand
    # A stop for the rear legs, rad: they fold to it or to parallel with the back frame,
    # whichever comes first (the default is no stop: parallel, 2.334 rad for these dimensions).
    rear_fold: float = math.pi
    rear_width: float = 0.52  # outside the back frame, so the legs fold beside it

    def __post_init__(self):
        problems = self.problems()
        if problems:
            raise ValueError("invalid chair dimensions: " + "; ".join(problems))

    def problems(self) -> list[str]:
        """What is wrong with these dimensions (empty when they make a foldable chair)."""
        out = []
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                out.append(f"{f.name} must be a finite number, got {v!r}")
            elif not v > 0:
                out.append(f"{f.name} must be > 0, got {v!r}")
        if out:
            return out
        if self.back_tilt >= math.radians(45):
            out.append(f"back_tilt={self.back_tilt:g} rad must be under 45 degrees")
        for name in ("seat_height", "rear_hinge_height"):
            if getattr(self, name) >= self.back_height - 0.2:
                out.append(f"{name}={getattr(self, name):g} must be at least 0.2 below back_height={self.back_height:g}")
        if self.seat_thickness >= self.seat_height:
            out.append(f"seat_thickness={self.seat_thickness:g} must be less than seat_height={self.seat_height:g}")
        if self.frame_width <= 2 * self.tube:
            out.append(f"frame_width={self.frame_width:g} must exceed two tubes (2 * tube = {2 * self.tube:g})")
        if self.rear_width <= self.frame_width:
            out.append(f"rear_width={self.rear_width:g} must exceed frame_width={self.frame_width:g} "
                       "(the rear legs fold outside the back frame)")
        if not out:
            if self.rear_leg_length <= 0.05 + self.tube:
                out.append(f"rear legs too short ({self.rear_leg_length:.3f} m): raise rear_hinge_height or rear_leg_spread")
            if self.folded()[REAR_LEG_JOINT] <= 0:
                out.append("the rear legs cannot fold: lower rear_leg_spread or back_tilt")
        return out

    @classmethod
    def from_dict(cls, data: dict | None, where: str = "chair") -> ChairDims:
        if data is not None and not isinstance(data, dict):
            raise ValueError(f"{where}: expected a mapping of chair dimension to value, got {data!r}")
        data = dict(data or {})
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"{where}: unknown chair dimension(s) {unknown}; known: {sorted(known)}")
        values = {}
        for k, v in data.items():
            try:
                if isinstance(v, bool):
                    raise TypeError
                values[k] = float(v)
            except (TypeError, ValueError):
                raise ValueError(f"{where}: chair dimension {k} must be a number, got {v!r}") from None
        try:
            return cls(**values)
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None

    def to_dict(self) -> dict:
        return asdict(self)

    # Derived geometry -------------------------------------------------------------
    def frame_x(self, z: float) -> float:
        """x of the back frame's tube axis at height z (it leans back as it rises)."""
        return -math.tan(self.back_tilt) * z

    @property
    def seat_hinge_xyz(self) -> tuple[float, float, float]:
        return (self.frame_x(self.seat_height) + self.tube, 0.0, self.seat_height)

    @property
    def rear_hinge_xyz(self) -> tuple[float, float, float]:
        return (self.frame_x(self.rear_hinge_height) - 1.6 * self.tube, 0.0, self.rear_hinge_height)

    @property
    def rear_leg_angle(self) -> float:
        """Unfolded rear legs' angle from the downward vertical, toward the back."""
        hx, _, hz = self.rear_hinge_xyz
        return math.atan2(hx + self.rear_leg_spread, hz - 0.5 * self.tube)

    @property
    def rear_leg_length(self) -> float:
        hx, _, hz = self.rear_hinge_xyz
        return math.hypot(hx + self.rear_leg_spread, hz - 0.5 * self.tube)

    def folded(self) -> dict[str, float]:
        """Joint values of the folded chair: seat and rear legs parallel to the back frame.

        Rounded as the URDF writes them (they are its joints' upper limits), so that the
        folded chair is never a hair outside its own limits."""
        return {
            SEAT_JOINT: round(math.pi / 2 + self.back_tilt, 5),
            REAR_LEG_JOINT: round(min(self.rear_fold, math.pi - self.back_tilt - self.rear_leg_angle), 5),
        }

    def limits(self) -> dict[str, tuple[float, float]]:
        f = self.folded()
        return {SEAT_JOINT: (0.0, f[SEAT_JOINT]), REAR_LEG_JOINT: (0.0, f[REAR_LEG_JOINT])}


def named_configurations(dims: ChairDims) -> dict[str, dict[str, float]]:
    return {"unfolded": {SEAT_JOINT: 0.0, REAR_LEG_JOINT: 0.0}, "folded": dims.folded()}


def chair_facts(dims: ChairDims) -> dict:
    """What a task's `object:` section would say about the generated chair: its named
    configurations; every pair of its links is checked for contact, hinged ones too (its
    parts are built clear of each other, and a folding part must not pass through the frame).
    The other facts keep their defaults (both links held to fold; seat and legs on the floor)."""
    return {"named": named_configurations(dims), "may_touch": ()}


# Training problems for the chair (training.tasks): (start, goal) pairs of named
# configurations or joint values.
TRAINING_PROBLEMS = (
    ("unfolded", "folded"),
    ("unfolded", "folded"),
    ("folded", "unfolded"),
    ({SEAT_JOINT: 0.5}, "folded"),
    ("unfolded", {SEAT_JOINT: 1.0}),
    ("unfolded", {REAR_LEG_JOINT: 1.0}),
    ({REAR_LEG_JOINT: 1.0}, {SEAT_JOINT: 1.0, REAR_LEG_JOINT: 1.0}),
)


# Materials: (density of the box as modelled, kg/m^3, colour). The steel parts are square
# tubes of STEEL_WALL walls, modelled as solid boxes: their density is the tube's mass over
# its solid volume (an inertia error of a few per cent about the tube's own axis, nothing
# against the parallel-axis terms that dominate a link's inertia).
STEEL_DENSITY = 7850.0
STEEL_WALL = 0.0012  # m
WOOD_DENSITY = 600.0  # plywood
STEEL_RGBA, WOOD_RGBA = "0.55 0.57 0.6 1", "0.62 0.42 0.25 1"


def _tube(name: str, size, xyz, rpy=(0.0, 0.0, 0.0)) -> Box:
    """A square steel tube: the box's two shortest sides are its section."""
    side = sorted(size)[0]
    solid = side * side
    hollow = solid - max(0.0, side - 2 * STEEL_WALL) ** 2
    return Box(name, tuple(size), tuple(xyz), tuple(rpy), STEEL_DENSITY * hollow / solid, STEEL_RGBA)


def chair_urdf(dims: ChairDims = ChairDims()) -> str:
    """The chair's URDF text: boxes for tubes and panels (cheap collision checks), each link's
    mass, centre of mass and inertia from its boxes' volumes and materials."""
    d, t = dims, dims.tube
    tube_len = d.back_height / math.cos(d.back_tilt)
    mid = (d.frame_x(d.back_height / 2), d.back_height / 2)
    yo = d.frame_width / 2 - t / 2
    back = [_tube(f"{side}_tube", (t, t, tube_len), (mid[0], y, mid[1]), (0, -d.back_tilt, 0))
            for side, y in (("left", yo), ("right", -yo))]
    top, pad = d.back_height - 0.02, 0.18
    back.append(Box("backrest", (0.02, d.frame_width - 2 * t, pad), (d.frame_x(top - pad / 2), 0, top - pad / 2),
                     (0, -d.back_tilt, 0), WOOD_DENSITY, WOOD_RGBA))
    back.append(_tube("cross_bar", (t, d.frame_width - 2 * t, t), (d.frame_x(0.15), 0, 0.15)))

    sx, sy = d.seat_depth, d.seat_width
    seat = [Box("panel", (sx, sy, d.seat_thickness), (sx / 2 + 0.01, 0, -d.seat_thickness / 2), (0.0, 0.0, 0.0),
                 WOOD_DENSITY, WOOD_RGBA)]

    # The rear legs' frame is turned so the legs run along its -z: grasp points along
    # the legs then stay on them across chair variants.
    L = d.rear_leg_length
    ry = d.rear_width / 2 - t / 2
    legs = [_tube(f"{side}_leg", (t, t, L), (0, y, -L / 2)) for side, y in (("left", ry), ("right", -ry))]
    for name, z in (("foot_bar", L - 0.05), ("mid_bar", 0.15)):
        legs.append(_tube(name, (t, d.rear_width - 2 * t, t), (0, 0, -z)))

    lim = d.limits()

    def joint(name, child, xyz, axis, pitch=0.0):
        lo, hi = lim[name]
        return (
            f'  <joint name="{name}" type="revolute">\n    <parent link="back_frame"/><child link="{child}"/>\n'
            f'    <origin xyz="{xyz[0]:.5f} {xyz[1]:.5f} {xyz[2]:.5f}" rpy="0 {pitch:.5f} 0"/><axis xyz="{axis}"/>\n'
            f'    <limit lower="{lo:.5f}" upper="{hi:.5f}" effort="10" velocity="1"/>\n  </joint>\n'
        )

    return (
        '<?xml version="1.0"?>\n<robot name="folding_chair">\n'
        + link_xml("back_frame", back)
        + link_xml("seat", seat)
        + link_xml("rear_legs", legs)
        + joint(SEAT_JOINT, "seat", d.seat_hinge_xyz, "0 -1 0")
        + joint(REAR_LEG_JOINT, "rear_legs", d.rear_hinge_xyz, "0 1 0", d.rear_leg_angle)
        + "</robot>\n"
    )


def write_chair_urdf(dims: ChairDims, folder: Path) -> Path:
    """Write the URDF for `dims` into `folder` (named by its dimensions) and return its path."""
    folder.mkdir(parents=True, exist_ok=True)
    text = chair_urdf(dims)

    path = folder / f"chair_{hashlib.sha1(text.encode()).hexdigest()[:10]}.urdf"
    if not path.exists():
        tmp = path.with_suffix(".tmp")
        tmp.write_text(text)
        tmp.replace(path)
    return path
