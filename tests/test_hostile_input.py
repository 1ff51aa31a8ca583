"""Hostile and careless input: files nested or aliased past any sane size, keys given twice,
sizes derived from an input that would allocate GBs or run without end, URDF mesh paths
that leave the object's folder, robots the simulator cannot load whole.

Each is refused in one line naming the file (or flag) and the field or line.
"""

from __future__ import annotations

import textwrap

import pytest

from foldenv.core.assets import CONFIG_DIR, MODEL_DIR
from foldenv.core.loader import MAX_DEPTH, MAX_NODES, ConfigError, read_yaml
from foldenv.model.grasps import load_grasps
from foldenv.model.robots import load_robot
from foldenv.model.task import load_task
from training.config import load_train_config
from training.evaluate import load_eval_config


def write(tmp_path, text: str, name: str = "config.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def one_line_error(loader, path) -> str:
    with pytest.raises(ConfigError) as info:
        loader(path)
    msg = str(info.value)
    assert "\n" not in msg and len(msg) < 300, msg
    return msg


LOADERS = {
    "task": load_task,
    "grasps": lambda p: load_grasps(p, frozenset({"seat"})),
    "eval": load_eval_config,
    "train": load_train_config,
    "robot": load_robot,
}


# YAML past its bounds ----------------------------------------------------------------
@pytest.mark.parametrize("kind", LOADERS)
def test_deep_nesting_is_refused_with_file_and_line(tmp_path, kind):
    """A 1 KB file nested 500 deep was a RecursionError traceback in every loader."""
    flow = write(tmp_path, "a: " + "[" * 500 + "]" * 500 + "\n", "flow.yaml")
    assert one_line_error(LOADERS[kind], flow) == f"{flow}: line 1: nested more than {MAX_DEPTH} deep"
    block = write(tmp_path, "".join("  " * i + f"k{i}:\n" for i in range(500)), "block.yaml")
    assert one_line_error(LOADERS[kind], block).startswith(f"{block}: line {MAX_DEPTH}: nested more than")


@pytest.mark.parametrize("kind, text, line, field", [
    ("task", "object:\n  grasps: auto\n  urdf: x.urdf\n  grasps: other.yaml\n", 4, "object.grasps"),
    ("task", "planner:\n  seed: 1\n  seed: 2\n", 3, "planner.seed"),
    ("task", "planner: {seed: 1, seed: 2}\n", 1, "planner.seed"),
    ("train", "seed: 1\nout: runs/x\nseed: 2\n", 3, "seed"),
    ("eval", "max_tasks: 3\nplanners: [bfs]\nmax_tasks: 4\n", 3, "max_tasks"),
    ("grasps", "object: chair\ngrasps:\n  - {id: a, link: seat, xyz: [0, 0, 0], link: seat}\n", 3, "grasps[0].link"),
    ("robot", "name: r\nname: s\n", 2, "name"),
    ("task", "1: a\n0x1: b\n", 2, "1"),  # one key to Python, spelt twice
])
def test_duplicate_keys_are_refused_with_file_line_and_field(tmp_path, kind, text, line, field):
    path = write(tmp_path, text)
    msg = one_line_error(LOADERS[kind], path)
    assert msg.startswith(f"{path}: line {line}: {field}: given twice (first at line "), msg


def test_alias_bombs_and_cycles_are_refused(tmp_path):
    """Ten lines of aliases that stand for 10^9 values, and an alias to its own container."""
    lines = ["a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 9)]
    bomb = write(tmp_path, "\n".join(lines) + "\n", "bomb.yaml")
    assert f"more than {MAX_NODES} values (with its aliases expanded)" in one_line_error(load_task, bomb)
    cycle = write(tmp_path, "planner: &p {seed: 1, again: *p}\n", "cycle.yaml")
    assert one_line_error(load_task, cycle) == f"{cycle}: line 1: an alias to a value that contains it"
    chain = write(tmp_path, "a0: &a0 1\n" + "".join(f"a{i}: &a{i} [*a{i - 1}]\n" for i in range(1, 100)), "chain.yaml")
    assert f"nested more than {MAX_DEPTH} deep (with its aliases expanded)" in one_line_error(load_task, chain)


def test_merge_keys_and_plain_aliases_still_load(tmp_path):
    path = write(tmp_path, "base: &b {x: 1, y: 2}\nc:\n  <<: *b\n  x: 3\nd: [*b, *b]\n")
    assert read_yaml(path) == {"base": {"x": 1, "y": 2}, "c": {"x": 3, "y": 2}, "d": [{"x": 1, "y": 2}] * 2}


def test_a_huge_file_is_not_read(tmp_path):
    path = tmp_path / "huge.yaml"
    with path.open("wb") as f:
        f.truncate(17 * 2**20)
    assert one_line_error(read_yaml, path) == f"{path}: larger than 16 MB; not read"


def test_syntax_errors_name_the_line_not_the_text(tmp_path):
    """PyYAML's message quotes the lines around the error; ours names the line and column only."""
    path = write(tmp_path, "secret_token: hunter2\nplanner: [seed\n")
    msg = one_line_error(load_task, path)
    assert msg.startswith(f"{path}: not valid YAML at line 3") and "hunter2" not in msg, msg
    tag = write(tmp_path, "planner: !!python/object/apply:os.system [echo hi]\n", "tag.yaml")
    assert "could not determine a constructor" in one_line_error(load_task, tag)


def test_every_shipped_yaml_file_is_within_the_bounds():
    files = sorted(CONFIG_DIR.rglob("*.yaml")) + sorted(MODEL_DIR.rglob("*.yaml"))
    assert len(files) > 20
    for f in files:
        read_yaml(f)
