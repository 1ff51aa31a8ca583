"""Execute a plan in pybullet dynamics, watch the chair through its markers, replan when it differs.

The executor owns its own pybullet client with gravity on:

- the PR2 (fixed base) at the task's base pose, its arms and fingers under POSITION_CONTROL
  with the URDF's effort limits; the robot's own weight is cancelled each tick (+m g at every
  link's centre of mass), as the real PR2's spring counterbalance does (its arms need 36-42 Nm
  at the shoulder lift joints against a 30 Nm limit);
- the chair with its URDF masses and inertias (from its geometry), its base link fixed at its
  *real* pose (the perturbed one), hinge damping, and Coulomb friction as a velocity motor of
  small force (a real chair's hinges are stiff enough that a part left half-folded stays);
- grasps as fixed constraints, created when the fingers close and removed when they open.
  A friction grasp would need pad contact forces tuned against pybullet's soft contacts and
  would slip at rest; a constraint holds exactly, and its maxForce bounds what it carries, so an
  overloaded grasp slips and a drop is detected (the held link drifts from the gripper).

Each step's waypoints are time-parameterised within the arm joints' URDF velocity limits and an
acceleration limit (toppra) and tracked at 240 Hz. Before the first step and after each step the
chair's base pose and joints are estimated from simulated noisy markers (foldenv.execution.perception's
marker model, on the links' true poses in this simulation) and compared with the plan. Beyond a
tolerance, or when a step fails (a grasp that cannot close at its pose, an arm that cannot track),
the executor replans (`run_trial`): with nothing held, a chair base seen elsewhere is met by
driving the base to the plan's placement relative to it; otherwise `plan_from_here` plans from
the robot's current stance and joints in the estimated world (the plan repaired first: its
remaining actions re-solved with each grasp's IK seeded where the plan took it, a search on from
where that stops; then searches), releasing nothing unless that state is not a valid start there.
Prismatic joints (drawers) are perceived and judged in mm, revolute ones in degrees.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from dataclasses import replace as dc_replace

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint

from foldenv.core.assets import suppress_stdout
from foldenv.core.bullet import BulletClient, body_names
from foldenv.core.bullet import pybullet as p
from foldenv.core.stance import Configuration, Stance, WorldState
from foldenv.execution.perception import (
    default_markers,
    estimate_joints,
    joint_frames,
    links_from_markers,
    perturb,
    quaternion_from_rotation,
    wrap_angle,
)
from foldenv.graph.reachability import Reachability
from foldenv.graph.stance_graph import Action, GraspSeed
from foldenv.model import gripper
from foldenv.model.robot import base_transform
from foldenv.model.robots import load_robot
from foldenv.model.task import Task, start_is_goal
from foldenv.planning.plan_io import plan_document
from foldenv.planning.plan_task import plan_task, repair_plan
from foldenv.sim.visuals import renderable_urdf
from foldenv.sim.world import World, bullet_pose, load_object, object_filters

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
    base_tol: float = 0.005  # m: chair base estimate vs plan (one observation: p95 1.6 mm, 0.39 deg)
    base_yaw_tol_deg: float = 1.5
    # True final joints vs the goal: the replan tolerance plus the largest observation error
    # (0.85), rounded up: a smaller miss may be seen as within the replan tolerance, and stays.
    goal_tol_deg: float = 2.5
    goal_tol_mm: float = 16.0  # the same rule for a prismatic joint: 8 + 7.2, rounded up
    contact_force: float = 20.0  # N: an unintended contact above this fails the trial
    frames: int = 30  # marker frames averaged per observation (a camera sees many between steps)
    # Frames of the chair watched before the first step (10 s of a 30 Hz camera, ~1 s of work): the
    # base's yaw error (0.39 deg p95 from 30 frames at 2 deg noise) is 5 mm at the robot 0.7 m away,
    # and a fold driven 5 mm off the real hinge strains the closed chain until a wrist saturates.
    first_frames: int = 300
    max_replans: int = 3
    settle_s: float = 0.25  # s held at a step's end before the chair is observed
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
    #   IK seeded where the plan took it (a chair a few centimetres off usually takes the same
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
    # With nothing held, a chair base seen off the plan's is met by driving the (holonomic) base
    # to the plan's placement relative to the chair as seen, and the plan goes on; False: the
    # base stays and the planner replans for where it stands (the robot as a fixed manipulator).
    move_base: bool = True
    base_speed: float = 0.05  # m/s
    base_turn_rate: float = 0.2  # rad/s


@dataclass(frozen=True)
class Perturbation:
    """Magnitudes a trial draws its perturbations from (each trial with its own seed)."""

    base_offset: float = 0.0  # m, in a random horizontal direction
    base_yaw: float = 0.0  # deg, random sign
    joint_offset: float = 0.0  # deg per chair joint, random sign (into the joint's range)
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
    """One trial's perturbations: the chair's real base pose in the planned chair frame, etc."""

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
    base: tuple[float, float, float]  # x, y, yaw of the chair base in the world, estimated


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
    track_error_deg: float  # max |true chair joint - plan| while executing, deg (revolute joints)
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


# Time parameterisation ----------------------------------------------------------------
@dataclass
class Phase:
    """A piece of a step: the robot moving along a timed path, or the fingers alone moving."""

    duration: float
    robot: object  # callable t -> (robot dof,) targets, and its derivative
    robot_d: object
    fingers: object  # t -> (arms,)
    obj: object  # t -> planned object joints
    fingers_only: bool = False


def _linear(t0_vals: np.ndarray, t1_vals: np.ndarray, duration: float):
    def f(t):
        s = 0.0 if duration <= 0 else min(max(t / duration, 0.0), 1.0)
        return t0_vals + (t1_vals - t0_vals) * s
    return f


def step_phases(step: dict, vlim: np.ndarray, alim: np.ndarray, finger_speed: float) -> list[Phase]:
    """A plan step cut into timed phases: robot motion (toppra within vlim, alim) and finger-only moves."""
    robot = np.asarray(step["robot_waypoints"], float)
    n = len(robot)
    objq = np.asarray(step["object_waypoints"], float)
    objq = objq if len(objq) == n else np.repeat(objq[:1], n, axis=0)
    fingers = np.asarray(step.get("finger_waypoints") or [[0.0] * len(step.get("stance_before") or (0, 0))] * n, float)
    phases, k = [], 0
    while k < n - 1:
        if np.abs(robot[k + 1] - robot[k]).max() < 1e-6:  # the fingers alone move here
            d = max(0.2, float(np.abs(fingers[k + 1] - fingers[k]).max()) / finger_speed)
            q = robot[k]
            phases.append(Phase(d, lambda t, q=q: q, lambda t, z=np.zeros(len(q)): z, _linear(fingers[k], fingers[k + 1], d),
                                lambda t, o=objq[k]: o, fingers_only=True))
            k += 1
            continue
        e = k
        while e < n - 1 and np.abs(robot[e + 1] - robot[e]).max() >= 1e-6:
            e += 1
        phases.append(_timed_path(robot[k:e + 1], fingers[k:e + 1], objq[k:e + 1], vlim, alim))
        k = e
    return phases


def _timed_path(robot, fingers, objq, vlim, alim) -> Phase:
    # Densify so the cubic spline through the waypoints stays within millimetres of the checked
    # straight segments between them (its overshoot is a fraction of the spacing).
    rows = [np.hstack([robot[0], fingers[0], objq[0]])]
    for i in range(1, len(robot)):
        m = max(1, int(np.ceil(np.abs(robot[i] - robot[i - 1]).max() / 0.03)))
        a = np.hstack([robot[i - 1], fingers[i - 1], objq[i - 1]])
        b = np.hstack([robot[i], fingers[i], objq[i]])
        rows += [a + (b - a) * (j / m) for j in range(1, m + 1)]
    way = np.array(rows)
    nr, nf = robot.shape[1], fingers.shape[1]
    seg = np.abs(np.diff(way[:, :nr], axis=0)).max(axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    s /= s[-1]
    path = ta.SplineInterpolator(s, way)
    big = np.full(way.shape[1] - nr, 1e3)  # fingers and the object follow the path, unconstrained
    v = np.concatenate([vlim, big])
    a = np.concatenate([alim, big])
    cons = [constraint.JointVelocityConstraint(np.stack([-v, v], axis=1)),
            constraint.JointAccelerationConstraint(np.stack([-a, a], axis=1))]
    gridpoints = np.linspace(0, 1, min(400, max(50, 4 * len(way))))
    traj = algo.TOPPRA(cons, path, gridpoints=gridpoints, parametrizer="ParametrizeConstAccel").compute_trajectory(0, 0)
    if traj is None:  # not expected for box limits; fall back to a slow, safe timing
        d = float(s[-1] * 0 + np.abs(np.diff(way[:, :nr], axis=0)).sum(axis=0).max() / (0.5 * vlim.min()))
        return Phase(d, lambda t: path(min(t / d, 1.0))[:nr], lambda t: np.zeros(nr),
                     lambda t: path(min(t / d, 1.0))[nr:nr + nf], lambda t: path(min(t / d, 1.0))[nr + nf:])
    d = float(traj.duration)
    return Phase(d, lambda t: traj(min(t, d))[:nr], lambda t: traj(min(t, d), 1)[:nr],
                 lambda t: traj(min(t, d))[nr:nr + nf], lambda t: traj(min(t, d))[nr + nf:])


def plan_duration(doc: dict, settings: ExecSettings = ExecSettings()) -> float:
    """The plan's own duration (s) when time-parameterised as the executor runs it, settling included."""
    vlim, alim = _arm_limits(settings, load_robot((doc.get("task", {}).get("robot") or {}).get("file")))
    return sum(sum(ph.duration for ph in step_phases(s, vlim, alim, settings.finger_speed)) + settings.settle_s
               for s in doc["steps"])


