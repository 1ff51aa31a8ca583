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


def port(text: str) -> int:
    """A TCP port to serve on: an integer in [0, 65535] (0: any free port)."""
    return _parse(text, int, lambda v: 0 <= v <= 65535, "must be a port number",
                  "must be a port number in [0, 65535] (0: any free port)")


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


# Sane ranges of the simulated perception noise: beyond them an estimate means nothing (at
# 1e308 degrees, `observe` gave a joint estimate 134 degrees off and exited 0).
MAX_NOISE_DEG = 30.0  # degrees of marker rotation noise
MAX_NOISE_MM = 50.0  # mm of marker position noise


def bounded(high: float, unit: str):
    """An argparse type: a finite number in [0, high] (`unit` names it in the message)."""
    def parse(text: str) -> float:
        return _parse(text, float, lambda v: math.isfinite(v) and 0 <= v <= high, f"must be a number of {unit}",
                      f"must be a number of {unit} in [0, {high:g}]")
    parse.__name__ = f"number of {unit} in [0, {high:g}]"
    return parse


noise_deg = bounded(MAX_NOISE_DEG, "degrees")
noise_mm = bounded(MAX_NOISE_MM, "mm")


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
    """A folder to write into (made if missing): not a file, not under a file, writable, and not
    the current folder or one above it (a run clears its own outputs there first: `--out ''` would
    delete plan.json in the current folder)."""
    path = Path(text)
    if not text.strip() or path.resolve() in (Path.cwd().resolve(), *Path.cwd().resolve().parents):
        shown = repr(text) if not text.strip() or text in (".", "./") else f"{text} ({path.resolve()})"
        raise argparse.ArgumentTypeError(f"{shown} is the current folder or above it: a run clears its outputs "
                                         "there; give a folder of its own, e.g. runs/mine")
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
