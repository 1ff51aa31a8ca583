"""Heuristic frontier orders: A*, weighted A* and greedy best-first over any h(state).

An edge's priority is f = g_weight * g + h_weight * h(nxt): g is the path cost (by default the
depth, actions from the start; with `cost`, the sum of the edges' costs along the path the
search took to the parent, plus this edge's), and h is evaluated on the state the edge heads for.

- A*: (1, 1); weighted A*: (1, w > 1), fewer expansions for plans up to w times longer when
  h is admissible; greedy best-first: (0, 1), ties in insertion order.

Every candidate is still pushed and eventually popped, so the search stays complete.
Knows nothing of the simulator or of the task: `h` is plugged in.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from planners.search import PriorityFrontier


def heuristic_frontier(h: Callable[[Any], float], h_weight: float = 1.0, g_weight: float = 1.0,
                       cost: Callable[[Any, Any], float] | None = None,
                       key: Callable[[Any], Any] | None = None) -> PriorityFrontier:
    """A PriorityFrontier ordering edges by g_weight * g + h_weight * h(nxt).

    `cost(parent, action)` (>= 0) is an edge's cost, `key(state)` the search's state key (both or
    neither): g then sums the costs along the path each state was reached by. Without them an
    edge costs 1 and g is the depth; with every cost 1 the order is the same."""
    if h_weight < 0 or g_weight < 0 or h_weight == g_weight == 0:
        raise ValueError(f"weights must be >= 0 and not both 0, got h {h_weight}, g {g_weight}")
    if (cost is None) != (key is None):
        raise ValueError("heuristic_frontier: give cost and key together")
    if cost is None:
        def score(parent, action, nxt, depth: int) -> float:
            return g_weight * depth + h_weight * float(h(nxt))

        return PriorityFrontier(score)
    g: dict = {}  # state key -> path cost of the path the search reached it by

    def path_cost(parent, action, depth: int) -> float:
        return g.get(key(parent), depth - 1) + float(cost(parent, action))

    def score(parent, action, nxt, depth: int) -> float:
        return g_weight * path_cost(parent, action, depth) + h_weight * float(h(nxt))

    def on_reached(edge, state, _score) -> None:
        g[key(state)] = path_cost(edge.parent, edge.action, edge.depth)

    return PriorityFrontier(score, on_reached=on_reached)
