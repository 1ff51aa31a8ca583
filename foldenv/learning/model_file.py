"""foldenv's model format: data only, so loading a model can never run code.

One `.safetensors` file. Its tensors are the policy's weights (`policy/<name>`), the
observation space's bounds (`space/observation/{low,high}`) and, for a training checkpoint,
the optimizer's moments (`optimizer/<param>/<name>`). Its metadata header holds one JSON
document under the key `foldenv`: the format and its version, the foldenv version that wrote
it, the policy class and its keyword arguments (network sizes, the feasibility head, the
activation by name), the observation and action spaces, the feature set the network reads,
the algorithm's hyperparameters and step count (what `--resume` needs) and the training
config. safetensors parses the header as JSON and the tensors as raw numbers; nothing is
unpickled.

Loading rebuilds the network from those settings (classes come from an allow-list, sizes
are bounded before anything is allocated), then fills in the weights with a strict
`load_state_dict`: a tensor missing, extra or of another shape is a one-line error.

A Stable-Baselines3 zip (its `data` entry is cloudpickle) or a torch pickle handed to
any loader is refused with a one-line error naming this format and the converter,
`foldenv convert-model OLD NEW`: the only code in foldenv that unpickles, and only the file
its user names on its command line.
"""

from __future__ import annotations

import json
import math
import os
import zipfile
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium import spaces
from safetensors import SafetensorError, safe_open

from foldenv.core.loader import ConfigError, read_yaml
from foldenv.envs.candidates import FEATURES

FORMAT = "foldenv-model"
FORMAT_VERSION = 1
SUFFIX = ".safetensors"
META_KEY = "foldenv"
CONVERT = "foldenv convert-model"

# Bounds checked before a network is built, so a crafted header cannot make us allocate much.
MAX_LAYERS, MAX_WIDTH = 8, 4096
MAX_OBS_VALUES, MAX_ACTIONS = 1 << 20, 1 << 16
MAX_PARAMETERS = 50_000_000  # 200 MB of float32: the shipped models have ~60 thousand

# The algorithm's settings a resumed run takes from the file (as MaskablePPO.load did).
ALGO_KEYS = ("seed", "n_steps", "batch_size", "n_epochs", "learning_rate", "gamma", "gae_lambda", "ent_coef",
             "vf_coef", "max_grad_norm", "clip_range", "clip_range_vf", "normalize_advantage", "target_kl",
             "stats_window_size")
ALGO_STATE = ("num_timesteps", "_n_updates", "_episode_num")
ACTIVATIONS = ("Tanh", "ReLU", "ELU", "LeakyReLU", "GELU", "SiLU", "Sigmoid")
POLICY_KWARGS = {"net_arch", "feasibility", "activation_fn", "ortho_init", "share_features_extractor",
                 "normalize_images", "optimizer_kwargs"}


def _policy_classes() -> dict:
    from sb3_contrib.common.maskable.policies import MaskableActorCriticPolicy  # torch and SB3 load only where a model is used

    from foldenv.learning.set_policy import SetPolicy  # imports torch

    return {"SetPolicy": SetPolicy, "MaskableActorCriticPolicy": MaskableActorCriticPolicy}


class ModelFileError(ConfigError):
    """A model file that is not one foldenv loads; the message is one line and names the file."""


def convert_hint(path: str | Path) -> str:
    return f"to convert a model you trust: {CONVERT} {path} NEW{SUFFIX}"


def pickle_kind(path: str | Path) -> str | None:
    """What a pickle-bearing file is, read from its first bytes and zip directory (nothing unpickled)."""
    with open(path, "rb") as f:
        head = f.read(9)
    size = Path(path).stat().st_size
    if len(head) == 9 and head[8:9] == b"{" and 8 + int.from_bytes(head[:8], "little") <= size:
        return None  # shaped as safetensors: a header length, then its JSON
    if head[:4] == b"PK\x03\x04":
        try:
            with zipfile.ZipFile(path) as z:
                names = z.namelist()
        except (zipfile.BadZipFile, OSError, ValueError):
            return "a damaged zip archive"
        if "data" in names and any(n.endswith(".pth") for n in names):
            return "a Stable-Baselines3 zip (its `data` entry is cloudpickle)"
        if any(n.endswith("data.pkl") for n in names):
            return "a torch.save pickle"
        return "a zip archive"
    if head[:1] == b"\x80" and head[1:2] in (b"\x02", b"\x03", b"\x04", b"\x05"):  # pickle's PROTO opcode
        return "a Python pickle (torch.save's legacy format or pickle.dump)"
    return None


