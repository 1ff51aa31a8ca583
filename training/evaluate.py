"""Compare planners on a task suite: BFS against the learned frontier, by work done and time.

Each task is planned with a cold reachability cache (a new world per plan). Writes
results.csv (one row per task and planner), summary.md (medians and learned/BFS ratios)
and a plot.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from foldenv.config import load_tasks
from foldenv.loader import FORBID, Name, PositiveFloat, PositiveInt, load

COLUMNS = ["task", "planner", "solved", "steps", "reachability_checks", "ik_solves", "collision_checks", "wall_s"]
METRICS = ["reachability_checks", "ik_solves", "collision_checks", "wall_s"]


@dataclass(frozen=True)
class EvalConfig:
    __pydantic_config__ = FORBID
    tasks: Name = "configs/eval/heldout.yaml"
    planners: Annotated[tuple[Literal["bfs", "learned"], ...], Field(min_length=1)] = ("bfs", "learned")
    model: Name | None = None  # None: the shipped model
    time_limit: PositiveFloat = 120.0
    max_tasks: PositiveInt | None = None  # None: all
    out: Name = "runs/eval"


def load_eval_config(path: str | Path) -> EvalConfig:
    return load(path, EvalConfig)


def evaluate(cfg: EvalConfig, tasks_file: str | None = None, model: str | None = None,
             out: str | None = None, log=print) -> dict:
    from tqdm import tqdm

    from foldenv.planning import plan_task

    tasks = load_tasks(tasks_file or cfg.tasks)
    if cfg.max_tasks:
        tasks = tasks[:cfg.max_tasks]
    out_dir = Path(out or cfg.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = []
    bar = tqdm(total=len(tasks) * len(cfg.planners), desc="evaluating", unit="plan")
    for task in tasks:
        for planner in cfg.planners:
            r = plan_task(task, planner, model=model or cfg.model, time_limit=cfg.time_limit)
            s = r.stats()
            rows.append({"task": task.name, "planner": planner, "solved": int(r.solved), "steps": s["steps"],
                         "reachability_checks": s["reachability_checks"], "ik_solves": s["ik_solves"],
                         "collision_checks": s["collision_checks"], "wall_s": s["wall_s"]})
            bar.update(1)
            bar.set_postfix(task=task.name, planner=planner, checks=s["reachability_checks"])
    bar.close()
    with open(out_dir / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    summary = summarize(rows, cfg.planners)
    (out_dir / "summary.md").write_text(summary["markdown"])
    plot(rows, cfg.planners, out_dir / "checks.png")
    log(summary["markdown"])
    log(f"wrote {out_dir / 'results.csv'}, {out_dir / 'summary.md'}, {out_dir / 'checks.png'}")
    return summary


def summarize(rows: list[dict], planners) -> dict:
    by = {p: [r for r in rows if r["planner"] == p] for p in planners}
    med = {p: {m: float(np.median([r[m] for r in rs])) if rs else float("nan") for m in METRICS}
           for p, rs in by.items()}
    solved = {p: sum(r["solved"] for r in rs) for p, rs in by.items()}
    lines = ["| planner | solved | " + " | ".join(f"median {m}" for m in METRICS) + " |",
             "|---|---|" + "---|" * len(METRICS)]
    n = len(next(iter(by.values()), []))
    for p in planners:
        lines.append(f"| {p} | {solved[p]}/{n} | " + " | ".join(f"{med[p][m]:.4g}" for m in METRICS) + " |")
    out = {"medians": med, "solved": solved}
    if "bfs" in by and "learned" in by:
        ratio = {m: med["learned"][m] / med["bfs"][m] if med["bfs"][m] else float("nan") for m in METRICS}
        lines.append("| learned/bfs | | " + " | ".join(f"{ratio[m]:.3f}" for m in METRICS) + " |")
        bfs_solved = {r["task"] for r in by["bfs"] if r["solved"]}
        learned_solved = {r["task"] for r in by["learned"] if r["solved"]}
        missed = sorted(bfs_solved - learned_solved)
        lines.append("")
        lines.append(f"Tasks BFS solves that the learned planner does not: {missed or 'none'}.")
        # Per-task ratios: the median of learned/BFS over tasks both solve.
        both = sorted(bfs_solved & learned_solved)
        per = {m: float(np.median([next(r[m] for r in by["learned"] if r["task"] == t) /
                                   max(1e-9, next(r[m] for r in by["bfs"] if r["task"] == t)) for t in both]))
               if both else float("nan") for m in METRICS}
        lines.append("Median per-task ratio learned/BFS over tasks both solve: " +
                     ", ".join(f"{m} {per[m]:.3f}" for m in METRICS) + ".")
        out.update(ratio=ratio, per_task_ratio=per, missed=missed)
    out["markdown"] = "\n".join(lines) + "\n"
    return out


def plot(rows: list[dict], planners, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tasks = list(dict.fromkeys(r["task"] for r in rows))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    x = np.arange(len(tasks))
    width = 0.8 / max(1, len(planners))
    for k, p in enumerate(planners):
        for ax, m in zip(axes, ("reachability_checks", "wall_s")):
            vals = [next((r[m] for r in rows if r["task"] == t and r["planner"] == p), 0) for t in tasks]
            ax.bar(x + k * width, vals, width, label=p)
            ax.set_yscale("log")
            ax.set_title(m.replace("_", " ") + " per task (log)")
            ax.set_xticks(x + width * (len(planners) - 1) / 2, [t.split("_")[-1] for t in tasks], rotation=90, fontsize=7)
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
