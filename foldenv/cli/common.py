"""What every subcommand shares: the failure exit code, the output folder check, sweep flags."""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from foldenv.cli import flags
from foldenv.core.loader import ConfigError

EXIT_FAIL = 2


def output_dir(out: Path) -> Path:
    """--out made and proven writable before the search, so no result is lost at the end."""

    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as exc:
        raise ConfigError(f"--out {out}: not a writable folder ({exc.strerror or exc})") from None
    return out


def sweep_args(p: argparse.ArgumentParser, what: str, default: str) -> None:
    p.add_argument("--workers", type=flags.positive_int, default=None,
                   help=f"{what} at once (1: in-process, no Ray; more: Ray tasks; default: {default})")
    p.add_argument("--address", default=None,
                   help="a Ray cluster to run on: auto (the one `ray start` made here) or HOST:PORT")
