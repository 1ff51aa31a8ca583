"""The sphere model's kernels (numba): where the moving links are, and each pair's verdict.

A verdict is CLEAR (every pair farther apart than its threshold by a lower bound of the
distance), HIT (inner shapes overlap beyond it: a true collision) or UNSURE. The tests, cheapest
first: bounding spheres and boxes, an oriented box against a DOP or a box (separating axes),
spheres against DOP planes, hull planes, spheres and boxes. See foldenv.sim.sphere_model.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from foldenv.sim import kernel_cache
from foldenv.sim.convex_distance import APART, CLOSER, classify_gap, overlap_bound
from planners.serial_chain import mul4

kernel_cache.refresh()  # before any kernel here or in the modules it calls loads its cache

CLEAR, HIT, UNSURE = 0, 1, 2


# Kernels --------------------------------------------------------------------------------
@njit(cache=True)
def _box_sd(p, T, h):
    """Signed distance from point p (world) to a box at pose T with half extents h."""
    dx, dy, dz = p[0] - T[0, 3], p[1] - T[1, 3], p[2] - T[2, 3]
    qx = abs(T[0, 0] * dx + T[1, 0] * dy + T[2, 0] * dz) - h[0]
    qy = abs(T[0, 1] * dx + T[1, 1] * dy + T[2, 1] * dz) - h[1]
    qz = abs(T[0, 2] * dx + T[1, 2] * dy + T[2, 2] * dz) - h[2]
    out = math.sqrt(max(qx, 0.0) ** 2 + max(qy, 0.0) ** 2 + max(qz, 0.0) ** 2)
    return out + min(max(qx, max(qy, qz)), 0.0)


@njit(cache=True)
def _pair_sd(a, b, oc, orr, os_, ic, irr, is_, bT, bh, bs, inner):
    """Smallest signed distance between part a's spheres and part b's spheres and boxes
    (outer spheres, or inner ones when `inner`); boxes are exact in both."""
    best = 1e9
    c, r, st = (ic, irr, is_) if inner else (oc, orr, os_)
    for i in range(st[a], st[a + 1]):
        for j in range(st[b], st[b + 1]):
            d = math.sqrt((c[i, 0] - c[j, 0]) ** 2 + (c[i, 1] - c[j, 1]) ** 2 + (c[i, 2] - c[j, 2]) ** 2) - r[i] - r[j]
            if d < best:
                best = d
        for j in range(bs[b], bs[b + 1]):
            d = _box_sd(c[i], bT[j], bh[j]) - r[i]
            if d < best:
                best = d
    return best


@njit(cache=True)
def _dop_gap(c, b, dop_n, dop_o):
    """How far point c lies beyond part b's DOP (a lower bound of its distance to b's shapes)."""
    best = -1e9
    for j in range(dop_n.shape[1]):
        d = dop_n[b, j, 0] * c[0] + dop_n[b, j, 1] * c[1] + dop_n[b, j, 2] * c[2] - dop_o[b, j]
        if d > best:
            best = d
    return best


@njit(cache=True)
def _obb_dop_gap(T, h, b, dop_n, dop_o):
    """How far an oriented box (pose T, half extents h) lies beyond one of part b's DOP planes."""
    best = -1e9
    for j in range(dop_n.shape[1]):
        n0, n1, n2 = dop_n[b, j, 0], dop_n[b, j, 1], dop_n[b, j, 2]
        d = n0 * T[0, 3] + n1 * T[1, 3] + n2 * T[2, 3] - dop_o[b, j]
        for k in range(3):
            d -= h[k] * abs(n0 * T[0, k] + n1 * T[1, k] + n2 * T[2, k])
        if d > best:
            best = d
    return best


