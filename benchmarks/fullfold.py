"""Which grasps can the robot hold as the chair's rear legs fold up to parallel with the back frame?

For a task (default: the default task), the seat folded and the rear legs at each angle from
`--from` to their folded value, counts per link the grasps that an arm holds from the task's
robot placement: IK, then the world's collision check (the planner's own `sample_state`). Whether the rear legs can fold to
parallel turns on the
back-frame grasps left at the last angles. Run: python benchmarks/fullfold.py [--task F].
Last line: one JSON object {angle: {link: [held, of]}}.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter

import numpy as np

from foldenv.core.stance import Configuration, Stance, WorldState
from foldenv.graph.reachability import Reachability
from foldenv.model.chair import REAR_LEG_JOINT
from foldenv.model.task import DEFAULT_TASK, load_task
from foldenv.sim.world import World


def held_by_an_arm(reach: Reachability, object_q, grasp: str, seed: int) -> bool:
    """Does some arm hold `grasp` (IK, then no collision) with the object at object_q?"""
    for k, arm in enumerate(reach.arms):
        rng = np.random.default_rng([seed, k])
        state = reach.sample_state(Configuration(Stance().with_grasp(arm, grasp), tuple(object_q)), None, rng)
        if isinstance(state, WorldState):
            return True
    return False


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--task", default=str(DEFAULT_TASK))
    ap.add_argument("--from", dest="start", type=float, default=2.0, help="first rear-leg angle, rad")
    ap.add_argument("--steps", type=int, default=5, help="angles from --from to folded")
    args = ap.parse_args()
    task = load_task(args.task)
    with World(task.scene) as world:
        reach = Reachability(world, seed=task.budget.seed)
        obj = world.obj
        rear = obj.joint_names.index(REAR_LEG_JOINT)
        grasps = world.scene.grasps
        of = Counter(g.link for g in grasps.values())
        table = {}
        for angle in np.linspace(args.start, obj.upper[rear], args.steps):
            q = list(obj.values("folded"))
            q[rear] = float(angle)
            ok = [g for g in grasps if held_by_an_arm(reach, q, g, task.budget.seed)]
            held = Counter(grasps[g].link for g in ok)
            table[f"{angle:.3f}"] = {link: [held[link], n] for link, n in sorted(of.items())}
            names = [g for g in ok if grasps[g].link == "back_frame"]
            print(f"rear legs at {angle:.3f} rad: " + ", ".join(f"{link} {h}/{n}" for link, (h, n) in
                                                                table[f'{angle:.3f}'].items())
                  + f"; back-frame grasps held: {names or 'none'}")
    print(json.dumps(table))


if __name__ == "__main__":
    main()
