"""Robots from files: the PR2's file, a toy robot of other arm names and DoF, bad robot files,
and a grep that keeps robot names out of foldenv/, planners/ and training/."""

from __future__ import annotations

import io
import re
import tokenize
from pathlib import Path

import numpy as np
import pytest

from foldenv.core.assets import REPO_ROOT
from foldenv.core.loader import ConfigError
from foldenv.model.grasp_generation import gripper_geometry
from foldenv.model.gripper import calibration_of
from foldenv.model.robots import RobotModel, load_robot
from foldenv.model.task import load_task

PR2_FILE = (REPO_ROOT / "configs" / "robots" / "pr2.yaml").resolve()  # load_robot resolves the configs symlink


def test_the_pr2_file():
    pr2 = load_robot()
    assert pr2.file == PR2_FILE and pr2.name == "pr2"
    assert pr2.arm_names == ("right", "left") and pr2.dof == 14
    assert pr2.slot("left") == slice(7, 14) and pr2.joint_names[7] == "l_shoulder_pan_joint"
    assert pr2.arm("right").continuous == (4, 6), "forearm and wrist roll are continuous in the URDF"
    assert pr2.locked == {"torso_lift_joint": 0.15} and pr2.torso_joint == "torso_lift_joint"
    g = pr2.arm("right").gripper
    assert g.joint == "r_gripper_l_finger_joint" and g.palm_link == "r_gripper_palm_link"
    assert len(g.followers) >= 4 and any(m == -1 for _, m, _ in g.followers), "the mimic tags drive the other fingers"
    assert (g.lower, g.upper) == (0.0, 0.548)
    assert g.hand == ((-0.30, -0.05, -0.024), (-0.055, 0.05, 0.024)) and g.flip_equivalent
    assert len(pr2.disabled_pairs) > 1000
    assert "r_gripper_l_finger_tip_link" in pr2.arm("right").links and "base_link" not in pr2.arm_links()
    q = tuple(float(i) for i in range(14))
    assert pr2.split(q)["left"] == q[7:] and pr2.joined(q, "right", [0.5] * 7)[:8] == (0.5,) * 7 + (7.0,)
    assert load_robot("configs/robots/pr2.yaml") is pr2, "loaded once per process"


# A toy robot: two arms of other names and DoF (3 and 4 joints), prismatic fingers with box pads --------
def _arm_urdf(side: str, y: float, n: int) -> str:
    links, joints, parent = [], [], "base"
    for k in range(n):
        link = f"{side}_link{k}"
        links.append(f'<link name="{link}"><collision><origin xyz="0 0 0.1"/><geometry><box size="0.04 0.04 0.2"/>'
                     f'</geometry></collision></link>')
        origin = f"0 {y} 0.5" if k == 0 else "0 0 0.2"
        axis = "0 0 1" if k % 2 == 0 else "0 1 0"
        kind = 'type="continuous"' if k == n - 1 else 'type="revolute"'
        limit = "" if k == n - 1 else '<limit lower="-2.5" upper="2.5" effort="10" velocity="1"/>'
        joints.append(f'<joint name="{side}_j{k}" {kind}><parent link="{parent}"/><child link="{link}"/>'
                      f'<origin xyz="{origin}"/><axis xyz="{axis}"/>{limit}</joint>')
        parent = link
    links.append(f'<link name="{side}_tool"/>')
    joints.append(f'<joint name="{side}_tool_joint" type="fixed"><parent link="{parent}"/><child link="{side}_tool"/>'
                  f'<origin xyz="0 0 0.25" rpy="0 -1.5707963 0"/></joint>')
    for finger, sign in (("a", 1), ("b", -1)):
        links.append(f'<link name="{side}_pad_{finger}"><collision><origin xyz="0 {sign * 0.0025} 0"/>'
                     f'<geometry><box size="0.04 0.005 0.02"/></geometry></collision></link>')
        mimic = "" if sign == 1 else f'<mimic joint="{side}_finger_a" multiplier="-1" offset="0"/>'
        joints.append(f'<joint name="{side}_finger_{finger}" type="prismatic"><parent link="{side}_tool"/>'
                      f'<child link="{side}_pad_{finger}"/><origin xyz="0 {sign * 0.005} 0"/><axis xyz="0 1 0"/>'
                      f'<limit lower="0" upper="0.03" effort="10" velocity="0.1"/>{mimic}</joint>')
    return "".join(links + joints)