@njit(cache=True)
def _obb_gap(Ta, ha, Tb, hb):
    """A lower bound of the distance between two oriented boxes: their largest gap along the
    15 separating axes (faces of each, cross products of edges); <= 0 where they may touch."""
    best = -1e9
    d0, d1, d2 = Tb[0, 3] - Ta[0, 3], Tb[1, 3] - Ta[1, 3], Tb[2, 3] - Ta[2, 3]
    for k in range(15):
        if k < 3:
            l0, l1, l2 = Ta[0, k], Ta[1, k], Ta[2, k]
        elif k < 6:
            l0, l1, l2 = Tb[0, k - 3], Tb[1, k - 3], Tb[2, k - 3]
        else:
            i, j = (k - 6) // 3, (k - 6) % 3
            a0, a1, a2 = Ta[0, i], Ta[1, i], Ta[2, i]
            b0, b1, b2 = Tb[0, j], Tb[1, j], Tb[2, j]
            l0, l1, l2 = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0
        norm = math.sqrt(l0 * l0 + l1 * l1 + l2 * l2)
        if norm < 1e-9:
            continue
        l0, l1, l2 = l0 / norm, l1 / norm, l2 / norm
        ra = 0.0
        rb = 0.0
        for m in range(3):
            ra += ha[m] * abs(l0 * Ta[0, m] + l1 * Ta[1, m] + l2 * Ta[2, m])
            rb += hb[m] * abs(l0 * Tb[0, m] + l1 * Tb[1, m] + l2 * Tb[2, m])
        gap = abs(l0 * d0 + l1 * d1 + l2 * d2) - ra - rb
        if gap > best:
            best = gap
    return best


@njit(cache=True)
def _hull_gap(c, b, hp, hs):
    """The largest distance of point c beyond part b's hull planes (exact inside the hull,
    a lower bound of the distance outside it)."""
    best = -1e9
    for j in range(hs[b], hs[b + 1]):
        d = hp[j, 0] * c[0] + hp[j, 1] * c[1] + hp[j, 2] * c[2] + hp[j, 3]
        if d > best:
            best = d
    return best


@njit(cache=True)
def _hull_clear(a, b, oc, orr, os_, hp, hs, limit):
    if hs[b + 1] == hs[b]:
        return False
    for i in range(os_[a], os_[a + 1]):
        if _hull_gap(oc[i], b, hp, hs) - orr[i] <= limit:
            return False
    return True


@njit(cache=True)
def _hull_hit(a, b, ic, irr, is_, hp, hs, limit):
    """An inner sphere of a whose centre lies inside b's hull and reaches deeper than limit."""
    for i in range(is_[a], is_[a + 1]):
        g = _hull_gap(ic[i], b, hp, hs)
        if g <= 0.0 and g - irr[i] < limit:
            return True
    return False


@njit(cache=True)
def _dop_clear(a, b, oc, orr, os_, bc, bound_r, dop_n, dop_o, limit):
    """Every outer sphere of part a lies beyond one of part b's DOP planes by more than limit."""
    if _dop_gap(bc[a], b, dop_n, dop_o) - bound_r[a] > limit:
        return True
    for i in range(os_[a], os_[a + 1]):
        best = -1e9
        for j in range(dop_n.shape[1]):
            d = dop_n[b, j, 0] * oc[i, 0] + dop_n[b, j, 1] * oc[i, 1] + dop_n[b, j, 2] * oc[i, 2] - dop_o[b, j]
            if d > best:
                best = d
        if best - orr[i] <= limit:
            return False
    return True


@njit(cache=True)
def _place_part(p, T, oc_l, os_, ic_l, is_, bT_l, bs, bound_c, oc, ic, bT, bc):
    """World copies of part p's spheres, boxes and bounding centre at link pose T."""
    for i in range(os_[p], os_[p + 1]):
        for r in range(3):
            oc[i, r] = T[r, 0] * oc_l[i, 0] + T[r, 1] * oc_l[i, 1] + T[r, 2] * oc_l[i, 2] + T[r, 3]
    for i in range(is_[p], is_[p + 1]):
        for r in range(3):
            ic[i, r] = T[r, 0] * ic_l[i, 0] + T[r, 1] * ic_l[i, 1] + T[r, 2] * ic_l[i, 2] + T[r, 3]
    for k in range(bs[p], bs[p + 1]):
        mul4(T, bT_l[k], bT[k])
    for r in range(3):
        bc[p, r] = T[r, 0] * bound_c[p, 0] + T[r, 1] * bound_c[p, 1] + T[r, 2] * bound_c[p, 2] + T[r, 3]