def _arm_limits(settings: ExecSettings, model) -> tuple[np.ndarray, np.ndarray]:
    return model.velocity_limits() * settings.velocity_scale, np.full(model.dof, settings.accel_limit)


# The physics world ----------------------------------------------------------------------
def _planar(T: np.ndarray) -> tuple[float, float, float]:
    return float(T[0, 3]), float(T[1, 3]), math.atan2(T[1, 0], T[0, 0])


class PhysicsExecutor(BulletClient):
    """The robot and the chair in a pybullet dynamics client this object owns."""

    def __init__(self, task: Task, drawn: Drawn, settings: ExecSettings = ExecSettings()):
        self.task, self.drawn, self.settings = task, drawn, settings
        scene = task.scene
        self.obj = scene.articulated
        self.model = scene.robot_model
        self.arms = self.model.arm_names
        self.client = c = p.connect(p.DIRECT)
        p.setGravity(0, 0, -GRAVITY, physicsClientId=c)
        p.setTimeStep(1.0 / SIM_HZ, physicsClientId=c)
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[3, 3, 0.05], physicsClientId=c)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[3, 3, 0.05], rgbaColor=[0.85, 0.85, 0.8, 1], physicsClientId=c)
        self.floor = p.createMultiBody(0, col, vis, [0, 0, -0.05], physicsClientId=c)
        # Where the plan has the object's root (the task's pose, planar) and where it really is.
        x, y, z, yaw = scene.object.pose
        self.plan_T = base_transform(x, y, yaw)
        real = _planar(self.plan_T @ base_transform(drawn.dx, drawn.dy, drawn.dyaw))
        with suppress_stdout():
            self.robot = p.loadURDF(str(renderable_urdf(self.model.bullet_urdf())),
                                    scene.robot_base_position(), scene.robot_base_orientation(),
                                    useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c)
            self.chair = load_object(c, scene, (real[0], real[1], z, real[2]), flags=p.URDF_USE_INERTIA_FROM_FILE)
        self.links, joints = body_names(self.robot, c)
        self.efforts, self.movable = {}, []
        for j in joints.values():
            info = p.getJointInfo(self.robot, j, physicsClientId=c)
            if info[2] != p.JOINT_FIXED:
                self.movable.append(j)
                self.efforts[j] = max(float(info[10]), 1.0)
        model, arms = self.model, self.arms
        self.arm_joints = [joints[n] for n in model.joint_names]

        self.finger_joints = {arm: [(joints[n], m, o) for n, m, o in model.arm(arm).gripper.linkage()] for arm in arms}
        self.pad_links = {arm: [self.links[n] for n in model.arm(arm).gripper.pad_links] for arm in arms}
        self.palm = {arm: self.links[model.arm(arm).gripper.palm_link] for arm in arms}
        self.tool = {arm: self.links[model.arm(arm).tool_frame] for arm in arms}
        self._tool_in_link = {arm: model.arm(arm).tool_in_link() for arm in arms}
        self.calibration = {arm: gripper.calibration_of(model.arm(arm).gripper) for arm in arms}
        self.fits = {arm: gripper.fit_grasps(scene.grasps, scene.object.urdf_text(), self.calibration[arm],
                                             model.arm(arm).gripper, base=scene.object.urdf_dir) for arm in arms}
        self.chair_links, cj = body_names(self.chair, c)
        self.chair_joints = [cj[n] for n in self.obj.joint_names]
        # The base and torso rest on the floor by design; the chair's base stands on it.
        arm_links = {self.links[n] for n in model.arm_links() if n in self.links}
        for i in self.links.values():
            if i not in arm_links:
                p.setCollisionFilterPair(self.robot, self.floor, i, -1, 0, physicsClientId=c)
        object_filters(c, self.chair, self.chair_links, self.obj, self.floor)
        # Start: the robot at HOME with open fingers, the chair at its (perturbed) start.
        for name, value in model.locked_values(scene.robot).items():
            p.resetJointState(self.robot, joints[name], value, physicsClientId=c)
        self._reset(self.arm_joints, list(model.home_q()))
        self.fingers = {arm: self.calibration[arm].open for arm in arms}
        for arm in arms:
            self._reset([j for j, _, _ in self.finger_joints[arm]],
                        [m * self.calibration[arm].open + o for _, m, o in self.finger_joints[arm]])
        start = np.asarray(task.start) + np.asarray(drawn.joint_offsets)
        self._reset_chair(start)
        friction = settings.hinge_friction + drawn.friction
        for j in self.chair_joints:
            p.changeDynamics(self.chair, j, jointDamping=settings.hinge_damping, physicsClientId=c)
            p.setJointMotorControl2(self.chair, j, p.VELOCITY_CONTROL, targetVelocity=0, force=friction,
                                    physicsClientId=c)
        # Everything not commanded holds its reset value (torso, head, casters).
        arm_fingers = set(self.arm_joints) | {j for arm in arms for j, _, _ in self.finger_joints[arm]}
        hold = [j for j in self.movable if j not in arm_fingers]
        p.setJointMotorControlArray(self.robot, hold, p.POSITION_CONTROL,
                                    targetPositions=[p.getJointState(self.robot, j, physicsClientId=c)[0] for j in hold],
                                    forces=[self.efforts[j] for j in hold], physicsClientId=c)
        # Every link but the (fixed) base, links on fixed joints too (the upper arm, the forearm).
        self.masses = [(j, p.getDynamicsInfo(self.robot, j, physicsClientId=c)[0])
                       for j in range(p.getNumJoints(self.robot, physicsClientId=c))]
        self.masses = [(j, m) for j, m in self.masses if m > 0]
        self.grasps: dict[str, tuple[int, str, np.ndarray]] = {}  # arm -> (constraint, chair link, T_palm_link)
        self.t = 0.0
        self.max_contact = 0.0
        self.contact_what = ""
        self.frame_every: int | None = None
        self.frames: list = []
        self.caption = ""
        self.push_from = self.push_until = -1.0
        self.push_link = -1
        self.base_frames: list[tuple[float, float, float]] = []
        self.robot_T = scene.robot.transform()  # the base_footprint's world pose (it moves in drive_base)

    def _reset(self, joints, values) -> None:
        p.resetJointStatesMultiDof(self.robot, joints, [[float(v)] for v in values], physicsClientId=self.client)

    def _reset_chair(self, q) -> None:
        p.resetJointStatesMultiDof(self.chair, self.chair_joints, [[float(v)] for v in q], physicsClientId=self.client)

    # State ---------------------------------------------------------------------------
    def robot_q(self) -> np.ndarray:
        return np.array([s[0] for s in p.getJointStates(self.robot, self.arm_joints, physicsClientId=self.client)])

    def chair_q(self) -> np.ndarray:
        return np.array([s[0] for s in p.getJointStates(self.chair, self.chair_joints, physicsClientId=self.client)])

    def _link_T(self, body: int, i: int, com: bool = False) -> np.ndarray:
        c = self.client
        if i == -1:
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=c)
            if not com:
                lpos, lorn = p.getDynamicsInfo(body, -1, physicsClientId=c)[3:5]
                pos, orn = p.multiplyTransforms(pos, orn, *p.invertTransform(lpos, lorn))
            return bullet_pose(pos, orn)
        s = p.getLinkState(body, i, computeForwardKinematics=True, physicsClientId=c)
        return bullet_pose(s[0], s[1]) if com else bullet_pose(s[4], s[5])

    def tool_pose(self, arm: str) -> np.ndarray:
        return self._link_T(self.robot, self.tool[arm]) @ self._tool_in_link[arm]

    def grasp_pose(self, grasp: str) -> np.ndarray:
        """Where grasp point `grasp` really is (the chair's true link pose in this simulation)."""
        g = self.task.scene.grasps[grasp]
        return self._link_T(self.chair, self.chair_links[g.link]) @ g.pose()

    # Perception ----------------------------------------------------------------------
    def observe(self, rng: np.random.Generator, noise_deg: float, noise_mm: float,
                n_frames: int | None = None) -> Observation:
        """The chair's joints and base pose from `frames` noisy marker frames, averaged.

        The markers are read off the links' true poses here; the estimate is
        foldenv.execution.perception's. The base stands on the floor, so its pose is planar: yaw from the
        marker's rotation, position from the marker's position, each averaged over the frames.
        """
        markers = default_markers(self.obj)
        frames = joint_frames(self.obj)
        base = next(n for n, i in self.chair_links.items() if i == -1)
        est, xs, ys, yaws = [], [], [], []
        truth = {link: self._link_T(self.chair, i) for link, i in self.chair_links.items() if link in markers}
        for _ in range(n_frames or self.settings.frames):
            seen = {link: perturb(T @ markers[link].pose(), noise_deg, noise_mm, rng) for link, T in truth.items()}
            links = links_from_markers(markers, seen)
            e = estimate_joints(self.obj, links, frames)
            est.append([e[n].angle for n in self.obj.joint_names])
            # Planar base: yaw of the link's x axis; origin from the marker's position and that yaw
            # (a marker 0.6 m up turns its tilt noise into centimetres if the full pose were used).
            Tb = links[base]
            yaw = math.atan2(Tb[1, 0], Tb[0, 0])
            Tm = seen[base]
            off = markers[base].pose()[:3, 3]
            cz, sz = math.cos(yaw), math.sin(yaw)
            xs.append(Tm[0, 3] - (cz * off[0] - sz * off[1]))
            ys.append(Tm[1, 3] - (sz * off[0] + cz * off[1]))
            yaws.append(yaw)
        # The chair's base is fixed on the floor (nothing here moves it), so every frame of it seen
        # this trial counts; the joints move, so only this observation's frames do.
        self.base_frames += list(zip(xs, ys, yaws))
        xs, ys, yaws = (np.array(v) for v in zip(*self.base_frames))
        yaw = math.atan2(np.mean(np.sin(yaws)), np.mean(np.cos(yaws)))
        # The frames' unclipped angles are averaged, then held to the limits: clipping each frame
        # first would bias a joint at its limit inward (0.65 deg mean error at 2 deg noise, not 0.23).
        q = [min(max(float(v), j.lower), j.upper) for v, j in zip(np.mean(est, axis=0), self.obj.joints)]
        return Observation(tuple(q), (float(np.mean(xs)), float(np.mean(ys)), yaw))

    # Control -------------------------------------------------------------------------
    def _tick(self, q_des, qd_des, finger_des) -> None:
        c = self.client
        forces = [self.efforts[j] for j in self.arm_joints]
        p.setJointMotorControlArray(self.robot, self.arm_joints, p.POSITION_CONTROL, targetPositions=list(q_des),
                                    targetVelocities=list(qd_des), forces=forces,
                                    positionGains=[self.settings.position_gain] * len(self.arm_joints),
                                    velocityGains=[1.0] * len(self.arm_joints),
                                    physicsClientId=c)
        js, ts = [], []
        for arm, angle in zip(self.arms, finger_des):
            for j, m, o in self.finger_joints[arm]:
                js.append(j)
                ts.append(m * angle + o)
        p.setJointMotorControlArray(self.robot, js, p.POSITION_CONTROL, targetPositions=ts,
                                    forces=[self.efforts[j] for j in js], physicsClientId=c)
        # The counterbalance: the robot's weight cancelled at each link's centre of mass.
        states = p.getLinkStates(self.robot, [j for j, _ in self.masses], physicsClientId=c)
        for (j, m), s in zip(self.masses, states):
            p.applyExternalForce(self.robot, j, [0, 0, m * GRAVITY], s[0], p.WORLD_FRAME, physicsClientId=c)
        if self.push_from <= self.t < self.push_until:
            pos = p.getLinkState(self.chair, self.push_link, physicsClientId=c)[0]
            f = [self.drawn.push * d for d in self.drawn.push_dir]
            p.applyExternalForce(self.chair, self.push_link, f, pos, p.WORLD_FRAME, physicsClientId=c)
        p.stepSimulation(physicsClientId=c)
        self.t += 1.0 / SIM_HZ
        self._tick_count = getattr(self, "_tick_count", 0) + 1
        if self._tick_count % 8 == 0:
            self._check_contacts()
        if self.frame_every and self._tick_count % self.frame_every == 0:
            self.frames.append(self.render())

    def _check_contacts(self) -> None:
        """The largest contact force the robot makes with anything but the part a gripper holds."""
        c = self.client
        held = {(pad, self.chair_links[link]) for arm, (_, link, _) in self.grasps.items() for pad in self.pad_links[arm]}
        for pt in p.getContactPoints(bodyA=self.robot, physicsClientId=c):
            if pt[2] == self.chair and (pt[3], pt[4]) in held:
                continue
            if pt[9] > self.max_contact:
                self.max_contact = pt[9]
                rn = {i: n for n, i in self.links.items()}
                other = ({i: n for n, i in self.chair_links.items()}.get(pt[4], "?") if pt[2] == self.chair
                         else "the floor" if pt[2] == self.floor else "robot")
                self.contact_what = f"{rn.get(pt[3], '?')} on {other} at t={self.t:.1f} s"

    def held_slip(self) -> float:
        """How far (m) a held link has moved from where its gripper took it (the worst arm)."""
        worst = 0.0
        for arm, (_, link, T_rel) in self.grasps.items():
            T = np.linalg.inv(self._link_T(self.robot, self.palm[arm], com=True)) @ \
                self._link_T(self.chair, self.chair_links[link], com=True)
            worst = max(worst, float(np.linalg.norm(T[:3, 3] - T_rel[:3, 3])))
        return worst

    def close_grasp(self, arm: str, grasp: str) -> str | None:
        """Make the grasp if the gripper is at its grasp point (a constraint from here on), else why not."""
        s = self.settings
        T_tool, T_g = self.tool_pose(arm), self.grasp_pose(grasp)
        err = float(np.linalg.norm(T_tool[:3, 3] - T_g[:3, 3]))
        rot = math.degrees(math.acos(np.clip((np.trace(T_tool[:3, :3].T @ T_g[:3, :3]) - 1) / 2, -1, 1)))
        if err > s.grasp_pos_tol or rot > s.grasp_rot_tol_deg:
            return (f"the {arm} gripper cannot close on {grasp}: {err * 1000:.0f} mm, {rot:.1f} deg off its grasp point")
        link = self.task.scene.grasps[grasp].link
        c = self.client
        li = self.chair_links[link]
        Tp = self._link_T(self.robot, self.palm[arm], com=True)
        Tc = self._link_T(self.chair, li, com=True)
        T_rel = np.linalg.inv(Tp) @ Tc

        w, x, y, z = quaternion_from_rotation(T_rel[:3, :3])
        cid = p.createConstraint(self.robot, self.palm[arm], self.chair, li, p.JOINT_FIXED, [0, 0, 0],
                                 parentFramePosition=list(T_rel[:3, 3]), childFramePosition=[0, 0, 0],
                                 parentFrameOrientation=[x, y, z, w], childFrameOrientation=[0, 0, 0, 1],
                                 physicsClientId=c)
        p.changeConstraint(cid, maxForce=s.grasp_force, physicsClientId=c)
        # The pads sit on the part's faces; with the constraint holding it, their contact would
        # only fight the constraint.
        for pad in self.pad_links[arm]:
            p.setCollisionFilterPair(self.robot, self.chair, pad, li, 0, physicsClientId=c)
        self.grasps[arm] = (cid, link, T_rel)
        return None

    def open_grasp(self, arm: str) -> None:
        if arm not in self.grasps:
            return
        cid, link, _ = self.grasps.pop(arm)
        p.removeConstraint(cid, physicsClientId=self.client)
        self._pads_released = getattr(self, "_pads_released", []) + [(arm, link)]

    def _restore_pads(self) -> None:
        for arm, link in getattr(self, "_pads_released", []):
            for pad in self.pad_links[arm]:
                p.setCollisionFilterPair(self.robot, self.chair, pad, self.chair_links[link], 1,
                                         physicsClientId=self.client)
        self._pads_released = []

    def follow(self, phases: list[Phase], on_phase=None) -> tuple[StepOutcome, float]:
        """Track timed phases; returns the outcome and the largest |chair - plan| seen per chair joint."""
        s = self.settings
        t0 = self.t
        worst_chair = np.zeros(len(self.chair_joints))
        for k, ph in enumerate(phases):
            if on_phase is not None and (why := on_phase(k, ph)):
                return StepOutcome(why, duration=self.t - t0), worst_chair
            n = max(1, int(math.ceil(ph.duration * SIM_HZ)))
            for i in range(1, n + 1):
                tt = min(i / SIM_HZ, ph.duration)
                q_des = ph.robot(tt)
                self._tick(q_des, ph.robot_d(tt), ph.fingers(tt))
                if i % 4 == 0:
                    q = self.robot_q()
                    err = np.abs(q - q_des)
                    if err.max() > s.track_tol:
                        j = int(np.argmax(err))
                        name = self.model.joint_names[j]
                        return StepOutcome(f"the arm cannot track: {name} {err[j]:.2f} rad off (at {q[j]:.3f}, "
                                           f"wanted {q_des[j]:.3f})", duration=self.t - t0), worst_chair
                    worst_chair = np.maximum(worst_chair, np.abs(self.chair_q() - ph.obj(tt)))
                    if self.grasps and self.held_slip() > s.slip_tol:
                        return StepOutcome("dropped: a held part slipped out of the gripper", dropped=True,
                                           duration=self.t - t0), worst_chair
        last = phases[-1] if phases else None
        if last is not None:
            q_end, f_end = last.robot(last.duration), last.fingers(last.duration)
            for _ in range(int(s.settle_s * SIM_HZ)):
                self._tick(q_end, np.zeros(len(q_end)), f_end)
            if self.grasps and self.held_slip() > s.slip_tol:
                return StepOutcome("dropped: a held part slipped out of the gripper", dropped=True,
                                   duration=self.t - t0), worst_chair
            worst_chair = np.maximum(worst_chair, np.abs(self.chair_q() - last.obj(last.duration)))
        return StepOutcome(duration=self.t - t0), worst_chair

    def drive_base(self, T_new: np.ndarray) -> float:
        """Drive the holonomic base to world pose T_new at a walking pace, the arms holding their
        joints; returns the time taken (s). The base is moved kinematically, as the PR2's
        velocity-controlled base (150 kg) is not pushed off its path by its own arms."""
        s, c = self.settings, self.client
        x0, y0, yaw0 = _planar(self.robot_T)
        x1, y1, yaw1 = _planar(T_new)
        dyaw = wrap_angle(yaw1 - yaw0)
        d = max(0.5, math.hypot(x1 - x0, y1 - y0) / s.base_speed, abs(dyaw) / s.base_turn_rate)
        pos, orn = p.getBasePositionAndOrientation(self.robot, physicsClientId=c)
        T_com, T0 = bullet_pose(pos, orn), self.robot_T
        q, f = self.robot_q(), [self.fingers[a] for a in self.arms]
        n = int(math.ceil(d * SIM_HZ))

        for i in range(1, n + 1):
            k = 0.5 - 0.5 * math.cos(math.pi * i / n)  # smooth start and stop
            T = base_transform(x0 + k * (x1 - x0), y0 + k * (y1 - y0), yaw0 + k * dyaw)
            Tc = T @ np.linalg.inv(T0) @ T_com
            w, x, y, z = quaternion_from_rotation(Tc[:3, :3])
            p.resetBasePositionAndOrientation(self.robot, list(Tc[:3, 3]), [x, y, z, w], physicsClientId=c)
            self._tick(q, np.zeros(len(q)), f)
        self.robot_T = base_transform(x1, y1, yaw1)
        self.base_frames = []  # the camera moved with the base: the chair is seen afresh from here
        return d

    def hold_still(self, seconds: float) -> None:
        q, f = self.robot_q(), [self.fingers[a] for a in self.arms]
        for _ in range(int(seconds * SIM_HZ)):
            self._tick(q, np.zeros(len(q)), f)

    # Rendering -----------------------------------------------------------------------
    def render(self, width: int = 320, height: int = 240) -> np.ndarray:
        c = self.client
        view = p.computeViewMatrixFromYawPitchRoll((0.0, -0.3, 0.5), 2.0, 135.0, -22.0, 0, 2, physicsClientId=c)
        proj = p.computeProjectionMatrixFOV(50, width / height, 0.05, 10, physicsClientId=c)
        img = p.getCameraImage(width, height, view, proj, renderer=p.ER_TINY_RENDERER, lightDirection=[1, -1, 2],
                               shadow=0, physicsClientId=c)
        rgb = np.reshape(np.asarray(img[2], dtype=np.uint8), (height, width, 4))[:, :, :3].copy()
        if self.caption:
            from PIL import Image, ImageDraw  # rendering only

            im = Image.fromarray(rgb)
            ImageDraw.Draw(im).text((4, 4), self.caption, fill=(200, 0, 0))
            rgb = np.asarray(im)
        return rgb


