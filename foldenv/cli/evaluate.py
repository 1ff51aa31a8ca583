"""`foldenv eval`: compare the planners on a task suite by work done and time."""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from foldenv.cli import flags
from foldenv.cli.common import EXIT_FAIL, clear_outputs, sweep_args
from foldenv.core.assets import CONFIG_DIR
from foldenv.core.loader import ConfigError
from training.evaluate import check_planners, evaluate, load_eval_config


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", default=str(CONFIG_DIR / "eval" / "default.yaml"),
                   help="evaluation config (default: the package's %(default)s)")
    p.add_argument("--tasks", default=None, help="task suite file (default: the config's)")
    p.add_argument("--planners", default=None,
                   help="comma-separated planners of bfs, hand, learned, e.g. bfs,hand (default: the config's)")
    p.add_argument("--model", default=None,
                   help="learned planner's model (default: the config's); only with the learned planner")
    p.add_argument("--out", type=flags.output_dir, default=None, help="output folder (default: the config's)")
    p.add_argument("--max-checks", type=flags.positive_int, default=None,
                   help="reachability checks per plan, a work budget (default: the config's)")
    p.add_argument("--resume", default=None, metavar="DIR",
                   help="continue the evaluation in DIR, a folder an eval run wrote: its eval.yaml is the config, "
                        "recorded plans are skipped (a folder without eval.yaml is refused)")
    sweep_args(p, "plans", "the config's workers, 1")


def run(args) -> int:
    config = args.config
    if args.resume:
        if args.out and Path(args.out) != Path(args.resume):
            raise ConfigError("--resume DIR writes to DIR: drop --out or give the same folder")
        if not Path(args.resume).is_dir():
            raise ConfigError(f"--resume: no such folder: {args.resume}")
        if not (Path(args.resume) / "eval.yaml").is_file():  # eval writes it before any plan
            raise ConfigError(f"--resume {args.resume}: not an eval run folder (no eval.yaml); give the --out of "
                              "an earlier `foldenv eval`")
        config = Path(args.resume) / "eval.yaml"
    cfg = load_eval_config(config)
    if args.planners is not None:
        cfg = replace(cfg, planners=check_planners([p.strip() for p in args.planners.split(",")], "--planners"))
    if args.model is not None and "learned" not in cfg.planners:
        raise ConfigError(f"--model {args.model}: only the learned planner reads a model, and the planners are "
                          f"{','.join(cfg.planners)}; drop --model or add learned to --planners")
    if not args.resume:  # a new run clears its outputs: only in a run folder
        clear_outputs(Path(args.out or cfg.out), ("results.csv", "summary.md", "checks.png"))
    if args.workers is not None:
        cfg = replace(cfg, workers=args.workers)
    if args.max_checks is not None:
        cfg = replace(cfg, max_checks=args.max_checks)
    summary = evaluate(cfg, args.tasks, args.model, args.resume or args.out, address=args.address,
                       resume=bool(args.resume))
    return 0 if not summary.get("missed") else EXIT_FAIL
