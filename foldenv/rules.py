"""The rules of the manipulation problem, in one place for the search, the env and the validator.

Today: an object joint moves only while both grippers hold it, one on each of its two links.
"""

from __future__ import annotations

from typing import Mapping

from foldenv.articulated import ObjectJoint
from foldenv.grasps import GraspPoint


def holds_both_links(held: Mapping[str, str], grasps: Mapping[str, GraspPoint], joint: ObjectJoint) -> bool:
    """Whether the held grasps (arm -> grasp id) let `joint` move: one gripper on each of its links."""
    links = {grasps[g].link for g in held.values()}
    return len(held) == 2 and links == {joint.parent, joint.child}


def links_to_hold(joints) -> set[str]:
    """The links the joints' rule needs held (today both links of each)."""
    out = set()
    for j in joints:
        out |= {j.parent, j.child}
    return out
