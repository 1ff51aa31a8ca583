"""Train the learned frontier heuristic with Stable-Baselines3.

Planner experience as supervision, in the spirit of Hauser, Bretl and Latombe's learned
search guidance: BFS solves the training tasks (drawn about several base tasks: object
families), and each solution step becomes a (candidate set, chosen slot) pair on
`foldenv/FoldCandidates-v0`, cloned into a MaskablePPO policy whose network is the shared
candidate scorer (`foldenv.learning.set_policy.SetPolicy`; its policy and value head trained on the
used slots, `cloned_log_probs`). MaskablePPO can then fine-tune the clone on the environment
(`ppo.timesteps`). The config says how much of each.
"""

from __future__ import annotations

import json
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import yaml
from gymnasium.wrappers import TimeLimit
from tqdm import tqdm

from foldenv.envs.candidates import CheckHistory, as_rows
from foldenv.envs.fold_candidates import FoldCandidatesEnv
from foldenv.learning.model_file import check_model_file
from foldenv.learning.model_save import load_algorithm, save_model
from foldenv.model.task import Task, load_task, task_from_dict
from foldenv.planning.plan_task import plan_task
from planners.search import Success
from training.config import TrainConfig
from training.sweep import JobFailure, run_jobs
from training.tasks import draw_tasks, task_document

STEP_COST, GOAL_BONUS = 1.0, 50.0  # the environment's rewards, for the value head's targets


def training_tasks(cfg: TrainConfig) -> list[Task]:
    """The config's training tasks: each spec's n draws about its base task, seeded per spec."""
    out: list[Task] = []
    for k, spec in enumerate(cfg.task_specs):
        base = load_task(spec.base) if spec.base else None
        prefix = "train" if len(cfg.task_specs) == 1 else f"train{k}"
        out += draw_tasks(spec.n, cfg.seed + k, spec.ranges, base=base, prefix=prefix)
    return out


def expert_data(env, task: Task, result, checks: list) -> tuple[list, np.ndarray, np.ndarray]:
    """What one expert search teaches: its plan's (observation, chosen slot, mask) pairs and the
    feature rows and labels of every check it made, each as the search saw it then.

    The checks are replayed in the order made, with a `CheckHistory` of those before: a check's
    row, and a plan step's observation (the candidates of its state, in the search's order,
    at the moment the search checked the step), read the history as the learned planner's
    features will. Depth is the step's index in the plan.
    """

    features = env.context(task)[1]
    steps = {(step.state_before.key(), step.action): depth for depth, step in enumerate(result.plan)}
    pairs: dict[int, tuple] = {}
    history = CheckHistory()
    rows = []
    for state, action, nxt, depth, label in checks:
        step = steps.get((state.key(), action))
        if step is not None and label > 0 and step not in pairs:
            cands, feats = features.describe(state, step, history=history)
            slot = next((i for i, (a, _) in enumerate(cands) if a == action), None)
            if slot is None:
                raise RuntimeError(f"{task.name}: the plan's step {step} ({action.label()}) is not a candidate "
                                   "of its state: the candidates differ from the search's")
            mask = np.zeros(env.max_candidates, bool)
            mask[:len(cands)] = True
            pairs[step] = (env.encode(feats, task), slot, mask)
        rows.append(features.describe(state, depth, [(action, nxt)], history)[1])
        history.record(state, action, label > 0)
    if result.solved and len(pairs) != len(result.plan):
        raise RuntimeError(f"{task.name}: {len(result.plan) - len(pairs)} plan steps are not among the search's checks")
    rows = as_rows(np.concatenate(rows)) if rows else np.zeros((0, env.observation_space.shape[1]), np.float32)
    return [pairs[i] for i in sorted(pairs)] if result.solved else [], rows, \
        np.array([c[4] for c in checks], np.float32)


def expert_task(cfg: TrainConfig, task: Task) -> Task:
    """The task as the expert solves it: bounded by the config's work budget, not the task file's time."""
    return replace(task, budget=replace(task.budget, max_expansions=cfg.expert.max_expansions))


