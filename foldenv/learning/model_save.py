"""Writing foldenv's data-only model files, resuming training from one, converting an old zip.

The format is foldenv.learning.model_file's; `convert` is the only code in foldenv that
unpickles (a Stable-Baselines3 zip its user names on the command line, `foldenv convert-model`).
"""

from __future__ import annotations

import json
import math
import os
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from gymnasium import spaces

from foldenv.envs.candidates import FEATURES
from foldenv.learning.model_file import (
    ACTIVATIONS,
    ALGO_KEYS,
    ALGO_STATE,
    FORMAT,
    FORMAT_VERSION,
    META_KEY,
    POLICY_KWARGS,
    SUFFIX,
    ModelFileError,
    _loaded,
    _one_line,
    _policy_classes,
    load_model_file,
    pickle_kind,
    policy_kwargs,
    read_model_file,
)


def _version() -> str:

    try:
        return version("foldenv")
    except PackageNotFoundError:
        return "unknown"


def _jsonable(value):
    """Plain JSON of a setting (tuples as lists); a class only by its name."""
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if hasattr(value, "item") and callable(value.item):  # numpy / torch scalars
        return value.item()
    raise TypeError(f"cannot write {type(value).__name__} as a setting")


def _schedule_value(value, name: str):
    """A constant schedule's value (SB3 keeps clip_range and learning_rate as schedules)."""
    if value is None or isinstance(value, (int, float)):
        return value
    try:
        at_start, at_end = float(value(1.0)), float(value(0.0))
    except Exception:
        raise TypeError(f"{name} is not a number or a constant schedule") from None
    if at_start != at_end:
        raise TypeError(f"{name} is a schedule that changes ({at_start} -> {at_end}); this format keeps constants")
    return at_start


def settings_of(model, training_config: dict | None = None, source: str | None = None) -> dict:
    """The JSON settings of a MaskablePPO model (or an SB3 policy with its algorithm's values in `model`)."""
    from torch import nn  # torch and SB3 load only where a model is used

    policy = model.policy
    cls = type(policy).__name__
    if cls not in ("SetPolicy", "MaskableActorCriticPolicy") or type(policy) is not _policy_classes()[cls]:
        raise TypeError(f"policy class {type(policy).__module__}.{cls}: this format holds SetPolicy or "
                        "MaskableActorCriticPolicy")
    kw = dict(getattr(model, "policy_kwargs", {}) or {})
    if set(kw) - POLICY_KWARGS:
        raise TypeError(f"policy_kwargs {sorted(set(kw) - POLICY_KWARGS)}: this format holds only "
                        f"{sorted(POLICY_KWARGS)}")
    if "activation_fn" in kw:
        act = kw["activation_fn"]
        if act.__name__ not in ACTIVATIONS or getattr(nn, act.__name__) is not act:
            raise TypeError(f"activation_fn {act!r}: this format holds only {ACTIVATIONS}")
        kw["activation_fn"] = act.__name__
    import torch  # torch and SB3 load only where a model is used

    if type(policy.optimizer) is not torch.optim.Adam:
        raise TypeError(f"optimizer {type(policy.optimizer).__name__}: this format holds Adam")
    obs, act = model.observation_space, model.action_space

    if not isinstance(obs, spaces.Box) or not isinstance(act, spaces.Discrete):
        raise TypeError(f"spaces {obs} / {act}: this format holds a Box observation and Discrete actions")
    algo = {"class": type(model).__name__}
    for k in ALGO_KEYS:
        attr = "_stats_window_size" if k == "stats_window_size" else k
        if hasattr(model, attr):
            algo[k] = _schedule_value(getattr(model, attr), k)
    for k in ALGO_STATE:
        if hasattr(model, k):
            algo[k.lstrip("_")] = int(getattr(model, k))
    out = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "foldenv_version": _version(),
        "policy": {"class": cls, "kwargs": kw},
        "observation_space": {"type": "Box", "shape": list(obs.shape), "dtype": str(obs.dtype)},
        "action_space": {"type": "Discrete", "n": int(act.n), "start": int(act.start)},
        "features": _feature_set(cls, obs.shape),
        "algorithm": algo,
        "training_config": training_config,
    }
    if source:
        out["source"] = source
    return _jsonable(out)


def _feature_set(cls: str, shape) -> dict:
    if cls == "SetPolicy":
        n = int(shape[1]) - 1
        return {"kind": "candidate set (foldenv.envs.candidates)", "slots": int(shape[0]), "per_candidate": n,
                "names": list(FEATURES) if n == len(FEATURES) else None}
    return {"kind": "FoldChair-v0 observation (foldenv.envs.fold_chair)", "values": int(math.prod(shape))}


def _optimizer_tensors(policy) -> tuple[dict, dict]:
    """Adam's moments as tensors (by parameter name) and its param_groups as JSON."""
    import torch  # torch and SB3 load only where a model is used

    names = [n for n, _ in policy.named_parameters()]
    state = policy.optimizer.state_dict()
    tensors = {}
    for idx, entry in state["state"].items():
        for k, v in entry.items():
            if not isinstance(v, torch.Tensor):
                v = torch.tensor(v)
            tensors[f"optimizer/{names[idx]}/{k}"] = v.detach().cpu().contiguous().clone()
    groups = [{k: (list(v) if isinstance(v, tuple) else v) for k, v in g.items()} for g in state["param_groups"]]
    for g in groups:
        g["params"] = [names[i] for i in g["params"]]
    return tensors, {"class": "Adam", "param_groups": _jsonable(groups)}


