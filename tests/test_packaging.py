"""Package data and old import paths: what installed copies, saved models and users rely on."""

from __future__ import annotations

from pathlib import Path

import tomllib

from foldenv.core.assets import CONFIG_DIR, MODEL_DIR, PACKAGE_ROOT, REPO_ROOT


def test_configs_and_models_are_package_data():
    assert CONFIG_DIR.parent == MODEL_DIR.parent == PACKAGE_ROOT
    assert (CONFIG_DIR / "tasks" / "fold_chair.yaml").is_file() and (MODEL_DIR / "candidate_policy.safetensors").is_file()
    data = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["foldenv"]
    assert "configs/**/*" in data and "models/*" in data


def test_the_checkouts_top_level_configs_and_models_are_the_packages():
    for name in ("configs", "models"):
        top = REPO_ROOT / name
        assert top.resolve() == (PACKAGE_ROOT / name).resolve(), f"{top} should link to foldenv/{name}"


def test_old_import_paths_still_work():
    from foldenv.cli import main  # noqa: F401
    from foldenv.config import DEFAULT_TASK, load_task, task_from_dict  # noqa: F401
    from foldenv.plan_io import read_plan  # noqa: F401
    from foldenv.planning import plan_task, repair_plan  # noqa: F401
    from foldenv.set_policy import SetPolicy, SetScorer  # noqa: F401
    from foldenv.validate import validate_plan  # noqa: F401

    assert load_task(DEFAULT_TASK).name == "fold_chair"


def test_the_shipped_models_load():
    """Both shipped models are data-only files and rebuild their policies."""
    from foldenv.learning.heuristic import DEFAULT_MODEL, load_model
    from foldenv.learning.set_policy import SetPolicy

    assert isinstance(load_model(DEFAULT_MODEL).policy, SetPolicy)
    old = load_model(MODEL_DIR / "fold_chair_policy.safetensors")
    assert hasattr(old.action_space, "n")


def test_the_default_task_is_found_from_any_folder(tmp_path, monkeypatch):
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", "from foldenv.model.task import DEFAULT_TASK, load_task; "
                          "print(load_task().name, DEFAULT_TASK.is_file())"],
                         capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["fold_chair", "True"]
    assert Path(tmp_path).resolve() not in (CONFIG_DIR.resolve().parents)
