"""Run many independent jobs (plans of (task, planner) pairs, say): in-process or as Ray tasks.

`run_jobs(fn, payloads, workers)` calls `fn(payload)` for each payload and hands each outcome
to `on_done` as soon as it finishes, so a caller can stream results to disk and an
interrupted sweep loses nothing finished. With one worker and no cluster address it runs
here, one job after another, without starting Ray. Otherwise every job is a Ray task
(one CPU each) on a local Ray instance of `workers` CPUs or on the cluster at `address`; at
most `workers` jobs are in flight. A job whose worker process dies, or that raises, is
retried up to `retries` times; one that still fails comes back as a `JobFailure` with the
reason, never lost.

`fn` must be importable on the workers (a module-level function of an installed package),
and payloads and results picklable.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

RETRIES = 2  # attempts after the first, for a job that raises or whose worker dies


@dataclass(frozen=True)
class JobFailure:
    """A job that failed on every attempt."""

    reason: str
    attempts: int


def _reason(exc: BaseException) -> str:
    """One line: the job's own exception where Ray wrapped one, else Ray's error."""
    cause = getattr(exc, "cause", None)  # ray.exceptions.RayTaskError carries the job's exception
    if cause is not None:
        exc = cause
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".rstrip(": ")


def uses_ray(workers: int, address: str | None) -> bool:
    return workers > 1 or address is not None


def run_jobs(fn: Callable[[Any], Any], payloads: Sequence, workers: int = 1, address: str | None = None,
             retries: int = RETRIES, on_done: Callable[[int, Any], None] | None = None) -> list:
    """Outcomes in the payloads' order (a result, or a JobFailure); `on_done(i, outcome)` as each finishes."""
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    if retries < 0:
        raise ValueError(f"retries must be >= 0, got {retries}")
    outcomes: list = [None] * len(payloads)

    def done(i, outcome):
        outcomes[i] = outcome
        if on_done is not None:
            on_done(i, outcome)

    if uses_ray(workers, address):
        _run_ray(fn, payloads, workers, address, retries, done)
    else:
        for i, p in enumerate(payloads):
            done(i, _run_here(fn, p, retries))
    return outcomes


def _run_here(fn, payload, retries: int):
    for _attempt in range(retries + 1):
        try:
            return fn(payload)
        except Exception as exc:  # noqa: BLE001 - a failed job is a value with its reason
            reason = _reason(exc)
    return JobFailure(reason, retries + 1)


def ray_module():
    """Ray, or a clear error naming the extra to install."""
    try:
        import ray  # optional extra [ray]
    except ImportError:
        raise ValueError("Ray is not installed: pip install 'foldenv[ray]' (or run with --workers 1)") from None
    return ray


def _run_ray(fn, payloads, workers: int, address: str | None, retries: int, done) -> None:
    ray = ray_module()
    if address is None:  # a local instance: more workers than CPUs only multiply the memory (~0.5 GB each)
        workers = min(workers, os.cpu_count() or 1)
    started = not ray.is_initialized()
    if started:
        # Workers inherit this environment (PYTHONPATH included); their output stays out of the
        # terminal, which shows the caller's progress only. Failures come back as values.
        kw = dict(include_dashboard=False, log_to_driver=False, logging_level=logging.ERROR)
        if address is None:
            ray.init(num_cpus=workers, **kw)
        else:
            ray.init(address=address, **kw)
    try:
        # max_retries re-runs a job whose worker died; retry_exceptions one that raised.
        remote = ray.remote(num_cpus=1, max_retries=retries, retry_exceptions=True)(fn)
        todo = list(enumerate(payloads))[::-1]
        pending: dict = {}
        while todo or pending:
            while todo and len(pending) < workers:
                i, p = todo.pop()
                pending[remote.remote(p)] = i
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                i = pending.pop(ref)
                try:
                    outcome = ray.get(ref)
                except ray.exceptions.RayError as exc:
                    outcome = JobFailure(_reason(exc), retries + 1)
                done(i, outcome)
    finally:
        if started:
            ray.shutdown()
