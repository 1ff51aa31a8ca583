"""Write the shipped objects' URDF files from their real dimensions (metres): run it after a change.

    python configs/objects/make_urdfs.py

Every part is a box (honest widths for a parallel gripper, cheap collision checks) whose mass
and inertia come from its volume and material (foldenv.model.urdf_boxes). Each object's frame: x
forward (its front), y to its left, z up, origin on the floor below its middle.
"""

from __future__ import annotations

from pathlib import Path

from foldenv.model.urdf_boxes import Box, joint_xml, link_xml

HERE = Path(__file__).resolve().parent
CHIPBOARD, OAK, STEEL = 650.0, 700.0, 7850.0  # kg/m^3
WHITE, OAK_RGBA, METAL = "0.93 0.93 0.9 1", "0.7 0.52 0.33 1", "0.6 0.6 0.62 1"
T = 0.018  # board thickness


def board(name, size, xyz, density=CHIPBOARD, rgba=WHITE) -> Box:
    return Box(name, tuple(size), tuple(xyz), (0.0, 0.0, 0.0), density, rgba)


def chest_of_drawers() -> str:
    """A tall chest of three drawers on a plinth (0.60 wide, 0.45 deep, 1.00 tall): drawers slide out 0.32 m on
    prismatic joints; each has a ledge pull 45 mm deep and 15 mm thick that a gripper can pinch."""
    W, D, H, plinth = 0.60, 0.45, 1.00, 0.25
    front = D / 2
    body = [
        board("top", (D, W, T), (0, 0, H - T / 2)),
        board("left_side", (D, T, H - T), (0, W / 2 - T / 2, (H - T) / 2)),
        board("right_side", (D, T, H - T), (0, -(W / 2 - T / 2), (H - T) / 2)),
        board("bottom", (D - 0.008, W - 2 * T, T), (0.004, 0, plinth + T / 2)),
        board("back", (0.008, W - 2 * T, H - T - plinth), (-D / 2 + 0.004, 0, plinth + (H - T - plinth) / 2)),
        board("plinth", (T, W - 2 * T, plinth), (front - 0.03, 0, plinth / 2)),
        board("plinth_back", (T, W - 2 * T, plinth), (-D / 2 + 0.03, 0, plinth / 2)),
    ]
    bay = (H - T - plinth - T - 2 * T) / 3  # three bays and two rails between them
    tops = [H - T - k * (bay + T) for k in range(3)]
    for k in (1, 2):  # rails under the top and middle bays
        z = tops[k - 1] - bay - T / 2
        body.append(board(f"rail_{k}", (D - 0.03, W - 2 * T, T), (-0.011, 0, z)))
    links = [link_xml("carcass", body)]
    joints = []
    inner = W / 2 - T  # half the bay's width
    for k, name in enumerate(("top_drawer", "middle_drawer", "bottom_drawer")):
        zc = tops[k] - bay / 2
        fw, fh = 2 * inner - 0.008, bay - 0.008  # the front, 4 mm clear of the carcass all round
        box_w, box_d, box_h = fw - 0.04, 0.40, fh - 0.06
        parts = [
            board("front", (T, fw, fh), (-T / 2, 0, 0)),
            board("left", (box_d, 0.012, box_h), (-T - box_d / 2, box_w / 2 - 0.006, -fh / 2 + 0.01 + box_h / 2)),
            board("right", (box_d, 0.012, box_h), (-T - box_d / 2, -(box_w / 2 - 0.006), -fh / 2 + 0.01 + box_h / 2)),
            board("back", (0.012, box_w - 0.024, box_h), (-T - box_d + 0.006, 0, -fh / 2 + 0.01 + box_h / 2)),
            board("floor", (box_d, box_w, 0.008), (-T - box_d / 2, 0, -fh / 2 + 0.014)),
            Box("pull", (0.045, 0.16, 0.015), (0.0225, 0, fh / 2 - 0.035), (0, 0, 0), STEEL, METAL),
        ]
        links.append(link_xml(name, parts))
        joints.append(joint_xml(f"{name}_slide", "prismatic", "carcass", name, (front, 0, zc), (1, 0, 0),
                                0.0, 0.32, effort=50, velocity=0.5))
    return '<?xml version="1.0"?>\n<robot name="chest_of_drawers">\n' + "".join(links) + "".join(joints) + "</robot>\n"