def refused(path: str | Path, kind: str) -> ModelFileError:
    return ModelFileError(f"{path}: {kind}, refused: loading it would unpickle, which can run any code. foldenv "
                          f"loads only its data-only model format ({SUFFIX}: weights plus JSON settings); "
                          f"{convert_hint(path)}")


@dataclass
class ModelFile:
    """A model file's settings and tensors, as read (no network built)."""

    path: Path
    settings: dict
    tensors: dict = field(repr=False)

    def group(self, prefix: str) -> dict:
        return {k[len(prefix):]: v for k, v in self.tensors.items() if k.startswith(prefix)}


def read_model_file(path: str | Path) -> ModelFile:
    """The settings and tensors of a foldenv model file, or a one-line ModelFileError."""
    path = Path(path)
    if not path.is_file():
        raise ModelFileError(f"model not found: {path} (train one with `foldenv train`, or pass --model)")
    kind = pickle_kind(path)
    if kind is not None:
        raise refused(path, kind)

    try:
        with safe_open(str(path), framework="pt", device="cpu") as f:
            meta = f.metadata() or {}
            if META_KEY not in meta:
                raise ModelFileError(f"{path}: a safetensors file without foldenv's settings (no `{META_KEY}` "
                                     "metadata): not a foldenv model")
            settings = _parse_settings(path, meta[META_KEY])
            shapes = {k: tuple(f.get_slice(k).get_shape()) for k in f.keys()}
            _check_sizes(path, settings, shapes)
            tensors = {k: f.get_tensor(k) for k in f.keys()}
    except SafetensorError as exc:
        raise ModelFileError(f"{path}: not a foldenv model file ({SUFFIX}): {_one_line(exc)}") from None
    except ModelFileError:
        raise
    except Exception as exc:  # a header safetensors accepts but whose contents are wrong
        raise ModelFileError(f"{path}: not a foldenv model file ({type(exc).__name__}: {_one_line(exc)})") from None
    return ModelFile(path, settings, tensors)


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0][:200] if text else type(exc).__name__


def _parse_settings(path: Path, text: str) -> dict:
    try:
        s = json.loads(text)
    except (json.JSONDecodeError, RecursionError) as exc:
        raise ModelFileError(f"{path}: its `{META_KEY}` settings are not JSON ({_one_line(exc)})") from None
    if not isinstance(s, dict) or s.get("format") != FORMAT:
        raise ModelFileError(f"{path}: its settings do not say format: {FORMAT}")
    if s.get("format_version") != FORMAT_VERSION:
        raise ModelFileError(f"{path}: format_version {s.get('format_version')!r}; this foldenv reads "
                             f"{FORMAT_VERSION} (a newer foldenv wrote it?)")
    for key, kind in (("policy", dict), ("observation_space", dict), ("action_space", dict), ("algorithm", dict)):
        if not isinstance(s.get(key), kind):
            raise ModelFileError(f"{path}: settings field {key} missing or not a mapping")
    pol = s["policy"]
    if pol.get("class") not in ("SetPolicy", "MaskableActorCriticPolicy"):
        raise ModelFileError(f"{path}: policy.class {pol.get('class')!r} is none of SetPolicy, "
                             "MaskableActorCriticPolicy")
    kw = pol.get("kwargs", {})
    if not isinstance(kw, dict) or set(kw) - POLICY_KWARGS:
        raise ModelFileError(f"{path}: policy.kwargs has unknown fields "
                             f"{sorted(set(kw) - POLICY_KWARGS) if isinstance(kw, dict) else kw!r}")
    if "activation_fn" in kw and kw["activation_fn"] not in ACTIVATIONS:
        raise ModelFileError(f"{path}: policy.kwargs.activation_fn {kw['activation_fn']!r} is none of {ACTIVATIONS}")
    for name in ("feasibility", "ortho_init", "share_features_extractor", "normalize_images"):
        if name in kw and not isinstance(kw[name], bool):
            raise ModelFileError(f"{path}: policy.kwargs.{name} must be true or false")
    opt = kw.get("optimizer_kwargs", {})
    if not isinstance(opt, dict) or not all(isinstance(v, (int, float, bool, list)) for v in opt.values()):
        raise ModelFileError(f"{path}: policy.kwargs.optimizer_kwargs must map names to numbers")
    for sizes in _arch_lists(path, kw.get("net_arch")):
        if len(sizes) > MAX_LAYERS or not all(type(h) is int and 1 <= h <= MAX_WIDTH for h in sizes):
            raise ModelFileError(f"{path}: policy.kwargs.net_arch {sizes!r}: at most {MAX_LAYERS} layers of "
                                 f"1..{MAX_WIDTH} units")
    obs = s["observation_space"]
    shape = obs.get("shape")
    if obs.get("type") != "Box" or not isinstance(shape, list) or not 1 <= len(shape) <= 3 or \
            not all(type(n) is int and n >= 1 for n in shape) or math.prod(shape) > MAX_OBS_VALUES:
        raise ModelFileError(f"{path}: observation_space must be a Box of 1 to 3 dimensions and at most "
                             f"{MAX_OBS_VALUES} values, got {obs!r:.200}")
    if obs.get("dtype") not in ("float32", "float64"):
        raise ModelFileError(f"{path}: observation_space.dtype {obs.get('dtype')!r} is neither float32 nor float64")
    act = s["action_space"]
    if act.get("type") != "Discrete" or type(act.get("n")) is not int or not 1 <= act["n"] <= MAX_ACTIONS or \
            type(act.get("start", 0)) is not int:
        raise ModelFileError(f"{path}: action_space must be Discrete with 1..{MAX_ACTIONS} actions, got {act!r:.200}")
    if pol["class"] == "SetPolicy" and not (isinstance(kw.get("net_arch", [64]), list) and kw.get("net_arch", [64])):
        raise ModelFileError(f"{path}: a SetPolicy's net_arch is a non-empty list of hidden sizes")
    if pol["class"] == "SetPolicy" and (len(shape) != 2 or shape[0] != act["n"] or shape[1] < 2):
        raise ModelFileError(f"{path}: a SetPolicy reads (slots, 1 + features) with one action per slot, "
                             f"got {shape} and {act['n']} actions")
    return s