# Trials ---------------------------------------------------------------------------------
def base_off(T_seen: np.ndarray, plan_T: np.ndarray, s: ExecSettings) -> str | None:
    """How the chair base seen differs from where the plan has it, if beyond the tolerances."""
    x, y, yaw = _planar(np.linalg.inv(plan_T) @ T_seen)
    d = math.hypot(x, y)
    if d > s.base_tol or abs(math.degrees(yaw)) > s.base_yaw_tol_deg:
        return f"chair base {d * 1000:.0f} mm, {math.degrees(yaw):+.1f} deg off the plan's"
    return None


def joint_errors(joints, a, b) -> tuple[np.ndarray, np.ndarray]:
    """|a - b| per joint: in degrees for revolute joints (0 for prismatic ones), and in mm for
    prismatic joints (0 for revolute ones)."""
    d = np.abs(np.asarray(a, float) - np.asarray(b, float))
    prismatic = np.array([j.prismatic for j in joints], bool)
    return np.where(prismatic, 0.0, np.degrees(d)), np.where(prismatic, 1e3 * d, 0.0)


def _deviation(obs: Observation, planned_q, plan_T: np.ndarray, s: ExecSettings, joints) -> str | None:
    """Why what is seen differs from the plan beyond the tolerances, or None."""
    if why := base_off(base_transform(*obs.base), plan_T, s):
        return why
    deg, mm = joint_errors(joints, obs.joints, planned_q)
    over = np.maximum(deg / s.replan_tol_deg, mm / s.replan_tol_mm)
    if over.max() > 1.0:
        j = int(np.argmax(over))
        return (f"{joints[j].name} seen {mm[j]:.1f} mm off the plan" if joints[j].prismatic
                else f"{joints[j].name} seen {deg[j]:.1f} deg off the plan")
    return None


