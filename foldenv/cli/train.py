"""`foldenv train`: train the learned frontier heuristic from a training config."""

from __future__ import annotations

import argparse
from dataclasses import replace

from foldenv.cli import flags
from foldenv.cli.common import sweep_args
from foldenv.core.assets import CONFIG_DIR
from training.config import load_train_config
from training.train import train


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", default=str(CONFIG_DIR / "train" / "default.yaml"),
                   help="training config (default: the package's %(default)s)")
    p.add_argument("--resume", default=None, help="a checkpoint (.safetensors model file) to continue PPO from")
    p.add_argument("--out", type=flags.output_dir, default=None, help="output folder (default: the config's)")
    sweep_args(p, "expert solutions", "the config's expert.workers")


def run(args) -> int:
    cfg = load_train_config(args.config)
    if args.out:
        cfg = replace(cfg, out=args.out)
    train(cfg, resume=args.resume, workers=args.workers or cfg.expert.workers, address=args.address)
    return 0
