"""Hostile and careless input: files nested or aliased past any sane size, keys given twice,
sizes derived from an input that would allocate GBs or run without end, URDF mesh paths
that leave the object's folder, robots the simulator cannot load whole.

Each is refused in one line naming the file (or flag) and the field or line.
"""

from __future__ import annotations

import pytest
from conftest import one_line_error, write

from foldenv.core.assets import CONFIG_DIR, MODEL_DIR
from foldenv.core.loader import MAX_DEPTH, MAX_NODES, ConfigError, read_yaml
from foldenv.model.grasps import load_grasps
from foldenv.model.robots import load_robot
from foldenv.model.task import load_task
from training.config import load_train_config
from training.evaluate import load_eval_config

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


# Sizes derived from an input -----------------------------------------------------------
@pytest.mark.parametrize("text, field", [
    ("planner: {fold_step: 1.0e-9}\n", "planner.fold_step: 1e-09 makes a fold lattice of 4.27e+18 values"),
    ("planner: {fold_step: 1.0e-3}\n", "planner.fold_step: 0.001 makes a fold lattice of"),
    ("object: {fold_step: {seat_hinge: 1.0e-5}}\n", "object.fold_step.seat_hinge: 1e-05 makes a fold lattice of"),
])
def test_a_fold_lattice_past_the_cap_is_refused_naming_the_step(tmp_path, text, field):
    """planner.fold_step 1e-9 made the stance graph allocate 2.3e9 values (24 GB, then killed)."""
    path = write(tmp_path, text)
    msg = one_line_error(load_task, path)
    assert msg.startswith(f"{path}: {field}") and "at most 1e+06" in msg, msg


def test_the_lattice_cap_holds_for_tasks_built_in_memory():
    from dataclasses import replace

    from foldenv.model.task import MAX_LATTICE

    task = load_task()
    assert 1 < __import__("math").prod(task.lattice_counts()) <= MAX_LATTICE
    fine = replace(task, budget=replace(task.budget, fold_step=1e-9))
    with pytest.raises(ConfigError, match="planner.fold_step: 1e-09 makes a fold lattice"):
        fine.check_lattice()


@pytest.mark.parametrize("text, what", [
    ("tasks: {n: 100000000}\n", "tasks.n: must be <= 10000, got 100000000"),
    ("net_arch: [100000000]\n", "net_arch[0]: must be <= 2048, got 100000000"),
    ("net_arch: [" + ", ".join(["8"] * 17) + "]\n", "net_arch: must have at most 16 item(s)"),
    ("max_candidates: 1000000\n", "max_candidates: must be <= 4096, got 1000000"),
    ("ppo: {timesteps: 1000000000000}\n", "ppo.timesteps: must be <= 100000000"),
    ("ppo: {n_envs: 100000}\n", "ppo.n_envs: must be <= 64, got 100000"),
    ("bc: {epochs: 1000000000}\n", "bc.epochs: must be <= 100000"),
    ("ppo: {timesteps: 64, n_steps: 100000, n_envs: 64}\n", "ppo.n_steps: a rollout buffer of n_steps x n_envs x max_candidates"),
])
def test_train_config_sizes_are_bounded(tmp_path, text, what):
    path = write(tmp_path, text)
    msg = one_line_error(load_train_config, path)
    assert msg.startswith(f"{path}: {what}"), msg


@pytest.mark.parametrize("settings, what", [
    ("{spacing: 1.0e-9}", "spacing: must be >= 0.01, got 1e-09"),
    ("{mesh_samples: 1000000000}", "mesh_samples: must be <= 10000"),
    ("{around: 100000}", "around: must be <= 16"),
    ("{tilts: [0, 0, 0, 0, 0, 0, 0, 0, 0]}", "tilts: must have at most 8 item(s)"),
])
def test_grasp_generation_counts_are_bounded(tmp_path, settings, what):
    path = write(tmp_path, f"object: {{grasps: auto, grasp_generation: {settings}}}\n")
    msg = one_line_error(load_task, path)
    assert msg.startswith(f"{path}: object.grasp_generation.{what}"), msg