def on_plan(obs: Observation, planned_q, s: ExecSettings, joints) -> Observation:
    """The estimate with each joint within the replan tolerance of the plan taken at the plan's
    value: a difference that small is noise as `_deviation` judges, and a planner given it would
    fold a joint back by a fraction of a degree, or not replay the plan's own folds."""
    deg, mm = joint_errors(joints, obs.joints, planned_q)
    near = (deg <= s.replan_tol_deg) & (mm <= s.replan_tol_mm)
    return replace(obs, joints=tuple(float(p if n else o) for o, p, n in zip(obs.joints, planned_q, near)))


def estimated_task(task: Task, obs: Observation, robot_T: np.ndarray | None = None) -> Task:
    """The task as perceived: start at the estimated joints, and the robot's base (world pose
    `robot_T`, default the task's) placed relative to the object's root as it is seen there."""
    r = task.scene.robot
    x, y, _, yaw = task.scene.object.pose
    T = base_transform(x, y, yaw) @ np.linalg.inv(base_transform(*obs.base)) @ (r.transform() if robot_T is None else robot_T)
    x, y, yaw = _planar(T)
    scene = replace(task.scene, robot=replace(r, x=x, y=y, yaw=yaw))
    start = tuple(min(max(v, j.lower), j.upper) for v, j in zip(obs.joints, task.scene.articulated.joints))
    return replace(task, scene=scene, start=start, name=f"{task.name}-replan")