def _arch_lists(path: Path, arch) -> list[list]:
    if arch is None:
        return []
    if isinstance(arch, list):
        return [arch]
    if isinstance(arch, dict) and set(arch) <= {"pi", "vf"} and all(isinstance(v, list) for v in arch.values()):
        return list(arch.values())
    raise ModelFileError(f"{path}: policy.kwargs.net_arch must be a list of sizes or {{pi: [...], vf: [...]}}")


def _check_sizes(path: Path, settings: dict, shapes: dict) -> None:
    """The file's tensors as the settings need them, checked on the header alone (no data read)."""
    other = sorted(k for k in shapes if not k.startswith(("policy/", "optimizer/", "space/observation/")))
    if other:
        raise ModelFileError(f"{path}: tensor {other[0]} is none of policy/*, optimizer/*, space/observation/*")
    total = sum(math.prod(s) for s in shapes.values())
    if total > 3 * MAX_PARAMETERS + 2 * MAX_OBS_VALUES:  # weights, Adam's two moments, the space's bounds
        raise ModelFileError(f"{path}: {total} values in its tensors, more than a model this loader accepts holds")
    n = sum(math.prod(s) for k, s in shapes.items() if k.startswith("policy/"))
    if n > MAX_PARAMETERS:
        raise ModelFileError(f"{path}: {n} policy parameters, above the {MAX_PARAMETERS} this loader accepts")
    shape = tuple(settings["observation_space"]["shape"])
    for k in ("space/observation/low", "space/observation/high"):
        if shapes.get(k) != shape:
            raise ModelFileError(f"{path}: tensor {k} missing or not of the observation shape {list(shape)}")


def _spaces(mf: ModelFile):

    obs, act = mf.settings["observation_space"], mf.settings["action_space"]
    dtype = np.dtype(obs["dtype"])
    low = mf.tensors["space/observation/low"].numpy().astype(dtype)
    high = mf.tensors["space/observation/high"].numpy().astype(dtype)
    return spaces.Box(low, high, tuple(obs["shape"]), dtype), spaces.Discrete(act["n"], start=act.get("start", 0))


def policy_kwargs(settings: dict) -> dict:
    """The policy's keyword arguments, classes resolved from the allow-lists."""
    from torch import nn  # torch and SB3 load only where a model is used

    kw = dict(settings["policy"].get("kwargs", {}))
    if "activation_fn" in kw:
        kw["activation_fn"] = getattr(nn, kw["activation_fn"])
    if "optimizer_kwargs" in kw:
        kw["optimizer_kwargs"] = {k: tuple(v) if isinstance(v, list) else v for k, v in kw["optimizer_kwargs"].items()}
    return kw


def _constant(value: float):
    from stable_baselines3.common.utils import ConstantSchedule  # torch and SB3 load only where a model is used

    return ConstantSchedule(float(value))


