"""The folding chair's URDF: real dimensions, two limited hinges, named configurations,
variants from ChairDims, and self-collision between parent and child links."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pybullet as p
import pytest

from foldenv.model.articulated import ArticulatedObject
from foldenv.model.chair import (
    REAR_LEG_JOINT,
    SEAT_JOINT,
    ChairDims,
    chair_urdf,
    named_configurations,
    write_chair_urdf,
)
from foldenv.model.robots import load_robot
from foldenv.model.task import DEFAULT_GRASPS, ConfigError, ObjectSpec, Scene, task_from_dict

PR2 = load_robot()
HOME = {arm: PR2.arm(arm).home for arm in PR2.arm_names}
from foldenv.sim.world import World


def aabb(world: World, link: str) -> np.ndarray:
    """(min, max) corners of a chair link's collision boxes (pybullet pads them by ~1 mm)."""
    return np.array(p.getAABB(world.object_body, world.object_links[link], physicsClientId=world.client))


def test_default_dimensions(world):
    seat = aabb(world, "seat")
    back = aabb(world, "back_frame")
    legs = aabb(world, "rear_legs")
    assert seat[1, 2] == pytest.approx(0.45, abs=0.005), "seat top 0.45 m above the floor"
    assert seat[1, 0] - seat[0, 0] == pytest.approx(0.40, abs=0.01), "seat 0.40 m deep"
    assert seat[1, 1] - seat[0, 1] == pytest.approx(0.40, abs=0.01), "seat 0.40 m wide"
    assert back[1, 2] == pytest.approx(0.80, abs=0.01), "back frame 0.80 m high"
    assert back[0, 2] == pytest.approx(0.0, abs=0.01), "front feet on the floor"
    assert legs[0, 2] == pytest.approx(0.0, abs=0.01), "rear feet on the floor"
    assert back[1, 1] - back[0, 1] == pytest.approx(0.44, abs=0.01)
    assert legs[1, 1] - legs[0, 1] == pytest.approx(0.52, abs=0.01), "rear legs outside the back frame"
    # The rear feet stand rear_leg_spread behind the front feet.
    assert legs[0, 0] == pytest.approx(-0.40, abs=0.02)


def test_two_revolute_joints_with_limits(world):
    obj = world.obj
    assert sorted(obj.joint_names) == sorted([SEAT_JOINT, REAR_LEG_JOINT])
    assert obj.link_names == {"back_frame", "seat", "rear_legs"}
    assert obj.base_link == "back_frame"
    children = {j.name: (j.parent, j.child) for j in obj.joints}
    assert children[SEAT_JOINT] == ("back_frame", "seat")
    assert children[REAR_LEG_JOINT] == ("back_frame", "rear_legs")
    dims = ChairDims()
    for j, name in zip(world.object_joints, obj.joint_names):
        info = p.getJointInfo(world.object_body, j, physicsClientId=world.client)
        assert info[1].decode() == name
        assert info[2] == p.JOINT_REVOLUTE
        lo, hi = info[8], info[9]
        assert lo == pytest.approx(0.0) and hi == pytest.approx(dims.limits()[name][1], abs=1e-4)
        assert 1.0 < hi < math.pi
    with pytest.raises(ValueError, match="outside its limits"):
        obj.values({SEAT_JOINT: 3.0})
    with pytest.raises(ValueError, match="unknown joint"):
        obj.values({"knee": 0.1})


@pytest.mark.parametrize("name", ["unfolded", "folded"])
def test_named_configurations_free_and_within_limits(world, name):
    obj = world.obj
    q = obj.values(name)
    assert np.all(np.asarray(q) >= obj.lower) and np.all(np.asarray(q) <= obj.upper)
    world.set_object(q)
    assert world.get_object() == pytest.approx(q)
    assert world.collision() is None


def test_folded_is_compact(world):
    """Folded, the seat and the rear legs stand up near the back frame: the chair's footprint shrinks."""
    depth = {}
    for name in ("unfolded", "folded"):
        world.set_object(world.obj.values(name))
        boxes = np.array([aabb(world, link) for link in ("back_frame", "seat", "rear_legs")])
        depth[name] = boxes[:, 1, 0].max() - boxes[:, 0, 0].min()
        seat = aabb(world, "seat")
        if name == "folded":
            assert seat[1, 2] - seat[0, 2] > 0.35, "the folded seat stands up"
    assert depth["folded"] < 0.7 * depth["unfolded"], depth


