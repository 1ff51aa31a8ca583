"""An arm's reachability map: the tool poses, relative to the robot's base, that the arm reaches.

The classical base-placement tool (capability and inverse reachability maps): sample the arm's
joints within their limits, put each sample's tool pose (forward kinematics on the arm's chain,
the locked joints such as the torso at the task's values) into a cell of position (a cube of
CELL m in the base frame) and approach direction (DIRECTIONS equal-area bins of the sphere).
A grasp pose given in the base frame is then reached, as far as the map knows, when its cell
was hit. The roll about the approach is left out: the wrists of the shipped robots turn
(almost) a full turn. The map is a ranking aid: whoever uses it confirms with the real IK.

A map is computed once per robot, arm and locked-joint values (a few seconds) and kept on disk,
keyed by a hash of the robot file, its URDF and those values, in `cache_dir()`.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from foldenv.model.robot import ArmKinematics, RobotPose
from foldenv.model.robots import RobotModel

__all__ = ["CELL", "ReachMap", "cache_dir", "reach_map"]

FORMAT = "foldenv-reach-map-1"
CELL = 0.05  # m, the side of a position cell
Z_BINS, AZIMUTH_BINS = 6, 12  # approach directions: bands of equal area (uniform in z) times sectors
DIRECTIONS = Z_BINS * AZIMUTH_BINS
SAMPLES = 400_000  # joint samples per arm; with one cell of slack (below) they cover the shipped arms' maps
SEED = 0  # the map's own: the same map whatever the task's seed


@dataclass(frozen=True)
class ReachMap:
    """Which (position cell, approach bin) an arm's tool reaches, in the robot's base frame."""

    origin: np.ndarray  # (3,) the lower corner of cell (0, 0, 0)
    cells: np.ndarray  # bool (nx, ny, nz, DIRECTIONS)
    approach_axis: int  # the tool frame's axis pointing into a grasped part

    def reached(self, poses: np.ndarray) -> np.ndarray:
        """For tool poses (..., 4, 4) in the base frame: whether their cells were reached."""
        poses = np.asarray(poses, float)
        idx = np.floor((poses[..., :3, 3] - self.origin) / CELL).astype(np.int64)
        shape = np.array(self.cells.shape[:3])
        inside = np.all((idx >= 0) & (idx < shape), axis=-1)
        idx = np.where(inside[..., None], idx, 0)
        d = direction_bin(poses[..., :3, self.approach_axis])
        return inside & self.cells[idx[..., 0], idx[..., 1], idx[..., 2], d]

    @property
    def horizontal_reach(self) -> float:
        """The farthest reached cell from the base's vertical axis (m): how far around an object
        a base may stand and still reach it."""
        ix, iy = np.nonzero(self.cells.any(axis=(2, 3)))
        x = self.origin[0] + (np.stack([ix, ix + 1]) * CELL)
        y = self.origin[1] + (np.stack([iy, iy + 1]) * CELL)
        return float(np.sqrt(np.max(x ** 2, axis=0) + np.max(y ** 2, axis=0)).max())


def direction_bin(v: np.ndarray) -> np.ndarray:
    """Equal-area bin of unit vectors (..., 3): a band of z times an azimuth sector."""
    z = np.clip(v[..., 2], -1.0, 1.0)
    band = np.minimum(((z + 1.0) / 2.0 * Z_BINS).astype(np.int64), Z_BINS - 1)
    az = (np.arctan2(v[..., 1], v[..., 0]) + math.pi) / (2 * math.pi)
    sector = np.minimum((az * AZIMUTH_BINS).astype(np.int64), AZIMUTH_BINS - 1)
    return band * AZIMUTH_BINS + sector


def cache_dir() -> Path:
    """Where maps are kept: $FOLDENV_CACHE, else $XDG_CACHE_HOME/foldenv, else ~/.cache/foldenv."""
    root = os.environ.get("FOLDENV_CACHE")
    if root:
        return Path(root) / "reach_maps"
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "foldenv" / "reach_maps"


def map_key(model: RobotModel, arm: str, joints: tuple[tuple[str, float], ...]) -> str:
    """The hash a map is filed under: everything it depends on."""
    h = hashlib.sha256()
    for part in (FORMAT, Path(model.file).read_bytes(), model.urdf_text.encode(), arm,
                 json.dumps(model.locked_values(RobotPose(joints=joints, file=model.file)), sort_keys=True),
                 json.dumps([CELL, Z_BINS, AZIMUTH_BINS, SAMPLES, SEED])):
        h.update(part if isinstance(part, bytes) else part.encode())
        h.update(b"\0")
    return h.hexdigest()[:32]


def reach_map(model: RobotModel, arm: str, joints: tuple[tuple[str, float], ...] = ()) -> ReachMap:
    """The arm's map with the locked joints at `joints` (over the robot file's): from the disk
    cache, else computed and stored there (a cache folder that cannot be written is skipped)."""
    return _reach_map(model, arm, tuple(sorted(joints)))


@lru_cache(maxsize=16)
def _reach_map(model: RobotModel, arm: str, joints: tuple[tuple[str, float], ...]) -> ReachMap:
    path = cache_dir() / f"{model.name}-{arm}-{map_key(model, arm, joints)}.npz"
    axis = model.arm(arm).gripper.approach_axis
    try:
        with np.load(path) as f:
            cells = np.unpackbits(f["bits"], count=int(np.prod(f["shape"]))).astype(bool).reshape(f["shape"])
            return ReachMap(f["origin"], cells, axis)
    except (OSError, KeyError, ValueError):
        pass  # not there yet (or unreadable): compute it
    kin = ArmKinematics(model, arm, RobotPose(0.0, 0.0, 0.0, joints, model.file))
    out = compute(kin, axis)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, suffix=".npz", delete=False) as tmp:
            np.savez_compressed(tmp, origin=out.origin, shape=np.array(out.cells.shape),
                                bits=np.packbits(out.cells.ravel()))
        os.replace(tmp.name, path)  # whole or not at all, for a process reading it meanwhile
    except OSError:
        pass
    return out


def compute(kin: ArmKinematics, approach_axis: int, samples: int = SAMPLES, chunk: int = 50_000) -> ReachMap:
    """Sample the arm's joints, bin the tool poses, and fill in cells one position cell from a
    hit in the same direction bin (the samples are sparse in a 7-joint space: without this,
    cells inside the workspace stay empty by chance)."""
    rng = np.random.default_rng(SEED)
    lo, hi = kin.lower.copy(), kin.upper.copy()
    cont = list(kin.continuous)
    lo[cont], hi[cont] = -math.pi, math.pi
    Q = rng.uniform(lo, hi, size=(samples, kin.dof))
    poses = np.concatenate([fk_many(kin.chain, Q[i:i + chunk]) for i in range(0, samples, chunk)])
    for q, T in zip(Q[:3], poses[:3]):  # the batched chain agrees with pinocchio
        err = np.abs(kin.fk_local(q).homogeneous - T).max()
        if err > 1e-9:
            raise RuntimeError(f"{kin.arm} arm: the reach map's kinematics differ from pinocchio's by {err:.1e}")
    pos = poses[:, :3, 3]
    origin = np.floor(pos.min(axis=0) / CELL) * CELL - CELL  # one cell of margin for the slack
    idx = np.floor((pos - origin) / CELL).astype(np.int64)
    shape = tuple(idx.max(axis=0) + 2)
    cells = np.zeros((*shape, DIRECTIONS), bool)
    cells[idx[:, 0], idx[:, 1], idx[:, 2], direction_bin(poses[:, :3, approach_axis])] = True
    return ReachMap(origin, _grow(cells), approach_axis)


def _grow(cells: np.ndarray) -> np.ndarray:
    """Cells within one position cell (a face neighbour) of a reached one, same direction bin."""
    out = cells.copy()
    for axis in range(3):
        src = np.moveaxis(cells, axis, 0)
        dst = np.moveaxis(out, axis, 0)  # a view: writing it writes `out`
        dst[1:] |= src[:-1]
        dst[:-1] |= src[1:]
    return out


def fk_many(chain, Q: np.ndarray) -> np.ndarray:
    """Tool poses (N, 4, 4) in the base frame of a serial chain (placements, axes, prismatic,
    tool: `ArmKinematics.chain`) at joint values Q (N, dof), as planners.serial_chain computes
    one (this layer sits below the planners)."""
    placements, axes, prismatic, tool = chain
    n = len(Q)
    T = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
    for k in range(len(placements)):
        M = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
        a = np.asarray(axes[k], float)
        if prismatic[k]:
            M[:, :3, 3] = a * Q[:, k, None]
        else:
            K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
            s, c = np.sin(Q[:, k])[:, None, None], np.cos(Q[:, k])[:, None, None]
            M[:, :3, :3] = np.eye(3) + s * K + (1 - c) * (K @ K)
        T = T @ placements[k] @ M
    return T @ tool
