"""`foldenv execute`: run a plan in pybullet dynamics under perturbations, replanning from what is seen."""

from __future__ import annotations

import argparse
import csv
import json
from dataclasses import replace
from pathlib import Path

from foldenv.cli import flags
from foldenv.cli.common import EXIT_FAIL, clear_outputs, goal_line, trust_arg
from foldenv.cli.common import output_dir as _output_dir
from foldenv.core.loader import ConfigError
from foldenv.execution import ExecSettings, Perturbation, plan_duration, run_trial
from foldenv.model.embedded_task import plan_source
from foldenv.model.task import DEFAULT_TASK, load_task
from foldenv.planning.plan_io import plan_document, read_plan, task_of_plan
from foldenv.planning.plan_task import plan_task
from foldenv.sim.animation import write_gif
from foldenv.validate.replay import validate_plan

OUTPUTS = ("results.csv", "summary.md", "run.json")


MAX_TRIALS = 10_000  # each a run in pybullet dynamics (docs/tasks.md, "Bad input")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--task", default=None, help=f"task file (default: the plan's embedded task, else {DEFAULT_TASK})")
    p.add_argument("--plan", default=None, help="plan.json to execute (default: plan the task first)")
    p.add_argument("--seed", type=flags.seed, default=0, help="seed of trial 0; trial k uses seed+k (default: 0)")
    p.add_argument("--trials", type=flags.positive_int_at_most(MAX_TRIALS), default=1,
                   help=f"number of trials, at most {MAX_TRIALS} (default: 1)")
    p.add_argument("--base-offset", type=flags.nonnegative, default=0.0, metavar="M",
                   help="the object's real base this many metres off the planned one, in a random direction")
    p.add_argument("--base-yaw", type=flags.nonnegative, default=0.0, metavar="DEG",
                   help="the object's real base turned this many degrees off the planned one (random sign)")
    p.add_argument("--joint-offset", type=flags.nonnegative, default=0.0, metavar="DEG",
                   help="each object joint starts this many degrees off its planned start (into its range)")
    p.add_argument("--noise-deg", type=flags.noise_deg, default=0.0, metavar="D",
                   help=f"marker noise: D degrees of rotation and D mm of position per marker frame, 0 to "
                        f"{flags.MAX_NOISE_DEG:g}")
    p.add_argument("--push", type=flags.nonnegative, default=0.0, metavar="N",
                   help="push the folding link with N newtons (random horizontal direction, 0.2 s) mid first fold")
    p.add_argument("--friction", type=flags.nonnegative, default=0.0, metavar="NM",
                   help="extra hinge friction in Nm, on top of the object's own "
                        "(foldenv.execution.ExecSettings.hinge_friction, 8 Nm)")
    p.add_argument("--tol-deg", type=flags.nonnegative, default=None,
                   help="replan when a joint estimate is this far off the plan (default: 1.5; an estimate from 30 "
                        "frames at 2 deg marker noise is within 0.85 deg)")
    p.add_argument("--no-replan", action="store_true", help="execute blind: never replan; a failed step ends the trial")
    p.add_argument("--fixed-base", action="store_true",
                   help="never drive the robot's base: a object base seen off the plan's is met by replanning from "
                        "where the robot stands (default: with nothing held, the base drives to the plan's placement)")
    p.add_argument("--out", type=flags.output_dir, default="runs/execute", help="output folder (default: %(default)s)")
    p.add_argument("--record", type=flags.output_file, default=None, metavar="GIF",
                   help="record a GIF of the first trial that replans (else trial 0)")
    trust_arg(p)


def _load(args):
    if args.plan is None:
        return (load_task(args.task) if args.task else load_task()), None
    doc = read_plan(args.plan)
    if args.task is None and not getattr(args, "trust_plan", False) and (note := plan_source(doc, str(args.plan))):
        print(note)
    try:  # the plan's own grasp list where it embeds one, as the validator reads it
        return task_of_plan(doc, str(args.plan), load_task(args.task) if args.task else None), doc
    except ConfigError:
        raise
    except (KeyError, TypeError) as exc:
        raise ConfigError(f"{args.plan}: task: {exc}") from None


