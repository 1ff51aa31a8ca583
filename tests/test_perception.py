"""Chair state estimation: the quaternion projection, markers simulated in pybullet, the CLI."""

import dataclasses
import itertools
import json
import math
from functools import lru_cache

import numpy as np
import pytest

from foldenv.cli.observe import main as observe_main
from foldenv.execution.perception import (
    MarkerSimulator,
    PerceptionError,
    RotationError,
    UnknownLinkError,
    UnobservedJointError,
    check_pose,
    estimate_joint,
    estimate_joints,
    estimate_start,
    joint_frames,
    links_from_markers,
    observe,
    observe_state,
    perturb,
    pose_from_quaternion,
    project_onto_axis,
    quaternion_from_rotation,
    rotation_about,
    rotation_from_quaternion,
)
from foldenv.model.articulated import ArticulatedObject
from foldenv.model.task import load_task


@lru_cache(maxsize=1)
def _task():
    return load_task()


def _sim():
    task = _task()
    return MarkerSimulator(task.scene.articulated, task.scene.object.urdf_text())


def _axis_quaternion(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.array([math.cos(angle / 2), *(math.sin(angle / 2) * a)])


def _rotation_angle(R):
    return math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2)))


# A URDF that is not the chair: a parent reached through a fixed joint, joint origins with
# full rpy, an unaligned axis, a negative axis, and a base whose inertial frame is offset.
OTHER_URDF = """<?xml version="1.0"?>
<robot name="other">
  <link name="base"><inertial><origin xyz="0.1 -0.2 0.3" rpy="0.2 0.1 -0.3"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="mount"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="hand"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="mount_fixed" type="fixed"><parent link="base"/><child link="mount"/>
    <origin xyz="0.2 0.1 0.5" rpy="0.3 0.2 0.1"/></joint>
  <joint name="shoulder" type="revolute"><parent link="mount"/><child link="arm"/>
    <origin xyz="0.0 0.3 0.1" rpy="0.5 -0.4 1.0"/><axis xyz="0.33333333 0.66666667 0.66666667"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="revolute"><parent link="arm"/><child link="hand"/>
    <origin xyz="0.4 0 0" rpy="-0.7 0.0 0.3"/><axis xyz="0 0 -1"/>
    <limit lower="-1.0" upper="3.0" effort="1" velocity="1"/></joint>
</robot>
"""


