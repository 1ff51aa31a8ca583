"""Hostile and careless input (issue 23): a doctored plan, flags out of range, folders that are not
a run's, a grasp list for another object, flags that would be ignored, defaults found from any folder.

Each is a one-line error naming the file (or flag) and the field, exit 2; or a documented bounded behaviour.
"""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest

from foldenv.cli.common import RUN_MARKER, clear_outputs
from foldenv.cli.main import build_parser, main
from foldenv.core.assets import CONFIG_DIR, DATA_ROOT
from foldenv.core.loader import ConfigError
from foldenv.core.plan import grasps_sha256, text_sha256
from foldenv.model.embedded_task import plan_source
from foldenv.model.task import DEFAULT_TASK, load_task

OLD_PLAN = Path(__file__).parent / "data" / "plan_7c15d1f.json.gz"


def last_line(capsys) -> tuple[str, str]:
    out = capsys.readouterr()
    return out.out, out.err.strip()


# 1. The task embedded in a plan is checked against the file it was planned from -----------------
@pytest.fixture
def sourced_plan(tmp_path) -> Path:
    """The default task's plan (written at 7c15d1f), with the source block today's `foldenv plan` writes."""
    doc = json.loads(gzip.decompress(OLD_PLAN.read_bytes()).decode().replace("/work/main/", f"{DATA_ROOT}/"))
    doc["source"] = {"task_file": str(DEFAULT_TASK.resolve()), "task_sha256": text_sha256(DEFAULT_TASK.read_bytes()),
                     "grasps_sha256": grasps_sha256(doc["grasps"])}
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(doc))
    return path


def cut_to_five_steps(plan: Path) -> Path:
    """The plan cut to 5 steps, its embedded goal rewritten to where they end."""
    doc = json.loads(plan.read_text())
    doc["steps"] = doc["steps"][:5]
    doc["task"]["goal"] = dict(zip(doc["object_joints"], doc["steps"][-1]["object_waypoints"][-1]))
    path = plan.with_name("cut.json")
    path.write_text(json.dumps(doc))
    return path


def test_the_untouched_plan_passes_its_source_check_and_prints_its_goal(sourced_plan, capsys):
    assert plan_source(json.loads(sourced_plan.read_text()), str(sourced_plan)) == ""
    assert main(["validate", str(sourced_plan)]) == 0
    out, _ = last_line(capsys)
    assert "goal judged against" in out and "rear_leg_hinge +2.3344, seat_hinge +1.8308" in out, out


@pytest.mark.parametrize("command", ["validate", "execute"])
def test_a_cut_plan_with_its_goal_rewritten_is_refused(sourced_plan, tmp_path, capsys, command):
    cut = cut_to_five_steps(sourced_plan)
    argv = ["validate", str(cut)] if command == "validate" else ["execute", "--plan", str(cut), "--out", str(tmp_path / "x")]
    assert main(argv) == 2
    _, err = last_line(capsys)
    assert "\n" not in err and err.startswith(f"foldenv {command}: error: {cut}: task.goal "), err
    assert str(DEFAULT_TASK.resolve()) in err and "the plan was edited" in err and "--trust-plan" in err, err
    assert not (tmp_path / "x" / "results.csv").exists()


def test_trust_plan_judges_the_embedded_task_and_says_which_goal(sourced_plan, capsys):
    cut = cut_to_five_steps(sourced_plan)
    assert main(["validate", str(cut), "--trust-plan"]) == 0
    out, _ = last_line(capsys)
    assert "goal judged against" in out and "rear_leg_hinge +0.0000, seat_hinge +1.0000" in out, out


