"""Learned frontier ordering: best-first search on a policy's action probabilities.

An edge's priority is its path cost: the sum of -log pi(a | s) over the actions from the
start (Levin-style policy-guided search). Edges the policy likes are checked first, so
far fewer expensive reachability checks are made when the policy is good. Every edge is
still pushed and eventually popped, so the search stays complete: given the budget it
finds a plan whenever breadth-first search does.

Knows nothing of the simulator or of the network: `log_prob(state, action)` is plugged in.
"""

from __future__ import annotations

from typing import Any, Callable, Hashable

from planners.search import PriorityFrontier

MIN_LOG_PROB = -30.0  # an impossible-looking action still gets a finite cost


def policy_frontier(log_prob: Callable[[Any, Any], float], key: Callable[[Any], Hashable],
                    depth_cost: float = 0.0) -> PriorityFrontier:
    """A PriorityFrontier ordering edges by path cost under the policy.

    `depth_cost` adds a constant per step (0: pure policy likelihood; larger: more breadth-first).
    """
    # Path cost of each reached state: the score of the edge that reached it, keyed by the
    # state actually reached (a fold that stops short reaches another key than it aimed at).
    cost: dict[Hashable, float] = {}

    def score(parent, action, nxt, depth: int) -> float:
        return cost.get(key(parent), 0.0) - max(MIN_LOG_PROB, float(log_prob(parent, action))) + depth_cost

    def reached(state, c: float) -> None:
        cost[key(state)] = c

    return PriorityFrontier(score, reached)