def check_label(edge, outcome) -> float:
    """What a reachability check found: 1 passed to its target, 0.5 a fold that stopped short, 0 refused."""

    if not isinstance(outcome, Success):
        return 0.0
    # The check fills in the robot's joints; a fold that stopped short reached other object values.
    return 1.0 if outcome.state is None or outcome.state.config.key() == edge.nxt.config.key() else 0.5


def expert_plan(job: tuple[dict, float, int]):
    """One expert solution: BFS on a task (a task-file mapping), as a job of training.sweep.

    Returns the plan result and every check the search made, as (state, action, next state,
    depth of state, check_label): the failed checks teach the feasibility head what not to try.
    """

    doc, time_limit, max_checks = job
    checks: list = []
    result = plan_task(task_from_dict(doc, f"task {doc.get('name')}"), "bfs", time_limit=time_limit,
                       max_checks=max_checks,
                       on_check=lambda e, o: checks.append((e.parent, e.action, e.nxt, e.depth - 1, check_label(e, o))))
    return result, checks


def collect_expert(cfg: TrainConfig, tasks: list[Task], log=print, workers: int = 1, address: str | None = None):
    bar = tqdm(total=len(tasks), desc="expert BFS plans", unit="task")
    results = run_jobs(expert_plan, [(task_document(expert_task(cfg, t)), cfg.expert.time_limit, cfg.expert.max_checks)
                                       for t in tasks],
                       workers=workers, address=address, on_done=lambda i, r: bar.update(1))
    bar.close()
    env = FoldCandidatesEnv(tasks, max_candidates=cfg.max_candidates)
    obs, acts, masks, rets = [], [], [], []
    c_rows, c_labels = [], []
    summary = []
    for task, outcome in zip(tasks, results):  # in task order, however the jobs finished
        if isinstance(outcome, JobFailure):
            summary.append({"task": task.name, "status": "error", "reason": outcome.reason})
            continue
        result, checks = outcome
        s = result.stats()
        summary.append({"task": task.name, "status": s["status"], "checks": s["reachability_checks"],
                        "wall_s": s["wall_s"]})
        pairs, rows, labels = expert_data(env, task, result, checks)  # solved or not, its checks teach
        c_rows.append(rows)
        c_labels.append(labels)
        if not result.solved:
            continue
        n = len(pairs)
        for i, (o, a, m) in enumerate(pairs):
            remaining = n - i  # steps to the goal from here, the last one earning the bonus
            g = cfg.ppo.gamma
            ret = -STEP_COST * (1 - g**remaining) / (1 - g) + GOAL_BONUS * g ** (remaining - 1)
            obs.append(o)
            acts.append(a)
            masks.append(m)
            rets.append(ret)
    env.close()
    solved = sum(s["status"] == "solved" for s in summary)
    c_rows = np.concatenate(c_rows) if c_rows else np.zeros((0, env.observation_space.shape[1]), np.float32)
    c_labels = np.concatenate(c_labels) if c_labels else np.zeros(0, np.float32)
    log(f"expert: {solved}/{len(tasks)} training tasks solved by BFS, {len(acts)} (state, action) pairs, "
        f"{len(c_labels)} checks ({int((c_labels == 0).sum())} refused)")
    return (np.array(obs, np.float32), np.array(acts, np.int64), np.array(masks, bool),
            np.array(rets, np.float32), c_rows, c_labels), summary


def make_vec_env(cfg: TrainConfig, tasks: list[Task]):
    from stable_baselines3.common.monitor import Monitor  # torch and SB3 load only where a model is used
    from stable_baselines3.common.vec_env import DummyVecEnv  # torch and SB3 load only where a model is used


    def make(i):
        def thunk():
            env = FoldCandidatesEnv(tasks, max_candidates=cfg.max_candidates)
            return Monitor(TimeLimit(env, cfg.ppo.max_episode_steps))
        return thunk

    venv = DummyVecEnv([make(i) for i in range(max(1, cfg.ppo.n_envs))])
    venv.seed(cfg.seed)
    return venv


