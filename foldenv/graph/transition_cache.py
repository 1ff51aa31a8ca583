"""Stance-graph transitions already computed, in memory and optionally in a file.

A transition is keyed by (reach identity, the world state's key, the action):

- the reach identity (`reach_identity`) hashes everything a reachability answer depends
  on: the object's URDF text, the grasp list's text, the robot's file and URDF text and
  its placement, the seed and sampling budget, the reachability settings and the source of
  the code that answers (foldenv/{reachability,stance_graph,world,robot,robots}.py, planners/*.py). Editing any of
  them starts a fresh key space instead of replaying stale answers;
- `WorldState.key()` is quantized at `foldenv.core.stance.RESOLUTION`, as the planner dedups;
- the action is a `foldenv.graph.stance_graph.Action` (fold actions carry their target value).

Only what a step needs is kept: the transition's kind and end state, or the Failure's
reason and kind. Robot paths are not stored (the planner's plan carries those).

The file is JSON lines, append-only, one record a line: `<crc32 hex> <json>\\n`. A line
whose checksum does not match (a write cut short by a crash, a half-written last line)
is skipped on load, so a file that died mid-write still loads everything before it.
When two processes share a file each sees the other's records at its next start; a
key recorded twice keeps its first answer.

A checksum only shows a line is whole, not that it is true: an entry loaded from the file
is checked against the task (`entry_problem`) the first time it is used, and dropped
(counted in `rejected`, then answered afresh) if it could not come from that task.
"""

from __future__ import annotations

import hashlib
import json
import math
import zlib
from collections.abc import Callable, Hashable
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

from foldenv.core.assets import PACKAGE_ROOT
from foldenv.core.stance import Configuration, Stance, WorldState
from foldenv.graph.reachability import ReachSettings
from foldenv.graph.stance_graph import Action
from foldenv.model.task import Task
from planners.search import Failure

FORMAT = "foldenv-transitions-2"  # 2: stances as {arm: grasp} mappings
# What the answers depend on besides the task: edits to these files change the identity.
CODE_FILES = ("graph/reachability.py", "graph/stance_graph.py", "sim/world.py", "model/robot.py", "model/robots.py",
              "model/kinematics.py", "core/stance.py", "core/transforms.py", "model/gripper.py", "model/rules.py",
              "model/geometry.py", "model/grasp_generation.py")


@dataclass(frozen=True)
class CachedTransition:
    """A reachable transition as the environment needs it: its kind and the state it ends in."""

    kind: str
    end: WorldState


@lru_cache(maxsize=1)
def code_fingerprint() -> str:
    h = hashlib.sha1(FORMAT.encode())
    paths = [PACKAGE_ROOT / f for f in CODE_FILES] + sorted(Path(str(resources.files("planners"))).glob("*.py"))
    for path in paths:
        h.update(path.name.encode())
        h.update(path.read_bytes() if path.is_file() else b"<missing>")
    return h.hexdigest()


def reach_identity(task: Task) -> str:
    """A short hash of what a reachability answer in `task`'s scene depends on (not start/goal)."""

    scene, b = task.scene, task.budget
    parts = [
        code_fingerprint(),
        scene.object.urdf_text(),
        repr((scene.object.pose, scene.object.on_floor, scene.object.hold, scene.object.may_touch)),
        repr(sorted(scene.grasps.items())),  # hand-listed or generated
        scene.robot.file.read_text(),
        scene.robot_model.urdf_text,
        repr((scene.robot.x, scene.robot.y, scene.robot.yaw, scene.robot.joints)),
        repr((b.seed, b.samples_per_intersection, b.arm_time_limit)),
        repr(ReachSettings()),
    ]
    return hashlib.sha1("\x00".join(parts).encode()).hexdigest()[:16]


def entry_problem(graph, state: WorldState, action: Action, outcome) -> str | None:
    """Why a cached outcome of `action` from `state` cannot be one of the graph's answers, or None.

    A reachable transition must end in finite values the task allows: the object within
    its joint limits, moved only by a fold of that joint toward its target, the stance the
    action leads to (known grasps only), the robot's arm joints within their limits.
    """
    if isinstance(outcome, Failure):
        return None if isinstance(outcome.reason, str) and isinstance(outcome.kind, str) else "malformed failure"
    end = outcome.end
    expected = graph.target(state, action)
    if expected is None:
        return f"{action.label()} is not allowed in stance {state.stance}"
    if outcome.kind != action.kind:
        return f"a {outcome.kind} transition recorded for {action.label()}"
    if end.stance != expected.stance:
        return f"ends in stance {end.stance}, {action.label()} leads to {expected.stance}"
    unknown = [g for g in end.stance.held().values() if g not in graph.reach.grasps]
    if unknown:
        return f"unknown grasp(s) {unknown}"
    obj = graph.obj
    q = end.object_q
    if len(q) != len(obj.joints) or not all(math.isfinite(v) for v in q):
        return f"object values {list(q)} are not {len(obj.joints)} finite numbers"
    eps = graph.resolution / 2
    for j, joint in enumerate(obj.joints):
        if not joint.lower - eps <= q[j] <= joint.upper + eps:
            return f"{joint.name}={q[j]:.4f} is outside its limits [{joint.lower:.4f}, {joint.upper:.4f}]"
        v = state.object_q[j]
        if action.kind == "fold" and joint.name == action.joint:
            if not min(v, action.target) - eps <= q[j] <= max(v, action.target) + eps:
                return f"a fold of {joint.name} from {v:.4f} toward {action.target:.4f} ends at {q[j]:.4f}"
        elif abs(q[j] - v) > eps:
            return f"{joint.name} moves ({v:.4f} -> {q[j]:.4f}) in a {action.kind}"
    robot = end.robot_q
    lo, hi = graph.robot.limits()
    if robot is None or len(robot) != len(lo) or not all(math.isfinite(v) for v in robot):
        return f"robot joints are not {len(lo)} finite numbers"
    bad = [k for k, v in enumerate(robot) if not lo[k] - 1e-6 <= v <= hi[k] + 1e-6]
    if bad:
        return f"robot joint(s) {bad} outside the arm limits"
    return None


