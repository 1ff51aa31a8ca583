"""Sweeps: jobs in-process or as Ray tasks, retried when a worker dies, streamed, resumable; task suites."""

import csv
import os
import sys
from pathlib import Path

import pytest
import yaml

from foldenv.cli.main import main
from foldenv.model.task import load_tasks
from training.evaluate import COLUMNS, ERROR, OLD_COLUMNS, EvalConfig, evaluate
from training.sweep import JobFailure, run_jobs

SMOKE = "configs/eval/smoke.yaml"


@pytest.fixture(scope="module")
def ray_instance():
    """One local Ray instance for the module (start-up costs seconds); run_jobs reuses it."""
    ray = pytest.importorskip("ray")
    # The jobs below live in this test module, which workers cannot import: send them by value.
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def die_first_time(marker: str) -> str:
    """Kills its worker process on the first attempt (the marker file remembers it), then succeeds."""
    m = Path(marker)
    if not m.exists():
        m.write_text("died once")
        os._exit(1)
    return f"ok from {os.getpid()}"


def always_die(_) -> str:
    os._exit(1)


def always_raise(x) -> str:
    raise ValueError(f"cannot do {x}")


def rows_without_time(path: Path) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(open(path))]


def test_serial_and_parallel_evaluations_agree(tmp_path, ray_instance):
    cfg = EvalConfig(tasks=SMOKE, planners=("bfs", "learned"))
    serial = evaluate(cfg, out=str(tmp_path / "serial"), log=lambda *_: None)
    parallel = evaluate(EvalConfig(tasks=SMOKE, planners=("bfs", "learned"), workers=2),
                        out=str(tmp_path / "parallel"), log=lambda *_: None)
    a, b = rows_without_time(tmp_path / "serial" / "results.csv"), rows_without_time(tmp_path / "parallel" / "results.csv")
    assert [(r["task"], r["planner"]) for r in a] == [("smoke_2000_000", "bfs"), ("smoke_2000_000", "learned")]
    # The same plans (steps, status, the validator's verdict) and the same counted work.
    assert a == b
    for r in a:
        assert r["found"] == "1" and int(r["reachability_checks"]) > 0 and int(r["collision_checks"]) > 0
        # Only a plan the validator accepts is solved; a rejected one carries the violation.
        assert r["solved"] == r["valid"] and (r["status"] == "solved") == (r["valid"] == "1")
        assert r["valid"] == "1" or r["reason"].startswith("step ")
    assert serial["solved"] == parallel["solved"] and serial["invalid"] == parallel["invalid"]
    assert "found but invalid" in (tmp_path / "parallel" / "summary.md").read_text()


def test_expert_solutions_as_ray_tasks_give_the_same_training_data(ray_instance):
    import numpy as np

    from training.config import TrainConfig
    from training.train import collect_expert

    tasks = load_tasks(SMOKE)
    serial, s1 = collect_expert(TrainConfig(), tasks, log=lambda *_: None)
    parallel, s2 = collect_expert(TrainConfig(), tasks, log=lambda *_: None, workers=2)
    assert len(serial[1]) > 0 and [s["status"] for s in s1] == ["solved"]
    assert all(np.array_equal(a, b) for a, b in zip(serial, parallel))
    assert [{k: v for k, v in s.items() if k != "wall_s"} for s in s1] == \
        [{k: v for k, v in s.items() if k != "wall_s"} for s in s2]


def test_a_dead_worker_is_retried_and_repeated_failures_are_recorded(tmp_path, ray_instance):
    markers = [str(tmp_path / f"m{i}") for i in range(2)]
    finished = []
    out = run_jobs(die_first_time, markers, workers=2, on_done=lambda i, o: finished.append(i))
    assert all(isinstance(o, str) and o.startswith("ok") for o in out)
    assert all(Path(m).read_text() == "died once" for m in markers)  # each died once, then ran again
    assert sorted(finished) == [0, 1]
    dead, raised = run_jobs(always_die, [0], workers=2, retries=1) + run_jobs(always_raise, [7], workers=2, retries=1)
    assert isinstance(dead, JobFailure) and dead.attempts == 2 and "died" in dead.reason.lower()
    assert raised == JobFailure("ValueError: cannot do 7", 2)


