"""foldenv/FoldChair-v0: the stance graph as a Gymnasium environment, its cache and `foldenv play`."""

from __future__ import annotations

import io
import subprocess
import sys
import warnings
from argparse import Namespace
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

import foldenv  # noqa: F401  registers the environment
from foldenv.core.stance import Configuration, Stance, WorldState
from foldenv.envs.fold_chair import FoldChairEnv, TaskDistribution
from foldenv.graph.stance_graph import Action
from foldenv.graph.transition_cache import CachedTransition, TransitionCache
from foldenv.model.task import DEFAULT_TASK, load_task
from planners.search import Failure

ENV_ID = "foldenv/FoldChair-v0"
# A small action space for the expensive tests: one grasp per link the folds need.
SMALL = ["back_right_tube_55", "backrest_top_right", "seat_right_edge_12", "rear_leg_diag_06"]
GRASP_SEAT = "right gripper: grasp seat_right_edge_12"
GRASP_BACK = "left gripper: grasp backrest_top_right"
SEAT_UP = "fold seat_hinge up one step"


def index(env, name: str) -> int:
    return env.unwrapped.action_names.index(name)


def masked_random(env, rng) -> int:
    mask = env.unwrapped.action_masks()
    valid = np.flatnonzero(mask)
    return int(rng.choice(valid)) if len(valid) else int(rng.integers(env.action_space.n))


@pytest.fixture(scope="module")
def shared_cache():
    """One in-memory cache for tests that only need answers, not fresh checks."""
    return TransitionCache()


# Registration and spaces -------------------------------------------------------------
def test_import_foldenv_is_cheap_and_registers():
    code = "import sys, foldenv, gymnasium; assert 'pybullet' not in sys.modules and 'pinocchio' not in sys.modules; " \
           "print(gymnasium.spec('foldenv/FoldChair-v0').max_episode_steps)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "60"


def test_make_spaces_follow_the_task():
    env = gym.make(ENV_ID)
    u = env.unwrapped
    task = load_task(DEFAULT_TASK)
    G, J = len(task.scene.grasps), len(task.scene.articulated.joints)
    assert env.spec.id == ENV_ID and env.spec.max_episode_steps == 60
    assert env.action_space.n == 2 * (1 + G) + 2 * J
    assert env.observation_space.shape == (4 * J + 2 * (G + 1) + 15,)
    assert u.action_names[0] == "right gripper: release"
    assert u.action_names[1] == f"right gripper: grasp {list(task.scene.grasps)[0]}"
    assert u.action_names[1 + G] == "left gripper: release"
    assert u.action_names[-2:] == [f"fold {task.scene.articulated.joint_names[-1]} up one step",
                                   f"fold {task.scene.articulated.joint_names[-1]} down one step"]
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    assert u._world is None  # nothing has needed pybullet yet
    env.close()


def test_out_of_range_action_raises_value_error():
    env = gym.make(ENV_ID, grasps=SMALL)
    env.reset(seed=0)
    n = env.action_space.n
    for bad in (-1, n, 2.5, "1", True, None):
        with pytest.raises(ValueError, match="is not in Discrete"):
            env.unwrapped.step(bad)
    env.unwrapped.step(np.int64(0))  # numpy integers are fine
    env.close()


def test_unknown_task_or_grasp_is_a_clear_error():
    from foldenv.model.grasps import ConfigError

    with pytest.raises(ConfigError, match="nor a config name"):
        FoldChairEnv("no_such_task")
    with pytest.raises(ConfigError, match="unknown grasp"):
        FoldChairEnv(grasps=["nope"])


# Gymnasium and SB3 checkers ----------------------------------------------------------
def _checker_warnings(record) -> list[str]:
    return [str(w.message) for w in record if "pybullet" not in str(w.filename)]


