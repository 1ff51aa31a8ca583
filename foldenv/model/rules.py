"""The rules of the manipulation problem, in one place for the search, the env and the validator.

An object joint moves only while it is held as its `hold` rule (the task's `object.hold`) says:

- `both_links` (the default, the paper's rule): both grippers hold it, one on each of its
  two links;
- `child`: its parent side is fixed to the world (a cabinet's body), so a gripper on its
  child link is enough; whatever else is held is followed by its gripper as the joint moves.
"""

from __future__ import annotations

from collections.abc import Mapping

from foldenv.model.articulated import ObjectJoint
from foldenv.model.grasps import GraspPoint


def holds_both_links(held: Mapping[str, str], grasps: Mapping[str, GraspPoint], joint: ObjectJoint) -> bool:
    """Whether the held grasps (arm -> grasp id) are one gripper on each of `joint`'s links."""
    links = {grasps[g].link for g in held.values()}
    return len(held) == 2 and links == {joint.parent, joint.child}


def may_move(held: Mapping[str, str], grasps: Mapping[str, GraspPoint], joint: ObjectJoint) -> bool:
    """Whether the held grasps (arm -> grasp id) let `joint` move, by its hold rule."""
    if joint.hold == "child":
        return any(grasps[g].link == joint.child for g in held.values())
    return holds_both_links(held, grasps, joint)


def links_to_hold(joints) -> set[str]:
    """The links some joint's rule needs held: a grasp elsewhere never lets anything move."""
    out = set()
    for j in joints:
        out |= {j.child} if j.hold == "child" else {j.parent, j.child}
    return out


def hold_needs(joint: ObjectJoint) -> str:
    """What `joint` needs held to move, in words (for a refusal's reason)."""
    if joint.hold == "child":
        return f"{joint.name} moves only while {joint.child} is held"
    return f"{joint.name} moves only while held on {joint.parent} and {joint.child}"
