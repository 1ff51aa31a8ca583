"""Shared fixtures: the default task, one World of it per session, its Reachability.

Building a World costs ~0.1 s (URDF loads), so tests share one and the `world` fixture puts
it back in the default start state (arms at HOME, chair unfolded, nothing held) before and
after each test. Tests that add bodies or change collision filters use `fresh_world`.
"""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from foldenv.core.loader import ConfigError
from foldenv.graph.reachability import Reachability
from foldenv.model.robots import load_robot
from foldenv.model.task import load_task

PR2 = load_robot()
HOME = {arm: PR2.arm(arm).home for arm in PR2.arm_names}
from foldenv.sim.world import World

HOME_Q = PR2.home_q()


def reset(world: World, task) -> None:
    world.set_grasped({})
    world.set_robot(HOME_Q)
    world.set_object(task.start)


@pytest.fixture(scope="session")
def task():
    return load_task()


@pytest.fixture(scope="session")
def default_plan(task):
    """BFS's plan of the default task, planned once for the session (the full fold takes ~35 s)."""
    from foldenv.planning.plan_task import plan_task

    result = plan_task(task, time_limit=240)
    assert result.solved, result.search.reason
    return result


@pytest.fixture(scope="session")
def shared_world(task):
    w = World(task.scene)
    yield w
    w.close()


@pytest.fixture
def world(shared_world, task):
    """The session's World in the start state; put back afterwards."""
    reset(shared_world, task)
    yield shared_world
    reset(shared_world, task)


@pytest.fixture
def fresh_world(task):
    """A World of its own, for tests that change it beyond joint values."""
    w = World(task.scene)
    reset(w, task)
    yield w
    w.close()


@pytest.fixture(scope="session")
def shared_reach(shared_world):
    return Reachability(shared_world, seed=0)


@pytest.fixture
def reach(world, shared_reach):
    """Reachability(seed=0) on the session's World, in the start state."""
    return shared_reach


@pytest.fixture(scope="session")
def arms(shared_reach):
    """ArmKinematics of each arm, in the default scene (base pose and torso)."""
    return shared_reach.arms


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def write(tmp_path, text: str, name: str = "config.yaml"):
    """A file of the dedented text in tmp_path (the bad-input tests' configs)."""
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def one_line_error(loader, path) -> str:
    """The ConfigError `loader(path)` raises, asserted to be one line (and not a file's worth)."""
    with pytest.raises(ConfigError) as info:
        loader(path)
    msg = str(info.value)
    assert "\n" not in msg and len(msg) < 400, msg
    return msg