def current_state(ex: PhysicsExecutor, reach, task_est: Task, rng: np.random.Generator) -> WorldState | str:
    """The robot's stance and joints now, as a start state in the estimated world, or why not.

    Each held arm's joints are moved to its grasp point on the *estimated* chair (IK from where
    the arm is: the grasp was made on the real chair, a few millimetres away), so the planner
    starts from a state that is consistent in its own world; the executor's next step takes
    the arms there. A state in collision there (or a grasp the arm cannot reach) is refused.
    """


    robot = ex.robot_q()
    stance = Stance()
    follow = dc_replace(reach.settings.ik, restarts=0, max_iters=50)
    for arm, g in ex.held.items():
        sl = ex.model.slot(arm)
        q = reach.grasp_ik(arm, g, task_est.start, robot[sl], rng, follow)
        if not isinstance(q, np.ndarray):
            return f"the {arm} gripper's grasp {g} on the estimated chair: {q.reason}"
        if np.abs(q - robot[sl]).max() > ex.settings.track_tol:
            return f"the {arm} gripper's grasp {g} on the estimated chair is on another arm solution"
        robot[sl] = q
        stance = stance.with_grasp(arm, g)
    state = WorldState(Configuration(stance, tuple(task_est.start)), tuple(float(v) for v in robot))
    with reach.world.saved():
        why = reach.state_collision(state)
    return f"the current state in the estimated world: {why}" if why else state


