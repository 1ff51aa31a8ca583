"""`foldenv plan`: search a task's stance graph, validate the plan independently, write it (and a GIF)."""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from tqdm import tqdm

from foldenv.cli import flags
from foldenv.cli.common import EXIT_FAIL, clear_outputs, output_dir
from foldenv.core.loader import ConfigError
from foldenv.execution.perception import estimate_start
from foldenv.model.task import DEFAULT_TASK, load_task
from foldenv.planning.plan_io import plan_document, write_plan
from foldenv.planning.plan_task import PLANNERS, plan_task
from foldenv.sim.animation import plan_frames, write_gif
from foldenv.sim.world import World
from foldenv.validate.replay import validate_plan


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--task", default=str(DEFAULT_TASK), help="task file (default: %(default)s)")

    p.add_argument("--planner", default="bfs", choices=PLANNERS,
                   help="frontier order: breadth-first, the hand-written heuristic (A*) or the learned policy "
                        "(default: bfs)")
    p.add_argument("--model", default=None,
                   help="learned planner's model, a .safetensors model file (default: the shipped "
                        "models/candidate_policy.safetensors; an older index-based model such as "
                        "models/fold_chair_policy.safetensors still guides its own task); only with --planner "
                        "learned, an error with another planner")
    p.add_argument("--seed", type=flags.seed, default=None, help="seed (default: the task file's)")
    p.add_argument("--time-limit", type=flags.seconds, default=None,
                   help="search time budget in s (default: the task file's)")
    p.add_argument("--out", type=flags.output_dir, default="runs/plan", help="output folder (default: %(default)s)")
    p.add_argument("--no-render", action="store_true", help="skip plan.gif")
    p.add_argument("--observe", action="store_true",
                   help="estimate the start state from simulated noisy markers instead of the task file")


# What `plan` writes to --out; a run removes them first, so none is left from an older run.
PLAN_OUTPUTS = ("plan.json", "plan.invalid.json", "plan.gif")


def run(args) -> int:
    if args.model is not None and args.planner != "learned":
        raise ConfigError(f"--model {args.model}: only --planner learned reads a model, not --planner {args.planner}; "
                          "drop --model or add --planner learned")
    task = load_task(args.task)
    if args.seed is not None:
        task = task.with_seed(args.seed)
    out = output_dir(Path(args.out))
    clear_outputs(out, PLAN_OUTPUTS)
    if args.observe:

        start, report = estimate_start(task, seed=task.budget.seed)
        print("estimated start from simulated markers:")
        for j in report.joints:
            print(f"  {j.joint}: true {j.true:+.4f} rad, estimated {j.estimate:+.4f} rad")
        task = replace(task, start=start, start_observed=True)
    limit = args.time_limit if args.time_limit is not None else task.budget.time_limit
    bar = tqdm(total=None, desc=f"{args.planner} search", unit="check", dynamic_ncols=True)

    def progress(stats):
        bar.update(stats.reachability_checks - bar.n)
        bar.set_postfix(nodes=stats.nodes_reached, t=f"{stats.wall_s:.0f}/{limit:.0f}s", refresh=False)

    result = plan_task(task, args.planner, model=args.model, on_progress=progress, time_limit=limit)
    bar.close()
    task = result.task  # placed, if the planner chose where the robot stands
    if result.base is not None:
        print(result.base.line())
    stats = result.stats()
    summary = (f"{result.search.status}: {result.search.reason}\n"
               f"  steps {stats['steps']} | reachability checks {stats['reachability_checks']} "
               f"{stats['checks_by_outcome']} | IK solves {stats['ik_solves']} | collision checks "
               f"{stats['collision_checks']} | motion plans {stats['motion_plans']} | {stats['wall_s']:.1f} s")
    print(summary)
    if not result.solved:
        return EXIT_FAIL
    doc = plan_document(result)
    with World(task.scene) as world:
        # The planner's claim is checked by the independent replay before anything is reported:
        # a planner bug fails loudly here instead of in whoever runs the plan.
        violations = validate_plan(doc, world)
        if violations:
            write_plan(result, out / "plan.invalid.json")
            print(f"INVALID plan (a planner bug): {violations[0]}; kept as {out / 'plan.invalid.json'}")
            return EXIT_FAIL
        write_plan(result, out / "plan.json")
        for s in doc["steps"]:
            print(f"  {s['index']:2d}. {s['kind']:7s} {s['label']}")
        print(f"valid: replayed densely; wrote {out / 'plan.json'}")
        if not args.no_render:

            write_gif(plan_frames(world, doc), out / "plan.gif")
            print(f"wrote {out / 'plan.gif'}")
    return 0
