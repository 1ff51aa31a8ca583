"""`foldenv play`: step the stance-graph environment by hand, or replay a list of actions.

Action numbers are the environment's action indices, so a sequence typed here can be
passed to `--actions` (and to `env.step`) unchanged.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import gymnasium as gym

import foldenv  # noqa: F401  registers the environment
from foldenv.cli import flags
from foldenv.cli.common import EXIT_FAIL  # noqa: E402
from foldenv.envs.fold_chair import resolve_tasks
from foldenv.graph.transition_cache import TransitionCache
from foldenv.model.task import DEFAULT_TASK
from foldenv.sim.animation import write_gif


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--task", default=str(DEFAULT_TASK), help="task file or config name (default: %(default)s)")
    p.add_argument("--seed", type=flags.seed, default=None,
                   help="seed of the reachability checks and of reset (default: the task file's)")
    p.add_argument("--actions", default=None,
                   help="comma-separated action numbers to run without prompting, e.g. 3,7,1")
    p.add_argument("--record", type=flags.output_file, default=None, metavar="OUT.gif", help="save a frame per step as a GIF")
    p.add_argument("--cache", type=flags.output_file, default=None, metavar="FILE",
                   help="transition cache file (JSON lines) kept across runs (default: in memory)")
    p.add_argument("--max-steps", type=flags.positive_int, default=60, help="episode time limit (default: %(default)s)")
    p.add_argument("--legal", action="store_true",
                   help="list the actions the stance allows without checking reachability (fast)")


def parse_actions(text: str, n: int) -> list[int]:
    """Action numbers from '3,7,1'; ValueError names the first bad entry."""
    out = []
    for k, item in enumerate(text.split(",")):
        item = item.strip()
        try:
            a = int(item)
        except ValueError:
            raise ValueError(f"--actions: entry {k + 1} ({item!r}) is not an action number; "
                             f"give integers 0..{n - 1} separated by commas") from None
        if not 0 <= a < n:
            raise ValueError(f"--actions: entry {k + 1} ({a}) is not an action number: choose 0..{n - 1}")
        out.append(a)
    return out


def _show_state(env, out) -> None:
    u = env.unwrapped
    state, task = u.state, u.task
    print(f"step {u.steps} | stance {state.stance.label(u.robot.arm_names)}", file=out)
    width = max(len(n) for n in u.joint_names)
    for j, name in enumerate(u.joint_names):
        done = " (at goal)" if abs(state.object_q[j] - task.goal[j]) <= 5e-4 else ""
        print(f"  {name:{width}s} {state.object_q[j]:6.3f}  goal {task.goal[j]:6.3f}{done}", file=out)


def _show_actions(env, legal_only: bool, out) -> None:
    u = env.unwrapped
    if legal_only:
        mask, what = u.legal_mask(), "allowed (not checked)"
    else:
        print("  checking which actions are reachable...", file=out, flush=True)
        mask, what = u.action_masks(), "reachable"
    valid = [i for i in range(len(mask)) if mask[i]]
    print(f"{len(valid)} {what} actions:", file=out)
    for i in valid:
        print(f"  {i:3d}  {u.describe_action(i)}", file=out)
    if not valid:
        print("  none: a dead end (any number still runs and reports why it fails)", file=out)


def _show_outcome(env, i: int, reward: float, info: dict, out) -> None:
    name = env.unwrapped.action_names[i]
    if info["failure"] is None:
        print(f"[{i}] {name}: ok, {info['transition']} (reward {reward:+.1f})", file=out)
    else:
        print(f"[{i}] {name}: not done: {info['failure']} (reward {reward:+.1f})", file=out)


def run(args, stdin=None, out=None) -> int:
    stdin = stdin or sys.stdin
    out = out or sys.stdout
    task = resolve_tasks(args.task)[0]
    if args.seed is not None:
        task = task.with_seed(args.seed)
    cache = TransitionCache(args.cache)
    env = gym.make("foldenv/FoldChair-v0", tasks=[task], cache=cache,
                   render_mode="rgb_array" if args.record else None,
                   max_episode_steps=args.max_steps, horizon=args.max_steps)
    n = env.action_space.n
    try:
        script = parse_actions(args.actions, n) if args.actions is not None else None
    except ValueError as exc:
        print(f"foldenv play: error: {exc}", file=sys.stderr)
        env.close()
        return EXIT_FAIL
    frames = []
    try:
        env.reset(seed=args.seed)
        u = env.unwrapped
        print(f"task {u.task.name} ({u.task.source}): {n} actions; goal: "
              + ", ".join(f"{j}={v:.3f}" for j, v in zip(u.joint_names, u.task.goal)), file=out)
        if args.record:
            frames.append(env.render())
        _show_state(env, out)
        total, done = 0.0, False
        queue = list(script) if script is not None else None
        while not done:
            if queue is not None:
                if not queue:
                    break
                i = queue.pop(0)
            else:
                _show_actions(env, args.legal, out)
                i = _prompt(stdin, out, n)
                if i is None:  # EOF or q
                    break
            _, reward, terminated, truncated, info = env.step(i)
            total += reward
            _show_outcome(env, i, reward, info, out)
            if args.record:
                frames.append(env.render())
            _show_state(env, out)
            if terminated:
                print(f"goal reached in {u.steps} steps (return {total:+.1f})", file=out)
                done = True
            elif truncated:
                print(f"time limit: {u.steps} steps (return {total:+.1f})", file=out)
                done = True
        if not done:
            print(f"stopped after {u.steps} steps, goal not reached (return {total:+.1f})", file=out)
        if args.record:

            write_gif(frames, Path(args.record))
            print(f"wrote {args.record} ({len(frames)} frames)", file=out)
    finally:
        env.close()
        cache.close()
    return 0


def _prompt(stdin, out, n: int) -> int | None:
    """An action number from stdin; None on EOF or q. Bad input asks again."""
    while True:
        print("action number (q to quit)> ", end="", file=out, flush=True)
        line = stdin.readline()
        if not line:
            print(file=out)
            return None
        text = line.strip()
        if text.lower() in ("q", "quit", "exit"):
            return None
        if not text:
            continue
        try:
            i = int(text)
        except ValueError:
            print(f"  {text!r} is not a number: type an action number from the list, or q to quit", file=out)
            continue
        if not 0 <= i < n:
            print(f"  there is no action {i}: choose 0..{n - 1}", file=out)
            continue
        return i


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="foldenv play", description=__doc__)
    add_arguments(p)
    return run(p.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
