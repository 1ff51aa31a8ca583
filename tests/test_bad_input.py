"""Bad input everywhere else: train and eval configs, command-line flags, environment options.

Each is a one-line error naming the file (or flag) and the field; the CLI exits 2.
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace

import gymnasium as gym
import pytest
from conftest import one_line_error, write

import foldenv  # noqa: F401  registers the environment
from foldenv.cli.main import main
from foldenv.core.assets import REPO_ROOT
from foldenv.core.loader import ConfigError
from foldenv.model.task import load_task
from training.config import load_train_config
from training.evaluate import load_eval_config


@pytest.mark.parametrize("text, field, what", [
    ("bc: {epochz: 3}\n", "bc.epochz", "unknown field; known: batch_size, check_batch_size, check_weight, epochs, learning_rate, vf_coef"),
    ("tasks: {ranges: {seat_hieght: [0.4, 0.5]}}\n", "tasks.ranges.seat_hieght", "unknown field; known: base_dx"),
    ("seed: -1\n", "seed", "must be >= 0, got -1"),
    ("seed: 0.5\n", "seed", "must be an integer, got 0.5"),
    ("net_arch: [64, 6.5]\n", "net_arch[1]", "must be an integer, got 6.5"),
    ("net_arch: []\n", "net_arch", "must have at least 1 item(s)"),
    ("feasibility: 'yes'\n", "feasibility", "must be true or false"),
    ("bc: {check_weight: -1}\n", "bc.check_weight", "must be >= 0, got -1"),
    ("expert: {time_limit: 0}\n", "expert.time_limit", "must be > 0, got 0"),
    ("bc: {epochs: '300'}\n", "bc.epochs", "must be an integer, got '300'"),
    ("bc: {learning_rate: .nan}\n", "bc.learning_rate", "must be a finite number, got nan"),
    ("ppo: {gamma: 1.5}\n", "ppo.gamma", "must be <= 1, got 1.5"),
    ("ppo: {timesteps: -1}\n", "ppo.timesteps", "must be >= 0, got -1"),
    ("tasks: {n: 0}\n", "tasks.n", "must be > 0, got 0"),
    ("tasks: {ranges: {torso: [0.2, 0.1]}}\n", "tasks.ranges.torso", "must be [low, high] with low <= high"),
    ("tasks: {ranges: {torso: [low, 0.1]}}\n", "tasks.ranges.torso[0]", "must be a number, got 'low'"),
    ("tasks: {ranges: {problems: [[unfolded, true]]}}\n", "tasks.ranges.problems[0][1]",
     "must be a configuration name or a map of joint name to value, got True"),
    ("out: 5\n", "out", "must be a string, got 5"),
    ("bc: 3\n", "bc", "must be a mapping, got 3"),
])
def test_train_config_errors(tmp_path, text, field, what):
    path = write(tmp_path, text)
    msg = one_line_error(load_train_config, path)
    assert msg.startswith(f"{path}: {field}: ") and what in msg, msg


@pytest.mark.parametrize("text, field, what", [
    ("max_tasks: all\n", "max_tasks", "must be an integer, got 'all'"),
    ("max_tasks: 0\n", "max_tasks", "must be > 0, got 0"),
    ("planners: [bfs, dfs]\n", "planners", "unknown planner(s) ['dfs']; choose from bfs, hand, learned"),
    ("planners: []\n", "planners", "must have at least 1 item(s)"),
    ("time_limit: 0\n", "time_limit", "must be > 0, got 0"),
    ("time_limit: -1\n", "time_limit", "must be > 0, got -1"),
    ("max_checks: 0\n", "max_checks", "must be > 0, got 0"),
    ("colour: 1\n", "colour", "unknown field; known: max_checks, max_tasks, model, out, planners, tasks, time_limit, workers"),
])
def test_eval_config_errors(tmp_path, text, field, what):
    path = write(tmp_path, text)
    msg = one_line_error(load_eval_config, path)
    assert msg.startswith(f"{path}: {field}: ") and what in msg, msg


def test_eval_config_yaml_syntax_error(tmp_path):
    path = write(tmp_path, "tasks: configs/eval/heldout.yaml\nplanners: [bfs\n")
    assert one_line_error(load_eval_config, path).startswith(f"{path}: not valid YAML at line 3")
    assert load_eval_config(write(tmp_path, "", "empty.yaml")).planners == ("bfs", "hand", "learned")


# The command line --------------------------------------------------------------------
@pytest.mark.parametrize("argv, flag, what", [
    (["plan", "--seed", "-1"], "--seed", "must be an integer in [0, 4294967295], got '-1'"),
    (["eval", "--max-checks", "0"], "--max-checks", "must be an integer > 0, got '0'"),
    (["plan", "--seed", "1.5"], "--seed", "must be an integer >= 0, got '1.5'"),
    (["plan", "--time-limit", "nan"], "--time-limit", "must be a finite number of seconds > 0, got 'nan'"),
    (["plan", "--time-limit", "0"], "--time-limit", "must be a finite number of seconds > 0, got '0'"),
    (["plan", "--time-limit", "-3"], "--time-limit", "> 0, got '-3'"),
    (["plan", "--out", "{file}/plan"], "--out", "{file} is a file, not a folder"),
    (["plan", "--out", "{file}"], "--out", "is a file, not a folder"),
    (["eval", "--out", "{file}/x"], "--out", "{file} is a file, not a folder"),
    (["train", "--out", "{file}"], "--out", "is a file, not a folder"),
    (["play", "--seed", "-1"], "--seed", "got '-1'"),
    (["play", "--record", "{file}/out.gif"], "--record", "{file} is a file, not a folder"),
    (["play", "--cache", "{file}/cache.jsonl"], "--cache", "{file} is a file, not a folder"),
    (["play", "--cache", "{dir}"], "--cache", "is a folder; give a file name"),
    (["play", "--max-steps", "0"], "--max-steps", "must be an integer > 0, got '0'"),
    (["observe", "--seed", "-1"], "--seed", "got '-1'"),
])
def test_bad_flags_are_usage_errors(tmp_path, capsys, argv, flag, what):
    file = tmp_path / "a_file"
    file.write_text("x")
    argv = [a.format(file=file, dir=tmp_path) for a in argv]
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert f"argument {flag}: " in err and what.format(file=file) in err, err


@pytest.mark.parametrize("command, text, what", [
    ("plan", "planner: {fold_step: 0}\n", "planner.fold_step: must be > 0, got 0"),
    ("plan", "object: {named: [1, 2]}\n", "object.named: must be a mapping, got [1, 2]"),
    ("plan", "start: folded\n", "start equals goal"),
    ("play", "planner: {seed: -1}\n", "planner.seed: must be >= 0, got -1"),
    ("eval", "max_tasks: all\n", "max_tasks: must be an integer, got 'all'"),
    ("eval", "tasks: [\n", "not valid YAML at line 2"),
    ("train", "ppo: {n_steps: 1.5}\n", "ppo.n_steps: must be an integer, got 1.5"),
])
def test_bad_files_exit_2_with_one_line(tmp_path, capsys, command, text, what):
    path = write(tmp_path, text)
    flag = "--task" if command in ("plan", "play") else "--config"
    assert main([command, flag, str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"foldenv {command}: error: {path}: {what}") and "\n" not in err, err


def test_no_library_banner_on_any_output():
    """pybullet's 'pybullet build time' banner reaches neither stdout nor stderr."""
    for args in (["-m", "foldenv.cli", "--help"], ["-c", "import foldenv.sim.world, foldenv.execution.perception"]):
        out = subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=REPO_ROOT, timeout=120)
        assert out.returncode == 0, out.stderr
        assert "pybullet build time" not in out.stdout + out.stderr, (args, out.stdout[:200], out.stderr[:200])
    assert "usage: foldenv" in subprocess.run([sys.executable, "-m", "foldenv.cli", "--help"], capture_output=True,
                                              text=True, cwd=REPO_ROOT, timeout=120).stdout


