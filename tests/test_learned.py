"""Learned frontier ordering: the policy-ordered search, training from configs, evaluation."""

import csv
import json
import math

import pytest

from foldenv.cli import main
from foldenv.config import load_task
from foldenv.grasps import ConfigError
from foldenv.heuristic import DEFAULT_MODEL
from foldenv.planning import plan_task
from planners.learned import policy_frontier
from planners.search import Failure, FifoFrontier, Success, search
from training.config import load_train_config


class Chain:
    """A start, a goal 4 steps down a corridor, and many side branches at every node."""

    def __init__(self, branches=6, length=4):
        self.branches, self.length = branches, length

    def start(self):
        return (0, 0)

    def is_goal(self, s):
        return s == (self.length, 0)

    def key(self, s):
        return s

    def candidates(self, s):
        depth, side = s
        if side:
            return []
        return [("fwd", (depth + 1, 0))] + [(f"side{b}", (depth + 1, b + 1)) for b in range(self.branches)]

    def reachable(self, s, a, n):
        return Success(path=(s, n)) if n[0] <= self.length else Failure("off the end", "ik")


def test_good_policy_needs_fewer_checks_than_bfs():
    p = Chain()
    bfs = search(p, FifoFrontier())
    good = search(p, policy_frontier(lambda s, a: math.log(0.9 if a == "fwd" else 0.1 / 6), p.key))
    assert bfs.solved and good.solved
    assert good.stats.reachability_checks == 4 < bfs.stats.reachability_checks


def test_adversarial_policy_still_complete():
    p = Chain()
    bad = search(p, policy_frontier(lambda s, a: math.log(1e-6 if a == "fwd" else 0.5), p.key))
    assert bad.solved and len(bad.plan) == 4


def test_train_config_errors_name_the_field(tmp_path):
    f = tmp_path / "t.yaml"
    f.write_text("bc: {epochz: 3}\n")
    with pytest.raises(ConfigError, match="epochz"):
        load_train_config(f)
    f.write_text("tasks: {ranges: {seat_hieght: [0.4, 0.5]}}\n")
    with pytest.raises(ConfigError, match="seat_hieght"):
        load_train_config(f)
    with pytest.raises(ConfigError, match="not found"):
        load_train_config(tmp_path / "missing.yaml")


@pytest.fixture(scope="module")
def tiny_model(tmp_path_factory):
    out = tmp_path_factory.mktemp("train")
    assert main(["train", "--config", "configs/train/tiny.yaml", "--out", str(out)]) == 0
    assert (out / "config.yaml").is_file() and (out / "checkpoints").is_dir()
    return out / "model.zip"


def _weights(path):
    from sb3_contrib import MaskablePPO

    model = MaskablePPO.load(str(path), device="cpu")
    return model.num_timesteps, {k: v.clone() for k, v in model.policy.state_dict().items()}


def _same(a: dict, b: dict) -> bool:
    import torch

    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.slow
def test_tiny_training_then_resume(tiny_model, tmp_path):
    ckpts = sorted((tiny_model.parent / "checkpoints").glob("ppo_*_steps.zip"), key=lambda p: int(p.stem.split("_")[1]))
    ckpt = ckpts[0]  # the first PPO checkpoint, so resuming continues from a state the final model left
    start_steps, start_w = _weights(ckpt)
    cfg = tmp_path / "no_ppo.yaml"
    cfg.write_text(open("configs/train/tiny.yaml").read().replace("timesteps: 128", "timesteps: 0"))
    # Resumed with no more training, the model is the checkpoint itself: it was loaded, not re-made.
    assert main(["train", "--config", str(cfg), "--resume", str(ckpt), "--out", str(tmp_path / "a")]) == 0
    steps, w = _weights(tmp_path / "a" / "model.zip")
    assert steps == start_steps > 0 and _same(w, start_w)
    # Resumed with PPO, it goes on counting from the checkpoint and its weights move on.
    assert main(["train", "--config", "configs/train/tiny.yaml", "--resume", str(ckpt), "--out", str(tmp_path / "b")]) == 0
    steps, w = _weights(tmp_path / "b" / "model.zip")
    assert steps == start_steps + 128 and not _same(w, start_w)


