"""Grasp generation from link geometry, `grasps: auto`, `foldenv grasps`, and the robot's colours."""

from __future__ import annotations

import math
import re
import struct

import numpy as np
import pytest

from foldenv.cli.main import main
from foldenv.model.geometry import Box, Cylinder, Sphere, link_shapes
from foldenv.model.grasp_generation import GenerationSettings, NoGraspError, generate, generate_grasps, gripper_geometry
from foldenv.model.grasps import load_grasps
from foldenv.model.gripper import fit_grasps, grasp_problems
from foldenv.model.task import ConfigError, load_task

AUTO_TASK = "configs/tasks/fold_chair_auto.yaml"


def one_link(geometry: str, joint: bool = True) -> str:
    """A URDF: a fixed base plate (on a post) and, hinged above it, a link made of `geometry`."""
    return f"""<?xml version="1.0"?>
<robot name="part">
  <link name="base"><collision><origin xyz="0 0 0.3"/><geometry><box size="0.3 0.3 0.02"/></geometry></collision></link>
  <link name="part">{geometry}</link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="part"/>
    <origin xyz="0 0 0.6"/><axis xyz="0 1 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
</robot>
"""


def collision(inner: str, xyz: str = "0 0 0") -> str:
    return f'<collision name="c"><origin xyz="{xyz}"/><geometry>{inner}</geometry></collision>'


@pytest.fixture(scope="module")
def gripper():
    return gripper_geometry()


def part_grasps(urdf: str, gripper, **kw):
    return {g: gp for g, gp in generate_grasps(urdf, gripper, GenerationSettings(**kw)).items() if gp.link == "part"}


def test_box_gives_antipodal_pairs_across_the_faces_that_fit(gripper):
    # 30 mm thick, 200 mm wide, 400 mm tall: only the 30 mm faces fit the PR2's 90 mm opening.
    urdf = one_link(collision('<box size="0.03 0.2 0.4"/>'))
    grasps = part_grasps(urdf, gripper)
    assert len(grasps) >= 4
    fits = fit_grasps(grasps, urdf)
    for gid, g in grasps.items():
        R = g.pose()[:3, :3]
        assert abs(abs(R[0, 1]) - 1) < 1e-6, f"{gid}: the pads close across the 30 mm faces (link x)"
        assert fits[gid].width == pytest.approx(0.03, abs=1e-6) and not fits[gid].problems
        assert abs(R[:, 0] @ [1, 0, 0]) < 1e-4, "the approach lies in the face's plane"
    approaches = {tuple(np.round(g.pose()[:3, 0], 6)) for g in grasps.values()}
    assert len(approaches) >= 3, f"from several sides: {approaches}"
    # Along the 400 mm side, at the spacing.
    zs = sorted({round(g.xyz[2], 4) for g in grasps.values() if abs(g.pose()[1, 0]) > 0.99})
    assert len(zs) >= 2 and min(np.diff(zs)) == pytest.approx(0.25, abs=1e-6)


def test_box_wider_than_the_opening_gives_none(gripper, tmp_path):
    urdf = one_link(collision('<box size="0.12 0.2 0.4"/>'))
    assert part_grasps(urdf, gripper) == {}  # the base plate (20 mm) is still graspable
    thick = urdf.replace('size="0.3 0.3 0.02"', 'size="0.3 0.3 0.1"')
    with pytest.raises(NoGraspError, match="no grasp generated: no part fits between the pads"
                       ".*gripper opens 90 mm.*thinnest part is 100 mm"):
        generate(thick, gripper)
    # In a task file: a one-line error naming the file and the field.
    (tmp_path / "wide.urdf").write_text(thick)
    task = tmp_path / "task.yaml"
    task.write_text("object: {urdf: wide.urdf, grasps: auto, named: {unfolded: {hinge: 0}, folded: {hinge: 1}}}\n")
    with pytest.raises(ConfigError, match=rf"^{task}: object\.grasps: auto: no grasp generated"):
        load_task(task)


