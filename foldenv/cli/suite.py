"""`foldenv suite`: draw a task suite over objects, robot placements and start/goal pairs."""

from __future__ import annotations

import argparse

from foldenv.cli import flags
from foldenv.core.assets import CONFIG_DIR
from foldenv.core.loader import ConfigError
from foldenv.model.task import DEFAULT_TASK
from training.suite import MAX_SUITE_TASKS, write_drawn_suite, write_spec_suites


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--n", type=flags.positive_int_at_most(MAX_SUITE_TASKS), default=100,
                   help=f"number of tasks, at most {MAX_SUITE_TASKS} (default: %(default)s)")
    p.add_argument("--seed", type=flags.seed, default=0, help="seed of the draw (default: %(default)s)")
    p.add_argument("--objects", default=str(DEFAULT_TASK),
                   help="comma-separated task files, each giving an object and a robot placement to vary "
                        "(default: %(default)s)")
    p.add_argument("--out", type=flags.output_file, default="runs/suite.yaml",
                   help="suite file to write (YAML; default: %(default)s)")
    p.add_argument("--spec", default=None, metavar="FILE",
                   help="instead: write the evaluation suites this spec file describes (the package's "
                        f"{CONFIG_DIR / 'eval' / 'suites.yaml'}); "
                        "--n, --seed, --objects and --out are then the spec's")
    p.add_argument("--only", default=None, help="with --spec: comma-separated suite names to write (default: all)")


def run(args) -> int:
    if args.spec:
        write_spec_suites(args.spec, [n.strip() for n in args.only.split(",")] if args.only else None)
        return 0
    if args.only:
        raise ConfigError("--only picks suites of a --spec file: give --spec")
    path = write_drawn_suite(args.n, args.seed, [f.strip() for f in args.objects.split(",")], args.out)
    print(f"wrote {path}: {args.n} tasks")
    return 0
