"""The PR2's arm kinematics (pinocchio) against pybullet, and inverse kinematics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from foldenv.model.robots import load_robot

PR2 = load_robot()
HOME = {arm: PR2.arm(arm).home for arm in PR2.arm_names}
ARMS = PR2.arm_names
CONTINUOUS = PR2.arm("right").continuous
from foldenv.model.robot import ArmKinematics
from planners.ik import IKSettings, solve_ik


def rot_err(a: np.ndarray, b: np.ndarray) -> float:
    c = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1) / 2
    return float(math.acos(min(1.0, max(-1.0, c))))


def test_arm_names_and_errors():
    assert PR2.arm("right").joints[0] == "r_shoulder_pan_joint"
    assert PR2.arm("left").joints[-1] == "l_wrist_roll_joint"
    assert PR2.arm("left").tool_frame == "l_gripper_tool_frame"
    assert CONTINUOUS == (4, 6), "forearm and wrist roll are continuous in the URDF"
    with pytest.raises(ValueError, match="unknown arm 'middle'"):
        PR2.arm("middle")
    with pytest.raises(ValueError, match="unknown arm"):
        PR2.slot("r")


def test_joint_limits_are_the_urdf_ones(arms):
    k = arms["right"]
    # r_shoulder_pan_joint in the PR2 URDF: [-2.2854, 0.7146]; elbow flex [-2.3213, 0].
    assert k.lower[0] == pytest.approx(-2.2854, abs=1e-3) and k.upper[0] == pytest.approx(0.7146, abs=1e-3)
    assert k.lower[3] == pytest.approx(-2.3213, abs=1e-3) and k.upper[3] == pytest.approx(0.0, abs=1e-6)
    for j in CONTINUOUS:
        assert k.lower[j] <= -math.pi and k.upper[j] >= math.pi
    for arm in ARMS:
        assert arms[arm].within_limits(np.array(HOME[arm]))


@pytest.mark.parametrize("arm", ARMS)
def test_pinocchio_fk_matches_pybullet(world, arms, arm, rng):
    """Tool frames agree over random joint values, with the scene's base pose and torso."""
    k = arms[arm]
    worst_p = worst_r = 0.0
    for i in range(60):
        # Half within one turn of the rolls (IK's samples), half over the whole range.
        theta = k.sample(rng) if i % 2 else rng.uniform(k.lower, k.upper)
        world.set_arm(arm, theta)
        T_pb = world.tool_pose(arm)
        T_pin = k.fk(theta)
        worst_p = max(worst_p, float(np.linalg.norm(T_pb[:3, 3] - T_pin[:3, 3])))
        worst_r = max(worst_r, rot_err(T_pb, T_pin))
    assert worst_p < 1e-5, f"position disagrees by {worst_p:.2e} m"
    assert worst_r < 1e-4, f"rotation disagrees by {worst_r:.2e} rad"


def test_fk_uses_base_pose_and_torso(task):
    """A different torso height lifts the tool frame by exactly that much."""
    from dataclasses import replace

    pose = task.scene.robot
    low = ArmKinematics(PR2, "left", pose.with_joints(torso_lift_joint=0.05))
    high = ArmKinematics(PR2, "left", pose.with_joints(torso_lift_joint=0.25))
    theta = np.array(HOME["left"])
    d = high.fk(theta)[:3, 3] - low.fk(theta)[:3, 3]
    assert d == pytest.approx([0.0, 0.0, 0.20], abs=1e-9)
    moved = ArmKinematics(PR2, "left", replace(pose, x=pose.x + 0.3))
    assert (moved.fk(theta)[:3, 3] - ArmKinematics(PR2, "left", pose).fk(theta)[:3, 3]) == pytest.approx([0.3, 0, 0], abs=1e-9)


def _reached(k: ArmKinematics, q: np.ndarray, target: np.ndarray, s: IKSettings = IKSettings()) -> None:
    T = k.fk(q)
    assert np.linalg.norm(T[:3, 3] - target[:3, 3]) <= 1.01 * s.pos_tol
    assert rot_err(T, target) <= 1.01 * s.rot_tol


@pytest.mark.parametrize("arm", ARMS)
def test_ik_reaches_sampled_targets_within_limits(arms, arm, rng):
    k = arms[arm]
    solved = 0
    n = 40
    for _ in range(n):
        target = k.fk(k.sample(rng))
        q = solve_ik(k, target, None, rng)
        if q is None:
            continue
        solved += 1
        _reached(k, q, target)
        assert k.within_limits(q)
        for j in CONTINUOUS:  # no seed: the roll angles come back within one turn
            assert -math.pi - 1e-9 <= q[j] <= math.pi + 1e-9
    assert solved >= 0.9 * n, f"IK solved only {solved}/{n} reachable targets"


