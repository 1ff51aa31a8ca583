"""The `foldenv` console script: plan, validate, execute, observe, play, grasps, train, eval, suite, convert-model."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from foldenv import flags
from foldenv.loader import ConfigError

EXIT_FAIL = 2


def _plan_args(p: argparse.ArgumentParser) -> None:
    from foldenv.config import DEFAULT_TASK

    p.add_argument("--task", default=str(DEFAULT_TASK), help="task file (default: %(default)s)")
    from foldenv.planning import PLANNERS

    p.add_argument("--planner", default="bfs", choices=PLANNERS,
                   help="frontier order: breadth-first, the hand-written heuristic (A*) or the learned policy "
                        "(default: bfs)")
    p.add_argument("--model", default=None,
                   help="learned planner's model, a .safetensors model file (default: the shipped "
                        "models/candidate_policy.safetensors; an older index-based model such as "
                        "models/fold_chair_policy.safetensors still guides its own task)")
    p.add_argument("--seed", type=flags.seed, default=None, help="seed (default: the task file's)")
    p.add_argument("--time-limit", type=flags.seconds, default=None,
                   help="search time budget in s (default: the task file's)")
    p.add_argument("--out", type=flags.output_dir, default="runs/plan", help="output folder (default: %(default)s)")
    p.add_argument("--no-render", action="store_true", help="skip plan.gif")
    p.add_argument("--observe", action="store_true",
                   help="estimate the start state from simulated noisy markers instead of the task file")


def _output_dir(out: Path) -> Path:
    """--out made and proven writable before the search, so no result is lost at the end."""
    import tempfile

    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as exc:
        raise ConfigError(f"--out {out}: not a writable folder ({exc.strerror or exc})") from None
    return out


# What `plan` writes to --out; a run removes them first, so none is left from an older run.
PLAN_OUTPUTS = ("plan.json", "plan.invalid.json", "plan.gif")


def cmd_plan(args) -> int:
    from tqdm import tqdm

    from foldenv.config import load_task
    from foldenv.plan_io import plan_document, write_plan
    from foldenv.planning import plan_task
    from foldenv.validate import validate_plan
    from foldenv.world import World

    task = load_task(args.task)
    if args.seed is not None:
        task = task.with_seed(args.seed)
    out = _output_dir(Path(args.out))
    for name in PLAN_OUTPUTS:
        (out / name).unlink(missing_ok=True)
    if args.observe:
        from foldenv.perception import estimate_start

        start, report = estimate_start(task, seed=task.budget.seed)
        print("estimated start from simulated markers:")
        for j in report.joints:
            print(f"  {j.joint}: true {j.true:+.4f} rad, estimated {j.estimate:+.4f} rad")
        task = replace(task, start=start)
    limit = args.time_limit if args.time_limit is not None else task.budget.time_limit
    bar = tqdm(total=None, desc=f"{args.planner} search", unit="check", dynamic_ncols=True)

    def progress(stats):
        bar.update(stats.reachability_checks - bar.n)
        bar.set_postfix(nodes=stats.nodes_reached, t=f"{stats.wall_s:.0f}/{limit:.0f}s", refresh=False)

    result = plan_task(task, args.planner, model=args.model, on_progress=progress, time_limit=limit)
    bar.close()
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
            from foldenv.animation import plan_frames, write_gif

            write_gif(plan_frames(world, doc), out / "plan.gif")
            print(f"wrote {out / 'plan.gif'}")
    return 0


def _validate_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("plan", nargs="?", default="runs/plan/plan.json", help="plan file (default: %(default)s)")
    p.add_argument("--task", default=None,
                   help="validate against this task file (default: the task embedded in the plan)")


def cmd_validate(args) -> int:
    from foldenv.config import load_task
    from foldenv.plan_io import read_plan
    from foldenv.validate import validate_plan

    task = load_task(args.task) if args.task else None
    doc = read_plan(args.plan)
    violations = validate_plan(doc, task=task, source=args.plan)
    if violations:
        print(f"INVALID: {args.plan}: {violations[0]}")
        return EXIT_FAIL
    against = f"task {args.task}" if args.task else "its embedded task"
    print(f"valid: {len(doc['steps'])} steps replayed densely against {against}; start, stances, "
          "collisions, grasps, joint limits, object motion and goal all pass")
    return 0


def _train_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", default="configs/train/default.yaml", help="training config (default: %(default)s)")
    p.add_argument("--resume", default=None, help="a checkpoint (.safetensors model file) to continue PPO from")
    p.add_argument("--out", type=flags.output_dir, default=None, help="output folder (default: the config's)")
    _sweep_args(p, "expert solutions", "the config's expert.workers")


def cmd_train(args) -> int:
    from training.config import load_train_config
    from training.train import train

    cfg = load_train_config(args.config)
    if args.out:
        cfg = replace(cfg, out=args.out)
    train(cfg, resume=args.resume, workers=args.workers or cfg.expert.workers, address=args.address)
    return 0


def _sweep_args(p: argparse.ArgumentParser, what: str, default: str) -> None:
    p.add_argument("--workers", type=flags.positive_int, default=None,
                   help=f"{what} at once (1: in-process, no Ray; more: Ray tasks; default: {default})")
    p.add_argument("--address", default=None,
                   help="a Ray cluster to run on: auto (the one `ray start` made here) or HOST:PORT")


def _eval_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", default="configs/eval/default.yaml", help="evaluation config (default: %(default)s)")
    p.add_argument("--tasks", default=None, help="task suite file (default: the config's)")
    p.add_argument("--planners", default=None,
                   help="comma-separated planners of bfs, hand, learned, e.g. bfs,hand (default: the config's)")
    p.add_argument("--model", default=None, help="learned planner's model (default: the config's)")
    p.add_argument("--out", type=flags.output_dir, default=None, help="output folder (default: the config's)")
    p.add_argument("--max-checks", type=flags.positive_int, default=None,
                   help="reachability checks per plan, a work budget (default: the config's)")
    p.add_argument("--resume", default=None, metavar="DIR",
                   help="continue the evaluation in DIR: its eval.yaml is the config, recorded plans are skipped")
    _sweep_args(p, "plans", "the config's workers, 1")


def cmd_eval(args) -> int:
    from training.evaluate import check_planners, evaluate, load_eval_config

    config = args.config
    if args.resume:
        if args.out and Path(args.out) != Path(args.resume):
            raise ConfigError("--resume DIR writes to DIR: drop --out or give the same folder")
        if not Path(args.resume).is_dir():
            raise ConfigError(f"--resume: no such folder: {args.resume}")
        if (Path(args.resume) / "eval.yaml").is_file():
            config = Path(args.resume) / "eval.yaml"
    cfg = load_eval_config(config)
    if args.planners is not None:
        cfg = replace(cfg, planners=check_planners([p.strip() for p in args.planners.split(",")], "--planners"))
    if args.workers is not None:
        cfg = replace(cfg, workers=args.workers)
    if args.max_checks is not None:
        cfg = replace(cfg, max_checks=args.max_checks)
    summary = evaluate(cfg, args.tasks, args.model, args.resume or args.out, address=args.address,
                       resume=bool(args.resume))
    return 0 if not summary.get("missed") else EXIT_FAIL


def _suite_args(p: argparse.ArgumentParser) -> None:
    from foldenv.config import DEFAULT_TASK

    p.add_argument("--n", type=flags.positive_int, default=100, help="number of tasks (default: %(default)s)")
    p.add_argument("--seed", type=flags.seed, default=0, help="seed of the draw (default: %(default)s)")
    p.add_argument("--objects", default=str(DEFAULT_TASK),
                   help="comma-separated task files, each giving an object and a robot placement to vary "
                        "(default: %(default)s)")
    p.add_argument("--out", type=flags.output_file, default="runs/suite.yaml",
                   help="suite file to write (YAML; default: %(default)s)")
    p.add_argument("--spec", default=None, metavar="FILE",
                   help="instead: write the evaluation suites this spec file describes (configs/eval/suites.yaml); "
                        "--n, --seed, --objects and --out are then the spec's")
    p.add_argument("--only", default=None, help="with --spec: comma-separated suite names to write (default: all)")


def cmd_suite(args) -> int:
    from training.suite import write_drawn_suite, write_spec_suites

    if args.spec:
        write_spec_suites(args.spec, [n.strip() for n in args.only.split(",")] if args.only else None)
        return 0
    if args.only:
        raise ConfigError("--only picks suites of a --spec file: give --spec")
    path = write_drawn_suite(args.n, args.seed, [f.strip() for f in args.objects.split(",")], args.out)
    print(f"wrote {path}: {args.n} tasks")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="foldenv", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("plan", help="plan a task (default: fold the default chair)")
    _plan_args(p)
    p.set_defaults(func=cmd_plan)
    p = sub.add_parser("validate", help="replay a plan and check it independently of the planner")
    _validate_args(p)
    p.set_defaults(func=cmd_validate)
    from foldenv import observe_cli

    p = sub.add_parser("observe", help="estimate the chair's joint angles from simulated noisy markers")
    observe_cli.add_arguments(p)
    p.set_defaults(func=observe_cli.run)
    from foldenv import play

    p = sub.add_parser("play", help="step the stance-graph environment by hand")
    play.add_arguments(p)
    p.set_defaults(func=play.run)
    from foldenv import execute_cli

    p = sub.add_parser("execute", help="run a plan in pybullet dynamics under perturbations, replanning from markers")
    execute_cli.add_arguments(p)
    p.set_defaults(func=execute_cli.run)
    from foldenv import grasps_cli

    p = sub.add_parser("grasps", help="generate the task object's grasps from its geometry; draw which the robot reaches")
    grasps_cli.add_arguments(p)
    p.set_defaults(func=grasps_cli.run)
    p = sub.add_parser("train", help="train the learned frontier heuristic (Stable-Baselines3) from a config")
    _train_args(p)
    p.set_defaults(func=cmd_train)
    p = sub.add_parser("eval", help="compare BFS, the hand-written heuristic and the learned planner on a task suite")
    _eval_args(p)
    p.set_defaults(func=cmd_eval)
    p = sub.add_parser("suite", help="draw a task suite over objects, placements and start/goal pairs")
    _suite_args(p)
    p.set_defaults(func=cmd_suite)
    from foldenv import model_file

    p = sub.add_parser("convert-model", help="convert a trusted Stable-Baselines3 zip to the data-only model "
                                             "format (the one command that unpickles)")
    model_file.add_arguments(p)
    p.set_defaults(func=model_file.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ConfigError, ValueError, OSError) as exc:  # bad input, or a file that cannot be written
        print(f"foldenv {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_FAIL
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
