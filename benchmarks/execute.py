"""Success of executed plans against the size of the chair's base perturbation, with and without replanning.

Plans the task once (or reads --plan), then for each scale s in --scales runs --trials physics trials with the base
s * 1 cm and s * 1.5 deg off (and --noise-deg marker noise), in each of --modes: replan (the
executor's default: the base drives to the plan's placement, the planner replans the rest), fixed
(replanning with the base fixed, `foldenv execute --fixed-base`) and blind (`--no-replan`).
Writes execute_sweep.png (success rate against base offset) and execute_sweep.csv to --out.
Last line: one JSON object {"replan": {offset_cm: successes}, "blind": {...}, ..., "trials": n}.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

from foldenv.execution import ExecSettings, Perturbation, run_trial
from foldenv.model.task import DEFAULT_TASK, load_task
from foldenv.planning.plan_io import plan_document
from foldenv.planning.plan_task import plan_task


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default=str(DEFAULT_TASK))
    ap.add_argument("--plan", default=None, help="plan.json to execute (default: plan --task first)")
    ap.add_argument("--scales", default="0,1,2,3")
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--noise-deg", type=float, default=2.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--modes", default="replan,blind", help="comma-separated: replan, fixed, blind")
    ap.add_argument("--out", default="runs/execute_sweep")
    args = ap.parse_args(argv)
    if args.plan:
        from foldenv.model.task import task_from_dict
        from foldenv.planning.plan_io import read_plan

        doc = read_plan(args.plan)
        task = task_from_dict(doc["task"], f"{args.plan}: task")
    else:
        task = load_task(args.task)
        result = plan_task(task)
        if not result.solved:
            raise SystemExit(f"planning failed: {result.search.reason}")
        doc = plan_document(result)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    modes = {"replan": ExecSettings(), "fixed": ExecSettings(move_base=False), "blind": ExecSettings(replan=False)}
    chosen = args.modes.split(",")
    if unknown := [m for m in chosen if m not in modes]:
        raise SystemExit(f"--modes: unknown {unknown}; choose from {sorted(modes)}")
    rows, summary = [], {**{m: {} for m in chosen}, "trials": args.trials}
    for s in (float(x) for x in args.scales.split(",")):
        pert = Perturbation(base_offset=0.01 * s, base_yaw=1.5 * s, noise_deg=args.noise_deg)
        for mode in chosen:
            ok = 0
            for k in range(args.trials):
                r = run_trial(task, doc, pert, args.seed + k, modes[mode], trial=k)
                ok += r.success
                rows.append({"mode": mode, "offset_cm": s, "yaw_deg": 1.5 * s, **r.row()})
                print(f"{mode} {s:.0f} cm: trial {k} {'ok' if r.success else 'FAIL ' + r.reason}", flush=True)
            summary[mode][f"{s:g}"] = ok
    with open(out / "execute_sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.5))
    for mode in chosen:
        xs = [float(k) for k in summary[mode]]
        ax.plot(xs, [v / args.trials for v in summary[mode].values()], "o-", label=mode)
    ax.set_xlabel(f"chair base offset, cm (and 1.5 deg of yaw per cm)\nmarker noise {args.noise_deg:g} deg / {args.noise_deg:g} mm")
    ax.set_ylabel(f"success rate ({args.trials} trials)")
    ax.set_ylim(-0.05, 1.05)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "execute_sweep.png", dpi=120)
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