def drop_leaf_table() -> str:
    """A drop-leaf table (top 0.80 x 0.50 at 0.75 m): a 0.30 m leaf hinged along its right
    edge hangs down when folded and is raised level (revolute), and a drawer in the apron at
    its front end slides out 0.25 m (prismatic)."""
    L, W, H, leaf_w, top_t, leg, apron_h = 0.80, 0.50, 0.75, 0.30, 0.022, 0.045, 0.09
    zt = H - top_t / 2
    inset = 0.09  # the legs stand in from the ends (a hand gets under the top's ends)
    legs = [board(f"leg_{i}", (leg, leg, H - top_t), (sx * (L / 2 - inset), sy * (W / 2 - 0.05), (H - top_t) / 2),
                  OAK, OAK_RGBA)
            for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1)))]
    apron_z = H - top_t - apron_h / 2
    ax = L / 2 - inset  # the legs' centres
    apron = [
        board("apron_left", (2 * ax, 0.02, apron_h), (0, W / 2 - 0.05 + leg / 2 - 0.01, apron_z), OAK, OAK_RGBA),
        board("apron_right", (2 * ax, 0.02, apron_h), (0, -(W / 2 - 0.05 + leg / 2 - 0.01), apron_z), OAK, OAK_RGBA),
        board("apron_back", (0.02, 2 * (W / 2 - 0.05), apron_h), (-ax, 0, apron_z), OAK, OAK_RGBA),
        # The front end: rails above and below the drawer opening (0.30 wide, 0.07 tall).
        board("drawer_runner", (0.36, 0.32, 0.01), (L / 2 - 0.18, 0, H - top_t - apron_h - 0.005), OAK, OAK_RGBA),
    ]
    top = [board("top", (L, W, top_t), (0, 0, zt), OAK, OAK_RGBA)] + legs + apron
    leaf = [board("leaf", (L, leaf_w, top_t), (0, -0.002 - leaf_w / 2, 0), OAK, OAK_RGBA)]
    dw, dh, dd = 0.30, 0.07, 0.32  # drawer front width, height; box depth
    drawer = [
        board("front", (0.018, dw, dh), (-0.009, 0, 0), OAK, OAK_RGBA),
        board("floor", (dd, dw - 0.02, 0.006), (-0.018 - dd / 2, 0, -dh / 2 + 0.003)),
        board("left", (dd, 0.01, dh - 0.01), (-0.018 - dd / 2, dw / 2 - 0.015, -0.005)),
        board("right", (dd, 0.01, dh - 0.01), (-0.018 - dd / 2, -(dw / 2 - 0.015), -0.005)),
        board("back", (0.01, dw - 0.04, dh - 0.01), (-0.018 - dd + 0.005, 0, -0.005)),
        Box("pull", (0.045, 0.12, 0.015), (0.0225, 0, -0.01), (0, 0, 0), STEEL, METAL),
    ]
    # The drawer's front is flush with the top's end, in the apron's opening.
    drawer_z = H - top_t - apron_h / 2 + 0.005
    return ('<?xml version="1.0"?>\n<robot name="drop_leaf_table">\n' + link_xml("table", top) + link_xml("leaf", leaf)
            + link_xml("drawer", drawer)
            + joint_xml("leaf_hinge", "revolute", "table", "leaf", (0, -W / 2, zt), (1, 0, 0), 0.0, 1.5708,
                        effort=20, velocity=1.0)
            + joint_xml("drawer_slide", "prismatic", "table", "drawer", (L / 2, 0, drawer_z), (1, 0, 0),
                        0.0, 0.25, effort=30, velocity=0.5)
            + "</robot>\n")


def long_table() -> str:
    """A long table (top 2.00 x 0.60 at 0.72 m) with a 0.30 m leaf at each end, hinged along the
    end's edge: each hangs down when folded and is raised level (revolute). The leaves are 2.6 m
    apart raised: no one place of a robot beside it reaches both."""
    L, W, H, leaf_l, top_t, leg = 2.00, 0.60, 0.72, 0.30, 0.022, 0.045
    zt = H - top_t / 2
    inset = 0.12  # the legs stand in from the ends, clear of a hanging leaf
    legs = [board(f"leg_{i}", (leg, leg, H - top_t), (sx * (L / 2 - inset), sy * (W / 2 - 0.05), (H - top_t) / 2),
                  OAK, OAK_RGBA)
            for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1)))]
    rails = [board(f"rail_{k}", (L - 2 * inset, 0.02, 0.08), (0, sy * (W / 2 - 0.05), H - top_t - 0.04), OAK, OAK_RGBA)
             for k, sy in enumerate((1, -1))]
    top = [board("top", (L, W, top_t), (0, 0, zt), OAK, OAK_RGBA)] + legs + rails
    # Each leaf lies along its hinge's outward x when raised (joint value 0) and hangs at 1.5708.
    right = [board("leaf", (leaf_l, W, top_t), (0.002 + leaf_l / 2, 0, 0), OAK, OAK_RGBA)]
    left = [board("leaf", (leaf_l, W, top_t), (-0.002 - leaf_l / 2, 0, 0), OAK, OAK_RGBA)]
    return ('<?xml version="1.0"?>\n<robot name="long_table">\n' + link_xml("table", top)
            + link_xml("right_leaf", right) + link_xml("left_leaf", left)
            + joint_xml("right_leaf_hinge", "revolute", "table", "right_leaf", (L / 2, 0, zt), (0, 1, 0), 0.0, 1.5708,
                        effort=20, velocity=1.0)
            + joint_xml("left_leaf_hinge", "revolute", "table", "left_leaf", (-L / 2, 0, zt), (0, -1, 0), 0.0, 1.5708,
                        effort=20, velocity=1.0)
            + "</robot>\n")


def main() -> None:
    for name, make in (("chest_of_drawers", chest_of_drawers), ("drop_leaf_table", drop_leaf_table),
                       ("long_table", long_table)):
        path = HERE / name / f"{name}.urdf"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(make())
        print(path)


if __name__ == "__main__":
    main()
