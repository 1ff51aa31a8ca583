"""A serial arm as plain arrays, with forward kinematics, its Jacobian and damped least-squares
IK compiled by numba.

The arrays come from the arm's pinocchio model once (`planners.ik.chain_of`); every call after
that runs without Python in the loop: one IK iteration costs about a microsecond, where the
same iteration through pinocchio's Python bindings cost about 45 us.

Conventions: poses are 4x4 homogeneous matrices; joint k turns (or slides) about `axes[k]`
in its own frame, which sits at `placements[k]` in joint k-1's frame (joint 0's in the arm's
base frame); the tool sits at `tool` in the last joint's frame.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def mul4(A, B, out):
    """out = A @ B for 4x4 homogeneous transforms (last row 0 0 0 1)."""
    for i in range(3):
        for j in range(4):
            out[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j] + (A[i, 3] if j == 3 else 0.0)
    out[3, 0], out[3, 1], out[3, 2], out[3, 3] = 0.0, 0.0, 0.0, 1.0


@njit(cache=True)
def _axis_rotation(axis, angle, out):
    """Rotation about a unit axis (Rodrigues), written into out[:3, :3]."""
    x, y, z = axis[0], axis[1], axis[2]
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    out[0, 0] = t * x * x + c
    out[0, 1] = t * x * y - s * z
    out[0, 2] = t * x * z + s * y
    out[1, 0] = t * x * y + s * z
    out[1, 1] = t * y * y + c
    out[1, 2] = t * y * z - s * x
    out[2, 0] = t * x * z - s * y
    out[2, 1] = t * y * z + s * x
    out[2, 2] = t * z * z + c


@njit(cache=True)
def chain_frames(placements, axes, prismatic, tool, theta, frames):
    """Joint frames (frames[k], 4x4, in the base frame) and the tool pose (frames[n]) at `theta`."""
    n = placements.shape[0]
    motion = np.eye(4)
    tmp = np.empty((4, 4))
    for k in range(n):
        for i in range(4):
            for j in range(4):
                motion[i, j] = 1.0 if i == j else 0.0
        if prismatic[k]:
            motion[0, 3] = axes[k, 0] * theta[k]
            motion[1, 3] = axes[k, 1] * theta[k]
            motion[2, 3] = axes[k, 2] * theta[k]
        else:
            _axis_rotation(axes[k], theta[k], motion)
        if k == 0:
            mul4(placements[0], motion, frames[0])
        else:
            mul4(frames[k - 1], placements[k], tmp)
            mul4(tmp, motion, frames[k])
    mul4(frames[n - 1], tool, frames[n])


@njit(cache=True)
def _jacobian_local(frames, axes, prismatic, J):
    """6 x n Jacobian of the tool frame (frames[n]), expressed in the tool frame:
    rows 0-2 the tool origin's velocity, rows 3-5 the angular velocity."""
    n = axes.shape[0]
    R = np.ascontiguousarray(frames[n, :3, :3])
    p = frames[n, :3, 3].copy()
    Rt = np.ascontiguousarray(R.T)
    for k in range(n):
        z = np.ascontiguousarray(frames[k, :3, :3]) @ axes[k]
        if prismatic[k]:
            lin = z
            ang = np.zeros(3)
        else:
            r = p - frames[k, :3, 3]
            lin = np.cross(z, r)
            ang = z
        J[:3, k] = Rt @ lin
        J[3:, k] = Rt @ ang


