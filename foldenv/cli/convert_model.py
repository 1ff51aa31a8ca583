"""foldenv convert-model: a trusted Stable-Baselines3 zip into the data-only model format."""

from __future__ import annotations

from pathlib import Path

from foldenv.core.loader import ConfigError, read_yaml
from foldenv.learning.model_file import SUFFIX
from foldenv.learning.model_save import convert


def add_arguments(p) -> None:
    p.add_argument("old", help="a Stable-Baselines3 MaskablePPO zip you trust (it is unpickled: it can run code)")
    p.add_argument("new", help=f"the model to write, *{SUFFIX} (weights and JSON settings, nothing executable)")
    p.add_argument("--train-config", default=None, metavar="YAML",
                   help="the training config to record in the model (default: OLD's stem .yaml or config.yaml "
                        "beside it, if there is one)")


def run(args) -> int:

    old = Path(args.old)
    cfg_path = Path(args.train_config) if args.train_config else next(
        (p for p in (old.with_suffix(".yaml"), old.parent / "config.yaml") if p.is_file()), None)
    training = None
    if cfg_path is not None:
        try:
            training = read_yaml(cfg_path)
        except ConfigError as exc:
            raise ConfigError(f"--train-config: {exc}") from None
        if not isinstance(training, dict):
            raise ConfigError(f"--train-config {cfg_path}: not a mapping")
    path = convert(old, args.new, training)
    print(f"wrote {path}: same logits and values as {old} on random inputs"
          + (f"; training config from {cfg_path}" if cfg_path else "; no training config recorded"))
    return 0