def cloned_log_probs(policy, obs, acts, masks):
    """(values, log pi(act | obs)) from the SetPolicy's own modules, on any number of slots.

    SB3's `evaluate_actions` reads all `max_candidates` slots; past the largest candidate set
    every slot is padding, and the shared scorer gives the same answer without them.
    """
    import torch  # torch loads only where a model is used

    scores, context = policy.mlp_extractor(policy.extract_features(obs))
    logits = torch.where(torch.as_tensor(masks), scores, torch.full_like(scores, -1e8))
    log_prob = torch.log_softmax(logits, -1).gather(1, acts[:, None])[:, 0]
    return policy.value_net(context), log_prob


def behaviour_clone(model, data, cfg: TrainConfig, writer=None) -> float:
    import torch  # torch loads only where a model is used
    import torch.nn.functional as F  # torch loads only where a model is used

    obs, acts, masks, rets, c_rows, c_labels = data
    if len(acts) == 0:
        raise RuntimeError("no expert data: BFS solved none of the training tasks (raise expert.max_checks?)")
    policy = model.policy
    opt = torch.optim.Adam(policy.parameters(), lr=cfg.bc.learning_rate)
    rng = np.random.default_rng(cfg.seed)
    width = int(np.flatnonzero(masks.any(0)).max()) + 1
    obs, masks = obs[:, :width], masks[:, :width]
    obs_t, acts_t, rets_t = torch.as_tensor(obs), torch.as_tensor(acts), torch.as_tensor(rets)
    scorer = policy.mlp_extractor
    # The feasibility head (when the policy has one) learns from every expert check, a batch of
    # checks beside each batch of plan steps.
    feasible = getattr(scorer, "feasible", None) is not None and len(c_labels) > 0 and cfg.bc.check_weight > 0
    c_rows_t, c_labels_t = torch.as_tensor(c_rows), torch.as_tensor(c_labels)
    policy.set_training_mode(True)
    loss = l_check = float("nan")
    bar = tqdm(range(cfg.bc.epochs), desc="behaviour cloning", unit="epoch")
    for epoch in bar:
        order = rng.permutation(len(acts))
        for b in range(0, len(order), cfg.bc.batch_size):
            idx = order[b:b + cfg.bc.batch_size]
            values, log_prob = cloned_log_probs(policy, obs_t[idx], acts_t[idx], masks[idx])
            l_pi = -log_prob.mean()
            l_v = F.mse_loss(values.flatten(), rets_t[idx])
            total = l_pi + cfg.bc.vf_coef * l_v
            if feasible:
                ci = torch.as_tensor(rng.integers(len(c_labels), size=cfg.bc.check_batch_size))
                l_c = F.binary_cross_entropy_with_logits(scorer.feasibility_logits(c_rows_t[ci]), c_labels_t[ci])
                total = total + cfg.bc.check_weight * l_c
                l_check = l_c.item()
            opt.zero_grad()
            total.backward()
            opt.step()
            loss = l_pi.item()
        with torch.no_grad():
            _, lp = cloned_log_probs(policy, obs_t, acts_t, masks)
            acc = float((lp > np.log(0.5)).float().mean())
        bar.set_postfix(nll=f"{loss:.3f}", p_gt_half=f"{acc:.2f}", **({"check_bce": f"{l_check:.3f}"} if feasible else {}))
        if writer is not None:
            writer.add_scalar("bc/nll", loss, epoch)
            if feasible:
                writer.add_scalar("bc/check_bce", l_check, epoch)
            writer.add_scalar("bc/frac_expert_prob_over_half", acc, epoch)
    return loss


class _TqdmCallback:
    """A progress bar for model.learn (SB3's own needs `rich`)."""

    def __new__(cls, total: int):
        from stable_baselines3.common.callbacks import BaseCallback  # torch and SB3 load only where a model is used

        class Bar(BaseCallback):
            def _on_training_start(self):
                self.bar = tqdm(total=total, desc="MaskablePPO", unit="step")

            def _on_step(self) -> bool:
                self.bar.update(self.training_env.num_envs)
                return True

            def _on_training_end(self):
                self.bar.close()

        return Bar()


