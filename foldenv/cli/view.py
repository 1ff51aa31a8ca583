"""`foldenv view`: look at a plan, an execution's results or a task's grasps in 3-D in the browser.

- `foldenv view PLAN.json`: a timeline over every waypoint of every step (slider, play/pause),
  the step and the stance (which gripper holds which grasp) as text, every grasp as a small
  frame, a held one larger and labelled with its gripper; the plan is replayed by the
  validator first and the step of its first violation is marked (a plan.invalid.json too).
- `--trace DIR`: `foldenv execute --plan PLAN.json`'s results (its --out folder or results.csv):
  the trials' outcomes, and the step after which the first failing trial first left the plan.
- `foldenv view --task FILE`: the task's start, every candidate grasp as a frame on a green
  (an arm holds it: IK and no collision, foldenv.graph.grasp_validity) or red sphere.

The server (foldenv.view) listens on 127.0.0.1:PORT and prints its URL; it runs until
interrupted. The drawn robot joints are readable: `Viewer.drawn_robot_q()` in-process, the
GUI's "robot joints" field (JSON, arm joint order) from the page.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import webbrowser

from foldenv.cli import flags
from foldenv.model.task import DEFAULT_TASK
from foldenv.view import DEFAULT_PORT, open_viewer


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("plan", nargs="?", default=None,
                   help="plan file to show (plan.json or plan.invalid.json); without one, --task's grasps")
    p.add_argument("--task", default=None,
                   help=f"with a plan: show it against this task instead of its embedded one; without: the task "
                        f"whose start and candidate grasps to show (default: {DEFAULT_TASK})")
    p.add_argument("--trace", default=None, metavar="DIR",
                   help="results of `foldenv execute --plan PLAN`: its --out folder or its results.csv")
    p.add_argument("--port", type=flags.port, default=DEFAULT_PORT, help="port to serve on (default: %(default)s; "
                   "the next free one when taken; 0: any free port)")
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default: %(default)s)")
    p.add_argument("--no-check", action="store_true", help="do not replay the plan with the validator first")
    p.add_argument("--no-browser", action="store_true", help="never open a browser (none opens without a display)")
    p.add_argument("--seed", type=flags.seed, default=0, help="IK seed of the grasp validity checks (--task)")


def _has_display() -> bool:
    return sys.platform in ("darwin", "win32") or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def run(args) -> int:
    viewer = open_viewer(args.plan, task=args.task, trace=args.trace, host=args.host, port=args.port,
                         check=not args.no_check, seed=args.seed)
    try:
        print(f"foldenv view: serving {viewer.url} (Ctrl-C to stop)", flush=True)
        skipped = viewer.drawing.skipped
        if skipped:
            print(f"  not drawn (no mesh that can be read): {', '.join(skipped[:5])}" + (" ..." if len(skipped) > 5 else ""))
        if not args.no_browser and _has_display():
            webbrowser.open(viewer.url)
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        print("stopped", flush=True)
        return 0
    finally:
        viewer.close()
