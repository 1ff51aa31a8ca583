"""plan.json as a typed, versioned Plan: old files (no version, written up to 7c15d1f) still load."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest

from foldenv.core.assets import DATA_ROOT
from foldenv.core.plan import PLAN_VERSION, Plan, PlanFileError, PlanStep, read_plan

# Written by `foldenv plan --no-render` at 7c15d1f (the default task), before plans had a version.
OLD_PLAN = Path(__file__).parent / "data" / "plan_7c15d1f.json.gz"


@pytest.fixture
def old_plan(tmp_path) -> Path:
    # It was written in the checkout /work/main, whose configs/ sat at the top: its task names that
    # checkout's grasp file by its absolute path, here the same file among the package's data.
    path = tmp_path / "plan.json"
    path.write_text(gzip.decompress(OLD_PLAN.read_bytes()).decode().replace("/work/main/", f"{DATA_ROOT}/"))
    return path


def test_a_plan_written_by_7c15d1f_loads_as_version_1(old_plan):
    doc = read_plan(old_plan)
    assert "version" not in doc
    plan = Plan.read(old_plan)
    assert plan.version == 1 and len(plan.steps) == len(doc["steps"]) == 20 and doc["stats"]["steps"] == 14
    assert all(isinstance(s, PlanStep) for s in plan.steps)
    assert [s.kind for s in plan.steps] == [s["kind"] for s in doc["steps"]]
    assert plan.steps[0].robot_waypoints == doc["steps"][0]["robot_waypoints"]


def test_an_old_plan_is_written_back_as_the_current_version_with_the_same_steps(old_plan, tmp_path):
    plan = Plan.read(old_plan)
    out = tmp_path / "again.json"
    plan.write(out)
    doc, old = json.loads(out.read_text()), json.loads(old_plan.read_text())
    assert doc["version"] == PLAN_VERSION
    assert doc["steps"] == old["steps"] and doc["task"] == old["task"] and doc["stats"] == old["stats"]
    assert Plan.read(out) == Plan(**{**plan.__dict__, "version": PLAN_VERSION})


def test_an_unknown_version_is_one_line_naming_it(old_plan, tmp_path):
    doc = json.loads(old_plan.read_text())
    doc["version"] = 99
    path = tmp_path / "future.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(PlanFileError, match=r"plan.json version 99: this foldenv reads versions 1, 2") as err:
        read_plan(path)
    assert "\n" not in str(err.value)


def test_the_validator_accepts_the_old_plan(old_plan):
    from foldenv.validate import validate_plan

    assert validate_plan(read_plan(old_plan), source=str(old_plan)) == []
