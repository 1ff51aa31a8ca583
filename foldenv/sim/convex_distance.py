"""The distance between two convex shapes (GJK), compiled: the sphere model's exact stage.

A convex piece is the hull of its vertices (in its link's frame) grown by a radius: a mesh's
hull (what pybullet collides), a box's corners, a cylinder's circumscribed prism, a sphere's
centre. `classify_gap` runs Gilbert-Johnson-Keerthi on the Minkowski difference of two pieces
placed at their link poses and stops as soon as the answer is known: a supporting plane proves
the pieces farther apart than one threshold, or a point of the difference proves them closer
than another.
`overlap_bound` bounds how deep two pieces can interpenetrate (the least overlap of their
projections on a few axes: moving one piece that far along that axis separates them).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_MAX_ITER = 48


@njit(cache=True, inline="always")
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def _support(verts, s, e, rad, T, d, out):
    """The point of piece verts[s:e] (+ a ball of radius rad) at pose T farthest along d (world)."""
    l0 = T[0, 0] * d[0] + T[1, 0] * d[1] + T[2, 0] * d[2]
    l1 = T[0, 1] * d[0] + T[1, 1] * d[1] + T[2, 1] * d[2]
    l2 = T[0, 2] * d[0] + T[1, 2] * d[1] + T[2, 2] * d[2]
    best = -1e300
    k = s
    for i in range(s, e):
        v = verts[i, 0] * l0 + verts[i, 1] * l1 + verts[i, 2] * l2
        if v > best:
            best = v
            k = i
    x, y, z = verts[k, 0], verts[k, 1], verts[k, 2]
    for r in range(3):
        out[r] = T[r, 0] * x + T[r, 1] * y + T[r, 2] * z + T[r, 3]
    if rad > 0.0:
        n = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        if n > 0.0:
            for r in range(3):
                out[r] += rad * d[r] / n


@njit(cache=True)
def _closest_segment(W, i, j, v):
    """Closest point to the origin on segment W[i]W[j]; returns a bit mask of the points kept."""
    ab0, ab1, ab2 = W[j, 0] - W[i, 0], W[j, 1] - W[i, 1], W[j, 2] - W[i, 2]
    den = ab0 * ab0 + ab1 * ab1 + ab2 * ab2
    t = -(W[i, 0] * ab0 + W[i, 1] * ab1 + W[i, 2] * ab2) / den if den > 0.0 else 0.0
    if t <= 0.0:
        v[0], v[1], v[2] = W[i, 0], W[i, 1], W[i, 2]
        return 1 << i
    if t >= 1.0:
        v[0], v[1], v[2] = W[j, 0], W[j, 1], W[j, 2]
        return 1 << j
    v[0], v[1], v[2] = W[i, 0] + t * ab0, W[i, 1] + t * ab1, W[i, 2] + t * ab2
    return (1 << i) | (1 << j)


@njit(cache=True)
def _closest_triangle(W, i, j, k, v):
    """Closest point to the origin on triangle W[i]W[j]W[k] (by its Voronoi regions); the mask kept."""
    a, b, c = W[i], W[j], W[k]
    ab0, ab1, ab2 = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    ac0, ac1, ac2 = c[0] - a[0], c[1] - a[1], c[2] - a[2]
    d1 = -(ab0 * a[0] + ab1 * a[1] + ab2 * a[2])
    d2 = -(ac0 * a[0] + ac1 * a[1] + ac2 * a[2])
    if d1 <= 0.0 and d2 <= 0.0:
        v[0], v[1], v[2] = a[0], a[1], a[2]
        return 1 << i
    d3 = -(ab0 * b[0] + ab1 * b[1] + ab2 * b[2])
    d4 = -(ac0 * b[0] + ac1 * b[1] + ac2 * b[2])
    if d3 >= 0.0 and d4 <= d3:
        v[0], v[1], v[2] = b[0], b[1], b[2]
        return 1 << j
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        t = d1 / (d1 - d3) if d1 != d3 else 0.0
        v[0], v[1], v[2] = a[0] + t * ab0, a[1] + t * ab1, a[2] + t * ab2
        return (1 << i) | (1 << j)
    d5 = -(ab0 * c[0] + ab1 * c[1] + ab2 * c[2])
    d6 = -(ac0 * c[0] + ac1 * c[1] + ac2 * c[2])
    if d6 >= 0.0 and d5 <= d6:
        v[0], v[1], v[2] = c[0], c[1], c[2]
        return 1 << k
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        t = d2 / (d2 - d6) if d2 != d6 else 0.0
        v[0], v[1], v[2] = a[0] + t * ac0, a[1] + t * ac1, a[2] + t * ac2
        return (1 << i) | (1 << k)
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        den = (d4 - d3) + (d5 - d6)
        t = (d4 - d3) / den if den > 0.0 else 0.0
        v[0], v[1], v[2] = b[0] + t * (c[0] - b[0]), b[1] + t * (c[1] - b[1]), b[2] + t * (c[2] - b[2])
        return (1 << j) | (1 << k)
    den = va + vb + vc
    if den == 0.0:  # degenerate: fall back to the best edge
        return _closest_segment(W, i, j, v)
    s, t = vb / den, vc / den
    v[0], v[1], v[2] = a[0] + s * ab0 + t * ac0, a[1] + s * ab1 + t * ac1, a[2] + s * ab2 + t * ac2
    return (1 << i) | (1 << j) | (1 << k)


@njit(cache=True)
def _side(W, i, j, k, m):
    """Whether the origin and W[m] lie on opposite sides of the plane W[i]W[j]W[k] (strictly)."""
    a, b, c = W[i], W[j], W[k]
    n0 = (b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1])
    n1 = (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2])
    n2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    so = -(n0 * a[0] + n1 * a[1] + n2 * a[2])
    sm = n0 * (W[m, 0] - a[0]) + n1 * (W[m, 1] - a[1]) + n2 * (W[m, 2] - a[2])
    return so * sm < 0.0


@njit(cache=True)
def _closest_simplex(W, mask, v, tmp):
    """Closest point v of the simplex W[mask] to the origin; returns the smallest sub-simplex's
    mask holding it (0: the origin is inside a tetrahedron)."""
    idx = np.empty(4, np.int64)
    n = 0
    for i in range(4):
        if mask & (1 << i):
            idx[n] = i
            n += 1
    if n == 1:
        v[0], v[1], v[2] = W[idx[0], 0], W[idx[0], 1], W[idx[0], 2]
        return mask
    if n == 2:
        return _closest_segment(W, idx[0], idx[1], v)
    if n == 3:
        return _closest_triangle(W, idx[0], idx[1], idx[2], v)
    best = 1e300
    best_mask = 0
    # A flat tetrahedron (rounding) holds nothing: its faces decide.
    e1, e2, e3 = W[1] - W[0], W[2] - W[0], W[3] - W[0]
    vol = abs(e1[0] * (e2[1] * e3[2] - e2[2] * e3[1]) - e1[1] * (e2[0] * e3[2] - e2[2] * e3[0])
              + e1[2] * (e2[0] * e3[1] - e2[1] * e3[0]))
    scale = max(_dot(e1, e1), _dot(e2, e2), _dot(e3, e3))
    outside = vol <= 1e-9 * scale ** 1.5
    faces = ((0, 1, 2, 3), (0, 1, 3, 2), (0, 2, 3, 1), (1, 2, 3, 0))
    for f in faces:
        if outside or _side(W, f[0], f[1], f[2], f[3]):
            outside = True
            m = _closest_triangle(W, f[0], f[1], f[2], tmp)
            d = _dot(tmp, tmp)
            if d < best:
                best = d
                best_mask = m
                v[0], v[1], v[2] = tmp[0], tmp[1], tmp[2]
    if not outside:
        v[0], v[1], v[2] = 0.0, 0.0, 0.0
        return 0
    return best_mask


APART, CLOSER, BETWEEN = 1, 0, 2


@njit(cache=True)
def classify_gap(va, sa, ea, ra, Ta, vb, sb, eb, rb, Tb, apart, closer):
    """Where the distance of pieces a and b (vertices va[sa:ea] grown by ra at pose Ta, likewise
    b; negative: their depth) lies: APART (provably above `apart`), CLOSER (provably below
    `closer`, which only a point of the Minkowski difference can show: not for `closer` deeper
    than the radii), or BETWEEN (neither shown; also where the iterations run out)."""
    W = np.empty((4, 3))
    v = np.empty(3)
    tmp = np.empty(3)
    pa = np.empty(3)
    pb = np.empty(3)
    d = np.empty(3)
    grow = ra + rb  # the radii are added to the hulls' distance, not searched
    deep = closer + grow >= 0.0  # touching raw hulls are this close
    # Start from the difference of the two pieces' first vertices.
    for r in range(3):
        v[r] = (Ta[r, 0] * va[sa, 0] + Ta[r, 1] * va[sa, 1] + Ta[r, 2] * va[sa, 2] + Ta[r, 3]
                - Tb[r, 0] * vb[sb, 0] - Tb[r, 1] * vb[sb, 1] - Tb[r, 2] * vb[sb, 2] - Tb[r, 3])
    mask = 0
    for _ in range(_MAX_ITER):
        vv = _dot(v, v)
        if vv == 0.0:
            return CLOSER if deep else BETWEEN
        nv = math.sqrt(vv)
        if nv - grow < closer:  # a point of A - B this near: the raw distance is at most nv
            return CLOSER
        for r in range(3):
            d[r] = -v[r]
        _support(va, sa, ea, 0.0, Ta, d, pa)
        _support(vb, sb, eb, 0.0, Tb, v, pb)
        # The plane through w normal to v bounds the hulls' distance from below.
        lower = (v[0] * (pa[0] - pb[0]) + v[1] * (pa[1] - pb[1]) + v[2] * (pa[2] - pb[2])) / nv
        if lower - grow > apart:
            return APART
        if nv - lower <= 1e-7 * nv + 1e-12:  # converged (w adds nothing): between the two
            return BETWEEN
        slot = 0
        while mask & (1 << slot):
            slot += 1
        if slot > 3:  # cannot happen with a reduced simplex; stay safe
            return BETWEEN
        for r in range(3):
            W[slot, r] = pa[r] - pb[r]
        mask = _closest_simplex(W, mask | (1 << slot), v, tmp)
        if mask == 0:  # the origin inside: the raw hulls overlap
            return CLOSER if deep else BETWEEN
    return BETWEEN


@njit(cache=True)
def overlap_bound(va, sa, ea, ra, Ta, vb, sb, eb, rb, Tb, axes_a, na0, na1, axes_b, nb0, nb1):
    """An upper bound of how deep the pieces interpenetrate (<= 0: they are apart): the least,
    over the axes (each piece's own face normals, axes_x[n0:n1] in its link frame), of the
    overlap of their projections."""
    best = 1e300
    d = np.empty(3)
    p = np.empty(3)
    for side in range(2):
        axes, n0, n1, T = (axes_a, na0, na1, Ta) if side == 0 else (axes_b, nb0, nb1, Tb)
        for k in range(n0, n1):
            for r in range(3):
                d[r] = T[r, 0] * axes[k, 0] + T[r, 1] * axes[k, 1] + T[r, 2] * axes[k, 2]
            _support(va, sa, ea, ra, Ta, d, p)
            hi_a = _dot(p, d)
            _support(vb, sb, eb, rb, Tb, d, p)
            hi_b = _dot(p, d)
            for r in range(3):
                d[r] = -d[r]
            _support(va, sa, ea, ra, Ta, d, p)
            lo_a = -_dot(p, d)
            _support(vb, sb, eb, rb, Tb, d, p)
            lo_b = -_dot(p, d)
            o = min(hi_a - lo_b, hi_b - lo_a)
            if o < best:
                best = o
    return best
