"""The `foldenv` console script: plan, validate, execute, observe, play, grasps, view, train, eval, suite, convert-model."""

# Each subcommand is a module of foldenv.cli with `add_arguments(parser)` and `run(args)`.
from __future__ import annotations

import argparse
import sys

from foldenv.cli import convert_model, evaluate, plan, play, suite, train, validate, view
from foldenv.cli import execute as execute_cli
from foldenv.cli import grasps as grasps_cli
from foldenv.cli import observe as observe_cli
from foldenv.cli.common import EXIT_FAIL
from foldenv.core.loader import ConfigError


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="foldenv", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("plan", help="plan a task (default: fold the default chair)")
    plan.add_arguments(p)
    p.set_defaults(func=plan.run)
    p = sub.add_parser("validate", help="replay a plan and check it independently of the planner")
    validate.add_arguments(p)
    p.set_defaults(func=validate.run)

    p = sub.add_parser("observe", help="estimate the chair's joint angles from simulated noisy markers")
    observe_cli.add_arguments(p)
    p.set_defaults(func=observe_cli.run)

    p = sub.add_parser("play", help="step the stance-graph environment by hand")
    play.add_arguments(p)
    p.set_defaults(func=play.run)

    p = sub.add_parser("execute", help="run a plan in pybullet dynamics under perturbations, replanning from markers")
    execute_cli.add_arguments(p)
    p.set_defaults(func=execute_cli.run)

    p = sub.add_parser("grasps", help="generate the task object's grasps from its geometry; draw which the robot reaches")
    grasps_cli.add_arguments(p)
    p.set_defaults(func=grasps_cli.run)
    p = sub.add_parser("view", help="look at a plan, an execution or a task's grasps in 3-D in the browser (viser)")
    view.add_arguments(p)
    p.set_defaults(func=view.run)
    p = sub.add_parser("train", help="train the learned frontier heuristic (Stable-Baselines3) from a config")
    train.add_arguments(p)
    p.set_defaults(func=train.run)
    p = sub.add_parser("eval", help="compare BFS, the hand-written heuristic and the learned planner on a task suite")
    evaluate.add_arguments(p)
    p.set_defaults(func=evaluate.run)
    p = sub.add_parser("suite", help="draw a task suite over objects, placements and start/goal pairs")
    suite.add_arguments(p)
    p.set_defaults(func=suite.run)
    p = sub.add_parser("convert-model", help="convert a trusted Stable-Baselines3 zip to the data-only model "
                                             "format (the one command that unpickles)")
    convert_model.add_arguments(p)
    p.set_defaults(func=convert_model.run)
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
