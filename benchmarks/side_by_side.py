"""Two checkouts of foldenv measured side by side, in one run, on one machine.

Each round runs, for the base checkout and then for this one: `foldenv plan --no-render` on the
default task (the whole process timed, and the search's own stats.wall_s from plan.json) and
benchmarks/reachability.py (its last-line JSON). Rounds alternate so that a change of load
hits both alike. Prints one table of medians and the speed-ups: base / this for times,
this / base for rates (`*_per_s`); counts (checks, steps) as this / base, 1.0 when alike.

Set up a base checkout once, for example the commit before a change:
    git worktree add /tmp/foldenv-base 7c15d1f && make -C /tmp/foldenv-base setup
Run: python benchmarks/side_by_side.py --base /tmp/foldenv-base [--rounds 3]
Last line: one JSON object {base: {...}, this: {...}, ratio: {...}} of medians and speed-ups.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from statistics import median

HERE = Path(__file__).resolve().parents[1]


def run_plan(checkout: Path, out: Path) -> dict:
    exe = checkout / ".venv" / "bin" / "foldenv"
    t = time.perf_counter()
    subprocess.run([str(exe), "plan", "--no-render", "--time-limit", "3600", "--out", str(out)], cwd=checkout,
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    process_s = time.perf_counter() - t
    stats = json.loads((out / "plan.json").read_text())["stats"]
    return {"process_s": process_s, "wall_s": stats["wall_s"], "reachability_checks": stats["reachability_checks"],
            "steps": stats["steps"]}


def run_reachability(checkout: Path) -> dict:
    py = checkout / ".venv" / "bin" / "python"
    out = subprocess.run([str(py), "benchmarks/reachability.py"], cwd=checkout, check=True, capture_output=True,
                         text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", required=True, type=Path, help="the checkout to compare against (with its .venv)")
    ap.add_argument("--rounds", type=int, default=3, help="alternating rounds (default 3)")
    args = ap.parse_args()
    if not (args.base / ".venv" / "bin" / "foldenv").is_file():
        sys.exit(f"side_by_side: {args.base}: no .venv/bin/foldenv (run `make setup` there)")
    rows: dict[str, list[dict]] = {"base": [], "this": []}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.rounds):
            for name, checkout in (("base", args.base.resolve()), ("this", HERE)):
                row = run_plan(checkout, Path(tmp) / f"{name}{k}")
                row.update(run_reachability(checkout))
                rows[name].append(row)
                print(f"round {k + 1} {name}: " + ", ".join(f"{key} {v:g}" for key, v in row.items()), flush=True)
    med = {name: {key: median(r[key] for r in rs) for key in rs[0]} for name, rs in rows.items()}
    keys = [k for k in med["base"] if k in med["this"]]
    def speedup(k):
        b, t = med["base"][k], med["this"][k]
        if k.endswith("_per_s") or k in ("reachability_checks", "steps"):
            return round(t / b, 2) if b else float("nan")
        return round(b / t, 2) if t else float("nan")

    ratio = {k: speedup(k) for k in keys}
    print(f"{'median':<22}{'base':>12}{'this':>12}{'speed-up':>12}")
    for k in keys:
        print(f"{k:<22}{med['base'][k]:>12.4g}{med['this'][k]:>12.4g}{ratio.get(k, float('nan')):>12}")
    print(json.dumps({"base": med["base"], "this": med["this"], "ratio": ratio}))


if __name__ == "__main__":
    main()