def _parameter_bound(settings: dict) -> int:
    """About how many weights the network the settings describe has (before it is built)."""
    kw, shape = settings["policy"].get("kwargs", {}), settings["observation_space"]["shape"]
    n_act = settings["action_space"]["n"]

    def layers(sizes):
        return sum((a + 1) * b for a, b in zip(sizes[:-1], sizes[1:]))

    if settings["policy"]["class"] == "SetPolicy":
        h = list(kw.get("net_arch") or [64, 64])
        return layers([shape[1] - 1] + h) + layers([3 * h[-1]] + h + [1]) + layers([h[-1], h[-1], 1]) + 2 * h[-1] + 1
    arch = kw.get("net_arch") or [64, 64]
    pi, vf = (arch.get("pi", []), arch.get("vf", [])) if isinstance(arch, dict) else (arch, arch)
    flat = math.prod(shape)
    return layers([flat] + pi) + layers([flat] + vf) + ((pi or [flat])[-1] + 1) * n_act + (vf or [flat])[-1] + 1


def _build_policy(mf: ModelFile):
    """The policy network the settings describe, its size bounded before it is built, then the
    file's weights loaded into it strictly (every tensor present, none extra, same shapes)."""
    cls = _policy_classes()[mf.settings["policy"]["class"]]
    bound = _parameter_bound(mf.settings)
    if bound > MAX_PARAMETERS:
        raise ModelFileError(f"{mf.path}: its settings describe a network of about {bound} weights, above the "
                             f"{MAX_PARAMETERS} this loader builds")
    obs_space, act_space = _spaces(mf)
    kw = policy_kwargs(mf.settings)
    lr = mf.settings["algorithm"].get("learning_rate", 3e-4)
    if not isinstance(lr, (int, float)) or isinstance(lr, bool):
        raise ModelFileError(f"{mf.path}: algorithm.learning_rate must be a number")
    policy = cls(obs_space, act_space, _constant(lr), **kw)
    want = {k: tuple(v.shape) for k, v in policy.state_dict().items()}
    have = {k: tuple(v.shape) for k, v in mf.group("policy/").items()}
    if want != have:
        diff = sorted(set(want) ^ set(have)) or sorted(k for k in want if want[k] != have[k])
        raise ModelFileError(f"{mf.path}: the weights do not fit the network its settings describe "
                             f"(first difference: {diff[0]}: {have.get(diff[0])} in the file, "
                             f"{want.get(diff[0])} in the network)")
    policy.load_state_dict(mf.group("policy/"), strict=True)
    policy.set_training_mode(False)
    return policy, obs_space, act_space


@dataclass
class LoadedModel:
    """What the planner reads of a model: the policy, its spaces and settings (no algorithm, no env)."""

    path: Path
    settings: dict
    policy: Any
    observation_space: Any
    action_space: Any

    @property
    def num_timesteps(self) -> int:
        return int(self.settings["algorithm"].get("num_timesteps", 0))


def load_model_file(path: str | Path) -> LoadedModel:
    """The policy in a foldenv model file, rebuilt from its settings; a one-line ModelFileError otherwise."""
    return _loaded(read_model_file(path))


def _loaded(mf: ModelFile) -> LoadedModel:
    try:
        policy, obs, act = _build_policy(mf)
    except ModelFileError:
        raise
    except Exception as exc:
        raise ModelFileError(f"{mf.path}: the network its settings describe cannot be built "
                             f"({type(exc).__name__}: {_one_line(exc)})") from None
    return LoadedModel(mf.path, mf.settings, policy, obs, act)


def check_model_file(path: str | Path) -> None:
    """Refuse, with a one-line error, any file the planner's loader would refuse."""
    load_model_file(path)


# Writing ----------------------------------------------------------------------------------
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


# Resuming training -------------------------------------------------------------------------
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


# The converter: the one place that unpickles -----------------------------------------------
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


def add_arguments(p) -> None:
    p.add_argument("old", help="a Stable-Baselines3 MaskablePPO zip you trust (it is unpickled: it can run code)")
    p.add_argument("new", help=f"the model to write, *{SUFFIX} (weights and JSON settings, nothing executable)")
    p.add_argument("--train-config", default=None, metavar="YAML",
                   help="the training config to record in the model (default: OLD's stem .yaml or config.yaml "
                        "beside it, if there is one)")


def run(args) -> int:

    old = Path(args.old)
    cfg_path = Path(args.train_config) if args.train_config else next(
        (p for p in (old.with_suffix(".yaml"), old.parent / "config.yaml") if p.is_file()), None)
    training = None
    if cfg_path is not None:
        try:
            training = read_yaml(cfg_path)
        except ConfigError as exc:
            raise ConfigError(f"--train-config: {exc}") from None
        if not isinstance(training, dict):
            raise ConfigError(f"--train-config {cfg_path}: not a mapping")
    path = convert(old, args.new, training)
    print(f"wrote {path}: same logits and values as {old} on random inputs"
          + (f"; training config from {cfg_path}" if cfg_path else "; no training config recorded"))
    return 0
