"""Heuristic frontier orders: A*, weighted A* and greedy best-first over any h(state).

An edge's priority is f = g_weight * depth + h_weight * h(nxt): depth (actions from the start)
is the path cost g, and h is evaluated on the state the edge heads for.

- A*: (1, 1); weighted A*: (1, w > 1), fewer expansions for plans up to w times longer when
  h is admissible; greedy best-first: (0, 1), ties in insertion order.

Every candidate is still pushed and eventually popped, so the search stays complete.
Knows nothing of the simulator or of the task: `h` is plugged in.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from planners.search import PriorityFrontier


def heuristic_frontier(h: Callable[[Any], float], h_weight: float = 1.0, g_weight: float = 1.0) -> PriorityFrontier:
    """A PriorityFrontier ordering edges by g_weight * depth + h_weight * h(nxt)."""
    if h_weight < 0 or g_weight < 0 or h_weight == g_weight == 0:
        raise ValueError(f"weights must be >= 0 and not both 0, got h {h_weight}, g {g_weight}")

    def score(parent, action, nxt, depth: int) -> float:
        return g_weight * depth + h_weight * float(h(nxt))

    return PriorityFrontier(score)