@njit(cache=True)
def place_parts(poses, parts, oc_l, os_, ic_l, is_, bT_l, bs, bound_c, oc, ic, bT, bc):
    for p in parts:
        _place_part(p, poses[p], oc_l, os_, ic_l, is_, bT_l, bs, bound_c, oc, ic, bT, bc)


@njit(cache=True)
def _exact(a, b, kind, apart, closer, depth, poses, pp, pv, pvs, prad, pax, paxs):
    """The exact stage for parts a and b, piece by piece (GJK): CLEAR where every pair of pieces
    is provably farther apart than `apart` (kind >= 2: part a's lowest point above the floor
    z = apart), HIT where one is provably closer than `closer`, else UNSURE. With `depth`, pieces
    that overlap are still CLEAR where they provably interpenetrate less than -apart."""
    if pp[a] == pp[a + 1] or pp[b] == pp[b + 1]:
        return UNSURE
    Ta = poses[a]
    if kind >= 2:
        low = 1e300
        for i in range(pp[a], pp[a + 1]):
            for k in range(pvs[i], pvs[i + 1]):
                low = min(low, Ta[2, 0] * pv[k, 0] + Ta[2, 1] * pv[k, 1] + Ta[2, 2] * pv[k, 2] + Ta[2, 3] - prad[i])
        return CLEAR if low > apart else (HIT if low < closer else UNSURE)
    Tb = poses[b]
    out = CLEAR
    for i in range(pp[a], pp[a + 1]):
        for j in range(pp[b], pp[b + 1]):
            r = classify_gap(pv, pvs[i], pvs[i + 1], prad[i], Ta, pv, pvs[j], pvs[j + 1], prad[j], Tb, apart, closer)
            if r == APART:
                continue
            if r == CLOSER:
                return HIT
            if depth and overlap_bound(pv, pvs[i], pvs[i + 1], prad[i], Ta, pv, pvs[j], pvs[j + 1], prad[j], Tb,
                                       pax, paxs[i], paxs[i + 1], pax, paxs[j], paxs[j + 1]) < -apart:
                continue
            out = UNSURE  # another piece pair may still show a collision
    return out