@pytest.mark.parametrize("argv, flag, what", [
    (["suite", "--n", "100000000"], "--n", "must be an integer in [1, 10000], got '100000000'"),
    (["execute", "--trials", "100000000"], "--trials", "must be an integer in [1, 10000]"),
])
def test_size_flags_are_bounded(capsys, argv, flag, what):
    from foldenv.cli.main import main

    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert f"argument {flag}: {what}" in err, err


def test_suite_sizes_are_bounded_in_code_and_spec(tmp_path):
    from training.suite import draw_suite, load_suite_specs

    with pytest.raises(ConfigError, match=r"^--n: at most 10000 tasks in a suite, got 100000000$"):
        draw_suite(100_000_000, 1, [load_task()])
    spec = write(tmp_path, "suites: {a: {seed: 7, n: 100000000, objects: [x.yaml], tasks: out.yaml}}\n")
    assert one_line_error(load_suite_specs, spec).startswith(f"{spec}: suites.a.n: must be <= 10000")


def test_environment_shifts_are_bounded():
    import gymnasium as gym

    import foldenv  # noqa: F401  registers the environment

    with pytest.raises(ConfigError, match="start_steps: must be <= 1000"):
        gym.make("foldenv/FoldChair-v0", start_steps=10**12)


# Paths and contents of the files read -------------------------------------------------
EVIL_URDF = """<?xml version="1.0"?>
<robot name="evil">
  <link name="base"><collision><geometry><box size="0.4 0.4 0.05"/></geometry></collision></link>
  <link name="lid">
    <visual><geometry><mesh filename="{mesh}"/></geometry></visual>
    <collision><geometry><box size="0.4 0.4 0.02"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="lid"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
</robot>
"""


@pytest.mark.parametrize("mesh", ["../../../../../../etc/passwd", "/etc/passwd", "file:///etc/passwd",
                                  "package://etc/passwd", "../outside.stl"])
def test_an_object_mesh_outside_its_folder_is_refused(tmp_path, mesh):
    """`<mesh filename="../../etc/passwd">` was followed out of the URDF's folder."""
    (tmp_path / "outside.stl").write_text("solid x\nendsolid x\n")
    (tmp_path / "obj").mkdir()
    (tmp_path / "obj" / "evil.urdf").write_text(EVIL_URDF.format(mesh=mesh))
    path = write(tmp_path / "obj", "object: {urdf: evil.urdf, grasps: auto}\nstart: {hinge: 0}\ngoal: {hinge: 1.5}\n",
                 "task.yaml")
    msg = one_line_error(load_task, path)
    assert msg.startswith(f"{path}: object.urdf: {tmp_path / 'obj' / 'evil.urdf'}: mesh {mesh!r} resolves outside "
                          "the URDF's folder"), msg


def test_a_mesh_inside_the_folder_or_of_example_robot_data_is_read(tmp_path):
    from foldenv.core.assets import erd_share
    from foldenv.model.geometry import check_object_meshes

    folder = tmp_path / "obj"
    (folder / "meshes").mkdir(parents=True)
    (folder / "meshes" / "lid.stl").write_text("solid x\nendsolid x\n")
    check_object_meshes(EVIL_URDF.format(mesh="meshes/lid.stl"), folder)
    check_object_meshes(EVIL_URDF.format(mesh="meshes/../meshes/lid.stl"), folder)
    palm = "package://example-robot-data/robots/pr2_description/meshes/gripper_v0/gripper_palm.stl"
    assert (erd_share() / palm.removeprefix("package://")).is_file()
    check_object_meshes(EVIL_URDF.format(mesh=palm), folder)


@pytest.mark.parametrize("kind", ["task", "eval", "train", "robot"])
def test_a_text_file_given_as_a_config_is_not_quoted(tmp_path, kind):
    """A text file (a key file, /etc/passwd) is one YAML string: the error says what it is, not what it says."""
    path = write(tmp_path, "root:x:0:0:root:/root:/bin/bash\nSECRET_TOKEN=abcdef\n", "passwd")
    msg = one_line_error(LOADERS[kind], path)
    assert msg.startswith(f"{path}: must be a mapping, got a string of ") and msg.endswith(
        " characters (is it a YAML file of `key: value` lines?)"), msg
    assert "root" not in msg.removeprefix(str(path)) and "SECRET" not in msg