def test_gymnasium_check_env(shared_cache, monkeypatch):
    from gymnasium.utils.env_checker import check_env

    # Headless, as in CI: the instance lists only the modes it can show, so the full check
    # (which makes an environment in every listed mode and renders it) passes.
    monkeypatch.delenv("DISPLAY", raising=False)
    env = gym.make(ENV_ID, grasps=SMALL, cache=shared_cache, render_mode="rgb_array", max_episode_steps=8)
    assert env.unwrapped.metadata["render_modes"] == ["rgb_array"]
    assert "human" in FoldChairEnv.metadata["render_modes"]  # what the class can do with a display
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=False)
        from gymnasium.utils.passive_env_checker import env_render_passive_checker

        env_render_passive_checker(env.unwrapped)
    assert _checker_warnings(record) == []
    env.close()


def test_sb3_check_env(shared_cache):
    from stable_baselines3.common.env_checker import check_env

    env = gym.make(ENV_ID, grasps=SMALL, cache=shared_cache, max_episode_steps=8)
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        check_env(env, warn=True)
    assert _checker_warnings(record) == []
    env.close()


def test_rgb_array_render(shared_cache):
    env = gym.make(ENV_ID, grasps=SMALL, cache=shared_cache, render_mode="rgb_array")
    env.reset(seed=0)
    img = env.render()
    assert img.shape == (360, 480, 3) and img.dtype == np.uint8 and img.std() > 1
    env.step(index(env, GRASP_SEAT))
    assert not np.array_equal(env.render(), img)  # the arm moved
    env.close()