class _CheckpointCallback:
    """Every `every` calls, the model as `{prefix}_{timesteps}_steps.safetensors` (SB3's own
    CheckpointCallback writes pickled zips, which foldenv does not load)."""

    def __new__(cls, every: int, folder: Path, prefix: str, training_config: dict):
        from stable_baselines3.common.callbacks import BaseCallback  # SB3 loads only where a model is trained

        class Checkpoint(BaseCallback):
            def _on_step(self) -> bool:
                if self.n_calls % every == 0:
                    save_model(self.model, folder / f"{prefix}_{self.num_timesteps}_steps.safetensors", training_config)
                return True

        return Checkpoint()


def train(cfg: TrainConfig, resume: str | None = None, log=print, workers: int = 1,
          address: str | None = None) -> Path:
    """Train per `cfg`; returns the final model's path (a config.yaml is written beside it).

    Models and checkpoints are written, and `resume` read, in foldenv's data-only format
    (`foldenv.learning.model_file`): a pickled SB3 zip given as `resume` is refused before anything runs.

    The expert solutions are planned `workers` at a time (Ray tasks when more than one, or on
    the cluster at `address`); the data is assembled in task order, so the model is the same.
    """
    import torch  # torch loads only where a model is used
    from sb3_contrib import MaskablePPO  # torch and SB3 load only where a model is used
    from torch.utils.tensorboard import SummaryWriter  # torch loads only where a model is used

    if resume:
        check_model_file(resume)  # before any file is written: not found, an SB3 zip or a pickle is refused
    t0 = time.monotonic()
    torch.manual_seed(cfg.seed)
    torch.set_num_threads(1)  # small batches on a shared 2-core machine: a second thread only contends
    out = Path(cfg.out)
    (out / "checkpoints").mkdir(parents=True, exist_ok=True)
    (out / "config.yaml").write_text(yaml.safe_dump(cfg.to_dict(), sort_keys=False))
    from foldenv.learning.set_policy import SetPolicy  # imports torch: only where a model is loaded

    tasks = training_tasks(cfg)
    venv = make_vec_env(cfg, tasks)
    ppo_kw = dict(n_steps=cfg.ppo.n_steps, batch_size=cfg.ppo.batch_size, n_epochs=cfg.ppo.n_epochs,
                  learning_rate=cfg.ppo.learning_rate, gamma=cfg.ppo.gamma, ent_coef=cfg.ppo.ent_coef)
    if resume:
        if not Path(resume).is_file():
            raise FileNotFoundError(f"checkpoint not found: {resume}")
        model = load_algorithm(resume, venv, tensorboard_log=str(out / "tb"))
        log(f"resumed from {resume} at {model.num_timesteps} timesteps")
    else:
        model = MaskablePPO(SetPolicy, venv, seed=cfg.seed, device="cpu", verbose=0,
                            policy_kwargs=dict(net_arch=list(cfg.net_arch), feasibility=cfg.feasibility),
                            tensorboard_log=str(out / "tb"), **ppo_kw)
        data, summary = collect_expert(cfg, tasks, log, workers, address)
        (out / "expert.json").write_text(json.dumps(summary, indent=1))
        writer = SummaryWriter(str(out / "tb" / "bc"))
        behaviour_clone(model, data, cfg, writer)
        writer.close()
        save_model(model, out / "checkpoints" / "bc.safetensors", cfg.to_dict())
    if cfg.ppo.timesteps > 0:
        callbacks = [_CheckpointCallback(max(1, cfg.checkpoint_every // max(1, cfg.ppo.n_envs)),
                                         out / "checkpoints", "ppo", cfg.to_dict()),
                     _TqdmCallback(cfg.ppo.timesteps)]
        model.learn(cfg.ppo.timesteps, callback=callbacks, reset_num_timesteps=not resume, tb_log_name="ppo")
    path = save_model(model, out / "model.safetensors", cfg.to_dict())
    venv.close()
    log(f"trained in {time.monotonic() - t0:.0f} s: {path} (config beside it: {out / 'config.yaml'})")
    return path