TOY_URDF = ('<robot name="toy"><link name="base"><collision><origin xyz="0 0 0.2"/><geometry><box size="0.3 0.3 0.4"/>'
            '</geometry></collision></link><link name="lift"/><joint name="lift_joint" type="prismatic">'
            '<parent link="base"/><child link="lift"/><axis xyz="0 0 1"/>'
            '<limit lower="0" upper="0.2" effort="10" velocity="0.1"/></joint>'
            + _arm_urdf("port", 0.3, 3) + _arm_urdf("starboard", -0.3, 4) + "</robot>")

TOY_FILE = """\
name: toy
urdf: toy.urdf
base_link: base
base_height: 0.05
placement: {x: -0.2, y: -0.9, yaw: 1.5708}
locked: {lift_joint: 0.1}
arms:
  port:
    joints: [port_j0, port_j1, port_j2]
    tool_frame: port_tool
    tool_axes: {approach: x, closing: y}
    home: [0.0, 0.3, 0.0]
    gripper: {joint: port_finger_a, pad_links: [port_pad_a, port_pad_b]}
  starboard:
    joints: [starboard_j0, starboard_j1, starboard_j2, starboard_j3]
    tool_frame: starboard_tool
    home: [0.0, 0.3, -0.2, 0.0]
    gripper: {joint: starboard_finger_a, pad_links: [starboard_pad_a, starboard_pad_b]}
"""