def test_a_urdf_that_is_not_xml_is_named_not_quoted(tmp_path):
    (tmp_path / "bad.urdf").write_text("<robot name='x'>SECRET_TOKEN <link\n")
    path = write(tmp_path, "object: {urdf: bad.urdf, grasps: auto}\n", "task.yaml")
    msg = one_line_error(load_task, path)
    assert msg.startswith(f"{path}: object.urdf (") and "line 1, column 29" in msg and "SECRET" not in msg, msg


# Robots the simulator cannot load whole ------------------------------------------------
INERTIAL = '<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>'


def robot_file_for(tmp_path, urdf: str) -> object:
    """The PR2's robot file with its URDF replaced (the link count is checked before anything else of it)."""
    from foldenv.core.assets import CONFIG_DIR

    text = (CONFIG_DIR / "robots" / "pr2.yaml").read_text()
    lines = [ln for ln in text.splitlines() if not ln.startswith(("urdf:", "srdf:"))]
    return write(tmp_path, "\n".join([f"urdf: {urdf}", *lines]) + "\n", "robot.yaml")


@pytest.mark.parametrize("links", [129, 200])
def test_a_robot_of_more_links_than_pybullet_loads_is_refused_when_read(tmp_path, links):
    """TIAGo++ (130 links) passed the robot file's checks, then every command ended in
    `pybullet.error: getLinkState failed` from the gripper calibration."""
    body = "".join(f'<link name="l{i}">{INERTIAL}</link><joint name="j{i}" type="fixed"><parent link="base_footprint"/>'
                   f'<child link="l{i}"/></joint>\n' for i in range(1, links))
    (tmp_path / "many.urdf").write_text(f'<robot name="many"><link name="base_footprint">{INERTIAL}</link>\n{body}</robot>\n')
    path = robot_file_for(tmp_path, tmp_path / "many.urdf")
    assert one_line_error(load_robot, path) == (
        f"{path}: urdf: pybullet loads at most 128 links per body (the root included); many.urdf has {links}")


def test_the_tiago_dual_robot_is_refused_in_one_line(tmp_path):
    from foldenv.core.assets import erd_share

    urdf = erd_share() / "example-robot-data/robots/tiago_description/robots/tiago_dual.urdf"
    if not urdf.is_file():
        pytest.skip(f"example-robot-data ships no {urdf.name} here")
    path = robot_file_for(tmp_path, urdf)
    assert one_line_error(load_robot, path).endswith(": urdf: pybullet loads at most 128 links per body "
                                                     "(the root included); tiago_dual.urdf has 130")


def test_the_link_cap_is_pybullets(tmp_path):
    """128 links, the root included, load and answer getLinkState; 129 load and do not."""
    from foldenv.core.bullet import pybullet as p

    client = p.connect(p.DIRECT)
    try:
        for links, loads in ((128, True), (129, False)):
            body = "".join(f'<link name="l{i}">{INERTIAL}</link><joint name="j{i}" type="fixed"><parent link="l0"/>'
                           f'<child link="l{i}"/></joint>\n' for i in range(1, links))
            urdf = tmp_path / f"chain{links}.urdf"
            urdf.write_text(f'<?xml version="1.0"?>\n<robot name="c"><link name="l0">{INERTIAL}</link>\n{body}</robot>\n')
            body_id = p.loadURDF(str(urdf), physicsClientId=client)
            assert p.getNumJoints(body_id, physicsClientId=client) == links - 1
            if loads:
                p.getLinkState(body_id, links - 2, physicsClientId=client)
            else:
                with pytest.raises(p.error, match="getLinkState failed"):
                    p.getLinkState(body_id, 0, physicsClientId=client)
    finally:
        p.disconnect(client)
