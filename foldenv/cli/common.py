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


# A folder a foldenv run wrote holds this marker; only outputs are cleared, and only in a
# folder that has it or holds nothing but foldenv's outputs (a run folder from before the marker).
RUN_MARKER = ".foldenv-run"
RUN_OUTPUTS = frozenset({"plan.json", "plan.invalid.json", "plan.gif", "results.csv", "results.tmp", "summary.md",
                         "run.json", "eval.yaml", "checks.png", RUN_MARKER})


def clear_outputs(out: Path, names, flag: str = "--out") -> None:
    """Remove a run's own `names` from `out` before it writes them again, and mark `out` as a run
    folder. A folder that is not a run's (other files beside outputs of these names, no marker) is
    refused, its files left alone: a ConfigError naming the folder and a file that would go."""
    if not out.is_dir():
        return
    present = [n for n in names if (out / n).exists()]
    if present and not (out / RUN_MARKER).exists():
        others = sorted(p.name for p in out.iterdir() if p.name not in RUN_OUTPUTS)
        if others:
            raise ConfigError(f"{flag} {out}: not a foldenv run folder (it holds {others[0]} and more, no {RUN_MARKER}) "
                              f"and a run would delete its {present[0]}; give a new or empty folder")
    for name in present:
        (out / name).unlink(missing_ok=True)
    (out / RUN_MARKER).touch()


def goal_line(task) -> str:
    """The goal a plan is judged against, object joint values by name (rad, or m for a sliding joint)."""
    values = ", ".join(f"{k} {v:+.4f}" for k, v in task.scene.articulated.as_dict(task.goal).items())
    return f"goal judged against: {values} ({task.source})"


def trust_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--trust-plan", action="store_true",
                   help="judge the plan against its embedded task even where it differs from the task file it "
                        "records it was planned from (default: such a plan is refused)")


def sweep_args(p: argparse.ArgumentParser, what: str, default: str) -> None:
    p.add_argument("--workers", type=flags.positive_int, default=None,
                   help=f"{what} at once (1: in-process, no Ray; more: Ray tasks; default: {default})")
    p.add_argument("--address", default=None,
                   help="a Ray cluster to run on: auto (the one `ray start` made here) or HOST:PORT")
