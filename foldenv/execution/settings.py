"""What an execution run is given and gives back: settings, perturbations, observations, outcomes."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from foldenv.model.task import Task

SIM_HZ = 240.0
GRAVITY = 9.81


@dataclass(frozen=True)
class ExecSettings:
    """How the executor runs and judges a trial. Angles in degrees where the name says so."""

    accel_limit: float = 1.0  # rad/s^2 for every arm joint (the URDF gives none)
    # Share of the URDF velocity limits: at 0.5, one of six plans had a sweeping move whose dynamic
    # torques held wrist_flex at its 10 Nm limit until it lagged 0.4 rad; at 0.3 none did.
    velocity_scale: float = 0.3
    # Nm Coulomb friction per hinge: above the gravity torque of the default chair's heaviest folding
    # part (2.9 kg at 0.21 m: 5.9 Nm level), so a part stays where it is left, as the planner
    # (quasi-static, no notion of falling) assumes.
    hinge_friction: float = 8.0
    hinge_damping: float = 0.5  # Nm s/rad
    grasp_force: float = 200.0  # N (Nm for torques) a grasp constraint carries before it slips
    grasp_pos_tol: float = 0.01  # m: the opened pads clear the part by 1 cm each side
    grasp_rot_tol_deg: float = 10.0  # the pads' face tolerance (foldenv.model.gripper.FACE_TOL)
    track_tol: float = 0.1  # rad: an arm joint further than this from its trajectory cannot track
    slip_tol: float = 0.01  # m: a held link this far from where the gripper took it has been dropped
    # Joint estimate vs plan. An observation averages `frames` frames: at 2 deg / 2 mm marker noise
    # its error is 0.25 deg mean, p95 0.63, max 0.85 (`benchmarks/perception.py --frames 30`), so
    # 1.5 deg is a real difference, not noise (one frame alone: mean 1.3, p95 3.1).
    replan_tol_deg: float = 1.5
    # A prismatic joint (a drawer) the same way: from 30 frames at 2 deg / 2 mm its travel is off
    # by 1.1-2.5 mm mean, p95 2.6-5.7, max 7.2 (the chest's drawers, the table's; the cabinet
    # marker's tilt noise at the drawer's lever arm), so 8 mm.
    replan_tol_mm: float = 8.0
    base_tol: float = 0.005  # m: object base estimate vs plan (one observation: p95 1.6 mm, 0.39 deg)
    base_yaw_tol_deg: float = 1.5
    # True final joints vs the goal: the replan tolerance plus the largest observation error
    # (0.85), rounded up: a smaller miss may be seen as within the replan tolerance, and stays.
    goal_tol_deg: float = 2.5
    goal_tol_mm: float = 16.0  # the same rule for a prismatic joint: 8 + 7.2, rounded up
    contact_force: float = 20.0  # N: an unintended contact above this fails the trial
    frames: int = 30  # marker frames averaged per observation (a camera sees many between steps)
    # Frames of the object watched before the first step (10 s of a 30 Hz camera, ~1 s of work): the
    # base's yaw error (0.39 deg p95 from 30 frames at 2 deg noise) is 5 mm at the robot 0.7 m away,
    # and a fold driven 5 mm off the real hinge strains the closed chain until a wrist saturates.
    first_frames: int = 300
    max_replans: int = 3
    settle_s: float = 0.25  # s held at a step's end before the object is observed
    finger_speed: float = 0.5  # rad/s of finger angle
    replan: bool = True
    position_gain: float = 0.1  # pybullet's default; 0.5 let a wrist run away after a release
    # s per replanning planner: only an outer guard against a hung check. Replans are bounded by
    # reachability checks and sampling caps (replan_planners), so a trial's replans are the same
    # on a loaded machine: at load 11, 120 s cut off searches that needed 14-30 s of CPU.
    plan_time_limit: float = 600.0
    # Replans are bounded by work, not time: (planner, reachability checks, sampling cap, fold step
    # as a share of the task's) each.
    # - repair: the plan's own remaining actions checked again in the estimated world, each grasp's
    #   IK seeded where the plan took it (an object a few centimetres off usually takes the same
    #   arm solutions); where an action no longer works, the hand planner searches on from the
    #   last state replayed (within the same checks);
    # - hand: A* from where the robot is (about 900-1000 checks on the full-fold chair 2 cm / 3 deg
    #   off, where the learned planner found none in 500 on two of four);
    # - hand on a lattice of half the task's fold step: in 4 of 16 placements the rear legs' first
    #   fold stopped near 0.6 rad, short of the 1 rad stop, and the whole stance graph was exhausted
    #   at cap 4 (BFS after it too: at one cap both are complete); with 0.5 rad stops A* found a
    #   plan (694 checks on one of them; unseeded, see plan_from_here). Not first: a finer lattice
    #   offers more candidates.
    # The caps are bounded: uncapped, a replayed grasp that is out of reach doubled its cap until
    # one check sampled for minutes (a fixed-base replan of the full-fold plan spent 180 s and
    # 15,000 IK solves on one grasp).
    replan_planners: tuple[tuple[str, int, int, float], ...] = (
        ("repair", 200, 4, 1.0), ("hand", 2000, 4, 1.0), ("hand", 4000, 4, 0.5))
    # With nothing held, a object base seen off the plan's is met by driving the (holonomic) base
    # to the plan's placement relative to the object as seen, and the plan goes on; False: the
    # base stays and the planner replans for where it stands (the robot as a fixed manipulator).
    move_base: bool = True
    base_speed: float = 0.05  # m/s
    base_turn_rate: float = 0.2  # rad/s


@dataclass(frozen=True)
class Perturbation:
    """Magnitudes a trial draws its perturbations from (each trial with its own seed)."""

    base_offset: float = 0.0  # m, in a random horizontal direction
    base_yaw: float = 0.0  # deg, random sign
    joint_offset: float = 0.0  # deg per object joint, random sign (into the joint's range)
    noise_deg: float = 0.0  # marker rotation noise
    noise_mm: float | None = None  # marker position noise (None: the same number as noise_deg)
    push: float = 0.0  # N on the moving link, for 0.2 s in the middle of the first fold
    friction: float = 0.0  # Nm extra hinge friction

    @property
    def marker_mm(self) -> float:
        return self.noise_deg if self.noise_mm is None else self.noise_mm

    def draw(self, task: Task, rng: np.random.Generator) -> Drawn:
        a = rng.uniform(0, 2 * math.pi)
        yaw = math.radians(self.base_yaw) * rng.choice([-1.0, 1.0])
        offsets = []
        for j, q0 in zip(task.scene.articulated.joints, task.start):
            d = math.radians(self.joint_offset) * rng.choice([-1.0, 1.0])
            if not j.lower <= q0 + d <= j.upper:
                d = -d  # into the range: a joint at its limit can only be off one way
            offsets.append(float(np.clip(q0 + d, j.lower, j.upper) - q0))
        push_dir = rng.uniform(0, 2 * math.pi)
        return Drawn(self.base_offset * math.cos(a), self.base_offset * math.sin(a), yaw, tuple(offsets),
                     self.push, (math.cos(push_dir), math.sin(push_dir), 0.0), self.friction)


@dataclass(frozen=True)
class Drawn:
    """One trial's perturbations: the object's real base pose in the planned object frame, etc."""

    dx: float
    dy: float
    dyaw: float  # rad
    joint_offsets: tuple[float, ...]  # rad
    push: float  # N
    push_dir: tuple[float, float, float]
    friction: float  # Nm extra


@dataclass(frozen=True)
class Observation:
    joints: tuple[float, ...]  # rad, estimated
    base: tuple[float, float, float]  # x, y, yaw of the object base in the world, estimated


@dataclass
class StepOutcome:
    failure: str | None = None
    dropped: bool = False
    duration: float = 0.0  # s of simulated time


@dataclass
class TrialResult:
    trial: int
    seed: int
    success: bool
    reason: str
    replans: int
    wall_s: float
    cpu_s: float  # this process's CPU time: the trial's cost whatever else shares the cores
    sim_s: float  # simulated time
    plan_s: float  # the original plan's own (time-parameterised) duration
    final_error_deg: float  # revolute joints (0 with none)
    track_error_deg: float  # max |true object joint - plan| while executing, deg (revolute joints)
    max_contact_n: float
    replan_log: list[str] = field(default_factory=list)
    frames: list = field(default_factory=list, repr=False)
    final_error_mm: float = 0.0  # prismatic joints (0 with none)
    track_error_mm: float = 0.0

    def row(self) -> dict:
        return {"trial": self.trial, "seed": self.seed, "success": int(self.success), "replans": self.replans,
                "wall_s": round(self.wall_s, 2), "cpu_s": round(self.cpu_s, 2), "sim_s": round(self.sim_s, 2),
                "plan_s": round(self.plan_s, 2),
                "final_error_deg": round(self.final_error_deg, 3), "track_error_deg": round(self.track_error_deg, 3),
                "final_error_mm": round(self.final_error_mm, 2), "track_error_mm": round(self.track_error_mm, 2),
                "max_contact_n": round(self.max_contact_n, 1), "reason": self.reason,
                "replan_reasons": " | ".join(self.replan_log)}