def test_cylinder_sphere_and_mesh_parts(gripper, tmp_path):
    cyl = one_link(collision('<cylinder radius="0.015" length="0.3"/>'))
    grasps = part_grasps(cyl, gripper)
    assert len(grasps) >= 4 and not grasp_problems(grasps, cyl)
    for g in grasps.values():  # closing across the diameter, the pads along the axis
        assert abs(g.pose()[2, 1]) < 1e-4
    assert {round(w.width, 4) for w in fit_grasps(grasps, cyl).values()} == {0.03}
    sph = one_link(collision('<sphere radius="0.02"/>'))
    grasps = part_grasps(sph, gripper)
    assert grasps and not grasp_problems(grasps, sph)
    # A mesh: a 30 x 30 x 200 mm bar as a binary STL, sampled on its surface.
    stl = tmp_path / "bar.stl"
    write_box_stl(stl, (0.03, 0.03, 0.2))
    mesh = one_link(collision('<mesh filename="bar.stl"/>'))
    made = [g for g in generate(mesh, gripper, base=tmp_path) if g.grasp.link == "part"]
    assert len(made) >= 4 and all(g.width == pytest.approx(0.03, abs=1e-4) for g in made)
    fits = fit_grasps({g.grasp.id: g.grasp for g in made}, mesh, base=tmp_path)
    assert all(not f.problems and f.width == pytest.approx(0.03, abs=1e-4) for f in fits.values())


def write_box_stl(path, size):
    h = np.array(size) / 2
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = [(a, b, c) for a, b, c, d in faces] + [(a, c, d) for a, b, c, d in faces]
    data = b"\0" * 80 + struct.pack("<I", len(tris))
    for t in tris:
        data += struct.pack("<12fH", 0, 0, 0, *corners[t[0]], *corners[t[1]], *corners[t[2]], 0)
    path.write_bytes(data)


def test_shapes_measure_lines_as_geometry_says():
    line = np.array([[0.0, -1.0, 0.0]])
    y = np.array([0.0, 1.0, 0.0])
    shapes = link_shapes(one_link(collision('<cylinder radius="0.02" length="0.3"/>')))["part"]
    assert isinstance(shapes[0], Cylinder)
    assert shapes[0].spans(line, y)[0] == pytest.approx([0.98, 1.02])
    assert shapes[0].spans(line + [0, 0, 0.2], y)[0] == pytest.approx([np.nan, np.nan], nan_ok=True)
    sph = link_shapes(one_link(collision('<sphere radius="0.02"/>')))["part"][0]
    assert isinstance(sph, Sphere) and sph.spans(line + [0.02 * math.sin(0.5), 0, 0], y)[0] == pytest.approx(
        [1 - 0.02 * math.cos(0.5), 1 + 0.02 * math.cos(0.5)])
    box = link_shapes(one_link(collision('<box size="0.03 0.2 0.4"/>', "0.1 0 0")))["part"][0]
    assert isinstance(box, Box) and box.spans(line + [0.1, 0, 0], y)[0] == pytest.approx([0.9, 1.1])
    with pytest.raises(ValueError, match="link part: c: mesh file not found"):
        link_shapes(one_link(collision('<mesh filename="missing.stl"/>')))


def test_unreadable_geometry_is_a_task_file_error(tmp_path):
    (tmp_path / "part.urdf").write_text(one_link(collision('<mesh filename="missing.stl"/>')))
    task = tmp_path / "task.yaml"
    task.write_text("object: {urdf: part.urdf, grasps: auto, named: {unfolded: {hinge: 0}, folded: {hinge: 1}}}\n")
    with pytest.raises(ConfigError, match=rf"^{task}: object\.grasps: auto: link part: c: mesh file not found: "):
        load_task(task)