def test_an_edited_grasp_list_and_a_changed_task_file_are_refused(sourced_plan, tmp_path):
    doc = json.loads(sourced_plan.read_text())
    doc["grasps"][0]["xyz"][0] += 0.01
    with pytest.raises(ConfigError, match=r"grasps: the embedded grasp list's sha256 is not the one recorded"):
        plan_source(doc, "p.json")
    # The plan's task file edited since: its goal differs, and the message says the file changed.
    task = tmp_path / "task.yaml"
    task.write_text(DEFAULT_TASK.read_text().replace("goal: folded", "goal: {seat_hinge: 1.0}"))
    doc = json.loads(sourced_plan.read_text())
    doc["source"]["task_file"] = str(task)
    with pytest.raises(ConfigError, match=r"task.goal .* the file changed since it was planned") as err:
        plan_source(doc, "p.json")
    assert "\n" not in str(err.value) and str(task) in str(err.value)


def test_an_observed_start_is_not_compared_with_the_files(sourced_plan):
    """`foldenv plan --observe` plans from an estimated start: the plan says so, and only that may differ."""
    doc = json.loads(sourced_plan.read_text())
    doc["task"]["start"] = {"rear_leg_hinge": 0.01, "seat_hinge": -0.02}
    with pytest.raises(ConfigError, match=r"task.start "):
        plan_source(doc, "p.json")
    doc["source"]["start"] = "observed"
    assert plan_source(doc, "p.json") == ""


def test_an_old_plan_without_a_source_loads_with_a_note(sourced_plan):
    doc = json.loads(sourced_plan.read_text())
    del doc["source"]
    assert plan_source(doc, "p.json").startswith("note: p.json records no task source")
    doc["source"] = {"task_file": "/nowhere/task.yaml", "task_sha256": "0" * 64}
    assert "is not here: judged against its embedded task" in plan_source(doc, "p.json")


@pytest.mark.slow
def test_a_plan_records_its_task_file_and_hashes(default_plan):
    from foldenv.planning.plan_io import plan_document

    doc = plan_document(default_plan)
    assert doc["source"] == {"task_file": str(DEFAULT_TASK.resolve()), "task_sha256": text_sha256(DEFAULT_TASK.read_bytes()),
                             "grasps_sha256": grasps_sha256(doc["grasps"])}
    assert plan_source(doc) == ""


# 2. Noise flags are bounded ----------------------------------------------------------------
@pytest.mark.parametrize("argv, flag, what", [
    (["observe", "--noise-deg", "1e308"], "--noise-deg", "must be a number of degrees in [0, 30], got '1e308'"),
    (["observe", "--noise-deg", "-1"], "--noise-deg", "in [0, 30], got '-1'"),
    (["observe", "--noise-mm", "1e9"], "--noise-mm", "must be a number of mm in [0, 50], got '1e9'"),
    (["observe", "--noise-mm", "nan"], "--noise-mm", "got 'nan'"),
    (["execute", "--noise-deg", "1e308"], "--noise-deg", "in [0, 30], got '1e308'"),
    # 5./6. --out that would clear the current folder
    (["plan", "--out", ""], "--out", "'' is the current folder or above it"),
    (["plan", "--out", "."], "--out", "'.' is the current folder or above it"),
    (["execute", "--out", ""], "--out", "is the current folder or above it"),
    (["eval", "--out", ".."], "--out", "is the current folder or above it"),
])
def test_flags_out_of_range_are_usage_errors(capsys, argv, flag, what):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert f"argument {flag}: " in err and what in err, err


