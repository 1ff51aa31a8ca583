"""How long does grasp generation take, and how many candidates does it give, per object?

For every shipped task file's object (the chair from its dimensions, any `object.urdf`) and
any URDF under configs/objects/ no task names, generates the grasp candidates
(`foldenv.model.grasp_generation`, with the task's own settings and its robot's gripper; the default
settings and the PR2's for an object no task names) `--repeat` times
and prints the median wall time and the grasps kept, in total and per link.
Last line: one JSON object {object: {"seconds": .., "grasps": .., "per_link": {..}}}.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

from foldenv.core.assets import CONFIG_DIR
from foldenv.model.articulated import ArticulatedObject
from foldenv.model.grasp_generation import GenerationSettings, NoGraspError, generate, gripper_geometry, robot_gripper
from foldenv.model.gripper import calibration_of
from foldenv.model.task import load_task


def objects() -> dict[str, tuple[str, ArticulatedObject, Path | None, GenerationSettings, object]]:
    """name -> (URDF text, articulated object with its named configurations, URDF folder,
    generation settings, robot model or None for the default robot)."""
    out: dict[str, tuple] = {}
    seen: set[str] = set()
    for path in sorted((CONFIG_DIR / "tasks").glob("*.yaml")):
        try:
            task = load_task(path)
        except Exception as exc:  # a task of another object family this checkout cannot load
            print(f"skipped {path.name}: {exc}")
            continue
        spec = task.scene.object
        text = spec.urdf_text()
        if text in seen:
            continue
        seen.add(text)
        name = spec.urdf_file.stem if spec.urdf_file else f"chair ({path.stem})"
        out[name] = (text, task.scene.articulated, spec.urdf_dir, spec.generation, task.scene.robot_model)
    for urdf in sorted((CONFIG_DIR / "objects").glob("**/*.urdf")):
        text = urdf.read_text()
        if text not in seen:
            seen.add(text)
            out[urdf.stem] = (text, ArticulatedObject(text), urdf.parent, GenerationSettings(), None)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    figures = {}
    for name, (text, obj, base, settings, robot) in objects().items():
        hand = robot_gripper(robot)  # None: the default robot, configs/robots/pr2.yaml
        gripper, calib = gripper_geometry(hand), calibration_of(hand)  # measured once per process, not part of generation
        times = []
        grasps = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            try:
                grasps = generate(text, gripper, settings, obj=obj, base=base, calib=calib)
            except NoGraspError as exc:
                print(f"{name}: {exc}")
                break
            times.append(time.perf_counter() - t0)
        if not times:
            continue
        per_link: dict[str, int] = {}
        for g in grasps:
            per_link[g.grasp.link] = per_link.get(g.grasp.link, 0) + 1
        t = statistics.median(times)
        print(f"{name:28s} {len(grasps):4d} grasps in {t:6.3f} s (median of {len(times)})  "
              + ", ".join(f"{k} {v}" for k, v in sorted(per_link.items())))
        figures[name] = {"seconds": round(t, 4), "grasps": len(grasps), "per_link": per_link}
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