def test_folded_is_fully_folded(world):
    """Folded, the seat and the rear legs lie parallel to the back frame, their tubes and panel
    a centimetre or two from it (a real folding chair closes flat), at their joints' upper
    limits, and nothing of the chair passes through anything."""
    obj = world.obj
    q = obj.values("folded")
    assert np.allclose(q, obj.upper)
    world.set_object(q)
    assert world.collision() is None
    poses = obj.link_poses(q)
    tilt = ChairDims().back_tilt
    frame_up = np.array([-math.sin(tilt), 0.0, math.cos(tilt)])  # along the back frame's tubes
    seat_depth = poses["seat"][:3, 0]  # the seat's hinge-to-front-edge direction
    legs_up = -poses["rear_legs"][:3, 2]  # the legs run along their link's -z: hinge to feet
    assert float(seat_depth @ frame_up) == pytest.approx(1.0, abs=1e-6)
    assert float(legs_up @ frame_up) == pytest.approx(1.0, abs=1e-6)
    c = world.client
    for link in ("seat", "rear_legs"):
        gap = min(pt[8] for pt in p.getClosestPoints(world.object_body, world.object_body, 0.1, world.object_links["back_frame"],
                                                     world.object_links[link], physicsClientId=c))
        assert 0.005 < gap < 0.02, (link, gap)


def test_pinocchio_link_poses_match_pybullet(world, rng):
    obj = world.obj
    for _ in range(10):
        q = rng.uniform(obj.lower, obj.upper)
        world.set_object(q)
        poses = obj.link_poses(q)
        for link in obj.link_names:
            assert np.abs(world.object_link_pose(link) - poses[link]).max() < 1e-6, link


def test_variants_change_the_geometry(tmp_path):
    tall = ChairDims(seat_height=0.50, seat_depth=0.36, back_height=0.90)
    assert chair_urdf(tall) != chair_urdf(ChairDims())
    path = write_chair_urdf(tall, tmp_path)
    assert path.exists() and write_chair_urdf(tall, tmp_path) == path  # named by content, written once
    scene = Scene(ObjectSpec(DEFAULT_GRASPS, tall))
    with World(scene) as w:
        w.set_robot(HOME["right"] + HOME["left"])
        seat = aabb(w, "seat")
        back = aabb(w, "back_frame")
        assert seat[1, 2] == pytest.approx(0.50, abs=0.005)
        assert seat[1, 0] - seat[0, 0] == pytest.approx(0.36, abs=0.01)
        assert back[1, 2] == pytest.approx(0.90, abs=0.01)
        for name, q in named_configurations(tall).items():
            w.set_object(w.obj.values(q))
            assert w.collision() is None, name
    # The folded values follow the dimensions too.
    steep = ChairDims(back_tilt=0.20)
    assert steep.folded()[SEAT_JOINT] == pytest.approx(math.pi / 2 + 0.20, abs=1e-5)
    assert steep.folded()[REAR_LEG_JOINT] != ChairDims().folded()[REAR_LEG_JOINT]
    # rear_fold (old task files set it) is a stop before parallel.
    assert ChairDims(rear_fold=2.0).folded()[REAR_LEG_JOINT] == 2.0
    assert ArticulatedObject(chair_urdf(steep)).upper.max() == pytest.approx(max(steep.folded().values()), abs=1e-4)


@pytest.mark.parametrize("dims, match", [
    ({"seat_height": -0.45}, "seat_height must be > 0"),
    ({"seat_height": 0}, "seat_height must be > 0"),
    ({"tube": "thick"}, "tube must be a number, got 'thick'"),
    ({"back_height": float("nan")}, "back_height must be a finite number"),
    ({"seat_height": 0.75}, "seat_height=0.75 must be at least 0.2 below back_height"),
    ({"rear_width": 0.40}, "rear_width=0.4 must exceed frame_width"),
    ({"back_tilt": 1.2}, "back_tilt=1.2 rad must be under 45 degrees"),
    ({"frame_width": 0.04}, "frame_width=0.04 must exceed two tubes"),
    ({"legs": 4}, r"unknown chair dimension\(s\) \['legs'\]"),
])
def test_invalid_dims_give_clear_errors(dims, match):
    with pytest.raises(ValueError, match=match):
        ChairDims.from_dict(dims, "test.yaml: object.dims")
    try:
        ChairDims.from_dict(dims, "test.yaml: object.dims")
    except ValueError as exc:
        assert str(exc).startswith("test.yaml: object.dims: ")
    # The same through a task file, as a one-line ConfigError naming the field.
    with pytest.raises(ConfigError) as info:
        task_from_dict({"object": {"dims": dims}}, "test.yaml")
    name = next(iter(dims))
    assert str(info.value).startswith("test.yaml: object.dims") and name in str(info.value), str(info.value)


