"""The wheel `pip wheel .` builds holds what an install anywhere needs: the configs, the models, the meshes.

Building takes a few seconds (a copy of the checkout, built without network: --no-build-isolation
uses this environment's setuptools). The full install into a fresh environment, with every
dependency, is benchmarks/install_check.sh (minutes: torch and the rest; docs/results.md).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
import yaml

from foldenv.core.assets import CONFIG_DIR, MODEL_DIR, PACKAGE_ROOT, REPO_ROOT

SKIP = shutil.ignore_patterns(".venv", "build", "runs", "*.egg-info", "__pycache__", ".*cache", ".git")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> zipfile.ZipFile:
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    shutil.copytree(REPO_ROOT, src, symlinks=True, ignore=SKIP)
    out = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", str(src),
                          "-w", str(tmp / "dist")], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    (path,) = (tmp / "dist").glob("foldenv-*.whl")
    with zipfile.ZipFile(path) as z:
        yield z


def _shipped(folder: Path) -> set[str]:
    return {str(p.relative_to(PACKAGE_ROOT.parent)) for p in folder.rglob("*")
            if p.is_file() and "__pycache__" not in p.parts}


@pytest.mark.slow
def test_the_wheel_holds_every_config_and_model(wheel):
    names = set(wheel.namelist())
    configs, models = _shipped(CONFIG_DIR), _shipped(MODEL_DIR)
    assert "foldenv/configs/tasks/fold_chair.yaml" in configs and "foldenv/models/candidate_policy.safetensors" in models
    assert not configs - names, sorted(configs - names)
    assert not models - names, sorted(models - names)
    assert {f"foldenv/models/{p.name}" for p in MODEL_DIR.glob("*.safetensors")} <= names
    assert "foldenv/cli/main.py" in names and any(n.endswith("entry_points.txt") for n in names)


@pytest.mark.slow
def test_the_wheel_holds_the_meshes_its_files_name(wheel):
    """Every mesh a shipped URDF names by a relative path is in the wheel; `package://` ones (the
    robots') come from example-robot-data, a dependency, and exist there."""
    from foldenv.core.assets import erd_share

    names = set(wheel.namelist())
    urdfs = list(CONFIG_DIR.rglob("*.urdf"))
    for robot in CONFIG_DIR.glob("robots/*.yaml"):
        urdf = yaml.safe_load(robot.read_text())["urdf"]
        urdfs.append(erd_share() / urdf if not (CONFIG_DIR.parent / urdf).exists() else CONFIG_DIR.parent / urdf)
    assert urdfs
    for urdf in urdfs:
        assert urdf.is_file(), urdf
        for mesh in re.findall(r'filename="([^"]+)"', urdf.read_text()):
            if mesh.startswith("package://"):
                assert (erd_share() / mesh.removeprefix("package://")).is_file(), (urdf, mesh)
            else:
                inside = (urdf.parent / mesh).resolve().relative_to(PACKAGE_ROOT.parent)
                assert str(inside) in names, (urdf, mesh)
