"""Robot meshes as pybullet's renderer needs them (collision geometry untouched).

Some example-robot-data meshes (the PR2's arms, exported from Blender) are binary STLs whose
facet normals are all zero. pybullet shades by the file's normals, so TinyRenderer drew those
links black whatever their URDF material says. `renderable_urdf` writes, once per machine (in
the temp folder, named by the URDF's content), copies of such meshes with each facet's normal
computed from its corners, and a copy of the URDF whose visuals use them, with every
`package://` or relative path made absolute (a copied URDF cannot find its meshes otherwise).
"""

from __future__ import annotations

import hashlib
import os
import re
import tempfile
from functools import cache
from pathlib import Path

import numpy as np

from foldenv.core.assets import erd_share

__all__ = ["renderable_urdf"]


def _stl_with_normals(src: Path, dst: Path) -> bool:
    """Write `src` (a binary STL) to `dst` with each facet's normal computed from its corners.

    False (nothing written) when src is not a binary STL or all its normals are set already.
    """

    data = src.read_bytes()
    if len(data) < 84:
        return False
    n = int.from_bytes(data[80:84], "little")
    if len(data) != 84 + 50 * n or n == 0:
        return False  # an ASCII STL
    facets = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                           count=n, offset=84).copy()
    if np.abs(facets["n"]).sum(axis=1).min() > 1e-6:
        return False
    v = facets["v"].astype(float)
    normal = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-12)
    facets["n"] = normal
    tmp = dst.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_bytes(data[:84] + facets.tobytes())
    os.replace(tmp, dst)
    return True


@cache
def renderable_urdf(urdf: Path) -> Path:
    """The URDF with its visual meshes renderable (see the module's docstring); collisions unchanged."""

    text = urdf.read_text()
    share = erd_share()
    key = hashlib.sha1(text.encode() + str(share).encode() + str(urdf).encode()).hexdigest()[:12]
    folder = Path(tempfile.gettempdir()) / f"foldenv-visuals-{key}"
    out = folder / urdf.name
    if out.is_file():
        return out
    folder.mkdir(parents=True, exist_ok=True)

    def absolute(name: str) -> Path:
        if name.startswith("package://"):
            return share / name[len("package://"):]
        return (urdf.parent / name).resolve()

    fixed: dict[str, str] = {}

    def visual(m: re.Match) -> str:
        block = m.group(0)
        for name in re.findall(r'filename="([^"]+)"', block):
            path = absolute(name)
            if name not in fixed:
                copy = folder / f"{hashlib.sha1(str(path).encode()).hexdigest()[:10]}_{path.name}"
                fixed[name] = str(copy if path.suffix.lower() == ".stl" and path.is_file()
                                  and (copy.is_file() or _stl_with_normals(path, copy)) else path)
            block = block.replace(f'filename="{name}"', f'filename="{fixed[name]}"')
        return block

    text = re.sub(r"<visual>.*?</visual>|<visual .*?</visual>", visual, text, flags=re.S)
    # Every other mesh (collisions) where the original points, as the copy lies elsewhere.
    text = re.sub(r'filename="([^"/][^"]*|package://[^"]+)"', lambda m: f'filename="{absolute(m.group(1))}"', text)
    tmp = out.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, out)
    return out