# The environment's options -----------------------------------------------------------
@pytest.mark.parametrize("kwargs, what", [
    ({"start_steps": -1}, "FoldChairEnv: start_steps: must be >= 0, got -1"),
    ({"goal_steps": 1.5}, "FoldChairEnv: goal_steps: must be an integer, got 1.5"),
    ({"base_jitter": [0.01, 0.01]}, "FoldChairEnv: base_jitter[2]: required"),
    ({"base_jitter": [0.01, 0.01, "x"]}, "FoldChairEnv: base_jitter[2]: must be a number, got 'x'"),
    ({"chair_variants": [{"legs": 4}]}, "FoldChairEnv: chair_variants[0].legs: unknown field"),
    ({"chair_variants": [{"seat_height": 0.75}]}, "FoldChairEnv: chair_variants[0]: invalid chair dimensions"),
])
def test_bad_environment_options(kwargs, what):
    with pytest.raises(ConfigError) as info:
        gym.make("foldenv/FoldChair-v0", **kwargs)
    assert str(info.value).startswith(what), str(info.value)


def test_start_equal_to_goal_is_rejected_by_plan_and_env():
    """One behaviour for both: a task whose start is its goal is an error, not a 0-step plan."""
    task = load_task()
    same = replace(task, goal=task.start)
    with pytest.raises(ConfigError, match="start equals goal"):
        gym.make("foldenv/FoldChair-v0", tasks=[same])
    # The planner's path: a task file is rejected at load (test_bad_files_exit_2_with_one_line).