def run(args) -> int:
    task, doc = _load(args)
    out = _output_dir(Path(args.out))
    clear_outputs(out, OUTPUTS)
    if doc is None:
        result = plan_task(task)
        if not result.solved:
            print(f"planning failed: {result.search.reason}")
            return EXIT_FAIL
        doc = plan_document(result)
        task = result.task  # placed, if the planner chose where the robot stands
        if result.base is not None:
            print(result.base.line())
        print(f"planned: {len(doc['steps'])} steps in {result.wall_s:.1f} s")
    print(goal_line(task))
    violations = validate_plan(doc, task=task)
    if violations:
        print(f"INVALID plan: {violations[0]}")
        return EXIT_FAIL
    settings = ExecSettings(replan=not args.no_replan, move_base=not args.fixed_base)
    if args.tol_deg is not None:
        settings = replace(settings, replan_tol_deg=args.tol_deg)
    pert = Perturbation(args.base_offset, args.base_yaw, args.joint_offset, args.noise_deg, None, args.push,
                        args.friction)
    rows, recorded = [], None
    prismatic = any(j.prismatic for j in task.scene.articulated.joints)

    def mm(r, what: str) -> str:  # a prismatic joint's error, when the object has one
        return f" / {getattr(r, what):.1f} mm" if prismatic else ""

    for k in range(args.trials):
        r = run_trial(task, doc, pert, args.seed + k, settings, trial=k, record=bool(args.record) and recorded is None,
                      log=print)
        if r.frames and (r.replans or k == args.trials - 1 or not settings.replan):
            recorded = r
        rows.append(r.row())
        print(f"trial {k}: {'ok  ' if r.success else 'FAIL'} {r.reason}; replans {r.replans}, final error "
              f"{r.final_error_deg:.2f} deg{mm(r, 'final_error_mm')}, tracking {r.track_error_deg:.2f} deg"
              f"{mm(r, 'track_error_mm')}, {r.wall_s:.1f} s wall for "
              f"{r.sim_s:.1f} s simulated ({r.cpu_s:.1f} s CPU); max contact {r.max_contact_n:.0f} N", flush=True)
    with open(out / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    ok = sum(r["success"] for r in rows)
    plan_s = plan_duration(doc, settings)

    def ratios(col: str) -> str:
        v = sorted(r[col] / plan_s for r in rows)
        return f"median {v[len(v) // 2]:.2f}x, max {v[-1]:.2f}x"

    summary = [
        f"# foldenv execute: {task.name}", "",
        f"- perturbations: base {pert.base_offset} m, {pert.base_yaw} deg; joints {pert.joint_offset} deg; "
        f"marker noise {pert.noise_deg} deg / {pert.marker_mm} mm; push {pert.push} N; extra friction {pert.friction} Nm",
        "- replanning: " + (f"on (joint tolerance {settings.replan_tol_deg} deg, base {settings.base_tol * 1000:.0f} mm"
                             f" / {settings.base_yaw_tol_deg} deg; the base "
                             f"{'drives to the plan placement' if settings.move_base else 'fixed'})"
                             if settings.replan else "off"),
        f"- **{ok} of {len(rows)} trials succeed**; replans {sum(r['replans'] for r in rows)} in all",
        f"- plan duration {plan_s:.1f} s; trial time over the plan's duration: wall {ratios('wall_s')}; "
        f"CPU (this process, whatever shares the cores) {ratios('cpu_s')}",
        f"- worst tracking error {max(r['track_error_deg'] for r in rows):.2f} deg; worst final error "
        f"{max(r['final_error_deg'] for r in rows):.2f} deg"
        + (f"; prismatic joints: tracking {max(r['track_error_mm'] for r in rows):.1f} mm, final "
           f"{max(r['final_error_mm'] for r in rows):.1f} mm" if prismatic else ""), "",
        "| trial | success | replans | wall_s | cpu_s | final_error_deg | track_error_deg | max_contact_n | reason |",
        "|---|---|---|---|---|---|---|---|---|",
        *[f"| {r['trial']} | {r['success']} | {r['replans']} | {r['wall_s']} | {r['cpu_s']} | {r['final_error_deg']} | "
          f"{r['track_error_deg']} | {r['max_contact_n']} | {r['reason']} |" for r in rows],
    ]
    (out / "summary.md").write_text("\n".join(summary) + "\n")
    (out / "run.json").write_text(json.dumps({"successes": ok, "trials": len(rows), "plan_s": plan_s}, indent=1))
    print("\n".join(summary[2:7]))
    print(f"{ok}/{len(rows)} trials succeed; wrote {out / 'results.csv'}, {out / 'summary.md'}")
    if args.record and recorded is not None:
        write_gif(recorded.frames, Path(args.record), fps=6.0)
        print(f"wrote {args.record} (trial {recorded.trial}, {recorded.replans} replans)")
    return 0 if ok == len(rows) else EXIT_FAIL