def test_chair_grasps_are_deterministic_fit_the_gripper_and_are_fast(gripper, task):
    import time

    urdf = task.scene.object.urdf_text()
    t0 = time.perf_counter()
    a = generate(urdf, gripper, obj=task.scene.articulated)
    elapsed = time.perf_counter() - t0
    b = generate(urdf, gripper, obj=task.scene.articulated)
    assert a == b
    grasps = {g.grasp.id: g.grasp for g in a}
    fits = fit_grasps(grasps, urdf)
    assert all(f.width == pytest.approx(g.width, abs=1e-4) for g, f in zip(a, fits.values())), "widths as measured"
    assert {g.link for g in grasps.values()} == set(task.scene.articulated.link_names)
    assert grasp_problems(grasps, urdf) == []
    assert elapsed < 10.0, f"{elapsed:.1f} s (benchmarks/grasps.py reports the figure)"


def test_auto_task_loads_and_round_trips_through_a_grasp_file(tmp_path, capsys):
    task = load_task(AUTO_TASK)
    assert task.scene.object.auto_grasps and len(task.scene.grasps) >= 20
    assert task.to_dict()["object"]["grasps"] == "auto"
    out, image = tmp_path / "g" / "grasps.yaml", tmp_path / "g" / "grasps.png"
    assert main(["grasps", "--task", AUTO_TASK, "--out", str(out), "--image", str(image)]) == 0
    loaded = load_grasps(out, task.scene.articulated.link_names)
    assert loaded == task.scene.grasps
    text = capsys.readouterr().out
    assert f"generated {len(loaded)} grasps" in text and "reachable" in text
    import imageio.v2 as imageio

    img = imageio.imread(image)
    assert img.shape[0] >= 300 and img.shape[1] >= 3 * 400, "a panel per configuration"
    green = (img[..., 1] > 150) & (img[..., 0] < 100) & (img[..., 2] < 120)
    red = (img[..., 0] > 170) & (img[..., 1] < 60) & (img[..., 2] < 60)
    assert green.sum() > 50 and red.sum() > 50, "reachable and unreachable grasps are both drawn"