def test_invalid_dims_rejected_on_construction():
    with pytest.raises(ValueError, match="seat_depth must be > 0"):
        ChairDims(seat_depth=-0.1)
    with pytest.raises(ValueError, match="rear_width"):
        replace(ChairDims(), rear_width=0.3)


def test_seat_forced_past_its_limit_hits_the_back_frame(world):
    """Parent/child pairs are checked: the seat folded beyond its stop passes into the back frame."""
    obj = world.obj
    seat = obj.joint_names.index(SEAT_JOINT)
    q = list(obj.values("unfolded"))
    q[seat] = obj.upper[seat] + 0.3
    world.set_object(q)  # pybullet's reset ignores the limit
    assert world.collision() == "object self-collision back_frame / seat"
    q[seat] = obj.upper[seat]
    world.set_object(q)
    assert world.collision() is None


def test_rear_legs_forced_past_limits(world):
    obj = world.obj
    legs = obj.joint_names.index(REAR_LEG_JOINT)
    q = list(obj.values("unfolded"))
    q[legs] = -0.3  # swung forward below zero: the rear feet go through the floor
    world.set_object(q)
    r = world.collision()
    assert r is not None and r.startswith("object rear_legs below the floor ("), r
    q[legs] = 2.6  # past the stop, into the back frame
    world.set_object(q)
    assert world.collision() == "object self-collision back_frame / rear_legs"


def test_masses_and_centres_of_mass_from_the_geometry(world):
    """Steel tubes and a plywood panel: a chair of a few kg whose hinges feel gravity."""
    from foldenv.model.chair import STEEL_DENSITY, STEEL_WALL, WOOD_DENSITY

    d = ChairDims()
    c = world.client
    mass = {n: p.getDynamicsInfo(world.object_body, i, physicsClientId=c)[0] for n, i in world.object_links.items()}
    seat = WOOD_DENSITY * d.seat_depth * d.seat_width * d.seat_thickness
    assert mass["seat"] == pytest.approx(seat, rel=1e-4)
    tube_per_m = STEEL_DENSITY * (d.tube ** 2 - (d.tube - 2 * STEEL_WALL) ** 2)
    legs = tube_per_m * (2 * d.rear_leg_length + 2 * (d.rear_width - 2 * d.tube))
    assert mass["rear_legs"] == pytest.approx(legs, rel=1e-4)
    # pybullet gives a fixed base no mass: read the back frame's inertial from the URDF.
    import xml.etree.ElementTree as ET

    for link in ET.fromstring(chair_urdf(d)).iter("link"):
        el = link.find("inertial")
        m = float(el.find("mass").get("value"))
        i = {k: float(v) for k, v in el.find("inertia").attrib.items()}
        tensor = np.array([[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]], [i["ixz"], i["iyz"], i["izz"]]])
        moments = np.linalg.eigvalsh(tensor)
        assert np.all(moments > 0) and 2 * moments.max() <= moments.sum() + 1e-9, (link.get("name"), moments)
        if link.get("name") == "back_frame":
            mass["back_frame"] = m
            com = [float(v) for v in el.find("origin").get("xyz").split()]
            assert com[1] == pytest.approx(0.0, abs=1e-6) and 0.3 < com[2] < 0.6 and com[0] < 0, com
        else:
            assert m == pytest.approx(mass[link.get("name")], rel=1e-4)
    assert 3.0 < sum(mass.values()) < 9.0, mass
    # Gravity torques at rest (inverse dynamics): each hinge carries its link's weight times the
    # horizontal lever of its centre of mass, which now lies off the hinge axis.
    q = [0.0] * len(world.object_joints)
    p.setGravity(0, 0, -9.81, physicsClientId=c)
    try:
        tau = p.calculateInverseDynamics(world.object_body, q, q, q, physicsClientId=c)
    finally:
        p.setGravity(0, 0, 0, physicsClientId=c)
    seat_com_x = d.seat_depth / 2 + 0.01  # the panel's middle, in front of the hinge
    names = [p.getJointInfo(world.object_body, j, physicsClientId=c)[1].decode() for j in sorted(world.object_joints)]
    seat_tau = abs(tau[names.index(SEAT_JOINT)])
    assert seat_tau == pytest.approx(seat * 9.81 * seat_com_x, rel=0.02)
    assert abs(tau[names.index(REAR_LEG_JOINT)]) > 0.5
