"""The grasp list loader: the shipped list, and every malformed entry caught by name."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest

from foldenv.model.grasps import ConfigError, GraspPoint, load_grasps, pose_matrix
from foldenv.model.task import DEFAULT_GRASPS

LINKS = frozenset({"back_frame", "seat", "rear_legs"})


def test_shipped_grasps():
    grasps = load_grasps(DEFAULT_GRASPS, LINKS)
    assert len(grasps) >= 12
    per_link = Counter(g.link for g in grasps.values())
    assert set(per_link) == set(LINKS), per_link
    assert all(n >= 3 for n in per_link.values()), per_link
    for gid, g in grasps.items():
        assert isinstance(g, GraspPoint) and g.id == gid
        T = g.pose()
        assert T.shape == (4, 4)
        assert np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
        assert np.linalg.det(T[:3, :3]) == pytest.approx(1.0)
        assert np.all(np.abs(g.xyz) < 1.0), "grasp points lie on the chair"


def test_grasp_points_lie_on_their_link(world):
    """Each tool-frame point sits on (within 3 cm of) its link's collision boxes."""
    import pybullet as p


    grasps = world.scene.grasps
    for gid, g in grasps.items():
        T = world.obj.link_pose(world.get_object(), g.link) @ g.pose()
        lo, hi = p.getAABB(world.object_body, world.object_links[g.link], physicsClientId=world.client)
        d = np.maximum(0, np.maximum(np.array(lo) - T[:3, 3], T[:3, 3] - np.array(hi)))
        assert np.linalg.norm(d) < 0.03, f"{gid} is {np.linalg.norm(d):.3f} m off {g.link}"


def test_pose_matrix_is_urdf_rpy():
    T = pose_matrix((1, 2, 3), (0.0, 0.0, math.pi / 2))
    assert np.allclose(T[:3, 0], [0, 1, 0], atol=1e-12) and np.allclose(T[:3, 3], [1, 2, 3])
    T = pose_matrix((0, 0, 0), (0.3, -0.2, 0.1))
    rz, ry, rx = (pose_matrix((0, 0, 0), v)[:3, :3] for v in ((0, 0, 0.1), (0, -0.2, 0), (0.3, 0, 0)))
    assert np.allclose(T[:3, :3], rz @ ry @ rx)


GOOD = "  - {id: g0, link: seat, xyz: [0.1, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}\n"


def write(tmp_path, entries: str, name: str = "grasps.yaml"):
    path = tmp_path / name
    path.write_text("grasps:\n" + GOOD + entries)
    return path


@pytest.mark.parametrize("entry, field, match", [
    ("  - {id: g1, link: armrest, xyz: [0, 0, 0], rpy: [0, 0, 0]}\n", "grasps[1] (id 'g1'): link", "unknown link 'armrest'"),
    ("  - {id: g1, link: seat, xyz: [0, 0], rpy: [0, 0, 0]}\n", "grasps[1].xyz", r"must have at least 3 item\(s\), got \[0, 0\]"),
    ("  - {id: g1, link: seat, xyz: [0, 0, 0, 1], rpy: [0, 0, 0]}\n", "grasps[1].xyz", r"must have at most 3 item\(s\)"),
    ("  - {id: g1, link: seat, xyz: 'here', rpy: [0, 0, 0]}\n", "grasps[1].xyz", "must be a list, got 'here'"),
    ("  - {id: g1, link: seat, xyz: [0, a, 0], rpy: [0, 0, 0]}\n", "grasps[1].xyz[1]", "must be a number, got 'a'"),
    ("  - {id: g1, link: seat, xyz: [0, '0.5', 0], rpy: [0, 0, 0]}\n", "grasps[1].xyz[1]", "must be a number, got '0.5'"),
    ("  - {id: g1, link: seat, xyz: [0, 0, 0], rpy: [0, .nan, 0]}\n", "grasps[1].rpy[1]", "must be a finite number, got nan"),
    ("  - {id: g1, link: seat, xyz: [0, 0, .inf], rpy: [0, 0, 0]}\n", "grasps[1].xyz[2]", "must be a finite number, got inf"),
    ("  - {id: g1, link: seat, xyz: [0, 0, 0]}\n", "grasps[1].rpy", "required"),
    ("  - {id: g0, link: seat, xyz: [0, 0, 0], rpy: [0, 0, 0]}\n", "grasps[1] (id 'g0')", "duplicate id"),
    ("  - {id: g1, link: seat, xyz: [0, 0, 0], rpy: [0, 0, 0], width: 3}\n", "grasps[1].width",
     "unknown field; known: id, link, note, rpy, xyz"),
    ("  - {link: seat, xyz: [0, 0, 0], rpy: [0, 0, 0]}\n", "grasps[1].id", "required"),
    ("  - {id: 7, link: seat, xyz: [0, 0, 0], rpy: [0, 0, 0]}\n", "grasps[1].id", "must be a string, got 7"),
    ("  - {id: '', link: seat, xyz: [0, 0, 0], rpy: [0, 0, 0]}\n", "grasps[1].id", "must not be empty"),
    ("  - just a string\n", "grasps[1]", "must be a mapping, got 'just a string'"),
])
def test_bad_entries_name_file_and_entry(tmp_path, entry, field, match):
    path = write(tmp_path, entry)
    with pytest.raises(ConfigError, match=match) as info:
        load_grasps(path, LINKS)
    msg = str(info.value)
    assert msg.startswith(f"{path}: {field}: "), msg
    assert "\n" not in msg


def test_missing_file(tmp_path):
    path = tmp_path / "nowhere.yaml"
    with pytest.raises(ConfigError, match="not found") as info:
        load_grasps(path, LINKS)
    assert str(path) in str(info.value)


@pytest.mark.parametrize("text, match", [
    ("grasps: [\n", "not valid YAML"),
    ("grasps: []\n", r"grasps: must have at least 1 item\(s\), got \[\]"),
    ("- {id: g0}\n", "must be a mapping, got"),
    ("grasp: []\n", "grasp: unknown field; known: grasps, object"),
])
def test_bad_files(tmp_path, text, match):
    path = tmp_path / "g.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=match) as info:
        load_grasps(path, LINKS)
    assert str(path) in str(info.value)


def test_config_error_is_a_value_error():
    assert issubclass(ConfigError, ValueError)
