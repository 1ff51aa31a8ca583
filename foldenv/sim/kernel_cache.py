"""numba's on-disk cache of the planner's kernels, dropped whenever any kernel source changes.

numba keys a cached function on its own file only: a kernel that calls (and inlines) a
function of another module keeps its stale machine code when only that module changes, as
after a `git pull` that touches one of them. So the cache of every kernel module is one unit:
`refresh()` compares a hash of all their sources with the one stored beside the cache and
deletes the cache files when they differ (numba then compiles afresh, about 25 s).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import foldenv.sim as _sim
import planners as _planners

# Every module with @njit(cache=True) kernels that call one another.
KERNEL_MODULES = (
    Path(_planners.__file__).parent / "serial_chain.py",
    Path(_sim.__file__).parent / "convex_distance.py",
    Path(_sim.__file__).parent / "sphere_kernels.py",
)


def refresh() -> bool:
    """Drop the kernels' cache if their sources changed since it was written; True if dropped."""
    digest = hashlib.sha256(b"".join(p.read_bytes() for p in KERNEL_MODULES)).hexdigest()
    stamps = [p.parent / "__pycache__" / "foldenv-kernels.sha256" for p in KERNEL_MODULES]
    if all(s.is_file() and s.read_text() == digest for s in stamps):
        return False
    try:
        for src, stamp in zip(KERNEL_MODULES, stamps):
            stamp.parent.mkdir(exist_ok=True)
            for f in stamp.parent.glob(f"{src.stem}.*.nb[ic]"):
                f.unlink(missing_ok=True)
            stamp.write_text(digest)
    except OSError:  # a read-only install: numba falls back to its own cache folder
        return False
    return True