@njit(cache=True)
def _verdict(oc, orr, os_, ic, irr, is_, bT, bh, bs, bc, bound_r, pairs, thr, pad_thr, clear_pad, hit_pad,
             dop_n, dop_o, fixed, obbT, obb_h, aabb_lo, aabb_hi, near, hp, hs, solid, exact, exact_pad, exact_hit_pad):
    """CLEAR, HIT or UNSURE for the part pairs (a, b, kind), the parts already placed.

    kind 0: a pair that collides closer than `thr`; kind 1: a pad on the link it holds, or two
    of the object's links (closer than `pad_thr`); kind 2: part a against the floor (z = 0),
    closer than `thr`; kind 3: the same closer than `pad_thr` (the object's links).
    """
    unsure = False
    for p in range(pairs.shape[0]):
        a, b, kind = pairs[p, 0], pairs[p, 1], pairs[p, 2]
        if kind >= 2:  # part a against the floor: an arm's link (kind 2), an object's (kind 3)
            t = thr if kind == 2 else pad_thr
            low = 1e9  # the lowest point of its outer spheres and boxes (exact)
            for i in range(os_[a], os_[a + 1]):
                low = min(low, oc[i, 2] - orr[i])
            for j in range(bs[a], bs[a + 1]):
                z = bT[j, 2, 3] - abs(bT[j, 2, 0]) * bh[j, 0] - abs(bT[j, 2, 1]) * bh[j, 1] - abs(bT[j, 2, 2]) * bh[j, 2]
                if z < t - hit_pad:
                    return HIT
                low = min(low, z)
            if low > t + clear_pad:
                continue
            for k in range(is_[a], is_[a + 1]):
                if ic[k, 2] - irr[k] < t - hit_pad:
                    return HIT
            v = _exact(a, a, kind, t + exact_pad, min(t, 0.0) - exact_hit_pad, False, *exact)
            if v == HIT:
                return HIT
            unsure = unsure or v == UNSURE
            continue
        t = thr if kind == 0 else pad_thr
        if fixed[b]:  # the moving link's bounding sphere against the fixed part's box, by index (no views)
            if not near[b]:
                continue
            g = 0.0
            for r in range(3):
                e = max(aabb_lo[b, r] - bc[a, r], bc[a, r] - aabb_hi[b, r], 0.0)
                g += e * e
            if math.sqrt(g) - bound_r[a] > t + clear_pad:
                continue
        d = math.sqrt((bc[a, 0] - bc[b, 0]) ** 2 + (bc[a, 1] - bc[b, 1]) ** 2 + (bc[a, 2] - bc[b, 2]) ** 2)
        if d - bound_r[a] - bound_r[b] > t + clear_pad:
            continue
        # Cheapest first: each bounding sphere against the other's DOP or box, then box against it.
        if fixed[b]:
            if _dop_gap(bc[a], b, dop_n, dop_o) - bound_r[a] > t + clear_pad:
                continue
            if _obb_dop_gap(obbT[a], obb_h[a], b, dop_n, dop_o) > t + clear_pad:
                continue
        else:
            if _box_sd(bc[a], obbT[b], obb_h[b]) - bound_r[a] > t + clear_pad:
                continue
            if _box_sd(bc[b], obbT[a], obb_h[a]) - bound_r[b] > t + clear_pad:
                continue
            if _obb_gap(obbT[a], obb_h[a], obbT[b], obb_h[b]) > t + clear_pad:
                continue
        if bs[b + 1] > bs[b]:  # boxes: the oriented box against each of them
            apart = True
            for j in range(bs[b], bs[b + 1]):
                if _obb_gap(obbT[a], obb_h[a], bT[j], bh[j]) <= t + clear_pad:
                    apart = False
                    break
            if apart and os_[b + 1] == os_[b]:
                continue
        # The sphere tests see part a's spheres only: a part with boxes (a moving object link) goes on.
        spheres_only = bs[a + 1] == bs[a]
        if spheres_only and fixed[b] and _dop_clear(a, b, oc, orr, os_, bc, bound_r, dop_n, dop_o, t + clear_pad):
            continue
        if spheres_only and fixed[b] and _hull_clear(a, b, oc, orr, os_, hp, hs, t + clear_pad):
            continue
        if spheres_only and _pair_sd(a, b, oc, orr, os_, ic, irr, is_, bT, bh, bs, False) > t + clear_pad:
            continue
        if _pair_sd(a, b, oc, orr, os_, ic, irr, is_, bT, bh, bs, True) < t - hit_pad:
            return HIT
        if fixed[b] and solid[b] and _hull_hit(a, b, ic, irr, is_, hp, hs, t - hit_pad):
            return HIT
        # Only a pad on its held link touches by design: elsewhere an overlap is left to pybullet.
        v = _exact(a, b, kind, t + exact_pad, min(t, 0.0) - exact_hit_pad, kind == 1, *exact)
        if v == HIT:
            return HIT
        unsure = unsure or v == UNSURE
    return UNSURE if unsure else CLEAR