def retreat_from_failed_grasp(ex: PhysicsExecutor, step: dict, vlim, alim) -> str | None:
    """A grasp that could not close: back out along the step's own approach, opening fully."""
    arm = step["arm"]
    robot = step["robot_waypoints"][:-1][::-1]  # the approach line back out, ending at the pre-grasp
    fingers = step["finger_waypoints"][:-1][::-1]  # at the clearance width, then fully open
    robot = [list(ex.robot_q())] + robot
    fingers = [fingers[0]] + fingers
    out, _ = ex.follow(step_phases({"robot_waypoints": robot, "object_waypoints": step["object_waypoints"][:1],
                                    "finger_waypoints": fingers}, vlim, alim, ex.settings.finger_speed))
    ex.fingers = dict(zip(ex.arms, fingers[-1]))
    ex._restore_pads()
    return out.failure and f"retreating the {arm} gripper: {out.failure}"


def plan_actions(steps: list[dict], joint_names: list[str], first: int = 0) -> list:
    """The stance-graph actions of a plan's transitions from transition `first` on."""

    out, seen = [], set()
    for st in steps:
        t = st["transition"]
        if t < first or t in seen or st["kind"] == "move":
            continue
        seen.add(t)
        if st["kind"] == "grasp":
            out.append(Action("grasp", st["arm"], st["stance_after"][st["arm"]]))
        elif st["kind"] == "release":
            out.append(Action("release", st["arm"]))
        else:
            a, b = np.asarray(st["object_waypoints"][0]), np.asarray(st["object_waypoints"][-1])
            j = int(np.argmax(np.abs(b - a)))
            out.append(Action("fold", joint=joint_names[j], target=float(b[j])))
    return out


