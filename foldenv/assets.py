"""Where the robot's model files live: the real PR2 from example-robot-data."""

from __future__ import annotations

import os
import sysconfig
from functools import lru_cache
from pathlib import Path

PACKAGE_ROOT = Path(__file__).resolve().parent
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


def pr2_urdf() -> Path:
    return erd_share() / "example-robot-data/robots/pr2_description/urdf/pr2.urdf"


def pr2_srdf() -> Path:
    return erd_share() / "example-robot-data/robots/pr2_description/srdf/pr2.srdf"


class suppress_stdout:
    """Silence fd 1 around pybullet loads, which print warnings from C code."""

    def __enter__(self):
        import sys

        sys.stdout.flush()
        self._saved = os.dup(1)
        self._null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(self._null, 1)
        return self

    def __exit__(self, *exc):
        os.dup2(self._saved, 1)
        os.close(self._saved)
        os.close(self._null)
        return False
