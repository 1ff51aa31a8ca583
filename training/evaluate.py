"""Compare planners on a task suite: BFS, the hand-written heuristic and the learned frontier, by work done and time.

Each (task, planner) plan is one job of `training.sweep.run_jobs`: in-process with one worker,
a Ray task with more (or on a cluster). A job plans with a cold reachability cache (a new world
per plan) and validates its plan with `foldenv.validate.replay` before reporting it: only a plan that
validates counts as solved. Rows stream to results.csv as jobs finish (a resumed run skips the
rows already there); at the end results.csv is rewritten in task order, and summary.md (medians
and each planner/BFS ratio, then one table per object family with ratios to BFS and to the
hand heuristic) and a plot are written. eval.yaml beside them records the settings.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Annotated

import numpy as np
import yaml
from pydantic import Field
from tqdm import tqdm

from foldenv.core.assets import input_path
from foldenv.core.loader import FORBID, ConfigError, Name, PositiveFloat, PositiveInt, load
from foldenv.learning.heuristic import DEFAULT_MODEL
from foldenv.learning.model_file import check_model_file
from foldenv.model.task import load_tasks, task_from_dict
from foldenv.planning.plan_io import plan_document
from foldenv.planning.plan_task import PLANNERS, plan_task
from foldenv.validate.replay import validate_plan
from training.sweep import JobFailure, run_jobs
from training.tasks import family, task_document

COLUMNS = ["task", "family", "planner", "solved", "found", "valid", "steps", "reachability_checks", "ik_solves",
           "collision_checks", "wall_s", "status", "reason"]
METRICS = ["reachability_checks", "ik_solves", "collision_checks", "wall_s"]
# results.csv as eval wrote it before the family column: still read (a resumed run fills the
# family in from the suite's tasks and rewrites the file with it).
OLD_COLUMNS = [c for c in COLUMNS if c != "family"]
ERROR = "error"  # the status of a job that failed on every attempt (its worker died, or it raised)


@dataclass(frozen=True)
class EvalConfig:
    __pydantic_config__ = FORBID
    tasks: Name = "configs/eval/heldout.yaml"
    planners: Annotated[tuple[Name, ...], Field(min_length=1)] = ("bfs", "hand", "learned")  # checked by check_planners
    model: Name | None = None  # None: the shipped model
    time_limit: PositiveFloat = 120.0  # s of wall time per plan
    # Reachability checks per plan: a work budget, so solved counts do not depend on how busy the
    # machine is (set time_limit well above what the budget takes). None: time alone bounds a plan.
    max_checks: PositiveInt | None = None
    max_tasks: PositiveInt | None = None  # None: all
    out: Name = "runs/eval"
    workers: PositiveInt = 1  # plans at once; 1 runs in-process without Ray


def check_planners(planners, where: str) -> tuple[str, ...]:
    planners = tuple(planners)
    bad = [p for p in planners if p not in PLANNERS]
    if bad or not planners:
        raise ConfigError(f"{where}: unknown planner(s) {bad}; choose from {', '.join(PLANNERS)}")
    return planners


def load_eval_config(path: str | Path) -> EvalConfig:
    """The config; its `tasks:` file found as foldenv.core.assets.input_path says (beside it, then
    among the package's data, when not relative to the current folder)."""
    cfg = load(path, EvalConfig)
    check_planners(cfg.planners, f"{path}: planners")
    return replace(cfg, tasks=str(input_path(cfg.tasks, Path(path).parent)))


@dataclass(frozen=True)
class PlanJob:
    """One plan to make: a task (as a task-file mapping, loadable on any node) and a planner."""

    task: dict
    planner: str
    model: str | None
    time_limit: float
    max_checks: int | None = None


def plan_and_validate(job: PlanJob) -> dict:
    """Plan, then validate the plan (here, on the worker): one results.csv row."""

    task = task_from_dict(job.task, f"task {job.task.get('name')}")
    r = plan_task(task, job.planner, model=job.model, time_limit=job.time_limit, max_checks=job.max_checks)
    s = r.stats()
    violations = validate_plan(plan_document(r)) if r.solved else []
    valid = r.solved and not violations
    return {"task": task.name, "family": family(task), "planner": job.planner, "solved": int(valid), "found": int(r.solved),
            "valid": int(valid) if r.solved else None, "steps": s["steps"],
            **{m: s[m] for m in METRICS},
            "status": "solved" if valid else "invalid" if r.solved else s["status"],
            "reason": str(violations[0]) if violations else s["reason"]}


def error_row(task: str, planner: str, reason: str, family: str | None = None) -> dict:
    return {**{c: None for c in COLUMNS}, "task": task, "family": family, "planner": planner, "solved": 0, "found": 0,
            "status": ERROR, "reason": reason}


def _typed(row: dict) -> dict:
    """A row read back from results.csv with its numbers as numbers (empty cells None)."""
    out = {}
    for c in COLUMNS:
        v = row.get(c)
        if v in (None, ""):
            out[c] = None
        elif c in ("task", "family", "planner", "status", "reason"):
            out[c] = v
        else:
            out[c] = float(v) if c == "wall_s" else int(v)
    return out


def read_results(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames not in (COLUMNS, OLD_COLUMNS):
            raise ConfigError(f"{path}: columns {reader.fieldnames} are not foldenv eval's {COLUMNS}")
        return [_typed(r) for r in reader]


def _write_rows(path: Path, rows: list[dict]) -> None:
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    tmp.replace(path)


def _running_medians(rows: list[dict], planners) -> str:
    parts = []
    for p in planners:
        rs = [r for r in rows if r["planner"] == p and r["status"] != ERROR]
        if rs:
            parts.append(f"{p}: {sum(r['solved'] for r in rs)}/{len(rs)} solved, median "
                         f"{np.median([r['wall_s'] for r in rs]):.2g} s "
                         f"{np.median([r['reachability_checks'] for r in rs]):.4g} checks")
    return "; ".join(parts)


def evaluate(cfg: EvalConfig, tasks_file: str | None = None, model: str | None = None,
             out: str | None = None, log=print, address: str | None = None, resume: bool = False) -> dict:
    """Plan every (task, planner) pair of the suite; with `resume`, keep the rows `out` has."""


    if not isinstance(cfg.workers, int) or isinstance(cfg.workers, bool) or cfg.workers < 1:
        raise ConfigError(f"workers must be an integer >= 1, got {cfg.workers!r}")
    if not (isinstance(cfg.time_limit, (int, float)) and math.isfinite(cfg.time_limit) and cfg.time_limit > 0):
        raise ConfigError(f"time_limit must be a positive number of seconds, got {cfg.time_limit!r}")
    planners = check_planners(cfg.planners, "planners")
    cfg = replace(cfg, tasks=tasks_file or cfg.tasks, model=model or cfg.model, out=out or cfg.out,
                  planners=planners)
    tasks = load_tasks(cfg.tasks)
    if cfg.max_tasks:
        tasks = tasks[:cfg.max_tasks]
    names = [t.name for t in tasks]
    if len(set(names)) != len(names):
        raise ConfigError(f"{cfg.tasks}: task names repeat; results are keyed by (task, planner)")
    if "learned" in planners:  # once here, not as a failed job per task


        check_model_file(cfg.model or DEFAULT_MODEL)  # not found, an SB3 zip or a pickle: refused here
    model_path = str(Path(cfg.model).resolve()) if cfg.model else None  # workers may run elsewhere
    out_dir = Path(cfg.out)
    try:  # before any plan, so no result is lost to an unwritable folder
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"out {out_dir}: cannot create the folder ({exc.strerror})") from None
    (out_dir / "eval.yaml").write_text(yaml.safe_dump(
        {f.name: list(v) if isinstance(v := getattr(cfg, f.name), tuple) else v for f in fields(cfg)},
        sort_keys=False))
    results = out_dir / "results.csv"
    for stale in ("summary.md", "checks.png"):  # rewritten at the end; an interrupted run has neither
        (out_dir / stale).unlink(missing_ok=True)
    # Rows of jobs that failed on every attempt are not results: a resumed run tries them again.
    recorded = [r for r in read_results(results) if r["status"] != ERROR] if resume else []
    families = {t.name: family(t) for t in tasks}
    recorded = [{**r, "family": r["family"] or families.get(r["task"])} for r in recorded]
    _write_rows(results, recorded)
    done = {(r["task"], r["planner"]) for r in recorded}
    keys = [(t.name, p) for t in tasks for p in planners]
    todo = [(t, p) for t in tasks for p in planners if (t.name, p) not in done]
    if resume:
        log(f"resuming {out_dir}: {len(keys) - len(todo)} of {len(keys)} plans already recorded")
    jobs = [PlanJob(task_document(t), p, model_path, cfg.time_limit, cfg.max_checks) for t, p in todo]
    rows = list(recorded)
    bar = tqdm(total=len(keys), initial=len(keys) - len(todo), desc="evaluating", unit="plan")

    with open(results, "a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)

        def finished(i: int, outcome) -> None:
            t, p = todo[i]
            row = error_row(t.name, p, outcome.reason, families[t.name]) if isinstance(outcome, JobFailure) else outcome
            writer.writerow(row)
            f.flush()  # an interrupted sweep keeps every finished plan
            rows.append(row)
            bar.update(1)
            bar.set_postfix_str(_running_medians(rows, planners))

        run_jobs(plan_and_validate, jobs, workers=cfg.workers, address=address, on_done=finished)
    bar.close()
    by_key = {(r["task"], r["planner"]): r for r in rows}
    # The summary shows every planner recorded on every task of the suite, so a resumed run that
    # adds one planner (--planners learned) is compared with the baselines already there.

    complete = {p for p in (r["planner"] for r in rows) if all((n, p) in by_key for n in names)}
    shown = tuple(sorted(set(planners) | complete, key=lambda p: (PLANNERS.index(p) if p in PLANNERS else 99, p)))
    wanted = [(n, p) for n in names for p in shown]
    ordered = [by_key[k] for k in wanted]
    _write_rows(results, ordered + [r for r in rows if (r["task"], r["planner"]) not in set(wanted)])
    summary = summarize(ordered, shown)
    (out_dir / "summary.md").write_text(summary["markdown"])
    plot(ordered, shown, out_dir / "checks.png")
    log(summary["markdown"])
    log(f"wrote {results}, {out_dir / 'summary.md'}, {out_dir / 'checks.png'}")
    return summary


def summarize(rows: list[dict], planners) -> dict:
    """Medians over the plans each planner finished (errors aside); solved counts valid plans only."""
    by = {p: [r for r in rows if r["planner"] == p] for p in planners}
    ran = {p: [r for r in rs if r["status"] != ERROR] for p, rs in by.items()}
    med = {p: {m: float(np.median([r[m] for r in rs])) if rs else float("nan") for m in METRICS}
           for p, rs in ran.items()}
    solved = {p: sum(r["solved"] for r in rs) for p, rs in by.items()}
    invalid = {p: sum(r["found"] and not r["solved"] for r in rs) for p, rs in by.items()}
    errors = {p: len(by[p]) - len(ran[p]) for p in planners}
    steps = {p: float(np.median([r["steps"] for r in rs if r["solved"]])) if solved[p] else float("nan")
             for p, rs in by.items()}  # plan length: of solved plans only
    lines = ["| planner | solved | found but invalid | errors | " + " | ".join(f"median {m}" for m in METRICS)
             + " | median steps (solved) |", "|---|---|---|---|" + "---|" * (len(METRICS) + 1)]
    n = len(next(iter(by.values()), []))
    for p in planners:
        lines.append(f"| {p} | {solved[p]}/{n} | {invalid[p]} | {errors[p]} | "
                     + " | ".join(f"{med[p][m]:.4g}" for m in METRICS) + f" | {steps[p]:.3g} |")
    out = {"medians": med, "steps": steps, "solved": solved, "invalid": invalid, "errors": errors,
           "ratio": {}, "per_task_ratio": {}, "missed": {}}
    others = [p for p in planners if p != "bfs"] if "bfs" in by else []
    for p in others:
        out["ratio"][p] = {m: med[p][m] / med["bfs"][m] if med["bfs"][m] else float("nan") for m in METRICS}
        lines.append(f"| {p}/bfs | | | | " + " | ".join(f"{out['ratio'][p][m]:.3f}" for m in METRICS)
                     + f" | {steps[p] / steps['bfs'] if steps['bfs'] else float('nan'):.3f} |")
    bfs_solved = {r["task"] for r in by.get("bfs", []) if r["solved"]}
    for p in others:
        p_solved = {r["task"] for r in by[p] if r["solved"]}
        missed = sorted(bfs_solved - p_solved)
        # Per-task ratios: the median of planner/BFS over tasks both solve.
        both = sorted(bfs_solved & p_solved)
        per = {m: float(np.median([next(r[m] for r in by[p] if r["task"] == t) /
                                   max(1e-9, next(r[m] for r in by["bfs"] if r["task"] == t)) for t in both]))
               if both else float("nan") for m in METRICS}
        lines.append("")
        lines.append(f"Tasks BFS solves that {p} does not: {missed or 'none'}.")
        lines.append(f"Median per-task ratio {p}/BFS over tasks both solve: " +
                     ", ".join(f"{m} {per[m]:.3f}" for m in METRICS) + ".")
        out["per_task_ratio"][p] = per
        if missed:
            out["missed"][p] = missed
    lines.append("")
    lines.append("Plans found but rejected by `foldenv validate` (not counted as solved): "
                 + ", ".join(f"{p} {invalid[p]}" for p in planners) + ".")
    failed = [f"{r['planner']} on {r['task']}: {r['reason']}" for r in rows if r["status"] == ERROR]
    if failed:
        lines.append("Jobs that failed on every attempt: " + "; ".join(failed) + ".")
    families = family_tables(rows, planners)
    out["families"] = families
    out["markdown"] = "\n".join(lines) + "\n" + "".join(f["markdown"] for f in families.values())
    return out


def _median(values) -> float:
    return float(np.median(values)) if len(values) else float("nan")


def family_tables(rows: list[dict], planners) -> dict:
    """Per object family, for every planner: solved, median reachability checks, wall time and
    plan length, and against each reference planner (bfs, hand) on the tasks both solve: the
    ratio of medians of checks and of wall time, the median and the largest per-task ratio of
    plan length, and the tasks the reference solves that the planner misses (issue 11's targets
    are read from these). Medians of checks and wall are over the plans that ran (errors aside),
    plan length over solved plans only."""
    out = {}
    names = list(dict.fromkeys(r["family"] or "unknown" for r in rows))
    for fam in names:
        rs = [r for r in rows if (r["family"] or "unknown") == fam]
        n = len(dict.fromkeys(r["task"] for r in rs))
        by = {p: {r["task"]: r for r in rs if r["planner"] == p} for p in planners}
        solved = {p: {t for t, r in by[p].items() if r["solved"]} for p in planners}
        refs = [q for q in ("bfs", "hand") if q in planners]
        head = "| planner | solved | median checks | median wall s | median steps |"
        rule = "|---|---|---|---|---|"
        for q in refs:
            head += f" /{q} checks | /{q} wall | /{q} steps (median, max) | {q} solves, it misses |"
            rule += "---|---|---|---|"
        lines = [f"\n### {fam} ({n} tasks)\n", head, rule]
        fam_out = {}
        for p in planners:
            ran = [r for r in by[p].values() if r["status"] != ERROR]
            row = {"solved": len(solved[p]),
                   "checks": _median([r["reachability_checks"] for r in ran]),
                   "wall_s": _median([r["wall_s"] for r in ran]),
                   "steps": _median([by[p][t]["steps"] for t in solved[p]])}
            cells = [f"{row['solved']}/{n}", f"{row['checks']:.4g}", f"{row['wall_s']:.3g}", f"{row['steps']:.3g}"]
            for q in refs:
                both = sorted(solved[p] & solved[q])
                ratio = {m: _median([by[p][t][m] for t in both]) / max(1e-9, _median([by[q][t][m] for t in both]))
                         if both else float("nan") for m in ("reachability_checks", "wall_s")}
                steps = [by[p][t]["steps"] / max(1, by[q][t]["steps"]) for t in both]
                missed = sorted(solved[q] - solved[p])
                row[q] = {"both": len(both), "checks": ratio["reachability_checks"], "wall_s": ratio["wall_s"],
                          "steps_median": _median(steps), "steps_max": max(steps) if steps else float("nan"),
                          "missed": missed}
                cells += ["", "", "", ""] if p == q else [
                    f"{ratio['reachability_checks']:.3f}", f"{ratio['wall_s']:.3f}",
                    f"{row[q]['steps_median']:.2f}, {row[q]['steps_max']:.2f}",
                    ", ".join(missed) if missed else "none"]
            fam_out[p] = row
            lines.append(f"| {p} | " + " | ".join(cells) + " |")
        lines.append("")
        lines.append("Ratios: medians over the tasks both planners solve (" + "; ".join(
            f"{p} & {q}: {fam_out[p][q]['both']}" for p in planners for q in refs
            if p != q and not (p in refs and refs.index(p) < refs.index(q))) + ").")
        out[fam] = {"n": n, "planners": fam_out, "markdown": "\n".join(lines) + "\n"}
    return out


def plot(rows: list[dict], planners, path: Path) -> None:
    import matplotlib  # plotting only

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # plotting only

    tasks = list(dict.fromkeys(r["task"] for r in rows))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    x = np.arange(len(tasks))
    width = 0.8 / max(1, len(planners))
    for k, p in enumerate(planners):
        for ax, m in zip(axes, ("reachability_checks", "wall_s")):
            vals = [next((r[m] or 0 for r in rows if r["task"] == t and r["planner"] == p), 0) for t in tasks]
            ax.bar(x + k * width, vals, width, label=p)
            ax.set_yscale("log")
            ax.set_title(m.replace("_", " ") + " per task (log)")
            ax.set_xticks(x + width * (len(planners) - 1) / 2, [t.split("_")[-1] for t in tasks], rotation=90, fontsize=7)
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