@njit(cache=True)
def verdicts(Q, poses, mov_part, mov_parent, mov_origin, mov_revolute, mov_axis, mov_qi, mov_scale, mov_offset,
             oc_l, orr, os_, ic_l, irr, is_, bT_l, bh, bs, bound_c, bound_r, oc, ic, bT, bc,
             pairs, thr, pad_thr, clear_pad, hit_pad, dop_n, dop_o, fixed, obbT_l, obb_h, obbT,
             aabb_lo, aabb_hi, hp, hs, solid, exact, exact_pad, exact_hit_pad, out):
    """out[k]: the verdict for the moving arm at Q[k] (the fixed parts placed beforehand).

    A fixed part is looked at only where the box around the moving parts' bounding spheres
    comes near its own box (the broad phase)."""
    n_parts = bound_c.shape[0]
    near = np.zeros(n_parts, np.bool_)
    lo = np.empty(3)
    hi = np.empty(3)
    reach = max(thr, pad_thr) + clear_pad
    for k in range(Q.shape[0]):
        moving_poses(poses, mov_part, mov_parent, mov_origin, mov_revolute, mov_axis, mov_qi, mov_scale, mov_offset,
                     Q[k])
        for p in mov_part:
            if p < bound_c.shape[0]:  # the rest carry no shape (their slots only chain poses)
                _place_part(p, poses[p], oc_l, os_, ic_l, is_, bT_l, bs, bound_c, oc, ic, bT, bc)
                mul4(poses[p], obbT_l[p], obbT[p])
        lo[:] = 1e9
        hi[:] = -1e9
        for p in mov_part:
            if p < n_parts:
                for r in range(3):
                    lo[r] = min(lo[r], bc[p, r] - bound_r[p])
                    hi[r] = max(hi[r], bc[p, r] + bound_r[p])
        for b in range(n_parts):
            gap = 0.0
            for r in range(3):
                e = max(aabb_lo[b, r] - hi[r], lo[r] - aabb_hi[b, r], 0.0)
                gap += e * e
            near[b] = math.sqrt(gap) <= reach
        out[k] = _verdict(oc, orr, os_, ic, irr, is_, bT, bh, bs, bc, bound_r, pairs, thr, pad_thr,
                          clear_pad, hit_pad, dop_n, dop_o, fixed, obbT, obb_h, aabb_lo, aabb_hi, near, hp, hs, solid,
                          exact, exact_pad, exact_hit_pad)


@njit(cache=True)
def moving_poses(poses, mov_part, mov_parent, mov_origin, mov_revolute, mov_axis, mov_qi, mov_scale, mov_offset, q):
    """Fill poses[mov_part[k]] for the moving links, in topological order: each is its parent's
    pose (a moving link's, or a fixed pose's index when mov_parent < 0: -1 - index) times its
    joint's origin and motion, at q[mov_qi[k]] * mov_scale[k] + mov_offset[k] (mov_qi < 0: none)."""
    M = np.eye(4)
    T = np.empty((4, 4))
    for k in range(mov_part.shape[0]):
        par = mov_parent[k]
        P = poses[mov_part[par]] if par >= 0 else poses[-1 - par]
        mul4(P, mov_origin[k], T)
        j = mov_qi[k]
        if j >= 0:
            v = q[j] * mov_scale[k] + mov_offset[k]
            x, y, z = mov_axis[k, 0], mov_axis[k, 1], mov_axis[k, 2]
            if mov_revolute[k]:
                c, s = math.cos(v), math.sin(v)
                t = 1.0 - c
                M[0, 0], M[0, 1], M[0, 2] = t * x * x + c, t * x * y - s * z, t * x * z + s * y
                M[1, 0], M[1, 1], M[1, 2] = t * x * y + s * z, t * y * y + c, t * y * z - s * x
                M[2, 0], M[2, 1], M[2, 2] = t * x * z - s * y, t * y * z + s * x, t * z * z + c
                M[0, 3], M[1, 3], M[2, 3] = 0.0, 0.0, 0.0
            else:
                M[:3, :3] = np.eye(3)
                M[0, 3], M[1, 3], M[2, 3] = x * v, y * v, z * v
            mul4(T, M, poses[mov_part[k]])
        else:
            poses[mov_part[k]] = T
