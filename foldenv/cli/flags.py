"""argparse types for the command line: a bad flag is a one-line usage error (exit 2).

argparse turns the ArgumentTypeError raised here into `foldenv plan: error: argument
--seed: must be an integer >= 0, got '-1'`.
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

from foldenv.core.loader import SEED_MAX


def _parse(text: str, cast, ok, unparsable: str, out_of_range: str):
    """`cast(text)` when `ok` of it holds; otherwise an ArgumentTypeError saying what was expected."""
    try:
        value = cast(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{unparsable}, got {text!r}") from None
    if not ok(value):
        raise argparse.ArgumentTypeError(f"{out_of_range}, got {text!r}")
    return value


def seed(text: str) -> int:
    """A seed: an integer in [0, SEED_MAX], as in a task file's planner.seed."""
    return _parse(text, int, lambda v: 0 <= v <= SEED_MAX, "must be an integer >= 0",
                  f"must be an integer in [0, {SEED_MAX}]")


def seconds(text: str) -> float:
    """A time budget: a finite number of seconds > 0."""
    return _parse(text, float, lambda v: math.isfinite(v) and v > 0, "must be a number of seconds",
                  "must be a finite number of seconds > 0")


def positive_int(text: str) -> int:
    return _parse(text, int, lambda v: v > 0, "must be an integer > 0", "must be an integer > 0")


def positive_int_at_most(limit: int):
    """A count bounded above (a size an input sets): an argparse type."""
    def parse(text: str) -> int:
        if positive_int(text) > limit:
            raise argparse.ArgumentTypeError(f"must be an integer in [1, {limit}], got {text!r}")
        return int(text)
    return parse


def nonnegative(text: str) -> float:
    """A perturbation magnitude: a finite number >= 0."""
    return _parse(text, float, lambda v: math.isfinite(v) and v >= 0, "must be a number >= 0",
                  "must be a finite number >= 0")


def _under_a_file(path: Path) -> Path | None:
    """The first existing ancestor of `path` that is a file, not a folder."""
    for parent in path.parents:
        if parent.exists():
            return parent if not parent.is_dir() else None
    return None


def output_file(text: str) -> str:
    """A file to write: not a folder, not under a file, in a folder we may write to."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: is a folder; give a file name")
    _check_writable(path.parent, text)
    return text


def output_dir(text: str) -> str:
    """A folder to write into (made if missing): not a file, not under a file, writable."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: is a file, not a folder")
    _check_writable(path, text)
    return text


def _check_writable(folder: Path, text: str) -> None:
    blocker = _under_a_file(folder / "x")
    if blocker is not None:
        raise argparse.ArgumentTypeError(f"{text}: cannot be written: {blocker} is a file, not a folder")
    existing = next((p for p in (folder, *folder.parents) if p.exists()), None)
    if existing is not None and not os.access(existing, os.W_OK | os.X_OK):
        raise argparse.ArgumentTypeError(f"{text}: cannot be written: no write permission in {existing}")