def test_grasps_command_bad_input(tmp_path, capsys):
    assert main(["grasps", "--task", str(tmp_path / "none.yaml")]) == 2
    err = capsys.readouterr().err.strip()
    assert "none.yaml" in err and "\n" not in err
    assert main(["grasps", "--at", "start,nowhere", "--no-image", "--out", str(tmp_path / "g.yaml")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.endswith("--at: unknown configuration 'nowhere'; known: start, half-way, goal, unfolded, folded"), err
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    with pytest.raises(SystemExit) as info:
        main(["grasps", "--out", f"{blocker}/grasps.yaml"])
    assert info.value.code == 2
    assert f"{blocker} is a file, not a folder" in capsys.readouterr().err


def test_robot_renders_in_its_urdf_colours(world):
    """The PR2's Blender-made arm meshes carry no normals: drawn as loaded they came out black."""
    img = world.render(320, 240, yaw=60, distance=2.5)
    black = (img.max(axis=2) < 25).mean()
    assert black < 0.01, f"{black:.1%} of the image is black"


@pytest.mark.parametrize("text, what", [
    ("object: {grasps: auto, grasp_generation: {spacing: 0}}\n", "object.grasp_generation.spacing: must be >= 0.01, got 0"),
    ("object: {grasps: auto, grasp_generation: {tilt: [0]}}\n", "object.grasp_generation.tilt: unknown field"),
    ("object: {grasp_generation: {spacing: 0.1}}\n", "object.grasp_generation: only for `grasps: auto`"),
    ("object: {grasps: autox}\n", "object.grasps: file not found"),
])
def test_generation_settings_in_a_task_file(tmp_path, text, what):
    path = tmp_path / "task.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match="^" + re.escape(f"{path}: {what}")):
        load_task(path)


def test_settings_shape_the_candidates_and_survive_a_plan_file(tmp_path, task):
    import json

    from foldenv.model.task import task_from_dict

    path = tmp_path / "task.yaml"
    path.write_text("object: {grasps: auto, grasp_generation: {max_per_link: 4, tilts: [0.0]}}\n")
    small = load_task(path)
    assert len(small.scene.grasps) == 4 * len(small.scene.articulated.link_names)
    again = task_from_dict(json.loads(json.dumps(small.to_dict())), "plan.json")
    assert again.scene.grasps == small.scene.grasps


def test_generated_grasps_plan_and_validate(tmp_path):
    """With `grasps: auto` the planner folds the seat part way and the plan replays as valid
    (the PR2 at the chair's right, as the robot file's placement put it before a task without
    robot.base let the planner choose)."""
    import json

    from foldenv.planning.plan_io import plan_document
    from foldenv.planning.plan_task import plan_task
    from foldenv.validate.replay import validate_plan

    path = tmp_path / "seat.yaml"
    path.write_text("object: {grasps: auto}\nrobot: {base: {x: -0.1, y: -0.72, yaw: 1.5708}}\n"
                    "goal: {seat_hinge: 1.0, rear_leg_hinge: 0.0}\n")
    result = plan_task(load_task(path), time_limit=60)
    assert result.solved, result.search.reason
    doc = json.loads(json.dumps(plan_document(result)))
    assert doc["task"]["object"]["grasps"] == "auto"
    assert any(s["kind"] == "fold" for s in doc["steps"])
    assert validate_plan(doc) == []
    # Pinned to the list it was planned with: other settings would generate other grasps (ids
    # then name other poses), but the embedded list is what the plan is replayed against.
    doc["task"]["object"]["grasp_generation"].update(tilts=[0.0], max_per_link=3)
    assert validate_plan(doc) == []
    del doc["grasps"]  # as a plan written before plans carried their grasps
    v = validate_plan(doc)
    assert v and "this plan embeds no grasp list, so its `grasps: auto` list was generated again" in v[0].what, v


def _mirrored(g):
    """A grasp's mirror image across the chair's middle plane (y = 0), as a rotation: approach
    and closing axes reflected, the third axis turned round."""
    T = g.pose()
    S, F = np.diag([1.0, -1.0, 1.0]), np.diag([1.0, 1.0, -1.0])
    return S @ T[:3, 3], S @ T[:3, :3] @ F


def test_the_chair_from_its_left_gets_the_mirror_image_of_its_right_sides_grasps(gripper, task):
    """The chair is symmetric about its middle: a robot at its left gets exactly the mirror
    images of the grasps a robot at its right gets (farthest-point selection alone is not
    symmetric: the left side lacked the low back-tube grasp the full fold needs), and the right
    side's list is the one generated with no robot in mind."""
    urdf, obj = task.scene.object.urdf_text(), task.scene.articulated
    plain = generate(urdf, gripper, obj=obj)
    right = generate(urdf, gripper, obj=obj, toward=(-0.1, -0.72, 0.0))
    left = generate(urdf, gripper, obj=obj, toward=(-0.1, 0.72, 0.0))
    assert right == plain and len(left) == len(right) == 36
    half_turn = np.diag([1.0, -1.0, -1.0])  # the PR2's jaw: a half-turn about the approach is the same grasp
    for g in right:
        p, R = _mirrored(g.grasp)
        assert any(h.grasp.link == g.grasp.link and np.linalg.norm(h.grasp.pose()[:3, 3] - p) < 1e-4
                   and min(np.abs(h.grasp.pose()[:3, :3] - R).max(), np.abs(h.grasp.pose()[:3, :3] - R @ half_turn).max())
                   < 1e-4 for h in left), f"{g.grasp.id} ({g.note}) has no mirror image on the left"
    assert {g.grasp.xyz for g in left} != {g.grasp.xyz for g in right}, "the two sides' lists differ"
    # The shipped task at the chair's left plans with the left side's list.
    assert load_task("configs/tasks/fold_chair_left.yaml").scene.grasps == {g.grasp.id: g.grasp for g in left}