@pytest.fixture(scope="module")
def toy(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("toy")
    (d / "toy.urdf").write_text(TOY_URDF)
    (d / "toy.yaml").write_text(TOY_FILE)
    return d / "toy.yaml"


def test_a_toy_robot_of_other_arms_and_dof(toy):
    m = load_robot(toy)
    assert m.arm_names == ("port", "starboard") and m.dof == 7
    assert m.slot("starboard") == slice(3, 7) and m.arm("starboard").continuous == (3,)
    assert m.home_q() == (0.0, 0.3, 0.0, 0.0, 0.3, -0.2, 0.0)
    assert [n for n, _, _ in m.arm("port").gripper.linkage()] == ["port_finger_a", "port_finger_b"]
    # Prismatic fingers on box pads: the measured gap is the boxes' (10 mm + 2 x the joint value).
    cal = calibration_of(m.arm("port").gripper)
    for q in (0.0, 0.01, 0.02, 0.03):
        assert cal.gap(q) == pytest.approx(0.01 + 2 * q, abs=1e-6)
    geo = gripper_geometry(m.arm("starboard").gripper)
    assert geo.max_opening == pytest.approx(0.07, abs=1e-6)
    assert geo.pad(geo.max_opening)[0] == pytest.approx((-0.02, 0.0195), abs=6e-4)


def test_fingers_that_open_toward_the_lower_limit(tmp_path):
    """The toy's pads moved out and driven inward: the value that opens is measured, not assumed."""
    urdf = TOY_URDF
    for side in ("port", "starboard"):
        for finger, sign in (("a", 1), ("b", -1)):
            urdf = urdf.replace(f'<child link="{side}_pad_{finger}"/><origin xyz="0 {sign * 0.005} 0"/><axis xyz="0 1 0"/>',
                                f'<child link="{side}_pad_{finger}"/><origin xyz="0 {sign * 0.035} 0"/><axis xyz="0 -1 0"/>')
    assert urdf.count('axis xyz="0 -1 0"') == 4
    (tmp_path / "toy.urdf").write_text(urdf)
    (tmp_path / "toy.yaml").write_text(TOY_FILE)
    cal = calibration_of(load_robot(tmp_path / "toy.yaml").arm("port").gripper)
    assert cal.open == 0.0 and cal.gap(0.0) == pytest.approx(0.07, abs=1e-6) and cal.gap(0.03) == pytest.approx(0.01, abs=1e-6)
    assert cal.angle_for_gap(0.03) == pytest.approx(0.02, abs=1e-6)


def test_the_toy_robot_in_a_task_world_and_env(toy, tmp_path):
    """The task names the toy robot; world, kinematics, stance graph and env take its arms and DoF."""
    from foldenv.envs.fold_chair import FoldChairEnv
    from foldenv.graph.reachability import Reachability
    from foldenv.sim.world import World

    task_file = tmp_path / "task.yaml"
    task_file.write_text(f"robot: {{file: {toy}, joints: {{lift_joint: 0.05}}}}\n")
    task = load_task(task_file)
    assert task.scene.robot.x == -0.2 and dict(task.scene.robot.joints) == {"lift_joint": 0.05}
    assert task.scene.robot_base_position() == [-0.2, -0.9, 0.05], "the base at its file's height"
    with World(task.scene) as w:
        reach = Reachability(w)
        rng = np.random.default_rng(0)
        for arm in ("port", "starboard"):
            k = reach.arms[arm]
            assert k.dof == len(k.lower) == (3 if arm == "port" else 4)
            for _ in range(5):  # pinocchio and pybullet agree on the toy's tool frames
                q = k.sample(rng)
                w.set_arm(arm, q)
                assert np.abs(w.tool_pose(arm) - k.fk(q)).max() < 1e-6
        assert len(w.get_robot()) == 7 and set(w.fits) == {"port", "starboard"}
    env = FoldChairEnv(tasks=str(task_file), mask="legal")
    try:
        G, J = len(env.grasp_ids), len(env.joint_names)
        assert env.action_space.n == 2 * (1 + G) + 2 * J
        assert env.action_names[0] == "port gripper: release" and env.action_names[1 + G] == "starboard gripper: release"
        obs, info = env.reset(seed=0)
        assert obs.shape == (4 * J + 2 * (G + 1) + 7 + 1,) and info["stance"] == "port:free starboard:free"
        obs, _, _, _, info = env.step(2 + G)  # starboard: its first grasp point (checked, cannot fail loudly)
        assert env.observation_space.contains(obs) and (info["failure"] is None) == (info["transition"] == "grasp")
    finally:
        env.close()


# Bad robot files --------------------------------------------------------------------------
PR2_TEXT = PR2_FILE.read_text()
ROBOT_TEXTS = {"pr2": PR2_TEXT, "baxter": (REPO_ROOT / "configs" / "robots" / "baxter.yaml").read_text()}
URDF = "example-robot-data/robots/pr2_description/urdf/pr2.urdf"


@pytest.mark.parametrize("robot, old, new, field, what", [
    ("pr2", "r_elbow_flex_joint,", "r_elbow_bend_joint,", "arms.right.joints[3]", "'r_elbow_bend_joint' is no joint of pr2.urdf"),
    ("pr2", "tool_frame: l_gripper_tool_frame", "tool_frame: l_hand", "arms.left.tool_frame", "'l_hand' is no link"),
    ("pr2", "home: [-1.6, -0.2, -1.5, -1.7, 0.0, -0.8, 0.0]", "home: [-1.6, -0.2]", "arms.right.home",
     "has 2 values for 7 joints"),
    ("pr2", "home: [-1.6, -0.2, -1.5, -1.7, 0.0, -0.8, 0.0]", "home: [-1.6, -0.2, -1.5, 1.7, 0.0, -0.8, 0.0]",
     "arms.right.home[3]", "1.7 is outside r_elbow_flex_joint's limits"),
    ("pr2", f"urdf: {URDF}", "urdf: robots/nowhere.urdf", "urdf", "file not found: robots/nowhere.urdf"),
    ("pr2", "locked: {torso_lift_joint: 0.15}", "locked: {torso_lift_joint: 0.5}", "locked.torso_lift_joint",
     "must be within torso_lift_joint's limits [0, 0.31], got 0.5"),
    ("pr2", "locked: {torso_lift_joint: 0.15}", "locked: {torso_joint: 0.1}", "locked.torso_joint", "no joint of pr2.urdf"),
    ("pr2", "pad_links: [l_gripper_l_finger_tip_link,", "pad_links: [l_pad,", "arms.left.gripper.pad_links[0]", "'l_pad'"),
    ("pr2", "pad_links: [l_gripper_l_finger_tip_link,", "pad_links: [r_gripper_l_finger_tip_link,",
     "arms.left.gripper.pad_links[0]", "does not move with the left arm"),
    ("pr2", "joint: l_gripper_l_finger_joint", "joint: l_gripper_palm_joint", "arms.left.gripper.joint", "cannot move"),
    ("pr2", "base_link: base_footprint", "base_link: base_plate", "base_link", "'base_plate' is no link"),
    ("pr2", "base_link: base_footprint", "base_link: torso_lift_link", "base_link",
     "torso_lift_link is not the root link of pr2.urdf (base_footprint)"),
    ("pr2", "tool_axes: {approach: x, closing: y}\n    home: [1.6", "tool_axes: {approach: x, closing: x}\n    home: [1.6",
     "arms.left.tool_axes", "approach and closing must be different axes"),
    ("pr2", "tool_axes: {approach: x, closing: y}\n    home: [1.6", "tool_axes: {approach: w}\n    home: [1.6",
     "arms.left.tool_axes.approach", "must be one of"),
    ("pr2", "joints: [l_shoulder_pan_joint,", "joints: [r_shoulder_pan_joint,", "arms.left.joints[0]",
     "already a joint of arm right"),
    ("pr2", "l_wrist_flex_joint, l_wrist_roll_joint]", "l_wrist_roll_joint, l_wrist_flex_joint]", "arms.left.joints[6]",
     "does not follow"),
    ("pr2", "torso: torso_lift_joint", "torso: head_pan_joint", "torso", "not one of the locked joints"),
    ("pr2", "hand: {lo: [-0.30, -0.05, -0.024], hi: [-0.055, 0.05, 0.024]}\n      flip",
     "hand: {lo: [-0.30, -0.05, -0.024], hi: [-0.055, -0.06, 0.024]}\n      flip", "arms.right.gripper.hand",
     "must be below hi"),
    ("pr2", "flip_equivalent: true", "flip_equivalent: 'yes'", "arms.right.gripper.flip_equivalent", "must be true or false"),
    ("baxter", "right_e0, right_e1,", "right_e0, right_e2,", "arms.right.joints[3]", "'right_e2' is no joint of baxter.urdf"),
    ("baxter", "home: [0.8, -1.2, -1.19, 2.2,", "home: [0.8, -1.2, -1.19, 2.7,", "arms.left.home[3]",
     "2.7 is outside left_e1's limits"),
    ("baxter", "base_height: 0.926", "base_height: -0.1", "base_height", "must be >= 0, got -0.1"),
    ("baxter", "tool_offset: {xyz: [0.0, 0.0, -0.015], rpy", "tool_offset: {xyz: [0.0, -0.015], rpy",
     "arms.right.tool_offset.xyz[2]", "required"),
    ("baxter", "tool_frame: left_gripper", "tool_frame: left_grip", "arms.left.tool_frame", "'left_grip' is no link"),
])
def test_bad_robot_file(tmp_path, robot, old, new, field, what):
    """One mistake in a shipped robot file (PR2 or Baxter): one line naming the file and field."""
    text = ROBOT_TEXTS[robot]
    assert old in text, old
    path = tmp_path / "robot.yaml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(ConfigError) as e:
        RobotModel(path)
    msg = str(e.value)
    assert msg.startswith(f"{path}: {field}: ") and what in msg and "\n" not in msg, msg


def test_robot_file_structure_errors(tmp_path):
    path = tmp_path / "robot.yaml"
    for text, field, what in (
            ("name: r\nurdf: x\nbase_link: b\narms: {}\n", "arms", "at least 1 item"),
            (PR2_TEXT.replace("    joints: [r_shoulder_pan_joint, r_shoulder_lift_joint, r_upper_arm_roll_joint, "
                              "r_elbow_flex_joint,\n             r_forearm_roll_joint, r_wrist_flex_joint, "
                              "r_wrist_roll_joint]", "    joints: []"), "arms.right.joints", "at least 1 item"),
            (PR2_TEXT.replace("name: pr2\n", "name: pr2\ncolour: white\n"), "colour", "unknown field")):
        path.write_text(text)
        with pytest.raises(ConfigError) as e:
            RobotModel(path)
        assert str(e.value).startswith(f"{path}: {field}: ") and what in str(e.value), str(e.value)
    with pytest.raises(ConfigError, match="robot file not found"):
        load_robot(tmp_path / "none.yaml")


def test_a_joint_without_limits_is_refused(tmp_path):
    (tmp_path / "toy.urdf").write_text(TOY_URDF.replace('<limit lower="-2.5" upper="2.5" effort="10" velocity="1"/>',
                                                        "", 1))
    (tmp_path / "toy.yaml").write_text(TOY_FILE)
    with pytest.raises(ConfigError) as e:
        RobotModel(tmp_path / "toy.yaml")
    assert str(e.value) == f"{tmp_path / 'toy.yaml'}: arms.port.joints[0]: port_j0 has no limits in toy.urdf"


# No robot name in the code ----------------------------------------------------------------
SIDES = re.compile(r"^(r|l|left|right)_")
GENERIC = {"base_link"}  # a URDF convention any object or robot may use, not a robot's own name
# Baxter's body links are plain words (`base`, `torso`, `head`, `display`) that any text may use.
GENERIC |= {"base", "torso", "head", "display", "screen", "pedestal"}


def _robot_names() -> set[str]:
    """Every joint and link name of the shipped robots' URDFs and every name their files give, with
    the side-free stems of the sided ones (`r_shoulder_pan_joint` -> `shoulder_pan`)."""
    import yaml

    names: set[str] = set()
    for f in sorted((REPO_ROOT / "configs" / "robots").glob("*.yaml")):
        m = load_robot(f)
        names |= set(m.urdf_joints) | set(m.urdf_links) | set(m.locked) | {m.base_link}

        def strings(x):
            if isinstance(x, dict):
                for v in x.values():  # the keys are the schema's (and locked joints, named above)
                    yield from strings(v)
            elif isinstance(x, list):
                for v in x:
                    yield from strings(v)
            elif isinstance(x, str):
                yield x
        names |= {s for s in strings(yaml.safe_load(f.read_text())) if "_" in s and "/" not in s}
    stems = set()
    for n in names:
        stem = re.sub(r"_(joint|link|frame)$", "", SIDES.sub("", n))
        if stem != n and len(stem) >= 8 and "_" in stem:
            stems.add(stem)
    return (names | stems) - GENERIC


def _string_literals(path: Path) -> list[tuple[int, str]]:
    toks = tokenize.generate_tokens(io.StringIO(path.read_text()).readline)
    return [(t.start[0], t.string) for t in toks if t.type == tokenize.STRING]


def test_no_robot_names_in_the_code():
    """Robot joint, link and frame names live in configs/robots/ and foldenv/robots.py only (the chair
    generator's own names are the object's business). Searched in string literals, f-strings included."""
    names = _robot_names()
    assert {"torso_lift_joint", "shoulder_pan", "gripper_tool", "r_gripper_l_finger_tip_link"} <= names
    pattern = re.compile(r"(?<![A-Za-z0-9])(" + "|".join(sorted(map(re.escape, names), key=len, reverse=True))
                         + r")(?![A-Za-z0-9])")
    found = []
    for folder in ("foldenv", "planners", "training"):
        for path in sorted((REPO_ROOT / folder).rglob("*.py")):
            if path.name == "robots.py":
                continue
            for line, text in _string_literals(path):
                # A side prefix glued to a name (f"{prefix}_gripper_tool_frame") counts too.
                for m in pattern.finditer(text.replace("}_", "} ")):
                    found.append(f"{path.relative_to(REPO_ROOT)}:{line}: {m.group(1)}")
    assert not found, "robot names in the code (move them to the robot file):\n" + "\n".join(found)


def test_a_bad_robot_file_stops_the_cli_with_one_line(tmp_path, capsys):
    from foldenv.cli.main import main

    robot = tmp_path / "robot.yaml"
    robot.write_text(PR2_TEXT.replace("tool_frame: r_gripper_tool_frame", "tool_frame: r_hand"))
    task = tmp_path / "task.yaml"
    task.write_text(f"robot: {{file: {robot}}}\n")
    assert main(["plan", "--task", str(task), "--no-render", "--out", str(tmp_path / "out")]) == 2
    cap = capsys.readouterr()
    lines = (cap.out + cap.err).strip().splitlines()
    assert len(lines) == 1 and f"{robot}: arms.right.tool_frame: 'r_hand' is no link of pr2.urdf" in lines[0], lines