def plan_grasp_seeds(steps: list[dict], model) -> list:
    """Where the plan's arms were as they closed on each grasp (seeds for repairing the plan)."""

    return [GraspSeed(st["arm"], st["stance_after"][st["arm"]], tuple(st["object_waypoints"][-1]),
                      tuple(st["robot_waypoints"][-1][model.slot(st["arm"])]))
            for st in steps if st["kind"] == "grasp"]


def plan_from_here(ex: PhysicsExecutor, task_est: Task, rng: np.random.Generator, actions: list, seeds: list):
    """Plan from where the robot is (its stance and joints, the chair as estimated).

    `actions`: the plan's remaining actions (for the repair); `seeds`: where the plan held its
    grasps (`plan_grasp_seeds`). Nothing is released unless the current state is not a valid
    start in the estimated world; only then do the grippers open, retreat and go HOME
    (`recover`), and the plan starts there. Returns (PlanResult, None) or (None, why not).
    """

    s = ex.settings
    task_est = task_est.with_seed(int(rng.integers(0, 2**31 - 1)))
    with World(task_est.scene) as world:
        start = current_state(ex, Reachability(world, seed=task_est.budget.seed), task_est, rng)
        if isinstance(start, str):
            ex.replan_notes.append(f"recovering ({start})")
            if (fail := recover(ex, task_est, rng)) is not None:
                return None, f"recovery failed: {fail}"
            start = None  # HOME, nothing held: the task's own start
        whys = []
        for planner, checks, cap, step in s.replan_planners:
            # A finer lattice is a search for another plan: the old plan's arm solutions would pull its
            # grasps back to the branch that failed (seeded, 4000 checks found nothing where 694 did).
            bounds = dict(time_limit=s.plan_time_limit, world=world, max_checks=checks, start=start,
                          grasp_seeds=seeds if step == 1.0 else None, max_cap=cap)
            b = task_est.budget  # a joint's own fold step in the object's facts is kept
            task_p = task_est if step == 1.0 else replace(task_est, budget=replace(
                b, fold_step=b.fold_step * step, prismatic_fold_step=b.prismatic_fold_step * step))
            if planner == "repair":
                result = repair_plan(task_p, actions, **bounds)
            else:
                result = plan_task(task_p, planner=planner, **bounds)
            if result.solved:
                whys.append(f"{result.planner}{'' if step == 1.0 else f' (fold step x{step:g})'}: {result.search.reason} "
                            f"({result.search.stats.reachability_checks} checks)")
                ex.replan_notes.append("; ".join(whys))
                return result, None
            whys.append(f"{planner}{'' if step == 1.0 else f' (fold step x{step:g})'}: {result.search.reason}")
    return None, f"replanning failed: {'; '.join(whys)}"


def recover(ex: PhysicsExecutor, task_est: Task, rng: np.random.Generator) -> str | None:
    """Held grippers open and retreat along their approach, then both arms go HOME (OMPL). None or why not."""

    vlim, alim = _arm_limits(ex.settings, ex.model)
    fs = ex.settings.finger_speed
    model, arms = ex.model, ex.arms
    with World(task_est.scene) as world:
        reach = Reachability(world, seed=int(rng.integers(0, 2**31 - 1)))
        obj_q = task_est.start
        for arm in [a for a in arms if a in ex.grasps]:
            g = ex.held[arm]
            fit = world.fits[arm][g]
            q = ex.robot_q()
            k = arms.index(arm)
            mine = q[model.slot(arm)]
            ex.open_grasp(arm)
            f0 = [ex.fingers[a] for a in arms]
            f1 = list(f0)
            f1[k] = fit.clear
            line = reach.approach_line(arm, g, obj_q, mine, rng)
            if line is None:
                return f"cannot retreat the {arm} gripper from {g}"
            # The line starts at the grasp (these joints): open to clear there, retreat, open fully.
            robot = [list(q)] + [list(model.joined(q, arm, qa)) for qa in line[::-1]]
            robot.append(robot[-1])
            f2 = list(f1)
            f2[k] = ex.calibration[arm].open
            fingers = [f0] + [f1] * len(line) + [f2]
            out, _ = ex.follow(step_phases({"robot_waypoints": robot, "object_waypoints": [list(obj_q)],
                                            "finger_waypoints": fingers}, vlim, alim, fs))
            ex.fingers = dict(zip(arms, f2))
            if out.failure:
                return out.failure
        ex._restore_pads()
        for arm in arms:
            q = ex.robot_q()
            mine, home = q[model.slot(arm)], np.asarray(model.arm(arm).home)
            if np.abs(mine - home).max() < 1e-3:
                continue
            planner = reach.arm_planner(arm, q, obj_q, {})
            path, why = planner.plan(mine, home, int(rng.integers(1, 2**31 - 1)))
            if path is None:
                return f"no path home for the {arm} arm: {why}"
            robot = [list(model.joined(q, arm, qa)) for qa in path]
            out, _ = ex.follow(step_phases({"robot_waypoints": robot, "object_waypoints": [list(obj_q)],
                                            "finger_waypoints": [[ex.fingers[a] for a in arms]] * len(robot)},
                                           vlim, alim, fs))
            if out.failure:
                return out.failure
    return None


