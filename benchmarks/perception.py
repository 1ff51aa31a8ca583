"""How well are the chair's joint angles recovered from noisy markers?

Samples chair states uniformly over every joint's range, observes them through the
simulated markers (each off by --noise-deg about a random axis and --noise-mm in a random
direction) and prints each joint's angle error: mean and 95th percentile, in degrees (a prismatic joint's
travel error in mm).
The error is that of the projected angle itself, before it is held to the joint limits.
With --frames N each state is observed N times and the N angles averaged, as `foldenv execute`
does between steps (30 frames): the figure its replan tolerance rests on.
Last line: one JSON object {joint: {"mean_deg": .., "p95_deg": ..}} ("mean_mm", "p95_mm" for a prismatic joint).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

from foldenv.execution.perception import MarkerSimulator, joint_frames, observe_state, wrap_angle  # noqa: E402
from foldenv.model.task import DEFAULT_TASK, load_task  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default=str(DEFAULT_TASK))
    ap.add_argument("--samples", type=int, default=2000)
    ap.add_argument("--noise-deg", type=float, default=2.0)
    ap.add_argument("--noise-mm", type=float, default=2.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--frames", type=int, default=1, help="frames averaged per observation (default: 1)")
    args = ap.parse_args(argv)

    task = load_task(args.task)
    obj = task.scene.articulated
    frames = joint_frames(obj)
    rng = np.random.default_rng(args.seed)
    errors = {name: [] for name in obj.joint_names}
    residuals = {name: [] for name in obj.joint_names}
    t0 = time.perf_counter()
    with MarkerSimulator(obj, task.scene.object.urdf_text()) as sim:
        for _ in range(args.samples):
            q = rng.uniform(obj.lower, obj.upper)
            seen = [observe_state(obj, sim, q, args.noise_deg, args.noise_mm, rng, frames=frames)
                    for _ in range(args.frames)]
            for k, j in enumerate(seen[0]):
                raw = float(np.mean([f[k].raw - j.true if j.prismatic else wrap_angle(f[k].raw - j.true)
                                     for f in seen]))
                errors[j.joint].append(abs(raw))
                residuals[j.joint].append(float(np.mean([f[k].residual for f in seen])))
    dt = time.perf_counter() - t0

    print(f"{task.name}: {args.samples} states across each joint's range, markers off by "
          f"{args.noise_deg:g} deg / {args.noise_mm:g} mm, {args.frames} frame(s) averaged, seed {args.seed} "
          f"({1e3 * dt / args.samples:.2f} ms per observation)")
    print(f"{'joint':16s} {'mean deg':>9s} {'p95 deg':>9s} {'max deg':>9s} {'mean residual deg':>18s}")
    figures = {}
    for f in frames:
        name = f.name
        e = 1e3 * np.asarray(errors[name]) if f.prismatic else np.degrees(errors[name])  # a prismatic joint's in mm
        mean, p95 = float(np.mean(e)), float(np.percentile(e, 95))
        unit = "mm" if f.prismatic else "deg"
        figures[name] = {f"mean_{unit}": round(mean, 4), f"p95_{unit}": round(p95, 4)}
        print(f"{name:16s} {mean:9.3f} {p95:9.3f} {e.max():9.3f} {math.degrees(np.mean(residuals[name])):18.3f}"
              + ("  (prismatic: mm)" if f.prismatic else ""))
    print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
