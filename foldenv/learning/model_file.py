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
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium import spaces
from safetensors import SafetensorError, safe_open

from foldenv.core.loader import ConfigError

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


# Resuming training -------------------------------------------------------------------------


# The converter: the one place that unpickles -----------------------------------------------