# Serialization -----------------------------------------------------------------------
def _stance_from_json(held) -> Stance:
    if not isinstance(held, dict):
        raise ValueError("a stance is a mapping")
    return Stance(held)


def _state_to_json(state: WorldState) -> list:
    return [state.stance.held(), list(state.object_q), None if state.robot_q is None else list(state.robot_q)]


def _state_from_json(data: list) -> WorldState:
    held, obj, robot = data
    return WorldState(Configuration(_stance_from_json(held), tuple(float(v) for v in obj)),
                      None if robot is None else tuple(float(v) for v in robot))


def _key_to_json(key: tuple) -> list:
    identity, ((stance, obj), robot), a = key
    return [identity, stance.held(), list(obj), None if robot is None else list(robot),
            [a.kind, a.arm, a.grasp, a.joint, a.target]]


def _key_from_json(data: list) -> tuple:
    identity, held, obj, robot, (kind, arm, grasp, joint, target) = data
    state_key = ((_stance_from_json(held), tuple(obj)), None if robot is None else tuple(robot))
    return identity, state_key, Action(kind, arm, grasp, joint, target)


def _outcome_to_json(out) -> dict:
    if isinstance(out, Failure):
        return {"failure": out.reason, "kind": out.kind}
    return {"kind": out.kind, "end": _state_to_json(out.end)}


def _outcome_from_json(data: dict):
    if "failure" in data:
        return Failure(data["failure"], data["kind"])
    return CachedTransition(data["kind"], _state_from_json(data["end"]))


def _record(key: tuple, out) -> bytes:
    payload = json.dumps({"k": _key_to_json(key), "v": _outcome_to_json(out)}, separators=(",", ":"))
    data = payload.encode()
    return b"%08x %s\n" % (zlib.crc32(data), data)


class TransitionCache:
    """Transitions by (reach identity, state key, action); `path` adds a file that outlives the process.

    `hits` and `misses` count lookups; `skipped` counts damaged lines ignored on load;
    `rejected` counts loaded entries that failed their check in `get`.
    """

    def __init__(self, path: str | Path | None = None):
        self.path = None if path is None else Path(path)
        self._mem: dict[Hashable, object] = {}
        self.hits = 0
        self.misses = 0
        self.skipped = 0
        self.rejected = 0
        self._unchecked: set = set()  # keys loaded from the file and not yet checked
        self._file = None
        self._needs_newline = False
        if self.path is not None:
            self._load()

    @staticmethod
    def key(identity: str, state: WorldState, action: Action) -> tuple:
        return identity, state.key(), action

    def __len__(self) -> int:
        return len(self._mem)

    def __contains__(self, key) -> bool:
        return key in self._mem

    def get(self, key, check: Callable[[object], str | None] | None = None):
        """The cached outcome (`CachedTransition` or `Failure`), or None.

        `check(outcome)` says why an entry loaded from the file is wrong (None: it is fine);
        a wrong one is dropped, so the caller answers afresh and records the new answer.
        """
        out = self._mem.get(key)
        if out is not None and key in self._unchecked and check is not None:
            self._unchecked.discard(key)
            if check(out) is not None:
                del self._mem[key]
                self.rejected += 1
                out = None
        if out is None:
            self.misses += 1
        else:
            self.hits += 1
        return out

    def put(self, key, outcome) -> CachedTransition | Failure:
        """Record an outcome (a reachability `Transition` is stored as a `CachedTransition`)."""
        if not isinstance(outcome, Failure) and not isinstance(outcome, CachedTransition):
            outcome = CachedTransition(outcome.kind, outcome.end)
        if key in self._mem:
            return self._mem[key]  # first answer wins, as on load
        self._mem[key] = outcome
        if self.path is not None:
            self._append(_record(key, outcome))
        return outcome

    # File ----------------------------------------------------------------------------
    def _load(self) -> None:
        if not self.path.is_file():
            return
        data = self.path.read_bytes()
        self._needs_newline = bool(data) and not data.endswith(b"\n")
        for line in data.split(b"\n"):
            if not line:
                continue
            try:
                crc, payload = line.split(b" ", 1)
                if int(crc, 16) != zlib.crc32(payload):
                    raise ValueError("checksum")
                rec = json.loads(payload)
                key, out = _key_from_json(rec["k"]), _outcome_from_json(rec["v"])
            except (ValueError, KeyError, TypeError):
                self.skipped += 1
                continue
            if key not in self._mem:
                self._mem[key] = out
                self._unchecked.add(key)

    def _append(self, record: bytes) -> None:
        if self._file is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = open(self.path, "ab")
        if self._needs_newline:  # end a half-written line so it stays one damaged record
            record = b"\n" + record
            self._needs_newline = False
        # One write per record and a flush: a crash loses at most the record being written.
        self._file.write(record)
        self._file.flush()

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def __del__(self):
        try:
            self.close()
        except Exception:  # interpreter shutdown
            pass