def save_model(model, path: str | Path, training_config: dict | None = None, optimizer: bool = True,
               source: str | None = None) -> Path:
    """Write a MaskablePPO model in the data-only format (with Adam's state when `optimizer`)."""
    import torch  # torch and SB3 load only where a model is used
    from safetensors.torch import save_file  # torch and SB3 load only where a model is used

    path = Path(path)
    settings = settings_of(model, training_config, source)
    tensors = {f"policy/{k}": v.detach().cpu().contiguous().clone() for k, v in model.policy.state_dict().items()}
    obs = model.observation_space
    tensors["space/observation/low"] = torch.as_tensor(obs.low).clone()
    tensors["space/observation/high"] = torch.as_tensor(obs.high).clone()
    if optimizer:
        moments, settings["optimizer"] = _optimizer_tensors(model.policy)
        tensors.update(moments)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    save_file(tensors, str(tmp), metadata={META_KEY: json.dumps(settings, sort_keys=True)})
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # (safetensors writes its file 0600)
    tmp.replace(path)
    return path


def load_algorithm(path: str | Path, env, **kwargs):
    """A MaskablePPO on `env` continuing the model in the file: its policy, Adam state, step count and
    hyperparameters (as `MaskablePPO.load` restored them), rebuilt from data only."""
    from sb3_contrib import MaskablePPO  # torch and SB3 load only where a model is used

    mf = read_model_file(path)
    loaded = _loaded(mf)
    s = loaded.settings
    algo = s["algorithm"]
    if algo.get("class", "MaskablePPO") != "MaskablePPO":
        raise ModelFileError(f"{path}: algorithm {algo.get('class')!r}: only MaskablePPO resumes")
    if env.observation_space.shape != loaded.observation_space.shape or env.action_space != loaded.action_space:
        raise ModelFileError(f"{path}: the model's spaces {loaded.observation_space.shape}/{loaded.action_space} "
                             f"do not fit the training env's {env.observation_space.shape}/{env.action_space}")
    hyper = {k: algo[k] for k in ALGO_KEYS if k in algo}
    cls = _policy_classes()[s["policy"]["class"]]
    model = MaskablePPO(cls, env, policy_kwargs=policy_kwargs(s), device="cpu", verbose=0, **{**hyper, **kwargs})
    model.policy.load_state_dict(loaded.policy.state_dict(), strict=True)
    opt = s.get("optimizer")
    if opt:
        names = [n for n, _ in model.policy.named_parameters()]
        index = {n: i for i, n in enumerate(names)}
        state: dict = {}
        for key, v in mf.group("optimizer/").items():
            name, _, k = key.rpartition("/")
            if name not in index:
                raise ModelFileError(f"{path}: optimizer state for an unknown parameter {name}")
            state.setdefault(index[name], {})[k] = v
        groups = []
        for g in opt["param_groups"]:
            g = dict(g)
            g["params"] = [index[n] for n in g["params"]]
            if "betas" in g:
                g["betas"] = tuple(g["betas"])
            groups.append(g)
        try:
            model.policy.optimizer.load_state_dict({"state": state, "param_groups": groups})
        except (ValueError, KeyError, TypeError) as exc:
            raise ModelFileError(f"{path}: its optimizer state does not fit the network ({_one_line(exc)})") from None
    model.num_timesteps = loaded.num_timesteps
    model._n_updates = int(algo.get("n_updates", 0))
    model._episode_num = int(algo.get("episode_num", 0))
    return model


def convert(old: str | Path, new: str | Path, training_config: dict | None = None, log=print) -> Path:
    """Convert a trusted Stable-Baselines3 MaskablePPO zip to the data-only format.

    This unpickles `old` (SB3's loader reads its cloudpickle `data` entry): any code the file
    holds runs. It is only ever called on a file its user named.
    """
    from sb3_contrib import MaskablePPO  # torch and SB3 load only where a model is used

    old, new = Path(old), Path(new)
    if not old.is_file():
        raise ModelFileError(f"not found: {old}")
    if new.suffix != SUFFIX:
        raise ModelFileError(f"{new}: name the converted model *{SUFFIX}")
    if new.resolve() == old.resolve():
        raise ModelFileError(f"{new}: the converted model must not overwrite {old}")
    kind = pickle_kind(old)
    if kind is None or not kind.startswith("a Stable-Baselines3 zip"):
        raise ModelFileError(f"{old}: not a Stable-Baselines3 zip ({kind or 'no pickle in it'}): only SB3 "
                             "MaskablePPO zips convert")
    log(f"unpickling {old} with Stable-Baselines3's loader: this runs any code the file holds, "
        "so convert only files you trust")
    try:
        model = MaskablePPO.load(str(old), device="cpu")
    except Exception as exc:
        raise ModelFileError(f"{old}: Stable-Baselines3 cannot load it "
                             f"({type(exc).__name__}: {_one_line(exc)})") from None
    try:
        path = save_model(model, new, training_config, source=f"converted from {old.name}")
    except TypeError as exc:
        raise ModelFileError(f"{old}: {exc}") from None
    check = load_model_file(path)
    _same_outputs(model.policy, check.policy, old)
    return path


def _same_outputs(a, b, old) -> None:
    """The converted policy gives the very logits and values of the original on random inputs."""
    import torch  # torch and SB3 load only where a model is used

    g = torch.Generator().manual_seed(0)
    obs = torch.rand((16, *a.observation_space.shape), generator=g) * 2 - 1
    with torch.no_grad():
        da, db = a.get_distribution(obs), b.get_distribution(obs)
        same = torch.equal(da.distribution.logits, db.distribution.logits) and \
            torch.equal(a.predict_values(obs), b.predict_values(obs))
    if not same:
        raise ModelFileError(f"{old}: the converted policy's outputs differ from the original's")