@njit(cache=True)
def _log6(T, out):
    """se(3) logarithm of T as (linear, angular), the convention of pinocchio's log6."""
    R = T[:3, :3]
    p = T[:3, 3]
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    cos_t = min(1.0, max(-1.0, 0.5 * (tr - 1.0)))
    theta = math.acos(cos_t)
    w = np.empty(3)
    if theta < 1e-6:
        w[0] = 0.5 * (R[2, 1] - R[1, 2])
        w[1] = 0.5 * (R[0, 2] - R[2, 0])
        w[2] = 0.5 * (R[1, 0] - R[0, 1])
    elif theta > math.pi - 1e-6:
        # Near a half-turn: the axis from the symmetric part (sign from the antisymmetric one).
        d = np.array([R[0, 0], R[1, 1], R[2, 2]])
        k = int(np.argmax(d))
        a = np.empty(3)
        a[k] = math.sqrt(max(0.0, 0.5 * (d[k] - cos_t) / (1.0 - cos_t)))
        for i in range(3):
            if i != k:
                a[i] = 0.5 * (R[i, k] + R[k, i]) / ((1.0 - cos_t) * 2.0 * a[k])
        skew = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        if skew[0] * a[0] + skew[1] * a[1] + skew[2] * a[2] < 0:
            a = -a
        w = a * theta
    else:
        f = theta / (2.0 * math.sin(theta))
        w[0] = f * (R[2, 1] - R[1, 2])
        w[1] = f * (R[0, 2] - R[2, 0])
        w[2] = f * (R[1, 0] - R[0, 1])
    # v = V(w)^-1 p
    t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    t = math.sqrt(t2)
    W = np.zeros((3, 3))
    W[0, 1], W[0, 2], W[1, 2] = -w[2], w[1], -w[0]
    W[1, 0], W[2, 0], W[2, 1] = w[2], -w[1], w[0]
    if t < 1e-6:
        Vinv = np.eye(3) - 0.5 * W + (W @ W) / 12.0
    else:
        c = (1.0 - t / (2.0 * math.tan(t / 2.0))) / t2
        Vinv = np.eye(3) - 0.5 * W + c * (W @ W)
    v = Vinv @ np.ascontiguousarray(p)
    out[0], out[1], out[2] = v[0], v[1], v[2]
    out[3], out[4], out[5] = w[0], w[1], w[2]


@njit(cache=True)
def _solve_spd6(A, b, out):
    """out = A^-1 b for a symmetric positive definite 6x6 A (Cholesky; A is overwritten)."""
    for j in range(6):
        d = A[j, j]
        for k in range(j):
            d -= A[j, k] * A[j, k]
        d = math.sqrt(d)
        A[j, j] = d
        for i in range(j + 1, 6):
            s = A[i, j]
            for k in range(j):
                s -= A[i, k] * A[j, k]
            A[i, j] = s / d
    for i in range(6):
        s = b[i]
        for k in range(i):
            s -= A[i, k] * out[k]
        out[i] = s / A[i, i]
    for i in range(5, -1, -1):
        s = out[i]
        for k in range(i + 1, 6):
            s -= A[k, i] * out[k]
        out[i] = s / A[i, i]


@njit(cache=True)
def _inverse(T):
    out = np.eye(4)
    R = T[:3, :3]
    out[:3, :3] = R.T
    out[:3, 3] = -(R.T @ T[:3, 3])
    return out


@njit(cache=True)
def descend(placements, axes, prismatic, tool, goal, theta, lower, upper,
            max_iters, pos_tol, rot_tol, damping, max_step):
    """Damped least squares from `theta` toward the tool pose `goal` (base frame), within
    [lower, upper]. Returns (converged, theta); the error is taken in the tool frame."""
    n = placements.shape[0]
    frames = np.empty((n + 1, 4, 4))
    J = np.empty((6, n))
    err = np.empty(6)
    y = np.empty(6)
    A = np.empty((6, 6))
    rel = np.empty((4, 4))
    lam2 = damping * damping
    theta = np.minimum(np.maximum(theta.copy(), lower), upper)
    for _ in range(max_iters):
        chain_frames(placements, axes, prismatic, tool, theta, frames)
        mul4(_inverse(frames[n]), goal, rel)
        _log6(rel, err)
        if math.sqrt(err[0] ** 2 + err[1] ** 2 + err[2] ** 2) < pos_tol and \
                math.sqrt(err[3] ** 2 + err[4] ** 2 + err[5] ** 2) < rot_tol:
            return True, theta
        _jacobian_local(frames, axes, prismatic, J)
        for i in range(6):
            for j in range(6):
                s = 0.0
                for k in range(n):
                    s += J[i, k] * J[j, k]
                A[i, j] = s + (lam2 if i == j else 0.0)
        _solve_spd6(A, err, y)
        step = np.zeros(n)
        for k in range(n):
            for i in range(6):
                step[k] += J[i, k] * y[i]
        m = np.abs(step).max()
        if m > max_step:
            step *= max_step / m
        theta = np.minimum(np.maximum(theta + step, lower), upper)
    return False, theta


def tool_pose(chain, theta) -> np.ndarray:
    """Tool pose (4x4, base frame) of a chain (placements, axes, prismatic, tool) at theta."""
    placements, axes, prismatic, tool = chain
    frames = np.empty((len(placements) + 1, 4, 4))
    chain_frames(placements, axes, prismatic, tool, np.asarray(theta, float), frames)
    return frames[-1]