@pytest.mark.slow
def test_tiny_training_is_deterministic(tiny_model, tmp_path):
    # Expert solves are bounded by work (expert.max_checks), not time: the same seed gives the same model.
    assert main(["train", "--config", "configs/train/tiny.yaml", "--out", str(tmp_path)]) == 0
    first, again = _weights(tiny_model), _weights(tmp_path / "model.zip")
    assert first[0] == again[0] and _same(first[1], again[1])
    status = lambda d: [(t["task"], t["status"]) for t in json.loads((d / "expert.json").read_text())]
    assert status(tiny_model.parent) == status(tmp_path) and ("train_1_000", "solved") in status(tmp_path)


@pytest.mark.slow
def test_one_task_evaluation(tiny_model, tmp_path):
    code = main(["eval", "--tasks", "configs/eval/smoke.yaml", "--model", str(tiny_model), "--out", str(tmp_path)])
    rows = list(csv.DictReader(open(tmp_path / "results.csv")))
    assert [r["planner"] for r in rows] == ["bfs", "hand", "learned"]  # the default config's
    assert list(rows[0]) == ["task", "family", "planner", "solved", "found", "valid", "steps", "reachability_checks",
                             "ik_solves", "collision_checks", "wall_s", "status", "reason"]
    # Every planner solves the smoke task (the guided searches are complete) with plans that
    # validate, so eval exits 0.
    assert code == 0 and [r["solved"] for r in rows] == ["1"] * 3 and [r["valid"] for r in rows] == ["1"] * 3
    assert all(int(r["steps"]) > 0 for r in rows)
    assert "learned/bfs" in (tmp_path / "summary.md").read_text()
    assert (tmp_path / "checks.png").stat().st_size > 5000
    # And the learned planner's plan of it, with this model, passes the validator.
    from foldenv.config import load_tasks
    from foldenv.plan_io import plan_document
    from foldenv.validate import validate_plan

    result = plan_task(load_tasks("configs/eval/smoke.yaml")[0], "learned", model=str(tiny_model))
    assert result.solved and validate_plan(plan_document(result)) == []


@pytest.mark.slow
@pytest.mark.skipif(not DEFAULT_MODEL.is_file(), reason="no shipped model")
def test_shipped_model_needs_fewer_checks_on_the_default_task(default_plan):
    bfs = default_plan
    learned = plan_task(default_plan.task, "learned")
    assert bfs.solved and learned.solved
    # The model retrained for the full fold: 122 learned vs 1465 BFS checks when it was shipped.
    assert learned.stats()["reachability_checks"] * 3 <= bfs.stats()["reachability_checks"]


def test_missing_model_is_a_clear_error(capsys):
    assert main(["plan", "--planner", "learned", "--model", "/nonexistent.zip", "--no-render"]) == 2
    assert "model not found" in capsys.readouterr().err


def test_policy_heuristic_cache_key_is_what_the_network_sees(tmp_path):
    from sb3_contrib import MaskablePPO

    from foldenv.envs.fold_chair import FoldChairEnv
    from foldenv.heuristic import PolicyHeuristic
    from foldenv.stance import WorldState

    task = load_task()
    env = FoldChairEnv(task, mask="legal", cache=False)
    MaskablePPO("MlpPolicy", env, seed=0, policy_kwargs={"net_arch": [16]}).save(tmp_path / "m.zip")
    env.close()
    h = PolicyHeuristic(task, tmp_path / "m.zip")
    start = h.env.graph.start()
    moved = WorldState(start.config, tuple(q + 0.5 for q in start.robot_q))  # same configuration, other arms
    a, b = h.distribution(start), h.distribution(moved)
    assert h.evaluations == 2 and not (a == b).all()  # the network sees the arms: two answers
    assert (h.distribution(start) == a).all() and h.evaluations == 2  # cached
    h.close()
