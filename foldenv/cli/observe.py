"""`foldenv observe`: perceive the task's start state through simulated markers.

Prints a table of each joint's true and estimated angle, and as its last line one JSON
object mapping each joint to its absolute error in radians (null when unobserved).
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from foldenv.cli import flags
from foldenv.execution.perception import PerceptionError, observe
from foldenv.model.task import DEFAULT_TASK, load_task


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--task", default=str(DEFAULT_TASK), help="task file (default: %(default)s)")
    parser.add_argument("--noise-deg", type=flags.noise_deg, default=2.0,
                        help=f"each marker's orientation error, degrees about a random axis, 0 to "
                             f"{flags.MAX_NOISE_DEG:g} (default: %(default)s)")
    parser.add_argument("--noise-mm", type=flags.noise_mm, default=2.0,
                        help=f"each marker's position error, mm in a random direction, 0 to {flags.MAX_NOISE_MM:g} "
                             "(default: %(default)s)")
    parser.add_argument("--seed", type=flags.seed, default=0, help="noise seed (default: %(default)s)")
    parser.add_argument("--missing", action="append", default=[], metavar="LINK",
                        help="a link whose marker is not seen (repeatable)")


def _deg(x: float | None) -> str:
    return "-" if x is None else f"{math.degrees(x):8.3f}"


def _rad(x: float | None) -> str:
    return "-" if x is None else f"{x:9.5f}"


def run(args: argparse.Namespace) -> int:
    try:
        task = load_task(args.task)
        report = observe(task, args.noise_deg, args.noise_mm, args.seed, args.missing)
    except (PerceptionError, ValueError) as exc:  # ConfigError is a ValueError too
        print(f"foldenv observe: error: {exc}", file=sys.stderr)
        return 2
    print(f"task {report.task}: start state seen through markers with {report.noise_deg:g} deg / "
          f"{report.noise_mm:g} mm noise, seed {report.seed}"
          + (f", missing {', '.join(report.missing)}" if report.missing else ""))
    head = ("joint", "true deg", "est deg", "err deg", "resid deg", "true rad", "est rad", "err rad", "note")
    rows = []
    for j in report.joints:
        if j.unobserved:
            note = f"unobserved: {j.unobserved}"
        elif not j.within_limits:
            note = f"clipped to limits from {j.raw * 1000:.1f} mm" if j.prismatic else \
                f"clipped to limits from {math.degrees(j.raw):.3f} deg"
        else:
            note = ""
        if j.prismatic:  # a travel: its values in the rad columns are metres
            note = "; ".join(x for x in ("prismatic: m, not rad", note) if x)
            rows.append((j.joint, "-", "-", "-", _deg(j.residual), _rad(j.true), _rad(j.estimate), _rad(j.error), note))
            continue
        rows.append((j.joint, _deg(j.true), _deg(j.estimate), _deg(j.error), _deg(j.residual),
                     _rad(j.true), _rad(j.estimate), _rad(j.error), note))
    widths = [max(len(str(r[i])) for r in [head, *rows]) for i in range(len(head))]
    for r in [head, *rows]:
        print("  ".join(str(c).rjust(w) if 0 < i < len(head) - 1 else str(c).ljust(w)
                        for i, (c, w) in enumerate(zip(r, widths))).rstrip())
    print(json.dumps(report.errors()))
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="foldenv observe", description=__doc__.splitlines()[0])
    add_arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