def test_serial_jobs_retry_and_report_failures_with_the_reason():
    calls = []

    def flaky(x):
        calls.append(x)
        if len(calls) < 2:
            raise RuntimeError("transient")
        return x * 2

    assert run_jobs(flaky, [21]) == [42] and len(calls) == 2
    assert run_jobs(always_raise, ["it"], retries=2) == [JobFailure("ValueError: cannot do it", 3)]
    with pytest.raises(ValueError, match="workers"):
        run_jobs(flaky, [1], workers=0)


def test_resume_skips_recorded_plans_and_retries_failed_jobs(tmp_path):
    out = tmp_path / "eval"
    assert main(["eval", "--tasks", SMOKE, "--planners", "bfs", "--out", str(out)]) == 0
    assert yaml.safe_load((out / "eval.yaml").read_text())["planners"] == ["bfs"]
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert len(rows) == 1 and rows[0]["planner"] == "bfs"
    # Mark the recorded row (a resumed run must keep it, not plan it again), and record the
    # learned plan as a job that failed on every attempt (a resumed run must try it again).
    # The file is written as eval wrote it before its family column: a resumed run still reads it.
    assert rows[0]["family"] == "folding_chair"
    rows[0]["wall_s"] = "999.0"
    rows.append({**{c: "" for c in COLUMNS}, "task": rows[0]["task"], "planner": "learned", "solved": "0",
                 "found": "0", "status": ERROR, "reason": "WorkerCrashedError: killed"})
    with open(out / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=OLD_COLUMNS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    # Resumed with the learned planner only: it adds its row beside the BFS row already there.
    assert main(["eval", "--resume", str(out), "--planners", "learned"]) == 0
    after = list(csv.DictReader(open(out / "results.csv")))
    assert [(r["planner"], r["wall_s"], r["family"]) for r in after][0] == ("bfs", "999.0", "folding_chair")
    assert after[1]["planner"] == "learned" and after[1]["status"] != ERROR and int(after[1]["reachability_checks"]) > 0
    assert after[1]["family"] == "folding_chair" and len(after) == 2
    summary = (out / "summary.md").read_text()  # both planners compared, per family too
    assert "| learned/bfs |" in summary and "### folding_chair (1 tasks)" in summary


def test_eval_flags_are_checked(tmp_path, capsys):
    assert main(["eval", "--tasks", SMOKE, "--planners", "bfs,astar", "--out", str(tmp_path)]) == 2
    assert "unknown planner(s) ['astar']" in capsys.readouterr().err
    assert main(["eval", "--resume", str(tmp_path / "nowhere")]) == 2
    assert "no such folder" in capsys.readouterr().err
    (tmp_path / "file").write_text("")
    with pytest.raises(SystemExit) as info:  # refused by the flag's type, before any planning
        main(["eval", "--tasks", SMOKE, "--planners", "bfs", "--out", str(tmp_path / "file" / "eval")])
    assert info.value.code == 2
    assert "is a file, not a folder" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["eval", "--workers", "0"])


def test_suite_is_drawn_over_objects_and_reproducible(tmp_path, capsys):
    other = tmp_path / "wide_chair.yaml"
    doc = yaml.safe_load(open("configs/tasks/fold_chair.yaml"))
    doc.setdefault("object", {}).setdefault("dims", {})["seat_width"] = 0.36
    doc["object"]["grasps"] = str(Path("configs/grasps/folding_chair.yaml").resolve())
    other.write_text(yaml.safe_dump(doc))
    args = ["suite", "--n", "6", "--seed", "5", "--objects", f"configs/tasks/fold_chair.yaml,{other}"]
    assert main(args + ["--out", str(tmp_path / "a.yaml")]) == 0
    assert main(args + ["--out", str(tmp_path / "b.yaml")]) == 0
    assert (tmp_path / "a.yaml").read_text() == (tmp_path / "b.yaml").read_text()
    tasks = load_tasks(tmp_path / "a.yaml")
    assert len({t.name for t in tasks}) == 6
    assert [t.scene.object.dims.seat_width for t in tasks] == [0.4, 0.36] * 3  # round the objects in turn
    assert len({t.scene.robot for t in tasks}) == 6 and any(t.start != tasks[0].start for t in tasks)
    capsys.readouterr()
    with pytest.raises(SystemExit) as info:
        main(["suite", "--n", "3", "--seed", "-1", "--out", str(tmp_path / "c.yaml")])
    assert info.value.code == 2 and "argument --seed: must be an integer in [0, " in capsys.readouterr().err
