"""Where files live: the repository, its configs, example-robot-data's share folder (robot models)."""

from __future__ import annotations

import ctypes
import os
import sys
import sysconfig
from functools import lru_cache
from pathlib import Path

PACKAGE_ROOT = Path(__file__).resolve().parent.parent
REPO_ROOT = PACKAGE_ROOT.parent
CONFIG_DIR = REPO_ROOT / "configs"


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