def run_step(ex: PhysicsExecutor, step: dict, vlim, alim) -> tuple[StepOutcome, float]:
    """One plan step in physics: grasps close (a constraint) at the end of a grasp, open at a release's start."""
    phases = step_phases(step, vlim, alim, ex.settings.finger_speed)
    kind, arm = step["kind"], step.get("arm")
    objq = np.asarray(step["object_waypoints"])
    moving = np.flatnonzero(np.abs(objq[-1] - objq[0]) > 1e-6)

    def on_phase(k: int, ph: Phase) -> str | None:
        if kind == "grasp" and ph.fingers_only and k == len(phases) - 1:
            g = step["stance_after"][arm]
            why = ex.close_grasp(arm, g)
            if why is None:
                ex.held[arm] = g
            return why
        if kind == "release" and k == 0:
            ex.open_grasp(arm)
            ex.held.pop(arm, None)
        if kind == "fold" and not ph.fingers_only and len(moving) and ex.drawn.push > 0 and not ex.pushed:
            # The push: in the middle of the first fold, on the link that folds.
            child = ex.obj.joints[int(moving[0])].child
            ex.push_link = ex.chair_links[child]
            ex.push_from, ex.push_until = ex.t + ph.duration / 2, ex.t + ph.duration / 2 + 0.2
            ex.pushed = True
        return None

    out, worst = ex.follow(phases, on_phase)
    if step.get("finger_waypoints"):
        ex.fingers = dict(zip(ex.arms, step["finger_waypoints"][-1]))
    if kind == "release":
        ex._restore_pads()
    if out.failure and kind == "grasp" and arm not in ex.held and not out.dropped and ex.settings.replan:
        # The fingers did not close: nothing holds, so the arm backs out the way it came.
        if (why := retreat_from_failed_grasp(ex, step, vlim, alim)) is not None:
            out = StepOutcome(f"{out.failure}; {why}", duration=out.duration)
    return out, worst


def run_trial(task: Task, doc: dict, perturbation: Perturbation, seed: int, settings: ExecSettings = ExecSettings(),
              trial: int = 0, record: bool = False, log=None) -> TrialResult:
    """Execute `doc` (planned for `task`) once in physics under perturbations drawn with `seed`."""

    wall0, cpu0 = time.monotonic(), time.process_time()
    rng = np.random.default_rng(seed)
    drawn = perturbation.draw(task, rng)
    s = settings
    vlim, alim = _arm_limits(s, task.scene.robot_model)
    plan_s = plan_duration(doc, s)
    names = task.scene.articulated.joint_names
    joints = task.scene.articulated.joints
    noise = (perturbation.noise_deg, perturbation.marker_mm)
    replan_log: list[str] = []
    track = np.zeros(len(joints))
    reason = ""
    with PhysicsExecutor(task, drawn, s) as ex:
        ex.held, ex.pushed, ex.push_from, ex.replan_notes = {}, False, -1.0, []
        if record:
            ex.frame_every = int(SIM_HZ / 6)
        ex.hold_still(s.settle_s)  # the chair settles on its hinges under gravity
        steps, plan_T, i = doc["steps"], ex.plan_T, 0
        obs = ex.observe(rng, *noise, n_frames=s.first_frames)
        expect_q = steps[0]["object_waypoints"][0]
        why = _deviation(obs, expect_q, plan_T, s, joints)
        redo = 0  # the plan's transition to take up again on a replan
        while True:
            if why and s.replan:
                if len(replan_log) >= s.max_replans:
                    reason = f"gave up after {s.max_replans} replans: {why}"
                    break
                T_seen = base_transform(*obs.base)
                if s.move_base and not ex.held and base_off(T_seen, plan_T, s):
                    # Stand where the plan has the robot relative to the chair as seen.
                    T_new = T_seen @ np.linalg.inv(plan_T) @ ex.robot_T
                    dx, dy, dyaw = _planar(np.linalg.inv(ex.robot_T) @ T_new)
                    ex.caption = f"replan: {why}: drive the base"
                    replan_log.append(f"after step {i}: {why}: the base drives {math.hypot(dx, dy) * 1000:.0f} mm, "
                                      f"{math.degrees(dyaw):+.1f} deg to the plan's placement")
                    if log:
                        log(f"  trial {trial}: {replan_log[-1]}")
                    ex.drive_base(T_new)
                    plan_T = T_seen
                    obs = ex.observe(rng, *noise, n_frames=s.first_frames)
                    why = _deviation(obs, expect_q, plan_T, s, joints)
                    continue
                task_est = estimated_task(task, on_plan(obs, expect_q, s, joints), ex.robot_T)
                ex.caption = f"replan: {why}"
                replan_log.append(f"after step {i}: {why}")
                if log:
                    log(f"  trial {trial}: replan after step {i}: {why}")
                if start_is_goal(task_est.start, task_est.goal):
                    break
                result, fail = plan_from_here(ex, task_est, rng, plan_actions(steps, names, redo),
                                              plan_grasp_seeds(steps, ex.model))
                if ex.replan_notes:
                    replan_log[-1] += f" ({'; '.join(ex.replan_notes)})"
                    ex.replan_notes = []
                if fail is not None:
                    reason = fail
                    break
                steps, plan_T, i, redo = plan_document(result)["steps"], base_transform(*obs.base), 0, 0
                obs = ex.observe(rng, *noise)
                ex.caption = f"replanned ({len(replan_log)}): {why}"  # stays on the recording from here
            if i == len(steps):
                break
            out, worst = run_step(ex, steps[i], vlim, alim)
            track = np.maximum(track, worst)
            if out.failure:
                if out.dropped or not s.replan:
                    reason = out.failure
                    break
                obs = ex.observe(rng, *noise)
                why, redo = out.failure, steps[i]["transition"]
                continue
            obs = ex.observe(rng, *noise)
            expect_q = steps[i]["object_waypoints"][-1]
            why = _deviation(obs, expect_q, plan_T, s, joints)
            redo = steps[i]["transition"]
            i += 1
        final = ex.chair_q()
        final_deg, final_mm = (float(e.max()) for e in joint_errors(joints, final, task.goal))
        track_deg, track_mm = (float(e.max()) for e in joint_errors(joints, track, np.zeros(len(joints))))
        contact, sim_s, frames = ex.max_contact, ex.t, ex.frames
        contact_what = ex.contact_what
    if not reason:
        if final_deg > s.goal_tol_deg:
            reason = f"goal missed by {final_deg:.1f} deg"
        elif final_mm > s.goal_tol_mm:
            reason = f"goal missed by {final_mm:.1f} mm"
        elif contact > s.contact_force:
            reason = f"unintended contact of {contact:.0f} N ({contact_what})"
    success = not reason
    return TrialResult(trial, seed, success, reason or "goal reached", len(replan_log), time.monotonic() - wall0,
                       time.process_time() - cpu0, sim_s, plan_s, final_deg, track_deg, contact, replan_log, frames,
                       final_mm, track_mm)
