"""Timings of the continuous planner's parts on the default task.

Medians of: one IK solve, one free-arm OMPL plan (simplified), one
fold check (the seat 0.5 rad, both grippers holding), and reachable() calls per second over
a mix of queries (grasps, releases and folds; ok, IK failures, collisions, illegal); the mean
cost of one state check as the planner makes it (collision_us: sphere model, pybullet where it
is unsure) beside pybullet's alone (collision_exact_us).

Last line: one JSON object {ik_ms, collision_us, arm_plan_ms, fold_ms, reachable_per_s,
collision_exact_us, collision_sure}.
Run: python benchmarks/reachability.py [--profile]   (about 10 s)
"""

from __future__ import annotations

import argparse
import cProfile
import json
import pstats
import time
from dataclasses import replace

import numpy as np

from foldenv.core.stance import Configuration, Stance, WorldState
from foldenv.graph.reachability import Reachability, Transition
from foldenv.model.chair import SEAT_JOINT
from foldenv.model.robots import load_robot
from foldenv.model.task import load_task
from foldenv.sim.world import World
from planners.arm_motion import ArmMotionSettings
from planners.ik import solve_ik

ROBOT = load_robot()  # the default task's
ARMS = ROBOT.arm_names
HOME = {arm: ROBOT.arm(arm).home for arm in ARMS}
HOME_Q = ROBOT.home_q()
TARGETS = {"ik_ms": 2.0, "collision_us": 150.0, "arm_plan_ms": 100.0}


def median_ms(times) -> float:
    return float(np.median(times) * 1e3)


def bench_ik(r: Reachability, n: int = 150) -> tuple[float, float]:
    """Targets from FK of random joint values; seeded at HOME, as a grasp from the start is."""
    rng = np.random.default_rng(0)
    times, ok = [], 0
    for i in range(n):
        arm = ARMS[i % 2]
        k = r.arms[arm]
        T = k.fk(k.sample(rng))
        t = time.perf_counter()
        q = solve_ik(k, T, np.array(HOME[arm]), rng)
        times.append(time.perf_counter() - t)
        ok += q is not None
    return median_ms(times), ok / n


def bench_collision(w: World, r: Reachability, task, n: int = 4000) -> dict:
    """Random poses of one arm (about a third collide), checked as the planner checks them
    (`StateChecks.free`: the sphere model, pybullet where it is unsure) and by pybullet
    alone (set the arm, `World.collision`). Times in us: medians and means."""
    rng = np.random.default_rng(1)
    planner, exact = [], []
    ctx = {}
    for arm in ARMS:
        w.set_robot(HOME_Q)
        w.set_object(task.start)
        w.set_grasped({})
        ctx[arm] = r.checks.context(arm)
    before = r.work["collision_checks_fast"]
    for i in range(n):
        arm = ARMS[i % 2]
        q = r.arms[arm].sample(rng)
        t0 = time.perf_counter()
        r.checks.free(ctx[arm], arm, q)
        t1 = time.perf_counter()
        w.set_arm(arm, q)
        w.collision()
        t2 = time.perf_counter()
        planner.append(t1 - t0)
        exact.append(t2 - t1)
    w.set_robot(HOME_Q)
    us = 1e6
    return {"planner_median": float(np.median(planner) * us), "planner_mean": float(np.mean(planner) * us),
            "exact_median": float(np.median(exact) * us), "exact_mean": float(np.mean(exact) * us),
            "sure": (r.work["collision_checks_fast"] - before) / n}


def bench_arm_plans(w: World, r: Reachability, task, simplify: bool, seeds=range(1, 5)) -> list[float]:
    """HOME to the pre-grasp pose of each grasp reachable from the start, per arm, over seeds."""
    goals = []
    rng = np.random.default_rng(2)
    for g in sorted(r.grasps):
        for arm in ARMS:
            q = r.grasp_ik(arm, g, task.start, np.array(HOME[arm]), rng)
            if isinstance(q, np.ndarray):
                line = r.approach_line(arm, g, task.start, q, rng)  # pre-grasp pose first
                if line is not None:
                    goals.append((arm, line[0]))
    times = []
    for arm in ARMS:
        w.set_robot(HOME_Q)
        w.set_object(task.start)
        w.set_grasped({})

        own = Reachability(w, seed=0, settings=replace(r.settings, arm=ArmMotionSettings(simplify=simplify)))
        planner = own.arm_planner(arm, HOME_Q, task.start, {})  # the planner's own checks
        for a, goal in goals:
            if a != arm:
                continue
            w.set_robot(HOME_Q)
            for seed in seeds:
                t = time.perf_counter()
                path, why = planner.plan(np.array(HOME[arm]), goal, seed)
                times.append(time.perf_counter() - t)
    w.set_robot(HOME_Q)
    return times


def two_handed(r: Reachability, task) -> WorldState:
    """The first pair (left on the back frame, right on the seat) both arms reach from HOME
    and that folds the seat to 0.5 rad."""
    s0 = WorldState(Configuration(Stance(), task.start), HOME_Q)
    links = {g: p.link for g, p in r.grasps.items()}
    for back in (g for g in sorted(r.grasps) if links[g] == "back_frame"):
        t1 = r.reachable(s0, WorldState(Configuration(Stance(left=back), task.start)))
        if not isinstance(t1, Transition):
            continue
        for seat in (g for g in sorted(r.grasps) if links[g] == "seat"):
            t2 = r.reachable(t1.end, WorldState(Configuration(Stance(right=seat, left=back), task.start)))
            if isinstance(t2, Transition) and isinstance(r.reachable(t2.end, half_folded(r, t2.end)), Transition):
                return t2.end
    raise SystemExit("no two-handed stance on the back frame and seat folds the seat from HOME")


