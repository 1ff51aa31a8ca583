"""OMPL free-arm paths on a pure-numpy 2-D world: shortcuts are checked, queries are bounded by work."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from planners.arm_motion import ArmMotionPlanner, ArmMotionSettings, densify

# The raw path goes up, over a wall at x = 0.5 (up to y = 0.8), and down again.
OVER_THE_WALL = [np.array(q) for q in ([0.1, 0.1], [0.3, 0.9], [0.7, 0.9], [0.9, 0.1])]


def wall(thickness: float):
    return lambda q: not (abs(q[0] - 0.5) <= thickness / 2 and q[1] < 0.8)


def test_shortcut_does_not_cross_a_wall():
    valid = wall(0.1)
    planner = ArmMotionPlanner(np.zeros(2), np.ones(2), valid, ArmMotionSettings(check_step=0.01))
    short = planner.shorten(OVER_THE_WALL, seed=1)
    length = lambda path: sum(np.linalg.norm(b - a) for a, b in zip(path, path[1:]))  # noqa: E731
    assert np.array_equal(short[0], OVER_THE_WALL[0]) and np.array_equal(short[-1], OVER_THE_WALL[-1])
    assert length(short) < length(OVER_THE_WALL)  # it did shorten ...
    assert all(valid(q) for q in densify(short, 1e-3))  # ... and still goes over the wall


def test_shortcut_that_fails_the_dense_recheck_keeps_the_raw_path():
    """A wall thinner than OMPL's check step: the dense recheck catches the line through it."""
    valid = wall(0.004)
    coarse = ArmMotionSettings(check_step=0.05, recheck_step=1e-3)
    planner = ArmMotionPlanner(np.zeros(2), np.ones(2), valid, coarse)
    short = planner.shorten(OVER_THE_WALL, seed=1)
    assert all(np.array_equal(a, b) for a, b in zip(short, OVER_THE_WALL)) and len(short) == len(OVER_THE_WALL)
    assert planner.work["shortcuts_rejected"] == 1


def test_unsolvable_query_stops_after_its_checks_whatever_the_speed():
    """Blocked everywhere but at the ends: the query ends by work, the same on a slow checker
    (a loaded machine) as on a fast one, long before its time guard."""
    settings = ArmMotionSettings(max_checks=300, time_limit=60)
    start, goal = np.array([0.1, 0.1]), np.array([0.9, 0.9])
    runs = []
    for delay in (0.0, 2e-4):
        calls = []

        def ends_only(q, delay=delay, calls=calls):
            calls.append(1)
            if delay:
                time.sleep(delay)
            return bool(np.allclose(q, start) or np.allclose(q, goal))

        path, why = ArmMotionPlanner(np.zeros(2), np.ones(2), ends_only, settings).plan(start, goal, seed=3)
        runs.append((path, why, len(calls)))
    assert runs[0] == runs[1]
    assert runs[0][0] is None and runs[0][1] == "no path in 300 validity checks"
    assert 300 <= runs[0][2] < 400


def test_same_query_same_path_and_checks_under_cpu_load():
    """A wall with a gap: the path and the number of checks do not depend on the machine's load."""
    def run():
        calls = []

        def valid(q):
            calls.append(1)
            return not (abs(q[0] - 0.5) < 0.05 and abs(q[1] - 0.5) > 0.02)

        planner = ArmMotionPlanner(np.zeros(2), np.ones(2), valid, ArmMotionSettings(check_step=0.01))
        path, why = planner.plan(np.array([0.1, 0.9]), np.array([0.9, 0.1]), seed=7)
        assert path is not None, why
        return [q.tolist() for q in path], len(calls)

    quiet = run()
    stop = threading.Event()

    def burn():
        while not stop.is_set():
            sum(i * i for i in range(10_000))

    hog = threading.Thread(target=burn)
    hog.start()
    try:
        loaded = run()
    finally:
        stop.set()
        hog.join()
    assert loaded == quiet


def test_query_stops_at_the_callers_deadline():
    """A query never runs past the search's deadline, whatever its own time guard."""
    start, goal = np.array([0.1, 0.1]), np.array([0.9, 0.9])
    ends_only = lambda q: bool(np.allclose(q, start) or np.allclose(q, goal))  # noqa: E731
    settings = ArmMotionSettings(max_checks=10**9, time_limit=60, deadline=time.monotonic() + 0.2)
    planner = ArmMotionPlanner(np.zeros(2), np.ones(2), ends_only, settings)
    t0 = time.monotonic()
    path, why = planner.plan(start, goal, seed=3)
    assert path is None and "time budget ran out" in why
    assert time.monotonic() - t0 < 1.0
    assert planner.work["motion_plan_time_stops"] == 1
    path, why = planner.plan(start, goal, seed=3)  # past the deadline: no query at all
    assert path is None and "before this query" in why


@pytest.mark.parametrize("field", ["max_checks", "recheck_step", "time_limit"])
def test_settings_must_be_positive(field):
    with pytest.raises(ValueError, match=field):
        ArmMotionPlanner(np.zeros(2), np.ones(2), lambda q: True, ArmMotionSettings(**{field: 0}))