# 3. eval --resume only into an eval run's folder ----------------------------------------------
def test_eval_resume_into_a_folder_that_is_no_eval_run_is_refused(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    assert main(["eval", "--resume", str(tmp_path)]) == 2
    _, err = last_line(capsys)
    assert err == f"foldenv eval: error: --resume {tmp_path}: not an eval run folder (no eval.yaml); give the --out " \
                  "of an earlier `foldenv eval`", err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


# 4. A grasp file for another object ------------------------------------------------------------
def test_a_grasp_file_for_another_object_is_refused_naming_both_files(tmp_path):
    grasps = tmp_path / "grasps.yaml"
    grasps.write_text((CONFIG_DIR / "grasps" / "folding_chair.yaml").read_text()
                      .replace("object: folding_chair", "object: chest_of_drawers"))
    task = tmp_path / "task.yaml"
    task.write_text(f"object: {{grasps: {grasps}}}\n")
    with pytest.raises(ConfigError) as err:
        load_task(task)
    msg = str(err.value)
    assert msg == (f"{grasps}: object: 'chest_of_drawers' is not the object of {task} (object.grasps) "
                   "('folding_chair'): a grasp list for another object"), msg
    # The name before " (" is the object's, the rest a note; the task's own name is accepted too.
    grasps.write_text(grasps.read_text().replace("object: chest_of_drawers", "object: folding_chair (my note)"))
    assert load_task(task).name == "task"
    grasps.write_text(grasps.read_text().replace("object: folding_chair (my note)", "object: mine"))
    task.write_text(f"name: mine\nobject: {{grasps: {grasps}}}\n")
    assert load_task(task).name == "mine"


# 5. --model with a planner that reads none ------------------------------------------------------
@pytest.mark.parametrize("argv, what", [
    (["plan", "--planner", "bfs", "--model", "m.safetensors"],
     "--model m.safetensors: only --planner learned reads a model, not --planner bfs"),
    (["plan", "--model", "m.safetensors"], "not --planner bfs"),
    (["plan", "--planner", "hand", "--model", "m.safetensors"], "not --planner hand"),
    (["eval", "--planners", "bfs,hand", "--model", "m.safetensors"],
     "--model m.safetensors: only the learned planner reads a model, and the planners are bfs,hand"),
])
def test_model_with_a_planner_that_reads_none_is_an_error(tmp_path, capsys, argv, what):
    assert main([*argv, "--out", str(tmp_path / "out")]) == 2
    _, err = last_line(capsys)
    assert "\n" not in err and what in err, err
    assert not (tmp_path / "out").exists()


# 6. Outputs are cleared only in a run's folder ------------------------------------------------
def test_a_folder_that_is_not_a_runs_keeps_its_files(tmp_path, capsys):
    (tmp_path / "plan.json").write_text("{}")
    (tmp_path / "notes.txt").write_text("mine")
    assert main(["plan", "--out", str(tmp_path)]) == 2
    _, err = last_line(capsys)
    assert f"--out {tmp_path}: not a foldenv run folder (it holds notes.txt and more, no {RUN_MARKER})" in err, err
    assert "delete its plan.json" in err and "\n" not in err
    assert (tmp_path / "plan.json").read_text() == "{}"


def test_a_runs_folder_is_cleared_and_marked(tmp_path):
    old = tmp_path / "old"  # written before the marker: nothing but outputs
    old.mkdir()
    (old / "plan.json").write_text("{}")
    (old / "plan.gif").write_text("")
    clear_outputs(old, ("plan.json", "plan.gif"))
    assert sorted(p.name for p in old.iterdir()) == [RUN_MARKER]
    (old / "plan.json").write_text("{}")
    (old / "notes.txt").write_text("added by hand in a run folder")
    clear_outputs(old, ("plan.json",))  # marked: a run's
    assert sorted(p.name for p in old.iterdir()) == [RUN_MARKER, "notes.txt"]


# 7. Defaults are the package's files, found from any folder --------------------------------------
def test_eval_train_and_suite_defaults_are_package_data(tmp_path, monkeypatch):
    from training.config import load_train_config
    from training.evaluate import load_eval_config
    from training.suite import load_suite_specs

    monkeypatch.chdir(tmp_path)
    sub = build_parser()._subparsers._group_actions[0].choices
    for command, name in (("eval", "eval/default.yaml"), ("train", "train/default.yaml")):
        default = sub[command].get_default("config")
        assert default == str(CONFIG_DIR / name) and default in sub[command].format_help().replace("\n", "")
    assert str(CONFIG_DIR / "eval" / "suites.yaml") in " ".join(sub["suite"].format_help().split())
    assert Path(load_eval_config(sub["eval"].get_default("config")).tasks).is_file()
    assert all(Path(s.base).is_file() for s in load_train_config(sub["train"].get_default("config")).task_specs)
    specs = load_suite_specs(CONFIG_DIR / "eval" / "suites.yaml")
    assert all(Path(o).is_file() for s in specs.suites.values() for o in s.objects)