def half_folded(r: Reachability, s: WorldState) -> WorldState:
    return WorldState(Configuration(s.stance, r.obj.values({SEAT_JOINT: 0.5})))


def bench_fold(r: Reachability, task, n: int = 8) -> float:
    both = two_handed(r, task)
    half = half_folded(r, both)
    times = []
    for _ in range(n):
        t = time.perf_counter()
        out = r.reachable(both, half)
        times.append(time.perf_counter() - t)
        assert isinstance(out, Transition), out
    return median_ms(times)


def mix(r: Reachability, task) -> list[tuple[WorldState, WorldState]]:
    """Queries a stance search makes: grasps that work and fail, releases, folds of every outcome."""
    obj = r.obj
    s0 = WorldState(Configuration(Stance(), task.start), HOME_Q)
    both = two_handed(r, task)
    left = WorldState(Configuration(Stance(left="back_right_tube_55"), task.start), ROBOT.joined(both.robot_q, "right", HOME["right"]))
    seat = obj.joint_names.index(SEAT_JOINT)

    def at(stance, **joints):
        return WorldState(Configuration(stance, obj.values(joints) if joints else task.start))

    queries = [(s0, at(Stance().with_grasp(arm, g))) for g in sorted(r.grasps)[::3] for arm in ARMS]
    queries += [
        (left, at(Stance())),  # release
        (left, at(Stance(right="seat_right_edge_12", left="back_right_tube_55"))),  # second grasp
        (left, at(Stance(right="seat_front_right", left="back_right_tube_55"))),  # second grasp, IK fails
        (both, at(both.stance, seat_hinge=0.3)),  # folds
        (both, at(both.stance, seat_hinge=0.8)),
        (both, at(both.stance, seat_hinge=float(obj.upper[seat]))),  # stops: collision
        (both, at(both.stance, rear_leg_hinge=0.5)),  # illegal
        (s0, at(Stance(left="back_right_tube_55"), seat_hinge=0.5)),  # illegal
        (both, at(Stance(left="back_right_tube_55"))),  # release of the seat
    ]
    return queries


def bench_reachable(w: World, task, seeds=range(3)) -> tuple[float, dict]:
    """The mix (its states built with seed 0) answered by Reachability objects of several seeds."""
    queries = mix(Reachability(w, seed=0), task)
    n, total, kinds = 0, 0.0, {}
    for seed in seeds:
        r = Reachability(w, seed=seed)
        for a, b in queries:
            t = time.perf_counter()
            out = r.reachable(a, b)
            total += time.perf_counter() - t
            n += 1
            kinds[out.kind] = kinds.get(out.kind, 0) + 1
    return n / total, kinds


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--profile", action="store_true", help="print where the time goes")
    args = ap.parse_args()
    prof = cProfile.Profile() if args.profile else None
    if prof:
        prof.enable()
    task = load_task()
    w = World(task.scene)
    w.set_robot(HOME_Q)
    w.set_object(task.start)
    r = Reachability(w, seed=0)

    ik_ms, ik_ok = bench_ik(r)
    print(f"IK solve: median {ik_ms:.2f} ms ({ik_ok:.0%} of sampled targets solved)")
    col = bench_collision(w, r, task)
    col_us = col["planner_mean"]
    print(f"state check as the planner makes it: mean {col_us:.1f} us, median {col['planner_median']:.1f} us "
          f"({col['sure']:.0%} answered by the sphere model); pybullet alone (set the arm, check): "
          f"mean {col['exact_mean']:.1f} us, median {col['exact_median']:.1f} us")
    raw = bench_arm_plans(w, r, task, simplify=False)
    simp = bench_arm_plans(w, r, task, simplify=True)
    print(f"free-arm OMPL plan, HOME to {len(simp)} pre-grasps x seeds: median {median_ms(simp):.1f} ms simplified "
          f"(p90 {np.percentile(simp, 90) * 1e3:.0f} ms), {median_ms(raw):.1f} ms unsimplified")
    fold_ms = bench_fold(r, task)
    print(f"fold check, seat 0 -> 0.5 rad held on both links: median {fold_ms:.1f} ms")
    per_s, kinds = bench_reachable(w, task)
    print(f"reachable(): {per_s:.1f} calls/s over a mix of {sum(kinds.values())} queries {kinds}")
    w.close()
    if prof:
        prof.disable()
        pstats.Stats(prof).sort_stats("tottime").print_stats(15)
    out = {"ik_ms": round(ik_ms, 3), "collision_us": round(col_us, 1), "arm_plan_ms": round(median_ms(simp), 1),
           "fold_ms": round(fold_ms, 1), "reachable_per_s": round(per_s, 1),
           "collision_exact_us": round(col["exact_mean"], 1), "collision_sure": round(col["sure"], 3)}
    missed = [k for k, v in TARGETS.items() if out[k] > v]
    print("targets met" if not missed else f"targets missed: {missed} (targets {TARGETS})")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