def test_ik_with_a_seed_stays_near_it(arms, rng):
    k = arms["right"]
    hits = 0
    for _ in range(20):
        seed = k.sample(rng)
        seed[list(CONTINUOUS)] += rng.choice([-1.0, 1.0], size=len(CONTINUOUS)) * 4.0  # beyond +-pi
        seed = np.clip(seed, k.lower, k.upper)
        target = k.fk(k.sample(rng))
        q = solve_ik(k, target, seed, rng)
        if q is None:
            continue
        hits += 1
        _reached(k, q, target)
        assert k.within_limits(q)
        for j in CONTINUOUS:  # continuous joints: the equivalent angle nearest the seed, within range
            nearest = seed[j] + (q[j] - seed[j] + math.pi) % (2 * math.pi) - math.pi
            if k.lower[j] <= nearest <= k.upper[j]:
                assert q[j] == pytest.approx(nearest, abs=1e-9)
            else:
                assert q[j] == pytest.approx(nearest - math.copysign(2 * math.pi, nearest), abs=1e-9)
    assert hits >= 15


def test_ik_seed_at_the_answer_returns_it(arms, rng):
    k = arms["left"]
    for _ in range(10):
        theta = k.sample(rng)
        target = k.fk(theta)
        q = solve_ik(k, target, theta.copy(), rng)
        assert q is not None and np.allclose(q, theta, atol=1e-12), "a seed at the answer must come back unchanged"
        near = np.clip(theta + rng.normal(0, 0.01, 7), k.lower, k.upper)
        q = solve_ik(k, target, near, rng, IKSettings(restarts=0))
        assert q is not None and np.abs(q - theta).max() < 0.05, "a close seed converges to the nearby answer"


def test_ik_seed_convergence_takes_no_restart(arms, rng, monkeypatch):
    """From a seed at the answer no random restart runs: the first start succeeds."""
    k = arms["right"]
    theta = k.sample(rng)
    target = k.fk(theta)
    import planners.ik as ik

    calls = []
    real = ik._descend
    monkeypatch.setattr(ik, "_descend", lambda *a: calls.append(1) or real(*a))
    assert solve_ik(k, target, theta, rng) is not None
    assert len(calls) == 1  # the seed's descent converged: no restart ran


def test_compiled_chain_matches_pinocchio(arms, rng):
    """The arrays IK iterates on give pinocchio's tool pose, and the se(3) log is pinocchio's."""
    import pinocchio as pin

    from planners.serial_chain import _log6, tool_pose

    for k in arms.values():
        for _ in range(50):
            theta = k.sample(rng)
            assert np.abs(tool_pose(k.chain, theta) - k.fk_local(theta).homogeneous).max() < 1e-9
    out = np.empty(6)
    for scale in (1e-8, 0.5, 2.0, 3.1):
        for _ in range(20):
            M = pin.exp6(pin.Motion(rng.normal(size=6) * scale))
            _log6(M.homogeneous, out)
            assert np.abs(out - pin.log6(M).vector).max() < 1e-6


def test_ik_is_deterministic_for_a_given_rng_seed(arms):
    k = arms["right"]
    targets = [k.fk(k.sample(np.random.default_rng(s))) for s in range(5)]
    a = [solve_ik(k, t, None, np.random.default_rng(7)) for t in targets]
    b = [solve_ik(k, t, None, np.random.default_rng(7)) for t in targets]
    for x, y in zip(a, b):
        assert (x is None and y is None) or np.array_equal(x, y)


def test_ik_fails_on_unreachable_target(arms, rng):
    k = arms["right"]
    far = k.fk(np.array(HOME["right"]))
    far[:3, 3] += [3.0, 0.0, 0.0]
    assert solve_ik(k, far, np.array(HOME["right"]), rng) is None
    # Within the shoulder's ball but beyond the arm (straight up, 1.3 m over the shoulder).
    up = np.eye(4)
    up[:3, 3] = k.shoulder + [0.0, 0.0, min(1.3, 0.99 * k.reach)]
    assert solve_ik(k, up, None, rng, IKSettings(restarts=2)) is None


def test_ik_rejects_bad_input(arms, rng):
    k = arms["right"]
    with pytest.raises(ValueError, match="4x4"):
        solve_ik(k, np.eye(3), None, rng)
    with pytest.raises(ValueError, match="7"):
        solve_ik(k, np.eye(4), np.zeros(6), rng)


def test_sampling_n_rows_draws_as_n_single_samples(arms):
    k = arms["right"]
    a, b = np.random.default_rng(7), np.random.default_rng(7)
    rows = k.sample(a, 9)
    singles = np.array([k.sample(b) for _ in range(9)])
    assert rows.shape == (9, k.dof) and np.array_equal(rows, singles)
    assert a.random() == b.random()  # and the stream goes on alike


def test_a_sample_is_what_generator_uniform_draws(arms):
    # The search's random stream (and so its plans) was recorded with Generator.uniform.
    k = arms["left"]
    lo, hi = k.lower.copy(), k.upper.copy()
    lo[list(k.continuous)], hi[list(k.continuous)] = -np.pi, np.pi
    a, b = np.random.default_rng(3), np.random.default_rng(3)
    for _ in range(200):
        assert np.array_equal(k.sample(a), b.uniform(lo, hi))