# The projection ----------------------------------------------------------------------
def test_projection_of_a_quaternion_in_the_joint_plane_is_itself():
    rng = np.random.default_rng(1)
    for _ in range(50):
        axis = rng.standard_normal(3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(-math.pi, math.pi)
        q = _axis_quaternion(axis, angle)
        proj = project_onto_axis(q, axis)
        assert np.allclose(proj.nearest, q, atol=1e-12)
        assert proj.residual < 1e-12
        assert proj.angle == pytest.approx(angle, abs=1e-12)


def test_projection_handles_the_double_cover():
    axis = np.array([0.0, 0.6, 0.8])
    for angle in (-3.0, -1.0, 0.0, 0.5, 2.9, math.pi):
        q = _axis_quaternion(axis, angle)
        for sign in (1, -1):
            proj = project_onto_axis(sign * q, axis)
            assert -math.pi < proj.angle <= math.pi
            assert abs(math.remainder(proj.angle - angle, 2 * math.pi)) < 1e-12
            assert proj.residual < 1e-12
    assert project_onto_axis(-_axis_quaternion(axis, math.pi), axis).angle == pytest.approx(math.pi)


def test_residual_is_the_off_axis_rotation_and_grows_with_it():
    axis = np.array([0.0, -1.0, 0.0])
    perp = np.array([0.6, 0.0, 0.8])
    residuals = []
    for eps in (0.0, 0.01, 0.05, 0.2, 0.6):
        R = rotation_about(axis, 0.7) @ rotation_about(perp, eps)
        proj = project_onto_axis(quaternion_from_rotation(R), axis)
        assert proj.residual == pytest.approx(eps, abs=1e-9)
        residuals.append(proj.residual)
    assert residuals == sorted(residuals)
    # Noise about the axis itself is indistinguishable from the joint moving: no residual.
    proj = project_onto_axis(quaternion_from_rotation(rotation_about(axis, 0.7 + 0.05)), axis)
    assert proj.residual < 1e-12 and proj.angle == pytest.approx(0.75)


def test_quaternion_and_rotation_round_trip_including_half_turns():
    rng = np.random.default_rng(2)
    axes = [rng.standard_normal(3) for _ in range(30)] + [np.eye(3)[i] for i in range(3)]
    for a in axes:
        a = a / np.linalg.norm(a)
        for angle in (0.3, -2.0, math.pi, math.pi - 1e-9):
            R = rotation_about(a, angle)
            q = quaternion_from_rotation(R)
            assert abs(np.linalg.norm(q) - 1) < 1e-12 and q[0] >= 0
            assert np.allclose(rotation_from_quaternion(q), R, atol=1e-12)


# The chair, observed in pybullet ------------------------------------------------------
def test_zero_noise_recovers_every_joint_across_its_range():
    obj = _task().scene.articulated
    grids = [np.linspace(j.lower, j.upper, 7) for j in obj.joints]
    with _sim() as sim:
        for q in itertools.product(*grids):
            for j in observe_state(obj, sim, q, noise_deg=0.0, noise_mm=0.0):
                assert j.error < 1e-6, (q, j)
                assert j.residual < 1e-6, (q, j)
                assert j.within_limits, (q, j)


def test_sign_conventions_follow_the_urdf_axes():
    obj = _task().scene.articulated
    frames = {f.name: f for f in joint_frames(obj)}
    assert np.allclose(frames["seat_hinge"].axis, [0, -1, 0])
    assert np.allclose(frames["rear_leg_hinge"].axis, [0, 1, 0])
    assert not np.allclose(frames["rear_leg_hinge"].origin[:3, :3], np.eye(3))  # the origin's pitch
    with _sim() as sim:
        for i, name in enumerate(obj.joint_names):
            for value in (0.05, 0.4, 1.2):
                q = [0.0] * len(obj.joint_names)
                q[i] = value
                est = {j.joint: j for j in observe_state(obj, sim, q, 0.0, 0.0)}
                assert est[name].raw > 0 and est[name].raw == pytest.approx(value, abs=1e-6)
                for other in set(obj.joint_names) - {name}:
                    assert abs(est[other].raw) < 1e-6


def test_estimate_agrees_with_the_pinocchio_model():
    obj = _task().scene.articulated
    q = (1.1, 0.6)
    est = estimate_joints(obj, obj.link_poses(q))
    for name, value in zip(obj.joint_names, q):
        assert est[name].angle == pytest.approx(value, abs=1e-12)
        assert est[name].position_residual < 1e-12


def test_another_urdf_with_fixed_joints_rotated_origins_and_unaligned_axes():
    obj = ArticulatedObject(OTHER_URDF)
    rng = np.random.default_rng(3)
    with MarkerSimulator(obj, OTHER_URDF) as sim:
        for _ in range(20):
            q = rng.uniform(obj.lower, obj.upper)
            for j in observe_state(obj, sim, q, 0.0, 0.0):
                assert j.error < 1e-6 and j.residual < 1e-6, (q, j)
            # The pinocchio model and pybullet agree on every link, the offset base included.
            for link in obj.link_names:
                assert np.allclose(sim.link_pose(link), obj.link_pose(q, link), atol=1e-6), link


def test_a_parent_link_offset_on_its_joint_is_taken_into_account():
    # ArticulatedObject names the first link on the parent joint ('base'); naming the URDF
    # parent ('mount', fixed to base at an offset) must give the same angles.
    obj = ArticulatedObject(OTHER_URDF)
    obj.joints[0] = dataclasses.replace(obj.joints[0], parent="mount")
    frames = joint_frames(obj)
    assert frames[0].parent == "mount" and not np.allclose(frames[0].origin, obj.model.jointPlacements[1].homogeneous)
    q = (0.9, -0.6)
    est = estimate_joints(obj, obj.link_poses(q), frames)
    assert [e.angle for e in est.values()] == pytest.approx(q, abs=1e-12)


def test_noise_gives_bounded_error_and_a_residual_that_grows_with_it():
    obj = _task().scene.articulated
    rng = np.random.default_rng(4)
    mean_residual = {}
    with _sim() as sim:
        for noise in (1.0, 4.0):
            errors, residuals = [], []
            for _ in range(100):
                q = rng.uniform(obj.lower + 0.1, obj.upper - 0.1)
                for j in observe_state(obj, sim, q, noise, 2.0, rng):
                    errors.append(j.error)
                    residuals.append(j.residual)
            # Two markers each off by `noise`: the relative rotation is off by at most 2 noise,
            # and its nearest allowed rotation by at most twice that.
            assert max(errors) <= math.radians(4 * noise)
            assert np.mean(errors) < math.radians(noise)
            mean_residual[noise] = np.mean(residuals)
    assert mean_residual[4.0] > 2 * mean_residual[1.0]


def test_perturb_moves_a_pose_by_exactly_the_noise():
    rng = np.random.default_rng(5)
    T = pose_from_quaternion([0.1, 0.2, 0.3], _axis_quaternion([1, 2, 3], 0.8))
    for _ in range(20):
        U = perturb(T, 2.0, 3.0, rng)
        check_pose(U)
        assert math.degrees(_rotation_angle(T[:3, :3].T @ U[:3, :3])) == pytest.approx(2.0, abs=1e-6)
        assert np.linalg.norm(U[:3, 3] - T[:3, 3]) == pytest.approx(3e-3, abs=1e-12)


def test_observe_is_reproducible_from_its_seed():
    a, b, c = observe(_task(), seed=7), observe(_task(), seed=7), observe(_task(), seed=8)
    assert a == b and a != c
    assert a.state == _task().start


def test_a_missing_marker_makes_its_joints_unobserved():
    report = observe(_task(), missing=("seat",))
    by = {j.joint: j for j in report.joints}
    assert by["seat_hinge"].estimate is None and by["seat_hinge"].error is None
    assert "'seat'" in by["seat_hinge"].unobserved
    assert by["rear_leg_hinge"].estimate is not None
    assert report.unobserved == ("seat_hinge",)
    everything = observe(_task(), missing=("back_frame",))
    assert set(everything.unobserved) == set(_task().scene.articulated.joint_names)


def test_estimate_start_is_within_limits_and_refuses_to_guess():
    task = _task()
    obj = task.scene.articulated
    start, report = estimate_start(task, noise_deg=3.0, seed=1)
    assert len(start) == len(obj.joint_names)
    assert obj.values(obj.as_dict(start)) == start  # accepted as a configuration
    assert [j.estimate for j in report.joints] == list(start)
    with pytest.raises(UnobservedJointError, match="rear_leg_hinge") as info:
        estimate_start(task, missing=("rear_legs",))
    assert info.value.report.unobserved == ("rear_leg_hinge",)


# Bad input ---------------------------------------------------------------------------
def test_bad_quaternions_raise_clear_errors():
    axis = [0, 1, 0]
    with pytest.raises(RotationError, match="unit norm"):
        project_onto_axis([1.0, 0.5, 0.0, 0.0], axis)
    with pytest.raises(RotationError, match="non-finite"):
        project_onto_axis([math.nan, 0, 0, 0], axis)
    with pytest.raises(RotationError, match="4 numbers"):
        project_onto_axis([1.0, 0.0, 0.0], axis)
    with pytest.raises(PerceptionError, match="unit vector"):
        project_onto_axis([1.0, 0, 0, 0], [0, 2, 0])
    with pytest.raises(RotationError, match="unit norm"):
        pose_from_quaternion([0, 0, 0], [0.9, 0, 0, 0])


def test_bad_rotations_and_poses_raise_clear_errors():
    with pytest.raises(RotationError, match="orthonormal"):
        quaternion_from_rotation(np.eye(3) * 1.01)
    with pytest.raises(RotationError, match="reflection"):
        quaternion_from_rotation(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(RotationError, match="non-finite"):
        quaternion_from_rotation(np.full((3, 3), math.nan))
    obj = _task().scene.articulated
    poses = obj.link_poses(_task().start)
    poses["seat"] = poses["seat"].copy()
    poses["seat"][0, 0] = math.nan
    with pytest.raises(RotationError, match="'seat'"):
        estimate_joints(obj, poses)
    with pytest.raises(RotationError, match="4x4"):
        estimate_joints(obj, {"seat": np.eye(3)})


def test_unknown_links_and_unobserved_joints_raise_clear_errors():
    task = _task()
    obj = task.scene.articulated
    with pytest.raises(UnknownLinkError, match="'sofa'"):
        estimate_joints(obj, {"sofa": np.eye(4)})
    with pytest.raises(UnknownLinkError, match="'sofa'"):
        observe(task, missing=("sofa",))
    with pytest.raises(UnknownLinkError, match="'sofa'"):
        links_from_markers({}, {"sofa": np.eye(4)})
    seat = next(f for f in joint_frames(obj) if f.name == "seat_hinge")
    with pytest.raises(UnobservedJointError, match="seat_hinge.*'seat'"):
        estimate_joint(seat, {"back_frame": np.eye(4)})
    with pytest.raises(PerceptionError, match="noise_deg"):
        observe(task, noise_deg=-1.0)
    for cls in (RotationError, UnknownLinkError, UnobservedJointError):
        assert issubclass(cls, ValueError)


def test_a_prismatic_joint_is_estimated_as_its_travel_along_the_axis():
    """The wrist made a prismatic joint with an unaligned axis and an rpy origin: pybullet's link
    poses give back the travel it was set to, and a child turned off the slide is a residual."""
    urdf = OTHER_URDF.replace('name="wrist" type="revolute"', 'name="wrist" type="prismatic"').replace(
        '<axis xyz="0 0 -1"/>\n    <limit lower="-1.0" upper="3.0"', '<axis xyz="0 0.6 -0.8"/>\n    <limit lower="-0.1" upper="0.4"')
    obj = ArticulatedObject(urdf)
    frames = joint_frames(obj)
    wrist = next(f for f in frames if f.name == "wrist")
    assert wrist.prismatic and not next(f for f in frames if f.name == "shoulder").prismatic
    with MarkerSimulator(obj, urdf) as sim:
        for q in ([0.3, 0.25], [-1.2, -0.08], [2.0, 0.0]):
            sim.set_state(q)
            poses = {link: sim.link_pose(link) for link in obj.link_names}
            est = estimate_joints(obj, poses, frames)
            assert est["wrist"].angle == pytest.approx(q[1], abs=1e-6)  # metres
            assert est["wrist"].residual < 1e-6 and est["wrist"].position_residual < 1e-6
            assert est["shoulder"].angle == pytest.approx(q[0], abs=1e-6)
        turned = dict(poses)
        turned["hand"] = poses["hand"] @ pose_from_quaternion([0.01, 0, 0], _axis_quaternion([1, 0, 0], 0.1))
        e = estimate_joint(wrist, turned)
        assert e.residual == pytest.approx(0.1, abs=1e-6) and e.position_residual > 0.005
    # Through noisy markers, averaged as the executor does: within millimetres.
    task = load_task("configs/tasks/chest_of_drawers.yaml")
    obj = task.scene.articulated
    rng = np.random.default_rng(0)
    with MarkerSimulator(obj, task.scene.object.urdf_text()) as sim:
        q = [0.5 * j.upper for j in obj.joints]
        seen = [observe_state(obj, sim, q, 2.0, 2.0, rng) for _ in range(30)]
    for k, j in enumerate(seen[0]):
        assert j.prismatic
        assert abs(np.mean([f[k].raw for f in seen]) - q[k]) < 0.008, j.joint  # ExecSettings.replan_tol_mm


# The CLI ----------------------------------------------------------------------------
def test_cli_prints_a_table_and_a_json_last_line(capsys):
    assert observe_main(["--noise-deg", "2", "--seed", "0", "--missing", "seat"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert any(line.startswith("rear_leg_hinge") for line in out)
    last = json.loads(out[-1])
    assert set(last) == set(_task().scene.articulated.joint_names)
    assert last["seat_hinge"] is None and 0 <= last["rear_leg_hinge"] < math.radians(8)


def test_cli_gives_a_drawers_travel_in_metres_not_degrees(capsys):
    assert observe_main(["--task", "configs/tasks/drop_leaf_table.yaml", "--noise-deg", "0", "--noise-mm", "0"]) == 0
    rows = {line.split()[0]: line for line in capsys.readouterr().out.splitlines()[1:-1]}
    assert rows["drawer_slide"].split()[1:4] == ["-", "-", "-"] and "prismatic: m, not rad" in rows["drawer_slide"]
    assert "prismatic" not in rows["leaf_hinge"]


def test_cli_reports_bad_input_without_a_traceback(capsys):
    assert observe_main(["--missing", "sofa"]) == 2
    assert "'sofa'" in capsys.readouterr().err


def test_markers_are_placed_by_the_objects_marker_file_and_a_bad_one_names_its_field(tmp_path):
    from foldenv.core.loader import ConfigError
    from foldenv.execution.perception import GENERIC_MARKER, MARKER_DIR, default_markers, load_markers

    obj = load_task().scene.articulated
    placed = load_markers(MARKER_DIR / "folding_chair.yaml", obj)
    assert default_markers(obj) == placed and set(placed) == set(obj.link_names)
    assert placed[obj.base_link].xyz != GENERIC_MARKER[0]  # the file's placement, not the generic one
    for text, what in [("nope: {xyz: [0, 0, 0], rpy: [0, 0, 0]}", "nope: not a link of the object"),
                       (f"{obj.base_link}: {{xyz: [0, 0], rpy: [0, 0, 0]}}", f"{obj.base_link}.xyz"),
                       (f"{obj.base_link}: {{xyz: [0, 0, 0], rpy: [0, 0, 0], size: 1}}", f"{obj.base_link}.size")]:
        path = tmp_path / "m.yaml"
        path.write_text(text)
        with pytest.raises(ConfigError) as info:
            load_markers(path, obj)
        assert str(info.value).startswith(f"{path}: ") and what in str(info.value), str(info.value)
