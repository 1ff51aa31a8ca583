"""Where files live: the package's data (configs/, models/), example-robot-data's share folder.

The shipped task, object, robot, marker, training and evaluation files (configs/) and the
trained models (models/) are package data inside foldenv/, found with importlib.resources, so
an installed wheel finds them from any folder. In a checkout, top-level `configs` and `models`
are symlinks to them: users keep reading and editing configs/ where the guide says.
A relative path inside a file (`grasps: configs/grasps/folding_chair.yaml`) is looked up beside
the file first, then under DATA_ROOT.
"""

from __future__ import annotations

import ctypes
import os
import sys
import sysconfig
from functools import lru_cache
from importlib import resources
from pathlib import Path

PACKAGE_ROOT = Path(str(resources.files("foldenv"))).resolve()
DATA_ROOT = PACKAGE_ROOT  # holds configs/ and models/
CONFIG_DIR = DATA_ROOT / "configs"
MODEL_DIR = DATA_ROOT / "models"
REPO_ROOT = PACKAGE_ROOT.parent  # the checkout (in an installed wheel: site-packages); tests and benchmarks only


def input_path(path: str | Path, beside: str | Path | None = None) -> Path:
    """A file named inside a config file (an eval config's `tasks:`, a training task's `base:`, a
    suite spec's `objects:`): as given where it exists (relative to the current folder), else beside
    the config file (`beside`: that file's folder), else among the package's data (so the shipped
    configs work from any folder, installed or not). None found: the path as given, for the
    caller's "file not found"."""
    p = Path(path)
    if p.is_absolute() or p.exists():
        return p
    for root in ([Path(beside)] if beside is not None else []) + [DATA_ROOT]:
        if (root / p).exists():
            return root / p
    return p


@lru_cache(maxsize=1)
def erd_share() -> Path:
    """The `share` folder holding example-robot-data (it is data only: no importable module)."""
    share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
    if not (share / "example-robot-data").is_dir():
        raise FileNotFoundError(
            f"example-robot-data is not installed (looked in {share}); run `make setup`"
        )
    return share


@lru_cache(maxsize=1)
def _libc():
    return ctypes.CDLL(None)


class suppress_stdout:
    """Silence fd 1 (and fd 2 with `stderr=True`) around pybullet calls that print from C code.

    C's stdout is block-buffered into a pipe: what C code printed is flushed while the fd
    still points at /dev/null, or it would reach the pipe later (at exit, and once more
    from every forked child holding a copy of the buffer).
    """

    def __init__(self, stderr: bool = False):
        self._fds = (1, 2) if stderr else (1,)

    def __enter__(self):
        sys.stdout.flush()
        sys.stderr.flush()
        self._saved = [os.dup(fd) for fd in self._fds]
        self._null = os.open(os.devnull, os.O_WRONLY)
        for fd in self._fds:
            os.dup2(self._null, fd)
        return self

    def __exit__(self, *exc):
        _libc().fflush(None)
        for fd, saved in zip(self._fds, self._saved):
            os.dup2(saved, fd)
            os.close(saved)
        os.close(self._null)
        return False