def test_human_render_without_display_says_so(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(RuntimeError, match="DISPLAY"):
        gym.make(ENV_ID, render_mode="human")


# Stepping ----------------------------------------------------------------------------
def test_scripted_grasps_and_two_fold_steps():
    # Two steps of half a radian (the default task stops its folds at 1 rad steps).
    task = load_task()
    env = gym.make(ENV_ID, tasks=replace(task, budget=replace(task.budget, fold_step=0.5)), cache=False)
    u = env.unwrapped
    obs, _ = env.reset(seed=0)
    seat = u.joint_names.index("seat_hinge")
    rear = u.joint_names.index("rear_leg_hinge")
    step = u.task.budget.fold_step
    J, G = len(u.joint_names), len(u.grasp_ids)

    # The left gripper cannot take the right tube from the start (its arm hits the back frame
    # on the approach): a failed check leaves the state as it was.
    obs1, reward, term, trunc, info = env.step(index(env, "left gripper: grasp back_right_tube_55"))
    assert info["failure"] is not None and info["failure"].startswith(
        "collision approaching back_right_tube_55 with the left gripper: robot l_") and \
        "hits object back_frame" in info["failure"], info["failure"]
    assert reward == -2.0 and u.state == u.graph.start() and np.array_equal(obs1[:-1], obs[:-1])
    obs, _ = env.reset(seed=0)

    # Folding with nothing held is not allowed: the state stays, the penalty is paid.
    obs1, reward, term, trunc, info = env.step(index(env, SEAT_UP))
    assert info["failure_kind"] == "illegal" and "seat_hinge folds only while" in info["failure"]
    assert reward == -2.0 and u.state == u.graph.start() and np.array_equal(obs1[:-1], obs[:-1])

    for name, stance in ((GRASP_SEAT, Stance(right="seat_right_edge_12")),
                         (GRASP_BACK, Stance(right="seat_right_edge_12", left="backrest_top_right"))):
        obs, reward, term, trunc, info = env.step(index(env, name))
        assert info["failure"] is None, info["failure"]
        assert info["transition"] == "grasp" and reward == -1.0 and u.state.stance == stance
        assert u.state.object_q == (0.0, 0.0)
    assert obs[3 * J + seat] == 1.0 and obs[3 * J + rear] == 0.0  # the seat can fold now
    right = 4 * J + u.grasp_ids.index("seat_right_edge_12")
    assert obs[right] == 1.0 and obs[4 * J:4 * J + G + 1].sum() == 1.0

    for k in (1, 2):
        before = u.state.object_q
        obs, reward, term, trunc, info = env.step(index(env, SEAT_UP))
        assert info["failure"] is None, info["failure"]
        assert info["transition"] == "fold" and not term
        assert u.state.object_q[seat] == pytest.approx(k * step, abs=1e-3)
        assert u.state.object_q[rear] == before[rear]
        lo, hi = u.task.scene.articulated.joints[seat].lower, u.task.scene.articulated.joints[seat].upper
        assert obs[seat] == pytest.approx((k * step - lo) / (hi - lo), abs=1e-3)
    obs, reward, term, trunc, info = env.step(index(env, "fold rear_leg_hinge up one step"))
    assert info["failure_kind"] == "illegal"  # the rear legs are not held
    env.close()


def test_fold_lattice_stays_within_the_joint_limits_exactly():
    # seat_hinge's upper limit is 1.7108: rounding the lattice to the 1 mrad resolution gave 1.711.
    task = load_task()
    for start in (task.start, (0.0, 0.2004), (0.0, 1.7104)):
        env = gym.make(ENV_ID, cache=False)
        env.reset(options={"task": replace(task, start=start)})
        graph = env.unwrapped.graph
        for j, joint in enumerate(graph.obj.joints):
            lat = graph.lattice(j)
            assert lat.min() == joint.lower and lat.max() == joint.upper, (joint.name, lat)
            assert graph.step_value(j, joint.upper, 1) is None
            assert start[j] in lat or abs(lat - start[j]).min() <= graph.resolution / 2
        env.close()


def test_mask_is_the_reachability_of_each_action_and_is_cached():
    env = gym.make(ENV_ID, grasps=SMALL)
    u = env.unwrapped
    env.reset(seed=0)
    mask = u.action_masks()
    legal = u.legal_mask()
    assert mask.dtype == bool and mask.shape == (env.action_space.n,)
    assert not (mask & ~legal).any() and mask.any()
    # The mask's checks are reported by the next step, which itself is a cache hit.
    work = env.step(int(np.flatnonzero(mask)[0]))[4]["work"]
    assert work["reachability_checks"] == legal.sum() and work["cache_hits"] == 1
    assert work["world"]["reachability_queries"] >= legal.sum()
    # The mask again: from the per-state cache, no work at all.
    env.reset(seed=0)
    checks = u.cache.misses
    assert np.array_equal(u.action_masks(), mask) and u.cache.misses == checks

    # Every masked action steps for free; the mask agrees with checks made afresh.
    fresh = gym.make(ENV_ID, grasps=SMALL, cache=False)
    for i in range(env.action_space.n):
        env.reset(seed=0)
        fresh.reset(seed=0)
        info = env.step(i)[4]
        assert info["work"]["reachability_checks"] == 0
        assert (info["failure"] is None) == bool(mask[i]), (u.action_names[i], info["failure"])
        assert (fresh.step(i)[4]["failure"] is None) == bool(mask[i]), u.action_names[i]
    env.close()
    fresh.close()


def test_mask_in_info(shared_cache):
    env = gym.make(ENV_ID, grasps=SMALL, cache=shared_cache, mask_in_info=True)
    u = env.unwrapped
    _, info = env.reset(seed=0)
    assert np.array_equal(info["action_mask"], u.action_masks())
    _, _, _, _, info = env.step(index(env, GRASP_SEAT))
    assert np.array_equal(info["action_mask"], u.action_masks())
    env.close()
    lazy = gym.make(ENV_ID, grasps=SMALL, cache=shared_cache, mask="legal")
    _, info = lazy.reset(seed=0)
    assert "action_mask" not in info
    assert np.array_equal(lazy.unwrapped.action_masks(), lazy.unwrapped.legal_mask())
    lazy.close()


def test_same_seed_same_rollout():
    def rollout(seed: int) -> list:
        env = gym.make(ENV_ID, grasps=SMALL, start_steps=1, goal_steps=1, max_episode_steps=12)
        rng = np.random.default_rng(seed)
        obs, info = env.reset(seed=seed)
        out = [(obs, info["task"])]
        for k in range(24):
            a = masked_random(env, rng) if k % 3 else int(rng.integers(env.action_space.n))
            obs, reward, term, trunc, info = env.step(a)
            out.append((obs, reward, term, trunc, info["failure"], info["stance"]))
            if term or trunc:
                obs, info = env.reset()
                out.append((obs, info["task"]))
        env.close()
        return out

    a, b = rollout(3), rollout(3)
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert len(x) == len(y)
        for u, v in zip(x, y):
            assert np.array_equal(u, v) if isinstance(u, np.ndarray) else u == v


def test_episode_ends_at_goal_with_bonus(shared_cache):
    """A task whose goal is two seat steps away: the second fold terminates with the bonus."""
    base = load_task(DEFAULT_TASK)
    base = replace(base, budget=replace(base.budget, fold_step=0.5))  # two steps short of the seat's limit
    step = base.budget.fold_step
    seat = base.scene.articulated.joint_names.index("seat_hinge")
    goal = list(base.start)
    goal[seat] = 2 * step
    env = gym.make(ENV_ID, cache=shared_cache)
    env.reset(seed=0, options={"task": replace(base, goal=tuple(goal))})
    for name in (GRASP_SEAT, GRASP_BACK, SEAT_UP):
        assert not env.step(index(env, name))[2]
    obs, reward, term, trunc, info = env.step(index(env, SEAT_UP))
    assert term and info["is_success"] and reward == -1.0 + 50.0
    assert obs[2 * len(goal):3 * len(goal)].tolist() == [1.0] * len(goal)  # every joint at goal
    env.close()


def test_time_limit_truncates(shared_cache):
    env = gym.make(ENV_ID, grasps=SMALL, cache=shared_cache, max_episode_steps=3, horizon=3)
    obs, _ = env.reset(seed=0)
    assert obs[-1] == 0.0
    results = [env.step(0) for _ in range(3)]
    assert [r[3] for r in results] == [False, False, True]
    assert results[-1][0][-1] == pytest.approx(1.0)  # the step fraction
    env.close()


def test_episode_following_the_planners_plan_reaches_the_goal():
    """The planner's plan for the default task's seat fold in half-radian steps, each fold
    replayed one lattice step at a time."""
    from foldenv.planning.plan_task import plan_task

    task = load_task(DEFAULT_TASK)
    task = replace(task, goal=task.scene.articulated.values({"seat_hinge": 1.0}),
                   budget=replace(task.budget, fold_step=0.5))
    result = plan_task(task, time_limit=60)
    assert result.solved, result.search.reason
    env = gym.make(ENV_ID, max_episode_steps=200)
    env.reset(seed=0, options={"task": task})
    actions = env.unwrapped.plan_actions(result.plan)
    folds = [s for s in result.plan if s.action.kind == "fold"]
    assert len(actions) > len(result.plan) or not folds  # a fold spans several one-step actions
    outcomes = []
    for a in actions:
        outcomes.append(env.step(a))
        assert outcomes[-1][4]["failure"] is None, (env.unwrapped.action_names[a], outcomes[-1][4]["failure"])
    assert outcomes[-1][2] and not any(o[2] for o in outcomes[:-1])
    assert env.unwrapped.state.object_q == pytest.approx(result.plan[-1].state_after.object_q, abs=1e-3)
    env.close()


def test_maskable_ppo_learns_a_few_steps(shared_cache):
    from sb3_contrib import MaskablePPO

    env = gym.make(ENV_ID, grasps=SMALL, cache=shared_cache, max_episode_steps=16, horizon=16)
    model = MaskablePPO("MlpPolicy", env, n_steps=32, batch_size=32, n_epochs=1,
                        policy_kwargs={"net_arch": [16]}, seed=0)
    before = {k: v.clone() for k, v in model.policy.state_dict().items()}
    model.learn(64)
    # Two rollouts of 32 steps were collected and learned from: episodes of at most 16 steps
    # ended (the time limit works), each paying -1 or -2 a step, and the weights moved.
    assert model.num_timesteps == 64
    episodes = list(model.ep_info_buffer)
    assert len(episodes) >= 3 and all(1 <= e["l"] <= 16 and -2 * e["l"] <= e["r"] <= 50 - e["l"] for e in episodes)
    assert any(not (before[k] == v).all() for k, v in model.policy.state_dict().items())
    env.close()


@pytest.mark.slow
def test_fuzz_random_actions_keep_the_model_invariants():
    env = gym.make(ENV_ID, grasps=SMALL, start_steps=1, goal_steps=1, max_episode_steps=40)
    u = env.unwrapped
    rng = np.random.default_rng(7)
    obs, _ = env.reset(seed=7)
    folds = 0
    for _ in range(2500):
        before = u.state
        a = masked_random(env, rng) if rng.random() < 0.5 else int(rng.integers(env.action_space.n))
        obs, reward, term, trunc, info = env.step(a)
        assert env.observation_space.contains(obs)
        after = u.state
        if info["failure"] is not None:
            assert after == before and reward == -2.0
        moved = [j for j, (x, y) in enumerate(zip(before.object_q, after.object_q)) if abs(x - y) > 1e-9]
        if moved:
            folds += 1
            assert info["transition"] == "fold" and len(moved) == 1
            assert after.stance == before.stance and u.graph.may_move(before.stance, moved[0])
            expected = u.graph.step_value(moved[0], before.object_q[moved[0]], 1 if u.action_names[a].endswith(
                "up one step") else -1)
            assert after.object_q[moved[0]] == pytest.approx(expected, abs=1e-9)
        if info["transition"] in ("grasp", "release"):
            assert len(before.stance.changed_arms(after.stance, u.robot.arm_names)) == 1
        if term or trunc:
            obs, _ = env.reset()
    assert folds > 0
    env.close()


# Task distribution and world reuse ---------------------------------------------------
def test_task_distribution_samples_on_the_lattice():
    dist = TaskDistribution(start_steps=2, goal_steps=1, base_jitter=(0.02, 0.02, 0.05),
                            chair_variants=[{"seat_depth": 0.38}, {}])
    base = dist.tasks[0]
    step = base.budget.fold_step
    draws = [dist.sample(np.random.default_rng(s)) for s in range(30)]
    again = [dist.sample(np.random.default_rng(s)) for s in range(30)]
    assert draws == again  # the same generator state, the same task
    scenes = {t.scene for t in draws}
    assert 1 < len(scenes) <= 2 * 27
    for t in draws:
        obj = t.scene.articulated
        assert np.all(np.array(t.start) >= obj.lower - 1e-9) and np.all(np.array(t.start) <= obj.upper + 1e-9)
        k = (np.array(t.start) - np.array(base.start)) / step
        assert np.allclose(k, np.round(k)) and np.all(np.abs(k) <= 2)
        assert not np.allclose(t.start, t.goal)
        r = t.scene.robot
        assert abs(r.x - base.scene.robot.x) <= 0.02 + 1e-9 and abs(r.yaw - base.scene.robot.yaw) <= 0.05 + 1e-9
    variant = next(t for t in draws if t.scene.object.dims.seat_depth == 0.38)
    assert variant.goal == variant.scene.articulated.named["folded"]  # "folded" follows the chair


def test_world_is_rebuilt_only_when_the_scene_changes(shared_cache):
    env = gym.make(ENV_ID, grasps=SMALL, cache=shared_cache, render_mode="rgb_array")
    u = env.unwrapped
    base = load_task(DEFAULT_TASK)
    env.reset(seed=0, options={"task": base})
    env.render()
    world = u._world
    env.reset(seed=0, options={"task": replace(base, start=(0.0, base.budget.fold_step))})
    env.render()
    assert u._world is world  # same scene, other start: reused
    moved = replace(base, scene=replace(base.scene, robot=replace(base.scene.robot, x=base.scene.robot.x - 0.02)))
    env.reset(seed=0, options={"task": moved})
    env.render()
    import pybullet as p

    assert u._world is not world and world.client is None and p.isConnected(u._world.client)
    env.reset(seed=0, options={"task": str(DEFAULT_TASK)})
    assert u.task.scene == base.scene
    env.close()
    assert u._world is None


# Transition cache --------------------------------------------------------------------
def _state(obj_q, robot=None, stance=Stance(right="seat_right_edge_12")):
    return WorldState(Configuration(stance, tuple(obj_q)), robot or tuple(0.1 * i for i in range(14)))


def test_transition_cache_file_survives_restarts_and_half_written_records(tmp_path):
    path = tmp_path / "t.jsonl"
    cache = TransitionCache(path)
    s0, s1 = _state((0.0, 0.0)), _state((0.0, 0.5))
    fold = Action("fold", joint="seat_hinge", target=0.5)
    k1 = TransitionCache.key("scene-a", s0, fold)
    k2 = TransitionCache.key("scene-a", s0, Action("release", "right"))
    k3 = TransitionCache.key("scene-b", s0, fold)
    cache.put(k1, CachedTransition("fold", s1))
    cache.put(k2, Failure("IK failed: right gripper, retreat", "ik"))
    cache.put(k3, Failure("other scene", "collision"))
    assert cache.put(k1, Failure("later", "ik")) == CachedTransition("fold", s1)  # first answer wins
    cache.close()

    again = TransitionCache(path)
    assert len(again) == 3 and again.skipped == 0
    got = again.get(k1)
    assert got.kind == "fold" and got.end == s1 and got.end.robot_q == s1.robot_q
    assert again.get(k2) == Failure("IK failed: right gripper, retreat", "ik")
    assert again.get(k3).reason == "other scene"
    assert again.get(TransitionCache.key("scene-c", s0, fold)) is None
    assert (again.hits, again.misses) == (3, 1)
    again.close()

    # A crash mid-write leaves half a record: it is skipped, and later records still load.
    data = path.read_bytes()
    path.write_bytes(data[: len(data) - 25])
    cut = TransitionCache(path)
    assert len(cut) == 2 and cut.skipped == 1 and cut.get(k3) is None
    k4 = TransitionCache.key("scene-a", s1, Action("release", "right"))
    cut.put(k4, CachedTransition("release", _state((0.0, 0.5), stance=Stance())))
    cut.close()
    # A flipped byte inside a record fails its checksum.
    lines = path.read_bytes().split(b"\n")
    lines[0] = lines[0].replace(b"fold", b"folD", 1)
    path.write_bytes(b"\n".join(lines))
    final = TransitionCache(path)
    assert final.get(k4).kind == "release" and final.get(k2) is not None and final.get(k1) is None
    assert final.skipped == 2


def test_cached_steps_never_touch_pybullet(tmp_path):
    path = tmp_path / "cache.jsonl"
    names = [GRASP_SEAT, GRASP_BACK, SEAT_UP, SEAT_UP, "right gripper: release",
             "left gripper: grasp back_right_tube_55"]
    first = gym.make(ENV_ID, grasps=SMALL, cache_file=str(path))
    first.reset(seed=0)
    ref = [first.step(index(first, n)) for n in names]
    first.close()

    env = gym.make(ENV_ID, grasps=SMALL, cache_file=str(path))
    env.reset(seed=0)
    for n, r in zip(names, ref):
        obs, reward, term, trunc, info = env.step(index(env, n))
        assert np.array_equal(obs, r[0]) and reward == r[1] and info["failure"] == r[4]["failure"]
        assert info["work"]["reachability_checks"] == 0 and info["work"]["world"] == {}
        assert info["work"]["cache_hits"] == (0 if r[4]["failure_kind"] == "illegal" else 1)
    assert env.unwrapped._world is None
    env.close()


def test_crafted_cache_lines_with_valid_checksums_are_checked_against_the_task(tmp_path):
    from foldenv.graph.transition_cache import _record, entry_problem

    env = gym.make(ENV_ID, grasps=SMALL, cache=False)
    env.reset(seed=0)
    u = env.unwrapped
    graph, start = u.graph, u.graph.start()
    identity = u._identity(u.task)
    grasp = Action("grasp", "right", "seat_right_edge_12")
    fold = Action("fold", joint="seat_hinge", target=0.5)
    held = WorldState(Configuration(Stance(right="seat_right_edge_12", left="backrest_top_right"), (0.0, 0.0)), start.robot_q)
    ok = CachedTransition("grasp", WorldState(Configuration(Stance(right="seat_right_edge_12"), (0.0, 0.0)),
                                              start.robot_q))
    assert entry_problem(graph, start, grasp, ok) is None
    bad = {
        "outside its limits": CachedTransition("grasp", replace(ok.end, config=Configuration(ok.end.stance, (9.0, -9.0)))),
        "leads to": CachedTransition("grasp", replace(ok.end, config=Configuration(Stance(right="rear_leg_diag_06"),
                                                                                   (0.0, 0.0)))),
        "arm limits": CachedTransition("grasp", replace(ok.end, robot_q=(9.0,) * 14)),
        "finite": CachedTransition("grasp", replace(ok.end, robot_q=(float("nan"),) * 14)),
    }
    for why, entry in bad.items():
        assert why in entry_problem(graph, start, grasp, entry)
    past = CachedTransition("fold", WorldState(Configuration(held.stance, (0.0, 0.9)), start.robot_q))
    assert "toward 0.5000 ends at 0.9000" in entry_problem(graph, held, fold, past)
    env.close()

    # A crafted line with a valid checksum puts the chair at (9, -9) after a grasp: dropped, checked afresh.
    path = tmp_path / "cache.jsonl"
    path.write_bytes(_record(TransitionCache.key(identity, start, grasp), bad["outside its limits"]))
    env = gym.make(ENV_ID, grasps=SMALL, cache_file=str(path))
    env.reset(seed=0)
    obs, reward, term, trunc, info = env.step(index(env, GRASP_SEAT))
    assert info["failure"] is None and env.unwrapped.state.object_q == (0.0, 0.0)
    assert info["work"]["reachability_checks"] == 1 and env.unwrapped.cache.rejected == 1
    env.close()


# foldenv play ------------------------------------------------------------------------
def _play_args(**kw) -> Namespace:
    args = dict(task=str(DEFAULT_TASK), seed=None, actions=None, record=None, cache=None, max_steps=60, legal=False)
    args.update(kw)
    return Namespace(**args)


def test_play_runs_a_scripted_sequence(capsys):
    from foldenv.cli.main import main

    env = FoldChairEnv()
    seq = ",".join(str(index(env, n)) for n in (SEAT_UP, GRASP_SEAT, GRASP_BACK, SEAT_UP))
    assert main(["play", "--actions", seq]) == 0
    out = capsys.readouterr().out
    assert "stance right:seat_right_edge_12 left:backrest_top_right" in out
    assert f"{SEAT_UP}: not done: not allowed" in out
    assert f"{GRASP_SEAT}: ok, grasp" in out and f"{SEAT_UP}: ok, fold" in out
    assert "stopped after 4 steps, goal not reached" in out


def test_play_reports_a_bad_action_number(capsys):
    from foldenv.cli.main import main

    assert main(["play", "--actions", "1,999"]) == 2
    err = capsys.readouterr().err
    assert "entry 2 (999) is not an action number: choose 0.." in err
    assert main(["play", "--actions", "1,x"]) == 2
    assert "('x') is not an action number" in capsys.readouterr().err


def test_play_interactive_asks_again_on_bad_input_and_quits_on_eof():
    from foldenv.cli.play import run

    env = FoldChairEnv()
    grasp = index(env, GRASP_SEAT)
    out = io.StringIO()
    assert run(_play_args(legal=True), stdin=io.StringIO(f"abc\n999\n\n{grasp}\n"), out=out) == 0
    text = out.getvalue()
    assert "'abc' is not a number" in text and "there is no action 999" in text
    assert f"[{grasp}] {GRASP_SEAT}: ok, grasp" in text
    assert text.rstrip().endswith("stopped after 1 steps, goal not reached (return -1.0)")
    assert f"  {grasp:3d}  {GRASP_SEAT}" in text  # listed by number
    out = io.StringIO()
    assert run(_play_args(), stdin=io.StringIO("q\n"), out=out) == 0
    assert "reachable actions:" in out.getvalue() and "stopped after 0 steps" in out.getvalue()


def test_play_records_a_gif(tmp_path):
    import imageio.v2 as imageio

    from foldenv.cli.play import run

    env = FoldChairEnv()
    gif = tmp_path / "play.gif"
    seq = ",".join(str(index(env, n)) for n in (GRASP_SEAT, GRASP_BACK))
    out = io.StringIO()
    assert run(_play_args(actions=seq, record=str(gif)), out=out) == 0
    assert gif.is_file() and len(imageio.mimread(gif)) == 3
    assert "wrote" in out.getvalue()


# foldenv/FoldCandidates-v0: the candidate set as the observation --------------------------
CANDIDATES_ID = "foldenv/FoldCandidates-v0"


def test_candidate_env_passes_the_checkers_on_two_families():
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check

    env = gym.make(CANDIDATES_ID, tasks=["chest_of_drawers", "drop_leaf_table"], max_episode_steps=6)
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check(env, warn=True)
    # SB3 flags a 2-D observation for its MLP policies; the candidate set is read by SetPolicy.
    assert [w for w in _checker_warnings(record) if "unconventional shape" not in w] == []
    assert gym.spec(CANDIDATES_ID).max_episode_steps == 40
    env.close()


def test_candidate_env_offers_the_searchs_candidates_and_steps_one_check_each():
    env = gym.make(CANDIDATES_ID, tasks="chest_of_drawers")
    obs, info = env.reset(seed=0)
    u = env.unwrapped
    graph, _ = u.context(u.task)
    n = len(list(graph.candidates(u.state)))
    mask = u.action_masks()
    assert info["candidates"] == n == mask.sum() and mask[:n].all()
    assert (obs[:n, 0] == 1).all() and (obs[n:] == 0).all()  # flagged rows, then zero padding
    # An empty slot leaves the state where it was, penalised, and costs no check.
    before = u.state
    obs2, r, term, trunc, info = env.step(n + 3)
    assert u.state == before and r == -2.0 and "empty" in info["failure"] and u.work == {}
    # Grasping the first pull with the right gripper: one check, then the drawer's fold is offered.
    obs3, r, term, trunc, info = env.step(0)
    assert info["failure"] is None and info["transition"] == "grasp" and u.work == {"reachability_checks": 1}
    assert any(a.kind == "fold" for a, _ in graph.candidates(u.state))
    with pytest.raises(ValueError, match="slot"):
        env.step(128)
    env.close()


def test_candidate_env_same_seed_same_rollout():
    def rollout(seed):
        env = gym.make(CANDIDATES_ID, tasks=["chest_of_drawers", "fold_chair"], max_episode_steps=5)
        obs, info = env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        out = [info["task"]]
        for _ in range(4):
            obs, r, term, trunc, info = env.step(int(rng.choice(np.flatnonzero(env.unwrapped.action_masks()))))
            out.append((r, info["stance"], info["object_q"], obs.tobytes()))
        env.close()
        return out

    assert rollout(3) == rollout(3)


def test_candidate_env_too_many_candidates_names_the_task():
    from foldenv.core.loader import ConfigError
    from foldenv.envs.fold_candidates import FoldCandidatesEnv

    env = FoldCandidatesEnv("fold_chair", max_candidates=8)  # the chair's start offers 32
    with pytest.raises(ConfigError, match="fold_chair.*32 candidate transitions.*max_candidates=8"):
        env.reset(seed=0)
    env.close()
